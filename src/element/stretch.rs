//! A span's condensed stretching: one column of the low-rank factor U.
//!
//! Irvine's condensation in chord coordinates: the chord component h* of
//! the additional tension is uniform along the span (quasi-static
//! stretching), and compatibility summed over the elements reads
//! h* L_e / EA = u*_b − u*_a + Σ_e s_e (v_b − v_a)_e
//! ([`super::Cable::coupling`] gives each element's term). The span's
//! stiffness is then (EA / L_e) b bᵀ, b the coefficients of that linear
//! form, and its column of U is √(EA / L_e) b.

use super::{Element, Matrix};

/// The condensed stretch of one span.
#[derive(Debug, Clone, PartialEq)]
pub struct SpanStretch {
    pub span: usize,
    /// The span's nodes.
    pub nodes: Vec<usize>,
    /// Every DOF the span's stretch involves (its elements' and its ends'),
    /// contiguous in node-major numbering.
    pub dofs: Vec<Option<usize>>,
    /// √(N/m), √(EA / L_e) b on `dofs`.
    pub column: Vec<f64>,
}

impl Element for SpanStretch {
    fn nodes(&self) -> &[usize] {
        &self.nodes
    }

    fn dofs(&self) -> &[Option<usize>] {
        &self.dofs
    }

    fn writes(&self, _: Matrix) -> bool {
        false
    }

    fn matrix_into(&self, _: Matrix, _: &mut [f64]) {}

    fn stretch(&self) -> Option<(usize, &[f64])> {
        Some((self.span, &self.column))
    }
}
