//! The shift-invert operator x ↦ (K − σM)⁻¹ x with K = K_sparse + U Uᵀ,
//! and the Sturm count of eigenvalues below a shift.
//!
//! K_sparse − σM (σ ≤ 0 keeps K − σM positive definite) and the span
//! factor U are factorised by [`SpdSolver`] through the bordered matrix
//! [[K_sparse − σM, U], [Uᵀ, −I]], so K is never formed and a solve costs
//! O(n) for any number of spans.

use crate::assemble::LinearModel;
use crate::error::SolveError;
use crate::linalg::bordered::Bordered;
use crate::linalg::SpdSolver;
use faer::MatMut;

/// (K − σM)⁻¹ applied to blocks of up to `max_cols` columns, allocation-free.
#[derive(Debug)]
pub struct ShiftInvert {
    solver: SpdSolver,
}

/// Values of K_sparse − σM on the model's pattern.
fn shifted(model: &LinearModel, sigma: f64) -> Vec<f64> {
    let (k, m) = (&model.stiffness, &model.mass);
    k.val()
        .iter()
        .zip(m.val())
        .map(|(k, m)| k - sigma * m)
        .collect()
}

impl ShiftInvert {
    /// Factorises K − σM of `model` for right-hand sides of up to
    /// `max_cols` columns.
    ///
    /// # Errors
    /// [`SolveError::NotPositiveDefinite`] if K − σM is not positive definite (σ
    /// above the lowest eigenvalue, or a DOF without stiffness).
    ///
    /// # Panics
    /// If `sigma` is not finite.
    pub fn new(model: &LinearModel, sigma: f64, max_cols: usize) -> Result<Self, SolveError> {
        assert!(sigma.is_finite());
        let solver = SpdSolver::new(
            model.pattern.symbolic(),
            &shifted(model, sigma),
            &model.lowrank,
            max_cols,
            &format!("K - sigma M (sigma = {sigma:e})"),
        )?;
        Ok(Self { solver })
    }

    /// Overwrites `x` (n × k, k ≤ `max_cols`) with (K − σM)⁻¹ x.
    ///
    /// # Panics
    /// If `x` has the wrong number of rows or too many columns.
    pub fn solve_in_place(&mut self, x: MatMut<'_, f64>) {
        self.solver.solve_in_place(x);
    }
}

/// Number of eigenvalues of K φ = λ M φ below `sigma` ((rad/s)²), by
/// Sylvester's law of inertia on an LDLᵀ factorisation without pivoting of
/// the bordered B = [[K_sparse − σM, U], [Uᵀ, −I]]: by Haynsworth's inertia
/// additivity on the −I block, whose Schur complement is K − σM,
/// neg(K − σM) = neg(B) − r. O(n) for any number of spans r.
///
/// # Errors
/// [`SolveError::SingularShift`] if a pivot vanishes (σ on an eigenvalue, to
/// round-off).
pub fn count_below(model: &LinearModel, sigma: f64) -> Result<usize, SolveError> {
    let mut bordered = Bordered::new(model.pattern.symbolic(), &model.lowrank);
    let negative = bordered
        .factorize(&shifted(model, sigma))
        .ok_or(SolveError::SingularShift { sigma })?;
    // Exact arithmetic gives negative ≥ r; guard round-off all the same.
    Ok(negative.saturating_sub(bordered.rank()))
}
