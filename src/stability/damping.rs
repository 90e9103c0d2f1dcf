//! The damping matrix of the loads about the static state: C_a(U) of the
//! aerodynamic load, and of any other forcing, is the exact linearisation
//! of its force ([`Forcing::velocity_jacobian`]), on its own pattern: the
//! aerodynamic load couples every translation DOF of an element's two
//! nodes, where the structural elements couple the in-plane and the
//! out-of-plane chains only at the clamps.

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
    let n = model.dof_count();
    let mut triplets = Vec::new();
    load.velocity_jacobian(&mut |i, j, jac| triplets.push(Triplet::new(i, j, -jac)));
    SparseColMat::try_new_from_triplets(n, n, &triplets).expect("DOFs of the model's mesh")
}
