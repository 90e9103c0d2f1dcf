//! What a mode shape looks like: its family, dominant span, symmetry in that
//! span and modal mass.

use super::{Mode, Symmetry};
use crate::mesh::{DofKind, Family, Mesh};
use faer::ColRef;

/// Kinetic-energy shares of an M-normalised shape, per family (indexed by
/// [`Family::index`]): they sum to 1, less the twist–translation cross terms
/// of eccentric ice (which belong to no family).
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyShares {
    /// Per span, [in-plane, out-of-plane, torsional], from the span's cable
    /// and twist elements.
    pub spans: Vec<[f64; 3]>,
    /// Carried by the strings' pendulum masses (no twist).
    pub strings: [f64; 3],
}

impl EnergyShares {
    /// Energy of each family, over spans and strings.
    pub fn families(&self) -> [f64; 3] {
        let mut f = self.strings;
        for s in &self.spans {
            f[0] += s[0];
            f[1] += s[1];
            f[2] += s[2];
        }
        f
    }
}

/// The family holding the largest of the kinetic-energy shares
/// `[in-plane, out-of-plane, torsional]` (a tie goes to in-plane, then
/// out-of-plane).
pub fn dominant_family([in_plane, out_of_plane, torsional]: [f64; 3]) -> Family {
    if torsional > in_plane.max(out_of_plane) {
        Family::Torsional
    } else if in_plane >= out_of_plane {
        Family::InPlane
    } else {
        Family::OutOfPlane
    }
}

/// φᵀ M φ split by span and family, element by element.
pub fn energy_shares(mesh: &Mesh, phi: ColRef<'_, f64>) -> EnergyShares {
    let mut spans = vec![[0.0; 3]; mesh.spans.len()];
    for e in &mesh.cables {
        let q = e.dofs.map(|d| d.map_or(0.0, |d| phi[d]));
        let [n, y] = e.cable.energy_by_component(q);
        spans[e.span][0] += n;
        spans[e.span][1] += y;
    }
    for e in &mesh.torsion {
        spans[e.span][2] += e.twist_energy(phi.as_ref());
    }
    let mut strings = [0.0; 3];
    for p in &mesh.pendulums {
        for d in p.dofs.iter().flatten() {
            let family = mesh.dofs.kind(*d).family().index();
            strings[family] += p.pendulum.mass * phi[*d] * phi[*d];
        }
    }
    EnergyShares { spans, strings }
}

/// Displacement of `node` along the family's direction of `span`: the chord
/// normal e_n (in-plane) or the plane normal e_y (out-of-plane); its twist
/// (torsional).
fn component(mesh: &Mesh, phi: ColRef<'_, f64>, span: usize, node: usize, family: Family) -> f64 {
    let s = &mesh.spans[span];
    let target = match family {
        Family::InPlane => s.in_plane,
        Family::OutOfPlane => s.out_of_plane,
        Family::Torsional => {
            return (mesh.dofs.dof(node, DofKind::Twist)).map_or(0.0, |d| phi[d]);
        }
    };
    let dot = |a: [f64; 3]| a[0] * target[0] + a[1] * target[1] + a[2] * target[2];
    mesh.dofs
        .with_directions(node)
        .map(|(d, direction)| dot(direction) * phi[d])
        .sum()
}

/// Correlation of the span's displacement with its mirror image about the
/// span's mid-point, ∫ f(x) f(x_a + x_b − x) dx / ∫ f² dx ∈ [−1, 1]
/// (trapezoid rule on the nodes, mirror values interpolated linearly in x).
pub fn mirror_correlation(mesh: &Mesh, phi: ColRef<'_, f64>, span: usize, family: Family) -> f64 {
    let nodes = mesh.spans[span].nodes.clone();
    let x = |k: usize| mesh.nodes[k].x;
    // Each node's value once: the mirror images below read two of them.
    let values: Vec<f64> = (nodes.clone())
        .map(|k| component(mesh, phi, span, k, family))
        .collect();
    let f = |k: usize| values[k - nodes.start];
    let (xa, xb) = (x(nodes.start), x(nodes.end - 1));
    let at = |xm: f64| -> f64 {
        // Nodes increase in x: bisect for the element holding xm.
        let i = (nodes.start
            + 1
            + mesh.nodes[nodes.start + 1..nodes.end - 1].partition_point(|n| n.x < xm))
        .min(nodes.end - 1);
        let (x0, x1) = (x(i - 1), x(i));
        let t = ((xm - x0) / (x1 - x0)).clamp(0.0, 1.0);
        (1.0 - t) * f(i - 1) + t * f(i)
    };
    let (mut cross, mut square) = (0.0, 0.0);
    for k in nodes.clone() {
        let left = if k > nodes.start {
            x(k) - x(k - 1)
        } else {
            0.0
        };
        let right = if k + 1 < nodes.end {
            x(k + 1) - x(k)
        } else {
            0.0
        };
        let weight = 0.5 * (left + right);
        let fk = f(k);
        cross += weight * fk * at(xa + xb - x(k));
        square += weight * fk * fk;
    }
    if square > 0.0 {
        cross / square
    } else {
        0.0
    }
}

/// Classifies the M-normalised shape `phi` of eigenvalue `lambda` ((rad/s)²).
pub fn classify(mesh: &Mesh, phi: ColRef<'_, f64>, lambda: f64, index: usize) -> Mode {
    let shares = energy_shares(mesh, phi);
    let families = shares.families();
    let family = dominant_family(families);
    let span = shares
        .spans
        .iter()
        .enumerate()
        .map(|(j, s)| (j, s[0] + s[1] + s[2]))
        .fold((0, f64::NEG_INFINITY), |best, (j, e)| {
            if e > best.1 {
                (j, e)
            } else {
                best
            }
        })
        .0;
    let symmetry = if mirror_correlation(mesh, phi, span, family) >= 0.0 {
        Symmetry::Symmetric
    } else {
        Symmetry::Antisymmetric
    };
    // Scaled on the family's own DOFs: translations (m) for the
    // translational families, twists (rad) for the torsional one, so that
    // the modal mass is in kg, or kg·m² (per rad²) for a torsional mode.
    let torsional_mode = family == Family::Torsional;
    let largest = (phi.iter().enumerate())
        .filter(|&(i, _)| (mesh.dofs.kind(i) == DofKind::Twist) == torsional_mode)
        .fold(0.0, |a: f64, (_, x)| a.max(x.abs()));
    let omega = lambda.max(0.0).sqrt();
    Mode {
        index,
        omega,
        frequency: omega / (2.0 * std::f64::consts::PI),
        family,
        symmetry,
        span,
        modal_mass: 1.0 / (largest * largest),
        in_plane_share: families[0],
    }
}
