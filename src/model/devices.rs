//! `[[point_mass]]` and `[[damper]]`: devices fixed at a point of a span
//! (aircraft warning markers, detuning weights, dashpots to ground),
//! validated. The keys, units and axes are in `docs/case-format.md`.

use super::case::{DamperTable, PointMassTable};
use crate::error::CaseError;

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
