//! Design rules a line engineer checks a section against without a
//! simulation: the galloping ellipses of the design guides
//! ([`ellipses`]) and the static clearance to the ground ([`clearance`]).
//! docs/ellipses.md gives the rules, their sources and the choices made.

pub mod clearance;
pub mod ellipses;

use crate::model::Section;
use crate::statics::StaticState;

/// One phase of a line: its name and its solved static state. Today a case
/// is one phase, named by the case's title; a multi-phase case (issue 23)
/// gives one entry per phase here, and every report keys on `name`.
#[derive(Debug, Clone, Copy)]
pub struct Phase<'a> {
    pub name: &'a str,
    pub section: &'a Section,
    pub state: &'a StaticState,
}

/// The phases of a section: the one phase of a single-conductor case.
pub fn phases<'a>(section: &'a Section, state: &'a StaticState) -> Vec<Phase<'a>> {
    vec![Phase {
        name: &section.title,
        section,
        state,
    }]
}
