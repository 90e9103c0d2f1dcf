//! The envelope of every span's motion: for each node strictly inside a
//! span, the extremes of its horizontal (global y, downwind positive) and
//! vertical (global z, up positive) displacement from the static state, in
//! m, over the whole run (the excursions that clearances are checked
//! against) and over its last window (the peak-to-peak of the motion the
//! run ended in). A mid-span monitor sees one node, and a span galloping in
//! an even number of loops hardly moves there; the envelope sees every node
//! (`docs/output.md` has the measured case). With torsion, the same for
//! the twist ϑ (rad): its largest magnitude over the run and its largest
//! peak-to-peak over the last window, of any node strictly inside the span.

use super::monitor::node_dofs;
use crate::mesh::{DofKind, Mesh};
use crate::orbit::Extremes;
use serde::Serialize;
use std::ops::Range;

/// m, the vertical peak-to-peak below which a span counts as still (no
/// loops, no position of its largest motion): a millimetre, far below any
/// galloping and above the residue of a decayed start (8 µm in eleven loops
/// of a high mode on the shipped case at θ = 30°, where nothing gallops)
/// and the round-off of a motion that is exactly nil (1e-17 m).
pub(crate) const STILL_PEAK_TO_PEAK: f64 = 1e-3;

/// Per span, its envelope as `gallop run` reports it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpanEnvelope {
    /// 1-based span.
    pub span: usize,
    /// Over the last window; `None` if the run stopped before it.
    #[serde(flatten)]
    pub last: Option<WindowEnvelope>,
    /// m, the largest upward displacement of any node inside the span over
    /// the whole run (≥ 0).
    pub max_up: f64,
    /// m, the largest downward displacement (≥ 0).
    pub max_down: f64,
    /// m, the largest downwind displacement (≥ 0).
    pub max_downwind: f64,
    /// m, the largest upwind displacement (≥ 0).
    pub max_upwind: f64,
    /// With torsion, the largest twist; absent without.
    #[serde(flatten)]
    pub twist: Option<TwistEnvelope>,
}

/// A span's twist envelope (a case with torsion).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TwistEnvelope {
    /// rad, the largest |ϑ| of any node inside the span over the whole run
    /// (≥ 0).
    pub max_twist: f64,
    /// m, that node's static distance along the line (x) from the span's
    /// left support.
    pub max_twist_at: f64,
    /// rad, the largest twist peak-to-peak of any node inside the span over
    /// the last window; `None` if the run stopped before it.
    pub twist_peak_to_peak: Option<f64>,
}

/// A span's envelope over the last window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WindowEnvelope {
    /// m, the largest vertical peak-to-peak of any node inside the span.
    pub vertical_peak_to_peak: f64,
    /// m, that node's static distance along the line (x) from the span's
    /// left support; `None` below [`STILL_PEAK_TO_PEAK`].
    pub vertical_at: Option<f64>,
    /// m, the largest horizontal peak-to-peak.
    pub horizontal_peak_to_peak: f64,
    /// m, where (as `vertical_at`).
    pub horizontal_at: Option<f64>,
    /// Loops of the vertical motion: the runs of nodes whose vertical
    /// peak-to-peak exceeds half the span's largest (0 if that largest is
    /// below [`STILL_PEAK_TO_PEAK`]).
    pub loops: usize,
}

/// The extremes of every node, recorded sample by sample (no history is
/// kept: memory is four numbers per node and window, whatever the
/// duration).
#[derive(Debug, Clone)]
pub struct Envelope {
    /// Per node, its DOFs with their (y, z) direction components.
    dofs: Vec<Vec<(usize, [f64; 2])>>,
    /// m, static x of each node.
    x: Vec<f64>,
    /// Per span, its nodes strictly between its supports' nodes (a clamp
    /// swings with both its spans; its motion is the support's).
    spans: Vec<Range<usize>>,
    /// m, x of each span's left support.
    left_support: Vec<f64>,
    /// s, where the last window starts.
    window_start: f64,
    /// Samples recorded in the last window.
    window_samples: usize,
    whole: Vec<Extremes>,
    last: Vec<Extremes>,
    /// The twist DOF of every node that has one (node, DOF), in node
    /// order; empty without torsion.
    twist_dofs: Vec<(usize, usize)>,
    /// rad, per entry of `twist_dofs`: the largest |ϑ| over the run.
    twist_whole: Vec<f64>,
    /// rad, per entry of `twist_dofs`: [min, max] over the last window.
    twist_last: Vec<[f64; 2]>,
}

impl Envelope {
    /// The envelope of every node of `mesh` whose spans start at supports
    /// `left_support` (m, x of each), its last window from time
    /// `window_start` (s) on.
    ///
    /// # Panics
    /// If `left_support` does not have one x per span.
    pub fn new(mesh: &Mesh, left_support: Vec<f64>, window_start: f64) -> Self {
        assert_eq!(left_support.len(), mesh.spans.len());
        let nodes = mesh.nodes.len();
        let twist_dofs: Vec<(usize, usize)> = mesh.dofs.of_kind(DofKind::Twist).collect();
        Self {
            dofs: (0..nodes)
                .map(|k| {
                    let dofs = node_dofs(mesh, k).into_iter();
                    dofs.map(|(d, dir)| (d, [dir[1], dir[2]])).collect()
                })
                .collect(),
            x: mesh.nodes.iter().map(|n| n.x).collect(),
            spans: (mesh.spans.iter())
                .map(|s| s.nodes.start + 1..s.nodes.end - 1)
                .collect(),
            left_support,
            window_start,
            window_samples: 0,
            whole: vec![Extremes::EMPTY; nodes],
            last: vec![Extremes::EMPTY; nodes],
            twist_whole: vec![0.0; twist_dofs.len()],
            twist_last: vec![[f64::INFINITY, f64::NEG_INFINITY]; twist_dofs.len()],
            twist_dofs,
        }
    }

    /// s, start of the last window.
    pub fn window_start(&self) -> f64 {
        self.window_start
    }

    /// Records the displacement `q` (m, per DOF) at time `t` (s).
    ///
    /// # Panics
    /// If `q` is shorter than the mesh's DOFs.
    pub fn record(&mut self, t: f64, q: &[f64]) {
        let in_window = t >= self.window_start;
        self.window_samples += usize::from(in_window);
        for (k, dofs) in self.dofs.iter().enumerate() {
            let mut d = [0.0; 2];
            for &(i, dir) in dofs {
                d[0] += q[i] * dir[0];
                d[1] += q[i] * dir[1];
            }
            self.whole[k].add(d);
            if in_window {
                self.last[k].add(d);
            }
        }
        // A separate pass, empty without torsion.
        for (j, &(_, i)) in self.twist_dofs.iter().enumerate() {
            let twist = q[i];
            self.twist_whole[j] = self.twist_whole[j].max(twist.abs());
            if in_window {
                let last = &mut self.twist_last[j];
                *last = [last[0].min(twist), last[1].max(twist)];
            }
        }
    }

    /// Records each node's displacement (m, global x, y, z) at time `t`
    /// (s): the nonlinear run's nodes carry their motion directly, not
    /// through DOF directions.
    ///
    /// # Panics
    /// If `displacement` is shorter than the mesh's nodes.
    pub fn record_nodes(&mut self, t: f64, displacement: &[[f64; 3]]) {
        let in_window = t >= self.window_start;
        self.window_samples += usize::from(in_window);
        for (k, d) in displacement[..self.whole.len()].iter().enumerate() {
            self.whole[k].add([d[1], d[2]]);
            if in_window {
                self.last[k].add([d[1], d[2]]);
            }
        }
    }

    /// Per span, its envelope.
    pub fn spans(&self) -> Vec<SpanEnvelope> {
        (0..self.spans.len()).map(|j| self.span(j)).collect()
    }

    /// m, the vertical peak-to-peak over the last window of every node
    /// strictly inside 0-based span `j`, from left to right.
    ///
    /// # Panics
    /// If `j` is not a span.
    pub fn vertical_peak_to_peak(&self, j: usize) -> Vec<f64> {
        let nodes = self.spans[j].clone();
        nodes.map(|k| self.last[k].peak_to_peak(1)).collect()
    }

    fn span(&self, j: usize) -> SpanEnvelope {
        let nodes = &self.whole[self.spans[j].clone()];
        let extreme = |pick: &dyn Fn(&Extremes) -> f64| nodes.iter().map(pick).fold(0.0, f64::max);
        SpanEnvelope {
            span: j + 1,
            last: (self.window_samples > 0).then(|| self.window(j)),
            max_up: extreme(&|e| e.max[1]),
            max_down: extreme(&|e| -e.min[1]),
            max_downwind: extreme(&|e| e.max[0]),
            max_upwind: extreme(&|e| -e.min[0]),
            twist: self.twist_envelope(j),
        }
    }

    /// The twist envelope of 0-based span `j`; `None` without torsion.
    fn twist_envelope(&self, j: usize) -> Option<TwistEnvelope> {
        let inside = (self.twist_dofs.iter().enumerate())
            .filter(|(_, (k, _))| self.spans[j].contains(k))
            .map(|(e, &(k, _))| (e, k));
        let (largest, node) = inside.clone().fold(None, |best, (e, k)| match best {
            Some((m, _)) if m >= self.twist_whole[e] => best,
            _ => Some((self.twist_whole[e], k)),
        })?;
        let last = inside.map(|(e, _)| (self.twist_last[e][1] - self.twist_last[e][0]).max(0.0));
        Some(TwistEnvelope {
            max_twist: largest,
            max_twist_at: self.x[node] - self.left_support[j],
            twist_peak_to_peak: (self.window_samples > 0).then(|| last.fold(0.0, f64::max)),
        })
    }

    fn window(&self, j: usize) -> WindowEnvelope {
        let nodes = self.spans[j].clone();
        let vertical = self.vertical_peak_to_peak(j);
        let horizontal: Vec<f64> = (nodes.clone())
            .map(|k| self.last[k].peak_to_peak(0))
            .collect();
        // The largest of `p2p` and the distance of its node from the left
        // support (none for a still span).
        let widest = |p2p: &[f64]| {
            let (i, largest) =
                (p2p.iter().copied().enumerate())
                    .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
            let at = (largest > STILL_PEAK_TO_PEAK)
                .then(|| self.x[nodes.start + i] - self.left_support[j]);
            (largest, at)
        };
        let ((vertical_peak_to_peak, vertical_at), (horizontal_peak_to_peak, horizontal_at)) =
            (widest(&vertical), widest(&horizontal));
        let above_half: Vec<bool> = (vertical.iter())
            .map(|&p| vertical_at.is_some() && p > 0.5 * vertical_peak_to_peak)
            .collect();
        let loops = (0..above_half.len())
            .filter(|&i| above_half[i] && (i == 0 || !above_half[i - 1]))
            .count();
        WindowEnvelope {
            vertical_peak_to_peak,
            vertical_at,
            horizontal_peak_to_peak,
            horizontal_at,
            loops,
        }
    }
}
