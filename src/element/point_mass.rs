//! A concentrated mass on a span (`[[point_mass]]`): the mass m at its
//! point in every direction, M_e = N Nᵀ ⊗ m I projected on the DOFs of the
//! element holding it ([`super::attachment`]). Its weight is not in the
//! statics (docs/case-format.md).

use super::attachment::{Attachment, Tensor};
use crate::mesh::Mesh;
use crate::model::Section;

/// One point mass, placed on the mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMassElement {
    pub at: Attachment,
    /// kg.
    pub mass: f64,
}

impl PointMassElement {
    /// Writes the local mass block (kg) into `out` (n × n row-major).
    pub fn mass_into(&self, out: &mut [f64]) {
        let m = self.mass;
        let tensor: Tensor = [[m, 0.0, 0.0], [0.0, m, 0.0], [0.0, 0.0, m]];
        self.at.block_into(&tensor, out);
    }
}

/// Every `[[point_mass]]` of `section` on its mesh.
pub fn build(section: &Section, mesh: &Mesh) -> Vec<PointMassElement> {
    (section.point_masses.iter())
        .map(|p| PointMassElement {
            at: Attachment::locate(mesh, p.span, p.position),
            mass: p.mass,
        })
        .collect()
}
