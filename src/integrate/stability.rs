//! Stability limit of explicit RK4 for the discretised model.
//!
//! Every eigenvalue s of the damped model (s² M + s C + K) x = 0 is a root of
//! the scalar s² + γ s + k = 0 with γ = x*Cx / x*Mx and k = x*Kx / x*Mx, so
//! two modes bound the step. The fastest mode: a short Lanczos run on the
//! pencil (K, M) gives the highest eigenvalue ω²_max and its Ritz vector x,
//! whose damping is c = xᵀ C x / xᵀ M x (with Rayleigh damping the fastest
//! modes are often overdamped, and then the real root limits the step, not
//! ω). The most damped mode, looked for when C holds the elements' own
//! dashpots ([`Structure::has_element_dashpots`]): Lanczos on (C, M) gives
//! the largest rate γ_max and its Ritz vector y, with k = yᵀ K y / yᵀ M y; a
//! dashpot on a light DOF (a torsional damper on one conductor's polar
//! inertia) makes γ_max far larger than ω_max, and its real root −γ_max
//! must stay within RK4's reach on the negative real axis (−2.785). For
//! each mode the limit is the largest dt with |R(s dt)| ≤ 1 for both roots,
//! R(z) = 1 + z + z²/2 + z³/6 + z⁴/24, found by bisection; the smaller one
//! is reduced by [`SAFETY`] because Ritz values approach the extremes from
//! below. Without dashpots only the fastest mode is used, as before them.

use super::{dot, Structure};
use crate::error::SolveError;
use crate::linalg::{shared_pattern_mul, SpdSolver};

/// Lanczos steps for the highest eigenvalue.
const LANCZOS_STEPS: usize = 40;
/// Fraction of the computed limit that is accepted.
pub const SAFETY: f64 = 0.95;

/// The RK4 stability limit of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4Limit {
    /// s, largest accepted step.
    pub dt: f64,
    /// rad/s, highest natural frequency (estimate).
    pub omega_max: f64,
    /// 1/s, damping c of that mode (s² + c s + ω² = 0).
    pub damping: f64,
    /// The most damped mode, for a model with the elements' dashpots.
    pub most_damped: Option<DampedMode>,
}

/// The most damped mode of a model: s² + γ s + ω² = 0 with γ the largest
/// xᵀ C x / xᵀ M x (estimate) and ω² = xᵀ K x / xᵀ M x of its Ritz vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedMode {
    /// 1/s, γ.
    pub damping: f64,
    /// rad/s, ω.
    pub omega: f64,
    /// s, RK4's limit on its roots, [`SAFETY`] included.
    pub dt: f64,
}

impl Rk4Limit {
    /// Whether the most damped mode, not the fastest, sets [`Self::dt`].
    pub fn limited_by_damping(&self) -> bool {
        self.most_damped.is_some_and(|m| m.dt == self.dt)
    }

    /// 1/s, the damping rate of the mode that sets [`Self::dt`].
    pub fn limiting_damping(&self) -> f64 {
        match self.most_damped {
            Some(m) if self.limited_by_damping() => m.damping,
            _ => self.damping,
        }
    }
}

/// |R(z)| for RK4's stability polynomial at complex z = (re, im).
fn rk4_amplification(re: f64, im: f64) -> f64 {
    // Horner on 1 + z (1 + z/2 (1 + z/3 (1 + z/4))).
    let (mut pr, mut pi) = (1.0, 0.0);
    for k in [4.0, 3.0, 2.0, 1.0] {
        let (a, b) = (re / k, im / k);
        (pr, pi) = (1.0 + a * pr - b * pi, a * pi + b * pr);
    }
    pr.hypot(pi)
}

/// s, largest step for which RK4 is stable on the roots of s² + c s + ω² = 0.
pub fn rk4_step_limit(omega: f64, c: f64) -> f64 {
    let disc = 0.25 * c * c - omega * omega;
    let roots = if disc >= 0.0 {
        let r = disc.sqrt();
        [(-0.5 * c + r, 0.0), (-0.5 * c - r, 0.0)]
    } else {
        let r = (-disc).sqrt();
        [(-0.5 * c, r), (-0.5 * c, -r)]
    };
    let stable = |dt: f64| {
        roots
            .iter()
            .all(|(re, im)| rk4_amplification(re * dt, im * dt) <= 1.0 + 1e-12)
    };
    let scale = roots
        .iter()
        .map(|(re, im)| re.hypot(*im))
        .fold(0.0, f64::max);
    if scale == 0.0 {
        return f64::INFINITY;
    }
    // The stable region reaches |z| ≈ 2.79 on the real axis and 2.83 on the
    // imaginary one: bracket from below and above and bisect.
    let (mut lo, mut hi) = (1e-3 / scale, 3.0 / scale);
    if !stable(lo) {
        return 0.0;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Estimates the RK4 limit of `structure`; `mass` is the factorised M.
///
/// # Errors
/// [`SolveError`] if the Lanczos recurrence breaks down on a model with no
/// stiffness.
pub fn rk4_limit(structure: &Structure, mass: &mut SpdSolver) -> Result<Rk4Limit, SolveError> {
    let mut scratch = vec![0.0; structure.lowrank.ncols()];
    let stiffness = |x: &[f64], y: &mut [f64]| stiffness_mul(structure, x, &mut scratch, y);
    let (omega_sq, x) =
        highest_eigenpair(structure, mass, stiffness)?.ok_or(SolveError::NoStiffness)?;
    let (c, _) = quotients(structure, &x);
    let omega = omega_sq.sqrt();
    let fastest = SAFETY * rk4_step_limit(omega, c);
    let most_damped = if structure.has_element_dashpots() {
        most_damped_mode(structure, mass)?
    } else {
        None
    };
    Ok(Rk4Limit {
        dt: most_damped.map_or(fastest, |m| m.dt.min(fastest)),
        omega_max: omega,
        damping: c,
        most_damped,
    })
}

/// The most damped mode, by Lanczos on (C, M); `None` if C is zero.
fn most_damped_mode(
    structure: &Structure,
    mass: &mut SpdSolver,
) -> Result<Option<DampedMode>, SolveError> {
    let mut scratch = vec![0.0; structure.scratch_len()];
    let damping = |x: &[f64], y: &mut [f64]| {
        shared_pattern_mul(&structure.pattern, &[(&structure.damping, x)], y);
        structure.add_low_rank_damping(x, &mut scratch, y);
    };
    Ok(
        highest_eigenpair(structure, mass, damping)?.map(|(gamma, y)| {
            let omega = quotients(structure, &y).1.max(0.0).sqrt();
            DampedMode {
                damping: gamma,
                omega,
                dt: SAFETY * rk4_step_limit(omega, gamma),
            }
        }),
    )
}

/// y = K x; `scratch` has one entry per span factor column.
fn stiffness_mul(structure: &Structure, x: &[f64], scratch: &mut [f64], y: &mut [f64]) {
    shared_pattern_mul(&structure.pattern, &[(&structure.stiffness, x)], y);
    structure.lowrank.add_outer_mul(x, scratch, y);
}

/// (xᵀ C x, xᵀ K x) / xᵀ M x.
fn quotients(structure: &Structure, x: &[f64]) -> (f64, f64) {
    let n = structure.len();
    let (mut cx, mut kx, mut mx) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    structure.damping_force(x, &mut cx);
    stiffness_mul(
        structure,
        x,
        &mut vec![0.0; structure.lowrank.ncols()],
        &mut kx,
    );
    shared_pattern_mul(&structure.pattern, &[(&structure.mass, x)], &mut mx);
    let m = dot(x, &mx);
    (dot(x, &cx) / m, dot(x, &kx) / m)
}

/// Highest eigenvalue of A x = λ M x and its Ritz vector, by Lanczos on
/// M⁻¹ A in the M inner product with full reorthogonalisation; `operator`
/// writes y = A x (A symmetric, positive semidefinite: K or C). `None` if A
/// is zero on the Krylov space; an error if the tridiagonal eigenproblem
/// fails.
fn highest_eigenpair(
    structure: &Structure,
    mass: &mut SpdSolver,
    mut operator: impl FnMut(&[f64], &mut [f64]),
) -> Result<Option<(f64, Vec<f64>)>, SolveError> {
    let n = structure.len();
    let steps = LANCZOS_STEPS.min(n);
    let mass_mul = |x: &[f64], y: &mut [f64]| {
        shared_pattern_mul(&structure.pattern, &[(&structure.mass, x)], y);
    };
    // Deterministic start with every DOF excited and high wavenumbers present.
    let mut v: Vec<f64> = (0..n)
        .map(|i| 1.0 + 0.5 * ((i * 7919) % 13) as f64 / 13.0)
        .collect();
    let mut mv = vec![0.0; n];
    mass_mul(&v, &mut mv);
    let norm = dot(&v, &mv).sqrt();
    v.iter_mut().for_each(|x| *x /= norm);
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(steps);
    let mut m_basis: Vec<Vec<f64>> = Vec::with_capacity(steps);
    let (mut alpha, mut beta) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
    let mut w = vec![0.0; n];
    for _ in 0..steps {
        mass_mul(&v, &mut mv);
        operator(&v, &mut w);
        let a = dot(&v, &w);
        mass.solve_vec(&mut w); // w = M⁻¹ K v
        basis.push(v.clone());
        m_basis.push(mv.clone());
        alpha.push(a);
        // Full reorthogonalisation in the M inner product.
        for (b, mb) in basis.iter().zip(&m_basis) {
            let c = dot(&w, mb);
            w.iter_mut().zip(b).for_each(|(x, y)| *x -= c * y);
        }
        mass_mul(&w, &mut mv);
        let b = dot(&w, &mv).max(0.0).sqrt();
        if b <= 1e-12 * a.abs().max(f64::MIN_POSITIVE) {
            break;
        }
        beta.push(b);
        v.iter_mut().zip(&w).for_each(|(x, y)| *x = y / b);
    }
    let m = alpha.len();
    if m == 0 || alpha.iter().all(|a| *a <= 0.0) {
        return Ok(None);
    }
    let tri = faer::Mat::<f64>::from_fn(m, m, |i, j| {
        if i == j {
            alpha[i]
        } else if i + 1 == j || j + 1 == i {
            beta[i.min(j)]
        } else {
            0.0
        }
    });
    let eig =
        tri.self_adjoint_eigen(faer::Side::Lower)
            .map_err(|cause| SolveError::Eigensolver {
                problem: "Lanczos tridiagonal eigenproblem",
                cause,
            })?;
    let values = eig.S().column_vector();
    let (top, lambda) =
        (0..m).map(|k| (k, values[k])).fold(
            (0, f64::MIN),
            |best, (k, l)| if l > best.1 { (k, l) } else { best },
        );
    let vectors = eig.U();
    let mut x = vec![0.0; n];
    for (k, b) in basis.iter().enumerate() {
        let c = vectors[(k, top)];
        x.iter_mut().zip(b).for_each(|(xi, bi)| *xi += c * bi);
    }
    Ok(Some((lambda, x)))
}
