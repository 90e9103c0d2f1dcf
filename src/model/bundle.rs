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
//!
//! With `[aero]` each subconductor takes its own coefficient table
//! (`[aero] subconductor_tables`, or the one `[aero]` table for all), read
//! at the bundle's angle of attack (docs/bundles.md § Subconductor
//! aerodynamics); the statics take the whole bundle's load at rest as one
//! equivalent table ([`Bundle::equivalent_coefficients`]).

use super::{Conductor, Ice, TensionTarget, Torsion};
use crate::aero::coefficients::ColumnValues::Table;
use crate::aero::{AeroTable, Coefficients, Interpolation};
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
    /// `"equivalent"` (one chain, the default) or `"subconductors"` (a
    /// chain per subconductor joined by spacer elements,
    /// [`super::subconductors`]).
    #[serde(default)]
    pub model: BundleModel,
}

/// How a bundle is modelled (`[conductor] bundle.model`, docs/bundles.md
/// § The two formulations).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BundleModel {
    /// One chain whose twist carries the subconductors.
    #[default]
    Equivalent,
    /// A chain per subconductor at its place, the spacers as elements.
    Subconductors,
}

/// A validated bundle.
#[derive(Debug, Clone, PartialEq)]
pub struct Bundle {
    /// n, the subconductors.
    pub count: usize,
    /// m, between neighbours.
    pub spacing: f64,
    /// rad, direction of subconductor 1 counter-clockwise from +y, at the
    /// case's ice angle [`Self::ice_angle`].
    pub orientation: f64,
    /// rad, the ice angle θ of the case (0 without `[ice]`): the bundle
    /// turns with θ (an ice-angle sweep turns it, [`Self::direction`]).
    pub ice_angle: f64,
    /// m, r = spacing / (2 sin(π/n)), the subconductors' distance from the
    /// axis.
    pub radius: f64,
    /// One subconductor, as `[conductor]` gives it.
    pub subconductor: Conductor,
    /// Per subconductor (in the bundle's numbering), its coefficients
    /// against the bundle's angle of attack, referred to one subconductor's
    /// diameter; empty without `[aero]`.
    pub tables: Vec<Coefficients>,
    /// The formulation the case asks for.
    pub model: BundleModel,
}

/// Degrees between the samples of [`Bundle::equivalent_coefficients`].
const EQUIVALENT_STEP_DEG: f64 = 0.5;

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

    /// rad, the direction of subconductor `i` (0-based) from the axis,
    /// counter-clockwise from +y, in the untwisted section at ice angle
    /// `ice_angle` (rad): the angle of attack at rest θ + β turns the
    /// bundle, which stands at `orientation` at the case's θ, by −Δθ.
    pub fn direction(&self, i: usize, ice_angle: f64) -> f64 {
        self.orientation + std::f64::consts::TAU * i as f64 / self.scale() + self.ice_angle
            - ice_angle
    }

    /// N·m²/rad, the twist stiffness the static twist takes for the chain
    /// of a section with tension target `tension` (N, the chain's): n GJ_s
    /// is in `Torsion::stiffness`, this adds T r² with T the horizontal
    /// tension (the elements' T = H ds/dx differ by the slope's square,
    /// docs/bundles.md). Zero for a target that does not give the tension
    /// (refused with `[aero]`, [`validate`]).
    pub fn static_tension_stiffness(&self, tension: &TensionTarget) -> f64 {
        match tension {
            TensionTarget::Horizontal(h) => self.tension_stiffness(*h),
            _ => 0.0,
        }
    }

    /// The coefficients of the whole bundle at rest as one section of
    /// diameter `diameter` (m, one subconductor's reference): at the
    /// bundle's angle of attack α,
    /// C_D = Σ C_D,s, C_L = Σ C_L,s and
    /// C_M = Σ [C_M,s + (r/D)(C_D,s sin(ψ_s + θ − α) − C_L,s cos(ψ_s + θ − α))],
    /// the second term the moment of subconductor s's drag and lift about the
    /// axis (at rest subconductor s sits at ψ_s + ϑ from +y and the wind
    /// comes at β, ψ_s + ϑ − β = ψ_s + θ − α, which does not depend on θ:
    /// the bundle turns with the ice angle). Sampled every
    /// [`EQUIVALENT_STEP_DEG`]° and interpolated as the subconductors' tables
    /// are. The statics' drag, lift and static twist read it; `None` without
    /// `[aero]`.
    pub fn equivalent_coefficients(&self, diameter: f64) -> Option<Coefficients> {
        let first = self.tables.first()?;
        let count = (360.0 / EQUIVALENT_STEP_DEG) as usize;
        let angle_deg: Vec<f64> = (0..count).map(|k| EQUIVALENT_STEP_DEG * k as f64).collect();
        let arm = self.radius / diameter;
        let (mut cd, mut cl, mut cm) = (vec![0.0; count], vec![0.0; count], vec![0.0; count]);
        for (i, table) in self.tables.iter().enumerate() {
            for (k, a) in angle_deg.iter().enumerate() {
                let alpha = a.to_radians();
                let s = table.exact(alpha);
                let (m, _) = table.moment().eval(alpha);
                let (sin, cos) = (self.direction(i, 0.0) - alpha).sin_cos();
                cd[k] += s.cd;
                cl[k] += s.cl;
                cm[k] += m + arm * (s.cd * sin - s.cl * cos);
            }
        }
        let equivalent = Coefficients::from_columns_with(
            Some(&angle_deg),
            Table(&cd),
            Table(&cl),
            Table(&cm),
            first.interpolation(),
        );
        Some(equivalent.expect("sums of validated tables on a regular grid"))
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

/// What a bundle's aerodynamics needs from the rest of the case.
#[derive(Debug, Clone, Copy)]
pub struct AeroContext<'a> {
    /// `[aero]` as written.
    pub table: Option<&'a AeroTable>,
    /// The `[aero]` coefficients when it gives one table (not
    /// `subconductor_tables`).
    pub coefficients: Option<&'a Coefficients>,
    /// Whether `[ice] spans` leaves some span bare.
    pub partly_iced: bool,
    /// The tension target (of one subconductor).
    pub tension: &'a TensionTarget,
    /// rad, the ice angle θ (0 without `[ice]`).
    pub ice_angle: f64,
}

/// The bundle of `table` for the subconductor `conductor`; `label` names
/// the case. `torsion` and `eccentric` say whether the case has the twist
/// DOF and eccentric ice; `aero` gives its aerodynamics.
///
/// # Errors
/// [`CaseError::Invalid`] naming `conductor.bundle.count`, `.spacing`,
/// `.orientation_deg`, `aero.subconductor_tables`, or the key a bundle
/// cannot have yet (`ice.eccentricity`, `ice.spans` and a `tension` other
/// than `horizontal` with `[aero]`) or needs (`conductor.torsional_stiffness`).
pub fn validate(
    table: &BundleTable,
    conductor: &Conductor,
    (torsion, eccentric): (bool, bool),
    aero: AeroContext<'_>,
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
        ice_angle: aero.ice_angle,
        tables: subconductor_tables(count, aero, label)?,
        model: table.model,
    })
}

/// Per subconductor, its coefficients: the files of `[aero]
/// subconductor_tables` (one per subconductor, resolved as `[aero] table`,
/// interpolated as `[aero] interpolation` says), or the one `[aero] table`
/// for all; empty without `[aero]`.
fn subconductor_tables(
    count: usize,
    aero: AeroContext<'_>,
    label: &str,
) -> Result<Vec<Coefficients>, CaseError> {
    let invalid = |key: &str, reason: String| CaseError::Invalid {
        path: label.to_string(),
        key: key.to_string(),
        reason,
    };
    let Some(written) = aero.table else {
        return Ok(Vec::new());
    };
    if aero.partly_iced {
        return Err(invalid(
            "ice.spans",
            "is not yet applied to a bundle with [aero]: a bare span's subconductors would need \
             their own tables; ice every span or none"
                .into(),
        ));
    }
    if !matches!(aero.tension, TensionTarget::Horizontal(_)) {
        return Err(invalid(
            "tension",
            "a bundle with [aero] needs tension.horizontal for now: the static twist under the \
             mean aerodynamic moment takes the subconductors' stiffness T r^2 from it"
                .into(),
        ));
    }
    let Some(files) = &written.subconductor_tables else {
        let one = aero.coefficients.expect("[aero] validated as one table");
        return Ok(vec![one.clone(); count]);
    };
    let key = "aero.subconductor_tables";
    let inline = written.angle_deg.is_some() || written.cd.is_some() || written.cl.is_some();
    if written.table.is_some() || inline || written.cm.is_some() {
        return Err(invalid(
            key,
            "give either one table for every subconductor ([aero] table or inline \
             coefficients) or subconductor_tables, not both"
                .into(),
        ));
    }
    if files.len() != count {
        return Err(invalid(
            key,
            format!(
                "must list one coefficient table per subconductor ({count}, in the bundle's \
                 numbering), got {}",
                files.len()
            ),
        ));
    }
    let interpolation = written.interpolation.unwrap_or(Interpolation::Spline);
    let base = crate::aero::table::table_base(label);
    (files.iter().enumerate())
        .map(|(i, file)| {
            AeroTable::from_file_with(&base.join(file), interpolation).map_err(|e| match e {
                CaseError::Read { path, source } => invalid(
                    &format!("{key}[{}]", i + 1),
                    format!("cannot read the coefficient table {path}: {source}"),
                ),
                other => other,
            })
        })
        .collect()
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

    const HORIZONTAL: TensionTarget = TensionTarget::Horizontal(2e4);

    fn no_aero() -> AeroContext<'static> {
        AeroContext {
            table: None,
            coefficients: None,
            partly_iced: false,
            tension: &HORIZONTAL,
            ice_angle: 0.0,
        }
    }

    fn bundle(count: i64, spacing: f64) -> Result<Bundle, CaseError> {
        let table = BundleTable {
            count,
            spacing,
            orientation_deg: 45.0,
            model: BundleModel::Equivalent,
        };
        validate(&table, &conductor(), (true, false), no_aero(), "t")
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

    /// The equivalent section's coefficients against the moment of each
    /// subconductor's force vector about the axis, computed here as a cross
    /// product: in a horizontal wind (1, 0) a section twisted by ϑ = θ − α
    /// puts subconductor s at r (cos, sin)(ψ_s + ϑ), its force (per q D) is
    /// (C_D, C_L) and the bundle's moment (per q D²) −C_M = Σ (−C_M,s +
    /// r_s × F_s / D).
    #[test]
    fn the_equivalent_moment_is_the_subconductors_moments_about_the_axis() {
        use crate::aero::coefficients::ColumnValues;
        let angles: Vec<f64> = (0..36).map(|k| 10.0 * k as f64).collect();
        let column = |f: &dyn Fn(f64) -> f64| angles.iter().map(|a| f(a.to_radians())).collect();
        let tables: Vec<Coefficients> = (0..4)
            .map(|s| {
                let s = s as f64;
                let cd: Vec<f64> = column(&|a| 1.0 + 0.1 * s + 0.2 * (a + s).cos());
                let cl: Vec<f64> = column(&|a| 0.3 * (a - s).sin());
                let cm: Vec<f64> = column(&|a| 0.05 * s * (2.0 * a).sin());
                Coefficients::from_columns_with(
                    Some(&angles),
                    ColumnValues::Table(&cd),
                    ColumnValues::Table(&cl),
                    ColumnValues::Table(&cm),
                    Interpolation::Linear,
                )
                .unwrap()
            })
            .collect();
        let (d, theta) = (0.03, 0.4);
        let bundle = Bundle {
            tables,
            ice_angle: theta,
            ..bundle(4, 0.45).unwrap()
        };
        let equivalent = bundle.equivalent_coefficients(d).unwrap();
        for alpha_deg in [0.0, 30.0, 130.0, 250.0] {
            let alpha: f64 = f64::to_radians(alpha_deg);
            let twist = theta - alpha;
            let (mut cd, mut cl, mut minus_cm) = (0.0, 0.0, 0.0);
            for (s, table) in bundle.tables.iter().enumerate() {
                let c = table.exact(alpha);
                let (m, _) = table.moment().eval(alpha);
                let a = bundle.orientation + std::f64::consts::FRAC_PI_2 * s as f64 + twist;
                let arm = [bundle.radius / d * a.cos(), bundle.radius / d * a.sin()];
                cd += c.cd;
                cl += c.cl;
                minus_cm += -m + (arm[0] * c.cl - arm[1] * c.cd);
            }
            let e = equivalent.exact(alpha);
            let (cm, _) = equivalent.moment().eval(alpha);
            for (got, want) in [(e.cd, cd), (e.cl, cl), (cm, -minus_cm)] {
                assert!(
                    (got - want).abs() < 1e-12,
                    "{alpha_deg}: {got} against {want}"
                );
            }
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
            model: BundleModel::Equivalent,
        };
        let with = |flags| key(validate(&table, &conductor(), flags, no_aero(), "t"));
        assert_eq!(with((false, false)), "conductor.torsional_stiffness");
        assert_eq!(with((true, true)), "ice.eccentricity");
    }
}
