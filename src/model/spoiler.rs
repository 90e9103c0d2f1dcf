//! `[[spoiler]]`: airflow spoilers (issue 24), stretches of a span whose
//! conductor carries its own coefficient table, validated. The keys, units
//! and the model are in `docs/case-format.md` and docs/bundles.md
//! § Airflow spoilers.

use crate::aero::{AeroTable, Coefficients, Interpolation};
use crate::error::CaseError;
use serde::Deserialize;

/// One `[[spoiler]]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpoilerTable {
    /// 1-based span.
    pub span: i64,
    /// Fraction (0 ≤ from < to ≤ 1) of the span's length along the line
    /// (x) where the stretch starts.
    pub from: f64,
    /// Fraction of the span's length along the line where it ends.
    pub to: f64,
    /// The stretch's coefficients: a table file (relative to the case's
    /// folder), or inline keys as `[aero]` takes them.
    pub aero: SpoilerAero,
}

/// `spoiler.aero`: a file name, or an inline table.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum SpoilerAero {
    File(String),
    Inline(AeroTable),
}

/// An airflow spoiler, from `[[spoiler]]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Spoiler {
    /// 0-based span.
    pub span: usize,
    /// Fractions of the span's length along the line (x), from < to.
    pub from: f64,
    pub to: f64,
    /// The stretch's coefficients against the angle of attack, referred to
    /// the span's reference diameter.
    pub coefficients: Coefficients,
}

/// What the rest of the case says about where spoilers apply.
#[derive(Debug, Clone, Copy)]
pub struct SpoilerContext {
    pub span_count: usize,
    pub elements_per_span: usize,
    /// Whether the case has `[aero]` (the rest of each span's table).
    pub aero: bool,
    /// Whether the twist DOF is on.
    pub torsion: bool,
    /// Whether the case is a bundle.
    pub bundle: bool,
    /// Whether `solver.geometry = "nonlinear"`.
    pub nonlinear: bool,
}

/// Validates every `[[spoiler]]`; `label` names the case (its path, which
/// table files are resolved against).
///
/// # Errors
/// [`CaseError::Invalid`] naming `spoiler[k].span`, `.from`, `.to`,
/// `.aero…`, or `spoiler[1]` where spoilers are not yet modelled (with the
/// twist DOF, on a bundle, in the nonlinear geometry) or without `[aero]`.
pub fn spoilers(
    tables: &[SpoilerTable],
    context: SpoilerContext,
    label: &str,
) -> Result<Vec<Spoiler>, CaseError> {
    let invalid = |key: String, reason: String| CaseError::Invalid {
        path: label.to_string(),
        key,
        reason,
    };
    if tables.is_empty() {
        return Ok(Vec::new());
    }
    let refused = [
        (
            !context.aero,
            "needs [aero]: the table of the rest of the span",
        ),
        (
            context.torsion,
            "not yet with the twist DOF (conductor.torsional_stiffness): the twist path of the \
             aerodynamic load reads one table per span",
        ),
        (
            context.bundle,
            "not yet on a bundle (conductor.bundle): its subconductors have their own tables",
        ),
        (
            context.nonlinear,
            "not yet in solver.geometry = \"nonlinear\"",
        ),
    ];
    if let Some((_, reason)) = refused.iter().find(|(given, _)| *given) {
        return Err(invalid("spoiler[1]".into(), (*reason).into()));
    }
    let element = 1.0 / context.elements_per_span as f64;
    let mut spoilers = Vec::with_capacity(tables.len());
    for (k, t) in tables.iter().enumerate() {
        let key = |name: &str| format!("spoiler[{}].{name}", k + 1);
        let span = super::span_index(t.span, context.span_count)
            .map_err(|reason| invalid(key("span"), reason))?;
        if !(t.from.is_finite() && (0.0..1.0).contains(&t.from)) {
            return Err(invalid(
                key("from"),
                format!("must be a fraction of the span in [0, 1), got {}", t.from),
            ));
        }
        if !(t.to.is_finite() && t.to <= 1.0 && t.to - t.from >= element) {
            return Err(invalid(
                key("to"),
                format!(
                    "must be at most 1 and at least one element ({element}) beyond from = {}, \
                     got {}",
                    t.from, t.to
                ),
            ));
        }
        spoilers.push(Spoiler {
            span,
            from: t.from,
            to: t.to,
            coefficients: coefficients(&t.aero, &key("aero"), label)?,
        });
    }
    // Each stretch's edge nodes blend its table with the span's: two
    // stretches need an element between them.
    for (k, s) in spoilers.iter().enumerate() {
        let clash = (spoilers.iter().take(k))
            .find(|o| o.span == s.span && s.from < o.to + element && o.from < s.to + element);
        if let Some(other) = clash {
            return Err(invalid(
                format!("spoiler[{}].from", k + 1),
                format!(
                    "overlaps or touches the spoiler from {} to {} on the same span: leave at \
                     least one element ({element}) between stretches",
                    other.from, other.to
                ),
            ));
        }
    }
    Ok(spoilers)
}

/// The coefficients of `spoiler[k].aero` (`key`), a file or inline.
fn coefficients(aero: &SpoilerAero, key: &str, label: &str) -> Result<Coefficients, CaseError> {
    let rename = |e: CaseError| match e {
        CaseError::Invalid {
            path,
            key: k,
            reason,
        } if path == label => CaseError::Invalid {
            path,
            key: format!("{key}.{}", k.trim_start_matches("aero.")),
            reason,
        },
        other => other,
    };
    let unreadable = |e: CaseError| match e {
        CaseError::Read { path, source } => CaseError::Invalid {
            path: label.to_string(),
            key: key.to_string(),
            reason: format!("cannot read the coefficient table {path}: {source}"),
        },
        other => other,
    };
    match aero {
        SpoilerAero::File(file) => {
            let path = crate::aero::table::table_base(label).join(file);
            AeroTable::from_file_with(&path, Interpolation::Spline).map_err(unreadable)
        }
        SpoilerAero::Inline(table) => {
            let case_only = [
                ("rotation_radius", table.rotation_radius.is_some()),
                ("subconductor_tables", table.subconductor_tables.is_some()),
            ];
            if let Some((name, _)) = case_only.iter().find(|(_, given)| *given) {
                return Err(CaseError::Invalid {
                    path: label.to_string(),
                    key: format!("{key}.{name}"),
                    reason: "belongs to the case's [aero] table, not a spoiler's".into(),
                });
            }
            table.validate(label).map_err(rename)
        }
    }
}
