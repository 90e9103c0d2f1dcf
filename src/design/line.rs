//! The static clearances of a line of several wires: every pair of phases,
//! every phase to every shield wire (the least 3-D distance between the
//! two profiles in each span, [`clearance::wire_clearance`]) and every
//! phase to the ground, each against its `[clearance]` requirement.

use super::clearance;
use super::Phase;
use crate::model::clearance::{Clearance, Ground};
use crate::model::line::WireKind;
use serde::Serialize;

/// Which rule a clearance is checked against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Check {
    PhaseToPhase,
    PhaseToShield,
    PhaseToGround,
}

impl Check {
    /// The `[clearance]` key and the report's name.
    pub fn name(self) -> &'static str {
        match self {
            Check::PhaseToPhase => "phase_to_phase",
            Check::PhaseToShield => "phase_to_shield",
            Check::PhaseToGround => "phase_to_ground",
        }
    }

    fn required(self, c: &Clearance) -> Option<f64> {
        match self {
            Check::PhaseToPhase => c.phase_to_phase,
            Check::PhaseToShield => c.phase_to_shield,
            Check::PhaseToGround => c.phase_to_ground,
        }
    }
}

/// One span's least clearance between two wires, or a phase and the ground.
#[derive(Debug, Clone, Serialize)]
pub struct LineClearance {
    pub check: Check,
    /// The phase's name.
    pub from: String,
    /// The other wire's name, or `ground`.
    pub to: String,
    /// 1-based.
    pub span: usize,
    /// m, the least distance (to the ground: negative below it).
    pub distance: f64,
    /// m, global (x, y, z) of the phase's closest point.
    pub from_at: [f64; 3],
    /// m, global (x, y, z) of the other wire's closest point (the ground:
    /// the ground's height directly below the phase's closest point; the
    /// distance itself is the least one in the (x, z) plane).
    pub to_at: [f64; 3],
    /// m, the `[clearance]` requirement, if given.
    pub required: Option<f64>,
    /// distance ≥ required, if required is given.
    pub pass: Option<bool>,
}

/// Every static clearance of the wires `phases` (in the line's order), per
/// span: phase pairs in order (A–B, A–C, B–C), phases to shield wires,
/// phases to `ground`.
pub fn static_clearances(
    phases: &[Phase<'_>],
    ground: Option<&Ground>,
    required: &Clearance,
) -> Vec<LineClearance> {
    let mut rows = Vec::new();
    let row = |check: Check, from: &Phase, to: &str, span, distance, from_at, to_at| {
        let need = check.required(required);
        LineClearance {
            check,
            from: from.name.to_string(),
            to: to.to_string(),
            span,
            distance,
            from_at,
            to_at,
            required: need,
            pass: need.map(|r| distance >= r),
        }
    };
    let of = |kind| phases.iter().filter(move |p| p.kind == kind);
    let pairs = of(WireKind::Phase)
        .enumerate()
        .flat_map(|(i, a)| {
            of(WireKind::Phase)
                .skip(i + 1)
                .map(move |b| (Check::PhaseToPhase, a, b))
        })
        .chain(
            of(WireKind::Phase)
                .flat_map(|a| of(WireKind::Shield).map(move |b| (Check::PhaseToShield, a, b))),
        );
    for (check, a, b) in pairs {
        for (j, (sa, sb)) in a.state.spans.iter().zip(&b.state.spans).enumerate() {
            let c = clearance::wire_clearance(sa, sb);
            rows.push(row(check, a, b.name, j + 1, c.distance, c.at_a, c.at_b));
        }
    }
    if let Some(g) = ground {
        for a in of(WireKind::Phase) {
            for (j, s) in a.state.spans.iter().enumerate() {
                let c = clearance::ground_clearance(s, g);
                let below = [c.at[0], c.at[1], c.ground_z];
                rows.push(row(
                    Check::PhaseToGround,
                    a,
                    "ground",
                    j + 1,
                    c.distance,
                    c.at,
                    below,
                ));
            }
        }
    }
    rows
}
