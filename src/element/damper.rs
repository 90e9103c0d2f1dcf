//! A viscous dashpot from a point of a span to ground (`[[damper]]`):
//! coefficients along the span's in-plane direction e_n and its plane's
//! normal e_y, C_e = N Nᵀ ⊗ (c_n e_n e_nᵀ + c_y e_y e_yᵀ) projected on the
//! DOFs of the element holding the point ([`super::attachment`]).

use super::attachment::{self, along, Attachment, Tensor};
use super::{Element, Matrix, Vec3};
use crate::mesh::Mesh;
use crate::model::Section;
use std::sync::Arc;

/// One dashpot, placed on the mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct DamperElement {
    pub at: Attachment,
    /// N s/m, the dashpot's tensor in global (x, y, z).
    pub tensor: Tensor,
}

impl DamperElement {
    /// Writes the local damping block (N s/m) into `out` (n × n row-major).
    pub fn damping_into(&self, out: &mut [f64]) {
        self.at.block_into(&self.tensor, out);
    }
}

impl Element for DamperElement {
    fn nodes(&self) -> &[usize] {
        &self.at.nodes
    }

    fn dofs(&self) -> &[Option<usize>] {
        self.at.dofs()
    }

    fn couples(&self, a: usize, b: usize) -> bool {
        self.at.couples(a, b)
    }

    fn writes(&self, matrix: Matrix) -> bool {
        matrix == Matrix::Damping
    }

    fn matrix_into(&self, _: Matrix, out: &mut [f64]) {
        self.damping_into(out);
    }

    /// The dashpot's consistent share at a node of its element: the
    /// conductor carries it to that node, a support node hands it on.
    fn node_force(&self, matrix: Matrix, node: usize, x: &[f64]) -> Option<Vec3> {
        (matrix == Matrix::Damping)
            .then(|| self.at.node_force(&self.tensor, node, x))
            .flatten()
    }
}

/// The builder registered in [`super::ATTACHMENTS`].
pub fn build(section: &Section, mesh: &Mesh) -> Vec<Arc<dyn Element>> {
    attachment::shared(section, mesh, place)
}

/// Every `[[damper]]` of `section`, placed on its mesh.
pub fn place(section: &Section, mesh: &Mesh) -> Vec<DamperElement> {
    (section.dampers.iter())
        .map(|d| {
            let frame = &mesh.spans[d.span];
            let (n, y) = (
                along(d.c_in_plane, frame.in_plane),
                along(d.c_out_of_plane, frame.out_of_plane),
            );
            DamperElement {
                at: Attachment::locate(mesh, d.span, d.position),
                tensor: [0, 1, 2].map(|r| [0, 1, 2].map(|s| n[r][s] + y[r][s])),
            }
        })
        .collect()
}
