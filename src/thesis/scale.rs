//! Similitude of a conductor span and its wind-tunnel model (thesis sec. 4.3,
//! eq. 4.15–4.27, and Appendix II).
//!
//! Every factor is a ratio model / prototype, as in Appendix II (eq. A.28) and
//! eq. 4.15 (`M_m / M_p`); the definition printed in sec. 4.2.2 is the inverse.
//! With gravity unscaled the pi numbers of eq. 4.11 give `Δ_t = sqrt(Δ_l)`
//! (eq. 4.18), `Δ_U = sqrt(Δ_l)` (4.25), `Δ_ω = 1/sqrt(Δ_l)` (4.27),
//! `Δ_M = Δ_ρ Δ_l²` (4.22, mass per length) and `Δ_F = Δ_M Δ_l` (4.23).
//!
//! Distorted model (Appendix II B): the model keeps its length but the
//! cross-section is scaled by `Δ_D = D_m / D_p`, and the distortion factor is
//! `ϑ = Δ_D / Δ_l` (eq. A.30). The dynamic factors then use `Δ_D` in place of
//! `Δ_l` (eq. A.32–A.35, A.44–A.47). The springs follow from the model mass and
//! frequency, `K = ω_m² M_m` (eq. A.36–A.39), shared by four springs (A.40).
//!
//! [`ScaleResult::flags`] lists each number the thesis prints that disagrees
//! with its own inputs by more than its printed precision.

use super::{positive, Comparison, ThesisResult};
use std::fmt;

/// The full-scale span.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Prototype {
    /// m, span length.
    pub span_m: f64,
    /// m, conductor diameter.
    pub diameter_m: f64,
    /// kg/m, mass per length.
    pub mass_per_length_kg_m: f64,
    /// kg/m³, density of the material the density factor refers to.
    pub density_kg_m3: f64,
    /// rad/s, horizontal natural frequency.
    pub omega_x_rad_s: f64,
    /// rad/s, vertical natural frequency.
    pub omega_y_rad_s: f64,
}

impl Prototype {
    /// Table 4.2 (span 142 m, D = 35.56 mm, 2.375 kg/m, aluminium 2700 kg/m³)
    /// with the frequencies of eq. A.38 (39.02 rad/s in both directions).
    pub fn thesis() -> Self {
        Self {
            span_m: 142.0,
            diameter_m: 0.03556,
            mass_per_length_kg_m: 2.375,
            density_kg_m3: 2700.0,
            omega_x_rad_s: 39.02,
            omega_y_rad_s: 39.02,
        }
    }
}

/// How the model's diameter is chosen.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum ModelDiameter {
    /// m, the model's diameter.
    Diameter(f64),
    /// Distortion factor ϑ: `D_m = ϑ Δ_l D_p` (eq. A.30, A.42).
    DistortionFactor(f64),
}

/// The wind-tunnel model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Model {
    /// m, model length.
    pub length_m: f64,
    pub diameter: ModelDiameter,
    /// kg/m³, density of the model's material.
    pub density_kg_m3: f64,
}

/// kg/m³, density assumed for the steel rod of Appendix II F; the thesis does
/// not print it (a gallop assumption, typical structural steel).
pub const STEEL_DENSITY_KG_M3: f64 = 7850.0;

impl Model {
    /// Appendix II A–D: a 0.3 m piece of the real conductor.
    pub fn actual_cable() -> Self {
        Self {
            length_m: 0.3,
            diameter: ModelDiameter::Diameter(0.03556),
            density_kg_m3: 2700.0,
        }
    }

    /// Appendix II F–I: the 0.3 m steel rod of 18.5 mm tested in the tunnel.
    pub fn steel_rod() -> Self {
        Self {
            length_m: 0.3,
            diameter: ModelDiameter::Diameter(0.0185),
            density_kg_m3: STEEL_DENSITY_KG_M3,
        }
    }

    /// Appendix II F, eq. A.42: the design with distortion factor 200.
    pub fn distortion_200() -> Self {
        Self {
            length_m: 0.3,
            diameter: ModelDiameter::DistortionFactor(200.0),
            density_kg_m3: STEEL_DENSITY_KG_M3,
        }
    }
}

/// The similitude factors (model / prototype) and the spring design.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScaleFactors {
    /// Δ_l = L_m / L_p.
    pub length: f64,
    /// Δ_D = D_m / D_p.
    pub diameter: f64,
    /// ϑ = Δ_D / Δ_l.
    pub distortion: f64,
    /// Δ_U = sqrt(Δ_D).
    pub velocity: f64,
    /// Δ_ω = 1 / sqrt(Δ_D).
    pub frequency: f64,
    /// Δ_t = sqrt(Δ_D).
    pub time: f64,
    /// Δ_ρ = ρ_m / ρ_p.
    pub density: f64,
    /// Δ_M = Δ_ρ Δ_D², mass per length.
    pub mass_per_length: f64,
    /// Δ_F = Δ_M Δ_D, force per length.
    pub force_per_length: f64,
    /// Δ_K = Δ_M Δ_ω² = Δ_ρ Δ_D, stiffness of the supports per length of conductor.
    pub stiffness: f64,
}

/// Model dimensions and springs.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModelDesign {
    /// m, diameter of a geometrically similar model, `Δ_l D_p` (eq. A.29).
    pub undistorted_diameter_m: f64,
    /// m, model diameter.
    pub diameter_m: f64,
    /// kg, model mass `Δ_M m_p L_m`.
    pub mass_kg: f64,
    /// rad/s, model frequencies `Δ_ω ω_p`.
    pub omega_x_rad_s: f64,
    pub omega_y_rad_s: f64,
    /// N/m, total support stiffness `ω_m² M_m` per direction (eq. A.39).
    pub kx_total_n_m: f64,
    pub ky_total_n_m: f64,
    /// N/m, each of the four springs per direction (eq. A.40).
    pub kx_per_spring_n_m: f64,
    pub ky_per_spring_n_m: f64,
}

/// A number the thesis prints that its own inputs do not give.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Flag {
    pub comparison: Comparison,
    /// Why they differ, as far as it can be traced.
    pub note: String,
}

/// Which Appendix II case a result reproduces, so that its printed numbers can
/// be set beside gallop's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ThesisCase {
    /// Appendix II A–D (actual cable model).
    ActualCable,
    /// Appendix II F–I (18.5 mm steel rod).
    SteelRod,
    /// Appendix II F, eq. A.42–A.43 (distortion factor 200).
    Distortion200,
}

/// Output of [`scale_model`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScaleResult {
    pub prototype: Prototype,
    pub model: Model,
    pub factors: ScaleFactors,
    pub design: ModelDesign,
    /// Printed numbers gallop reproduces within their printed precision.
    pub agreements: Vec<Comparison>,
    /// Printed numbers gallop does not reproduce.
    pub flags: Vec<Flag>,
}

/// Computes the similitude factors and spring design of a model; with `case`
/// set, sorts the thesis's printed numbers for that case into agreements and
/// flags.
///
/// # Errors
/// [`super::ThesisError::Invalid`] for any non-positive length, diameter,
/// mass, density, frequency or distortion factor.
pub fn scale_model(
    prototype: &Prototype,
    model: &Model,
    case: Option<ThesisCase>,
) -> ThesisResult<ScaleResult> {
    let span = positive("prototype.span_m", prototype.span_m)?;
    let d_p = positive("prototype.diameter_m", prototype.diameter_m)?;
    let m_p = positive(
        "prototype.mass_per_length_kg_m",
        prototype.mass_per_length_kg_m,
    )?;
    let rho_p = positive("prototype.density_kg_m3", prototype.density_kg_m3)?;
    let wx_p = positive("prototype.omega_x_rad_s", prototype.omega_x_rad_s)?;
    let wy_p = positive("prototype.omega_y_rad_s", prototype.omega_y_rad_s)?;
    let l_m = positive("model.length_m", model.length_m)?;
    let rho_m = positive("model.density_kg_m3", model.density_kg_m3)?;

    let length = l_m / span;
    let d_m = match model.diameter {
        ModelDiameter::Diameter(d) => positive("model.diameter", d)?,
        ModelDiameter::DistortionFactor(g) => {
            positive("model.distortion_factor", g)? * length * d_p
        }
    };
    let diameter = d_m / d_p;
    let density = rho_m / rho_p;
    let mass_per_length = density * diameter * diameter;
    let frequency = 1.0 / diameter.sqrt();
    let factors = ScaleFactors {
        length,
        diameter,
        distortion: diameter / length,
        velocity: diameter.sqrt(),
        frequency,
        time: diameter.sqrt(),
        density,
        mass_per_length,
        force_per_length: mass_per_length * diameter,
        stiffness: mass_per_length * frequency * frequency,
    };
    let mass = mass_per_length * m_p * l_m;
    let (wx, wy) = (frequency * wx_p, frequency * wy_p);
    let (kx, ky) = (wx * wx * mass, wy * wy * mass);
    let design = ModelDesign {
        undistorted_diameter_m: length * d_p,
        diameter_m: d_m,
        mass_kg: mass,
        omega_x_rad_s: wx,
        omega_y_rad_s: wy,
        kx_total_n_m: kx,
        ky_total_n_m: ky,
        kx_per_spring_n_m: kx / 4.0,
        ky_per_spring_n_m: ky / 4.0,
    };
    let mut result = ScaleResult {
        prototype: *prototype,
        model: *model,
        factors,
        design,
        agreements: Vec::new(),
        flags: Vec::new(),
    };
    if let Some(case) = case {
        result.compare_with_thesis(case);
    }
    Ok(result)
}

/// The three Appendix II cases (actual cable, 18.5 mm steel rod, distortion
/// factor 200) with the thesis's prototype, each compared with the thesis.
///
/// # Errors
/// None in practice (the inputs are fixed and valid); the `Result` is that of
/// [`scale_model`].
pub fn appendix_ii_cases() -> ThesisResult<Vec<ScaleResult>> {
    let p = Prototype::thesis();
    [
        (Model::actual_cable(), ThesisCase::ActualCable),
        (Model::steel_rod(), ThesisCase::SteelRod),
        (Model::distortion_200(), ThesisCase::Distortion200),
    ]
    .iter()
    .map(|(m, c)| scale_model(&p, m, Some(*c)))
    .collect()
}

/// A printed number, its printed precision (half a unit of its last digit),
/// gallop's value and the explanation used if they disagree.
struct Printed {
    quantity: &'static str,
    value: f64,
    half_unit: f64,
    gallop: f64,
    note: &'static str,
}

const NOTE_DELTA_L: &str = "the thesis computes with Delta_l = 2.4e-3 (= 1/416.67, close to \
                            0.34/142, the tunnel width over the span) although it prints \
                            0.3/142 = 2.1e-3";

impl ScaleResult {
    /// Sorts the numbers the thesis prints for `case` into agreements and
    /// flags.
    fn compare_with_thesis(&mut self, case: ThesisCase) {
        let rows = match case {
            ThesisCase::ActualCable => actual_cable_prints(&self.factors, &self.design),
            ThesisCase::SteelRod => steel_rod_prints(&self.factors, &self.design),
            ThesisCase::Distortion200 => distortion_200_prints(&self.factors, &self.design),
        };
        for p in rows {
            self.sort(p);
        }
    }

    /// An agreement if gallop's value lies within the printed precision, else
    /// a flag with the print's note.
    fn sort(&mut self, p: Printed) {
        let c = Comparison::new(p.quantity, p.value, p.gallop);
        // A relative allowance of 1e-12 absorbs round-off in exact prints.
        if (p.gallop - p.value).abs() <= p.half_unit + 1e-12 * p.value.abs() {
            self.agreements.push(c);
        } else {
            self.flags.push(Flag {
                comparison: c,
                note: p.note.to_string(),
            });
        }
    }
}

/// Appendix II A–D, the actual cable model.
fn actual_cable_prints(f: &ScaleFactors, d: &ModelDesign) -> Vec<Printed> {
    vec![
        Printed {
            quantity: "eq. A.28: length factor Delta_l",
            value: 2.1e-3,
            half_unit: 0.05e-3,
            gallop: f.length,
            note: "",
        },
        Printed {
            quantity: "eq. A.29: undistorted model diameter (mm)",
            value: 0.08534,
            half_unit: 0.000005,
            gallop: 1e3 * d.undistorted_diameter_m,
            note: NOTE_DELTA_L,
        },
        Printed {
            quantity: "eq. A.31: distortion factor 1/Delta_l",
            value: 416.67,
            half_unit: 0.005,
            gallop: f.distortion,
            note: NOTE_DELTA_L,
        },
        Printed {
            quantity: "eq. A.32: velocity factor Delta_U",
            value: 1.0,
            half_unit: 0.0,
            gallop: f.velocity,
            note: "",
        },
        Printed {
            quantity: "eq. A.34: frequency factor Delta_omega",
            value: 1.0,
            half_unit: 0.0,
            gallop: f.frequency,
            note: "",
        },
        Printed {
            quantity: "eq. A.35: mass factor Delta_M",
            value: 1.0,
            half_unit: 0.0,
            gallop: f.mass_per_length,
            note: "",
        },
        Printed {
            quantity: "eq. A.39: model mass M_m (kg)",
            value: 0.7125,
            half_unit: 0.00005,
            gallop: d.mass_kg,
            note: "",
        },
        Printed {
            quantity: "eq. A.39: total stiffness K_x (N/m)",
            value: 1084.48,
            half_unit: 0.005,
            gallop: d.kx_total_n_m,
            note: "39.02^2 x 0.7125 = 1084.83; the printed value belongs to \
                   omega = 39.014 rad/s (0.03 % off)",
        },
        Printed {
            quantity: "eq. A.40: stiffness per spring k_x (N/m)",
            value: 271.2,
            half_unit: 0.05,
            gallop: d.kx_per_spring_n_m,
            note: "",
        },
    ]
}

/// Appendix II F–I, the 18.5 mm steel rod.
fn steel_rod_prints(f: &ScaleFactors, d: &ModelDesign) -> Vec<Printed> {
    vec![
        Printed {
            quantity: "App. II F: diameter factor Delta'_D",
            value: 0.52,
            half_unit: 0.005,
            gallop: f.diameter,
            note: "",
        },
        Printed {
            quantity: "App. II F: distortion factor",
            value: 217.0,
            half_unit: 0.5,
            gallop: f.distortion,
            note: NOTE_DELTA_L,
        },
        Printed {
            quantity: "eq. A.44: velocity factor Delta_U",
            value: 0.721,
            half_unit: 0.0005,
            gallop: f.velocity,
            note: "",
        },
        Printed {
            quantity: "eq. A.47: frequency factor Delta_omega",
            value: 1.38,
            half_unit: 0.005,
            gallop: f.frequency,
            note: "1/sqrt(0.5202) = 1.3864: the thesis truncates to 1.38",
        },
        Printed {
            quantity: "App. II I: total stiffness K_x (N/m)",
            value: 1624.77,
            half_unit: 0.005,
            gallop: d.kx_total_n_m,
            note: "the printed value follows from the truncated Delta_omega = 1.38 \
                   (with steel at 7850 kg/m^3 against aluminium at 2700 kg/m^3)",
        },
        Printed {
            quantity: "App. II I: stiffness per spring k_x (N/m)",
            value: 345.67,
            half_unit: 0.005,
            gallop: d.kx_per_spring_n_m,
            note: "K_x/4 is 406.19 N/m even with the printed K_x = 1624.77 N/m",
        },
    ]
}

/// Appendix II F, eq. A.42–A.43, distortion factor 200.
fn distortion_200_prints(f: &ScaleFactors, d: &ModelDesign) -> Vec<Printed> {
    vec![
        Printed {
            quantity: "eq. A.42: diameter factor Delta_D = 200 Delta_l",
            value: 0.48,
            half_unit: 0.005,
            gallop: f.diameter,
            note: NOTE_DELTA_L,
        },
        Printed {
            quantity: "eq. A.43: model diameter D'_m (mm)",
            value: 17.06,
            half_unit: 0.005,
            gallop: 1e3 * d.diameter_m,
            note: NOTE_DELTA_L,
        },
    ]
}

impl fmt::Display for ScaleResult {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = &self.factors;
        let d = &self.design;
        writeln!(
            f,
            "Scale model: L_m = {} m for a {} m span (factors model/prototype)",
            self.model.length_m, self.prototype.span_m
        )?;
        for (name, v) in [
            ("length Delta_l", s.length),
            ("diameter Delta_D", s.diameter),
            ("distortion Delta_D/Delta_l", s.distortion),
            ("velocity Delta_U", s.velocity),
            ("frequency Delta_omega", s.frequency),
            ("time Delta_t", s.time),
            ("density Delta_rho", s.density),
            ("mass per length Delta_M", s.mass_per_length),
            ("force per length Delta_F", s.force_per_length),
            ("stiffness Delta_K", s.stiffness),
        ] {
            writeln!(f, "  {name:<28} {v:>14.6e}")?;
        }
        writeln!(
            f,
            "  model diameter {:.4} mm (undistorted {:.5} mm), mass {:.5} kg",
            1e3 * d.diameter_m,
            1e3 * d.undistorted_diameter_m,
            d.mass_kg
        )?;
        writeln!(
            f,
            "  omega_x {:.4} rad/s, omega_y {:.4} rad/s",
            d.omega_x_rad_s, d.omega_y_rad_s
        )?;
        writeln!(
            f,
            "  K_x {:.3} N/m ({:.3} per spring), K_y {:.3} N/m ({:.3} per spring)",
            d.kx_total_n_m, d.kx_per_spring_n_m, d.ky_total_n_m, d.ky_per_spring_n_m
        )?;
        if !self.agreements.is_empty() {
            writeln!(f, "Thesis numbers reproduced:")?;
            for c in &self.agreements {
                writeln!(
                    f,
                    "  {:<52} thesis {:>12.6} gallop {:>12.6}",
                    c.quantity, c.thesis, c.gallop
                )?;
            }
        }
        if !self.flags.is_empty() {
            writeln!(f, "Thesis numbers flagged:")?;
            for fl in &self.flags {
                let c = &fl.comparison;
                writeln!(
                    f,
                    "  {:<52} thesis {:>12.6} gallop {:>12.6} ({:+.2} %)",
                    c.quantity,
                    c.thesis,
                    c.gallop,
                    100.0 * c.relative_difference
                )?;
                writeln!(f, "    {}", fl.note)?;
            }
        }
        Ok(())
    }
}
