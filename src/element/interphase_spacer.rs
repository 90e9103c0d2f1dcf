//! An interphase spacer (issue 23): an insulating rod between a point of
//! one wire and the same point (span, fraction along x) of another.
//!
//! Each end is a point on its wire's cable element ([`Attachment`]): its
//! motion r = Σ_p N_p Σ_i d_i q_i. The rod is an axial spring of stiffness
//! k along its unit axis e (from the first end to the second at the static
//! state), so its energy is ½ k (e · (r_b − r_a))² and its block
//! K = k g gᵀ, g_i = ±N_p (d_i · e) (− at the first end, + at the second);
//! it turns freely about its ends, so motion across e is not resisted. Its
//! mass m sits half at each end, (m/2) I at the point (the point mass's
//! consistent block). Installed at the static state it carries no static
//! force, hence no geometric stiffness.
//!
//! A rigid rod is a penalty: k = [`RIGID_FACTOR`] times the stiffer of the
//! two cable elements' T/l holding the ends. A wire's point stiffness
//! there, T L / (x (L − x)), is below T/l, so the penalty leaves the
//! constraint violated by less than 1e-6 of the motion it stops.

use super::attachment::Attachment;
use super::{Element, Matrix};
use crate::mesh::Mesh;
use crate::model::interphase::{InterphaseSpacer, RodStiffness};

type Vec3 = [f64; 3];

/// The rigid rod's stiffness over the stiffer cable element's T/l at its
/// ends.
pub const RIGID_FACTOR: f64 = 1e6;

/// One spacer on the mesh.
#[derive(Debug, Clone)]
pub struct SpacerElement {
    /// Its ends, on the first and the second wire.
    pub ends: [Attachment; 2],
    /// m, unit axis from the first end to the second (global x, y, z).
    pub axis: Vec3,
    /// m, the rod's length at the static state.
    pub length: f64,
    /// N/m along the axis (the penalty for a rigid rod).
    pub stiffness: f64,
    /// kg, the whole rod.
    pub mass: f64,
    nodes: Vec<usize>,
    dofs: Vec<Option<usize>>,
    /// Per local DOF: the end (0, 1), the node weight N_p and its direction.
    locals: Vec<(usize, f64, Vec3)>,
}

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The static position of an attachment's point.
pub(crate) fn point(mesh: &Mesh, at: &Attachment) -> Vec3 {
    let mut r = [0.0; 3];
    for (&k, w) in at.nodes.iter().zip(at.weights) {
        let n = &mesh.nodes[k];
        for (r, x) in r.iter_mut().zip([n.x, n.y, n.z]) {
            *r += w * x;
        }
    }
    r
}

/// N/m, T/l of the cable element holding an attachment.
pub(crate) fn cable_stiffness(mesh: &Mesh, span: usize, at: &Attachment) -> f64 {
    mesh.cables[mesh.spans[span].elements.clone()]
        .iter()
        .find(|e| e.nodes == at.nodes)
        .expect("the attachment's element")
        .cable
        .stiffness
}

impl SpacerElement {
    /// The spacer `spec` on a mesh of its line's wires.
    ///
    /// # Panics
    /// If a wire or span of `spec` is not in the mesh, or its two points
    /// coincide.
    pub fn new(mesh: &Mesh, spec: &InterphaseSpacer) -> Self {
        let spans = spec.wires.map(|w| mesh.line_span(w, spec.span));
        let ends = spans.map(|j| Attachment::locate(mesh, j, spec.position));
        let [a, b] = [point(mesh, &ends[0]), point(mesh, &ends[1])];
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let length = dot(d, d).sqrt();
        assert!(length > 0.0, "a spacer between coincident points");
        let axis = d.map(|c| c / length);
        let stiffness = match spec.stiffness {
            RodStiffness::Elastic(k) => k,
            RodStiffness::Rigid => {
                let [ka, kb] = [0, 1].map(|i| cable_stiffness(mesh, spans[i], &ends[i]));
                RIGID_FACTOR * ka.max(kb)
            }
        };
        let mut locals = Vec::new();
        let mut dofs = Vec::new();
        for (end, at) in ends.iter().enumerate() {
            for ((p, direction), dof) in at.translations().zip(at.dofs()) {
                locals.push((end, at.weights[p], direction));
                dofs.push(*dof);
            }
        }
        Self {
            nodes: ends.iter().flat_map(|e| e.nodes).collect(),
            dofs,
            locals,
            axis,
            length,
            stiffness,
            mass: spec.mass,
            ends,
        }
    }

    /// g_i = ±N_p (d_i · e): the rod's stretch per unit of local DOF i.
    fn stretch_rate(&self, i: usize) -> f64 {
        let (end, weight, direction) = self.locals[i];
        let sign = if end == 0 { -1.0 } else { 1.0 };
        sign * weight * dot(direction, self.axis)
    }

    /// The motion (m, global) of end `end`'s point in the field `x`.
    fn motion(&self, end: usize, x: &[f64]) -> Vec3 {
        let mut r = [0.0; 3];
        for ((e, weight, direction), dof) in self.locals.iter().zip(&self.dofs) {
            if let (true, Some(d)) = (*e == end, dof) {
                for (r, c) in r.iter_mut().zip(direction) {
                    *r += weight * c * x[*d];
                }
            }
        }
        r
    }
}

impl Element for SpacerElement {
    fn nodes(&self) -> &[usize] {
        &self.nodes
    }

    fn dofs(&self) -> &[Option<usize>] {
        &self.dofs
    }

    fn writes(&self, matrix: Matrix) -> bool {
        match matrix {
            Matrix::Stiffness => true,
            Matrix::Mass => self.mass > 0.0,
            Matrix::Damping => false,
        }
    }

    fn matrix_into(&self, matrix: Matrix, out: &mut [f64]) {
        let n = self.locals.len();
        for (i, p) in self.locals.iter().enumerate() {
            for (j, q) in self.locals.iter().enumerate() {
                out[i * n + j] = match matrix {
                    Matrix::Stiffness => {
                        self.stiffness * self.stretch_rate(i) * self.stretch_rate(j)
                    }
                    Matrix::Mass if p.0 == q.0 => 0.5 * self.mass * p.1 * q.1 * dot(p.2, q.2),
                    _ => 0.0,
                };
            }
        }
    }

    fn node_force(&self, matrix: Matrix, node: usize, x: &[f64]) -> Option<Vec3> {
        let (end, at) = (self.ends.iter().enumerate()).find(|(_, at)| at.nodes.contains(&node))?;
        let s = at.nodes.iter().position(|&k| k == node).expect("found");
        let weight = at.weights[s];
        Some(match matrix {
            Matrix::Stiffness => {
                let [a, b] = [self.motion(0, x), self.motion(1, x)];
                let stretch = dot(self.axis, [b[0] - a[0], b[1] - a[1], b[2] - a[2]]);
                // The rod pulls its first end towards the second when stretched.
                let sign = if end == 0 { 1.0 } else { -1.0 };
                self.axis
                    .map(|e| sign * weight * self.stiffness * stretch * e)
            }
            Matrix::Mass => self.motion(end, x).map(|r| -0.5 * self.mass * weight * r),
            Matrix::Damping => [0.0; 3],
        })
    }
}

/// The spacers of a line's mesh, in the case's order.
pub fn build(mesh: &Mesh, spacers: &[InterphaseSpacer]) -> Vec<std::sync::Arc<dyn Element>> {
    spacers
        .iter()
        .map(|s| std::sync::Arc::new(SpacerElement::new(mesh, s)) as std::sync::Arc<dyn Element>)
        .collect()
}
