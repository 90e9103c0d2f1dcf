//! A bundle as its subconductors (issue 24, docs/bundles.md § The two
//! formulations): `[conductor] bundle = { ..., model = "subconductors" }`
//! makes the case a line of n wires, one per subconductor, each a single
//! conductor (the case's `[conductor]`, `[ice]`, `[tension]` and twist keys,
//! which describe one subconductor) hung from its own place in the bundle's
//! polygon at every tower, and the spacers of `[spacers]` and `[[spacer]]`
//! as elements joining them ([`crate::element::bundle_spacer`]).
//!
//! Subconductor s (0-based) hangs at r (cos c_s, sin c_s) in (y, z) from the
//! bundle's attachment point, c_s = orientation + 2π s / n, as in the
//! equivalent model ([`super::Bundle::direction`]). With `[aero]
//! subconductor_tables` it reads its own table. Without wind the spacers
//! carry no static load (identical catenaries, offset; their weight is left
//! out of the statics, as an interphase spacer's).
//!
//! In wind the subconductors' own loads differ and the spacers hold them
//! together: their statics are solved on the joined line
//! (`crate::load::bundle_statics`), not wire by wire.
//!
//! Refused for now, naming the key: suspension towers (the bundle's yoke
//! and string are not modelled: every support a dead-end), the devices
//! placed on "the" conductor (`[[point_mass]]`, `[[damper]]`,
//! `[[pendulum]]`, `[[torsional_damper]]`, `[[monitor]]`, `[[spoiler]]`),
//! and the commands other than `gallop static`, `gallop modes` and `gallop
//! stability` ([`super::Section`] refuses the model).

use super::bundle::BundleModel;
use super::case::{CaseFile, SupportKindName};
use super::line::{Line, Wire, WireKind};
use super::Section;
use crate::error::CaseError;
use serde::Deserialize;

/// `[spacers]`: spacers evenly along every span.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpacersTable {
    /// m along the line (x) between spacers, the first `every` from each
    /// span's left tower; none when absent (then `[[spacer]]` places them).
    pub every: Option<f64>,
    /// kg, each spacer's mass (also of a `[[spacer]]` without its own);
    /// 0 when absent.
    #[serde(default)]
    pub mass: f64,
}

/// One `[[spacer]]`: a spacer at a given place.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpacerTable {
    /// 1-based span.
    pub span: i64,
    /// Fraction (0 < p < 1) of the span along x from its left tower.
    pub position: f64,
    /// kg; `[spacers] mass` (or 0) when absent.
    pub mass: Option<f64>,
}

/// One validated spacer of a bundle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BundleSpacer {
    /// 0-based span.
    pub span: usize,
    /// Fraction (0 < p < 1) of the span along x from its left tower.
    pub position: f64,
    /// kg, the whole spacer, lumped at its n clamps.
    pub mass: f64,
}

/// What joins the subconductor lines of a bundle.
#[derive(Debug, Clone, PartialEq)]
pub struct SubconductorBundle {
    /// n, the subconductors (the line's wires, in the bundle's numbering).
    pub count: usize,
    /// m, their distance from the bundle's axis.
    pub radius: f64,
    /// The spacers, by span and position.
    pub spacers: Vec<BundleSpacer>,
}

fn invalid(label: &str, key: impl Into<String>, reason: impl Into<String>) -> CaseError {
    CaseError::Invalid {
        path: label.to_string(),
        key: key.into(),
        reason: reason.into(),
    }
}

/// Whether the case asks for the subconductor model.
pub fn wanted(case: &CaseFile) -> bool {
    (case.conductor.bundle.as_ref()).is_some_and(|b| b.model == BundleModel::Subconductors)
}

/// The spacers of `case` on spans of `lengths` (m along x); `label` names
/// the case.
///
/// # Errors
/// [`CaseError::Invalid`] naming `spacers.every`, `spacers.mass` or
/// `spacer[k].<key>`.
pub fn spacers(
    case: &CaseFile,
    lengths: &[f64],
    label: &str,
) -> Result<Vec<BundleSpacer>, CaseError> {
    let mass_ok = |m: f64| m.is_finite() && m >= 0.0;
    let shared_mass = case.spacers.as_ref().map_or(0.0, |t| t.mass);
    if !mass_ok(shared_mass) {
        return Err(invalid(
            label,
            "spacers.mass",
            format!("must be finite and not negative (kg), got {shared_mass}"),
        ));
    }
    let mut placed = Vec::new();
    if let Some(every) = case.spacers.as_ref().and_then(|t| t.every) {
        if !(every.is_finite() && every > 0.0) {
            return Err(invalid(
                label,
                "spacers.every",
                format!("must be a positive distance (m along the line), got {every}"),
            ));
        }
        for (span, &length) in lengths.iter().enumerate() {
            // The towers hold the subconductors themselves: a spacer within
            // round-off of one is left out.
            let count = ((length / every) * (1.0 - 1e-12)).floor() as usize;
            placed.extend((1..=count).map(|k| BundleSpacer {
                span,
                position: k as f64 * every / length,
                mass: shared_mass,
            }));
        }
    }
    for (k, t) in case.spacer_list.iter().enumerate() {
        let at = |name: &str| format!("spacer[{}].{name}", k + 1);
        let span =
            super::span_index(t.span, lengths.len()).map_err(|r| invalid(label, at("span"), r))?;
        if !(t.position.is_finite() && t.position > 0.0 && t.position < 1.0) {
            return Err(invalid(
                label,
                at("position"),
                format!(
                    "must be a fraction of the span strictly between 0 and 1 (the towers \
                     excluded), got {}",
                    t.position
                ),
            ));
        }
        let mass = t.mass.unwrap_or(shared_mass);
        if !mass_ok(mass) {
            return Err(invalid(
                label,
                at("mass"),
                format!("must be finite and not negative (kg), got {mass}"),
            ));
        }
        placed.push(BundleSpacer {
            span,
            position: t.position,
            mass,
        });
    }
    placed.sort_by(|a, b| {
        (a.span, a.position)
            .partial_cmp(&(b.span, b.position))
            .expect("finite")
    });
    Ok(placed)
}

/// The keys the subconductor model refuses for now.
fn refused(case: &CaseFile, label: &str) -> Result<(), CaseError> {
    let not_yet = "not yet with bundle model = \"subconductors\" (it would have to name its \
                   subconductor); the equivalent model takes it";
    for (key, given) in case.device_keys() {
        if given {
            return Err(invalid(label, key, not_yet));
        }
    }
    if let Some(i) = (case.supports.iter()).position(|s| s.kind == SupportKindName::Suspension) {
        return Err(invalid(
            label,
            format!("support[{}].kind", i + 1),
            "a suspension tower is not yet in bundle model = \"subconductors\" (the bundle's \
             yoke and string are not modelled): every support must be a dead-end",
        ));
    }
    if case.spacers.is_none() && case.spacer_list.is_empty() {
        return Err(invalid(
            label,
            "spacers",
            "missing: bundle model = \"subconductors\" joins its subconductors by spacers only; \
             give [spacers] every (m) or [[spacer]] tables",
        ));
    }
    Ok(())
}

/// The line of a bundle case whose `model` is `"subconductors"`: the bundle
/// validated as the equivalent model validates it (the same keys, the same
/// errors), then one wire per subconductor and the spacers.
///
/// # Errors
/// [`CaseError`] naming the key.
pub fn line(case: CaseFile, text: &str, label: &str) -> Result<Line, CaseError> {
    refused(&case, label)?;
    let mut equivalent = case.clone();
    equivalent.spacers = None;
    equivalent.spacer_list.clear();
    if let Some(b) = equivalent.conductor.bundle.as_mut() {
        b.model = BundleModel::Equivalent;
    }
    let whole = Section::from_case(equivalent, text, label)?;
    let bundle = whole.bundle.as_ref().expect("a bundle case");
    let lengths: Vec<f64> = (whole.supports.windows(2))
        .map(|s| s[1].x - s[0].x)
        .collect();
    let spacers = spacers(&case, &lengths, label)?;
    let written = case
        .aero
        .as_ref()
        .and_then(|a| a.subconductor_tables.clone());
    let wires = (0..bundle.count)
        .map(|s| {
            let mut c = case.clone();
            c.conductor.bundle = None;
            c.spacers = None;
            c.spacer_list.clear();
            let (sin, cos) = bundle.direction(s, bundle.ice_angle).sin_cos();
            for support in &mut c.supports {
                support.y = Some(support.y.unwrap_or(0.0) + bundle.radius * cos);
                support.z = support.z.map(|z| z + bundle.radius * sin);
            }
            if let (Some(aero), Some(files)) = (c.aero.as_mut(), &written) {
                aero.subconductor_tables = None;
                aero.table = Some(files[s].clone());
            }
            let mut section = Section::from_case(c, text, label)?;
            section.ground = None;
            section.clearance = Default::default();
            Ok(Wire {
                name: format!("sub{}", s + 1),
                kind: WireKind::Phase,
                section,
            })
        })
        .collect::<Result<Vec<_>, CaseError>>()?;
    Ok(Line {
        title: whole.title.clone(),
        wires,
        ground: whole.ground.clone(),
        clearance: whole.clearance,
        spacers: Vec::new(),
        multi: true,
        bundle: Some(SubconductorBundle {
            count: bundle.count,
            radius: bundle.radius,
            spacers,
        }),
    })
}

/// Checks `[spacers]` and `[[spacer]]` in a case read as one section (of
/// supports `lengths` apart along x): they belong to a bundle; the
/// equivalent model takes them massless (its section is rigid everywhere,
/// the limit of close spacers: their places do not enter it); the
/// subconductor model is refused there (read as a line, [`line`]).
///
/// # Errors
/// [`CaseError::Invalid`] naming `spacers`, `spacer`, `spacers.mass`,
/// `spacer[k].mass` or `conductor.bundle.model`.
pub fn check_section(
    case: &CaseFile,
    model: Option<BundleModel>,
    lengths: &[f64],
    label: &str,
) -> Result<(), CaseError> {
    let given = case.spacers.is_some() || !case.spacer_list.is_empty();
    match model {
        None if given => {
            let key = if case.spacers.is_some() {
                "spacers"
            } else {
                "spacer"
            };
            Err(invalid(
                label,
                key,
                "spacers join the subconductors of a bundle: give [conductor] bundle",
            ))
        }
        None => Ok(()),
        Some(BundleModel::Subconductors) => Err(invalid(
            label,
            "conductor.bundle.model",
            "\"subconductors\": `gallop static`, `gallop modes` and `gallop stability` read it; \
             this command takes the equivalent bundle only for now (model = \"equivalent\")",
        )),
        Some(BundleModel::Equivalent) => {
            spacers(case, lengths, label)?;
            let not_yet = "a spacer's mass is not yet in the equivalent bundle (its section is \
                           rigid everywhere, spacers implied and massless); bundle model = \
                           \"subconductors\" places spacers as elements with their mass";
            if case.spacers.as_ref().is_some_and(|t| t.mass > 0.0) {
                return Err(invalid(label, "spacers.mass", not_yet));
            }
            match (case.spacer_list.iter()).position(|t| t.mass.is_some_and(|m| m > 0.0)) {
                Some(k) => Err(invalid(label, format!("spacer[{}].mass", k + 1), not_yet)),
                None => Ok(()),
            }
        }
    }
}
