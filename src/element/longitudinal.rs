//! A span's longitudinal inertia on its end DOFs.
//!
//! The chord-wise displacement u* of the conductor is taken linear between
//! the span's ends, as the stretching it condenses is uniform along the
//! chord (Irvine); its kinetic energy ½ (m L0 / 3)(u̇*_a² + u̇*_a u̇*_b +
//! u̇*_b²) is the consistent mass (m L0 / 6)[2 1; 1 2] on (u*_a, u*_b)
//! ([`MassKind::Lumped`]: (m L0 / 2)[1 0; 0 1]), pulled back to the end
//! DOFs by their directions' chord-wise components. A rigid translation of
//! the span along its chord carries its whole mass m L0 either way.

use super::{Element, Matrix, Vec3};
use crate::model::MassKind;

/// The longitudinal inertia of one span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudinalInertia {
    /// Global nodes of the span's left and right end.
    pub nodes: [usize; 2],
    /// Local DOFs `[a u, a w, b u, b w]` (`None` at a dead-end).
    pub dofs: [Option<usize>; 4],
    /// The chord-wise component of each local DOF's direction.
    pub chordwise: [f64; 4],
    /// kg, the span's m L0.
    pub mass: f64,
    pub kind: MassKind,
    /// Unit chord e_c (global x, y, z), left end to right end.
    pub chord: Vec3,
}

impl LongitudinalInertia {
    /// The mass's row at one end, per unit m L0: on its own chord-wise
    /// motion and on the other end's.
    pub fn weights(&self) -> [f64; 2] {
        match self.kind {
            MassKind::Averaged => [1.0 / 3.0, 1.0 / 6.0],
            MassKind::Lumped => [0.5, 0.0],
        }
    }

    /// The chord-wise motion u* of end `end` (0 or 1) for the field `x`.
    fn chordwise_motion(&self, end: usize, x: &[f64]) -> f64 {
        (2 * end..2 * end + 2)
            .filter_map(|i| self.dofs[i].map(|d| self.chordwise[i] * x[d]))
            .sum()
    }
}

impl Element for LongitudinalInertia {
    fn nodes(&self) -> &[usize] {
        &self.nodes
    }

    fn dofs(&self) -> &[Option<usize>] {
        &self.dofs
    }

    fn couples(&self, a: usize, b: usize) -> bool {
        // The lumped mass has no term between the two ends.
        a / 2 == b / 2 || self.weights()[1] != 0.0
    }

    fn writes(&self, matrix: Matrix) -> bool {
        matrix == Matrix::Mass
    }

    fn matrix_into(&self, _: Matrix, out: &mut [f64]) {
        let [own, other] = self.weights();
        let c = self.chordwise;
        for (k, m) in out.iter_mut().enumerate() {
            let (i, j) = (k / 4, k % 4);
            let weight = if i / 2 == j / 2 { own } else { other };
            // c_i c_j first: the product is then exactly symmetric.
            *m = self.mass * weight * (c[i] * c[j]);
        }
    }

    fn node_force(&self, matrix: Matrix, node: usize, x: &[f64]) -> Option<Vec3> {
        if matrix != Matrix::Mass {
            return None;
        }
        let s = self.nodes.iter().position(|&n| n == node)?;
        let [own, other] = self.weights().map(|w| w * self.mass);
        let g = own * self.chordwise_motion(s, x) + other * self.chordwise_motion(1 - s, x);
        Some(self.chord.map(|c| -g * c))
    }
}
