//! The guards of a static state: the suspension strings' axial forces, for
//! the transient's uplift guard and for every speed of a stability scan.
//!
//! The static catenary cannot go slack (its tension is at least H > 0, or
//! the statics fail), so a scan's states are checked for uplift only: a
//! string pushed up by its spans (a support low between its neighbours, a
//! mean lift above the weight) stands in compression, which the rigid
//! pendulum of the linear model takes as a negative stiffness.

use super::NONLINEAR;
use crate::error::Error;
use crate::model::{Section, SupportKind};
use crate::stability::{with_speed, Scan};
use crate::statics::{self, StaticState};
use serde::Serialize;

type Vec3 = [f64; 3];

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// A suspension string at the static state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StringState {
    /// 0-based support.
    pub support: usize,
    /// Unit vector from the hinge to the clamp.
    direction: Vec3,
    /// N, what the support's reaction carries besides the conductors' pull,
    /// along `direction`, negated: −(W + D)·e for the string's weight W and
    /// drag D.
    offset: f64,
    /// N, the axial force at the clamp: the spans' pull along the string
    /// (positive: tension).
    pub static_axial: f64,
}

impl StringState {
    /// N, the axial force at the clamp for the total reaction `r` (N,
    /// global, the force on the support): its component along the string
    /// less the string's own weight and drag. Linearised: the string's
    /// static direction (the static pull lies along it, so the turn of the
    /// string changes the axial force only to second order).
    pub fn axial(&self, r: Vec3) -> f64 {
        dot(r, self.direction) + self.offset
    }
}

/// Every suspension string of `section` at `state`, in support order.
pub fn string_axial_forces(section: &Section, state: &StaticState) -> Vec<StringState> {
    (section.supports.iter().enumerate())
        .filter_map(|(i, support)| {
            let SupportKind::Suspension { length, mass, .. } = support.kind else {
                return None;
            };
            let clamp = state.supports[i].clamp;
            let hinge = support.hinge();
            let direction = [0, 1, 2].map(|c| (clamp[c] - hinge[c]) / length);
            let (left, right) = (&state.spans[i - 1], &state.spans[i]);
            // The spans' pull on the clamp, as the support reactions take it.
            let (l, r) = (&left.catenary, &right.catenary);
            let pull = [
                left.plane.to_global(-l.horizontal, -l.vertical_right()),
                right.plane.to_global(r.horizontal, -r.vertical_left),
            ];
            let static_axial = pull.iter().map(|p| dot(*p, direction)).sum();
            let drag = section.string_drag(i);
            let weight = [0.0, 0.0, -mass * section.gravity];
            Some(StringState {
                support: i,
                direction,
                offset: -dot([0, 1, 2].map(|c| weight[c] + drag[c]), direction),
                static_axial,
            })
        })
        .collect()
}

/// The static state at one speed of a scan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedValidity {
    /// m/s.
    pub speed: f64,
    /// 1-based supports whose string is in compression.
    pub uplift: Vec<usize>,
    /// N, the least axial force of any string (positive: tension); `None`
    /// without suspension strings.
    pub min_string_axial: Option<f64>,
}

/// An onset whose static state is outside the linear model's range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InvalidOnset {
    /// 1-based mode.
    pub mode: usize,
    /// m/s.
    pub onset_speed: f64,
    /// 1-based supports whose string is in compression there.
    pub uplift: Vec<usize>,
}

/// The validity of a stability scan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScanValidity {
    /// No scanned state and no onset state has a string in compression.
    pub valid: bool,
    /// One line per invalid onset, and one for the scanned speeds.
    pub warnings: Vec<String>,
    /// Per scanned speed.
    pub speeds: Vec<SpeedValidity>,
    pub invalid_onsets: Vec<InvalidOnset>,
}

/// The static state of `section` at `speed` checked for uplift, with the
/// unstretched `lengths`.
fn speed_validity(section: &Section, lengths: &[f64], speed: f64) -> Result<SpeedValidity, Error> {
    let section = with_speed(section, speed);
    let state = statics::solve_at(&section, lengths)?;
    let strings = string_axial_forces(&section, &state);
    Ok(SpeedValidity {
        speed,
        uplift: (strings.iter())
            .filter(|s| s.static_axial <= 0.0)
            .map(|s| s.support + 1)
            .collect(),
        min_string_axial: strings.iter().map(|s| s.static_axial).reduce(f64::min),
    })
}

/// The static states of `scan` of `section`: at every scanned speed and at
/// every onset.
///
/// # Errors
/// A statics failure at a speed (the scan itself solved them, so only an
/// onset between two scanned speeds can fail).
pub fn scan_validity(section: &Section, scan: &Scan) -> Result<ScanValidity, Error> {
    let lengths = statics::reference_lengths(section)?;
    let speeds = (scan.speeds.iter())
        .map(|&u| speed_validity(section, &lengths, u))
        .collect::<Result<Vec<_>, _>>()?;
    let mut invalid_onsets = Vec::new();
    for b in &scan.branches {
        if let Some(u) = b.onset_speed {
            let v = speed_validity(section, &lengths, u)?;
            if !v.uplift.is_empty() {
                invalid_onsets.push(InvalidOnset {
                    mode: b.mode.index,
                    onset_speed: u,
                    uplift: v.uplift,
                });
            }
        }
    }
    let list = |s: &[usize]| {
        let names: Vec<String> = s.iter().map(|i| i.to_string()).collect();
        names.join(", ")
    };
    let mut warnings: Vec<String> = (invalid_onsets.iter())
        .map(|o| {
            format!(
                "mode {}: its onset {:.2} m/s lies outside the linear model's range: the \
                 string of support {} is in compression at the static state there; {NONLINEAR}",
                o.mode,
                o.onset_speed,
                list(&o.uplift)
            )
        })
        .collect();
    let lifted: Vec<&SpeedValidity> = speeds.iter().filter(|s| !s.uplift.is_empty()).collect();
    if let (Some(first), Some(last)) = (lifted.first(), lifted.last()) {
        warnings.push(format!(
            "{} of {} scanned speeds ({:.2} .. {:.2} m/s) have a string in compression at the \
             static state: the linear model's pendulum stiffness is negative there",
            lifted.len(),
            speeds.len(),
            first.speed,
            last.speed
        ));
    }
    Ok(ScanValidity {
        valid: warnings.is_empty(),
        warnings,
        speeds,
        invalid_onsets,
    })
}

/// `e`, a failure of the linear model about `state` (a stiffness that is
/// not positive definite), explained when a string of `section` is in
/// compression there: its rigid pendulum's stiffness N/L is then negative.
/// Any other failure is returned as it is.
pub fn explain_uplift(section: &Section, state: &StaticState, e: Error) -> Error {
    let lifted: Vec<(usize, f64)> = (string_axial_forces(section, state).iter())
        .filter(|s| s.static_axial <= 0.0)
        .map(|s| (s.support + 1, s.static_axial))
        .collect();
    if lifted.is_empty() {
        return e;
    }
    crate::error::SolveError::Uplift {
        error: Box::new(e),
        strings: lifted,
        remedy: NONLINEAR,
    }
    .into()
}
