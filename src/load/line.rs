//! The load of a line of several wires (issue 23): each wire's own load
//! ([`super::aerodynamic`]: its section, tables and diameter) built on the
//! wire's own mesh, applied to the wire's slice of the line's DOFs.
//!
//! The line's numbering is line after line, each wire numbered as its own
//! mesh ([`crate::mesh::Mesh::of_line`]), so a wire's load runs unchanged on
//! the slice `dofs` of the line's vectors, and its nodes are the line's
//! shifted by `nodes.start`. Interphase spacers add elements, no DOFs: every
//! DOF of the line is some wire's.

use super::{Forcing, Part};
use crate::mesh::LineMesh;
use std::ops::Range;

/// One wire's load and where its DOFs and nodes sit in the line.
struct WireLoad {
    dofs: Range<usize>,
    nodes: Range<usize>,
    load: Box<dyn Part>,
}

/// The loads of every wire of a line, each on its own DOFs.
pub struct LineLoad {
    wires: Vec<WireLoad>,
}

impl Clone for LineLoad {
    fn clone(&self) -> Self {
        Self {
            wires: (self.wires.iter())
                .map(|w| WireLoad {
                    dofs: w.dofs.clone(),
                    nodes: w.nodes.clone(),
                    load: w.load.boxed_clone(),
                })
                .collect(),
        }
    }
}

impl std::fmt::Debug for LineLoad {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LineLoad")
            .field("wires", &self.wires.len())
            .finish()
    }
}

/// The slice `r` of `x`, or `x` itself when it is empty (a caller that
/// passes no displacements).
fn slice<'a>(x: &'a [f64], r: &Range<usize>) -> &'a [f64] {
    if x.is_empty() {
        x
    } else {
        &x[r.clone()]
    }
}

impl LineLoad {
    /// The line's load from each wire's load (on the wire's own mesh) and
    /// the wire's place in the line's mesh, in the line's order.
    pub fn new(wires: impl IntoIterator<Item = (Box<dyn Part>, LineMesh)>) -> Self {
        Self {
            wires: (wires.into_iter())
                .map(|(load, line)| WireLoad {
                    dofs: line.dofs,
                    nodes: line.nodes,
                    load,
                })
                .collect(),
        }
    }
}

impl Forcing for LineLoad {
    fn force(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        for w in &mut self.wires {
            let (q, v) = (slice(q, &w.dofs), slice(v, &w.dofs));
            w.load.force(t, q, v, &mut f[w.dofs.clone()]);
        }
    }

    fn add_force(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64], scratch: &mut [f64]) {
        for w in &mut self.wires {
            let (q, v) = (slice(q, &w.dofs), slice(v, &w.dofs));
            let r = w.dofs.clone();
            w.load
                .add_force(t, q, v, &mut f[r.clone()], &mut scratch[r]);
        }
    }

    fn depends_on_state(&self) -> bool {
        self.wires.iter().any(|w| w.load.depends_on_state())
    }

    fn velocity_jacobian(&self, entry: &mut dyn FnMut(usize, usize, f64)) {
        for w in &self.wires {
            let at = w.dofs.start;
            w.load
                .velocity_jacobian(&mut |i, j, x| entry(i + at, j + at, x));
        }
    }

    fn displacement_jacobian(&self, entry: &mut dyn FnMut(usize, usize, f64)) {
        for w in &self.wires {
            let at = w.dofs.start;
            w.load
                .displacement_jacobian(&mut |i, j, x| entry(i + at, j + at, x));
        }
    }

    fn add_nodal_load(&self, node: usize, load: &mut [f64; 3]) {
        if let Some(w) = self.wires.iter().find(|w| w.nodes.contains(&node)) {
            w.load.add_nodal_load(node - w.nodes.start, load);
        }
    }
}
