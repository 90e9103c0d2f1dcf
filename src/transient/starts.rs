//! Several starts of one run: the same case from different initial shapes
//! (the half sine, the lowest in-plane and out-of-plane modes, then the
//! other computed modes by frequency), each scaled to the case's
//! `initial.amplitude`, and whether their orbits agree. A galloping limit
//! cycle is one attractor among several: which one a run lands on can
//! depend on where it starts.
//!
//! The starts are compared on the span envelopes over the last window: the
//! largest vertical peak-to-peak of any span, and the loops of that span.
//! They are [`sensitive`](StartsReport::sensitive) when those amplitudes
//! spread by more than [`SENSITIVE_SPREAD`] of the largest, when the widest
//! spans or their loops differ, or when some starts fail and others do not.

use super::envelope::STILL_PEAK_TO_PEAK;
use super::{Discard, MonitorSummary, Outcome, SpanEnvelope, Transient};
use crate::error::Error;
use crate::mesh::Family;
use crate::model::solver::InitialKind;
use rayon::prelude::*;
use serde::Serialize;

/// Relative spread of the starts' amplitudes ((largest − least) / largest)
/// above which they disagree: 20 %.
pub const SENSITIVE_SPREAD: f64 = 0.2;

/// The most starts a run can take: the half sine and the computed modes
/// (fewer on a model with fewer DOFs).
pub const MAX_STARTS: usize = 1 + super::MODES;

/// The initial shape of one start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// A half sine over every span on the in-plane DOFs.
    HalfSine,
    /// Computed mode `index` (0-based, by frequency).
    Mode(usize),
}

impl Transient {
    /// Every start a run can take, in the order `--starts` takes them: the
    /// half sine, the lowest in-plane mode, the lowest out-of-plane mode,
    /// then the other computed modes by frequency.
    pub fn starts(&self) -> Vec<Start> {
        let modes = &self.modes.modes;
        let lowest = |family: Family| modes.iter().position(|m| m.family == family);
        let first: Vec<usize> = [Family::InPlane, Family::OutOfPlane]
            .into_iter()
            .filter_map(lowest)
            .collect();
        let rest = (0..modes.len()).filter(|i| !first.contains(i));
        std::iter::once(Start::HalfSine)
            .chain(first.iter().copied().chain(rest).map(Start::Mode))
            .collect()
    }

    /// The same run from `start` (the case's `initial.amplitude` kept).
    pub fn from_start(&self, start: Start) -> Self {
        let mut run = self.clone();
        match start {
            Start::HalfSine => run.solver.initial = InitialKind::Perturbation,
            Start::Mode(index) => {
                run.solver.initial = InitialKind::Mode;
                run.solver.initial_mode = index;
            }
        }
        run
    }

    /// Runs every start of `starts`, in parallel on rayon's pool or one after
    /// the other, calling `done` after each. Each start runs on one thread: with faer's kernels
    /// sequential too (`faer::set_global_parallelism(faer::Par::Seq)`) the
    /// outcomes do not depend on the schedule.
    ///
    /// # Errors
    /// The first error that stops a start before it steps (the integrator's
    /// set-up, the same for every start); a start that fails while stepping
    /// returns its outcome with [`Outcome::failure`] set.
    pub fn run_starts(
        &self,
        starts: &[Start],
        parallel: bool,
        done: impl Fn() + Sync,
    ) -> Result<Vec<Outcome>, Error> {
        let one = |&start: &Start| {
            let outcome = self.from_start(start).run(&mut Discard, |_| {});
            done();
            outcome
        };
        if parallel {
            starts.par_iter().map(one).collect()
        } else {
            starts.iter().map(one).collect()
        }
    }

    /// The description of `start`: `half sine`, or the mode with its family
    /// and frequency.
    pub fn describe(&self, start: Start) -> String {
        match start {
            Start::HalfSine => "half sine".into(),
            Start::Mode(i) => {
                let m = &self.modes.modes[i];
                format!(
                    "mode {} ({}, {:.4} Hz)",
                    m.index,
                    m.family.name(),
                    m.frequency
                )
            }
        }
    }
}

/// One start's orbit.
#[derive(Debug, Clone, Serialize)]
pub struct StartSummary {
    /// 1-based, in the order of [`Transient::starts`].
    pub index: usize,
    /// The initial shape (`half sine`, or `mode N (family, f Hz)`).
    pub shape: String,
    /// 1-based mode of the initial shape; `None` for the half sine.
    pub mode: Option<usize>,
    /// Why the start stopped early.
    pub failure: Option<String>,
    /// 1-based span with the largest vertical peak-to-peak of any node over
    /// the last window; `None` if the start stopped before it.
    pub span: Option<usize>,
    /// m, that peak-to-peak.
    pub vertical_peak_to_peak: Option<f64>,
    /// Loops of that span's envelope.
    pub loops: Option<usize>,
    /// The mid-span orbit with the largest vertical peak-to-peak.
    pub orbit: Option<MonitorSummary>,
    /// N, the largest end tension reached in any span.
    pub max_tension: f64,
}

/// What a start's run left for its summary: the same for either geometry.
#[derive(Debug, Clone)]
pub struct StartRun {
    /// Why the start stopped early.
    pub failure: Option<String>,
    /// Per span, the envelope of its nodes' motion.
    pub envelopes: Vec<SpanEnvelope>,
    /// The mid-span monitors (span order), then the `[[monitor]]`s.
    pub monitors: Vec<MonitorSummary>,
    /// N, the largest tension reached in any span.
    pub max_tension: f64,
}

impl StartSummary {
    /// The summary of `outcome`, the run from `start`, the `index`-th (0-based).
    pub fn new(transient: &Transient, index: usize, start: Start, outcome: &Outcome) -> Self {
        let run = StartRun {
            failure: outcome.failure.as_ref().map(|e| e.to_string()),
            envelopes: outcome.envelope.spans(),
            monitors: outcome.summaries(),
            max_tension: outcome.max_tension(),
        };
        Self::of(transient, index, start, run)
    }

    /// The summary of `run`, the run from `start`, the `index`-th (0-based).
    pub fn of(transient: &Transient, index: usize, start: Start, run: StartRun) -> Self {
        let spans = transient.model.mesh.spans.len();
        let widest = (run.envelopes.iter())
            .filter_map(|e| e.last.map(|w| (e.span, w)))
            .max_by(|a, b| (a.1.vertical_peak_to_peak).total_cmp(&b.1.vertical_peak_to_peak));
        let amplitude = |m: &MonitorSummary| m.metrics.map_or(-1.0, |o| o.vertical_peak_to_peak);
        let orbit = (run.monitors.into_iter().take(spans))
            .filter(|m| m.metrics.is_some())
            .max_by(|a, b| amplitude(a).total_cmp(&amplitude(b)));
        Self {
            index: index + 1,
            shape: transient.describe(start),
            mode: match start {
                Start::HalfSine => None,
                Start::Mode(i) => Some(i + 1),
            },
            failure: run.failure,
            span: widest.map(|w| w.0),
            vertical_peak_to_peak: widest.map(|w| w.1.vertical_peak_to_peak),
            loops: widest.map(|w| w.1.loops),
            orbit,
            max_tension: run.max_tension,
        }
    }
}

/// The starts of a run compared.
#[derive(Debug, Clone, Serialize)]
pub struct StartsReport {
    pub starts: Vec<StartSummary>,
    /// 1-based start with the largest vertical peak-to-peak of the ones that
    /// ran to the end (the first start if none did).
    pub worst_start: usize,
    /// The starts disagree (module docs).
    pub sensitive: bool,
    /// Why they disagree; `None` when they agree.
    pub sensitivity: Option<String>,
}

impl StartsReport {
    /// The comparison of `starts` (at least one).
    ///
    /// # Panics
    /// If `starts` is empty.
    pub fn new(starts: Vec<StartSummary>) -> Self {
        assert!(!starts.is_empty(), "StartsReport::new: no starts");
        let finished: Vec<&StartSummary> = starts.iter().filter(|s| s.failure.is_none()).collect();
        let amplitude = |s: &StartSummary| s.vertical_peak_to_peak.unwrap_or(0.0);
        let worst_start = (finished.iter())
            .max_by(|a, b| amplitude(a).total_cmp(&amplitude(b)))
            .map_or(1, |s| s.index);
        let sensitivity = disagreement(&starts, &finished);
        Self {
            starts,
            worst_start,
            sensitive: sensitivity.is_some(),
            sensitivity,
        }
    }

    /// The worst start's summary.
    pub fn worst(&self) -> &StartSummary {
        &self.starts[self.worst_start - 1]
    }
}

/// Why the starts disagree, if they do: some failed and others not, their
/// amplitudes spread by more than [`SENSITIVE_SPREAD`], or their widest spans
/// or its loops differ (spans below [`STILL_PEAK_TO_PEAK`] in every start
/// count as agreeing: nothing gallops).
fn disagreement(all: &[StartSummary], finished: &[&StartSummary]) -> Option<String> {
    if !finished.is_empty() && finished.len() < all.len() {
        let failed: Vec<String> = (all.iter())
            .filter(|s| s.failure.is_some())
            .map(|s| s.index.to_string())
            .collect();
        return Some(format!(
            "start {} stopped early, the others ran to the end",
            failed.join(", ")
        ));
    }
    let amplitudes: Vec<f64> = (finished.iter())
        .map(|s| s.vertical_peak_to_peak.unwrap_or(0.0))
        .collect();
    let largest = amplitudes.iter().copied().fold(0.0, f64::max);
    if largest < STILL_PEAK_TO_PEAK {
        return None;
    }
    let least = amplitudes.iter().copied().fold(f64::INFINITY, f64::min);
    let spread = (largest - least) / largest;
    if spread > SENSITIVE_SPREAD {
        return Some(format!(
            "the vertical peak-to-peaks range over {least:.3} .. {largest:.3} m, {:.0} % apart \
             (more than {:.0} %)",
            100.0 * spread,
            100.0 * SENSITIVE_SPREAD
        ));
    }
    let shapes: Vec<(Option<usize>, Option<usize>)> =
        finished.iter().map(|s| (s.span, s.loops)).collect();
    if shapes.iter().any(|s| *s != shapes[0]) {
        let listed: Vec<String> = (finished.iter())
            .map(|s| match (s.span, s.loops) {
                (Some(j), Some(l)) => format!("start {}: span {j}, {l} loops", s.index),
                _ => format!("start {}: -", s.index),
            })
            .collect();
        return Some(format!(
            "the starts gallop in different shapes ({})",
            listed.join("; ")
        ));
    }
    None
}
