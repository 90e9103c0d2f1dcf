//! Clearances over a line's run (issue 23): at every output sample, the
//! least distance between every pair of phases, from every phase to every
//! shield wire and from every phase to the ground, per span; over the run
//! the least of each, where (x, and the two points) and when (s), against
//! `[clearance]`.
//!
//! Cheap by design: the wires are their mesh's nodes at the sample
//! (static position plus displacement). Between two wires, each node of
//! the first is measured to the second's polyline over the two elements
//! around the node at the same place along the span (point to segment, in
//! 3-D); to the ground, each node's distance to the ground's polyline in
//! the (x, z) plane, as the static check ([`crate::design::clearance`]).
//! The resolution is therefore the mesh's: the polylines stand for the
//! curves (a chord of an element of length l on a curve of radius R is
//! l²/(8R) inside it), and the samples for the motion (a minimum between
//! two samples is missed by at most the relative speed times half the
//! output interval).

use crate::design::clearance::segment_distance;
use crate::design::line::{Check, LineClearance};
use crate::mesh::Mesh;
use crate::model::clearance::Ground;
use crate::model::line::WireKind;
use serde::Serialize;
use std::ops::Range;

type Vec3 = [f64; 3];

/// The ground and its (x, z) segments, set up once.
#[derive(Debug, Clone)]
struct GroundLine {
    ground: Ground,
    segments: Vec<[[f64; 2]; 2]>,
}

/// The least clearance of a pair (or a phase and the ground) in one span
/// over the run.
#[derive(Debug, Clone, Serialize)]
pub struct RunClearance {
    /// The pair, span, least distance, the closest points at that sample
    /// and the check against `[clearance]`.
    #[serde(flatten)]
    pub least: LineClearance,
    /// s, when it occurred.
    pub time: f64,
}

/// What one tracked pair measures, and its least value so far.
#[derive(Debug, Clone)]
struct Pair {
    /// The phase's nodes in the span (global, left to right).
    from: Range<usize>,
    /// The other wire's nodes in the same span; `None`: the ground.
    to: Option<Range<usize>>,
    least: RunClearance,
}

/// Tracks every clearance of a line's run; allocation-free per sample.
#[derive(Debug, Clone)]
pub struct ClearanceTracker {
    /// m, static position of every node.
    rest: Vec<Vec3>,
    /// Per node, its DOFs with their global directions.
    dofs: Vec<Vec<(usize, Vec3)>>,
    /// m, every node's position at the sample.
    at: Vec<Vec3>,
    ground: Option<GroundLine>,
    pairs: Vec<Pair>,
}

fn distance(a: Vec3, b: Vec3) -> f64 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// The point of segment a–b closest to `p`.
fn closest_on_segment(p: Vec3, a: Vec3, b: Vec3) -> Vec3 {
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let length2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let t = if length2 > 0.0 {
        let along = (p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1] + (p[2] - a[2]) * d[2];
        (along / length2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    [a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]]
}

impl ClearanceTracker {
    /// The clearances of `line`'s wires, meshed in `mesh` in its order:
    /// per span, the phase pairs in order (A–B, A–C, B–C), phases to
    /// shield wires, phases to the ground (with a `[ground]`).
    pub fn new(mesh: &Mesh, line: &super::LineRun) -> Self {
        let wires = &line.wires;
        let of = |kind| (0..wires.len()).filter(move |&w| wires[w].kind == kind);
        let phase_pairs = of(WireKind::Phase).flat_map(|a| {
            of(WireKind::Phase)
                .filter(move |&b| b > a)
                .map(move |b| (Check::PhaseToPhase, a, Some(b)))
        });
        let shields = of(WireKind::Phase)
            .flat_map(|a| of(WireKind::Shield).map(move |b| (Check::PhaseToShield, a, Some(b))));
        let ground = (of(WireKind::Phase).map(|a| (Check::PhaseToGround, a, None)))
            .filter(|_| line.ground.is_some());
        let required = |check: Check| match check {
            Check::PhaseToPhase => line.clearance.phase_to_phase,
            Check::PhaseToShield => line.clearance.phase_to_shield,
            Check::PhaseToGround => line.clearance.phase_to_ground,
        };
        let spans = mesh.line(0).spans.len();
        let mut pairs = Vec::new();
        for (check, a, b) in phase_pairs.chain(shields).chain(ground) {
            for j in 0..spans {
                let nodes = |w: usize| mesh.spans[mesh.line_span(w, j)].nodes.clone();
                pairs.push(Pair {
                    from: nodes(a),
                    to: b.map(nodes),
                    least: RunClearance {
                        least: LineClearance {
                            check,
                            from: wires[a].name.clone(),
                            to: b.map_or("ground".into(), |b| wires[b].name.clone()),
                            span: j + 1,
                            distance: f64::INFINITY,
                            from_at: [0.0; 3],
                            to_at: [0.0; 3],
                            required: required(check),
                            pass: None,
                        },
                        time: 0.0,
                    },
                });
            }
        }
        let nodes = mesh.nodes.len();
        // A level ground's one segment reaches a line length past either
        // end, whatever the nodes' motion along the line.
        let x = mesh.nodes.iter().map(|n| n.x);
        let (x0, x1) = x.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        let ground = (line.ground.clone()).map(|ground| GroundLine {
            segments: ground.segments(x0 - (x1 - x0), x1 + (x1 - x0)),
            ground,
        });
        Self {
            rest: mesh.nodes.iter().map(|n| [n.x, n.y, n.z]).collect(),
            dofs: (0..nodes)
                .map(|k| mesh.dofs.with_directions(k).collect())
                .collect(),
            at: vec![[0.0; 3]; nodes],
            ground,
            pairs,
        }
    }

    /// Takes the sample at `t` (s) of DOF displacements `q` (m).
    pub fn record(&mut self, t: f64, q: &[f64]) {
        for ((at, rest), dofs) in self.at.iter_mut().zip(&self.rest).zip(&self.dofs) {
            *at = *rest;
            for &(d, dir) in dofs {
                for c in 0..3 {
                    at[c] += q[d] * dir[c];
                }
            }
        }
        for pair in &mut self.pairs {
            let (d, from_at, to_at) = match &pair.to {
                Some(to) => least_between(&self.at, &pair.from, to),
                None => least_to_ground(&self.at, &pair.from, self.ground.as_ref()),
            };
            let least = &mut pair.least;
            if d < least.least.distance {
                least.least.distance = d;
                least.least.from_at = from_at;
                least.least.to_at = to_at;
                least.time = t;
            }
        }
    }

    /// The least clearances of the run, each checked against its
    /// requirement.
    pub fn finish(self) -> Vec<RunClearance> {
        (self.pairs.into_iter())
            .map(|p| {
                let mut c = p.least;
                c.least.pass = c.least.required.map(|r| c.least.distance >= r);
                c
            })
            .collect()
    }
}

/// m, the least distance between the polylines through `at[from]` and
/// `at[to]` (the same span of two wires), and the two closest points: each
/// node of `from` to the elements of `to` on either side of its node at
/// the same fraction of the span.
fn least_between(at: &[Vec3], from: &Range<usize>, to: &Range<usize>) -> (f64, Vec3, Vec3) {
    let (n_from, n_to) = (from.len() - 1, to.len() - 1);
    let mut best = (f64::INFINITY, [0.0; 3], [0.0; 3]);
    for (i, k) in from.clone().enumerate() {
        let p = at[k];
        let m = (i * n_to + n_from / 2) / n_from;
        for e in m.saturating_sub(1)..(m + 1).min(n_to) {
            let c = closest_on_segment(p, at[to.start + e], at[to.start + e + 1]);
            let d = distance(p, c);
            if d < best.0 {
                best = (d, p, c);
            }
        }
    }
    best
}

/// m, the least signed distance (negative below the ground) from the
/// nodes `at[from]` to `ground` in the (x, z) plane, the node, and the
/// ground's height below it.
fn least_to_ground(
    at: &[Vec3],
    from: &Range<usize>,
    ground: Option<&GroundLine>,
) -> (f64, Vec3, Vec3) {
    let ground = ground.expect("a ground clearance is tracked with a ground");
    let mut best = (f64::INFINITY, [0.0; 3], [0.0; 3]);
    for &p in &at[from.clone()] {
        let below = ground.ground.height_at(p[0]);
        let d = (ground.segments.iter())
            .map(|&s| segment_distance(p[0], p[2], s))
            .fold(f64::INFINITY, f64::min);
        let d = if p[2] >= below { d } else { -d };
        if d < best.0 {
            best = (d, p, [p[0], p[1], below]);
        }
    }
    best
}
