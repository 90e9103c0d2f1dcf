//! The shift-invert operator x ↦ (K − σM)⁻¹ x with K = K_sparse + U Uᵀ,
//! and the Sturm count of eigenvalues below a shift.
//!
//! K_sparse − σM (σ ≤ 0 keeps K − σM positive definite) and the span
//! factor U are factorised by [`SpdSolver`] through the bordered matrix
//! [[K_sparse − σM, U], [Uᵀ, −I]], so K is never formed and a solve costs
//! O(n) for any number of spans. Both reuse the model's symbolic analysis
//! ([`LinearModel::symbolic`]): a shift costs one numeric factorisation.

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

/// Writes the values of K_sparse − σM on the model's pattern into `out`.
fn shift_into(model: &LinearModel, sigma: f64, out: &mut Vec<f64>) {
    let (k, m) = (model.stiffness.val(), model.mass.val());
    out.clear();
    out.extend(k.iter().zip(m).map(|(k, m)| k - sigma * m));
}

/// Values of K_sparse − σM on the model's pattern.
fn shifted(model: &LinearModel, sigma: f64) -> Vec<f64> {
    let mut values = Vec::new();
    shift_into(model, sigma, &mut values);
    values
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
            &model.symbolic,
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
    SturmCount::new(model).below(model, sigma)
}

/// [`count_below`] for many shifts of one model, in one numeric factor and
/// one buffer of values.
#[derive(Debug)]
pub struct SturmCount {
    bordered: Bordered,
    values: Vec<f64>,
}

impl SturmCount {
    /// The factor of `model`'s bordered matrix on its symbolic analysis.
    pub fn new(model: &LinearModel) -> Self {
        Self {
            bordered: Bordered::new(model.symbolic.clone(), &model.lowrank),
            values: Vec::with_capacity(model.mass.val().len()),
        }
    }

    /// Number of eigenvalues of `model` below `sigma` ((rad/s)²), as
    /// [`count_below`]; `model` is the one this count was made for.
    ///
    /// # Errors
    /// As [`count_below`].
    pub fn below(&mut self, model: &LinearModel, sigma: f64) -> Result<usize, SolveError> {
        shift_into(model, sigma, &mut self.values);
        let negative = self
            .bordered
            .inertia(&self.values)
            .ok_or(SolveError::SingularShift { sigma })?;
        // Exact arithmetic gives negative ≥ r; guard round-off all the same.
        Ok(negative.saturating_sub(self.bordered.rank()))
    }
}
