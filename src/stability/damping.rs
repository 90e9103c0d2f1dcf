//! The aerodynamic damping matrix C_a(U) of the finite-element model: the
//! exact linearisation of the transient's aerodynamic load
//! ([`AeroLoad::velocity_jacobian`]) about the static state, on its own
//! pattern: the load couples every translation DOF of an element's two
//! nodes, where the structural elements couple the in-plane and the
//! out-of-plane chains only at the clamps.

use crate::assemble::LinearModel;
use crate::transient::AeroLoad;
use faer::sparse::{SparseColMat, Triplet};

/// C_a (N·s/m) of `load` on the pattern of `model`: F_aero ≈ −C_a v for
/// small DOF velocities v about the static state. Not symmetric in general
/// (lift couples in-plane and out-of-plane motion one way).
///
/// # Panics
/// If `load` was not built on `model`'s mesh (a DOF out of range).
pub fn aero_damping(model: &LinearModel, load: &AeroLoad) -> SparseColMat<usize, f64> {
    let n = model.dof_count();
    let mut triplets = Vec::new();
    load.velocity_jacobian(|i, j, jac| triplets.push(Triplet::new(i, j, -jac)));
    SparseColMat::try_new_from_triplets(n, n, &triplets).expect("DOFs of the model's mesh")
}
