//! Interphase spacers (issue 23): insulating rods between two phases of a
//! line, from `[[interphase_spacer]]`.
//!
//! A spacer names two wires of the line, a span and a position (fraction
//! of the span along x from its left tower, the same on both wires, which
//! hang from the same towers). It is an axial link along the rod, the line
//! between its two attachment points at the static state, of axial
//! stiffness `stiffness` (N/m) or `"rigid"`, with its own `mass` (kg),
//! lumped half at each end. Installed at the static state, it carries no
//! static load: the wires' statics do not see it (its weight included;
//! docs/phases.md).

use crate::error::CaseError;
use serde::Deserialize;

/// How stiff a spacer's rod is along its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RodStiffness {
    /// N/m.
    Elastic(f64),
    /// Inextensible: realised as a penalty many orders stiffer than the
    /// conductor at the attachment ([`crate::element::interphase_spacer`]).
    Rigid,
}

/// One validated interphase spacer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InterphaseSpacer {
    /// The two wires it joins, indices into [`super::line::Line::wires`].
    pub wires: [usize; 2],
    /// 0-based span.
    pub span: usize,
    /// Fraction (0 < p < 1) of the span's length along the line (x) from its
    /// left support.
    pub position: f64,
    pub stiffness: RodStiffness,
    /// kg, the rod's mass, half at each end.
    pub mass: f64,
}

/// `stiffness = 2.0e5` (N/m) or `stiffness = "rigid"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum StiffnessKey {
    Value(f64),
    Word(String),
}

/// One `[[interphase_spacer]]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InterphaseSpacerTable {
    /// The names of the two phases it joins (`[[phase]] name`).
    pub phases: Vec<String>,
    /// 1-based span.
    pub span: i64,
    /// Fraction (0 < p < 1) of the span along x from its left support.
    pub position: f64,
    /// N/m along the rod, or `"rigid"`.
    pub stiffness: StiffnessKey,
    /// kg.
    pub mass: f64,
}

/// Validates the `tables` of a line whose wires are named `names` (with
/// `shield[i]` true for a shield wire) on `span_count` spans; `label`
/// names the case in messages.
///
/// # Errors
/// [`CaseError::Invalid`] naming `interphase_spacer[k].<key>`.
pub fn validate(
    tables: &[InterphaseSpacerTable],
    names: &[&str],
    shield: &[bool],
    span_count: usize,
    label: &str,
) -> Result<Vec<InterphaseSpacer>, CaseError> {
    tables
        .iter()
        .enumerate()
        .map(|(k, t)| {
            let invalid = |name: &str, reason: String| CaseError::Invalid {
                path: label.to_string(),
                key: format!("interphase_spacer[{}].{name}", k + 1),
                reason,
            };
            let [a, b] = t.phases.as_slice() else {
                return Err(invalid(
                    "phases",
                    format!("must name two phases, got {}", t.phases.len()),
                ));
            };
            let wire = |name: &String| -> Result<usize, CaseError> {
                let i = names
                    .iter()
                    .position(|n| *n == name.trim())
                    .ok_or_else(|| {
                        invalid(
                            "phases",
                            format!("`{name}` is not a [[phase]] name (the line has {names:?})"),
                        )
                    })?;
                if shield[i] {
                    return Err(invalid(
                        "phases",
                        format!("`{name}` is a shield wire: an interphase spacer joins phases"),
                    ));
                }
                Ok(i)
            };
            let wires = [wire(a)?, wire(b)?];
            if wires[0] == wires[1] {
                return Err(invalid(
                    "phases",
                    format!("names `{a}` twice: a spacer joins two phases"),
                ));
            }
            let span = super::span_index(t.span, span_count).map_err(|r| invalid("span", r))?;
            if !(t.position.is_finite() && t.position > 0.0 && t.position < 1.0) {
                return Err(invalid(
                    "position",
                    format!(
                        "must be a fraction of the span strictly between 0 and 1 (the towers \
                         excluded), got {}",
                        t.position
                    ),
                ));
            }
            let stiffness = match &t.stiffness {
                StiffnessKey::Value(k) if k.is_finite() && *k > 0.0 => RodStiffness::Elastic(*k),
                StiffnessKey::Word(w) if w == "rigid" => RodStiffness::Rigid,
                StiffnessKey::Value(k) => {
                    return Err(invalid(
                        "stiffness",
                        format!("must be positive and finite (N/m) or \"rigid\", got {k}"),
                    ))
                }
                StiffnessKey::Word(w) => {
                    return Err(invalid(
                        "stiffness",
                        format!("must be a number (N/m) or \"rigid\", got \"{w}\""),
                    ))
                }
            };
            if !(t.mass.is_finite() && t.mass >= 0.0) {
                return Err(invalid(
                    "mass",
                    format!("must be finite and not negative (kg), got {}", t.mass),
                ));
            }
            Ok(InterphaseSpacer {
                wires,
                span,
                position: t.position,
                stiffness,
                mass: t.mass,
            })
        })
        .collect()
}
