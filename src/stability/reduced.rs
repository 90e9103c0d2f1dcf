//! The state-space eigenproblem of M q̈ + (C + C_a) q̇ + K q = 0 projected on
//! a basis Φ (n × N; Rayleigh–Ritz): with q = Φ η,
//!
//! M_r η̈ + C_r η̇ + K_r η = 0,  M_r = ΦᵀMΦ, C_r = Φᵀ(C + C_a)Φ,
//! K_r = Φᵀ K_sparse Φ + (UᵀΦ)ᵀ(UᵀΦ) + Φᵀ K_a Φ.
//!
//! K_a, the aerodynamic stiffness of the twist (not symmetric), enters the
//! state-space matrix only: the undamped Ritz modes that carry the
//! structural damping are those of the structure's symmetric K_r.
//!
//! With M_r = L Lᵀ and ξ = Lᵀ η the first-order form is
//! ẋ = A x, A = [[0, I], [−L⁻¹K_rL⁻ᵀ, −L⁻¹C_rL⁻ᵀ]], solved densely (faer).
//! C_r is full: the aerodynamic coupling between in-plane and out-of-plane
//! modes is kept, not only its diagonal. The structural part of C is built
//! at each state from that state's Ritz modes, as `gallop run` builds it
//! from the modes of its own static state ([`StructuralDamping`]).

use crate::assemble::{LinearModel, Rayleigh};
use crate::error::SolveError;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{evd_real, evd_scratch, ComputeEigenvectors};
use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::SparseColMatRef;
use faer::{c64, Accum, Mat, MatRef, Par, Side};

/// Φᵀ A Φ for a sparse A (n × n) and a dense basis Φ (n × N).
fn project_sparse(a: SparseColMatRef<'_, usize, f64>, phi: MatRef<'_, f64>) -> Mat<f64> {
    let mut a_phi = Mat::<f64>::zeros(phi.nrows(), phi.ncols());
    sparse_dense_matmul(a_phi.as_mut(), Accum::Replace, a, phi, 1.0, Par::Seq);
    let mut out = Mat::<f64>::zeros(phi.ncols(), phi.ncols());
    matmul(
        out.as_mut(),
        Accum::Replace,
        phi.transpose(),
        a_phi.as_ref(),
        1.0,
        Par::Seq,
    );
    out
}

/// The projected matrices of one static state.
#[derive(Debug, Clone)]
pub struct Reduced {
    /// M_r = ΦᵀMΦ (the identity for M-orthonormal modes at their own state).
    pub mass: Mat<f64>,
    /// N/m: K_r, the span terms included.
    pub stiffness: Mat<f64>,
    /// N·s/m: Φᵀ (C_a + C_e) Φ, the damping that is not classical: the
    /// aerodynamic one and the elements' own dashpots (devices).
    pub aero: Mat<f64>,
    /// N/m: Φᵀ K_a Φ, `None` without aerodynamic stiffness.
    pub aero_stiffness: Option<Mat<f64>>,
}

impl Reduced {
    /// Projects `model` and the aerodynamic damping `aero` (on the model's
    /// pattern) on `basis` (n × N, full column rank).
    pub fn new(
        model: &LinearModel,
        aero: SparseColMatRef<'_, usize, f64>,
        basis: MatRef<'_, f64>,
    ) -> Self {
        let mut stiffness = project_sparse(model.stiffness.as_ref(), basis);
        let u_phi = model.lowrank.tr_mul_dense(basis);
        matmul(
            stiffness.as_mut(),
            Accum::Add,
            u_phi.transpose(),
            u_phi.as_ref(),
            1.0,
            Par::Seq,
        );
        let mut aero = project_sparse(aero, basis);
        // The elements' own dashpots (dampers, torsional dampers, spacer
        // dampers) are not classical either: they join the aerodynamic term.
        if model.element_damping.iter().any(|&c| c != 0.0) {
            let dashpots = SparseColMatRef::new(model.damping.symbolic(), &model.element_damping);
            aero += project_sparse(dashpots, basis);
        }
        Self {
            mass: project_sparse(model.mass.as_ref(), basis),
            stiffness,
            aero,
            aero_stiffness: None,
        }
    }

    /// With the aerodynamic stiffness `stiffness` (K_a, N/m, any pattern)
    /// projected on the same `basis`.
    pub fn with_aero_stiffness(
        self,
        stiffness: SparseColMatRef<'_, usize, f64>,
        basis: MatRef<'_, f64>,
    ) -> Self {
        Self {
            aero_stiffness: Some(project_sparse(stiffness, basis)),
            ..self
        }
    }

    /// The basis size N.
    pub fn len(&self) -> usize {
        self.mass.nrows()
    }

    /// Whether the basis is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Complex eigenvalues (1/s) and displacement parts of the eigenvectors of
/// the reduced system, one per oscillating mode or per real root.
#[derive(Debug, Clone)]
pub struct Spectrum {
    /// m/s, the mean wind speed.
    pub speed: f64,
    /// 1/s: λ = σ ± iω_d; only Im λ ≥ 0 is kept (the conjugates carry no
    /// more information); overdamped modes give two real roots.
    pub eigenvalues: Vec<c64>,
    /// N × eigenvalues: the generalised coordinates η of each eigenvector
    /// in the basis it was solved on (see [`crate::stability::Stability::spectrum`]
    /// for the reference coordinates), unit Euclidean norm.
    pub shapes: Mat<c64>,
    /// The structural damping ratio of each undamped Ritz mode of this
    /// state (ascending frequency), as [`StructuralDamping`] sets it.
    pub structural_ratios: Vec<f64>,
    /// rad/s, the undamped Ritz frequencies of this state, ascending.
    pub undamped: Vec<f64>,
}

/// Damping ratio ζ = −Re λ / |λ| of an eigenvalue (1 for a real negative
/// root, −1 for a real positive one); negative means the mode grows.
pub fn damping_ratio(lambda: c64) -> f64 {
    let modulus = lambda.re.hypot(lambda.im);
    if modulus > 0.0 {
        -lambda.re / modulus
    } else {
        0.0
    }
}

/// The structural damping of the projected system (`[damping]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StructuralDamping {
    /// C = α M + β K.
    Rayleigh(Rayleigh),
    /// On each of the lowest `modes` Ritz modes of the state the ratio of
    /// its family (`ratios`, indexed by [`crate::mesh::Family::index`]), and
    /// β ω / 2 above them with β = min 2ζ_j / ω_j over those, as
    /// [`crate::assemble::Damping::modal`] builds it on the finite-element
    /// model.
    Modal { ratios: [f64; 3], modes: usize },
}

/// The family index ([`crate::mesh::Family::index`]) of each Ritz mode,
/// given their generalised coordinates η in the basis (one column a mode):
/// asked only when the families' ratios differ.
pub type RitzFamilies<'a> = &'a dyn Fn(MatRef<'_, f64>) -> Vec<usize>;

/// Solves the reduced system of `reduced` at wind speed `speed` (m/s) with
/// the structural damping `damping`, its Ritz modes' families told by
/// `families`.
///
/// # Errors
/// [`SolveError::AtSpeed`] if M_r or K_r is not positive definite or the
/// dense eigensolver fails.
pub fn solve(
    reduced: &Reduced,
    damping: StructuralDamping,
    families: RitzFamilies<'_>,
    speed: f64,
) -> Result<Spectrum, SolveError> {
    let n = reduced.len();
    let fail = |e: SolveError| SolveError::AtSpeed {
        speed,
        source: Box::new(e),
    };
    let llt = reduced
        .mass
        .llt(Side::Lower)
        .map_err(|_| fail(SolveError::ProjectedNotPositiveDefinite { matrix: "mass" }))?;
    let l = llt.L();
    // X ↦ L⁻¹ X L⁻ᵀ = (L⁻¹ (L⁻¹ X)ᵀ)ᵀ; the last transpose matters for the
    // non-symmetric C_a and K_a, whose right eigenvectors are the shapes.
    let congruence = |x: &Mat<f64>| {
        let mut y = x.clone();
        solve_lower_triangular_in_place(l, y.as_mut(), Par::Seq);
        let mut y = y.transpose().to_owned();
        solve_lower_triangular_in_place(l, y.as_mut(), Par::Seq);
        y.transpose().to_owned()
    };
    let k = congruence(&reduced.stiffness);
    let evd = k.self_adjoint_eigen(Side::Lower).map_err(|cause| {
        fail(SolveError::Eigensolver {
            problem: "undamped eigensolver",
            cause,
        })
    })?;
    let s = evd.S();
    let undamped: Vec<f64> = (0..n).map(|i| s[i].max(0.0).sqrt()).collect();
    if s[0].is_nan() || s[0] <= 0.0 {
        return Err(fail(SolveError::ProjectedNotPositiveDefinite {
            matrix: "stiffness",
        }));
    }
    // Per Ritz mode, 2 ζ_i ω_i: the structural damping is diagonal in the
    // Ritz modes V of L⁻¹ K_r L⁻ᵀ, C_s = V diag(2 ζ_i ω_i) Vᵀ (both models
    // are classical).
    let modal_damping: Vec<f64> = match damping {
        StructuralDamping::Rayleigh(r) => {
            undamped.iter().map(|&w| 2.0 * w * r.ratio_at(w)).collect()
        }
        StructuralDamping::Modal { ratios, modes } => {
            let modes = modes.clamp(1, n);
            let ratio_of: Vec<f64> = if ratios.iter().all(|&r| r == ratios[0]) {
                vec![ratios[0]; modes]
            } else {
                // η = L⁻ᵀ V of the damped Ritz modes.
                let mut eta = evd.U().subcols(0, modes).to_owned();
                solve_upper_triangular_in_place(l.transpose(), eta.as_mut(), Par::Seq);
                families(eta.as_ref()).iter().map(|&f| ratios[f]).collect()
            };
            let beta = (0..modes)
                .map(|i| 2.0 * ratio_of[i] / undamped[i])
                .fold(f64::INFINITY, f64::min);
            (0..n)
                .map(|i| {
                    let w = undamped[i];
                    if i < modes {
                        2.0 * ratio_of[i] * w
                    } else {
                        beta * w * w
                    }
                })
                .collect()
        }
    };
    let structural_ratios: Vec<f64> = (0..n)
        .map(|i| modal_damping[i] / (2.0 * undamped[i]))
        .collect();
    let v = evd.U();
    let mut c = congruence(&reduced.aero);
    for j in 0..n {
        for i in 0..n {
            c[(i, j)] += (0..n)
                .map(|m| v[(i, m)] * modal_damping[m] * v[(j, m)])
                .sum::<f64>();
        }
    }
    let mut a = Mat::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -k[(i, j)];
            a[(n + i, n + j)] = -c[(i, j)];
        }
    }
    if let Some(ka) = &reduced.aero_stiffness {
        let ka = congruence(ka);
        for i in 0..n {
            for j in 0..n {
                a[(n + i, j)] -= ka[(i, j)];
            }
        }
    }
    // Right eigenvectors only, serial: speeds run in parallel instead.
    let (mut re, mut im) = (Diag::<f64>::zeros(2 * n), Diag::<f64>::zeros(2 * n));
    let mut vectors = Mat::<f64>::zeros(2 * n, 2 * n);
    let scratch = evd_scratch::<f64>(
        2 * n,
        ComputeEigenvectors::No,
        ComputeEigenvectors::Yes,
        Par::Seq,
        Default::default(),
    );
    evd_real(
        a.as_ref(),
        re.as_mut(),
        im.as_mut(),
        None,
        Some(vectors.as_mut()),
        Par::Seq,
        MemStack::new(&mut MemBuffer::new(scratch)),
        Default::default(),
    )
    .map_err(|cause| {
        fail(SolveError::Eigensolver {
            problem: "state-space eigensolver",
            cause,
        })
    })?;
    // Real roots have one real vector; a conjugate pair at (j, j + 1) has
    // the vectors u_j ± i u_(j+1). Keep the root with Im λ ≥ 0.
    let mut kept = Vec::with_capacity(2 * n);
    let mut j = 0;
    while j < 2 * n {
        if im[j] == 0.0 {
            kept.push((c64::new(re[j], 0.0), j, None));
            j += 1;
        } else {
            let sign = im[j].signum();
            kept.push((c64::new(re[j], im[j].abs()), j, Some(sign)));
            j += 2;
        }
    }
    let mut shapes = Mat::<c64>::zeros(n, kept.len());
    let mut eigenvalues = Vec::with_capacity(kept.len());
    // η = L⁻ᵀ ξ, ξ the displacement half of the state eigenvector.
    let mut xi = Mat::<f64>::zeros(n, 2);
    for (c, &(lambda, j, pair)) in kept.iter().enumerate() {
        for r in 0..n {
            xi[(r, 0)] = vectors[(r, j)];
            xi[(r, 1)] = pair.map_or(0.0, |sign| sign * vectors[(r, j + 1)]);
        }
        solve_upper_triangular_in_place(l.transpose(), xi.as_mut(), Par::Seq);
        let norm = (0..n)
            .map(|r| xi[(r, 0)].powi(2) + xi[(r, 1)].powi(2))
            .sum::<f64>()
            .sqrt();
        for r in 0..n {
            shapes[(r, c)] = c64::new(xi[(r, 0)] / norm, xi[(r, 1)] / norm);
        }
        eigenvalues.push(lambda);
    }
    Ok(Spectrum {
        speed,
        eigenvalues,
        shapes,
        structural_ratios,
        undamped,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The returned shapes are right eigenvectors of the projected
    /// quadratic problem: (λ²M_r + λC_r + K_r + K_a,r) η = 0, with C_r and
    /// K_a,r non-symmetric (as the aerodynamic terms are) and M_r not the
    /// identity (as at a state other than the basis's own).
    #[test]
    fn the_shapes_are_right_eigenvectors_of_the_quadratic_problem() {
        let mass = Mat::from_fn(3, 3, |i, j| {
            [[2.0, 0.3, 0.1], [0.3, 1.5, 0.2], [0.1, 0.2, 1.0]][i][j]
        });
        let stiffness = Mat::from_fn(3, 3, |i, j| {
            [[9.0, -1.0, 0.5], [-1.0, 6.0, 0.7], [0.5, 0.7, 4.0]][i][j]
        });
        let aero = Mat::from_fn(3, 3, |i, j| {
            [[0.2, 1.1, -0.4], [-0.6, 0.1, 0.9], [0.3, -0.8, -0.2]][i][j]
        });
        let aero_stiffness = Mat::from_fn(3, 3, |i, j| {
            [[0.0, 0.7, 0.0], [-0.2, 0.0, 0.5], [0.4, 0.0, 0.1]][i][j]
        });
        let reduced = Reduced {
            mass: mass.clone(),
            stiffness: stiffness.clone(),
            aero: aero.clone(),
            aero_stiffness: Some(aero_stiffness.clone()),
        };
        let undamped = StructuralDamping::Modal {
            ratios: [0.0; 3],
            modes: 3,
        };
        let spectrum = solve(&reduced, undamped, &|_| Vec::new(), 1.0).unwrap();
        assert_eq!(spectrum.eigenvalues.len(), 3);
        let c = |x: f64| c64::new(x, 0.0);
        for (j, &lambda) in spectrum.eigenvalues.iter().enumerate() {
            let mut worst = 0.0f64;
            for r in 0..3 {
                let mut sum = c64::new(0.0, 0.0);
                for k in 0..3 {
                    let a = lambda * lambda * c(mass[(r, k)])
                        + lambda * c(aero[(r, k)])
                        + c(stiffness[(r, k)] + aero_stiffness[(r, k)]);
                    sum += a * spectrum.shapes[(k, j)];
                }
                worst = worst.max(sum.norm());
            }
            assert!(worst < 1e-12, "root {lambda}: residual {worst}");
        }
    }
}
