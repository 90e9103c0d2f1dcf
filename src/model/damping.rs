//! `[damping]`: which structural damping model a case asks for, validated.
//! The matrices are built from it in [`crate::assemble::damping`]; the
//! keys, units and defaults are in `docs/case-format.md`.

use super::case::DampingTable;
use crate::error::CaseError;

/// Fewest modes the modal model damps at the ratio when the case does not
/// say (`damping.modes`): the band of galloping modes of a few spans.
pub const MIN_DAMPED_MODES: usize = 20;

/// Most modes `damping.modes` may name (a mistyped count beyond it would
/// ask for a modal solve of hours).
pub const MAX_DAMPED_MODES: i64 = 10_000;

/// The damping model of a case (`damping.model`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "lowercase", tag = "model")]
pub enum DampingModel {
    /// Every one of the lowest `modes` modes gets exactly the ratio; above
    /// them the ratio grows as ζ ω / ω_N. `None`: all the modes the
    /// analysis computes, at least [`MIN_DAMPED_MODES`].
    Modal { modes: Option<usize> },
    /// C = α M + β K matched to the ratio at two frequencies (Hz).
    Rayleigh { anchors_hz: [f64; 2] },
}

impl Default for DampingModel {
    fn default() -> Self {
        Self::Modal { modes: None }
    }
}

impl DampingModel {
    /// How many of the lowest modes an analysis must damp at the ratio
    /// (0 for Rayleigh): `damping.modes`, else `computed` (all the modes the
    /// analysis computes) but at least
    /// [`MIN_DAMPED_MODES`], at most the `dofs`.
    ///
    /// # Errors
    /// [`CaseError::Invalid`] naming `damping.modes` if it asks for more
    /// modes than the model has DOFs; `label` names the case.
    pub fn damped_modes(
        &self,
        computed: usize,
        dofs: usize,
        label: &str,
    ) -> Result<usize, CaseError> {
        match *self {
            Self::Rayleigh { .. } => Ok(0),
            Self::Modal { modes: Some(m) } if m > dofs => Err(CaseError::Invalid {
                path: label.to_string(),
                key: "damping.modes".into(),
                reason: format!(
                    "{m} modes asked, but the model has only {dofs} degrees of freedom \
                     (raise mesh.elements_per_span or damp fewer modes)"
                ),
            }),
            Self::Modal { modes: Some(m) } => Ok(m),
            Self::Modal { modes: None } => Ok(computed.max(MIN_DAMPED_MODES).min(dofs)),
        }
    }
}

/// Validates `table` (all but `ratio`); `label` names the case in messages.
///
/// # Errors
/// [`CaseError::Invalid`] naming `damping.model`, `damping.modes` or
/// `damping.anchors_hz`.
pub fn validate(table: &DampingTable, label: &str) -> Result<DampingModel, CaseError> {
    let invalid = |key: &str, reason: String| CaseError::Invalid {
        path: label.to_string(),
        key: key.to_string(),
        reason,
    };
    match table.model.as_deref().unwrap_or("modal") {
        "modal" => {
            if table.anchors_hz.is_some() {
                return Err(invalid(
                    "damping.anchors_hz",
                    "applies only to model = \"rayleigh\" (the modal model damps every one \
                     of its modes at the ratio)"
                        .into(),
                ));
            }
            let modes = match table.modes {
                None => None,
                Some(m) if (1..=MAX_DAMPED_MODES).contains(&m) => Some(m as usize),
                Some(m) => {
                    return Err(invalid(
                        "damping.modes",
                        format!("must be an integer from 1 to {MAX_DAMPED_MODES}, got {m}"),
                    ))
                }
            };
            Ok(DampingModel::Modal { modes })
        }
        "rayleigh" => {
            if table.modes.is_some() {
                return Err(invalid(
                    "damping.modes",
                    "applies only to model = \"modal\" (Rayleigh damping is set by \
                     damping.anchors_hz)"
                        .into(),
                ));
            }
            let anchors = table.anchors_hz.as_deref().ok_or_else(|| {
                invalid(
                    "damping.anchors_hz",
                    "missing: model = \"rayleigh\" needs the two frequencies [f_a, f_b] (Hz) \
                     at which the ratio is matched"
                        .into(),
                )
            })?;
            match *anchors {
                [a, b] if a.is_finite() && b.is_finite() && a > 0.0 && a <= b => {
                    Ok(DampingModel::Rayleigh { anchors_hz: [a, b] })
                }
                _ => Err(invalid(
                    "damping.anchors_hz",
                    format!("must be two finite frequencies 0 < f_a <= f_b in Hz, got {anchors:?}"),
                )),
            }
        }
        other => Err(invalid(
            "damping.model",
            format!("must be \"modal\" or \"rayleigh\", got {other:?}"),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::{validate, DampingModel};
    use crate::model::case::DampingTable;

    fn table(model: Option<&str>, modes: Option<i64>, anchors: Option<Vec<f64>>) -> DampingTable {
        DampingTable {
            ratio: 0.005,
            model: model.map(str::to_string),
            modes,
            anchors_hz: anchors,
            torsion_ratio: None,
        }
    }

    fn key(t: DampingTable) -> String {
        match validate(&t, "case").unwrap_err() {
            crate::error::CaseError::Invalid { key, .. } => key,
            e => panic!("{e}"),
        }
    }

    #[test]
    fn the_keys_are_validated_and_named() {
        assert_eq!(
            validate(&table(None, None, None), "case").unwrap(),
            DampingModel::Modal { modes: None }
        );
        assert_eq!(
            validate(&table(Some("modal"), Some(30), None), "case").unwrap(),
            DampingModel::Modal { modes: Some(30) }
        );
        assert_eq!(
            validate(&table(Some("rayleigh"), None, Some(vec![0.1, 0.7])), "case").unwrap(),
            DampingModel::Rayleigh {
                anchors_hz: [0.1, 0.7]
            }
        );
        assert_eq!(key(table(Some("viscous"), None, None)), "damping.model");
        assert_eq!(key(table(None, Some(0), None)), "damping.modes");
        assert_eq!(
            key(table(None, None, Some(vec![0.1, 0.2]))),
            "damping.anchors_hz"
        );
        assert_eq!(
            key(table(Some("rayleigh"), None, None)),
            "damping.anchors_hz"
        );
        assert_eq!(
            key(table(Some("rayleigh"), Some(3), Some(vec![0.1, 0.2]))),
            "damping.modes"
        );
        for bad in [
            vec![0.2, 0.1],
            vec![0.0, 0.1],
            vec![0.1],
            vec![0.1, f64::NAN],
        ] {
            assert_eq!(
                key(table(Some("rayleigh"), None, Some(bad))),
                "damping.anchors_hz"
            );
        }
    }
}
