//! The case file as written by the user: TOML, SI units, angles in degrees only
//! in keys ending in `_deg`. Every table rejects unknown keys. These structs
//! mirror the file one to one; [`super::Section::from_case`] validates them.
//! The full key reference with units and defaults is `docs/case-format.md`.

use crate::error::CaseError;
use serde::Deserialize;

/// Standard gravity (m/s²), used when the case does not set `gravity`.
pub const STANDARD_GRAVITY: f64 = 9.80665;
/// Density of glaze ice (kg/m³), the default of `[ice] density`.
pub const GLAZE_ICE_DENSITY: f64 = 917.0;

fn default_gravity() -> f64 {
    STANDARD_GRAVITY
}

fn default_ice_density() -> f64 {
    GLAZE_ICE_DENSITY
}

/// The text of the case file at `path`, and the label that names it in
/// messages (its path as given).
///
/// # Errors
/// [`CaseError::Read`] if the file cannot be read.
pub fn read_text(path: &std::path::Path) -> Result<(String, String), CaseError> {
    let label = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => Ok((text, label)),
        Err(source) => Err(CaseError::Read {
            path: label,
            source,
        }),
    }
}

/// Parses TOML `text` (a case, a coefficient table, a segment file) into
/// `T`; `label` names it in messages.
///
/// # Errors
/// [`CaseError::Parse`] with `label:line:column` and, for a value of the
/// wrong type, a missing or an unknown key, the key path counted from 1
/// (`conductor.ea`, `support[2].x`), as the checks of the values name it.
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, label: &str) -> Result<T, CaseError> {
    let mut track = serde_path_to_error::Track::new();
    let parsed = toml::de::Deserializer::parse(text)
        .and_then(|de| T::deserialize(serde_path_to_error::Deserializer::new(de, &mut track)));
    parsed.map_err(|e| {
        let place = e.span().map(|span| {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            format!(":{line}:{column}")
        });
        let key = key_path(&track.path());
        CaseError::Parse {
            path: format!("{label}{}", place.unwrap_or_default()),
            message: format!(
                "{}{}",
                if key.is_empty() {
                    String::new()
                } else {
                    format!("key `{key}`: ")
                },
                e.message().trim_end().replace('\n', " ")
            ),
            key: (!key.is_empty()).then_some(key),
        }
    })
}

/// `conductor.ea`, `support[2].x`: the path as the value checks name keys,
/// array entries counted from 1.
fn key_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut key = String::new();
    for segment in path.iter() {
        match segment {
            Segment::Seq { index } => key += &format!("[{}]", index + 1),
            Segment::Map { key: k } | Segment::Enum { variant: k } => {
                if !key.is_empty() {
                    key.push('.');
                }
                key += k;
            }
            Segment::Unknown => {}
        }
    }
    key
}

/// Root of a case file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub title: String,
    /// m/s², acting along -z.
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    pub conductor: ConductorTable,
    pub ice: Option<IceTable>,
    #[serde(rename = "support")]
    pub supports: Vec<SupportTable>,
    pub tension: TensionTable,
    #[serde(default)]
    pub mesh: MeshTable,
    #[serde(default)]
    pub damping: DampingTable,
    /// Aerodynamic coefficients; see [`crate::aero::table`].
    pub aero: Option<crate::aero::AeroTable>,
    /// Mean wind; see [`crate::aero::table`].
    pub wind: Option<crate::aero::WindTable>,
    /// Time integration; see [`super::solver`].
    pub solver: Option<super::solver::SolverTable>,
    /// The start of a transient run: refused without `[solver]`.
    pub initial: Option<super::solver::InitialTable>,
    #[serde(default)]
    pub output: super::solver::OutputTable,
    /// Extra monitored points besides the mid-spans.
    #[serde(default, rename = "monitor")]
    pub monitors: Vec<MonitorTable>,
    /// Concentrated masses on the spans; see [`super::devices`].
    #[serde(default, rename = "point_mass")]
    pub point_masses: Vec<PointMassTable>,
    /// Viscous dashpots to ground; see [`super::devices`].
    #[serde(default, rename = "damper")]
    pub dampers: Vec<DamperTable>,
    // Ground and clearance (issue 23); see [`super::clearance`].
    /// The ground under the line.
    pub ground: Option<super::clearance::GroundTable>,
    /// Required clearances.
    pub clearance: Option<super::clearance::ClearanceTable>,
    // Several wires on the same towers (issue 23); see [`super::line`].
    /// The phases and shield wires; none in a single-conductor case.
    #[serde(default, rename = "phase")]
    pub phases: Vec<super::line::PhaseTable>,
    /// Insulating rods between two phases; see [`super::interphase`].
    #[serde(default, rename = "interphase_spacer")]
    pub interphase_spacers: Vec<super::interphase::InterphaseSpacerTable>,
    // Torsion devices (issue 24); see [`super::devices`].
    /// Detuning pendulums on the spans.
    #[serde(default, rename = "pendulum")]
    pub pendulums: Vec<super::devices::PendulumTable>,
    /// Rotational dashpots on the twist, to a fixed frame.
    #[serde(default, rename = "torsional_damper")]
    pub torsional_dampers: Vec<super::devices::TorsionalDamperTable>,
    // A bundle's spacers (issue 24); see [`super::subconductors`].
    /// Spacers evenly along every span.
    pub spacers: Option<super::subconductors::SpacersTable>,
    /// Spacers at given places.
    #[serde(default, rename = "spacer")]
    pub spacer_list: Vec<super::subconductors::SpacerTable>,
    /// Airflow spoilers: stretches of a span with their own coefficients;
    /// see [`super::spoiler`].
    #[serde(default, rename = "spoiler")]
    pub spoilers: Vec<super::spoiler::SpoilerTable>,
}

impl CaseFile {
    /// Each device table's key and whether the case gives one: what a model
    /// that cannot place devices yet (a line of phases, a bundle as its
    /// subconductors) refuses.
    pub fn device_keys(&self) -> [(&'static str, bool); 6] {
        [
            ("point_mass", !self.point_masses.is_empty()),
            ("damper", !self.dampers.is_empty()),
            ("monitor", !self.monitors.is_empty()),
            ("pendulum", !self.pendulums.is_empty()),
            ("torsional_damper", !self.torsional_dampers.is_empty()),
            ("spoiler", !self.spoilers.is_empty()),
        ]
    }
}

/// One `[[point_mass]]`: a concentrated mass fixed on a span.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMassTable {
    /// 1-based span.
    pub span: i64,
    /// Fraction (0 < p < 1) of the span's length along the line (x) from
    /// its left support.
    pub position: f64,
    /// kg.
    pub mass: f64,
}

/// One `[[damper]]`: a viscous dashpot from a point of a span to ground.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamperTable {
    /// 1-based span.
    pub span: i64,
    /// Fraction (0 < p < 1) of the span's length along the line (x) from
    /// its left support.
    pub position: f64,
    /// N s/m along the span's in-plane direction; 0 when absent.
    #[serde(default)]
    pub c_in_plane: f64,
    /// N s/m along the normal of the span's plane; 0 when absent.
    #[serde(default)]
    pub c_out_of_plane: f64,
}

/// One `[[monitor]]`: an extra monitored point of `gallop run`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonitorTable {
    /// 1-based span.
    pub span: i64,
    /// Fraction (0 … 1) of the span's length along the line from its left
    /// support; the nearest node is monitored.
    pub position: f64,
    /// Name in reports and files; `span J at P` when absent.
    pub label: Option<String>,
}

/// `[conductor]`: the bare conductor.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConductorTable {
    /// m, bare outer diameter.
    pub diameter: f64,
    /// kg/m of unstretched length, bare.
    pub mass_per_length: f64,
    /// N, axial stiffness E·A.
    pub ea: f64,
    /// N, optional; used to report tension as a fraction of strength.
    pub rated_strength: Option<f64>,
    // Torsion (issue 21; validated in `super::torsion`).
    /// N·m²/rad, GJ; its presence switches the twist DOF on.
    pub torsional_stiffness: Option<f64>,
    /// kg·m²/m about the axis; a solid rod m D²/8 when absent.
    pub polar_inertia: Option<f64>,
    // Bundle (issue 24; validated in `super::bundle`).
    /// A bundle of subconductors, each described by this table.
    pub bundle: Option<super::bundle::BundleTable>,
}

/// `[ice]`: an ice accretion carried by some or all spans.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IceTable {
    /// kg/m added by the ice. Give this, or `area`.
    pub mass_per_length: Option<f64>,
    /// m², cross-section of the ice; mass = area · density.
    pub area: Option<f64>,
    /// kg/m³, used with `area`.
    #[serde(default = "default_ice_density")]
    pub density: f64,
    /// m, aerodynamic reference diameter of the iced conductor.
    pub diameter: Option<f64>,
    /// degrees, ice orientation θ relative to the wind.
    #[serde(default)]
    pub angle_deg: f64,
    /// 1-based indices of the iced spans; all spans when absent.
    pub spans: Option<Vec<i64>>,
    // Torsion (issue 21; validated in `super::torsion`).
    /// kg·m²/m, the ice's polar inertia about its own mass centre; 0 when absent.
    pub polar_inertia: Option<f64>,
    /// m, offset e of the ice's mass centre from the conductor's axis; 0 when absent.
    pub eccentricity: Option<f64>,
    /// degrees, ψ₀: direction of that offset, counter-clockwise from +y
    /// (towards +z) at the untwisted state; 0 when absent.
    pub eccentricity_angle_deg: Option<f64>,
}

/// `kind` of a support.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SupportKindName {
    DeadEnd,
    Suspension,
}

/// One `[[support]]`: a tower, in order along the line.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportTable {
    /// m along the line.
    pub x: f64,
    /// m across the line (+y downwind), the attachment point (dead-end) or
    /// the string's hinge (suspension); 0 when absent. Every support of a
    /// section has the same y. Absent in a case with `[[phase]]` tables,
    /// whose phases give their own (y, z).
    pub y: Option<f64>,
    /// m, attachment height (dead-end) or height of the string's hinge
    /// (suspension). Required, except in a case with `[[phase]]` tables.
    pub z: Option<f64>,
    pub kind: SupportKindName,
    /// m, suspension string length, hinge to conductor clamp.
    pub insulator_length: Option<f64>,
    /// kg, suspension string mass.
    pub insulator_mass: Option<f64>,
    /// m², drag coefficient × projected area of the suspension string
    /// facing the wind (C_D A); 0 when absent (the string's own wind load
    /// neglected).
    pub insulator_drag_area: Option<f64>,
    // Torsion (issue 21; validated in `super::torsion`).
    /// How a suspension clamp holds the twist: `"continuous"`, `"fixed"` or
    /// a spring (N·m/rad).
    pub twist: Option<super::torsion::TwistKey>,
}

/// `[tension]`: exactly one of the keys fixes the unstretched lengths.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TensionTable {
    /// N, horizontal tension of every span at the reference state.
    pub horizontal: Option<f64>,
    /// m, mid-span sag of the first span at the reference state.
    pub sag: Option<f64>,
    /// m, unstretched length of each span.
    pub unstretched_length: Option<Vec<f64>>,
}

/// `[mesh]`: discretisation.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshTable {
    #[serde(default = "MeshTable::default_elements")]
    pub elements_per_span: i64,
    /// How the conductor's mass is distributed on the nodes.
    #[serde(default)]
    pub mass: MassKind,
}

/// `mesh.mass`: the mass matrix of the cable elements (and of the spans'
/// longitudinal inertia).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MassKind {
    /// The average of the consistent and the lumped element mass,
    /// (mΔL0/12)[5 1; 1 5]: frequencies accurate to O((kh)⁴); the spans'
    /// longitudinal inertia consistent.
    #[default]
    Averaged,
    /// Lumped, (mΔL0/2)[1 0; 0 1] and (m L0/2)[1 0; 0 1]: frequencies low by
    /// (kh)²/24, but M block diagonal (2 × 2 at the swung clamps), so RK4
    /// inverts it block by block instead of solving.
    Lumped,
}

impl MeshTable {
    fn default_elements() -> i64 {
        100
    }
}

impl Default for MeshTable {
    fn default() -> Self {
        Self {
            elements_per_span: Self::default_elements(),
            mass: MassKind::default(),
        }
    }
}

/// `[damping]`: structural damping ([`super::damping`] validates it).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingTable {
    /// Fraction of critical damping of every damped mode.
    #[serde(default = "DampingTable::default_ratio")]
    pub ratio: f64,
    /// `"modal"` (the default) or `"rayleigh"`.
    pub model: Option<String>,
    /// Modes damped at exactly `ratio` (model = "modal").
    pub modes: Option<i64>,
    /// Hz, the two frequencies of the Rayleigh match (model = "rayleigh").
    pub anchors_hz: Option<Vec<f64>>,
    // Torsion (issue 21; validated in `super::torsion`).
    /// Fraction of critical damping of the torsional modes; `ratio` when absent.
    pub torsion_ratio: Option<f64>,
}

impl DampingTable {
    fn default_ratio() -> f64 {
        0.005
    }
}

impl Default for DampingTable {
    fn default() -> Self {
        Self {
            ratio: Self::default_ratio(),
            model: None,
            modes: None,
            anchors_hz: None,
            torsion_ratio: None,
        }
    }
}
