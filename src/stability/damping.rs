//! The damping matrix of the loads about the static state: C_a(U) of the
//! aerodynamic load, and of any other forcing, is the exact linearisation
//! of its force ([`Forcing::velocity_jacobian`]), stored on the pattern of
//! M and K.

use crate::assemble::LinearModel;
use crate::load::Forcing;
use faer::sparse::SparseColMat;

/// C (N·s/m) of `load` on the pattern of `model`: F ≈ −C v for small DOF
/// velocities v about the static state. Not symmetric in general (lift
/// couples in-plane and out-of-plane motion one way).
///
/// # Panics
/// If `load` was not built on `model`'s mesh (an entry outside the pattern).
pub fn forcing_damping(model: &LinearModel, load: &dyn Forcing) -> SparseColMat<usize, f64> {
    let mut ca = model.pattern.zeros();
    let symbolic = model.pattern.symbolic().clone();
    let (col_ptr, rows) = (symbolic.col_ptr(), symbolic.row_idx());
    let values = ca.val_mut();
    load.velocity_jacobian(&mut |i, j, jac| {
        let column = &rows[col_ptr[j]..col_ptr[j + 1]];
        let p = column
            .binary_search(&i)
            .expect("load coupling inside the element pattern");
        values[col_ptr[j] + p] -= jac;
    });
    ca
}
