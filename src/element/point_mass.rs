//! A concentrated mass on a span (`[[point_mass]]`): the mass m at its
//! point in every direction, M_e = N Nᵀ ⊗ m I projected on the DOFs of the
//! element holding it ([`super::attachment`]). Its weight is not in the
//! statics (docs/case-format.md).

use super::attachment::{self, Attachment, Device};
use super::{Element, Matrix};
use crate::mesh::Mesh;
use crate::model::Section;
use std::sync::Arc;

/// The builder registered in [`super::ATTACHMENTS`].
pub fn build(section: &Section, mesh: &Mesh) -> Vec<Arc<dyn Element>> {
    attachment::shared(section, mesh, place)
}

/// Every `[[point_mass]]` of `section`, placed on its mesh: a device of
/// tensor m I (kg) in M.
pub fn place(section: &Section, mesh: &Mesh) -> Vec<Device> {
    (section.point_masses.iter())
        .map(|p| {
            let m = p.mass;
            Device {
                at: Attachment::locate(mesh, p.span, p.position),
                tensor: [[m, 0.0, 0.0], [0.0, m, 0.0], [0.0, 0.0, m]],
                matrix: Matrix::Mass,
            }
        })
        .collect()
}
