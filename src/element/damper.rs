//! A viscous dashpot from a point of a span to ground (`[[damper]]`):
//! coefficients along the span's in-plane direction e_n and its plane's
//! normal e_y, C_e = N Nᵀ ⊗ (c_n e_n e_nᵀ + c_y e_y e_yᵀ) projected on the
//! DOFs of the element holding the point ([`super::attachment`]).

use super::attachment::{self, along, Attachment, Device};
use super::{Element, Matrix};
use crate::mesh::Mesh;
use crate::model::Section;
use std::sync::Arc;

/// The builder registered in [`super::ATTACHMENTS`].
pub fn build(section: &Section, mesh: &Mesh) -> Vec<Arc<dyn Element>> {
    attachment::shared(section, mesh, place)
}

/// Every `[[damper]]` of `section`, placed on its mesh: a device of tensor
/// c_n e_n e_nᵀ + c_y e_y e_yᵀ (N s/m) in C.
pub fn place(section: &Section, mesh: &Mesh) -> Vec<Device> {
    (section.dampers.iter())
        .map(|d| {
            let frame = &mesh.spans[d.span];
            let (n, y) = (
                along(d.c_in_plane, frame.in_plane),
                along(d.c_out_of_plane, frame.out_of_plane),
            );
            Device {
                at: Attachment::locate(mesh, d.span, d.position),
                tensor: [0, 1, 2].map(|r| [0, 1, 2].map(|s| n[r][s] + y[r][s])),
                matrix: Matrix::Damping,
            }
        })
        .collect()
}
