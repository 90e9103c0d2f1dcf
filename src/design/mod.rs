//! Design rules a line engineer checks a section against without a
//! simulation: the galloping ellipses of the design guides
//! ([`ellipses`]), the static clearance to the ground ([`clearance`]) and
//! between the wires of a line ([`line`]).
//! docs/ellipses.md gives the rules, their sources and the choices made.

pub mod clearance;
pub mod ellipses;
pub mod line;

use crate::model::line::{Line, WireKind};
use crate::model::Section;
use crate::statics::StaticState;

/// One wire of a line and its solved static state; every report keys on
/// `name` (a one-phase case's is its title).
#[derive(Debug, Clone, Copy)]
pub struct Phase<'a> {
    pub name: &'a str,
    pub kind: WireKind,
    pub section: &'a Section,
    pub state: &'a StaticState,
}

/// The wires of `line` with their static states `states` (one per wire,
/// in order).
pub fn phases<'a>(line: &'a Line, states: &'a [StaticState]) -> Vec<Phase<'a>> {
    line.wires
        .iter()
        .zip(states)
        .map(|(w, state)| Phase {
            name: &w.name,
            kind: w.kind,
            section: &w.section,
            state,
        })
        .collect()
}
