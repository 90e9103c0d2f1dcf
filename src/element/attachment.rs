//! A device fixed at a point of a span (a point mass, a dashpot to ground):
//! where the point sits on the mesh and its local block.
//!
//! The point lies in one cable element, between nodes a and b, at the
//! linear shape-function weights (N_a, N_b) (N_a + N_b = 1). Its
//! displacement is r = Σ_p N_p Σ_i d_i q_i over the element's DOFs i of
//! node p, d_i the DOF's unit direction, so a device of 3 × 3 tensor T
//! (kg for a mass: m I; N s/m for a dashpot: Σ c e eᵀ) adds
//! B_ij = N_p N_q d_iᵀ T d_j, i of node p, j of node q: the consistent
//! point matrix N Nᵀ ⊗ T projected on the DOFs.

use super::{Element, Matrix};
use crate::mesh::{DofKind, Mesh, NodeKind};
use crate::model::Section;
use std::sync::Arc;

type Vec3 = [f64; 3];
/// A device's tensor in global (x, y, z).
pub type Tensor = [[f64; 3]; 3];

/// The most local DOFs of an attachment: two nodes of two DOFs.
const MAX_LOCAL: usize = 4;

/// One local DOF of an attachment.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Local {
    dof: usize,
    kind: DofKind,
    /// 0 for node a, 1 for node b.
    end: usize,
    direction: Vec3,
    /// Whether its node is a suspension clamp (its directions follow the
    /// string, not the span's frame).
    clamp: bool,
}

/// Where a device sits: the nodes around its point, their weights and DOFs.
#[derive(Debug, Clone, PartialEq)]
pub struct Attachment {
    /// The two nodes of the cable element holding the point.
    pub nodes: [usize; 2],
    /// (N_a, N_b), the linear shape functions at the point.
    pub weights: [f64; 2],
    locals: Vec<Local>,
    dofs: Vec<Option<usize>>,
}

impl Attachment {
    /// The point at fraction `position` (0 < p < 1) of span `span`'s length
    /// along the line (x, between its end nodes, as monitors count it) on
    /// its static profile.
    ///
    /// # Panics
    /// If `span` is not a span of the mesh.
    pub fn locate(mesh: &Mesh, span: usize, position: f64) -> Self {
        let nodes = mesh.spans[span].nodes.clone();
        let x = |k: usize| mesh.nodes[k].x;
        let (left, right) = (x(nodes.start), x(nodes.end - 1));
        let target = left + position * (right - left);
        // The static profile's x increases along a span: the first node at
        // or beyond the target closes the element holding it.
        let b = (nodes.start + 1..nodes.end)
            .find(|&k| x(k) >= target)
            .unwrap_or(nodes.end - 1);
        let a = b - 1;
        let t = ((target - x(a)) / (x(b) - x(a))).clamp(0.0, 1.0);
        let mut locals = Vec::with_capacity(MAX_LOCAL);
        for (end, node) in [a, b].into_iter().enumerate() {
            let n = &mesh.nodes[node];
            // A device at a point acts on translations only, not the twist.
            let translations = mesh.dofs.with_directions(node);
            for (dof, direction) in
                translations.filter(|&(d, _)| mesh.dofs.kind(d) != DofKind::Twist)
            {
                let kind = mesh.dofs.kind(dof);
                let clamp = matches!(n.kind, NodeKind::Clamp { .. });
                locals.push(Local {
                    dof,
                    kind,
                    end,
                    direction,
                    clamp,
                });
            }
        }
        let dofs = locals.iter().map(|l| Some(l.dof)).collect();
        Self {
            nodes: [a, b],
            weights: [1.0 - t, t],
            locals,
            dofs,
        }
    }

    /// The global DOF of each local DOF (node a's first).
    pub fn dofs(&self) -> &[Option<usize>] {
        &self.dofs
    }

    /// Per local DOF, its node (0 for a, 1 for b) and its direction.
    pub fn translations(&self) -> impl Iterator<Item = (usize, Vec3)> + '_ {
        self.locals.iter().map(|l| (l.end, l.direction))
    }

    /// The twist DOFs of nodes a and b (`None` where the twist is held, or
    /// off).
    pub fn twists(&self, mesh: &Mesh) -> [Option<usize>; 2] {
        self.nodes.map(|k| mesh.dofs.dof(k, DofKind::Twist))
    }

    /// Whether local DOFs `i` and `j` can couple: within a span's frame the
    /// in-plane and out-of-plane directions are orthogonal and a device's
    /// tensor keeps them apart (m I, or dashpots along those two
    /// directions); a clamp's directions follow its string and couple with
    /// both.
    pub fn couples(&self, i: usize, j: usize) -> bool {
        let (p, q) = (&self.locals[i], &self.locals[j]);
        p.clamp || q.clamp || p.kind.family() == q.kind.family()
    }

    /// N, the force −N_s T r(x) (global x, y, z) of a device of `tensor`
    /// on global node `node` (`None` if it is neither of the element's
    /// nodes), r(x) = Σ_p N_p Σ_i d_i x_i the point's motion in the field
    /// `x`: the node's consistent share, its held directions included.
    pub fn node_force(&self, tensor: &Tensor, node: usize, x: &[f64]) -> Option<Vec3> {
        let s = self.nodes.iter().position(|&n| n == node)?;
        let mut r = [0.0; 3];
        for l in &self.locals {
            for (r, d) in r.iter_mut().zip(l.direction) {
                *r += self.weights[l.end] * d * x[l.dof];
            }
        }
        Some([0, 1, 2].map(|i| -self.weights[s] * dot(tensor[i], r)))
    }

    /// Writes B = N Nᵀ ⊗ `tensor` projected on the local DOFs into `out`
    /// (n × n row-major, n = `self.dofs().len()`).
    pub fn block_into(&self, tensor: &Tensor, out: &mut [f64]) {
        let n = self.locals.len();
        for (i, p) in self.locals.iter().enumerate() {
            let t_p: Vec3 = [0, 1, 2].map(|r| dot(tensor[r], p.direction));
            for (j, q) in self.locals.iter().enumerate() {
                let weight = self.weights[p.end] * self.weights[q.end];
                out[i * n + j] = weight * dot(q.direction, t_p);
            }
        }
    }
}

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `c e eᵀ`, a dashpot (or spring) of coefficient `c` along unit `e`.
pub fn along(c: f64, e: Vec3) -> Tensor {
    [0, 1, 2].map(|r| [0, 1, 2].map(|s| c * e[r] * e[s]))
}

/// A device at a point of a span: where it sits, its 3 × 3 tensor and the
/// matrix it enters (M for a point mass, C for a dashpot).
#[derive(Debug, Clone, PartialEq)]
pub struct Device {
    pub at: Attachment,
    /// kg or N s/m, in global (x, y, z).
    pub tensor: Tensor,
    pub matrix: Matrix,
}

impl Device {
    /// Writes the local block N Nᵀ ⊗ T on the DOFs into `out` (n × n
    /// row-major).
    pub fn block_into(&self, out: &mut [f64]) {
        self.at.block_into(&self.tensor, out);
    }
}

impl Element for Device {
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
        matrix == self.matrix
    }

    fn matrix_into(&self, _: Matrix, out: &mut [f64]) {
        self.block_into(out);
    }

    /// The device's consistent share at a node of its element: the
    /// conductor carries it to that node, and a support node hands it on.
    fn node_force(&self, matrix: Matrix, node: usize, x: &[f64]) -> Option<Vec3> {
        (matrix == self.matrix)
            .then(|| self.at.node_force(&self.tensor, node, x))
            .flatten()
    }
}

/// Builds every device `place` finds in `section`, shared for the mesh.
pub fn shared(
    section: &Section,
    mesh: &Mesh,
    place: fn(&Section, &Mesh) -> Vec<Device>,
) -> Vec<Arc<dyn Element>> {
    place(section, mesh)
        .into_iter()
        .map(|e| Arc::new(e) as Arc<dyn Element>)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Section;

    fn mesh() -> Mesh {
        let text = "title = \"t\"\n[conductor]\ndiameter = 0.03\nmass_per_length = 1.5\n\
                    ea = 3e7\n[tension]\nhorizontal = 20000.0\n[mesh]\nelements_per_span = 10\n\
                    [[support]]\nx = 0.0\nz = 30.0\nkind = \"dead-end\"\n\
                    [[support]]\nx = 200.0\nz = 40.0\nkind = \"dead-end\"\n";
        let section = Section::from_toml(text, "t").unwrap();
        let state = crate::statics::solve(&section).unwrap();
        Mesh::new(&section, &state)
    }

    /// Between nodes the point takes the linear weights of its x, and a
    /// mass tensor m I keeps the whole mass: a unit translation along the
    /// span's out-of-plane normal (every w = 1) has kinetic form qᵀ B q = m.
    #[test]
    fn a_point_between_nodes_shares_its_mass_linearly() {
        let mesh = mesh();
        let at = Attachment::locate(&mesh, 0, 0.234);
        let [a, b] = at.nodes;
        assert_eq!(b, a + 1);
        let (xa, xb) = (mesh.nodes[a].x, mesh.nodes[b].x);
        let x = mesh.nodes[0].x + 0.234 * (mesh.nodes[10].x - mesh.nodes[0].x);
        assert!(xa < x && x < xb);
        assert!((at.weights[1] - (x - xa) / (xb - xa)).abs() < 1e-12);
        assert!((at.weights[0] + at.weights[1] - 1.0).abs() < 1e-15);
        let n = at.dofs().len();
        assert_eq!(n, 4);
        let mut block = vec![0.0; n * n];
        let m = 7.0;
        at.block_into(&[[m, 0.0, 0.0], [0.0, m, 0.0], [0.0, 0.0, m]], &mut block);
        let q: Vec<f64> = (at.locals.iter())
            .map(|l| f64::from(u8::from(l.kind == DofKind::OutOfPlane)))
            .collect();
        let form: f64 = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| q[i] * block[i * n + j] * q[j])
            .sum();
        assert!((form - m).abs() < 1e-12, "{form}");
        // In-plane and out-of-plane DOFs of interior nodes do not couple,
        // and their entries are zero.
        for i in 0..n {
            for j in 0..n {
                let same = at.locals[i].kind.family() == at.locals[j].kind.family();
                assert_eq!(at.couples(i, j), same);
                if !same {
                    assert!(block[i * n + j].abs() < 1e-12);
                }
            }
        }
    }
}
