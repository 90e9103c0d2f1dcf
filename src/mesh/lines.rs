//! Several lines in one mesh (issues 18 and 23): each wire of a line (a
//! phase conductor or a shield wire; later a subconductor) is meshed as a
//! section of its own, then the meshes are joined with the mesh's
//! numbering: line after line, node-major inside each, so every line keeps
//! its banded chains. The lines share nothing but the elements that join
//! them (interphase spacers); the towers are rigid.

use super::{Mesh, SpanMesh};
use crate::element::interphase_spacer;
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
    /// # Panics
    /// If a state does not belong to its section, the wires have different
    /// numbers of spans, or a wire carries an attachment (point masses,
    /// dampers and the twist's devices name no wire: a line refuses them).
    pub fn of_line(wires: &[(&Section, &StaticState)], spacers: &[InterphaseSpacer]) -> Self {
        let parts: Vec<Mesh> = wires.iter().map(|(s, st)| Mesh::new(s, st)).collect();
        let mut mesh = Self::join(parts);
        let built = interphase_spacer::build(&mesh, spacers);
        mesh.attachments.extend(built);
        mesh
    }

    /// The mesh of a validated `line` about its wires' static `states` (in
    /// its order): [`Self::of_line`] with its interphase spacers and, for a
    /// bundle modelled as its subconductors (issue 24), the bundle's spacers.
    ///
    /// # Panics
    /// As [`Self::of_line`].
    pub fn of_line_case(line: &Line, states: &[StaticState]) -> Self {
        let wires: Vec<_> = line.wires.iter().map(|w| &w.section).zip(states).collect();
        let mut mesh = Self::of_line(&wires, &line.spacers);
        if let Some(bundle) = &line.bundle {
            let built = crate::element::bundle_spacer::build(&mesh, bundle);
            mesh.attachments.extend(built);
        }
        mesh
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

    /// Joins meshes of one line each into one mesh of several.
    fn join(parts: Vec<Mesh>) -> Self {
        let mut parts = parts.into_iter();
        let mut mesh = parts.next().expect("a line has a wire");
        for part in parts {
            assert!(
                part.attachments.is_empty() && mesh.attachments.is_empty(),
                "attachments on a wire of a line"
            );
            assert_eq!(
                part.spans.len(),
                mesh.lines[0].spans.len(),
                "wires on other towers"
            );
            mesh.append(part);
        }
        mesh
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
