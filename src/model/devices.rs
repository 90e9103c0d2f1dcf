//! `[[point_mass]]` and `[[damper]]`: devices fixed at a point of a span
//! (aircraft warning markers, detuning weights, dashpots to ground), and the
//! twist's devices `[[pendulum]]` and `[[torsional_damper]]` (issue 24),
//! validated. The keys, units and axes are in `docs/case-format.md`.

use super::case::{DamperTable, PointMassTable};
use crate::error::CaseError;
use serde::Deserialize;

/// A concentrated mass on a span, from `[[point_mass]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass {
    /// 0-based span.
    pub span: usize,
    /// Fraction (0 < p < 1) of the span's length along the line (x) from
    /// its left support.
    pub position: f64,
    /// kg.
    pub mass: f64,
}

/// A viscous dashpot from a point of a span to ground, from `[[damper]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damper {
    /// 0-based span.
    pub span: usize,
    /// Fraction (0 < p < 1) of the span's length along the line (x) from
    /// its left support.
    pub position: f64,
    /// N s/m, along the span's in-plane direction (the chord normal in the
    /// plane of chord and load: vertical for a level span without wind).
    pub c_in_plane: f64,
    /// N s/m, along the normal of the span's plane (+y without wind).
    pub c_out_of_plane: f64,
}

/// Builds the errors of one array of tables, entries counted from 1.
struct Entries<'a> {
    label: &'a str,
    table: &'static str,
    span_count: usize,
}

impl Entries<'_> {
    fn invalid(&self, k: usize, name: &str, reason: String) -> CaseError {
        CaseError::Invalid {
            path: self.label.to_string(),
            key: format!("{}[{}].{name}", self.table, k + 1),
            reason,
        }
    }

    /// The 0-based span of the 1-based `span`.
    fn span(&self, k: usize, span: i64) -> Result<usize, CaseError> {
        super::span_index(span, self.span_count).map_err(|r| self.invalid(k, "span", r))
    }

    /// A position strictly inside the span: at a support the device would
    /// act on the tower, not the conductor.
    fn position(&self, k: usize, position: f64) -> Result<f64, CaseError> {
        if position.is_finite() && position > 0.0 && position < 1.0 {
            Ok(position)
        } else {
            Err(self.invalid(
                k,
                "position",
                format!(
                    "must be a fraction of the span strictly between 0 and 1 (the supports \
                     excluded), got {position}"
                ),
            ))
        }
    }

    /// A finite coefficient ≥ 0 (N s/m).
    fn coefficient(&self, k: usize, name: &str, c: f64) -> Result<f64, CaseError> {
        if c.is_finite() && c >= 0.0 {
            Ok(c)
        } else {
            Err(self.invalid(
                k,
                name,
                format!("must be finite and not negative (N s/m), got {c}"),
            ))
        }
    }
}

/// Validates every `[[point_mass]]` of a section of `span_count` spans;
/// `label` names the case in messages.
///
/// # Errors
/// [`CaseError::Invalid`] naming `point_mass[k].span`, `.position` or `.mass`.
pub fn point_masses(
    tables: &[PointMassTable],
    span_count: usize,
    label: &str,
) -> Result<Vec<PointMass>, CaseError> {
    let entries = Entries {
        label,
        table: "point_mass",
        span_count,
    };
    (tables.iter().enumerate())
        .map(|(k, t)| {
            let span = entries.span(k, t.span)?;
            let position = entries.position(k, t.position)?;
            if !(t.mass.is_finite() && t.mass > 0.0) {
                return Err(entries.invalid(
                    k,
                    "mass",
                    format!("must be positive and finite (kg), got {}", t.mass),
                ));
            }
            Ok(PointMass {
                span,
                position,
                mass: t.mass,
            })
        })
        .collect()
}

/// Validates every `[[damper]]` of a section of `span_count` spans;
/// `label` names the case in messages.
///
/// # Errors
/// [`CaseError::Invalid`] naming `damper[k].span`, `.position`,
/// `.c_in_plane` or `.c_out_of_plane` (both zero: a damper that does nothing
/// is more likely a typing error).
pub fn dampers(
    tables: &[DamperTable],
    span_count: usize,
    label: &str,
) -> Result<Vec<Damper>, CaseError> {
    let entries = Entries {
        label,
        table: "damper",
        span_count,
    };
    (tables.iter().enumerate())
        .map(|(k, t)| {
            let span = entries.span(k, t.span)?;
            let position = entries.position(k, t.position)?;
            let c_in_plane = entries.coefficient(k, "c_in_plane", t.c_in_plane)?;
            let c_out_of_plane = entries.coefficient(k, "c_out_of_plane", t.c_out_of_plane)?;
            if c_in_plane == 0.0 && c_out_of_plane == 0.0 {
                return Err(entries.invalid(
                    k,
                    "c_in_plane",
                    "and c_out_of_plane are both zero: give the damper a coefficient (N s/m) \
                     or remove it"
                        .into(),
                ));
            }
            Ok(Damper {
                span,
                position,
                c_in_plane,
                c_out_of_plane,
            })
        })
        .collect()
}

/// One `[[pendulum]]` as written: a detuning pendulum on a span.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PendulumTable {
    /// 1-based span.
    pub span: i64,
    /// Fraction (0 < p < 1) of the span's length along the line (x).
    pub position: f64,
    /// kg, the pendulum's mass.
    pub mass: f64,
    /// m, from the conductor's (bundle's) axis to the mass centre.
    pub arm: f64,
    /// degrees, the arm's direction at the static state, counter-clockwise
    /// from +y (towards +z): −90 hangs straight down.
    pub angle_deg: f64,
}

/// One `[[torsional_damper]]` as written: a rotational dashpot on the twist.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorsionalDamperTable {
    /// 1-based span.
    pub span: i64,
    /// Fraction (0 < p < 1) of the span's length along the line (x).
    pub position: f64,
    /// N·m·s/rad, to a fixed frame.
    pub c: f64,
}

/// A detuning pendulum, from `[[pendulum]]`: a mass on a rigid, massless
/// arm clamped to the conductor at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetuningPendulum {
    /// 0-based span.
    pub span: usize,
    /// Fraction (0 < p < 1) of the span's length along the line (x).
    pub position: f64,
    /// kg.
    pub mass: f64,
    /// m, axis to mass centre.
    pub arm: f64,
    /// rad, γ: the arm's direction at the static state, counter-clockwise
    /// from +y.
    pub angle: f64,
}

/// A rotational dashpot from the twist at a point of a span to a fixed
/// frame, from `[[torsional_damper]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionalDamper {
    /// 0-based span.
    pub span: usize,
    /// Fraction (0 < p < 1) of the span's length along the line (x).
    pub position: f64,
    /// N·m·s/rad.
    pub coefficient: f64,
}

impl Entries<'_> {
    /// A positive, finite `value` of `unit`.
    fn positive(&self, k: usize, name: &str, value: f64, unit: &str) -> Result<f64, CaseError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(
                k,
                name,
                format!("must be positive and finite ({unit}), got {value}"),
            ))
        }
    }

    /// The first entry's error when the twist is off: these devices act on
    /// it.
    fn needs_twist(&self, count: usize, torsion: bool) -> Result<(), CaseError> {
        if count == 0 || torsion {
            return Ok(());
        }
        Err(CaseError::Invalid {
            path: self.label.to_string(),
            key: format!("{}[1]", self.table),
            reason: "acts on the twist, and torsion is off: conductor.torsional_stiffness (GJ, \
                     N m^2/rad) switches the twist DOF on"
                .into(),
        })
    }
}

/// Validates every `[[pendulum]]` of a section of `span_count` spans;
/// `torsion` tells whether the twist DOF is on; `label` names the case.
///
/// # Errors
/// [`CaseError::Invalid`] naming `pendulum[k].span`, `.position`, `.mass`,
/// `.arm` or `.angle_deg`, or `pendulum[1]` without torsion.
pub fn pendulums(
    tables: &[PendulumTable],
    span_count: usize,
    torsion: bool,
    label: &str,
) -> Result<Vec<DetuningPendulum>, CaseError> {
    let entries = Entries {
        label,
        table: "pendulum",
        span_count,
    };
    entries.needs_twist(tables.len(), torsion)?;
    (tables.iter().enumerate())
        .map(|(k, t)| {
            if !t.angle_deg.is_finite() {
                return Err(entries.invalid(
                    k,
                    "angle_deg",
                    format!("must be finite, got {}", t.angle_deg),
                ));
            }
            Ok(DetuningPendulum {
                span: entries.span(k, t.span)?,
                position: entries.position(k, t.position)?,
                mass: entries.positive(k, "mass", t.mass, "kg")?,
                arm: entries.positive(k, "arm", t.arm, "m")?,
                angle: t.angle_deg.to_radians(),
            })
        })
        .collect()
}

/// Validates every `[[torsional_damper]]` of a section of `span_count`
/// spans; `torsion` tells whether the twist DOF is on; `label` names the
/// case.
///
/// # Errors
/// [`CaseError::Invalid`] naming `torsional_damper[k].span`, `.position` or
/// `.c`, or `torsional_damper[1]` without torsion.
pub fn torsional_dampers(
    tables: &[TorsionalDamperTable],
    span_count: usize,
    torsion: bool,
    label: &str,
) -> Result<Vec<TorsionalDamper>, CaseError> {
    let entries = Entries {
        label,
        table: "torsional_damper",
        span_count,
    };
    entries.needs_twist(tables.len(), torsion)?;
    (tables.iter().enumerate())
        .map(|(k, t)| {
            Ok(TorsionalDamper {
                span: entries.span(k, t.span)?,
                position: entries.position(k, t.position)?,
                coefficient: entries.positive(k, "c", t.c, "N m s/rad")?,
            })
        })
        .collect()
}
