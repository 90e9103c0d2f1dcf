//! The structure's internal force behind the interface the schemes call:
//! the linear C v + K q of [`Structure`] now, a geometrically nonlinear
//! force (issue 22) later. The schemes are generic over it, so the call is
//! static: no dynamic dispatch per DOF or per step.

use super::Structure;
use crate::linalg::ColumnBlocks;
use std::borrow::Cow;

/// The tangent stiffness ∂r/∂q (N/m) on the structure's pattern:
/// K_t = K_sparse + U Uᵀ.
#[derive(Debug, Clone)]
pub struct Tangent<'a> {
    /// N/m, K_sparse's values in the pattern's CSC order.
    pub sparse: Cow<'a, [f64]>,
    /// √(N/m), the low-rank factor U (n × r).
    pub lowrank: Cow<'a, ColumnBlocks>,
}

/// The internal force of the structure: r(q) + C v (N), the elastic force
/// r (K q for the linear structure) and the damping force C v, evaluated
/// together because the linear structure packs K and C for one pass.
pub trait InternalForce: std::fmt::Debug + Send + Sync {
    /// Length of the `scratch` the force methods take.
    fn scratch_len(&self) -> usize;

    /// out = r(q) + C v at displacements `q` (m) and velocities `v` (m/s).
    fn internal_force(&self, q: &[f64], v: &[f64], scratch: &mut [f64], out: &mut [f64]);

    /// out −= r(q) + C v.
    fn sub_internal_force(&self, q: &[f64], v: &[f64], scratch: &mut [f64], out: &mut [f64]);

    /// The tangent stiffness ∂r/∂q at `q` (m).
    fn tangent(&self, q: &[f64]) -> Tangent<'_>;
}

impl InternalForce for Structure {
    fn scratch_len(&self) -> usize {
        Structure::scratch_len(self)
    }

    #[inline(always)]
    fn internal_force(&self, q: &[f64], v: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        Structure::internal_force(self, q, v, scratch, out);
    }

    #[inline(always)]
    fn sub_internal_force(&self, q: &[f64], v: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        Structure::sub_internal_force(self, q, v, scratch, out);
    }

    /// K itself, whatever q.
    fn tangent(&self, _q: &[f64]) -> Tangent<'_> {
        Tangent {
            sparse: Cow::Borrowed(&self.stiffness),
            lowrank: Cow::Borrowed(&self.lowrank),
        }
    }
}
