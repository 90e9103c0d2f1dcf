//! The twist of the conductor about the line (issue 21): the case keys that
//! switch it on and describe it, validated. `[conductor]
//! torsional_stiffness` (GJ) switches the twist DOF on; every other torsion
//! key is refused without it. Keys, units and defaults: docs/case-format.md;
//! the physics: docs/torsion.md.

use super::case::{CaseFile, SupportKindName};
use super::{Conductor, Ice};
use crate::error::CaseError;
use serde::Deserialize;

/// `[[support]] twist` as written: `"continuous"`, `"fixed"` or a spring
/// stiffness (N·m/rad).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum TwistKey {
    Name(String),
    Spring(f64),
}

/// How a support holds the conductor's twist.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TwistHold {
    /// No twist: a dead-end, or a clamp with `twist = "fixed"`.
    Held,
    /// The twist runs on through the clamp unrestrained (the default at a
    /// suspension clamp, docs/torsion.md "Supports").
    Continuous,
    /// The clamp restrains the twist with a spring, N·m/rad.
    Spring(f64),
}

/// The torsion data of a section.
#[derive(Debug, Clone, PartialEq)]
pub struct Torsion {
    /// N·m²/rad, GJ of the conductor.
    pub stiffness: f64,
    /// kg·m²/m, the bare conductor's polar inertia about its axis.
    pub polar_inertia: f64,
    /// kg·m²/m, the ice's polar inertia about its own mass centre.
    pub ice_polar_inertia: f64,
    /// m, offset e of the ice's mass centre from the axis.
    pub eccentricity: f64,
    /// rad, ψ₀: direction of that offset counter-clockwise from +y (towards
    /// +z), at the untwisted state.
    pub eccentricity_angle: f64,
    /// Per support, how it holds the twist.
    pub holds: Vec<TwistHold>,
    /// Fraction of critical damping of the torsional modes in the modal
    /// damping model (`damping.torsion_ratio`, default `damping.ratio`).
    pub damping_ratio: f64,
    /// m, `[aero] rotation_radius` R: the relative wind is taken R upwind of
    /// the axis; `None` for D/2, D each span's reference diameter.
    pub rotation_radius: Option<f64>,
}

impl Torsion {
    /// kg·m²/m, the section's polar inertia about the axis on span `j`:
    /// the conductor's, plus the ice's own and m_ice e² where the span is
    /// iced.
    pub fn inertia(&self, ice: Option<&Ice>, j: usize) -> f64 {
        match ice {
            Some(ice) if ice.iced[j] => {
                let e = self.eccentricity;
                self.polar_inertia + self.ice_polar_inertia + ice.mass_per_length * e * e
            }
            _ => self.polar_inertia,
        }
    }

    /// kg·m/m, S = m_ice e on span `j` (0 where it is bare).
    pub fn first_moment(&self, ice: Option<&Ice>, j: usize) -> f64 {
        match ice {
            Some(ice) if ice.iced[j] => ice.mass_per_length * self.eccentricity,
            _ => 0.0,
        }
    }
}

/// The torsion of `case`, or `None` without `conductor.torsional_stiffness`.
///
/// # Errors
/// [`CaseError::Invalid`] naming the key: a torsion key without
/// `torsional_stiffness`, a value out of range, a `twist` at a dead-end.
pub fn validate(
    case: &CaseFile,
    conductor: &Conductor,
    ice: Option<&Ice>,
    damping_ratio: f64,
    label: &str,
) -> Result<Option<Torsion>, CaseError> {
    let invalid = |key: &str, reason: String| CaseError::Invalid {
        path: label.to_string(),
        key: key.to_string(),
        reason,
    };
    let rotation_radius = case.aero.as_ref().and_then(|a| a.rotation_radius);
    let Some(gj) = case.conductor.torsional_stiffness else {
        let ice_keys = case.ice.as_ref().map(|i| {
            [
                ("ice.polar_inertia", i.polar_inertia.is_some()),
                ("ice.eccentricity", i.eccentricity.is_some()),
                (
                    "ice.eccentricity_angle_deg",
                    i.eccentricity_angle_deg.is_some(),
                ),
            ]
        });
        let supports = case.supports.iter().enumerate();
        let given = [
            (
                "conductor.polar_inertia",
                case.conductor.polar_inertia.is_some(),
            ),
            (
                "damping.torsion_ratio",
                case.damping.torsion_ratio.is_some(),
            ),
            ("aero.rotation_radius", rotation_radius.is_some()),
        ]
        .into_iter()
        .chain(ice_keys.into_iter().flatten())
        .map(|(k, g)| (k.to_string(), g))
        .chain(supports.map(|(i, s)| (format!("support[{}].twist", i + 1), s.twist.is_some())))
        .find(|(_, g)| *g);
        return match given {
            Some((key, _)) => Err(invalid(
                &key,
                "is a torsion key, and torsion is off: conductor.torsional_stiffness (GJ, \
                 N m^2/rad) switches the twist DOF on"
                    .into(),
            )),
            None => Ok(None),
        };
    };
    let checker = super::Checker { path: label };
    let positive = |key: &str, v: f64| checker.positive(key, v);
    let non_negative = |key: &str, v: f64| {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(invalid(
                key,
                format!("must be finite and not negative, got {v}"),
            ))
        }
    };
    let stiffness = positive("conductor.torsional_stiffness", gj)?;
    let polar_inertia = match case.conductor.polar_inertia {
        Some(i) => positive("conductor.polar_inertia", i)?,
        // A solid rod of the bare diameter: m D²/8.
        None => conductor.mass_per_length * conductor.diameter * conductor.diameter / 8.0,
    };
    let table = case.ice.as_ref();
    let ice_polar_inertia = non_negative(
        "ice.polar_inertia",
        table.and_then(|t| t.polar_inertia).unwrap_or(0.0),
    )?;
    let eccentricity = non_negative(
        "ice.eccentricity",
        table.and_then(|t| t.eccentricity).unwrap_or(0.0),
    )?;
    if let Some(ice) = ice {
        if eccentricity >= ice.diameter {
            return Err(invalid(
                "ice.eccentricity",
                format!(
                    "{eccentricity} m puts the ice's mass centre outside the iced diameter {} m",
                    ice.diameter
                ),
            ));
        }
    }
    let angle = table.and_then(|t| t.eccentricity_angle_deg).unwrap_or(0.0);
    if !angle.is_finite() {
        return Err(invalid(
            "ice.eccentricity_angle_deg",
            format!("must be finite, got {angle}"),
        ));
    }
    let holds = case
        .supports
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let key = format!("support[{}].twist", i + 1);
            match (s.kind, &s.twist) {
                (SupportKindName::DeadEnd, None) => Ok(TwistHold::Held),
                (SupportKindName::DeadEnd, Some(_)) => Err(invalid(
                    &key,
                    "a dead-end always holds the twist; the key applies to suspension clamps"
                        .into(),
                )),
                (SupportKindName::Suspension, None) => Ok(TwistHold::Continuous),
                (SupportKindName::Suspension, Some(TwistKey::Name(n))) => match n.as_str() {
                    "continuous" => Ok(TwistHold::Continuous),
                    "fixed" => Ok(TwistHold::Held),
                    other => Err(invalid(
                        &key,
                        format!(
                            "must be \"continuous\", \"fixed\" or a spring stiffness in N m/rad, \
                             got {other:?}"
                        ),
                    )),
                },
                (SupportKindName::Suspension, Some(TwistKey::Spring(k))) => {
                    positive(&key, *k).map(TwistHold::Spring)
                }
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let torsion_ratio = match case.damping.torsion_ratio {
        None => damping_ratio,
        Some(_) if case.damping.model.as_deref() == Some("rayleigh") => {
            return Err(invalid(
                "damping.torsion_ratio",
                "applies to model = \"modal\" only: Rayleigh damping gives every mode \
                 alpha/(2 omega) + beta omega/2 from damping.anchors_hz, whatever its family"
                    .into(),
            ))
        }
        Some(r) if r.is_finite() && (0.0..1.0).contains(&r) => r,
        Some(r) => {
            return Err(invalid(
                "damping.torsion_ratio",
                format!("must be in [0, 1), got {r}"),
            ))
        }
    };
    let rotation_radius = rotation_radius
        .map(|r| non_negative("aero.rotation_radius", r))
        .transpose()?;
    Ok(Some(Torsion {
        stiffness,
        polar_inertia,
        ice_polar_inertia,
        eccentricity,
        eccentricity_angle: angle.to_radians(),
        holds,
        damping_ratio: torsion_ratio,
        rotation_radius,
    }))
}
