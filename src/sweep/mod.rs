//! Parametric sweeps: every case of a grid of wind speeds, ice angles, wind
//! incidences, damping ratios and ice thicknesses run as an independent
//! transient or stability scan, in parallel on rayon's pool, into one
//! results table.
//!
//! Each case runs serially (its statics, modes and steps use one thread), so
//! a case's numbers do not depend on how many threads share the grid, and
//! rows come back in case order whatever the schedule: a sweep on 1 thread
//! and on 16 writes the same bytes. A [`grid::Shard`] runs a deterministic
//! slice of the grid; [`table::merge`] joins the slices.
//!
//! A case that fails (a parameter the statics refuse, a diverging run) is a
//! row with status `failed` and the reason; the sweep goes on. A case whose
//! result leaves the linear model's range ([`crate::validity`]) has the
//! status `invalid:` and the guards it tripped (`invalid:slack+uplift`), and
//! says where in its `validity` column. Once the `stop` flag of
//! [`Sweep::run`] is set (Ctrl-C), running transients stop at their next
//! sample and cases not started are not run: both are rows with status
//! `interrupted`.

pub mod columns;
pub mod grid;
pub mod maps;
pub mod table;

pub use grid::{Axis, Grid, Shard};
pub use maps::heat_maps;
pub use table::{merge, Cell, Identity, Table};

use crate::error::Error;
use crate::error::OutputError;
use crate::model::Section;
use crate::stability::{Stability, StabilityOptions};
use crate::transient::{Outcome, Sink, StartSummary, StartsReport, Transient};
use crate::validity::{self, Guard, Validity};
use columns::{ColumnInfo, CASE, REASON, RUN, STABILITY, STATUS};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// What each case computes.
#[derive(Debug, Clone, PartialEq)]
pub enum Analysis {
    /// A transient (`gallop run`) and its mid-span orbit.
    Run,
    /// A stability scan (`gallop stability`) over these wind speeds (m/s,
    /// ascending), for the onset speed.
    Stability {
        speeds: Vec<f64>,
        options: StabilityOptions,
    },
}

impl Analysis {
    /// "run" or "stability".
    pub fn name(&self) -> &'static str {
        match self {
            Analysis::Run => "run",
            Analysis::Stability { .. } => "stability",
        }
    }

    fn results(&self) -> &'static [ColumnInfo] {
        match self {
            Analysis::Run => &RUN,
            Analysis::Stability { .. } => &STABILITY,
        }
    }
}

/// A sweep, ready to run.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub base: Section,
    pub grid: Grid,
    pub analysis: Analysis,
    /// The case file as given, recorded in the table.
    pub case: String,
    /// Runs: the starts of every case ([`Transient::starts`], the row the
    /// worst one's); `None`: the case's own initial shape only.
    pub starts: Option<usize>,
}

impl Sweep {
    /// Checks that the case has what the analysis and every axis need.
    ///
    /// # Errors
    /// [`crate::error::CaseError`] naming the missing table; [`Error::Usage`]
    /// for a stability sweep over wind speed (its scan is the wind axis).
    pub fn new(base: Section, grid: Grid, analysis: Analysis, case: &str) -> Result<Self, Error> {
        for (axis, _) in &grid.axes {
            axis.check(&base)?;
        }
        let swept = |axis: Axis| grid.axes.iter().any(|(a, _)| *a == axis);
        if swept(Axis::PendulumCount) && swept(Axis::PendulumPosition) {
            return Err(Error::Usage(
                "a sweep over pendulum_count spaces the pendulums evenly along the span; it \
                 cannot also sweep pendulum_position"
                    .into(),
            ));
        }
        match &analysis {
            Analysis::Run => {
                base.solver.as_ref().ok_or_else(|| {
                    base.missing("solver", "a sweep of runs needs a [solver] table")
                })?;
                base.require_aerodynamics("a sweep of runs")?;
            }
            Analysis::Stability { speeds, .. } => {
                if grid.axes.iter().any(|(a, _)| *a == Axis::WindSpeed) {
                    return Err(Error::Usage(
                        "a stability sweep scans the wind speeds of --wind in every case; \
                         they are not a grid axis"
                            .into(),
                    ));
                }
                assert!(!speeds.is_empty(), "Sweep::new: no wind speeds to scan");
                base.require_aerodynamics("a stability sweep")?;
            }
        }
        let case = format!("{case} (text {:016x})", text_digest(&base.source));
        Ok(Self {
            base,
            grid,
            analysis,
            case,
            starts: None,
        })
    }

    /// Runs `starts` starts of every case (at least 1) and reports the worst.
    ///
    /// # Panics
    /// If `starts` is zero.
    pub fn with_starts(mut self, starts: usize) -> Self {
        assert!(starts > 0, "Sweep::with_starts: no starts");
        self.starts = Some(starts);
        self
    }

    /// The table's columns: case, the axes, status, reason, the results.
    pub fn columns(&self) -> Vec<String> {
        let mut c = vec![CASE.name.to_string()];
        c.extend(self.grid.axes.iter().map(|(a, _)| a.column().to_string()));
        c.extend([STATUS.name, REASON.name].map(String::from));
        c.extend(self.analysis.results().iter().map(|r| r.name.to_string()));
        c
    }

    /// What identifies this sweep in its tables.
    pub fn identity(&self) -> Identity {
        let grid = match &self.analysis {
            Analysis::Run => match self.starts {
                Some(k) => format!("{} starts={k}", self.grid.describe()),
                None => self.grid.describe(),
            },
            Analysis::Stability { speeds, .. } => format!(
                "scan wind_speed_m_s=[{}] in {}",
                speeds
                    .iter()
                    .map(|u| u.to_string())
                    .collect::<Vec<_>>()
                    .join(" "),
                self.grid.describe()
            ),
        };
        Identity {
            analysis: self.analysis.name().into(),
            case: self.case.clone(),
            grid,
            cases: self.grid.len(),
        }
    }

    /// Runs the cases of `shard` on rayon's pool; `done` is called after
    /// each case that ran. Once `stop` is true, running transients stop at their next
    /// sample and the cases not started are skipped: both are rows with
    /// status [`INTERRUPTED`].
    pub fn run(&self, shard: Shard, done: impl Fn() + Sync, stop: &AtomicBool) -> Table {
        let cases: Vec<usize> = shard.cases(self.grid.len()).collect();
        let rows = cases
            .par_iter()
            .map(|&i| {
                if stop.load(Ordering::Relaxed) {
                    return self.row(i, Err(Error::Interrupted("not started".into())));
                }
                let outcome = self.evaluate(i, stop);
                done();
                self.row(i, outcome)
            })
            .collect();
        Table {
            identity: self.identity(),
            shard: (shard != Shard::ALL).then(|| shard.to_string()),
            columns: self.columns(),
            rows,
        }
    }

    fn row(&self, case: usize, outcome: Result<Evaluated, Error>) -> Vec<Cell> {
        let mut row = vec![Cell::Int(case as i64)];
        row.extend(
            self.grid
                .point(case)
                .into_iter()
                .map(|x| Cell::Num(Some(x))),
        );
        let results = self.analysis.results();
        match outcome {
            Ok(Evaluated {
                cells: values,
                tripped,
            }) => {
                debug_assert_eq!(values.len(), results.len());
                row.push(Cell::Text(Guard::status(&tripped)));
                row.push(Cell::Text(String::new()));
                row.extend(values);
            }
            Err(e) => {
                let status = match e {
                    Error::Interrupted(_) => INTERRUPTED,
                    _ => FAILED,
                };
                row.push(Cell::Text(status.into()));
                row.push(Cell::Text(e.to_string()));
                row.extend(results.iter().map(|c| match c.kind {
                    columns::Kind::Text => Cell::Text(String::new()),
                    _ => Cell::Num(None),
                }));
            }
        }
        row
    }

    /// The result cells of case `index`; a transient stops at its next
    /// sample once `stop` is set.
    fn evaluate(&self, index: usize, stop: &AtomicBool) -> Result<Evaluated, Error> {
        let section = self.grid.case(&self.base, index)?;
        let hint = |e| crate::validity::plausibility::hint(e, &section);
        match &self.analysis {
            Analysis::Run => run_case(section.clone(), self.starts, stop).map_err(hint),
            Analysis::Stability { speeds, options } => {
                let options = StabilityOptions {
                    parallel: false,
                    ..*options
                };
                stability_case(section.clone(), speeds, options).map_err(hint)
            }
        }
    }
}

/// A case's result cells and the validity guards it tripped.
#[derive(Debug)]
struct Evaluated {
    cells: Vec<Cell>,
    tripped: Vec<Guard>,
}

/// The `validity` cell of a run: per tripped guard its first place and time
/// (`slack span 1 t=118.10 s; uplift support 4 t=109.30 s`), empty when
/// valid. No commas: the cell stays one unquoted CSV field.
fn validity_cell(v: &Validity) -> Cell {
    let mut parts = Vec::new();
    let mut first = |guard: Guard, place: Option<(String, String)>| {
        if let Some((place, what)) = place {
            parts.push(format!("{} {place} {what}", guard.name()));
        }
    };
    let earliest = |pick: &dyn Fn(&validity::SpanValidity) -> Option<f64>| {
        (v.spans.iter())
            .filter_map(|s| pick(s).map(|t| (s.span, t)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(j, t)| (format!("span {j}"), format!("t={t:.2} s")))
    };
    first(Guard::Slack, earliest(&|s| s.slack_from));
    first(
        Guard::Uplift,
        (v.strings.iter())
            .filter_map(|s| s.compression_from.map(|t| (s.support, t)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, t)| (format!("support {i}"), format!("t={t:.2} s"))),
    );
    let worst = |pick: &dyn Fn(&validity::SpanValidity) -> Option<f64>, limit: f64, above: bool| {
        (v.spans.iter())
            .filter_map(|s| pick(s).map(|x| (s.span, x)))
            .filter(|&(_, x)| if above { x > limit } else { x < limit })
            .max_by(|a, b| {
                if above {
                    a.1.total_cmp(&b.1)
                } else {
                    b.1.total_cmp(&a.1)
                }
            })
    };
    first(
        Guard::Amplitude,
        worst(
            &|s| s.peak_to_peak_over_sag,
            validity::MAX_PEAK_TO_PEAK_OVER_SAG,
            true,
        )
        .map(|(j, r)| (format!("span {j}"), format!("ptp/sag={r:.2}"))),
    );
    first(Guard::Chord, earliest(&|s| s.chord_from));
    first(
        Guard::Mesh,
        worst(
            &|s| s.elements_per_loop,
            validity::MIN_ELEMENTS_PER_LOOP,
            false,
        )
        .map(|(j, e)| (format!("span {j}"), format!("elements/loop={e:.1}"))),
    );
    let steps = |s: &validity::SpanValidity| s.steps_per_period;
    let samples = |s: &validity::SpanValidity| s.samples_per_period;
    first(
        Guard::Step,
        worst(&steps, validity::MIN_STEPS_PER_PERIOD, false)
            .map(|(j, n)| (format!("span {j}"), format!("steps/period={n:.1}")))
            .or_else(|| {
                worst(&samples, validity::MIN_SAMPLES_PER_PERIOD, false)
                    .map(|(j, n)| (format!("span {j}"), format!("samples/period={n:.1}")))
            }),
    );
    Cell::Text(parts.join("; "))
}

fn num(x: f64) -> Cell {
    Cell::Num(Some(x).filter(|x| x.is_finite()))
}

fn text(s: &str) -> Cell {
    Cell::Text(s.to_string())
}

/// Status of a case that ran and failed.
pub const FAILED: &str = "failed";
/// Status of a case stopped or never started because of Ctrl-C.
pub const INTERRUPTED: &str = "interrupted";

/// A sink that keeps nothing and ends the run once `stop` is set.
struct StopOnFlag<'a>(&'a AtomicBool);

impl Sink for StopOnFlag<'_> {
    fn sample(&mut self, t: f64, _q: &[f64], _v: &[f64], _h: &[f64]) -> Result<(), Error> {
        if self.0.load(Ordering::Relaxed) {
            return Err(Error::Interrupted(format!("stopped at t = {t:.2} s")));
        }
        Ok(())
    }
}

/// A transient, or the worst of `starts` starts (run one after the other:
/// the grid keeps the cores busy); its failure (divergence, no
/// convergence), or any start's, fails the case.
fn run_case(
    section: Section,
    starts: Option<usize>,
    stop: &AtomicBool,
) -> Result<Evaluated, Error> {
    let mut transient = Transient::prepare(section)?;
    transient.bounded_monitors();
    let (outcome, compared) = match starts {
        None => (transient.run(&mut StopOnFlag(stop), |_| {})?, None),
        Some(k) => {
            let (outcome, report) = worst_start(&transient, k)?;
            (outcome, Some(report))
        }
    };
    if let Some(failure) = outcome.failure {
        return Err(failure.into());
    }
    let dt = transient.dt;
    // The mid-spans only (the first monitors): `[[monitor]]` points stay out
    // of the table.
    let spans = transient.model.mesh.spans.len();
    let largest = outcome.summaries().into_iter().take(spans).max_by(|a, b| {
        let amplitude = |m: &crate::transient::MonitorSummary| {
            m.metrics.map_or(-1.0, |o| o.vertical_peak_to_peak)
        };
        amplitude(a).total_cmp(&amplitude(b))
    });
    let max_tension = outcome.max_tension();
    // The envelope sees what the mid-spans miss: a span galloping in two
    // loops is still at mid-span.
    let widest = (outcome.envelope.spans().into_iter())
        .filter_map(|e| e.last.map(|w| (e.span, w)))
        .max_by(|a, b| {
            a.1.vertical_peak_to_peak
                .total_cmp(&b.1.vertical_peak_to_peak)
        });
    let (span, window) = widest.unzip();
    let tail = [
        Cell::Num(span.map(|j| j as f64)),
        Cell::Num(window.map(|w| w.vertical_peak_to_peak)),
        Cell::Num(window.map(|w| w.loops as f64)),
        num(max_tension),
        num(outcome.steps as f64),
        num(outcome.steps as f64 * dt),
        validity_cell(&outcome.validity),
        Cell::Num(
            (outcome.validity.spans.iter())
                .filter_map(|s| s.peak_to_peak_over_sag)
                .reduce(f64::max),
        ),
        num(outcome.min_tension()),
        num(outcome.slack_per_span().iter().sum::<usize>() as f64),
        Cell::Num(starts.map(|k| k as f64)),
        Cell::Num(compared.as_ref().map(|r| r.worst_start as f64)),
        text(
            compared
                .as_ref()
                .map_or("", |r| if r.sensitive { "true" } else { "false" }),
        ),
    ];
    let orbit = largest
        .as_ref()
        .and_then(|m| m.metrics.map(|o| (m.span, o)));
    let mut cells = match orbit {
        Some((span, o)) => {
            vec![
                num(span as f64),
                num(o.vertical_peak_to_peak),
                num(o.horizontal_peak_to_peak),
                num(o.frequency),
                num(o.ellipse.major),
                num(o.ellipse.minor),
                num(o.ellipse.tilt_deg),
                text(o.ellipse.sense.name()),
                text(o.state.name()),
                num(o.growth_rate),
                text(if o.state == crate::orbit::OrbitState::Settled {
                    "true"
                } else {
                    "false"
                }),
            ]
        }
        None => {
            let mut c = vec![Cell::Num(None); 7];
            c.extend([text(""), text(""), Cell::Num(None), text("false")]);
            c
        }
    };
    cells.extend(tail);
    Ok(Evaluated {
        cells,
        tripped: outcome.validity.tripped,
    })
}

/// The worst of the first `k` starts of `transient` and their comparison.
///
/// # Errors
/// [`Error::Usage`] if the case has fewer than `k` starts; a start's error;
/// the first start's failure if any start fails.
fn worst_start(transient: &Transient, k: usize) -> Result<(Outcome, StartsReport), Error> {
    let all = transient.starts();
    if k > all.len() {
        return Err(Error::Usage(format!(
            "{k} starts asked, this case has {} (the half sine and its computed modes)",
            all.len()
        )));
    }
    let starts = &all[..k];
    let mut outcomes = transient.run_starts(starts, false, || {})?;
    let summaries = (starts.iter().zip(&outcomes).enumerate())
        .map(|(i, (&start, outcome))| StartSummary::new(transient, i, start, outcome))
        .collect();
    let report = StartsReport::new(summaries);
    if let Some(failure) = (report.starts.iter()).find_map(|s| s.failure.as_ref()) {
        return Err(Error::RunFailed(format!("a start failed: {failure}")));
    }
    let outcome = outcomes.swap_remove(report.worst_start - 1);
    Ok((outcome, report))
}

/// A stability scan: the first mode to gallop and the least damped one.
fn stability_case(
    section: Section,
    speeds: &[f64],
    options: StabilityOptions,
) -> Result<Evaluated, Error> {
    let stability = Stability::prepare(section, speeds[0], options)?;
    let scan = stability.scan(speeds)?;
    let valid = validity::scan_validity(&stability.section, &scan)?;
    let first = scan
        .branches
        .iter()
        .filter_map(|b| b.onset_speed.map(|u| (u, b)))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let least = scan
        .branches
        .iter()
        .min_by(|a, b| a.min_damping_ratio.total_cmp(&b.min_damping_ratio))
        .ok_or(OutputError::NoModeFollowed)?;
    if !least.min_damping_ratio.is_finite() {
        return Err(OutputError::NonFiniteDamping {
            index: least.mode.index,
        }
        .into());
    }
    let onset = match first {
        Some((u, b)) => [
            num(u),
            num(b.mode.index as f64),
            text(b.mode.family.name()),
            Cell::Num(b.closed_form_onset),
        ],
        None => [Cell::Num(None), Cell::Num(None), text(""), Cell::Num(None)],
    };
    let mut cells = onset.to_vec();
    cells.extend([num(least.min_damping_ratio), num(least.mode.index as f64)]);
    let outside: Vec<String> = (valid.invalid_onsets.iter())
        .map(|o| format!("uplift mode {} onset={:.2} m/s", o.mode, o.onset_speed))
        .collect();
    cells.push(text(&outside.join("; ")));
    Ok(Evaluated {
        cells,
        tripped: if outside.is_empty() {
            Vec::new()
        } else {
            vec![Guard::Uplift]
        },
    })
}

/// 64-bit FNV-1a of a case's text: shards of one sweep must come from the
/// same text, not only from the same path (`gallop merge`).
fn text_digest(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
