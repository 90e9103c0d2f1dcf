//! How a mode turns a bundle modelled as its subconductors (issue 24,
//! [`crate::model::subconductors`]): the lines of the mesh are the n
//! subconductors, node k of each at the same place along the span.
//!
//! At each cross-section (node k of every line) the subconductors sit at ρ_s
//! (m, y and z) from their centroid at the static state and move by u_s
//! (m, global). The bundle's turn is the least-squares rotation about +x,
//! Θ = Σ_s u_s · (e_x × ρ_s) / Σ_s |ρ_s|², moving subconductor s by
//! Θ e_x × ρ_s.

use super::{DofKind, Mesh};

type Vec3 = [f64; 3];

/// The share (0 to 1) of the subconductors' translations Σ |u_s|² (summed
/// over the cross-sections) that is the bundle's turn Θ² Σ |ρ_s|².
///
/// # Panics
/// If the mesh has fewer than `count` lines or they differ in node counts.
pub fn turn_share(mesh: &Mesh, count: usize, shape: faer::ColRef<'_, f64>) -> f64 {
    let nodes = mesh.lines[0].nodes.len();
    assert!((0..count).all(|s| mesh.lines[s].nodes.len() == nodes));
    let (mut turn, mut total) = (0.0, 0.0);
    for k in 0..nodes {
        let at: Vec<usize> = (0..count).map(|s| mesh.lines[s].nodes.start + k).collect();
        let centre = [1, 2].map(|c| {
            at.iter()
                .map(|&n| [mesh.nodes[n].y, mesh.nodes[n].z][c - 1])
                .sum::<f64>()
                / count as f64
        });
        let (mut moment, mut radius2) = (0.0, 0.0);
        for &n in &at {
            let rho = [mesh.nodes[n].y - centre[0], mesh.nodes[n].z - centre[1]];
            let mut u: Vec3 = [0.0; 3];
            for (dof, d) in mesh.dofs.with_directions(n) {
                if mesh.dofs.kind(dof) != DofKind::Twist {
                    u.iter_mut().zip(d).for_each(|(u, d)| *u += d * shape[dof]);
                }
            }
            // e_x × ρ = (0, −ρ_z, ρ_y).
            moment += -rho[1] * u[1] + rho[0] * u[2];
            radius2 += rho[0] * rho[0] + rho[1] * rho[1];
            total += u.iter().map(|u| u * u).sum::<f64>();
        }
        turn += moment * moment / radius2;
    }
    if total > 0.0 {
        turn / total
    } else {
        0.0
    }
}
