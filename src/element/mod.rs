//! Elements: everything that puts mass, stiffness, damping or stretch into
//! the linear model, behind one interface ([`Element`]).
//!
//! An element names the global DOFs it acts on, in its own local order
//! (`None` where a support holds the node), declares which local pairs it
//! couples (the assembler's sparsity is the union of these declarations, so
//! no entry is stored that no element writes), and writes its small dense
//! blocks into caller-owned arrays. Elements know nothing of the global
//! matrices; [`crate::assemble::Pattern`] scatters them.
//!
//! The kinds: the [`cable`] element of a span, the suspension string's
//! [`pendulum`], a span's [`longitudinal`] inertia, its condensed
//! [`stretch`] (a column of the low-rank factor U, not a sparse block) and
//! the attachments anywhere on a span: a [`point_mass`] and a [`damper`];
//! with torsion on (issue 21), the twist of each element and a clamp's
//! twist spring ([`torsion`]), and the twist's devices (issue 24): a
//! [`detuning`] pendulum and a [`twist_damper`].
//! Attachments are built from the case by the builders in [`ATTACHMENTS`];
//! a new kind is one file and one line there (docs/architecture.md). An
//! element between two wires of a line, the [`interphase_spacer`], is
//! built by [`Mesh::of_line`] once the wires are joined; so is a bundle's
//! [`bundle_spacer`] between its subconductor lines.

pub mod attachment;
pub mod bundle_spacer;
pub mod cable;
pub mod damper;
pub mod detuning;
pub mod interphase_spacer;
pub mod longitudinal;
pub mod pendulum;
pub mod point_mass;
pub mod stretch;
pub mod torsion;
pub mod twist_damper;

pub use cable::{Cable, CableElement};
pub use longitudinal::LongitudinalInertia;
pub use pendulum::{Pendulum, StringPendulum};
pub use stretch::SpanStretch;
pub use torsion::{TorsionElement, TwistSpring};

use crate::mesh::Mesh;
use crate::model::Section;
use std::sync::Arc;

/// Global components (x, y, z).
pub type Vec3 = [f64; 3];

/// The most local DOFs an element may have (a local block is at most
/// `MAX_DOFS²` entries): room for a two-node element with six DOFs a node.
pub const MAX_DOFS: usize = 12;

/// Which of the three matrices an element writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Matrix {
    /// M, kg.
    Mass,
    /// K, N/m.
    Stiffness,
    /// C, N·s/m: the element's own dashpots (the structural damping model
    /// is added by [`crate::assemble::Damping`]).
    Damping,
}

/// One element of the linear model.
///
/// Local blocks are n × n row-major (n = `self.dofs().len()`), entry
/// `a * n + b` coupling local DOFs a and b, and are written whole (entries
/// of held DOFs included; the assembler skips them).
pub trait Element: std::fmt::Debug + Send + Sync {
    /// The global nodes the element acts on.
    fn nodes(&self) -> &[usize];

    /// The global DOF of each local DOF, `None` where a support holds it.
    fn dofs(&self) -> &[Option<usize>];

    /// Whether the element can couple local DOFs `a` and `b` (in any state
    /// of the section: a pair whose entry is zero only by the present
    /// geometry is still declared). Default: every pair.
    fn couples(&self, a: usize, b: usize) -> bool {
        let _ = (a, b);
        true
    }

    /// Whether the element writes `matrix`.
    fn writes(&self, matrix: Matrix) -> bool;

    /// Writes the local block of `matrix` into `out` (length n²). Called
    /// only for a matrix the element [`writes`](Self::writes).
    fn matrix_into(&self, matrix: Matrix, out: &mut [f64]);

    /// N, the force (global x, y, z) with which the element's `matrix` rows
    /// at global node `node` push that node for the global DOF field `x`
    /// (displacements for K, accelerations for M, velocities for C):
    /// −(the rows of all the node's directions, held ones included) · x.
    /// `None` if the element does not act on the node. The support
    /// reactions are summed from these.
    fn node_force(&self, matrix: Matrix, node: usize, x: &[f64]) -> Option<Vec3> {
        let _ = (matrix, node, x);
        None
    }

    /// The element's column of the span factor U (the condensed stretch):
    /// the span's index and the coefficients on the local DOFs, in
    /// √(N/m). `None` for elements without stretch.
    fn stretch(&self) -> Option<(usize, &[f64])> {
        None
    }
}

/// Builds one attachment kind's elements on a meshed section (DOFs, node
/// geometry and cable elements in place).
pub type Builder = fn(&Section, &Mesh) -> Vec<Arc<dyn Element>>;

/// The attachment kinds, in assembly order: one line per kind.
pub const ATTACHMENTS: &[Builder] = &[
    point_mass::build,
    damper::build,
    detuning::build,
    twist_damper::build,
];
