//! The damping and stiffness matrices of the loads about the static state:
//! C_a(U) and K_a(U) of the aerodynamic load, and of any other forcing, are
//! the exact linearisation of its force ([`Forcing::velocity_jacobian`],
//! [`Forcing::displacement_jacobian`]), on their own pattern: the
//! aerodynamic load couples every DOF of an element's two nodes, where the
//! structural elements couple the in-plane and the out-of-plane chains only
//! at the clamps. K_a is not zero only with the twist DOF (the angle of
//! attack then depends on a displacement).

use crate::assemble::LinearModel;
use crate::load::Forcing;
use faer::sparse::{SparseColMat, Triplet};

/// C (N·s/m) of `load` on the pattern of `model`: F ≈ −C v for small DOF
/// velocities v about the static state. Not symmetric in general (lift
/// couples in-plane and out-of-plane motion one way).
///
/// # Panics
/// If `load` was not built on `model`'s mesh (a DOF out of range).
pub fn forcing_damping(model: &LinearModel, load: &dyn Forcing) -> SparseColMat<usize, f64> {
    minus_jacobian(model, |entry| load.velocity_jacobian(entry))
}

/// K (N/m) of `load` on its own pattern: F ≈ −K q for small DOF
/// displacements q about the static state; `None` if the load does not
/// depend on displacement (no entry). Not symmetric in general.
///
/// # Panics
/// If `load` was not built on `model`'s mesh (a DOF out of range).
pub fn forcing_stiffness(
    model: &LinearModel,
    load: &dyn Forcing,
) -> Option<SparseColMat<usize, f64>> {
    let k = minus_jacobian(model, |entry| load.displacement_jacobian(entry));
    (k.compute_nnz() > 0).then_some(k)
}

/// Minus the Jacobian whose entries `jacobian` emits, on the model's DOFs.
fn minus_jacobian(
    model: &LinearModel,
    jacobian: impl FnOnce(&mut dyn FnMut(usize, usize, f64)),
) -> SparseColMat<usize, f64> {
    let n = model.dof_count();
    let mut triplets = Vec::new();
    jacobian(&mut |i, j, jac| triplets.push(Triplet::new(i, j, -jac)));
    SparseColMat::try_new_from_triplets(n, n, &triplets).expect("DOFs of the model's mesh")
}
