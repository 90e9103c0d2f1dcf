//! The guards of a run, fed sample by sample by the transient's sampler
//! (allocation-free there) and closed with the span envelopes and the
//! monitors' orbits at the end.

use super::statics::{string_axial_forces, StringState};
use super::{Extreme, SpanValidity, StringValidity, Validity};
use crate::mesh::{DofKind, Mesh};
use crate::model::solver::Solver;
use crate::model::Section;
use crate::statics::StaticState;
use crate::transient::{Envelope, Monitor, METRIC_CYCLES};

type Vec3 = [f64; 3];

/// One element's tension in the linear model: the static T_e plus the
/// span's added chord tension h* carried along the element, h* l_e / Δx*_e
/// (its chord component is h*, uniform along the span).
#[derive(Debug, Clone, Copy)]
struct ElementTension {
    /// N.
    static_tension: f64,
    /// l_e / Δx*_e.
    gain: f64,
    /// m, x of the element's middle from the span's left support.
    at: f64,
}

/// An interior node against its span's chord.
#[derive(Debug, Clone, Copy)]
struct NodeBelowChord {
    /// Its in-plane DOF (along the chord normal e_n, up in the span's plane).
    dof: usize,
    /// m, static distance below the chord along e_n (positive below).
    depth: f64,
    /// m, x from the span's left support.
    at: f64,
}

#[derive(Debug, Clone)]
struct SpanTracker {
    elements: Vec<ElementTension>,
    nodes: Vec<NodeBelowChord>,
    min_tension: Extreme,
    slack_from: Option<f64>,
    slack: usize,
    above_chord: Extreme,
    chord_from: Option<f64>,
}

#[derive(Debug, Clone)]
struct StringTracker {
    state: StringState,
    min_axial: Extreme,
    compression_from: Option<f64>,
}

/// The running extremes of a run's guards.
#[derive(Debug, Clone)]
pub struct RunTracker {
    spans: Vec<SpanTracker>,
    strings: Vec<StringTracker>,
}

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// An extreme not reached yet, at `value`.
fn empty(value: f64) -> Extreme {
    Extreme {
        value,
        time: 0.0,
        at: 0.0,
    }
}

/// Keeps `value` at `(time, at)` in `worst` when `better` says it beats it.
fn keep(worst: &mut Extreme, value: f64, time: f64, at: f64, better: fn(f64, f64) -> bool) {
    if better(value, worst.value) {
        *worst = Extreme { value, time, at };
    }
}

impl RunTracker {
    /// The guards of `mesh`, meshed from `section` about `state`, before
    /// any sample.
    pub fn new(section: &Section, state: &StaticState, mesh: &Mesh) -> Self {
        Self::of_wires(&[(section, state)], mesh)
    }

    /// The guards of `mesh`, the mesh of a line whose wires (in its order)
    /// are meshed from `wires`' sections about their states (issue 23):
    /// every wire's spans and strings in turn, the strings numbered by the
    /// line's supports, wire after wire.
    pub fn of_wires(wires: &[(&Section, &StaticState)], mesh: &Mesh) -> Self {
        let left: Vec<f64> = (wires.iter())
            .flat_map(|(section, state)| section.supports[..state.spans.len()].iter().map(|s| s.x))
            .collect();
        let mut tracker = Self::spans_of(mesh, &left);
        let mut offset = 0;
        for (section, state) in wires {
            let strings = string_axial_forces(section, state).into_iter();
            tracker.strings.extend(strings.map(|mut state| {
                state.support += offset;
                StringTracker {
                    state,
                    min_axial: empty(f64::INFINITY),
                    compression_from: None,
                }
            }));
            offset += section.supports.len();
        }
        tracker
    }

    /// The span guards of `mesh`, whose span j's left support is at x =
    /// `left[j]` (m); no strings.
    fn spans_of(mesh: &Mesh, left: &[f64]) -> Self {
        let spans = (mesh.spans.iter().enumerate())
            .map(|(j, span)| {
                let left = left[j];
                let position = |k: usize| {
                    let n = &mesh.nodes[k];
                    [n.x, n.y, n.z]
                };
                let elements = mesh.cables[span.elements.clone()]
                    .iter()
                    .map(|e| {
                        let (a, b) = (position(e.nodes[0]), position(e.nodes[1]));
                        let d = sub(b, a);
                        let length = dot(d, d).sqrt();
                        ElementTension {
                            // The cable's T/l times l.
                            static_tension: e.cable.stiffness * length,
                            gain: length / dot(d, span.chord),
                            at: 0.5 * (a[0] + b[0]) - left,
                        }
                    })
                    .collect();
                let clamp = position(span.nodes.start);
                let nodes = (span.nodes.start + 1..span.nodes.end - 1)
                    .filter_map(|k| {
                        let dof = mesh.dofs.dof(k, DofKind::InPlane)?;
                        Some(NodeBelowChord {
                            dof,
                            depth: -dot(sub(position(k), clamp), span.in_plane),
                            at: mesh.nodes[k].x - left,
                        })
                    })
                    .collect();
                SpanTracker {
                    elements,
                    nodes,
                    min_tension: empty(f64::INFINITY),
                    slack_from: None,
                    slack: 0,
                    above_chord: empty(f64::NEG_INFINITY),
                    chord_from: None,
                }
            })
            .collect();
        Self {
            spans,
            strings: Vec::new(),
        }
    }

    /// Takes the sample at `t` (s) into account: DOF displacements `q` (m),
    /// the spans' added chord tensions `h` (N) and the support reactions
    /// (N, global, one per support). Allocates nothing.
    pub fn record(&mut self, t: f64, q: &[f64], h: &[f64], reactions: &[Vec3]) {
        for (s, &h) in self.spans.iter_mut().zip(h) {
            for e in &s.elements {
                let tension = e.static_tension + e.gain * h;
                keep(&mut s.min_tension, tension, t, e.at, |a, b| a < b);
                s.slack += usize::from(tension <= 0.0);
            }
            if s.min_tension.value <= 0.0 && s.slack_from.is_none() {
                s.slack_from = Some(t);
            }
            for n in &s.nodes {
                keep(&mut s.above_chord, q[n.dof] - n.depth, t, n.at, |a, b| {
                    a > b
                });
            }
            if s.above_chord.value > 0.0 && s.chord_from.is_none() {
                s.chord_from = Some(t);
            }
        }
        for s in &mut self.strings {
            let axial = s.state.axial(reactions[s.state.support]);
            keep(&mut s.min_axial, axial, t, 0.0, |a, b| a < b);
            if axial <= 0.0 && s.compression_from.is_none() {
                s.compression_from = Some(t);
            }
        }
    }

    /// The validity of the run: the recorded extremes, with the amplitude
    /// and loops of each span's envelope over the sag of `state`, and the
    /// frequency of the fastest orbit among `monitors` of each span against
    /// the step `dt` (s) and `solver`'s output interval.
    pub fn finish(
        self,
        wires: &[(&Section, &StaticState)],
        solver: &Solver,
        dt: f64,
        envelope: &Envelope,
        monitors: &[Monitor],
    ) -> Validity {
        let sags: Vec<f64> = (wires.iter())
            .flat_map(|(_, state)| state.spans.iter().map(|s| s.sag()))
            .collect();
        let elements_per_span = wires[0].0.elements_per_span;
        let frequencies: Vec<(usize, f64)> = monitors
            .iter()
            .filter_map(|m| m.metrics(METRIC_CYCLES).map(|o| (m.span, o.frequency)))
            .collect();
        let envelopes = envelope.spans();
        let spans = (self.spans.into_iter().zip(envelopes).enumerate())
            .map(|(j, (s, e))| {
                let sag = sags[j];
                // A still span (no loops) has no orbit to resolve.
                let moving = e.last.filter(|w| w.loops > 0);
                let fastest = (frequencies.iter())
                    .filter(|(span, _)| *span == j)
                    .map(|(_, f)| *f)
                    .fold(None, |a: Option<f64>, f| Some(a.map_or(f, |a| a.max(f))))
                    .filter(|_| moving.is_some());
                let steps = fastest.map(|f| 1.0 / (f * dt));
                SpanValidity {
                    span: j + 1,
                    min_tension: s.min_tension,
                    slack_from: s.slack_from,
                    slack: s.slack,
                    sag,
                    peak_to_peak_over_sag: e.last.map(|w| w.vertical_peak_to_peak / sag),
                    above_chord: s.above_chord,
                    chord_from: s.chord_from,
                    elements_per_loop: moving.map(|w| elements_per_span as f64 / w.loops as f64),
                    steps_per_period: steps,
                    samples_per_period: steps.map(|n| n / solver.output_every as f64),
                }
            })
            .collect();
        let strings = self
            .strings
            .into_iter()
            .map(|s| StringValidity {
                support: s.state.support + 1,
                static_axial: s.state.static_axial,
                min_axial: s.min_axial,
                compression_from: s.compression_from,
            })
            .collect();
        Validity::new(spans, strings)
    }
}
