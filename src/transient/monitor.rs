//! Monitored points: the displacement of a node from the static state,
//! horizontal (global y, downwind positive) and vertical (global z, up
//! positive), in m, and their recorded history: all of it, or a window of
//! the latest samples so that a long run's memory stays flat.

use crate::mesh::Mesh;

type Vec3 = [f64; 3];

/// A node whose displacement is recorded.
#[derive(Debug, Clone)]
pub struct Monitor {
    /// Name in reports and files (`span 2 mid-span`, or the case's label).
    pub label: String,
    /// 0-based span.
    pub span: usize,
    /// Global node.
    pub node: usize,
    /// m, static position (x, y, z).
    pub position: Vec3,
    /// The node's DOFs with their global directions.
    dofs: Vec<(usize, Vec3)>,
    /// s.
    pub time: Vec<f64>,
    /// m, global y displacement at each recorded time.
    pub horizontal: Vec<f64>,
    /// m, global z displacement at each recorded time.
    pub vertical: Vec<f64>,
    /// Samples kept at least (the latest), `None`: all.
    window: Option<usize>,
}

impl Monitor {
    /// The mid-span node of span `span` (the node nearest to the middle of
    /// the span's node range).
    pub fn midspan(mesh: &Mesh, span: usize) -> Self {
        let nodes = &mesh.spans[span].nodes;
        let node = nodes.start + (nodes.end - nodes.start - 1) / 2;
        Self::at(mesh, span, node).with_label(format!("span {} mid-span", span + 1))
    }

    /// The node of span `span` nearest to the fraction `position` (0 … 1)
    /// of the span's length along the line (x) from its left support.
    ///
    /// # Panics
    /// If `span` is not a span of the mesh.
    pub fn at_position(mesh: &Mesh, span: usize, position: f64) -> Self {
        let nodes = mesh.spans[span].nodes.clone();
        let (left, right) = (mesh.nodes[nodes.start].x, mesh.nodes[nodes.end - 1].x);
        let target = left + position * (right - left);
        let node = nodes
            .min_by(|&a, &b| {
                let d = |k: usize| (mesh.nodes[k].x - target).abs();
                d(a).total_cmp(&d(b))
            })
            .expect("a span has nodes");
        Self::at(mesh, span, node)
    }

    /// Renames the monitor.
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    /// Monitor of `node` in `span`.
    pub fn at(mesh: &Mesh, span: usize, node: usize) -> Self {
        let n = &mesh.nodes[node];
        Self {
            label: format!("node {node}"),
            span,
            node,
            position: [n.x, n.y, n.z],
            dofs: node_dofs(mesh, node),
            time: Vec::new(),
            horizontal: Vec::new(),
            vertical: Vec::new(),
            window: None,
        }
    }

    /// The orbit metrics of the latest samples: the whole history, or with a
    /// window exactly its last `samples` (whatever was dropped so far), so
    /// the metrics do not depend on when the oldest half was last dropped.
    pub fn metrics(&self, cycles: usize) -> Option<crate::orbit::OrbitMetrics> {
        let from = self.window.map_or(0, |w| self.time.len().saturating_sub(w));
        crate::orbit::orbit_metrics(
            &self.time[from..],
            &self.horizontal[from..],
            &self.vertical[from..],
            cycles,
        )
    }

    /// Keeps at least the latest `samples` samples (and at most twice as
    /// many) instead of the whole history.
    pub fn with_window(mut self, samples: usize) -> Self {
        self.window = Some(samples.max(1));
        self
    }

    /// m, global displacement (x, y, z) of the node for DOF vector `q`.
    pub fn displacement(&self, q: &[f64]) -> Vec3 {
        let mut d = [0.0; 3];
        for (i, dir) in &self.dofs {
            for c in 0..3 {
                d[c] += q[*i] * dir[c];
            }
        }
        d
    }

    /// Records the state at time `t`.
    pub fn record(&mut self, t: f64, q: &[f64]) {
        let d = self.displacement(q);
        self.time.push(t);
        self.horizontal.push(d[1]);
        self.vertical.push(d[2]);
        if let Some(old) = excess(self.time.len(), self.window) {
            for v in [&mut self.time, &mut self.horizontal, &mut self.vertical] {
                v.drain(..old);
            }
        }
    }
}

/// The DOFs of `node` with the global direction (x, y, z) each moves it
/// along: its displacement is Σ q_d direction_d.
pub(crate) fn node_dofs(mesh: &Mesh, node: usize) -> Vec<(usize, Vec3)> {
    mesh.dofs.with_directions(node).collect()
}

/// How many of the oldest of `len` samples to drop for a `window` of the
/// latest: the oldest half at twice the window, which keeps the cost per
/// sample constant and the storage allocated once.
pub(crate) fn excess(len: usize, window: Option<usize>) -> Option<usize> {
    window.filter(|&w| len >= 2 * w).map(|w| len - w)
}
