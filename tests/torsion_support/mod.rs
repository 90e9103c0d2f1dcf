//! Independent references for the torsion tests (issue 21): code written from
//! the equations in `docs/torsion.md`, sharing nothing with the FE model.

pub mod section;
pub mod span;
