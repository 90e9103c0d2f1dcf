//! Stability limit of explicit RK4 for the discretised model.
//!
//! The fastest mode decides it. A short Lanczos run on the pencil (K, M)
//! gives the highest eigenvalue ω²_max and its Ritz vector x; the damping that
//! mode sees is c = xᵀ C x / xᵀ M x, so its eigenvalues are the roots of
//! s² + c s + ω²_max = 0 (with Rayleigh damping the fastest modes are often
//! overdamped, and then the real root limits the step, not ω). The limit is
//! the largest dt with |R(s dt)| ≤ 1 for both roots, R(z) = 1 + z + z²/2 +
//! z³/6 + z⁴/24, found by bisection, then reduced by [`SAFETY`] because the
//! Ritz value approaches ω²_max from below.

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
    let (omega_sq, x) = highest_eigenpair(structure, mass)?;
    let n = structure.len();
    let (mut cx, mut mx) = (vec![0.0; n], vec![0.0; n]);
    structure.damping_force(&x, &mut cx);
    shared_pattern_mul(&structure.pattern, &[(&structure.mass, &x)], &mut mx);
    let c = dot(&x, &cx) / dot(&x, &mx);
    let omega = omega_sq.sqrt();
    Ok(Rk4Limit {
        dt: SAFETY * rk4_step_limit(omega, c),
        omega_max: omega,
        damping: c,
    })
}

/// Highest eigenvalue of K x = λ M x and its Ritz vector, by Lanczos on
/// M⁻¹ K in the M inner product with full reorthogonalisation.
fn highest_eigenpair(
    structure: &Structure,
    mass: &mut SpdSolver,
) -> Result<(f64, Vec<f64>), SolveError> {
    let n = structure.len();
    let steps = LANCZOS_STEPS.min(n);
    let mut scratch = vec![0.0; structure.lowrank.ncols()];
    let stiffness = |x: &[f64], y: &mut [f64], scratch: &mut [f64]| {
        shared_pattern_mul(&structure.pattern, &[(&structure.stiffness, x)], y);
        structure.lowrank.add_outer_mul(x, scratch, y);
    };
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
        stiffness(&v, &mut w, &mut scratch);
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
        return Err(SolveError::NoStiffness);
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
    Ok((lambda, x))
}
