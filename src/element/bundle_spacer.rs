//! A bundle's spacer (issue 24): a rigid frame clamping the n subconductor
//! lines of a bundle at one point (span, fraction along x) of each.
//!
//! Each clamp is a point on its subconductor's cable element
//! ([`Attachment`]): its translation r_s = Σ_p N_p Σ_i d_i q_i and its twist
//! φ_s = Σ_p N_p ϑ_p. The frame moves rigidly: every clamp translates with
//! it and turns with it, r_s = U + Θ e_x × ρ_s and φ_s = Θ (ρ_s the clamp's
//! static place relative to the others, Θ counter-clockwise about +x as the
//! twist). The frame is realised as links between neighbouring clamps
//! (subconductors s and s + 1, and n and 1 closing the ring for n ≥ 3),
//! each a penalty on the three ways the pair leaves a rigid motion:
//!
//!   e_1,2 = d · (r_b − r_a) − φ̄ d · (e_x × (ρ_b − ρ_a)), d = e_n, e_y,
//!   e_3 = ℓ (φ_b − φ_a),   φ̄ = (φ_a + φ_b) / 2,
//!
//! energy ½ k Σ e_k², so K = k Σ g_k g_kᵀ (g_k = ∂e_k/∂q), zero on every
//! rigid motion of the frame. ℓ = the bundle's radius turns the twist
//! into a length. k is the rigid interphase rod's penalty
//! ([`interphase_spacer::RIGID_FACTOR`] times the stiffer holding cable
//! element's T/l), so the frame's flexibility is below 1e-6 of the
//! conductor's there. With the twist on, the ring is rigid for any n ≥ 2
//! (the twist equality fixes Θ for the pair's translations).
//!
//! The spacer's mass m sits at its clamps, m/n each as a point mass
//! ([`Device`]), so its polar inertia is m r². Installed at the static
//! state, it carries no static load.

use super::attachment::{Attachment, Device};
use super::interphase_spacer::{self, RIGID_FACTOR};
use super::{Element, Matrix};
use crate::mesh::Mesh;
use crate::model::subconductors::{BundleSpacer, SubconductorBundle};
use std::sync::Arc;

type Vec3 = [f64; 3];

/// The three constraint rows of a link.
const ROWS: usize = 3;

/// One link of a spacer's frame, between the clamps on two subconductors.
#[derive(Debug, Clone)]
pub struct SpacerLink {
    /// The clamps, on subconductors a and b.
    pub ends: [Attachment; 2],
    /// N/m on the translation rows; the twist row's ℓ² k is N·m/rad.
    pub stiffness: f64,
    /// The in-plane and out-of-plane unit directions d of the rows e_1, e_2.
    directions: [Vec3; 2],
    /// m, ℓ: the twist row's length (the bundle's radius).
    arm: f64,
    nodes: Vec<usize>,
    dofs: Vec<Option<usize>>,
    /// g_k, per row, on the local DOFs.
    rows: [Vec<f64>; ROWS],
}

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// e_x × ρ: the motion per unit twist of a point at ρ from the axis.
fn turned(rho: Vec3) -> Vec3 {
    [0.0, -rho[2], rho[1]]
}

impl SpacerLink {
    /// The link between clamps `ends` (on subconductors a, b) of a frame
    /// whose bundle has radius `radius` (m).
    fn new(mesh: &Mesh, spans: [usize; 2], ends: [Attachment; 2], radius: f64) -> Self {
        let [pa, pb] = [0, 1].map(|i| interphase_spacer::point(mesh, &ends[i]));
        let arm = turned([pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]]);
        let span = &mesh.spans[spans[0]];
        let directions = [span.in_plane, span.out_of_plane];
        let k = [0, 1].map(|i| interphase_spacer::cable_stiffness(mesh, spans[i], &ends[i]));
        let (mut nodes, mut dofs) = (Vec::new(), Vec::new());
        let mut rows: [Vec<f64>; ROWS] = Default::default();
        for (end, at) in ends.iter().enumerate() {
            let sign = if end == 0 { -1.0 } else { 1.0 };
            nodes.extend(at.nodes);
            for ((p, direction), dof) in at.translations().zip(at.dofs()) {
                dofs.push(*dof);
                for (row, d) in rows.iter_mut().zip(directions) {
                    row.push(sign * at.weights[p] * dot(d, direction));
                }
                rows[2].push(0.0);
            }
            for (p, twist) in at.twists(mesh).into_iter().enumerate() {
                dofs.push(twist);
                let w = at.weights[p];
                for (row, d) in rows.iter_mut().zip(directions) {
                    row.push(-0.5 * w * dot(d, arm));
                }
                rows[2].push(sign * radius * w);
            }
        }
        Self {
            ends,
            stiffness: RIGID_FACTOR * k[0].max(k[1]),
            directions,
            arm: radius,
            nodes,
            dofs,
            rows,
        }
    }

    /// The rows e_k (m) in the global field `x`: how far the pair is from a
    /// rigid motion.
    pub fn violation(&self, x: &[f64]) -> [f64; ROWS] {
        self.rows.clone().map(|g| {
            (g.iter().zip(&self.dofs))
                .filter_map(|(g, d)| d.map(|d| g * x[d]))
                .sum()
        })
    }

    /// What the link exerts on clamp a (subconductor a) for the global
    /// field `x`: the force k e_1 along the span's in-plane direction e_n
    /// and k e_2 along its out-of-plane e_y (N; clamp b takes the
    /// opposite), and the moment k ℓ e_3 about +x on b's twist (N·m; a
    /// takes the opposite).
    pub fn loads(&self, x: &[f64]) -> [f64; ROWS] {
        let e = self.violation(x);
        [
            self.stiffness * e[0],
            self.stiffness * e[1],
            self.stiffness * self.arm * e[2],
        ]
    }
}

impl Element for SpacerLink {
    fn nodes(&self) -> &[usize] {
        &self.nodes
    }

    fn dofs(&self) -> &[Option<usize>] {
        &self.dofs
    }

    fn writes(&self, matrix: Matrix) -> bool {
        matrix == Matrix::Stiffness
    }

    fn matrix_into(&self, _: Matrix, out: &mut [f64]) {
        let n = self.dofs.len();
        for i in 0..n {
            for j in 0..n {
                out[i * n + j] =
                    self.stiffness * self.rows.iter().map(|g| g[i] * g[j]).sum::<f64>();
            }
        }
    }

    /// The translation rows' force on a node of either clamp: the link pulls
    /// clamp a by k (e_1 e_n + e_2 e_y) and clamp b by the opposite, shared
    /// by the element's nodes as their weights say. (The twist row's moment
    /// is not a force.)
    fn node_force(&self, matrix: Matrix, node: usize, x: &[f64]) -> Option<Vec3> {
        if matrix != Matrix::Stiffness {
            return None;
        }
        let (end, at) = (self.ends.iter().enumerate()).find(|(_, at)| at.nodes.contains(&node))?;
        let p = at.nodes.iter().position(|&k| k == node).expect("found");
        let sign = if end == 0 { 1.0 } else { -1.0 };
        let e = self.violation(x);
        let [n, y] = self.directions;
        let scale = sign * self.stiffness * at.weights[p];
        Some([0, 1, 2].map(|c| scale * (e[0] * n[c] + e[1] * y[c])))
    }
}

/// One link of a bundle's spacer and where it sits.
#[derive(Debug, Clone)]
pub struct PlacedLink {
    /// 0-based, the spacer in the bundle's order ([`SubconductorBundle::spacers`]).
    pub spacer: usize,
    /// 0-based, the subconductors a and b it joins.
    pub pair: [usize; 2],
    pub link: SpacerLink,
}

/// The clamps of spacer `s`, one per subconductor.
fn clamps(mesh: &Mesh, bundle: &SubconductorBundle, s: &BundleSpacer) -> Vec<(usize, Attachment)> {
    (0..bundle.count)
        .map(|w| {
            let j = mesh.line_span(w, s.span);
            (j, Attachment::locate(mesh, j, s.position))
        })
        .collect()
}

/// The subconductor pairs (0-based) a spacer of an n-bundle links: 1–2 for
/// a twin, the ring 1–2, 2–3, …, n–1 for n ≥ 3.
pub fn ring(n: usize) -> Vec<[usize; 2]> {
    let pairs = if n == 2 { 1 } else { n };
    (0..pairs).map(|a| [a, (a + 1) % n]).collect()
}

/// The links of every spacer of a bundle's mesh, spacer by spacer, each
/// spacer's in the order of [`ring`].
pub fn links(mesh: &Mesh, bundle: &SubconductorBundle) -> Vec<PlacedLink> {
    (bundle.spacers.iter().enumerate())
        .flat_map(|(spacer, s)| {
            let clamps = clamps(mesh, bundle, s);
            ring(bundle.count)
                .into_iter()
                .map(|[a, b]| {
                    let ends = [clamps[a].1.clone(), clamps[b].1.clone()];
                    let spans = [clamps[a].0, clamps[b].0];
                    PlacedLink {
                        spacer,
                        pair: [a, b],
                        link: SpacerLink::new(mesh, spans, ends, bundle.radius),
                    }
                })
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The spacers of a bundle's mesh (its subconductors joined as a line), in
/// the bundle's order: their links, then their clamp masses.
pub fn build(mesh: &Mesh, bundle: &SubconductorBundle) -> Vec<Arc<dyn Element>> {
    let links = links(mesh, bundle)
        .into_iter()
        .map(|p| Arc::new(p.link) as Arc<dyn Element>);
    let masses = (bundle.spacers.iter())
        .filter(|s| s.mass > 0.0)
        .flat_map(|s| {
            let m = s.mass / bundle.count as f64;
            let tensor = [[m, 0.0, 0.0], [0.0, m, 0.0], [0.0, 0.0, m]];
            clamps(mesh, bundle, s).into_iter().map(move |(_, at)| {
                Arc::new(Device {
                    at,
                    tensor,
                    matrix: Matrix::Mass,
                }) as Arc<dyn Element>
            })
        });
    links.chain(masses).collect()
}
