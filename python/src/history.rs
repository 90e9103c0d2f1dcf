//! What a run's samples leave for Python: time histories as flat buffers
//! turned into numpy arrays at the end, and the DOF map of a mesh.

use gallop::mesh::Mesh;
use gallop::output::model_data::NodalMap;
use gallop::transient::{Sink, Transient};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Every sample of a run: time (s), the monitors' displacement (m, global
/// x, y, z, from the static state), each span's added horizontal tension
/// (N), each support's reaction (N, global, force on the support) and,
/// when asked, every node's displacement. Buffers grow by whole samples;
/// the per-sample nodal buffer is allocated once.
pub struct History {
    map: NodalMap,
    monitor_nodes: Vec<usize>,
    labels: Vec<String>,
    spans: usize,
    supports: usize,
    nodal: Vec<[f64; 3]>,
    pending: Vec<[f64; 3]>,
    fields: bool,
    time: Vec<f64>,
    monitors: Vec<f64>,
    tension: Vec<f64>,
    reactions: Vec<f64>,
    displacement: Vec<f64>,
}

impl History {
    pub fn new(transient: &Transient, fields: bool) -> Self {
        let mesh = &transient.model.mesh;
        let monitors = transient.monitors();
        let map = NodalMap::new(mesh);
        let nodes = map.len();
        let samples = transient.steps() + 1;
        let supports = transient.section.supports.len();
        Self {
            monitor_nodes: monitors.iter().map(|m| m.node).collect(),
            labels: monitors.iter().map(|m| m.label.clone()).collect(),
            spans: mesh.spans.len(),
            supports,
            nodal: vec![[0.0; 3]; nodes],
            pending: vec![[0.0; 3]; supports],
            fields,
            time: Vec::with_capacity(samples),
            monitors: Vec::with_capacity(samples * 3 * monitors.len()),
            tension: Vec::with_capacity(samples * mesh.spans.len()),
            reactions: Vec::with_capacity(samples * 3 * supports),
            displacement: Vec::with_capacity(if fields { samples * 3 * nodes } else { 0 }),
            map,
        }
    }

    /// Moves the histories into `dict` as arrays shaped (samples, …).
    pub fn into_dict(self, dict: &Bound<'_, PyDict>) -> PyResult<()> {
        let py = dict.py();
        let n = self.time.len();
        dict.set_item("time", PyArray1::from_vec(py, self.time))?;
        let m = self.monitor_nodes.len();
        dict.set_item(
            "monitor_displacement",
            PyArray1::from_vec(py, self.monitors).reshape([n, m, 3])?,
        )?;
        dict.set_item("monitor_labels", self.labels)?;
        dict.set_item(
            "tension_added",
            PyArray1::from_vec(py, self.tension).reshape([n, self.spans])?,
        )?;
        dict.set_item(
            "reactions",
            PyArray1::from_vec(py, self.reactions).reshape([n, self.supports, 3])?,
        )?;
        if self.fields {
            let nodes = self.nodal.len();
            dict.set_item(
                "displacement",
                PyArray1::from_vec(py, self.displacement).reshape([n, nodes, 3])?,
            )?;
        }
        Ok(())
    }
}

impl Sink for History {
    fn sample(&mut self, t: f64, q: &[f64], _v: &[f64], h: &[f64]) -> gallop::Result<()> {
        self.map.nodal_into(q, &mut self.nodal);
        self.time.push(t);
        for &node in &self.monitor_nodes {
            self.monitors.extend_from_slice(&self.nodal[node]);
        }
        self.tension.extend_from_slice(h);
        for r in &self.pending {
            self.reactions.extend_from_slice(r);
        }
        if self.fields {
            for d in &self.nodal {
                self.displacement.extend_from_slice(d);
            }
        }
        Ok(())
    }

    fn reactions(&mut self, _t: f64, reactions: &[[f64; 3]]) -> gallop::Result<()> {
        self.pending.copy_from_slice(reactions);
        Ok(())
    }
}

/// The DOF map: per DOF its node, kind and direction (global unit vector),
/// and per node its static position (m).
pub struct DofTable {
    node: Vec<i64>,
    kind: Vec<&'static str>,
    direction: Vec<f64>,
    position: Vec<f64>,
}

impl DofTable {
    pub fn of(mesh: &Mesh) -> Self {
        let dofs = &mesh.dofs;
        let n = dofs.len();
        Self {
            node: (0..n).map(|i| dofs.node(i) as i64).collect(),
            kind: (0..n).map(|i| dofs.kind(i).name()).collect(),
            direction: (0..n).flat_map(|i| dofs.direction(i)).collect(),
            position: mesh.nodes.iter().flat_map(|p| [p.x, p.y, p.z]).collect(),
        }
    }

    pub fn into_dict(self, dict: &Bound<'_, PyDict>) -> PyResult<()> {
        let py = dict.py();
        let n = self.node.len();
        let nodes = self.position.len() / 3;
        dict.set_item("dof_node", PyArray1::from_vec(py, self.node))?;
        dict.set_item("dof_kind", self.kind)?;
        dict.set_item(
            "dof_direction",
            PyArray1::from_vec(py, self.direction).reshape([n, 3])?,
        )?;
        dict.set_item(
            "node_position",
            PyArray1::from_vec(py, self.position).reshape([nodes, 3])?,
        )?;
        Ok(())
    }
}
