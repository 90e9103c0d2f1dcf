//! Several lines in one mesh (issues 18 and 23): each wire of a line (a
//! phase conductor or a shield wire; later a subconductor) is meshed as a
//! section of its own, then the meshes are joined with the mesh's
//! numbering: line after line, node-major inside each, so every line keeps
//! its banded chains. The lines share nothing but the elements that join
//! them (interphase spacers); the towers are rigid.

use super::{Mesh, SpanMesh};
use crate::element::interphase_spacer;
use crate::error::CaseError;
use crate::model::interphase::InterphaseSpacer;
use crate::model::line::Line;
use crate::model::Section;
use crate::statics::StaticState;
use std::ops::Range;

/// Where one line sits in a mesh of several.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LineMesh {
    /// Its global nodes.
    pub nodes: Range<usize>,
    /// Its spans in [`Mesh::spans`] (span j of the line is `spans.start + j`).
    pub spans: Range<usize>,
    /// Its global DOFs (contiguous: the numbering is line after line).
    pub dofs: Range<usize>,
}

/// The offsets that move one line's mesh behind the lines before it.
#[derive(Debug, Clone, Copy)]
struct Shift {
    node: usize,
    dof: usize,
    span: usize,
    cable: usize,
}

impl Shift {
    fn dof(self, d: Option<usize>) -> Option<usize> {
        d.map(|d| d + self.dof)
    }

    fn nodes<const N: usize>(self, nodes: [usize; N]) -> [usize; N] {
        nodes.map(|k| k + self.node)
    }

    fn range(r: &Range<usize>, by: usize) -> Range<usize> {
        r.start + by..r.end + by
    }
}

impl Mesh {
    /// The mesh of a line: every wire's section meshed about its static
    /// state (`wires`, in the line's order), numbered one after the other,
    /// and the `spacers` joining them.
    ///
    /// # Errors
    /// [`CaseError::Invalid`] naming `phase` if a wire carries an attachment
    /// (point masses, dampers and the twist's devices name no wire: a line
    /// refuses them when it is read, a line built in code is refused here),
    /// or `support` if the wires have different numbers of spans.
    ///
    /// # Panics
    /// If a state does not belong to its section.
    pub fn of_line(
        wires: &[(&Section, &StaticState)],
        spacers: &[InterphaseSpacer],
    ) -> Result<Self, CaseError> {
        let parts: Vec<Mesh> = wires.iter().map(|(s, st)| Mesh::new(s, st)).collect();
        let label = |w: usize| wires[w].0.label.clone();
        Self::joined(parts, spacers, label)
    }

    /// The mesh of a line from its wires' own meshes (`parts`, each of one
    /// line, in the line's order) and the `spacers` joining them; `label(w)`
    /// names wire w's case in errors.
    ///
    /// # Errors
    /// As [`Mesh::of_line`].
    pub fn joined(
        parts: Vec<Mesh>,
        spacers: &[InterphaseSpacer],
        label: impl Fn(usize) -> String,
    ) -> Result<Self, CaseError> {
        let invalid = |w: usize, key: &str, reason: String| CaseError::Invalid {
            path: label(w),
            key: key.into(),
            reason,
        };
        let spans = parts.first().map_or(0, |p| p.spans.len());
        for (w, part) in parts.iter().enumerate() {
            if parts.len() > 1 && !part.attachments.is_empty() {
                return Err(invalid(
                    w,
                    "phase",
                    format!(
                        "wire {} of the line carries {} attachments (point masses, dampers, \
                         pendulums or twist dampers): not yet on a wire of a line",
                        w + 1,
                        part.attachments.len()
                    ),
                ));
            }
            if part.spans.len() != spans {
                return Err(invalid(
                    w,
                    "support",
                    format!(
                        "wire {} has {} spans, wire 1 {spans}: the wires of a line hang on the \
                         same towers",
                        w + 1,
                        part.spans.len()
                    ),
                ));
            }
        }
        let mut parts = parts.into_iter();
        let mut mesh = parts.next().expect("a line has a wire");
        parts.for_each(|part| mesh.append(part));
        let built = interphase_spacer::build(&mesh, spacers);
        mesh.attachments.extend(built);
        Ok(mesh)
    }

    /// The mesh of a validated `line` about its wires' static `states` (in
    /// its order): [`Self::of_line`] with its interphase spacers and, for a
    /// bundle modelled as its subconductors (issue 24), the bundle's spacers.
    ///
    /// # Errors
    /// As [`Self::of_line`].
    pub fn of_line_case(line: &Line, states: &[StaticState]) -> Result<Self, CaseError> {
        let wires: Vec<_> = line.wires.iter().map(|w| &w.section).zip(states).collect();
        let mut mesh = Self::of_line(&wires, &line.spacers)?;
        if let Some(bundle) = &line.bundle {
            let built = crate::element::bundle_spacer::build(&mesh, bundle);
            mesh.attachments.extend(built);
        }
        Ok(mesh)
    }

    /// The line `line` of the mesh's lines.
    pub fn line(&self, line: usize) -> &LineMesh {
        &self.lines[line]
    }

    /// Global span of span `j` of line `line`.
    pub fn line_span(&self, line: usize, j: usize) -> usize {
        let spans = &self.lines[line].spans;
        assert!(j < spans.len(), "span {j} of a line of {}", spans.len());
        spans.start + j
    }

    /// The line holding global span `span`.
    pub fn line_of_span(&self, span: usize) -> usize {
        (self.lines.iter())
            .position(|l| l.spans.contains(&span))
            .expect("a span of the mesh")
    }

    /// Appends `part` (a mesh of one line) behind this mesh's lines.
    fn append(&mut self, part: Mesh) {
        let s = Shift {
            node: self.nodes.len(),
            dof: self.dofs.len(),
            span: self.spans.len(),
            cable: self.cables.len(),
        };
        self.lines.push(LineMesh {
            nodes: Shift::range(&(0..part.nodes.len()), s.node),
            spans: Shift::range(&(0..part.spans.len()), s.span),
            dofs: Shift::range(&(0..part.dofs.len()), s.dof),
        });
        self.dofs.append(&part.dofs);
        self.nodes.extend(part.nodes.into_iter().map(|mut n| {
            n.span += s.span;
            n
        }));
        self.cables.extend(part.cables.into_iter().map(|mut e| {
            e.span += s.span;
            e.nodes = s.nodes(e.nodes);
            e.dofs = e.dofs.map(|d| s.dof(d));
            e
        }));
        self.spans
            .extend(part.spans.into_iter().map(|span| SpanMesh {
                nodes: Shift::range(&span.nodes, s.node),
                elements: Shift::range(&span.elements, s.cable),
                ends: span.ends.map(|end| end.map(|(d, c)| (s.dof(d), c))),
                ..span
            }));
        self.pendulums
            .extend(part.pendulums.into_iter().map(|mut p| {
                p.node += s.node;
                p.dofs = p.dofs.map(|d| s.dof(d));
                p
            }));
        self.longitudinal
            .extend(part.longitudinal.into_iter().map(|mut l| {
                l.nodes = s.nodes(l.nodes);
                l.dofs = l.dofs.map(|d| s.dof(d));
                l
            }));
        self.stretches
            .extend(part.stretches.into_iter().map(|mut t| {
                t.span += s.span;
                t.nodes.iter_mut().for_each(|k| *k += s.node);
                t.dofs.iter_mut().for_each(|d| *d = s.dof(*d));
                t
            }));
        self.torsion.extend(part.torsion.into_iter().map(|mut t| {
            t.span += s.span;
            t.nodes = s.nodes(t.nodes);
            t.dofs = t.dofs.map(|d| s.dof(d));
            t
        }));
        self.twist_springs
            .extend(part.twist_springs.into_iter().map(|mut t| {
                t.node += s.node;
                t.dofs = t.dofs.map(|d| s.dof(d));
                t
            }));
    }
}
