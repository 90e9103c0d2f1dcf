//! The envelope of every span's motion: for each node strictly inside a
//! span, the extremes of its horizontal (global y, downwind positive) and
//! vertical (global z, up positive) displacement from the static state, in
//! m, over the whole run (the excursions that clearances are checked
//! against) and over its last window (the peak-to-peak of the motion the
//! run ended in). A mid-span monitor sees one node, and a span galloping in
//! an even number of loops hardly moves there; the envelope sees every node
//! (`docs/output.md` has the measured case).

use super::monitor::node_dofs;
use crate::mesh::Mesh;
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
        }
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
