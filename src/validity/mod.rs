//! Validity guards: where a result leaves the range of the linear model it
//! comes from. The model linearises about the static sag (tension
//! increments small against the static tension, displacements small against
//! the sag, strings that stay in tension); a run or a scan that leaves that
//! range still produces numbers, and these guards say which ones cannot be
//! trusted, with when and where.
//!
//! - **slack**: the total tension of an element (static plus the span's
//!   added tension along it) at or below zero;
//! - **uplift**: a suspension string in compression at its clamp;
//! - **amplitude**: a span's vertical peak-to-peak above
//!   [`MAX_PEAK_TO_PEAK_OVER_SAG`] times its sag;
//! - **chord**: a node rising above the chord between its span's clamps;
//! - **mesh** / **step**: an orbit resolved by fewer than
//!   [`MIN_ELEMENTS_PER_LOOP`] elements per loop, [`MIN_STEPS_PER_PERIOD`]
//!   time steps or [`MIN_SAMPLES_PER_PERIOD`] output samples per period.
//!
//! The thresholds and their reasons are in `docs/validity.md`. A run's
//! guards are fed by its sampler ([`RunTracker`]); a stability scan's by
//! the static state at each speed ([`scan_validity`]). Only `src/cli`
//! prints the [`Validity::warnings`].

pub mod plausibility;
mod statics;
mod tracker;

pub use statics::{
    explain_uplift, scan_validity, string_axial_forces, InvalidOnset, ScanValidity, SpeedValidity,
};
pub use tracker::RunTracker;

use serde::Serialize;

/// Largest vertical peak-to-peak over the sag the linear model is trusted
/// with. The stretching it keeps is linear in the displacement; the
/// quadratic stretch it drops is, for one loop of amplitude a on a parabolic
/// sag d, π³ a / (64 d) of the kept one: 24 % at a peak-to-peak 2a equal to
/// the sag.
pub const MAX_PEAK_TO_PEAK_OVER_SAG: f64 = 1.0;

/// Fewest elements per loop of the reported orbit: a half sine sampled at
/// 10 elements has its peak within cos(π/20), 1.2 %, of the true one, and
/// the element's frequency error is below 0.4 % with the consistent mass.
pub const MIN_ELEMENTS_PER_LOOP: f64 = 10.0;

/// Fewest time steps per period of the reported orbit: Newmark's average
/// acceleration lengthens a period by (ω dt)²/12, 0.8 % at 20 steps, and
/// RK4's amplitude and phase errors are far smaller there.
pub const MIN_STEPS_PER_PERIOD: f64 = 20.0;

/// Fewest output samples per period of the reported orbit, from which its
/// metrics are measured: a peak sampled at 10 points per period is within
/// cos(π/10), 4.9 %, of the true one (1.2 % at 20).
pub const MIN_SAMPLES_PER_PERIOD: f64 = 10.0;

/// What the nonlinear geometry would change, and that it does not exist yet.
const NONLINEAR: &str =
    "nonlinear geometry ([solver] geometry = \"nonlinear\", issue 22) is not yet available";

/// A guard that tripped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Guard {
    Slack,
    Uplift,
    Amplitude,
    Chord,
    Mesh,
    Step,
}

impl Guard {
    /// The name used in tables and files (as serialised).
    pub fn name(self) -> &'static str {
        match self {
            Guard::Slack => "slack",
            Guard::Uplift => "uplift",
            Guard::Amplitude => "amplitude",
            Guard::Chord => "chord",
            Guard::Mesh => "mesh",
            Guard::Step => "step",
        }
    }

    /// A sweep row's status for these tripped guards: `ok`, or `invalid:`
    /// and their names joined by `+`.
    pub fn status(guards: &[Guard]) -> String {
        if guards.is_empty() {
            return "ok".into();
        }
        let names: Vec<&str> = guards.iter().map(|g| g.name()).collect();
        format!("invalid:{}", names.join("+"))
    }
}

/// A time and a place: when and where a guard's quantity was at its worst.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Extreme {
    /// In the guard's unit.
    pub value: f64,
    /// s.
    pub time: f64,
    /// m, static distance along the line (x) from the span's left support.
    pub at: f64,
}

/// Per span, the guards' quantities over a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpanValidity {
    /// 1-based span.
    pub span: usize,
    /// N, the least total tension of any element (static plus the added
    /// tension along it), when and where.
    pub min_tension: Extreme,
    /// s, the first sample at which an element's tension was at or below
    /// zero; `None` if never.
    pub slack_from: Option<f64>,
    /// Element-samples at or below zero tension: at every output sample
    /// (every step with `solver.output_every = 1`), the span's elements
    /// whose total tension is ≤ 0. The linear model carries them in
    /// compression; a cable would be slack there.
    pub slack: usize,
    /// m, the static mid-chord sag in the span's plane.
    pub sag: f64,
    /// The largest vertical peak-to-peak of any node over the last window
    /// (the span envelope) over the sag; `None` if the run stopped before it.
    pub peak_to_peak_over_sag: Option<f64>,
    /// m, the largest height of any node above the chord between the
    /// span's clamps (in the span's plane; negative: every node stayed
    /// below it), when and where.
    pub above_chord: Extreme,
    /// s, the first sample at which a node was above the chord.
    pub chord_from: Option<f64>,
    /// The span's elements per loop of its last window's envelope; `None`
    /// for a still span.
    pub elements_per_loop: Option<f64>,
    /// Time steps per period of the fastest orbit monitored in the span;
    /// `None` without an orbit.
    pub steps_per_period: Option<f64>,
    /// Output samples per period of that orbit.
    pub samples_per_period: Option<f64>,
}

/// Per suspension string, its axial force over a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StringValidity {
    /// 1-based support.
    pub support: usize,
    /// N, the axial force at the clamp at the static state (positive:
    /// tension).
    pub static_axial: f64,
    /// N, its least value over the run and when (`at` is 0: the clamp).
    pub min_axial: Extreme,
    /// s, the first sample at which it was at or below zero.
    pub compression_from: Option<f64>,
}

/// The validity of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Validity {
    /// No guard tripped.
    pub valid: bool,
    /// The guards that tripped, each once, in [`Guard`] order.
    pub tripped: Vec<Guard>,
    /// One line per tripped guard and place, as `gallop run` warns.
    pub warnings: Vec<String>,
    pub spans: Vec<SpanValidity>,
    pub strings: Vec<StringValidity>,
}

impl Validity {
    /// Collects the tripped guards and their warnings from the per-span and
    /// per-string quantities.
    fn new(spans: Vec<SpanValidity>, strings: Vec<StringValidity>) -> Self {
        let mut tripped = Vec::new();
        let mut warnings = Vec::new();
        let mut trip = |guard: Guard, line: String| {
            if !tripped.contains(&guard) {
                tripped.push(guard);
            }
            warnings.push(line);
        };
        for s in &spans {
            span_warnings(s, &mut trip);
        }
        for s in &strings {
            if let Some(t) = s.compression_from {
                trip(
                    Guard::Uplift,
                    format!(
                        "support {}: its string is in compression from t = {t:.2} s (least axial \
                         force {:.1} kN at t = {:.2} s): the linear model cannot represent a \
                         string pushed up (uplift); {NONLINEAR}",
                        s.support,
                        s.min_axial.value / 1e3,
                        s.min_axial.time
                    ),
                );
            }
        }
        tripped.sort();
        Self {
            valid: tripped.is_empty(),
            tripped,
            warnings,
            spans,
            strings,
        }
    }
}

/// The warnings of one span's guards, handed to `trip`.
fn span_warnings(s: &SpanValidity, trip: &mut impl FnMut(Guard, String)) {
    let j = s.span;
    if let Some(t) = s.slack_from {
        let m = s.min_tension;
        trip(
            Guard::Slack,
            format!(
                "span {j}: slack from t = {t:.2} s (least tension {:.1} kN at x = {:.1} m, \
                 t = {:.2} s): the linear model cannot represent a slack conductor, it pushes \
                 its supports; {NONLINEAR}",
                m.value / 1e3,
                m.at,
                m.time
            ),
        );
    }
    if let Some(r) = s
        .peak_to_peak_over_sag
        .filter(|&r| r > MAX_PEAK_TO_PEAK_OVER_SAG)
    {
        trip(
            Guard::Amplitude,
            format!(
                "span {j}: a vertical peak-to-peak of {:.2} m over the last window is {r:.2} \
                 times the sag {:.2} m (limit {MAX_PEAK_TO_PEAK_OVER_SAG}): the linear model \
                 drops the stretch of such a motion; {NONLINEAR}",
                r * s.sag,
                s.sag
            ),
        );
    }
    if let Some(t) = s.chord_from {
        let a = s.above_chord;
        trip(
            Guard::Chord,
            format!(
                "span {j}: the conductor rises above its chord from t = {t:.2} s (by up to \
                 {:.2} m at x = {:.1} m, t = {:.2} s; sag {:.2} m): the linear model cannot \
                 turn a sag over; {NONLINEAR}",
                a.value, a.at, a.time, s.sag
            ),
        );
    }
    if let Some(e) = s.elements_per_loop.filter(|&e| e < MIN_ELEMENTS_PER_LOOP) {
        trip(
            Guard::Mesh,
            format!(
                "span {j}: {e:.1} elements per loop of its orbit (fewer than \
                 {MIN_ELEMENTS_PER_LOOP}): refine [mesh] elements_per_span"
            ),
        );
    }
    let coarse = [
        (
            s.steps_per_period,
            MIN_STEPS_PER_PERIOD,
            "time steps",
            "[solver] dt",
        ),
        (
            s.samples_per_period,
            MIN_SAMPLES_PER_PERIOD,
            "output samples",
            "[solver] output_every",
        ),
    ]
    .into_iter()
    .find_map(|(n, least, what, key)| n.filter(|&n| n < least).map(|n| (n, least, what, key)));
    if let Some((n, least, what, key)) = coarse {
        trip(
            Guard::Step,
            format!(
                "span {j}: {n:.1} {what} per period of its orbit (fewer than {least}): the \
                 orbit is not resolved; lower {key}"
            ),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Span 2 with these quantities (no chord crossing).
    fn span(
        slack: Option<f64>,
        ratio: f64,
        elements: f64,
        steps: f64,
        samples: f64,
    ) -> SpanValidity {
        let extreme = Extreme {
            value: -1.0,
            time: 2.0,
            at: 3.0,
        };
        SpanValidity {
            span: 2,
            min_tension: extreme,
            slack_from: slack,
            slack: usize::from(slack.is_some()),
            sag: 10.0,
            peak_to_peak_over_sag: Some(ratio),
            above_chord: extreme,
            chord_from: None,
            elements_per_loop: Some(elements),
            steps_per_period: Some(steps),
            samples_per_period: Some(samples),
        }
    }

    #[test]
    fn each_threshold_trips_its_guard_alone() {
        let valid = Validity::new(vec![span(None, 1.0, 10.0, 20.0, 10.0)], Vec::new());
        assert!(valid.valid && valid.warnings.is_empty(), "{valid:?}");
        let cases = [
            (span(Some(1.0), 0.5, 50.0, 100.0, 50.0), Guard::Slack),
            (span(None, 1.01, 50.0, 100.0, 50.0), Guard::Amplitude),
            (span(None, 0.5, 9.9, 100.0, 50.0), Guard::Mesh),
            (span(None, 0.5, 50.0, 19.9, 50.0), Guard::Step),
            (span(None, 0.5, 50.0, 100.0, 9.9), Guard::Step),
        ];
        for (s, guard) in cases {
            let v = Validity::new(vec![s], Vec::new());
            assert_eq!(v.tripped, vec![guard]);
            assert_eq!(v.warnings.len(), 1);
            assert!(v.warnings[0].starts_with("span 2: "), "{}", v.warnings[0]);
            assert_eq!(
                Guard::status(&v.tripped),
                format!("invalid:{}", guard.name())
            );
        }
        assert_eq!(Guard::status(&[]), "ok");
        assert_eq!(
            Guard::status(&[Guard::Slack, Guard::Chord]),
            "invalid:slack+chord"
        );
    }
}
