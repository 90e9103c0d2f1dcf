//! # gallop
//!
//! A finite-element solver for the galloping of overhead transmission-line
//! conductors. The pipeline reads like a deal.II program's `run()`:
//!
//! 1. [`model`]: the case file, validated into a [`model::Section`];
//! 2. [`statics`]: the elastic-catenary equilibrium of the whole section, with
//!    suspension strings swinging until the spans' horizontal tensions balance;
//! 3. later stages linearise about that state (modes, stability, transients).
//!
//! Units are SI; the axes are x along the line, y across (downwind), z up.

pub mod aero;
pub mod assemble;
pub mod cli;
pub mod design;
pub mod element;
pub mod error;
pub mod integrate;
pub mod linalg;
pub mod load;
pub mod mesh;
pub mod modal;
pub mod model;
pub mod nonlinear;
pub mod orbit;
pub mod output;
pub mod stability;
pub mod statics;
pub mod sweep;
pub mod thesis;
pub mod transient;
pub mod validity;

pub use error::{Error, Result};
