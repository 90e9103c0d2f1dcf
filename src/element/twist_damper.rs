//! A rotational dashpot on the twist at a point of a span, to a fixed frame
//! (`[[torsional_damper]]`, issue 24): the moment −c ϑ̇ at the point, so
//! C_e = c N Nᵀ on the twists of the two nodes around it, N the linear
//! shape functions there ([`super::attachment`]). The twist analogue of
//! the translational [`super::damper`].

use super::attachment::Attachment;
use super::{Element, Matrix, Vec3};
use crate::mesh::Mesh;
use crate::model::Section;
use std::sync::Arc;

/// A torsional damper on its mesh: the [`Element`] the assembler sees.
#[derive(Debug, Clone, PartialEq)]
pub struct TwistDamper {
    /// The two nodes around the point.
    pub nodes: [usize; 2],
    /// (N_a, N_b) at the point.
    pub weights: [f64; 2],
    /// The twists `[ϑ_a, ϑ_b]`, `None` where held.
    pub dofs: [Option<usize>; 2],
    /// N·m·s/rad.
    pub coefficient: f64,
}

/// Every `[[torsional_damper]]` of `section`, placed on its mesh.
pub fn place(section: &Section, mesh: &Mesh) -> Vec<TwistDamper> {
    (section.torsional_dampers.iter())
        .map(|d| {
            let at = Attachment::locate(mesh, d.span, d.position);
            TwistDamper {
                nodes: at.nodes,
                weights: at.weights,
                dofs: at.twists(mesh),
                coefficient: d.coefficient,
            }
        })
        .collect()
}

/// The builder registered in [`super::ATTACHMENTS`].
pub fn build(section: &Section, mesh: &Mesh) -> Vec<Arc<dyn Element>> {
    (place(section, mesh).into_iter())
        .map(|d| Arc::new(d) as Arc<dyn Element>)
        .collect()
}

impl Element for TwistDamper {
    fn nodes(&self) -> &[usize] {
        &self.nodes
    }

    fn dofs(&self) -> &[Option<usize>] {
        &self.dofs
    }

    fn writes(&self, matrix: Matrix) -> bool {
        matrix == Matrix::Damping
    }

    fn matrix_into(&self, _: Matrix, out: &mut [f64]) {
        let w = self.weights;
        // w_p w_q first, so that the block is exactly symmetric.
        for p in 0..2 {
            for q in 0..2 {
                out[p * 2 + q] = self.coefficient * (w[p] * w[q]);
            }
        }
    }

    /// A moment about the axis: no force on the nodes.
    fn node_force(&self, _: Matrix, node: usize, _: &[f64]) -> Option<Vec3> {
        self.nodes.contains(&node).then_some([0.0; 3])
    }
}
