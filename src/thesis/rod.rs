//! The wind-tunnel rod: a rigid rod held at each end by a vertical and a
//! horizontal equivalent spring (thesis sec. 4.5, eq. 4.48–4.90).
//!
//! Degrees of freedom, in the thesis's order (eq. 4.71): `y` vertical (up)
//! and `x` horizontal (downwind) translations of the centre of gravity (m),
//! then `δ` the rotation in the vertical plane and `φ` the rotation in the
//! horizontal plane (rad). End 1 is at `-L1` from the centre of gravity, end 2
//! at `+L2`; the equivalent spring at an end is two real springs (eq. 4.48–4.51).
//!
//! The stiffness matrix is built from the scalar equations 4.67–4.70, which are
//! symmetric: `K_yy = K1 + K3`, `K_yδ = K_δy = -K1 L1 + K3 L2`,
//! `K_δδ = K1 L1² + K3 L2²` (the same with K2, K4 for x and φ). The matrix
//! printed as eq. 4.71 writes the upper coupling with `+` signs; with equal
//! arms and springs the couplings vanish and the printed eigenvalues follow
//! from `λ_t = K/M` and `λ_r = K (L/2)² / I = 3 K/M` with `I = M L²/12`.
//!
//! The two planes do not couple, so the generalised eigenproblem
//! `K φ = λ M φ` is solved per plane (nalgebra's dense symmetric eigensolver on
//! `M^{-1/2} K M^{-1/2}`); degenerate x/y pairs then never mix.

use super::forces::QuasiSteadyCoefficients;
use super::{check, non_negative, positive, Comparison, Rule, ThesisError, ThesisResult};
use nalgebra::{Matrix2, SMatrix};
use std::fmt;

/// Names of the rod's degrees of freedom, in matrix order.
pub const DOF_NAMES: [&str; 4] = ["y", "x", "delta", "phi"];

/// Eigenvalues printed after eq. 4.71 (s⁻²).
pub const THESIS_EIGENVALUES_1_S2: [f64; 2] = [1.5231e3, 4.5692e3];
/// Circular frequencies printed after eq. 4.71 (rad/s).
pub const THESIS_OMEGA_RAD_S: [f64; 2] = [39.02, 67.59];

/// The rod and its supports.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RodParams {
    /// m, rod length.
    pub length_m: f64,
    /// kg, rod mass.
    pub mass_kg: f64,
    /// kg·m², moment of inertia about a transverse axis through the centre of
    /// gravity (both rotations).
    pub inertia_kg_m2: f64,
    /// N/m, vertical equivalent springs `[K1, K3]` at ends 1 and 2.
    pub k_vertical_n_m: [f64; 2],
    /// N/m, horizontal equivalent springs `[K2, K4]` at ends 1 and 2.
    pub k_horizontal_n_m: [f64; 2],
    /// m, distances `[L1, L2]` from the centre of gravity to ends 1 and 2.
    pub lever_arms_m: [f64; 2],
}

impl RodParams {
    /// A uniform rod (`I = M L²/12`) with its springs at the ends
    /// (`L1 = L2 = L/2`), each total stiffness shared equally by the two ends.
    ///
    /// # Errors
    /// [`ThesisError::Invalid`] for a non-positive length, mass or stiffness.
    pub fn uniform(
        length_m: f64,
        mass_kg: f64,
        kx_total_n_m: f64,
        ky_total_n_m: f64,
    ) -> ThesisResult<Self> {
        let length_m = positive("length_m", length_m)?;
        let mass_kg = positive("mass_kg", mass_kg)?;
        let kx = positive("kx_total_n_m", kx_total_n_m)?;
        let ky = positive("ky_total_n_m", ky_total_n_m)?;
        Ok(Self {
            length_m,
            mass_kg,
            inertia_kg_m2: mass_kg * length_m * length_m / 12.0,
            k_vertical_n_m: [0.5 * ky, 0.5 * ky],
            k_horizontal_n_m: [0.5 * kx, 0.5 * kx],
            lever_arms_m: [0.5 * length_m, 0.5 * length_m],
        })
    }

    /// The actual-cable model of Appendix II: L = 0.3 m, M = 0.7125 kg,
    /// K_x = K_y = 1084.48 N/m in total (eq. A.39).
    pub fn appendix_ii() -> Self {
        Self {
            length_m: 0.3,
            mass_kg: 0.7125,
            inertia_kg_m2: 0.7125 * 0.09 / 12.0,
            k_vertical_n_m: [542.24, 542.24],
            k_horizontal_n_m: [542.24, 542.24],
            lever_arms_m: [0.15, 0.15],
        }
    }

    fn validate(&self) -> ThesisResult<()> {
        positive("length_m", self.length_m)?;
        positive("mass_kg", self.mass_kg)?;
        positive("inertia_kg_m2", self.inertia_kg_m2)?;
        for k in self.k_vertical_n_m {
            positive("k_vertical_n_m", k)?;
        }
        for k in self.k_horizontal_n_m {
            positive("k_horizontal_n_m", k)?;
        }
        for l in self.lever_arms_m {
            positive("lever_arms_m", l)?;
        }
        Ok(())
    }

    /// kg, kg·m²: the diagonal mass matrix of eq. 4.71 in [`DOF_NAMES`] order.
    pub fn mass_matrix(&self) -> [[f64; 4]; 4] {
        let (m, i) = (self.mass_kg, self.inertia_kg_m2);
        diag4([m, m, i, i])
    }

    /// N/m, N, N·m: the symmetric stiffness matrix of eq. 4.67–4.70.
    pub fn stiffness_matrix(&self) -> [[f64; 4]; 4] {
        let [l1, l2] = self.lever_arms_m;
        let mut k = [[0.0; 4]; 4];
        for (t, r, [ka, kb]) in [(0, 2, self.k_vertical_n_m), (1, 3, self.k_horizontal_n_m)] {
            k[t][t] = ka + kb;
            k[t][r] = -ka * l1 + kb * l2;
            k[r][t] = k[t][r];
            k[r][r] = ka * l1 * l1 + kb * l2 * l2;
        }
        k
    }

    /// The stiffness matrix as printed in eq. 4.71, couplings `+2k1L1 + 2k3L2`
    /// above the diagonal and `-2k1L1 + 2k3L2` below (not symmetric).
    pub fn stiffness_matrix_as_printed(&self) -> [[f64; 4]; 4] {
        let [l1, l2] = self.lever_arms_m;
        let mut k = self.stiffness_matrix();
        for (t, r, [ka, kb]) in [(0, 2, self.k_vertical_n_m), (1, 3, self.k_horizontal_n_m)] {
            k[t][r] = ka * l1 + kb * l2;
        }
        k
    }
}

fn diag4(d: [f64; 4]) -> [[f64; 4]; 4] {
    let mut m = [[0.0; 4]; 4];
    for (i, v) in d.into_iter().enumerate() {
        m[i][i] = v;
    }
    m
}

/// Plane of a rod mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Plane {
    /// Horizontal plane: x translation and φ rotation.
    Horizontal,
    /// Vertical plane: y translation and δ rotation.
    Vertical,
}

/// What dominates a mode's kinetic energy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ModeKind {
    Translation,
    Rotation,
}

/// One natural mode of the rod.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RodMode {
    pub plane: Plane,
    pub kind: ModeKind,
    /// s⁻², generalised eigenvalue λ = ω².
    pub eigenvalue_1_s2: f64,
    pub omega_rad_s: f64,
    pub frequency_hz: f64,
    /// Mass-normalised shape in [`DOF_NAMES`] order, largest entry positive.
    pub shape: [f64; 4],
}

/// The rod's modes, with the thesis's printed values beside gallop's.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RodModes {
    pub params: RodParams,
    pub dof_names: [&'static str; 4],
    pub mass_matrix: [[f64; 4]; 4],
    pub stiffness_matrix: [[f64; 4]; 4],
    /// Ascending frequency; the horizontal mode first within a degenerate pair.
    pub modes: Vec<RodMode>,
    /// Printed eigenvalues and frequencies after eq. 4.71 against gallop's
    /// lower (translation) and upper (rotation) pair.
    pub comparisons: Vec<Comparison>,
}

/// Solves the rod's generalised eigenproblem `K φ = λ M φ`.
///
/// # Errors
/// [`ThesisError::Invalid`] for non-positive parameters, or if a plane's
/// stiffness is not positive definite (a spring layout that lets the rod move
/// freely).
pub fn rod_modes(params: &RodParams) -> ThesisResult<RodModes> {
    params.validate()?;
    let mm = params.mass_matrix();
    let kk = params.stiffness_matrix();
    let mut modes = Vec::with_capacity(4);
    for (plane, t, r) in [(Plane::Horizontal, 1, 3), (Plane::Vertical, 0, 2)] {
        let s = [mm[t][t].sqrt(), mm[r][r].sqrt()];
        let idx = [t, r];
        let a = Matrix2::from_fn(|i, j| kk[idx[i]][idx[j]] / (s[i] * s[j]));
        let eig = a.symmetric_eigen();
        for c in 0..2 {
            let lambda = eig.eigenvalues[c];
            let admissible = lambda.is_finite() && lambda > 0.0;
            check(
                "stiffness",
                lambda,
                Rule::PositiveEigenvalues { plane },
                admissible,
            )?;
            // Back to physical coordinates: φ = M^{-1/2} v, so φᵀ M φ = 1.
            let v = [
                eig.eigenvectors[(0, c)] / s[0],
                eig.eigenvectors[(1, c)] / s[1],
            ];
            let big = if v[0].abs() >= v[1].abs() { v[0] } else { v[1] };
            let sign = big.signum();
            let mut shape = [0.0; 4];
            shape[t] = sign * v[0];
            shape[r] = sign * v[1];
            // Kinetic-energy share of the translation.
            let e_t = mm[t][t] * v[0] * v[0];
            let kind = if e_t >= 0.5 {
                ModeKind::Translation
            } else {
                ModeKind::Rotation
            };
            let omega = lambda.sqrt();
            modes.push(RodMode {
                plane,
                kind,
                eigenvalue_1_s2: lambda,
                omega_rad_s: omega,
                frequency_hz: omega / (2.0 * std::f64::consts::PI),
                shape,
            });
        }
    }
    modes.sort_by(|a, b| a.eigenvalue_1_s2.total_cmp(&b.eigenvalue_1_s2));
    let lower = modes[0].eigenvalue_1_s2;
    let upper = modes[3].eigenvalue_1_s2;
    let comparisons = vec![
        Comparison::new(
            "eq. 4.71: lower eigenvalue (1/s^2)",
            THESIS_EIGENVALUES_1_S2[0],
            lower,
        ),
        Comparison::new(
            "eq. 4.71: upper eigenvalue (1/s^2)",
            THESIS_EIGENVALUES_1_S2[1],
            upper,
        ),
        Comparison::new(
            "sec. 4.5.1: omega_nx1 = omega_ny1 (rad/s)",
            THESIS_OMEGA_RAD_S[0],
            lower.sqrt(),
        ),
        Comparison::new(
            "sec. 4.5.1: omega_nx2 = omega_ny2 (rad/s)",
            THESIS_OMEGA_RAD_S[1],
            upper.sqrt(),
        ),
        Comparison::new(
            "sec. 4.5.1: omega_nx2 / omega_nx1 (printed to 2 digits)",
            1.7,
            (upper / lower).sqrt(),
        ),
    ];
    Ok(RodModes {
        params: *params,
        dof_names: DOF_NAMES,
        mass_matrix: mm,
        stiffness_matrix: kk,
        modes,
        comparisons,
    })
}

fn write_comparisons(f: &mut fmt::Formatter<'_>, rows: &[Comparison]) -> fmt::Result {
    writeln!(
        f,
        "{:<58} {:>12} {:>12} {:>9}",
        "quantity", "thesis", "gallop", "diff %"
    )?;
    for c in rows {
        writeln!(
            f,
            "{:<58} {:>12.6} {:>12.6} {:>9.3}",
            c.quantity,
            c.thesis,
            c.gallop,
            100.0 * c.relative_difference
        )?;
    }
    Ok(())
}

impl fmt::Display for RodModes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.params;
        writeln!(
            f,
            "Wind-tunnel rod (thesis eq. 4.67-4.71): L = {} m, M = {} kg, I = {:.6e} kg m^2",
            p.length_m, p.mass_kg, p.inertia_kg_m2
        )?;
        writeln!(
            f,
            "{:>4} {:<10} {:<11} {:>14} {:>12} {:>10}   shape (y, x, delta, phi)",
            "mode", "plane", "kind", "lambda 1/s^2", "omega rad/s", "f Hz"
        )?;
        for (n, m) in self.modes.iter().enumerate() {
            writeln!(
                f,
                "{:>4} {:<10} {:<11} {:>14.6e} {:>12.4} {:>10.4}   [{:.4}, {:.4}, {:.4}, {:.4}]",
                n + 1,
                format!("{:?}", m.plane),
                format!("{:?}", m.kind),
                m.eigenvalue_1_s2,
                m.omega_rad_s,
                m.frequency_hz,
                m.shape[0],
                m.shape[1],
                m.shape[2],
                m.shape[3]
            )?;
        }
        write_comparisons(f, &self.comparisons)
    }
}

/// The rod in a horizontal wind, linearised about rest (thesis sec. 4.5.2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RodWindParams {
    /// m/s, mean wind speed (horizontal, along +x).
    pub wind_speed_m_s: f64,
    /// Section coefficients; `diameter` is the rod's (m).
    pub coefficients: QuasiSteadyCoefficients,
    /// Fraction of critical damping of each translation without wind.
    pub structural_damping_ratio: f64,
}

/// Damping of one translation of the rod.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TranslationDamping {
    /// "x" (downwind) or "y" (up).
    pub dof: &'static str,
    /// rad/s, `sqrt(K_tt / M)`.
    pub omega_rad_s: f64,
    /// N·s/m, diagonal aerodynamic damping of the whole rod (full quasi-steady
    /// linearisation, `C_ii L`).
    pub aero_damping_n_s_m: f64,
    /// N·s/m, the thesis's diagonal term: `c_mXX = rho D L U C_D` (eq. 4.88) or
    /// `c_mYY / 2 = rho D L U C_D / 2` (eq. 4.87).
    pub thesis_aero_damping_n_s_m: f64,
    /// `aero_damping / (2 M omega)`.
    pub aero_damping_ratio: f64,
    /// Structural plus aerodynamic.
    pub total_damping_ratio: f64,
}

/// Linear stability of the rod in wind.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RodWindResponse {
    pub wind_speed_m_s: f64,
    /// N·s/m, aerodynamic damping matrix of the translations (x, y up), whole rod.
    pub aero_damping_matrix: [[f64; 2]; 2],
    pub translations: [TranslationDamping; 2],
    /// Den Hartog's coefficient `C_D + dC_L/dα`; negative: vertical galloping
    /// is possible.
    pub den_hartog: f64,
    /// 1/s, largest real part of the eigenvalues of the coupled 4-DOF system
    /// with aerodynamic and structural damping. The rotations are undamped, so
    /// it is never below zero by more than round-off.
    pub max_growth_rate_1_s: f64,
    /// The largest growth rate exceeds round-off (1e-9 of the largest |λ|).
    pub gallops: bool,
    /// m/s, speed at which the vertical total damping ratio reaches zero
    /// (`None` when `C_D + dC_L/dα >= 0`).
    pub onset_wind_speed_m_s: Option<f64>,
}

/// Aerodynamic damping of the rod's translations and its linear stability.
///
/// # Errors
/// [`ThesisError::Invalid`] for invalid rod or wind parameters, or if the
/// eigenvalues of the damped system cannot be computed.
pub fn rod_wind_response(rod: &RodParams, wind: &RodWindParams) -> ThesisResult<RodWindResponse> {
    rod.validate()?;
    let u = non_negative("wind_speed_m_s", wind.wind_speed_m_s)?;
    let zeta_s = non_negative("structural_damping_ratio", wind.structural_damping_ratio)?;
    let c = &wind.coefficients;
    let length = rod.length_m;
    let per_length = c.damping_matrix_horizontal_wind(u);
    let ca = per_length.map(|row| row.map(|v| v * length));
    let kk = rod.stiffness_matrix();
    let mm = rod.mass_matrix();
    let m = rod.mass_kg;
    // Rod DOF order (y, x, δ, φ); the aerodynamic matrix is in (x, y).
    let omega = [(kk[1][1] / m).sqrt(), (kk[0][0] / m).sqrt()];
    let thesis_diag = [
        c.rho_air * c.diameter * length * u * c.c_d,
        0.5 * c.rho_air * c.diameter * length * u * c.c_d,
    ];
    let translation = |i: usize, dof: &'static str| {
        let ratio = ca[i][i] / (2.0 * m * omega[i]);
        TranslationDamping {
            dof,
            omega_rad_s: omega[i],
            aero_damping_n_s_m: ca[i][i],
            thesis_aero_damping_n_s_m: thesis_diag[i],
            aero_damping_ratio: ratio,
            total_damping_ratio: zeta_s + ratio,
        }
    };
    let translations = [translation(0, "x"), translation(1, "y")];

    // Full damping matrix in rod order: structural on translations, 2 ζ M ω.
    let mut cc = [[0.0; 4]; 4];
    let map = [1, 0]; // aero index -> rod DOF
    for i in 0..2 {
        for j in 0..2 {
            cc[map[i]][map[j]] = ca[i][j];
        }
        cc[map[i]][map[i]] += 2.0 * zeta_s * m * omega[i];
    }
    let a = SMatrix::<f64, 8, 8>::from_fn(|i, j| match (i < 4, j < 4) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - 4 == i)),
        (false, true) => -kk[i - 4][j] / mm[i - 4][i - 4],
        (false, false) => -cc[i - 4][j - 4] / mm[i - 4][i - 4],
    });
    let schur =
        nalgebra::linalg::Schur::try_new(a, 1e-14, 10_000).ok_or(ThesisError::Eigenvalues {
            system: "the damped rod",
        })?;
    let eigenvalues = schur.complex_eigenvalues();
    let max_growth = eigenvalues
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    // The rotations carry no damping: their real parts are zero up to
    // round-off, which must not count as galloping.
    let marginal = 1e-9 * eigenvalues.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let den_hartog = c.c_d + c.dcl_dalpha;
    let onset = (den_hartog < 0.0)
        .then(|| 4.0 * m * omega[1] * zeta_s / (-c.rho_air * c.diameter * length * den_hartog));
    Ok(RodWindResponse {
        wind_speed_m_s: u,
        aero_damping_matrix: ca,
        translations,
        den_hartog,
        max_growth_rate_1_s: max_growth,
        gallops: max_growth > marginal,
        onset_wind_speed_m_s: onset,
    })
}

impl fmt::Display for RodWindResponse {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Rod in wind U = {} m/s (quasi-steady, linearised about rest)",
            self.wind_speed_m_s
        )?;
        writeln!(
            f,
            "{:>3} {:>11} {:>14} {:>14} {:>11} {:>11}",
            "dof", "omega rad/s", "c_aero N s/m", "thesis N s/m", "zeta_aero", "zeta_total"
        )?;
        for t in &self.translations {
            writeln!(
                f,
                "{:>3} {:>11.4} {:>14.6e} {:>14.6e} {:>11.3e} {:>11.3e}",
                t.dof,
                t.omega_rad_s,
                t.aero_damping_n_s_m,
                t.thesis_aero_damping_n_s_m,
                t.aero_damping_ratio,
                t.total_damping_ratio
            )?;
        }
        writeln!(f, "C_D + dC_L/dalpha = {:.4}", self.den_hartog)?;
        writeln!(
            f,
            "largest growth rate = {:.4e} 1/s: {}",
            self.max_growth_rate_1_s,
            if self.gallops { "gallops" } else { "stable" }
        )?;
        match self.onset_wind_speed_m_s {
            Some(u) => writeln!(f, "vertical galloping onset U = {u:.4} m/s"),
            None => writeln!(f, "no vertical galloping onset (C_D + dC_L/dalpha >= 0)"),
        }
    }
}
