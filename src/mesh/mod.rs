//! The line mesh: nodes along every span's static profile, two-node cable
//! elements tagged with their span, pendulums at the suspension clamps, and
//! the DOF map.
//!
//! Axes (m): x along the line from the first support, y across (downwind +),
//! z up. Span j runs from support j to support j + 1; its nodes are equally
//! spaced in unstretched length along the static catenary; the mesh owns the
//! numbering ([`SpanMesh::nodes`], [`Mesh::support_node`]: nothing outside
//! this module computes a node number). Each span hangs in its own plane, spanned by its chord and its load
//! (vertical without wind, swung downwind by a mean wind); e_c is the unit
//! chord, e_n the unit normal to the chord in that plane (pointing up), e_y
//! the plane's unit normal (+y without wind). Every DOF carries its own
//! direction ([`DofMap::direction`]). Per node:
//! - interior node: in-plane v along e_n, out-of-plane w along e_y;
//! - suspension clamp: the two directions perpendicular to its (statically
//!   swung) string, u the one closest to +x (the swing along the line) and w
//!   = u × string (across, +y for a vertical string): the clamp cannot move
//!   along the inextensible string;
//! - dead-end: fixed, no DOF.
//!
//! The chord normal (not the local tangent normal) is the in-plane direction
//! because Irvine's inclined-cable theory is written in chord coordinates:
//! the span's condensed stretch is then a fixed linear form in v.

pub mod bundle_turn;
pub mod dofs;
pub mod lines;

pub use dofs::{DofKind, DofMap, Family};
pub use lines::LineMesh;

use crate::element::cable::Projection;
use crate::element::{
    Cable, CableElement, Element, LongitudinalInertia, Pendulum, SpanStretch, StringPendulum,
    ATTACHMENTS,
};
use crate::element::{TorsionElement, TwistSpring};
use crate::model::{MassKind, Section, SupportKind, TwistHold};
use crate::statics::StaticState;
use std::ops::Range;
use std::sync::Arc;

type Vec3 = [f64; 3];

/// How a node is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeKind {
    /// A dead-end attachment: no DOF.
    DeadEnd,
    /// A suspension clamp at the end of the string of `support`.
    Clamp { support: usize },
    /// A node inside a span.
    Interior,
}

impl NodeKind {
    /// The node's DOFs, in numbering order.
    pub fn dofs(self) -> &'static [DofKind] {
        match self {
            NodeKind::DeadEnd => &[],
            NodeKind::Clamp { .. } => &[DofKind::Longitudinal, DofKind::OutOfPlane],
            NodeKind::Interior => &[DofKind::InPlane, DofKind::OutOfPlane],
        }
    }

    /// The node's DOFs with the twist after its translations (issue 21), in
    /// numbering order; a dead-end has none.
    pub fn dofs_with_twist(self) -> &'static [DofKind] {
        match self {
            NodeKind::DeadEnd => &[],
            NodeKind::Clamp { .. } => &[DofKind::Longitudinal, DofKind::OutOfPlane, DofKind::Twist],
            NodeKind::Interior => &[DofKind::InPlane, DofKind::OutOfPlane, DofKind::Twist],
        }
    }
}

/// A node at its static position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// m, static position along the line.
    pub x: f64,
    /// m, static position across the line.
    pub y: f64,
    /// m, static height.
    pub z: f64,
    /// The span the node belongs to (a support node: the span to its right,
    /// the last support: the last span).
    pub span: usize,
    pub kind: NodeKind,
}

/// The chord-wise component of a clamp DOF's direction `d`, zero where it is
/// round-off: a level span's transverse swing is perpendicular to its chord,
/// and a 1e-17 left there would couple the in-plane and out-of-plane
/// families through the span's stretching and longitudinal inertia (in a
/// degenerate eigenspace the solver then mixes the families).
fn chordwise(d: Vec3, chord: Vec3) -> f64 {
    let c = dot(d, chord);
    if c.abs() < ROUND_OFF {
        0.0
    } else {
        c
    }
}

/// Direction cosines below this are round-off of perpendicular unit vectors.
const ROUND_OFF: f64 = 1e-12;

/// Per-span data of the condensed stretching.
#[derive(Debug, Clone, PartialEq)]
pub struct SpanMesh {
    /// Global nodes of the span, both ends included.
    pub nodes: Range<usize>,
    /// Elements of the span.
    pub elements: Range<usize>,
    /// Unit chord vector e_c (x, y, z), left clamp to right clamp.
    pub chord: Vec3,
    /// Unit chord normal e_n in the span's plane, pointing up.
    pub in_plane: Vec3,
    /// Unit normal e_y of the span's plane.
    pub out_of_plane: Vec3,
    /// m, chord length.
    pub chord_length: f64,
    /// m, Irvine's effective length in chord coordinates,
    /// L_e = Σ_e l_e³ / Δx*_e² (= ∫ (ds/dx*)³ dx* for the element chain).
    pub effective_length: f64,
    /// N, axial stiffness.
    pub ea: f64,
    /// N, static tension component along the span plane's horizontal.
    pub horizontal: f64,
    /// kg, the span's conductor and ice, m·L0.
    pub mass: f64,
    /// Per end, its DOFs `[u, w]` with their directions' chord-wise
    /// components (`None` at a dead-end).
    pub ends: [[(Option<usize>, f64); 2]; 2],
}

/// The mesh of a whole section about its static state: its nodes, DOFs
/// and elements; or of a line of several wires ([`Mesh::of_line`]), each
/// meshed as a section and numbered after the one before.
#[derive(Debug, Clone)]
pub struct Mesh {
    /// Where each line's nodes, spans and DOFs are (one for a section).
    pub lines: Vec<LineMesh>,
    pub nodes: Vec<Node>,
    /// The cable elements, span by span.
    pub cables: Vec<CableElement>,
    pub spans: Vec<SpanMesh>,
    /// The suspension strings, support by support.
    pub pendulums: Vec<StringPendulum>,
    /// Per span, its longitudinal inertia.
    pub longitudinal: Vec<LongitudinalInertia>,
    /// Per span, its condensed stretch (a column of U).
    pub stretches: Vec<SpanStretch>,
    /// The attachments built by [`ATTACHMENTS`] (point masses, dampers).
    pub attachments: Vec<Arc<dyn Element>>,
    /// The twist of every cable element, span by span (empty without
    /// torsion).
    pub torsion: Vec<TorsionElement>,
    /// The twist springs of the clamps with `twist = k`.
    pub twist_springs: Vec<TwistSpring>,
    pub dofs: DofMap,
    /// The mass matrix of the elements and of the spans' longitudinal
    /// inertia.
    pub mass: MassKind,
}

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn unit(a: Vec3) -> Vec3 {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A span's frame: e_c, e_n, e_y and the chord length (m).
struct Frame {
    chord: Vec3,
    in_plane: Vec3,
    out_of_plane: Vec3,
    length: f64,
}

impl Mesh {
    /// Meshes `section` about its static `state`, `section.elements_per_span`
    /// elements per span.
    ///
    /// # Panics
    /// If `state` does not belong to `section` (span or support counts differ).
    pub fn new(section: &Section, state: &StaticState) -> Self {
        let spans = section.span_count();
        assert!(state.spans.len() == spans && state.supports.len() == spans + 1);
        let ne = section.elements_per_span;
        let node_count = spans * ne + 1;
        let kinds: Vec<NodeKind> = (0..node_count)
            .map(|k| {
                if k % ne != 0 {
                    return NodeKind::Interior;
                }
                let support = k / ne;
                match section.supports[support].kind {
                    SupportKind::DeadEnd => NodeKind::DeadEnd,
                    SupportKind::Suspension { .. } => NodeKind::Clamp { support },
                }
            })
            .collect();
        let twist = |kind: NodeKind| match (&section.torsion, kind) {
            (None, _) => false,
            (Some(t), NodeKind::Clamp { support }) => t.holds[support] != TwistHold::Held,
            (Some(_), _) => true,
        };
        let dofs = DofMap::new(kinds.iter().map(|&kind| {
            if twist(kind) {
                kind.dofs_with_twist()
            } else {
                kind.dofs()
            }
        }));
        let line = LineMesh {
            nodes: 0..node_count,
            spans: 0..spans,
            dofs: 0..dofs.len(),
        };
        let mut mesh = Self {
            lines: vec![line],
            nodes: Vec::with_capacity(node_count),
            cables: Vec::with_capacity(spans * ne),
            spans: Vec::with_capacity(spans),
            pendulums: Vec::new(),
            longitudinal: Vec::with_capacity(spans),
            stretches: Vec::with_capacity(spans),
            attachments: Vec::new(),
            torsion: Vec::new(),
            twist_springs: Vec::new(),
            dofs,
            mass: section.mass,
        };
        mesh.build(section, state, &kinds);
        mesh
    }

    /// Recomputes the geometry and the element data for a new static state of
    /// the same section, keeping the DOF numbering (and so the assembler's
    /// sparsity pattern).
    ///
    /// # Panics
    /// If `state` does not match the section the mesh was built for, or the
    /// mesh is of several lines.
    pub fn update(&mut self, section: &Section, state: &StaticState) {
        assert_eq!(self.lines.len(), 1, "a mesh of several lines is built anew");
        let kinds: Vec<NodeKind> = self.nodes.iter().map(|n| n.kind).collect();
        assert!(kinds.len() == section.span_count() * section.elements_per_span + 1);
        self.nodes.clear();
        self.cables.clear();
        self.spans.clear();
        self.pendulums.clear();
        self.longitudinal.clear();
        self.stretches.clear();
        self.attachments.clear();
        self.torsion.clear();
        self.twist_springs.clear();
        self.build(section, state, &kinds);
    }

    /// The global node of support `i` (its clamp, or its dead-end).
    pub fn support_node(&self, i: usize) -> usize {
        match self.spans.get(i) {
            Some(span) => span.nodes.start,
            None => self.spans[i - 1].nodes.end - 1,
        }
    }

    /// Every element, in assembly order: cables, strings, the spans'
    /// longitudinal inertia and stretch, the attachments, then the twist's.
    pub fn elements(&self) -> impl Iterator<Item = &dyn Element> {
        let cables = self.cables.iter().map(|e| e as &dyn Element);
        let pendulums = self.pendulums.iter().map(|e| e as &dyn Element);
        let longitudinal = self.longitudinal.iter().map(|e| e as &dyn Element);
        let stretches = self.stretches.iter().map(|e| e as &dyn Element);
        let attachments = self.attachments.iter().map(|e| e.as_ref());
        let torsion = self.torsion.iter().map(|e| e as &dyn Element);
        let springs = self.twist_springs.iter().map(|e| e as &dyn Element);
        cables
            .chain(pendulums)
            .chain(longitudinal)
            .chain(stretches)
            .chain(attachments)
            .chain(torsion)
            .chain(springs)
    }

    fn build(&mut self, section: &Section, state: &StaticState, kinds: &[NodeKind]) {
        let ne = section.elements_per_span;
        let profiles: Vec<_> = state.spans.iter().map(|s| s.profile(ne)).collect();
        let frames: Vec<Frame> = state
            .spans
            .iter()
            .map(|s| {
                let d = sub(s.right, s.left);
                let chord = unit(d);
                let up = s.plane.up;
                let along = dot(up, chord);
                Frame {
                    chord,
                    in_plane: unit([
                        up[0] - along * chord[0],
                        up[1] - along * chord[1],
                        up[2] - along * chord[2],
                    ]),
                    out_of_plane: s.plane.normal(),
                    length: dot(d, d).sqrt(),
                }
            })
            .collect();

        // Nodes and their DOFs' directions.
        for (k, &kind) in kinds.iter().enumerate() {
            let span = (k / ne).min(profiles.len() - 1);
            let p = profiles[span][k - span * ne];
            let directions = match kind {
                NodeKind::Clamp { support } => {
                    let s = &section.supports[support];
                    let string = unit(sub(state.supports[support].clamp, s.hinge()));
                    let ex = string[0];
                    let u = unit([1.0 - ex * string[0], -ex * string[1], -ex * string[2]]);
                    [u, cross(u, string)]
                }
                _ => [frames[span].in_plane, frames[span].out_of_plane],
            };
            for (i, d) in self.dofs.of_node(k).zip(directions) {
                self.dofs.set_direction(i, d);
            }
            self.nodes.push(Node {
                x: p.x,
                y: p.y,
                z: p.z,
                span,
                kind,
            });
        }

        for (j, (s, f)) in state.spans.iter().zip(&frames).enumerate() {
            self.add_span(section, j, s, f);
        }

        // Pendulums: the conductors' pull on the clamp plus half the string's
        // weight and half the wind's drag on it, resolved along the string.
        for (i, support) in section.supports.iter().enumerate() {
            let SupportKind::Suspension { length, mass, .. } = support.kind else {
                continue;
            };
            let node = self.support_node(i);
            let (left, right) = (&state.spans[i - 1], &state.spans[i]);
            let pull_left_span = left
                .plane
                .to_global(-left.catenary.horizontal, -left.catenary.vertical_right());
            let pull_right_span = right
                .plane
                .to_global(right.catenary.horizontal, -right.catenary.vertical_left);
            let string = unit(sub(state.supports[i].clamp, support.hinge()));
            let pull = [0, 1, 2].map(|c| pull_left_span[c] + pull_right_span[c]);
            let axial = dot(pull, string) + 0.5 * dot(section.string_drag(i), string)
                - 0.5 * mass * section.gravity * string[2];
            self.pendulums.push(StringPendulum {
                support: i,
                node,
                dofs: [DofKind::Longitudinal, DofKind::OutOfPlane].map(|k| self.dofs.dof(node, k)),
                pendulum: Pendulum::new(length, mass, axial),
            });
        }

        self.add_twist(section, state);

        let attachments: Vec<_> = ATTACHMENTS
            .iter()
            .flat_map(|build| build(section, self))
            .collect();
        self.attachments = attachments;
    }

    /// The cable elements of span `j`, its longitudinal inertia and its
    /// condensed stretch.
    fn add_span(&mut self, section: &Section, j: usize, s: &crate::statics::SpanState, f: &Frame) {
        let ne = section.elements_per_span;
        let nodes = j * ne..(j + 1) * ne + 1;
        let first = self.cables.len();
        let element_mass = s.mass_per_length * s.catenary.unstretched_length / ne as f64;
        let mut effective_length = 0.0;
        // An interior node's DOF directions are this frame's own axes: the
        // identity exactly, where the dot products would leave round-off
        // (1e-17) coupling the in-plane and out-of-plane chains, and fill
        // in their factors.
        let projection = |node: usize| -> Projection {
            match self.nodes[node].kind {
                NodeKind::Interior => [[1.0, 0.0], [0.0, 1.0]],
                _ => self
                    .translations(node)
                    .map(|d| [dot(d, f.in_plane), dot(d, f.out_of_plane)]),
            }
        };
        let reach = |node: usize| match self.nodes[node].kind {
            NodeKind::Interior => [[true, false], [false, true]],
            _ => [[true; 2]; 2],
        };
        let mut cables = Vec::with_capacity(ne);
        for e in 0..ne {
            let ends = [nodes.start + e, nodes.start + e + 1];
            let (a, b) = (&self.nodes[ends[0]], &self.nodes[ends[1]]);
            let d = [b.x - a.x, b.y - a.y, b.z - a.z];
            let (dxc, dzc) = (dot(d, f.chord), dot(d, f.in_plane));
            let l_e = dot(d, d).sqrt();
            effective_length += l_e * l_e * l_e / (dxc * dxc);
            let [pa, wa] = self.transverse_dofs(ends[0]);
            let [pb, wb] = self.transverse_dofs(ends[1]);
            cables.push(CableElement {
                span: j,
                nodes: ends,
                dofs: [pa, wa, pb, wb],
                cable: Cable {
                    // T/l = H/Δx, Δx along the plane's horizontal.
                    stiffness: s.catenary.horizontal / dot(d, s.plane.along),
                    mass: element_mass,
                    projection: [projection(ends[0]), projection(ends[1])],
                    slope: dzc / dxc,
                    lumped: section.mass == MassKind::Lumped,
                },
                axes: [f.in_plane, f.out_of_plane],
                reach: [reach(ends[0]), reach(ends[1])],
            });
        }
        self.cables.extend(cables);
        let end = |node: usize| {
            let d = [DofKind::Longitudinal, DofKind::OutOfPlane].map(|k| self.dofs.dof(node, k));
            // A dead-end has no DOF: `dof` gives None there.
            [0, 1].map(|i| {
                (
                    d[i],
                    d[i].map_or(0.0, |d| chordwise(self.dofs.direction(d), f.chord)),
                )
            })
        };
        let ends = [end(nodes.start), end(nodes.end - 1)];
        let span = SpanMesh {
            nodes: nodes.clone(),
            elements: first..self.cables.len(),
            chord: f.chord,
            in_plane: f.in_plane,
            out_of_plane: f.out_of_plane,
            chord_length: f.length,
            effective_length,
            ea: s.catenary.ea,
            horizontal: s.catenary.horizontal,
            mass: element_mass * ne as f64,
            ends,
        };
        let [[a0, a1], [b0, b1]] = ends;
        self.longitudinal.push(LongitudinalInertia {
            nodes: [nodes.start, nodes.end - 1],
            dofs: [a0.0, a1.0, b0.0, b1.0],
            chordwise: [a0.1, a1.1, b0.1, b1.1],
            mass: span.mass,
            kind: section.mass,
            chord: f.chord,
        });
        self.stretches.push(self.stretch(j, &span));
        self.spans.push(span);
    }

    /// The twist elements of every span and the clamps' twist springs
    /// (nothing without torsion), about the static twist of `state`.
    fn add_twist(&mut self, section: &Section, state: &StaticState) {
        let Some(t) = &section.torsion else {
            return;
        };
        let ne = section.elements_per_span;
        let ice = section.ice.as_ref();
        for (j, s) in state.spans.iter().enumerate() {
            let length = s.catenary.unstretched_length / ne as f64;
            let first_moment = t.first_moment(ice, j);
            for e in 0..ne {
                let nodes = [j * ne + e, j * ne + e + 1];
                let psi =
                    t.eccentricity_angle + 0.5 * (state.twist[nodes[0]] + state.twist[nodes[1]]);
                let offset_direction = [0.0, -psi.sin(), psi.cos()];
                let [pa, wa] = self.transverse_dofs(nodes[0]);
                let [pb, wb] = self.transverse_dofs(nodes[1]);
                let twist = |k: usize| self.dofs.dof(k, DofKind::Twist);
                // A bundle's subconductors add their tension at the bundle
                // radius, T r², with T the element's static tension.
                let gj = t.stiffness
                    + section.bundle.as_ref().map_or(0.0, |b| {
                        let (a, c) = (&self.nodes[nodes[0]], &self.nodes[nodes[1]]);
                        let d = [c.x - a.x, c.y - a.y, c.z - a.z];
                        let tension =
                            s.catenary.horizontal * dot(d, d).sqrt() / dot(d, s.plane.along);
                        b.tension_stiffness(tension)
                    });
                self.torsion.push(TorsionElement {
                    span: j,
                    nodes,
                    dofs: [pa, wa, twist(nodes[0]), pb, wb, twist(nodes[1])],
                    lever: nodes.map(|k| self.translations(k).map(|d| dot(d, offset_direction))),
                    offset_direction,
                    twist: crate::element::torsion::Twist {
                        stiffness: gj / length,
                        length,
                        inertia: t.inertia(ice, j),
                        first_moment,
                        gravity_stiffness: -first_moment * section.gravity * psi.sin(),
                        lumped: section.mass == MassKind::Lumped,
                    },
                });
            }
        }
        for (support, hold) in t.holds.iter().enumerate() {
            if let TwistHold::Spring(stiffness) = *hold {
                let node = self.support_node(support);
                self.twist_springs.push(TwistSpring {
                    support,
                    node,
                    dofs: [self.dofs.dof(node, DofKind::Twist)],
                    stiffness,
                });
            }
        }
    }

    /// The condensed stretch of span `j` from its cables and ends.
    fn stretch(&self, j: usize, span: &SpanMesh) -> SpanStretch {
        let cables = &self.cables[span.elements.clone()];
        let all = cables
            .iter()
            .flat_map(|e| e.dofs)
            .chain(span.ends.iter().flatten().map(|(d, _)| *d))
            .flatten();
        let (lo, hi) = all.fold((usize::MAX, 0), |(lo, hi), d| (lo.min(d), hi.max(d + 1)));
        let range = if lo < hi { lo..hi } else { 0..0 };
        let mut column = vec![0.0; range.len()];
        for e in cables {
            for (d, c) in e.dofs.iter().zip(e.cable.coupling()) {
                if let Some(d) = d {
                    column[d - range.start] += c;
                }
            }
        }
        // u*_b − u*_a: the chord-wise motion of the span's ends.
        for (end, sign) in span.ends.iter().zip([-1.0, 1.0]) {
            for (dof, chordwise) in end {
                if let Some(d) = dof {
                    column[d - range.start] += sign * chordwise;
                }
            }
        }
        let scale = (span.ea / span.effective_length).sqrt();
        column.iter_mut().for_each(|x| *x *= scale);
        SpanStretch {
            span: j,
            nodes: span.nodes.clone().collect(),
            dofs: range.map(Some).collect(),
            column,
        }
    }

    /// The node's two translation DOFs `[in-plane or longitudinal,
    /// out-of-plane]` (`None` at a dead-end).
    fn transverse_dofs(&self, node: usize) -> [Option<usize>; 2] {
        let dof = |kind| self.dofs.dof(node, kind);
        [
            dof(DofKind::InPlane).or_else(|| dof(DofKind::Longitudinal)),
            dof(DofKind::OutOfPlane),
        ]
    }

    /// The directions of the node's two translation DOFs (zero at a
    /// dead-end).
    fn translations(&self, node: usize) -> [Vec3; 2] {
        self.transverse_dofs(node)
            .map(|d| d.map_or([0.0; 3], |d| self.dofs.direction(d)))
    }

    /// The unit vectors (global x, y, z) of the node's in-plane (or
    /// longitudinal) and out-of-plane motion: its DOFs' directions, its
    /// span's e_n and e_y at a dead-end.
    pub fn translation_axes(&self, node: usize) -> [Vec3; 2] {
        let span = &self.spans[self.nodes[node].span];
        let [p, w] = self.transverse_dofs(node);
        [(p, span.in_plane), (w, span.out_of_plane)]
            .map(|(d, axis)| d.map_or(axis, |d| self.dofs.direction(d)))
    }

    /// Number of DOFs.
    pub fn dof_count(&self) -> usize {
        self.dofs.len()
    }
}
