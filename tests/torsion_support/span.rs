//! The level span of issue 21's validations 3 and 4 (twist-driven onset and
//! growth), built to the section model's assumptions (`section.rs`,
//! docs/torsion.md § Section model): one 100 m span between dead-ends,
//! e = 0, no structural damping, a coefficient table that is exactly linear
//! about the static angle of attack α_s = 0 (`interpolation = "linear"`,
//! rows at ±10°), with C_D + C_L' = 0.7 > 0 (Den Hartog-stable), C_M' > 0
//! and C_M(α_s) = 0 (no mean moment, so no static twist whether or not the
//! statics carry it).
//!
//! Small λ² and small strain: gravity is 1 m/s² and the tension 300 kN, so
//! the sag is 4 mm, λ² ≈ 5e-3 at the test winds and the stretch 3e-5: the
//! in-plane and out-of-plane modes are the same taut-string modes and the
//! twist's length (the unstretched one) is the span's. The mean drag swings
//! the span (by about 30°); the section model's sway and plunge are equal
//! strings, so the swung FE model and the unswung section describe the
//! same motion (and α_s = θ + β = 0 either way).

#![allow(dead_code)]

use super::section::{Aero, Structure};

pub const LENGTH: f64 = 100.0;
/// kg/m.
pub const MASS: f64 = 1.0;
/// kg·m²/m.
pub const POLAR_INERTIA: f64 = 1.0e-5;
/// N·m²/rad.
pub const GJ: f64 = 10.1;
/// m.
pub const DIAMETER: f64 = 0.03;
/// kg/m³.
pub const RHO: f64 = 1.25;
pub const CD: f64 = 1.2;
/// Per rad, at α = 0.
pub const CL_SLOPE: f64 = -0.5;
pub const CM_SLOPE: f64 = 0.3;

/// The case at mean wind `wind` (m/s); `torsion` switches the twist DOF on.
/// A Newmark solver of step `dt` (s) over `duration` (s) for transients.
pub fn case(wind: f64, torsion: bool, dt: f64, duration: f64) -> String {
    let ten = 10f64.to_radians();
    let twist = if torsion {
        format!("torsional_stiffness = {GJ}\npolar_inertia = {POLAR_INERTIA}\n")
    } else {
        String::new()
    };
    format!(
        "title = \"twist-driven onset\"\ngravity = 1.0\n\
         [conductor]\ndiameter = {DIAMETER}\nmass_per_length = {MASS}\nea = 1.0e10\n{twist}\
         [[support]]\nx = 0.0\nz = 40.0\nkind = \"dead-end\"\n\
         [[support]]\nx = {LENGTH}\nz = 40.0\nkind = \"dead-end\"\n\
         [tension]\nhorizontal = 3.0e5\n[mesh]\nelements_per_span = 100\n\
         [damping]\nratio = 0.0\n\
         [aero]\nangle_deg = [-10.0, 10.0, 180.0]\ncd = {CD}\n\
         cl = [{cl_minus:.17e}, {cl_plus:.17e}, 0.0]\ncm = [{cm_minus:.17e}, {cm_plus:.17e}, 0.0]\n\
         interpolation = \"linear\"\n\
         [wind]\nspeed = {wind}\nair_density = {RHO}\n\
         [solver]\nscheme = \"newmark\"\ndt = {dt}\nduration = {duration}\noutput_every = 1\n",
        cl_minus = -CL_SLOPE * ten,
        cl_plus = CL_SLOPE * ten,
        cm_minus = -CM_SLOPE * ten,
        cm_plus = CM_SLOPE * ten,
    )
}

/// The section model of the span's half-wave `n` at the static tension
/// `tension` (N, the FE state's: the wind changes it by 1e-4).
pub fn section_model(tension: f64, n: u32) -> (Structure, Aero) {
    (
        Structure {
            mass: MASS,
            polar_inertia: POLAR_INERTIA,
            tension,
            torsional_stiffness: GJ,
            span: LENGTH,
            half_waves: n,
            damping_ratio: [0.0; 3],
        },
        Aero {
            cd: CD,
            cl_slope: CL_SLOPE,
            cm_slope: CM_SLOPE,
            diameter: DIAMETER,
            rotation_radius: 0.5 * DIAMETER,
            air_density: RHO,
            ..Aero::default()
        },
    )
}
