//! A bundle conductor (issue 24) as one equivalent chain: `[conductor]
//! bundle = { count, spacing, orientation_deg }`, validated, and the
//! equivalent section it stands for (docs/bundles.md).
//!
//! In a bundle case `[conductor]`, `[ice]` and `[tension]` describe one
//! subconductor. The n subconductors sit on a regular polygon of radius
//! r = s / (2 sin(π/n)) about the bundle's axis, held there by rigid
//! spacers; the chain carries n times the subconductor's mass, EA, tension
//! and ice, and its twist carries the subconductors at their offsets:
//! polar inertia n (I_s + m_s r²) (the ice's likewise) and torsional
//! stiffness n (GJ_s + T_s r²), the tension term added per element from
//! the element's static tension (Nigol & Buchan, IEEE Trans. PAS-100(2),
//! 1981). The subconductors' weights cancel about the axis (Σ rᵢ = 0), so
//! they add no gravity stiffness to the twist.

use super::{Conductor, Ice, TensionTarget, Torsion};
use crate::error::CaseError;
use serde::Deserialize;

/// The subconductor counts a bundle may have.
pub const COUNTS: std::ops::RangeInclusive<i64> = 2..=8;

/// `[conductor] bundle` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BundleTable {
    /// Subconductors, 2 to 8.
    pub count: i64,
    /// m, between neighbouring subconductors.
    pub spacing: f64,
    /// degrees, direction of subconductor 1 from the bundle's axis,
    /// counter-clockwise from +y (towards +z); 0 when absent.
    #[serde(default)]
    pub orientation_deg: f64,
}

/// A validated bundle.
#[derive(Debug, Clone, PartialEq)]
pub struct Bundle {
    /// n, the subconductors.
    pub count: usize,
    /// m, between neighbours.
    pub spacing: f64,
    /// rad, direction of subconductor 1 counter-clockwise from +y.
    pub orientation: f64,
    /// m, r = spacing / (2 sin(π/n)), the subconductors' distance from the
    /// axis.
    pub radius: f64,
    /// One subconductor, as `[conductor]` gives it.
    pub subconductor: Conductor,
}

impl Bundle {
    /// N·m²/rad, the torsional stiffness the subconductors' tension adds to
    /// an element of the chain whose (whole-bundle) static tension is
    /// `tension` (N): n T_s r² = T r².
    pub fn tension_stiffness(&self, tension: f64) -> f64 {
        tension * self.radius * self.radius
    }

    fn scale(&self) -> f64 {
        self.count as f64
    }

    /// The equivalent chain's conductor: n times the mass, EA and rated
    /// strength; the diameter stays the subconductor's.
    fn chain(&self) -> Conductor {
        let (n, s) = (self.scale(), &self.subconductor);
        Conductor {
            diameter: s.diameter,
            mass_per_length: n * s.mass_per_length,
            ea: n * s.ea,
            rated_strength: s.rated_strength.map(|r| n * r),
        }
    }

    /// The equivalent chain of a section whose `ice`, `tension` and
    /// `torsion` were validated for one subconductor: n times the ice's
    /// mass, a horizontal tension target n times the subconductor's (a sag
    /// or unstretched lengths are the same), the twist's stiffness n GJ_s
    /// and inertias n (I + m r²) about the bundle's axis.
    pub fn equivalent(
        &self,
        ice: Option<Ice>,
        tension: TensionTarget,
        torsion: Torsion,
    ) -> (Conductor, Option<Ice>, TensionTarget, Torsion) {
        let (n, r2) = (self.scale(), self.radius * self.radius);
        let ice_mass = ice.as_ref().map_or(0.0, |i| i.mass_per_length);
        let ice = ice.map(|i| Ice {
            mass_per_length: n * i.mass_per_length,
            ..i
        });
        let tension = match tension {
            TensionTarget::Horizontal(h) => TensionTarget::Horizontal(n * h),
            other => other,
        };
        let torsion = Torsion {
            stiffness: n * torsion.stiffness,
            polar_inertia: n * (torsion.polar_inertia + self.subconductor.mass_per_length * r2),
            ice_polar_inertia: n * (torsion.ice_polar_inertia + ice_mass * r2),
            ..torsion
        };
        (self.chain(), ice, tension, torsion)
    }
}

/// The bundle of `table` for the subconductor `conductor`; `label` names
/// the case. `torsion`, `aero` and `eccentric` say whether the case has the
/// twist DOF, aerodynamic coefficients and eccentric ice.
///
/// # Errors
/// [`CaseError::Invalid`] naming `conductor.bundle.count`, `.spacing`,
/// `.orientation_deg`, or the key a bundle cannot have yet (`aero`,
/// `ice.eccentricity`) or needs (`conductor.torsional_stiffness`).
pub fn validate(
    table: &BundleTable,
    conductor: &Conductor,
    (torsion, aero, eccentric): (bool, bool, bool),
    label: &str,
) -> Result<Bundle, CaseError> {
    let invalid = |key: &str, reason: String| CaseError::Invalid {
        path: label.to_string(),
        key: key.to_string(),
        reason,
    };
    if !COUNTS.contains(&table.count) {
        return Err(invalid(
            "conductor.bundle.count",
            format!(
                "must be an integer from {} to {} subconductors, got {}",
                COUNTS.start(),
                COUNTS.end(),
                table.count
            ),
        ));
    }
    let spacing = table.spacing;
    if !(spacing.is_finite() && spacing > conductor.diameter) {
        return Err(invalid(
            "conductor.bundle.spacing",
            format!(
                "must be finite and larger than the subconductor's diameter {} m (m between \
                 neighbouring subconductors), got {spacing}",
                conductor.diameter
            ),
        ));
    }
    if !table.orientation_deg.is_finite() {
        return Err(invalid(
            "conductor.bundle.orientation_deg",
            format!("must be finite, got {}", table.orientation_deg),
        ));
    }
    if !torsion {
        return Err(invalid(
            "conductor.torsional_stiffness",
            "missing: a bundle is modelled by its twist, which carries the subconductors; give \
             the subconductor's GJ (N m^2/rad)"
                .into(),
        ));
    }
    if aero {
        return Err(invalid(
            "aero",
            "is not yet applied to bundles: the subconductors' aerodynamics (one table per \
             position, the wake of the leeward ones) is not modelled; remove [aero] from the \
             bundle case"
                .into(),
        ));
    }
    if eccentric {
        return Err(invalid(
            "ice.eccentricity",
            "is not yet applied to bundles: the static twist of a bundle under eccentric ice is \
             not modelled; remove the key"
                .into(),
        ));
    }
    let count = table.count as usize;
    Ok(Bundle {
        count,
        spacing,
        orientation: table.orientation_deg.to_radians(),
        radius: spacing / (2.0 * (std::f64::consts::PI / count as f64).sin()),
        subconductor: conductor.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn conductor() -> Conductor {
        Conductor {
            diameter: 0.03,
            mass_per_length: 1.5,
            ea: 3e7,
            rated_strength: Some(1e5),
        }
    }

    fn bundle(count: i64, spacing: f64) -> Result<Bundle, CaseError> {
        let table = BundleTable {
            count,
            spacing,
            orientation_deg: 45.0,
        };
        validate(&table, &conductor(), (true, false, false), "t")
    }

    /// The polygon's radius: half the spacing for a twin, s/√2 for a quad,
    /// the spacing itself for a hexagon.
    #[test]
    fn the_radius_is_the_regular_polygons() {
        let s = 0.45;
        for (n, r) in [(2, s / 2.0), (4, s / 2f64.sqrt()), (6, s)] {
            let b = bundle(n, s).unwrap();
            assert!((b.radius / r - 1.0).abs() < 1e-15, "n = {n}: {}", b.radius);
        }
    }

    #[test]
    fn bad_keys_are_named() {
        let key = |r: Result<Bundle, CaseError>| match r {
            Err(CaseError::Invalid { key, .. }) => key,
            other => panic!("{other:?}"),
        };
        assert_eq!(key(bundle(1, 0.45)), "conductor.bundle.count");
        assert_eq!(key(bundle(9, 0.45)), "conductor.bundle.count");
        assert_eq!(key(bundle(2, 0.02)), "conductor.bundle.spacing");
        assert_eq!(key(bundle(2, f64::NAN)), "conductor.bundle.spacing");
        let table = BundleTable {
            count: 2,
            spacing: 0.45,
            orientation_deg: 0.0,
        };
        let with = |flags| key(validate(&table, &conductor(), flags, "t"));
        assert_eq!(with((false, false, false)), "conductor.torsional_stiffness");
        assert_eq!(with((true, true, false)), "aero");
        assert_eq!(with((true, false, true)), "ice.eccentricity");
    }
}
