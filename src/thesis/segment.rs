//! The thesis's 2-DOF conductor-segment model (eq. 2.36–2.37 bare, 3.1–3.7
//! iced with inclined wind and structural damping), integrated by fixed-step
//! RK4 as in the thesis.
//!
//! The segment is one mode per direction: the string term `-T ∂²/∂s²` becomes
//! `m ω² (·)` with the frequencies of Table 3.2 (39.35 rad/s horizontal,
//! 39.19 rad/s vertical). Those are the 0.3 m wind-tunnel model's frequencies
//! (√(1084.48/0.7125) = 39.01 rad/s), not a 142 m span's: with sag l/8 that
//! span's fundamental is below 1 rad/s (see [`string_omega_rad_s`]). They are
//! kept as defaults to reproduce the thesis's setting.
//!
//! Equations, in section-plane axes y (downwind) and z (up), displacement from
//! the still-air static equilibrium (so the weight of eq. 2.66 drops out; the
//! mean wind force remains and acts as a step load at t = 0, which is what sets
//! a conductor at rest into motion in the thesis):
//!
//! ```text
//! m ÿ + 2 ζ m ω_x ẏ + m ω_x² y = F_y(ẏ, ż)
//! m z̈ + 2 ζ m ω_z ż + m ω_z² z = F_z(ẏ, ż),   ω_z² = ω_y² (1 + 8 λ² / π⁴)
//! ```
//!
//! `m` is the conductor's mass per length plus the ice's (Table 3.1) and ζ the
//! thesis's "damping factor" read as a fraction of critical damping
//! (`C_SX = 2 ζ m ω_x`, eq. 3.6–3.7). The `8 λ²/π⁴` term is Irvine's
//! additional tension `h(t) = (EA/L_e)(m g/H) ∫ v dx` projected on the first
//! symmetric mode `sin(π x / l)` (Galerkin), with Irvine's dimensionless
//! `λ² = (m g l/H)² l / (H L_e/(EA))` ([`irvine_lambda_sq`]); λ² = 0 (the
//! default) switches the sag coupling off.
//!
//! Forces ([`ForceModel`]): (a) the thesis's linearised forces (eq. 2.61, 2.63,
//! with the velocity term `2 Ẋ C_X3` of eq. 2.69–2.70 rather than the
//! displacement printed in eq. 3.3–3.7), or (b) the full relative-velocity
//! forces of [`super::forces`]. Outputs are in the thesis's axes X (downwind)
//! and Y (down, sag positive): `X = y`, `Y = -z`.

use super::forces::{QuasiSteadyCoefficients, SectionAero, ThesisLinearised};
use super::{
    check, damping_ratio, finite, inclination, non_negative, positive, Rule, ThesisError,
    ThesisResult,
};
use crate::error::IntegrateError;
use crate::orbit;
use nalgebra::{linalg::Schur, Matrix4};
use std::f64::consts::PI;
use std::fmt;

/// RK4's stability limit on the imaginary axis: `|λ| dt <= 2√2`.
pub const RK4_STABILITY_LIMIT: f64 = 2.0 * std::f64::consts::SQRT_2;
/// Most RK4 steps a run may take.
const MAX_STEPS: f64 = 1e8;
/// Most samples a run may keep.
const MAX_SAMPLES: f64 = 1e7;

/// Which aerodynamic forces drive the segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ForceModel {
    /// (a) The thesis's forces linearised in the velocities (eq. 2.61, 2.63).
    ThesisLinearised,
    /// (b) Full quasi-steady forces from the relative wind, no small angles.
    RelativeVelocity,
}

/// Parameters of a segment run. [`Default`] is the bare conductor of Table 3.1
/// and sec. 2.5 at U = 5 m/s.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SegmentParams {
    /// m/s, wind speed U.
    pub wind_speed_m_s: f64,
    /// deg, ice orientation θ from the wind direction (enters the angle of
    /// attack of force model (b); the constant coefficients are chosen for it).
    pub theta_deg: f64,
    /// deg, wind inclination β above the horizontal (W = U (cos β, sin β)),
    /// in [−90, 90].
    pub beta_deg: f64,
    /// Structural damping as a fraction of critical, both directions.
    pub damping_ratio: f64,
    /// s, simulated time.
    pub duration_s: f64,
    /// s, RK4 step.
    pub dt_s: f64,
    /// kg/m, bare conductor (Table 3.1: 2.375).
    pub conductor_mass_kg_m: f64,
    /// m², ice cross-section (Table 3.1: 58 mm²; 0 for bare).
    pub ice_area_m2: f64,
    /// kg/m³, ice density (Table 3.1: 917).
    pub ice_density_kg_m3: f64,
    /// m, reference diameter for the forces (Table 3.1: 35.56 mm).
    pub diameter_m: f64,
    /// kg/m³, air density (Table 3.1: 1.25).
    pub rho_air_kg_m3: f64,
    /// rad/s, horizontal frequency (Table 3.2: 39.35).
    pub omega_x_rad_s: f64,
    /// rad/s, vertical frequency without sag coupling (Table 3.2: 39.19).
    pub omega_y_rad_s: f64,
    /// Drag coefficient (sec. 2.5 bare: 1).
    pub c_d: f64,
    /// Lift coefficient (sec. 2.5 bare: 0.65).
    pub c_l: f64,
    /// Irvine's λ² for the sag coupling; 0 switches it off.
    pub lambda_sq: f64,
    pub force_model: ForceModel,
    /// Initial `[X, Y, Ẋ, Ẏ]` in thesis axes (m, m/s), from the static equilibrium.
    pub initial_thesis_axes: [f64; 4],
    /// Keep every n-th step in the time series (1: all).
    pub sample_every: usize,
    /// Per-direction terms of a segment reduced from a finite-element span
    /// ([`super::reduce`]); `None` (the default) is the thesis's segment, one
    /// mass and one damping ratio for both directions.
    pub modal: Option<ModalTerms>,
}

/// The terms that make the segment the two-mode reduction of a
/// finite-element span ([`super::reduce`]): each direction is one mode whose
/// shape φ is normalised to 1 at mid-span.
///
/// Row i of the equations is divided by the mode's effective length
/// `ℓ_i = ∫ φ_i² ds` (m), so that it reads per unit length:
/// `m_i ä_i + 2 ζ_i m_i ω_i ȧ_i + m_i ω_i² a_i = F_i`. The aerodynamic force
/// of row i is the section force at the velocity `(ȧ_i, w_i ȧ_j)`: the other
/// direction's velocity weighted by `w_i = ∫ φ_i φ_j ds / ℓ_i`, which makes
/// the linearised coupling of the two modes that of the Galerkin projection.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ModalTerms {
    /// kg/m, equivalent mass per length `φᵀMφ / ℓ_i` of the horizontal (X)
    /// and vertical (Y) modes.
    pub mass_kg_m: [f64; 2],
    /// Fraction of critical damping of the horizontal and vertical modes.
    pub damping_ratio: [f64; 2],
    /// Weight of the vertical velocity in the horizontal force and of the
    /// horizontal velocity in the vertical force (1: the thesis's segment).
    pub coupling: [f64; 2],
}

impl Default for SegmentParams {
    fn default() -> Self {
        Self {
            wind_speed_m_s: 5.0,
            theta_deg: 0.0,
            beta_deg: 0.0,
            damping_ratio: 0.0,
            duration_s: 5.0,
            dt_s: 1e-3,
            conductor_mass_kg_m: 2.375,
            ice_area_m2: 0.0,
            ice_density_kg_m3: 917.0,
            diameter_m: 0.03556,
            rho_air_kg_m3: 1.25,
            omega_x_rad_s: 39.35,
            omega_y_rad_s: 39.19,
            c_d: 1.0,
            c_l: 0.65,
            lambda_sq: 0.0,
            force_model: ForceModel::ThesisLinearised,
            initial_thesis_axes: [0.0; 4],
            sample_every: 1,
            modal: None,
        }
    }
}

impl SegmentParams {
    /// The iced conductor at θ = 90° of sec. 4.5.2: ice area 58 mm² at
    /// 917 kg/m³ (Table 3.1), C_D = 1.95, C_L = 0.45. (Chapter 5 swaps the two
    /// coefficients to fit the tunnel orbits; set them to get that case.)
    pub fn iced_theta90() -> Self {
        Self {
            theta_deg: 90.0,
            ice_area_m2: 58e-6,
            c_d: 1.95,
            c_l: 0.45,
            ..Self::default()
        }
    }

    /// kg/m, conductor plus ice.
    pub fn mass_per_length(&self) -> f64 {
        self.conductor_mass_kg_m + self.ice_density_kg_m3 * self.ice_area_m2
    }

    /// kg/m, mass per length of the horizontal and vertical equations: the
    /// modal masses of [`ModalTerms`], else conductor plus ice for both.
    pub fn masses(&self) -> [f64; 2] {
        self.modal
            .map_or([self.mass_per_length(); 2], |m| m.mass_kg_m)
    }

    /// Structural damping ratios of the horizontal and vertical equations.
    pub fn damping_ratios(&self) -> [f64; 2] {
        self.modal
            .map_or([self.damping_ratio; 2], |m| m.damping_ratio)
    }

    /// rad/s, vertical frequency with Irvine's sag coupling.
    pub fn omega_z_rad_s(&self) -> f64 {
        self.omega_y_rad_s * (1.0 + 8.0 * self.lambda_sq / PI.powi(4)).sqrt()
    }

    fn validate(&self) -> ThesisResult<()> {
        non_negative("wind_speed_m_s", self.wind_speed_m_s)?;
        finite("theta_deg", self.theta_deg)?;
        // Beyond ±90° the wind would blow from the downwind side: the same
        // case with the axes turned round, so it is refused, not wrapped.
        let beta = self.beta_deg;
        inclination("beta_deg", beta)?;
        let linearised = self.force_model == ForceModel::ThesisLinearised;
        check(
            "beta_deg",
            beta,
            Rule::BelowVertical,
            !(linearised && beta.abs() == 90.0),
        )?;
        damping_ratio("damping_ratio", self.damping_ratio)?;
        positive("duration_s", self.duration_s)?;
        positive("dt_s", self.dt_s)?;
        let at_most_duration = Rule::AtMost {
            other: "duration_s",
            limit: self.duration_s,
        };
        check(
            "dt_s",
            self.dt_s,
            at_most_duration,
            self.dt_s <= self.duration_s,
        )?;
        let steps = self.duration_s / self.dt_s;
        let most = MAX_STEPS;
        check(
            "dt_s",
            self.dt_s,
            Rule::Steps { steps, most },
            steps <= most,
        )?;
        positive("conductor_mass_kg_m", self.conductor_mass_kg_m)?;
        non_negative("ice_area_m2", self.ice_area_m2)?;
        non_negative("ice_density_kg_m3", self.ice_density_kg_m3)?;
        positive("diameter_m", self.diameter_m)?;
        positive("rho_air_kg_m3", self.rho_air_kg_m3)?;
        positive("omega_x_rad_s", self.omega_x_rad_s)?;
        positive("omega_y_rad_s", self.omega_y_rad_s)?;
        non_negative("c_d", self.c_d)?;
        finite("c_l", self.c_l)?;
        non_negative("lambda_sq", self.lambda_sq)?;
        for v in self.initial_thesis_axes {
            finite("initial_thesis_axes", v)?;
        }
        if let Some(m) = &self.modal {
            for v in m.mass_kg_m {
                positive("modal.mass_kg_m", v)?;
            }
            for v in m.damping_ratio {
                damping_ratio("modal.damping_ratio", v)?;
            }
            for v in m.coupling {
                finite("modal.coupling", v)?;
            }
        }
        let every = self.sample_every as f64;
        check(
            "sample_every",
            every,
            Rule::AtLeastOne,
            self.sample_every >= 1,
        )?;
        let (samples, most) = (steps / every, MAX_SAMPLES);
        check(
            "sample_every",
            every,
            Rule::Samples { samples, most },
            samples <= most,
        )?;
        Ok(())
    }
}

/// N, horizontal tension that gives a parabolic mid-span sag of
/// `sag_ratio × span` (eq. 2.45: sag = m g l² / (8 H)).
pub fn tension_for_sag_ratio(mass_per_length: f64, gravity: f64, span: f64, sag_ratio: f64) -> f64 {
    mass_per_length * gravity * span / (8.0 * sag_ratio)
}

/// rad/s, n-th taut-string frequency `n π / l √(H/m)` (eq. 2.18).
pub fn string_omega_rad_s(n: u32, span: f64, tension: f64, mass_per_length: f64) -> f64 {
    f64::from(n) * PI / span * (tension / mass_per_length).sqrt()
}

/// Irvine's dimensionless sag parameter `λ² = (m g l/H)² l / (H L_e / EA)`,
/// with the parabolic `L_e = l (1 + 8 (d/l)²)`, `d = m g l²/(8H)`.
/// The thesis's eq. 2.48 lacks one `1/H` and is not dimensionless.
pub fn irvine_lambda_sq(
    mass_per_length: f64,
    gravity: f64,
    span: f64,
    tension: f64,
    ea: f64,
) -> f64 {
    let w = mass_per_length * gravity;
    let sag = w * span * span / (8.0 * tension);
    let le = span * (1.0 + 8.0 * (sag / span).powi(2));
    (w * span / tension).powi(2) * span / (tension * le / ea)
}

/// One output sample, thesis axes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OrbitSample {
    pub t_s: f64,
    /// m, downwind.
    pub x_m: f64,
    /// m, downward (sag positive).
    pub y_m: f64,
}

/// Shape and growth of the orbit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrbitMetrics {
    /// s, length of the windows at the start and end of the run: five periods
    /// of the lower frequency, at most half the run.
    pub window_s: f64,
    /// m, mean position over the last window (the mean wind's static offset).
    pub mean_x_m: f64,
    pub mean_y_m: f64,
    /// m, peak-to-peak over the last window.
    pub peak_to_peak_x_m: f64,
    pub peak_to_peak_y_m: f64,
    /// deg, direction of the orbit's major axis over the last window, from +X
    /// (downwind) towards +Y (down), in (-90, 90].
    pub major_axis_deg: f64,
    /// Minor over major axis (RMS), 0 for a line, 1 for a circle.
    pub axis_ratio: f64,
    /// m, largest distance from the window's mean, first and last window.
    pub first_amplitude_m: f64,
    pub last_amplitude_m: f64,
    /// 1/s, `ln(last/first) / (time between window centres)`; 0 if the first
    /// window does not move. Not the core envelope rate
    /// ([`orbit::orbit_metrics`], over the last 30 cycles of the major-axis
    /// motion): the segment's two frequencies are nearly equal (39.35 and
    /// 39.19 rad/s), its motion turns between the axes over a 39 s beat, and
    /// over 30 cycles (4.8 s) the major-axis envelope of a decaying segment
    /// can rise (measured: +5.2e-3 1/s against the linearised −2.4e-2 1/s).
    /// The whole-run ratio of the radial amplitude sees the trend.
    pub growth_rate_1_s: f64,
}

/// A finished segment run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SegmentRun {
    pub params: SegmentParams,
    /// "thesis-linearised", "relative-velocity" or "custom".
    pub force_model: &'static str,
    /// kg/m, mass per length of the horizontal and vertical equations
    /// (conductor plus ice for both, unless [`SegmentParams::modal`] is set).
    pub mass_per_length_kg_m: [f64; 2],
    /// rad/s, vertical frequency including the sag coupling.
    pub omega_z_rad_s: f64,
    /// N·s/m², aerodynamic damping matrix at rest in thesis axes (X, Y),
    /// `F ≈ F_mean - C (Ẋ, Ẏ)`.
    pub aero_damping_thesis_axes: [[f64; 2]; 2],
    /// s, largest stable RK4 step estimated from the linearised system.
    pub dt_limit_s: f64,
    /// 1/s, largest real part of the eigenvalues of the system linearised
    /// about the mean-wind equilibrium: positive means it gallops (to first
    /// order), whatever the start of the time series shows.
    pub linear_growth_rate_1_s: f64,
    pub steps: usize,
    pub samples: Vec<OrbitSample>,
    pub metrics: OrbitMetrics,
}

/// The segment's right-hand side, in project axes, state `[y, z, ẏ, ż]`.
struct Dynamics<F> {
    m: [f64; 2],
    k: [f64; 2],
    c: [f64; 2],
    /// [`ModalTerms::coupling`]; `[1, 1]` evaluates the force once.
    coupling: [f64; 2],
    force: F,
}

impl<F: Fn(f64, f64) -> [f64; 2]> Dynamics<F> {
    /// N/m, the force of each row at section velocity (ẏ, ż).
    #[inline]
    fn forces(&self, vy: f64, vz: f64) -> [f64; 2] {
        if self.coupling == [1.0, 1.0] {
            (self.force)(vy, vz)
        } else {
            [
                (self.force)(vy, self.coupling[0] * vz)[0],
                (self.force)(self.coupling[1] * vy, vz)[1],
            ]
        }
    }

    #[inline]
    fn derivative(&self, s: &[f64; 4]) -> [f64; 4] {
        let f = self.forces(s[2], s[3]);
        [
            s[2],
            s[3],
            (f[0] - self.c[0] * s[2] - self.k[0] * s[0]) / self.m[0],
            (f[1] - self.c[1] * s[3] - self.k[1] * s[1]) / self.m[1],
        ]
    }

    /// One classical RK4 step, on the stack. Not the core's
    /// [`crate::integrate::rk4::Rk4`]: that one integrates a sparse
    /// `Structure` and refuses any step above 0.95 × its structural limit,
    /// where the segment is four states whose limit is the thesis's
    /// `2√2 / max |λ|` with the aerodynamic damping ([`linear_analysis`]).
    #[inline]
    fn rk4_step(&self, s: &mut [f64; 4], dt: f64) {
        let add = |a: &[f64; 4], b: &[f64; 4], h: f64| {
            [
                a[0] + h * b[0],
                a[1] + h * b[1],
                a[2] + h * b[2],
                a[3] + h * b[3],
            ]
        };
        let k1 = self.derivative(s);
        let k2 = self.derivative(&add(s, &k1, 0.5 * dt));
        let k3 = self.derivative(&add(s, &k2, 0.5 * dt));
        let k4 = self.derivative(&add(s, &k3, dt));
        for i in 0..4 {
            s[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
    }

    /// N·s/m², `-∂F/∂v` at rest by central differences (project axes).
    fn aero_damping(&self, scale: f64) -> [[f64; 2]; 2] {
        let h = 1e-6 * scale.max(1.0);
        let mut c = [[0.0; 2]; 2];
        for j in 0..2 {
            let mut vp = [0.0; 2];
            vp[j] = h;
            let fp = self.forces(vp[0], vp[1]);
            let fm = self.forces(-vp[0], -vp[1]);
            for i in 0..2 {
                c[i][j] = -(fp[i] - fm[i]) / (2.0 * h);
            }
        }
        c
    }
}

/// Runs the segment with the force model chosen in `params`.
///
/// # Errors
/// [`ThesisError::Invalid`] for invalid parameters (non-positive mass, |β| ≥ 90°
/// with the thesis's forces, ...); [`ThesisError::StepTooLarge`] if `dt_s`
/// exceeds the RK4 limit estimated from the linearised system (the message
/// gives it); [`ThesisError::Integrate`] ([`IntegrateError::Diverged`]) if
/// the state overflows.
pub fn simulate_segment(params: &SegmentParams) -> ThesisResult<SegmentRun> {
    params.validate()?;
    let coefficients = QuasiSteadyCoefficients::new(
        params.rho_air_kg_m3,
        params.diameter_m,
        params.c_d,
        params.c_l,
        0.0,
        0.0,
        params.theta_deg.to_radians(),
    )?;
    match params.force_model {
        ForceModel::ThesisLinearised => {
            let t = ThesisLinearised::new(
                &coefficients,
                params.wind_speed_m_s,
                params.beta_deg.to_radians(),
            )?;
            // Thesis axes: Ẋ = ẏ, Ẏ = -ż; back: F_y = F_X, F_z = -F_Y.
            let force = move |vy: f64, vz: f64| {
                let f = t.force(vy, -vz);
                [f[0], -f[1]]
            };
            run(params, force, "thesis-linearised")
        }
        ForceModel::RelativeVelocity => run_with_aero(params, &coefficients, "relative-velocity"),
    }
}

/// Runs the segment with full relative-velocity forces from `aero` (force
/// model (b) with any [`SectionAero`]); `params.force_model`, `c_d` and `c_l`
/// are not used.
///
/// # Errors
/// As [`simulate_segment`].
pub fn simulate_segment_with<A: SectionAero>(
    params: &SegmentParams,
    aero: &A,
) -> ThesisResult<SegmentRun> {
    params.validate()?;
    run_with_aero(params, aero, "custom")
}

fn run_with_aero<A: SectionAero>(
    params: &SegmentParams,
    aero: &A,
    label: &'static str,
) -> ThesisResult<SegmentRun> {
    let (sin_b, cos_b) = params.beta_deg.to_radians().sin_cos();
    let wind = [params.wind_speed_m_s * cos_b, params.wind_speed_m_s * sin_b];
    let theta = params.theta_deg.to_radians();
    let force = move |vy: f64, vz: f64| {
        let u_rel = [wind[0] - vy, wind[1] - vz];
        aero.force(u_rel, theta + u_rel[1].atan2(u_rel[0]))
    };
    run(params, force, label)
}

fn run<F: Fn(f64, f64) -> [f64; 2]>(
    p: &SegmentParams,
    force: F,
    label: &'static str,
) -> ThesisResult<SegmentRun> {
    let m = p.masses();
    let zeta = p.damping_ratios();
    let (wx, wz) = (p.omega_x_rad_s, p.omega_z_rad_s());
    let dynamics = Dynamics {
        m,
        k: [m[0] * wx * wx, m[1] * wz * wz],
        c: [2.0 * zeta[0] * m[0] * wx, 2.0 * zeta[1] * m[1] * wz],
        coupling: p.modal.map_or([1.0, 1.0], |t| t.coupling),
        force,
    };
    let ca = dynamics.aero_damping(p.wind_speed_m_s);
    let (dt_limit, linear_growth) = linear_analysis(&dynamics, &ca)?;
    if p.dt_s > dt_limit {
        return Err(ThesisError::StepTooLarge {
            dt_s: p.dt_s,
            rate_1_s: RK4_STABILITY_LIMIT / dt_limit,
            limit_s: dt_limit,
        });
    }
    let steps = ((p.duration_s / p.dt_s).round() as usize).max(1);
    let [x0, y0, vx0, vy0] = p.initial_thesis_axes;
    let mut s = [x0, -y0, vx0, -vy0];
    let mut samples = Vec::with_capacity(steps / p.sample_every + 2);
    samples.push(OrbitSample {
        t_s: 0.0,
        x_m: s[0],
        y_m: -s[1],
    });
    for n in 1..=steps {
        dynamics.rk4_step(&mut s, p.dt_s);
        let t = n as f64 * p.dt_s;
        if !s.iter().all(|v| v.is_finite()) {
            return Err(IntegrateError::Diverged {
                t,
                cause: "the state became non-finite".into(),
            }
            .into());
        }
        if n % p.sample_every == 0 || n == steps {
            samples.push(OrbitSample {
                t_s: t,
                x_m: s[0],
                y_m: -s[1],
            });
        }
    }
    let metrics = orbit_metrics(&samples, 2.0 * PI / wx.min(wz));
    // Thesis axes: C_XY = -C_yz, C_YX = -C_zy.
    let aero_damping_thesis_axes = [[ca[0][0], -ca[0][1]], [-ca[1][0], ca[1][1]]];
    Ok(SegmentRun {
        params: *p,
        force_model: label,
        mass_per_length_kg_m: m,
        omega_z_rad_s: wz,
        aero_damping_thesis_axes,
        dt_limit_s: dt_limit,
        linear_growth_rate_1_s: linear_growth,
        steps,
        samples,
        metrics,
    })
}

/// Eigenvalues λ of the state matrix linearised about the mean-wind
/// equilibrium: returns the RK4 step limit `2√2 / max |λ|` (s) and the largest
/// real part (1/s). The limit is the imaginary-axis bound, not the core's
/// [`crate::integrate::stability::rk4_step_limit`]: that one is zero for a
/// growing (galloping) mode, which the thesis integrates.
fn linear_analysis<F: Fn(f64, f64) -> [f64; 2]>(
    d: &Dynamics<F>,
    ca: &[[f64; 2]; 2],
) -> ThesisResult<(f64, f64)> {
    let mut a = Matrix4::zeros();
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    for i in 0..2 {
        a[(2 + i, i)] = -d.k[i] / d.m[i];
        for j in 0..2 {
            let structural = if i == j { d.c[i] } else { 0.0 };
            a[(2 + i, 2 + j)] = -(structural + ca[i][j]) / d.m[i];
        }
    }
    let finite_damping = a.iter().all(|v| v.is_finite());
    check(
        "wind_speed_m_s",
        f64::NAN,
        Rule::FiniteAeroDamping,
        finite_damping,
    )?;
    let eigenvalues = Schur::try_new(a, 1e-14, 10_000)
        .map(|s| s.complex_eigenvalues())
        .ok_or(ThesisError::Eigenvalues {
            system: "the linearised segment",
        })?;
    let rate = eigenvalues.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let growth = eigenvalues
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    Ok((RK4_STABILITY_LIMIT / rate, growth))
}

fn window_stats(samples: &[OrbitSample]) -> (f64, f64, f64) {
    let n = samples.len() as f64;
    let mx = samples.iter().map(|s| s.x_m).sum::<f64>() / n;
    let my = samples.iter().map(|s| s.y_m).sum::<f64>() / n;
    let amp = samples
        .iter()
        .map(|s| (s.x_m - mx).hypot(s.y_m - my))
        .fold(0.0, f64::max);
    (mx, my, amp)
}

fn orbit_metrics(samples: &[OrbitSample], period: f64) -> OrbitMetrics {
    let t_end = samples.last().map_or(0.0, |s| s.t_s);
    let window = (5.0 * period).min(0.5 * t_end);
    // Samples are in time order.
    let first = &samples[..samples.partition_point(|s| s.t_s <= window)];
    let last = &samples[samples.partition_point(|s| s.t_s < t_end - window)..];
    let (_, _, a_first) = window_stats(first);
    let (mx, my, a_last) = window_stats(last);
    let (x, y): (Vec<f64>, Vec<f64>) = last.iter().map(|s| (s.x_m, s.y_m)).unzip();
    let ([major, minor], axis) = orbit::principal_axes(&x, &y);
    let axis_ratio = if major > 0.0 {
        (minor.max(0.0) / major).sqrt()
    } else {
        0.0
    };
    let growth = if a_first > 0.0 && a_last > 0.0 && t_end > window {
        (a_last / a_first).ln() / (t_end - window)
    } else {
        0.0
    };
    OrbitMetrics {
        window_s: window,
        mean_x_m: mx,
        mean_y_m: my,
        peak_to_peak_x_m: orbit::peak_to_peak(&x),
        peak_to_peak_y_m: orbit::peak_to_peak(&y),
        major_axis_deg: axis[1].atan2(axis[0]).to_degrees(),
        axis_ratio,
        first_amplitude_m: a_first,
        last_amplitude_m: a_last,
        growth_rate_1_s: growth,
    }
}

impl fmt::Display for SegmentRun {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.params;
        let m = &self.metrics;
        writeln!(
            f,
            "Segment ({}): U = {} m/s, theta = {} deg, beta = {} deg, zeta = {}, C_D = {}, C_L = {}",
            self.force_model, p.wind_speed_m_s, p.theta_deg, p.beta_deg, p.damping_ratio, p.c_d, p.c_l
        )?;
        let [mx, mz] = self.mass_per_length_kg_m;
        writeln!(
            f,
            "  m = ({mx:.4}, {mz:.4}) kg/m, omega_x = {} rad/s, omega_z = {:.4} rad/s (lambda^2 = {})",
            p.omega_x_rad_s, self.omega_z_rad_s, p.lambda_sq
        )?;
        if let Some(t) = &p.modal {
            writeln!(
                f,
                "  reduced span: damping ratios (X, Y) = ({}, {}), velocity coupling weights = ({:.4}, {:.4})",
                t.damping_ratio[0], t.damping_ratio[1], t.coupling[0], t.coupling[1]
            )?;
        }
        writeln!(
            f,
            "  RK4: {} steps of {} s (limit {:.5} s) to t = {} s",
            self.steps, p.dt_s, self.dt_limit_s, p.duration_s
        )?;
        let c = &self.aero_damping_thesis_axes;
        writeln!(
            f,
            "  aero damping (X, Y) N s/m^2: [[{:.4e}, {:.4e}], [{:.4e}, {:.4e}]]",
            c[0][0], c[0][1], c[1][0], c[1][1]
        )?;
        writeln!(
            f,
            "  last {:.3} s: mean (X, Y) = ({:.4e}, {:.4e}) m, peak-to-peak X = {:.4e} m, Y = {:.4e} m",
            m.window_s, m.mean_x_m, m.mean_y_m, m.peak_to_peak_x_m, m.peak_to_peak_y_m
        )?;
        writeln!(
            f,
            "  major axis {:.2} deg from +X towards +Y (down), axis ratio {:.3}",
            m.major_axis_deg, m.axis_ratio
        )?;
        writeln!(
            f,
            "  amplitude {:.4e} m -> {:.4e} m, growth rate {:.4e} 1/s (linearised: {:.4e} 1/s)",
            m.first_amplitude_m, m.last_amplitude_m, m.growth_rate_1_s, self.linear_growth_rate_1_s
        )
    }
}
