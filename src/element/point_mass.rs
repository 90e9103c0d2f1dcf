//! A concentrated mass on a span (`[[point_mass]]`): the mass m at its
//! point in every direction, M_e = N Nᵀ ⊗ m I projected on the DOFs of the
//! element holding it ([`super::attachment`]). Its weight is not in the
//! statics (docs/case-format.md).

use super::attachment::{self, Attachment, Tensor};
use super::{Element, Matrix, Vec3};
use crate::mesh::Mesh;
use crate::model::Section;
use std::sync::Arc;

/// One point mass, placed on the mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMassElement {
    pub at: Attachment,
    /// kg.
    pub mass: f64,
}

impl PointMassElement {
    /// kg, m I.
    fn tensor(&self) -> Tensor {
        let m = self.mass;
        [[m, 0.0, 0.0], [0.0, m, 0.0], [0.0, 0.0, m]]
    }

    /// Writes the local mass block (kg) into `out` (n × n row-major).
    pub fn mass_into(&self, out: &mut [f64]) {
        self.at.block_into(&self.tensor(), out);
    }
}

impl Element for PointMassElement {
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
        matrix == Matrix::Mass
    }

    fn matrix_into(&self, _: Matrix, out: &mut [f64]) {
        self.mass_into(out);
    }

    fn node_force(&self, matrix: Matrix, node: usize, x: &[f64]) -> Option<Vec3> {
        (matrix == Matrix::Mass)
            .then(|| self.at.node_force(&self.tensor(), node, x))
            .flatten()
    }
}

/// The builder registered in [`super::ATTACHMENTS`].
pub fn build(section: &Section, mesh: &Mesh) -> Vec<Arc<dyn Element>> {
    attachment::shared(section, mesh, place)
}

/// Every `[[point_mass]]` of `section`, placed on its mesh.
pub fn place(section: &Section, mesh: &Mesh) -> Vec<PointMassElement> {
    (section.point_masses.iter())
        .map(|p| PointMassElement {
            at: Attachment::locate(mesh, p.span, p.position),
            mass: p.mass,
        })
        .collect()
}
