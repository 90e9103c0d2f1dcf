//! Dense generalised eigensolver (faer), for tiny models and as the tests'
//! cross-check of the sparse Lanczos. O(n³): keep n to a few hundred.
//!
//! With K = L Lᵀ (K is positive definite, M may be singular where a string is
//! massless), K φ = λ M φ becomes L⁻¹ M L⁻ᵀ y = (1/λ) y with y = Lᵀ φ.

use crate::assemble::LinearModel;
use crate::error::SolveError;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par, Side};

/// Dense copies of K = K_sparse + U Uᵀ and M.
pub fn dense_matrices(model: &LinearModel) -> (Mat<f64>, Mat<f64>) {
    let mut k = model.stiffness.to_dense();
    let u = model.lowrank.to_dense();
    matmul(
        k.as_mut(),
        Accum::Add,
        u.as_ref(),
        u.transpose(),
        1.0,
        Par::Seq,
    );
    (k, model.mass.to_dense())
}

/// The lowest `count` eigenvalues λ = ω² (ascending, (rad/s)²) of
/// K φ = λ M φ with M-orthonormal φ (n × count).
///
/// # Errors
/// [`SolveError::NotPositiveDefinite`] if K is not positive definite or fewer than
/// `count` DOFs carry mass ([`SolveError::TooFewFiniteModes`]).
pub fn lowest(model: &LinearModel, count: usize) -> Result<(Vec<f64>, Mat<f64>), SolveError> {
    let (k, m) = dense_matrices(model);
    let n = k.nrows();
    let llt = k
        .llt(Side::Lower)
        .map_err(|_| SolveError::NotPositiveDefinite {
            matrix: "the stiffness matrix".to_owned(),
        })?;
    let l = llt.L();
    // A = L⁻¹ M L⁻ᵀ.
    let mut a = m.clone();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
    let mut a = a.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
    let evd = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|cause| SolveError::Eigensolver {
            problem: "dense eigensolver",
            cause,
        })?;
    let (s, y) = (evd.S(), evd.U());
    let scale = (0..n).map(|i| s[i]).fold(0.0, f64::max);
    let wanted: Vec<usize> = (0..n)
        .rev()
        .filter(|&i| s[i] > 1e-12 * scale)
        .take(count)
        .collect();
    if wanted.len() < count {
        return Err(SolveError::TooFewFiniteModes {
            found: wanted.len(),
            requested: count,
        });
    }
    let mut phi = Mat::<f64>::zeros(n, count);
    for (c, &i) in wanted.iter().enumerate() {
        phi.col_mut(c).copy_from(y.col(i));
    }
    // φ = L⁻ᵀ y, then M-normalised: yᵀ A y = μ.
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(
        l.transpose(),
        phi.as_mut(),
        Par::Seq,
    );
    let lambda = wanted
        .iter()
        .enumerate()
        .map(|(c, &i)| {
            let mu = s[i];
            phi.col_mut(c).iter_mut().for_each(|x| *x /= mu.sqrt());
            1.0 / mu
        })
        .collect();
    Ok((lambda, phi))
}

/// A dense copy of the whole structural damping C = C_sparse + β U Uᵀ + W Wᵀ
/// ([`crate::assemble::damping`]), for small models and checks.
pub fn dense_damping(model: &LinearModel) -> Mat<f64> {
    let mut c = model.damping.to_dense();
    let u = model.lowrank.to_dense();
    let d = &model.structural_damping;
    matmul(
        c.as_mut(),
        Accum::Add,
        u.as_ref(),
        u.transpose(),
        d.rayleigh.beta,
        Par::Seq,
    );
    if let Some(m) = &d.modal {
        matmul(
            c.as_mut(),
            Accum::Add,
            m.factor.as_ref(),
            m.factor.transpose(),
            1.0,
            Par::Seq,
        );
    }
    c
}
