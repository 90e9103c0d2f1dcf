//! A viscous dashpot from a point of a span to ground (`[[damper]]`):
//! coefficients along the span's in-plane direction e_n and its plane's
//! normal e_y, C_e = N Nᵀ ⊗ (c_n e_n e_nᵀ + c_y e_y e_yᵀ) projected on the
//! DOFs of the element holding the point ([`super::attachment`]).

use super::attachment::{along, Attachment, Tensor};
use crate::mesh::Mesh;
use crate::model::Section;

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

/// Every `[[damper]]` of `section` on its mesh.
pub fn build(section: &Section, mesh: &Mesh) -> Vec<DamperElement> {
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
