//! The segment case file (`gallop reduce --write-case`, `gallop thesis
//! segment --case`): its TOML schema, validation and writer.

use super::super::forces::TabulatedSection;
use super::super::segment::{ForceModel, ModalTerms, SegmentParams};
use super::super::Rule;
use crate::aero::table::AeroTable;
use crate::aero::Interpolation;
use crate::error::{CaseError, Result};
use serde::Deserialize;
use std::fmt::Write as _;
use std::path::Path;

/// `[segment]` of a segment case file: a segment reduced from a span.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentTable {
    /// m/s.
    wind_speed: f64,
    #[serde(default)]
    incidence_deg: f64,
    #[serde(default)]
    theta_deg: f64,
    #[serde(default = "default_air_density")]
    air_density: f64,
    /// m.
    diameter: f64,
    /// rad/s.
    omega_x: f64,
    omega_y: f64,
    /// kg/m.
    mass_x: f64,
    mass_y: f64,
    #[serde(default)]
    damping_ratio_x: f64,
    #[serde(default)]
    damping_ratio_y: f64,
    #[serde(default = "one")]
    coupling_xy: f64,
    #[serde(default = "one")]
    coupling_yx: f64,
    /// `[X, Y, Ẋ, Ẏ]` in thesis axes (m, m/s).
    #[serde(default)]
    initial: [f64; 4],
}

impl SegmentTable {
    /// Every key in range, named as in the file (the model's own checks
    /// use its parameter names, which the file does not show).
    fn validate(&self, label: &str) -> Result<(), CaseError> {
        // The thesis's value rules, with the file's key names.
        let check = |key: &str, value: f64, rule: Rule| {
            if rule.admits(value) == Some(true) {
                Ok(())
            } else {
                Err(CaseError::Invalid {
                    path: label.to_string(),
                    key: format!("segment.{key}"),
                    reason: format!("{rule}, got {value}"),
                })
            }
        };
        check("wind_speed", self.wind_speed, Rule::NonNegative)?;
        for (key, value) in [
            ("incidence_deg", self.incidence_deg),
            ("theta_deg", self.theta_deg),
            ("coupling_xy", self.coupling_xy),
            ("coupling_yx", self.coupling_yx),
        ] {
            check(key, value, Rule::Finite)?;
        }
        for (key, value) in [
            ("air_density", self.air_density),
            ("diameter", self.diameter),
            ("omega_x", self.omega_x),
            ("omega_y", self.omega_y),
            ("mass_x", self.mass_x),
            ("mass_y", self.mass_y),
        ] {
            check(key, value, Rule::Positive)?;
        }
        for (key, value) in [
            ("damping_ratio_x", self.damping_ratio_x),
            ("damping_ratio_y", self.damping_ratio_y),
        ] {
            check(key, value, Rule::DampingRatio)?;
        }
        for (k, &value) in self.initial.iter().enumerate() {
            check(&format!("initial[{k}]"), value, Rule::Finite)?;
        }
        Ok(())
    }
}

fn default_air_density() -> f64 {
    crate::aero::wind::DEFAULT_AIR_DENSITY
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentCaseFile {
    title: Option<String>,
    segment: SegmentTable,
    aero: AeroTable,
}

/// A segment with tabulated coefficients, as `gallop reduce --write-case`
/// writes it and `gallop thesis segment --case` reads it.
///
/// ```toml
/// title = "..."
/// [segment]
/// wind_speed = 5.0      # m/s
/// incidence_deg = 0.0   # β in the segment's frame, default 0
/// theta_deg = 25.0      # θ in the segment's frame, default 0
/// air_density = 1.25    # kg/m³, default 1.25
/// diameter = 0.03556    # m
/// omega_x = 0.83        # rad/s, horizontal
/// omega_y = 2.34        # rad/s, vertical
/// mass_x = 2.43         # kg/m, horizontal equivalent mass per length
/// mass_y = 2.43         # kg/m
/// damping_ratio_x = 0.0 # default 0
/// damping_ratio_y = 0.0 # default 0
/// coupling_xy = 1.0     # weight of Ẏ in F_X, default 1
/// coupling_yx = 1.0     # weight of Ẋ in F_Y, default 1
/// initial = [0.0, 0.0, 0.0, 0.0]  # [X, Y, Ẋ, Ẏ], m and m/s, thesis axes
/// [aero]                # as in a case file (constants, lists or a table file)
/// cd = 1.0
/// cl = 0.65
/// ```
#[derive(Debug, Clone)]
pub struct SegmentCase {
    pub title: String,
    /// Duration and step are those of the caller.
    pub params: SegmentParams,
    pub aero: TabulatedSection,
}

impl SegmentCase {
    /// Reads and validates a segment case file; `duration_s` and `dt_s` set
    /// the run (they are not part of the file).
    ///
    /// # Errors
    /// [`CaseError`] naming the file and key.
    pub fn from_file(path: &Path, duration_s: f64, dt_s: f64) -> Result<Self> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| CaseError::Read {
            path: label.clone(),
            source,
        })?;
        let file: SegmentCaseFile = crate::model::case::parse_toml(&text, &label)?;
        let coefficients = file.aero.validate(&label)?;
        let s = file.segment;
        s.validate(&label)?;
        let params = SegmentParams {
            wind_speed_m_s: s.wind_speed,
            theta_deg: s.theta_deg,
            beta_deg: s.incidence_deg,
            duration_s,
            dt_s,
            conductor_mass_kg_m: s.mass_y,
            diameter_m: s.diameter,
            rho_air_kg_m3: s.air_density,
            omega_x_rad_s: s.omega_x,
            omega_y_rad_s: s.omega_y,
            force_model: ForceModel::RelativeVelocity,
            initial_thesis_axes: s.initial,
            modal: Some(ModalTerms {
                mass_kg_m: [s.mass_x, s.mass_y],
                damping_ratio: [s.damping_ratio_x, s.damping_ratio_y],
                coupling: [s.coupling_xy, s.coupling_yx],
            }),
            ..SegmentParams::default()
        };
        Ok(Self {
            title: file.title.unwrap_or_else(|| label.clone()),
            params,
            aero: TabulatedSection {
                coefficients,
                rho_air: s.air_density,
                diameter: s.diameter,
            },
        })
    }

    /// The case as a segment case file.
    pub fn to_toml(&self) -> String {
        let p = &self.params;
        let t = p.modal.unwrap_or(ModalTerms {
            mass_kg_m: p.masses(),
            damping_ratio: p.damping_ratios(),
            coupling: [1.0, 1.0],
        });
        let mut s = String::new();
        let title = self.title.replace('\\', "\\\\").replace('"', "\\\"");
        let _ = writeln!(s, "# Segment case for `gallop thesis segment --case`.");
        let _ = writeln!(s, "title = \"{title}\"\n\n[segment]");
        let mut key = |k: &str, v: f64, unit: &str| {
            let _ = writeln!(
                s,
                "{k} = {v:?}{}",
                if unit.is_empty() {
                    String::new()
                } else {
                    format!("  # {unit}")
                }
            );
        };
        key("wind_speed", p.wind_speed_m_s, "m/s");
        key(
            "incidence_deg",
            p.beta_deg,
            "deg, beta in the segment's frame",
        );
        key(
            "theta_deg",
            p.theta_deg,
            "deg, ice angle in the segment's frame",
        );
        key("air_density", p.rho_air_kg_m3, "kg/m^3");
        key("diameter", p.diameter_m, "m");
        key(
            "omega_x",
            p.omega_x_rad_s,
            "rad/s, horizontal (out-of-plane) mode",
        );
        key(
            "omega_y",
            p.omega_y_rad_s,
            "rad/s, vertical (in-plane) mode",
        );
        key(
            "mass_x",
            t.mass_kg_m[0],
            "kg/m, equivalent mass per length, referred to mid-span",
        );
        key("mass_y", t.mass_kg_m[1], "kg/m");
        key("damping_ratio_x", t.damping_ratio[0], "");
        key("damping_ratio_y", t.damping_ratio[1], "");
        key("coupling_xy", t.coupling[0], "weight of dY/dt in F_X");
        key("coupling_yx", t.coupling[1], "weight of dX/dt in F_Y");
        let [a, b, c, d] = p.initial_thesis_axes;
        let _ = writeln!(
            s,
            "initial = [{a:?}, {b:?}, {c:?}, {d:?}]  # [X, Y, dX/dt, dY/dt], m and m/s, thesis axes (Y down)"
        );
        let _ = writeln!(s, "\n[aero]");
        let c = &self.aero.coefficients;
        let angles = [c.drag(), c.lift(), c.moment()]
            .into_iter()
            .find_map(|curve| curve.table())
            .map(|(knots, _)| knots.iter().map(|a| a.to_degrees()).collect::<Vec<_>>());
        if let Some(a) = angles {
            let _ = writeln!(s, "angle_deg = {a:?}");
        }
        for (name, curve) in [("cd", c.drag()), ("cl", c.lift()), ("cm", c.moment())] {
            // A constant has no table: its value at any angle.
            let _ = match curve.table() {
                Some((_, values)) => writeln!(s, "{name} = {values:?}"),
                None => writeln!(s, "{name} = {:?}", curve.eval(0.0).0),
            };
        }
        if c.interpolation() != Interpolation::default() {
            let _ = writeln!(s, "interpolation = \"{}\"", c.interpolation().name());
        }
        s
    }
}
