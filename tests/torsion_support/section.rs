//! The per-half-wave 3-DOF section model: the reference for the twist-driven
//! onset of issue 21 (validation 3), independent of the FE code.
//!
//! A level span of length L with held ends, tension H, no sag (small λ²),
//! moving in one shape sin(nπx/L) for all three families: sway y (downwind),
//! plunge z (up) and twist ϑ (about +x, rad). Projecting the equations of a
//! slice onto that shape divides every term by the same ∫sin² = L/2, so the
//! amplitudes q = (y, z, ϑ) obey the per-length equations
//!
//! ```text
//! M q̈ + (C_s + C_a) q̇ + (K_s + K_a) q = 0,
//! M   = diag(m, m, I)                               (kg/m, kg/m, kg·m²/m)
//! K_s = diag(H k², H k², GJ k²),  k = nπ/L          (taut string, twisted rod)
//! C_s = diag(2ζ_y m ω_y, 2ζ_z m ω_z, 2ζ_ϑ I ω_ϑ)     (still-air natural ω)
//! ```
//!
//! The aerodynamic blocks are the quasi-steady force of `docs/aerodynamics.md`
//! with the twist of issue 21 ("Physics"): relative wind U_r = (U − ẏ,
//! −(ż − Rϑ̇)), φ = atan2(U_rz, U_ry), α = θ + φ − ϑ,
//! F_y = ½ρD|U_r|(C_D U_ry − C_L U_rz), F_z = ½ρD|U_r|(C_D U_rz + C_L U_ry),
//! M_x = −½ρD²|U_r|² C_M(α), linearised at rest at the static angle of
//! attack α_s (C' = dC/dα per rad at α_s; C_a = −∂F/∂q̇, K_a = −∂F/∂q):
//!
//! ```text
//! C_a = ½ρDU [  2C_D       C_D' − C_L    −R(C_D' − C_L) ]
//!            [  2C_L       C_L' + C_D    −R(C_L' + C_D) ]
//!            [ −2D C_M     −D C_M'        R D C_M'      ]
//! K_a = ½ρDU² [ 0  0   C_D'   ]
//!             [ 0  0   C_L'   ]
//!             [ 0  0  −D C_M' ]
//! ```
//!
//! The onset is the smallest wind speed at which an eigenvalue of the
//! first-order matrix [[0, 1], [−M⁻¹K, −M⁻¹C]] has a positive real part
//! (nalgebra's dense real Schur form). The derivation is in docs/torsion.md,
//! "Section model".

#![allow(dead_code)]

use nalgebra::{linalg::Schur, Complex, Matrix3, Matrix6};

/// The structure of one half-wave: per unit length, SI units.
#[derive(Debug, Clone, Copy)]
pub struct Structure {
    /// kg/m, mass per length (sway and plunge).
    pub mass: f64,
    /// kg·m²/m, polar inertia per length about the axis.
    pub polar_inertia: f64,
    /// N, tension.
    pub tension: f64,
    /// N·m²/rad, torsional stiffness GJ.
    pub torsional_stiffness: f64,
    /// m, span length L.
    pub span: f64,
    /// Half-waves n (≥ 1).
    pub half_waves: u32,
    /// Structural damping ratios of sway, plunge and twist (of critical, at
    /// the still-air frequencies).
    pub damping_ratio: [f64; 3],
}

impl Structure {
    /// rad/m, the wavenumber nπ/L.
    pub fn wavenumber(&self) -> f64 {
        f64::from(self.half_waves) * std::f64::consts::PI / self.span
    }

    /// rad/s, still-air frequencies of sway, plunge and twist.
    pub fn frequencies(&self) -> [f64; 3] {
        let k = self.wavenumber();
        let string = k * (self.tension / self.mass).sqrt();
        [
            string,
            string,
            k * (self.torsional_stiffness / self.polar_inertia).sqrt(),
        ]
    }
}

/// The coefficients at the static angle of attack: values and slopes per
/// rad, referred to the diameter D (gallop's convention, docs/aerodynamics.md).
#[derive(Debug, Clone, Copy, Default)]
pub struct Aero {
    pub cd: f64,
    pub cd_slope: f64,
    pub cl: f64,
    pub cl_slope: f64,
    pub cm: f64,
    pub cm_slope: f64,
    /// m, reference diameter D.
    pub diameter: f64,
    /// m, rotation radius R (the relative wind is taken R upwind of the axis).
    pub rotation_radius: f64,
    /// kg/m³, air density ρ.
    pub air_density: f64,
}

/// The per-length mass, damping and stiffness matrices at wind speed
/// `speed` (m/s), rows and columns (y, z, ϑ).
pub fn matrices(s: &Structure, a: &Aero, speed: f64) -> (Matrix3<f64>, Matrix3<f64>, Matrix3<f64>) {
    let k2 = s.wavenumber().powi(2);
    let [wy, wz, wt] = s.frequencies();
    let [zy, zz, zt] = s.damping_ratio;
    let mass = Matrix3::from_diagonal(&[s.mass, s.mass, s.polar_inertia].into());
    let structural_damping = Matrix3::from_diagonal(
        &[
            2.0 * zy * s.mass * wy,
            2.0 * zz * s.mass * wz,
            2.0 * zt * s.polar_inertia * wt,
        ]
        .into(),
    );
    let structural_stiffness = Matrix3::from_diagonal(
        &[s.tension * k2, s.tension * k2, s.torsional_stiffness * k2].into(),
    );
    let (d, r) = (a.diameter, a.rotation_radius);
    let q = 0.5 * a.air_density * d * speed; // ½ρDU
    let (sway, plunge) = (a.cd_slope - a.cl, a.cl_slope + a.cd);
    #[rustfmt::skip]
    let aero_damping = q * Matrix3::new(
        2.0 * a.cd,        sway,              -r * sway,
        2.0 * a.cl,        plunge,            -r * plunge,
        -2.0 * d * a.cm,   -d * a.cm_slope,   r * d * a.cm_slope,
    );
    #[rustfmt::skip]
    let aero_stiffness = q * speed * Matrix3::new(
        0.0, 0.0, a.cd_slope,
        0.0, 0.0, a.cl_slope,
        0.0, 0.0, -d * a.cm_slope,
    );
    (
        mass,
        structural_damping + aero_damping,
        structural_stiffness + aero_stiffness,
    )
}

/// The six eigenvalues (1/s) of the first-order system at `speed` (m/s).
pub fn eigenvalues(s: &Structure, a: &Aero, speed: f64) -> Vec<Complex<f64>> {
    let (m, c, k) = matrices(s, a, speed);
    let m_inv = m.try_inverse().expect("positive masses");
    let mut first_order = Matrix6::zeros();
    first_order
        .fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&Matrix3::identity());
    first_order
        .fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(-m_inv * k));
    first_order
        .fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(-m_inv * c));
    Schur::try_new(first_order, 1e-15, 100_000)
        .expect("the Schur iteration converges on a 6x6 matrix")
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect()
}

/// 1/s, the largest real part of the eigenvalues at `speed` (m/s): the growth
/// rate of the least stable motion.
pub fn growth_rate(s: &Structure, a: &Aero, speed: f64) -> f64 {
    eigenvalues(s, a, speed)
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// m/s, the smallest wind speed in (0, `max_speed`] at which the growth rate
/// turns positive, found on a scan of `steps` equal steps and refined by
/// bisection to 1e-10 relative; `None` if the section stays stable.
///
/// A growth rate counts as positive above `1e-12 ·` the largest still-air
/// frequency, so that round-off on an undamped marginal motion at the first
/// scan speed is not taken for an onset.
pub fn onset_speed(s: &Structure, a: &Aero, max_speed: f64, steps: usize) -> Option<f64> {
    let floor = 1e-12 * s.frequencies().iter().copied().fold(0.0, f64::max);
    let unstable = |u: f64| growth_rate(s, a, u) > floor;
    let step = max_speed / steps as f64;
    let mut previous = step * 1e-3; // just above still air
    if unstable(previous) {
        return Some(previous);
    }
    for i in 1..=steps {
        let speed = step * i as f64;
        if unstable(speed) {
            let (mut lo, mut hi) = (previous, speed);
            while hi - lo > 1e-10 * hi {
                let mid = 0.5 * (lo + hi);
                if unstable(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        previous = speed;
    }
    None
}
