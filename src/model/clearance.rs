//! `[ground]` and `[clearance]`: the ground under the line and the distance
//! a conductor must keep from it, validated. The keys, units and axes are
//! in `docs/case-format.md` ("Ground and clearance").
//!
//! The ground is a surface z = g(x), the same across the line (y): a
//! constant height or a polyline through (x, z) points. Phase-to-phase and
//! phase-to-shield distances need a line of several wires (`[[phase]]`,
//! [`super::line`]).

use crate::error::CaseError;
use serde::Deserialize;

/// `[ground]`: exactly one of `height` and `profile`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundTable {
    /// m, constant ground height z.
    pub height: Option<f64>,
    /// m, (x, z) points of the ground along the line, x increasing.
    pub profile: Option<Vec<[f64; 2]>>,
}

/// `[clearance]`: the required distances.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClearanceTable {
    /// m, least distance from a phase conductor to the ground.
    pub phase_to_ground: Option<f64>,
    /// m, least distance between two phase conductors (`[[phase]]` cases).
    pub phase_to_phase: Option<f64>,
    /// m, least distance from a phase conductor to a shield wire.
    pub phase_to_shield: Option<f64>,
}

/// The ground under the section.
#[derive(Debug, Clone, PartialEq)]
pub enum Ground {
    /// m, z of a level ground.
    Level(f64),
    /// m, (x, z) vertices of a polyline, x strictly increasing, covering
    /// every support's x.
    Profile(Vec<[f64; 2]>),
}

impl Ground {
    /// The ground's segments, (x, z) end points: one horizontal segment
    /// from `x0` to `x1` for a level ground.
    pub fn segments(&self, x0: f64, x1: f64) -> Vec<[[f64; 2]; 2]> {
        match self {
            Ground::Level(z) => vec![[[x0, *z], [x1, *z]]],
            Ground::Profile(p) => p.windows(2).map(|w| [w[0], w[1]]).collect(),
        }
    }

    /// m, the ground's height at `x`, linear between profile points.
    pub fn height_at(&self, x: f64) -> f64 {
        match self {
            Ground::Level(z) => *z,
            Ground::Profile(p) => {
                let k = p.partition_point(|q| q[0] <= x).clamp(1, p.len() - 1);
                let ([xa, za], [xb, zb]) = (p[k - 1], p[k]);
                za + (zb - za) * (x - xa) / (xb - xa)
            }
        }
    }
}

/// The required clearances, m.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Clearance {
    pub phase_to_ground: Option<f64>,
    pub phase_to_phase: Option<f64>,
    pub phase_to_shield: Option<f64>,
}

fn invalid(label: &str, key: &str, reason: String) -> CaseError {
    CaseError::Invalid {
        path: label.to_string(),
        key: key.into(),
        reason,
    }
}

/// Validates `[ground]` for a section whose supports span `x_range` (m).
///
/// # Errors
/// [`CaseError::Invalid`] naming `ground.height` or `ground.profile`.
pub fn ground(table: &GroundTable, x_range: (f64, f64), label: &str) -> Result<Ground, CaseError> {
    match (table.height, &table.profile) {
        (Some(_), Some(_)) => Err(invalid(
            label,
            "ground",
            "give `height` or `profile`, not both".into(),
        )),
        (None, None) => Err(invalid(
            label,
            "ground",
            "missing: `height` (m, a level ground) or `profile` ([[x, z], ...] in m)".into(),
        )),
        (Some(z), None) if z.is_finite() => Ok(Ground::Level(z)),
        (Some(z), None) => Err(invalid(
            label,
            "ground.height",
            format!("must be finite, got {z}"),
        )),
        (None, Some(p)) => {
            let key = "ground.profile";
            if p.len() < 2 {
                return Err(invalid(
                    label,
                    key,
                    "needs at least two [x, z] points".into(),
                ));
            }
            if let Some(k) = p
                .iter()
                .position(|q| !(q[0].is_finite() && q[1].is_finite()))
            {
                return Err(invalid(
                    label,
                    &format!("{key}[{}]", k + 1),
                    format!("must be finite, got {:?}", p[k]),
                ));
            }
            if let Some(k) = p.windows(2).position(|w| w[1][0] <= w[0][0]) {
                return Err(invalid(
                    label,
                    &format!("{key}[{}]", k + 2),
                    format!(
                        "x must increase along the profile: {} m follows {} m",
                        p[k + 1][0],
                        p[k][0]
                    ),
                ));
            }
            let (first, last) = (p[0][0], p[p.len() - 1][0]);
            if first > x_range.0 || last < x_range.1 {
                return Err(invalid(
                    label,
                    key,
                    format!(
                        "covers x = {first} .. {last} m; it must cover the supports, x = {} .. {} m",
                        x_range.0, x_range.1
                    ),
                ));
            }
            Ok(Ground::Profile(p.clone()))
        }
    }
}

/// Validates `[clearance]`; `has_ground` tells whether the case has a
/// `[ground]` to measure `phase_to_ground` from. Whether the line has the
/// wires `phase_to_phase` and `phase_to_shield` need is
/// [`super::line::Line`]'s check.
///
/// # Errors
/// [`CaseError::Invalid`] naming `clearance.phase_to_ground` (or the other
/// keys).
pub fn clearance(
    table: &ClearanceTable,
    has_ground: bool,
    label: &str,
) -> Result<Clearance, CaseError> {
    for (name, value) in [
        ("phase_to_ground", table.phase_to_ground),
        ("phase_to_phase", table.phase_to_phase),
        ("phase_to_shield", table.phase_to_shield),
    ] {
        if let Some(d) = value.filter(|d| !(d.is_finite() && *d > 0.0)) {
            return Err(invalid(
                label,
                &format!("clearance.{name}"),
                format!("must be positive and finite, got {d}"),
            ));
        }
    }
    if table.phase_to_ground.is_some() && !has_ground {
        return Err(invalid(
            label,
            "clearance.phase_to_ground",
            "a clearance to the ground needs a [ground] table (height or profile)".into(),
        ));
    }
    Ok(Clearance {
        phase_to_ground: table.phase_to_ground,
        phase_to_phase: table.phase_to_phase,
        phase_to_shield: table.phase_to_shield,
    })
}
