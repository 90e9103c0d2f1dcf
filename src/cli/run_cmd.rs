//! `gallop run`: the galloping transient of a section, its mid-span (and
//! `[[monitor]]`) orbits and their metrics, the support reactions; result
//! files on request.

use crate::error::OutputError;
use crate::error::{Error, Result};
use crate::integrate::newmark::LoadCoupling;
use crate::model::solver::Geometry;
use crate::model::Section;
use crate::nonlinear::run::{Sample, SampleSink};
use crate::output::csv::{column_prefix, CsvSink, TensionExtremes};
use crate::output::model_data::{results_header, NodalMap};
use crate::output::{self, MonitorInfo, ParamValue, ResultWriter, Step, TransientSetup};
use crate::transient::{Outcome, ReactionSummary, Sink, SpanEnvelope, Transient, METRIC_CYCLES};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// Options of `gallop run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Case file (TOML) with a [solver] table, and [aero] and [wind] for the
    /// aerodynamic load (without both: free vibration, structural damping
    /// only). Without `[solver] dt` the step is chosen and printed.
    case: PathBuf,
    /// Print the summary as JSON (SI units).
    #[arg(long)]
    json: bool,
    /// Write monitor, span-tension and support-reaction histories as CSV
    /// into this directory.
    #[arg(long, value_name = "DIR")]
    csv: Option<PathBuf>,
    /// HDF5 result file (with an XDMF sidecar for ParaView); overrides
    /// `[output] file`.
    #[arg(long, value_name = "FILE.h5")]
    out: Option<PathBuf>,
    /// Write the standard plots into this directory: orbit.png (the settled
    /// orbits with their fitted ellipses), history.png (displacements and
    /// added tension against time), envelope.png (every node's extremes
    /// along the line) and modes.png. Without --out (or `[output] file`)
    /// the results file they are drawn from is written there as a hidden
    /// temporary file and removed after; it needs room for every node at
    /// every step (38 MB for the shipped case).
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Also write FILE.meshio.h5 and FILE.meshio.xdmf beside the results
    /// file (--out or `[output] file`): every step as whole datasets, the
    /// layout `meshio.xdmf.TimeSeriesReader` reads (the main file's
    /// one-dataset-per-field layout is ParaView's); a copy of the fields.
    #[arg(long)]
    meshio: bool,
    /// Run K starts from different initial shapes (the half sine, the
    /// lowest in-plane and out-of-plane modes, then further modes), in
    /// parallel; report each one's orbit, flag them `sensitive` when they
    /// disagree, and print (and write with --out, --csv, --plot) the worst.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..=crate::transient::starts::MAX_STARTS as i64))]
    starts: Option<u32>,
}

/// The JSON summary of a run.
#[derive(Debug, Serialize)]
pub struct RunSummary {
    title: String,
    monitors: Vec<crate::transient::MonitorSummary>,
    /// Per span, the envelope of all its nodes' motion.
    spans: Vec<SpanEnvelope>,
    /// s, start of the last window the envelopes' peak-to-peaks cover.
    envelope_from: f64,
    /// N, largest end tension reached in any span.
    max_tension: f64,
    /// N, per span.
    max_tension_per_span: Vec<f64>,
    /// `max_tension` over `conductor.rated_strength` (1 = at the rated
    /// strength); `null` without a rated strength.
    max_tension_ratio: Option<f64>,
    /// N, `conductor.rated_strength`.
    rated_strength: Option<f64>,
    /// N, the least total tension of any element of any span (at or
    /// below 0: the linear model's conductor is in compression, a cable
    /// would be slack).
    min_tension: f64,
    /// N, per span.
    min_tension_per_span: Vec<f64>,
    /// Element-steps at or below zero tension, per span (counted at the
    /// output samples: every step with `solver.output_every = 1`).
    slack_per_span: Vec<usize>,
    /// Per support, its reaction's extremes (N, force on the support).
    supports: Vec<ReactionSummary>,
    steps: usize,
    /// s.
    dt: f64,
    /// How `dt` was chosen when `[solver] dt` is left out; `null` when given.
    dt_choice: Option<crate::transient::StepChoice>,
    /// No `[wind]` and `[aero]`: no aerodynamic load, structural damping only.
    free_vibration: bool,
    scheme: &'static str,
    /// Mean load-and-solve passes per step of the load iteration (Newmark,
    /// HHT); `null` for RK4.
    load_passes_per_step: Option<f64>,
    /// `solver.aero_load`, "implicit" or "explicit"; `null` for RK4.
    aero_load: Option<&'static str>,
    /// Relative tolerance of the implicit load iteration
    /// (`solver.load_tolerance`); `null` for RK4 and the explicit load.
    load_tolerance: Option<f64>,
    /// s, simulated time reached.
    time: f64,
    complete: bool,
    /// Why the run stopped early.
    failure: Option<String>,
    /// Cycles the orbit metrics use.
    metric_cycles: usize,
    /// Where the run left the range of the linear model (docs/validity.md).
    validity: crate::validity::Validity,
    /// With `--starts`: every start's orbit, the worst start (the one this
    /// summary describes) and whether the starts disagree.
    #[serde(flatten)]
    starts: Option<crate::transient::StartsReport>,
}

/// Streams samples to the HDF5 writer and CSV files (the linear run's
/// [`Sink`], the nonlinear run's [`SampleSink`]).
pub(super) struct Files {
    h5: Option<ResultWriter>,
    csv: Option<CsvSink>,
    map: NodalMap,
    monitor_nodes: Vec<usize>,
    displacement: Vec<[f64; 3]>,
    velocity: Vec<[f64; 3]>,
    /// rad, per node; empty without torsion.
    twist: Vec<f64>,
    monitors: Vec<[f64; 3]>,
    /// N, the support reactions of the coming sample.
    reactions: Vec<[f64; 3]>,
    /// Set by Ctrl-C.
    interrupted: &'static AtomicBool,
}

impl Files {
    /// The result file at `out` (if any) and the CSV files of `--csv` (if
    /// given), with the nodal buffers of `transient`'s mesh; the result
    /// file records each element's tension with `element_tension`.
    pub(super) fn open(
        transient: &Transient,
        case: &Path,
        (csv, out): (Option<&Path>, Option<&Path>),
        element_tension: bool,
    ) -> Result<Self> {
        let mesh = &transient.model.mesh;
        let monitor_points = transient.monitors();
        let monitor_nodes: Vec<usize> = monitor_points.iter().map(|m| m.node).collect();
        let supports = transient.section.supports.len();
        let h5 = match out {
            Some(path) => {
                let header = results_header(
                    &transient.section,
                    case,
                    &transient.state,
                    &transient.model,
                    &transient.modes,
                );
                let setup = TransientSetup {
                    monitors: monitor_points
                        .iter()
                        .map(|m| MonitorInfo {
                            label: m.label.clone(),
                            node: m.node,
                            span: m.span,
                        })
                        .collect(),
                    supports,
                    metrics_after: 0.0,
                    element_tension,
                };
                Some(ResultWriter::create(path, &header, &setup)?)
            }
            None => None,
        };
        let map = NodalMap::new(mesh);
        let prefixes: Vec<String> = monitor_points
            .iter()
            .enumerate()
            .map(|(k, m)| column_prefix(&m.label, m.span, k < mesh.spans.len()))
            .collect();
        let csv = csv
            .map(|dir| {
                let columns = (map.has_twist(), element_tension);
                CsvSink::create(dir, mesh.spans.len(), &prefixes, columns)
            })
            .transpose()?;
        let nodes = map.len();
        let twist_nodes = if map.has_twist() { nodes } else { 0 };
        Ok(Self {
            h5,
            csv,
            map,
            monitors: vec![[0.0; 3]; monitor_nodes.len()],
            monitor_nodes,
            displacement: vec![[0.0; 3]; nodes],
            velocity: vec![[0.0; 3]; nodes],
            twist: vec![0.0; twist_nodes],
            reactions: vec![[0.0; 3]; supports],
            interrupted: super::interrupt::stop_flag(),
        })
    }

    /// Closes the CSV files and the result file: finished with `summary`
    /// (stored as `/transient/summary`) and its `(steps, max_tension N,
    /// time s)` as attributes of `/transient`, or marked incomplete with
    /// `failure`. Returns whether the result file was finished.
    pub(super) fn close<S: Serialize>(
        mut self,
        summary: Option<(&S, [f64; 3])>,
        failure: Option<&str>,
    ) -> Result<bool> {
        if let Some(csv) = self.csv.take() {
            csv.close(failure.is_none())?;
        }
        let Some(mut writer) = self.h5.take() else {
            return Ok(false);
        };
        summary.map(|(s, _)| writer.set_summary(s)).transpose()?;
        match (failure, summary) {
            (None, Some((_, [steps, max_tension, time]))) => {
                let attrs = vec![
                    ("steps".to_string(), ParamValue::Integer(steps as i64)),
                    ("max_tension".to_string(), ParamValue::Number(max_tension)),
                    ("time".to_string(), ParamValue::Number(time)),
                ];
                writer.finish(&attrs)?;
                Ok(true)
            }
            (reason, _) => {
                writer.mark_incomplete(reason.unwrap_or("the run stopped"))?;
                Ok(false)
            }
        }
    }

    /// Writes the sample at `t` held in the nodal buffers (and
    /// `reactions`), with the spans' added tension `h` (N) and, in files
    /// that record them, the elements' `tension` (N) and each span's
    /// tension `extremes`.
    fn write(
        &mut self,
        t: f64,
        (h, extremes): (&[f64], &[TensionExtremes]),
        tension: &[f64],
    ) -> Result<()> {
        if let Some(csv) = &mut self.csv {
            let nodes = &self.monitor_nodes;
            let spans = (h, extremes);
            csv.sample(
                t,
                &self.displacement,
                &self.twist,
                spans,
                &self.reactions,
                nodes,
            )?;
        }
        if let Some(writer) = &mut self.h5 {
            for (m, &node) in self.monitors.iter_mut().zip(&self.monitor_nodes) {
                *m = self.displacement[node];
            }
            writer.append_step(&Step {
                t,
                displacement: &self.displacement,
                velocity: &self.velocity,
                span_added_tension: h,
                monitors: &self.monitors,
                support_reaction: &self.reactions,
                twist: &self.twist,
                tension,
            })?;
        }
        Ok(())
    }
}

impl Sink for Files {
    fn sample(&mut self, t: f64, q: &[f64], v: &[f64], h: &[f64]) -> Result<()> {
        if self.interrupted.load(Ordering::Relaxed) {
            return Err(Error::Interrupted(String::new()));
        }
        if self.csv.is_none() && self.h5.is_none() {
            return Ok(());
        }
        self.map.nodal_into(q, &mut self.displacement);
        self.map.twist_into(q, &mut self.twist);
        if self.h5.is_some() {
            self.map.nodal_into(v, &mut self.velocity);
        }
        self.write(t, (h, &[]), &[])
    }

    fn reactions(&mut self, _t: f64, reactions: &[[f64; 3]]) -> Result<()> {
        self.reactions.copy_from_slice(reactions);
        Ok(())
    }
}

impl SampleSink for Files {
    fn sample(&mut self, s: &Sample) -> Result<()> {
        if self.csv.is_none() && self.h5.is_none() {
            return Ok(());
        }
        self.displacement.copy_from_slice(s.displacement);
        self.velocity.copy_from_slice(s.velocity);
        self.reactions.copy_from_slice(s.reactions);
        let tension = if self.h5.is_some() { s.tension } else { &[] };
        self.write(s.t, (s.added_tension, s.extremes), tension)
    }
}

/// The result files and the caller's own sink, fed the same samples.
struct Both<'a> {
    files: &'a mut Files,
    extra: &'a mut dyn Sink,
}

impl Sink for Both<'_> {
    fn sample(&mut self, t: f64, q: &[f64], v: &[f64], h: &[f64]) -> Result<()> {
        Sink::sample(self.files, t, q, v, h)?;
        self.extra.sample(t, q, v, h)
    }

    fn reactions(&mut self, t: f64, reactions: &[[f64; 3]]) -> Result<()> {
        self.files.reactions(t, reactions)?;
        self.extra.reactions(t, reactions)
    }
}

/// Where a run writes: what `gallop run`'s options say.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions<'a> {
    /// The case file, recorded in the result file.
    pub case: &'a Path,
    /// The HDF5 result file, checked writable by the caller.
    pub out: Option<&'a Path>,
    /// The CSV directory, checked by the caller.
    pub csv: Option<&'a Path>,
    /// No progress bar.
    pub quiet: bool,
}

/// A run set up as `gallop run` sets it up, its starts (`--starts K`) run.
#[derive(Debug)]
pub struct Prepared {
    pub transient: Transient,
    pub starts: Option<crate::transient::StartsReport>,
}

/// Statics, the linear model, the monitors and, with `starts`, the runs
/// from K initial shapes whose worst start the run repeats.
///
/// # Errors
/// The set-up's errors (statics, model, modes), hinted.
pub fn prepare(section: Section, starts: Option<u32>, quiet: bool) -> Result<Prepared> {
    let hint = |e: Error| crate::validity::plausibility::hint(e, &section);
    let mut transient = Transient::prepare(section.clone()).map_err(hint)?;
    super::warn_implausible(&transient.section, Some(&transient.state));
    transient.bounded_monitors();
    let starts = starts
        .map(|k| super::starts::run(&mut transient, k, quiet))
        .transpose()?;
    Ok(Prepared { transient, starts })
}

/// What one run left: its summary (none when it failed before a step),
/// why it stopped early, and whether the result file was finished.
#[derive(Debug)]
pub struct Simulated {
    pub transient: Transient,
    pub summary: Option<RunSummary>,
    pub failure: Option<String>,
    /// The stop flag ([`super::interrupt::stop_flag`]) ended it.
    pub stopped_by_user: bool,
    /// s, the simulated time reached.
    pub reached: f64,
    /// The result file was written to the end and closed as finished.
    pub finished: bool,
    pub starts: Option<crate::transient::StartsReport>,
}

/// The transient `prepared` as `gallop run` steps it, the result files of
/// `options` written, every sample also handed to `extra`.
///
/// # Errors
/// The integrator's set-up (the step); a result file that cannot be
/// written or closed. A run that stops early is not an error here: see
/// [`Simulated::failure`].
pub fn simulate(
    prepared: Prepared,
    options: RunOptions,
    extra: &mut dyn Sink,
) -> Result<Simulated> {
    let Prepared {
        mut transient,
        starts,
    } = prepared;
    let mut stepper = transient.stepper()?;
    let mut files = Files::open(&transient, options.case, (options.csv, options.out), false)?;
    let progress = super::progress::Progress::simulated(
        transient.solver.duration,
        "gallop run",
        options.quiet,
    );
    let reached = std::cell::Cell::new(0.0);
    let mut sink = Both {
        files: &mut files,
        extra,
    };
    let result = transient.run_with(&mut stepper, &mut sink, |t| {
        reached.set(t);
        progress.set_time(t);
    });
    progress.finish();
    let stopped_by_user = matches!(result, Err(Error::Interrupted(_)));
    let (outcome, failure): (Option<Outcome>, Option<String>) = match result {
        Ok(o) => {
            let f = o.failure.as_ref().map(|e| e.to_string());
            (Some(o), f)
        }
        Err(e) => (None, Some(e.to_string())),
    };
    let time = outcome
        .as_ref()
        .and_then(|o| o.monitors.first().and_then(|m| m.time.last().copied()))
        .unwrap_or(0.0);
    let summary = (outcome.as_ref()).map(|o| summarise(&transient, o, time, &failure, &starts));
    let attributes = |s: &RunSummary| [s.steps as f64, s.max_tension, s.time];
    let finished = files.close(
        summary.as_ref().map(|s| (s, attributes(s))),
        failure.as_deref(),
    )?;
    Ok(Simulated {
        transient,
        summary,
        failure,
        stopped_by_user,
        reached: reached.get(),
        finished,
        starts,
    })
}

/// How a left-out `[solver] dt` was chosen, in one line.
fn step_choice_line(c: &crate::transient::StepChoice) -> String {
    let accuracy = format!(
        "{} steps per period of mode {} ({:.4} Hz): {:.6e} s",
        crate::transient::time_step::STEPS_PER_PERIOD,
        c.mode,
        c.frequency,
        c.accuracy
    );
    let rule = match c.stability {
        Some(limit) if c.limited_by_stability() => {
            format!("RK4's stability limit {limit:.6e} s (below {accuracy})")
        }
        Some(limit) => format!("{accuracy} (RK4's stability limit {limit:.6e} s)"),
        None => accuracy,
    };
    format!(
        "solver.dt left out: dt = {:.6e} s, from {rule}, fitted to the duration",
        c.dt
    )
}

fn print_table(s: &RunSummary) {
    println!("{}", s.title);
    println!(
        "{} steps of {} s ({}), t = {:.3} s{}",
        s.steps,
        s.dt,
        s.scheme,
        s.time,
        if s.complete { "" } else { " (stopped early)" }
    );
    if let Some(c) = &s.dt_choice {
        println!("{}", step_choice_line(c));
    }
    if s.free_vibration {
        println!("free vibration: no [wind] and [aero], structural damping only");
    }
    match (s.load_passes_per_step, s.load_tolerance) {
        (Some(passes), Some(tolerance)) => {
            println!("load iteration: {passes:.2} passes per step (load_tolerance {tolerance:e})")
        }
        (Some(_), None) => println!("aerodynamic load: explicit, once per step"),
        _ => {}
    }
    println!(
        "{:>4} {:>10} {:>10} {:>9} {:>9} {:>9} {:>8} {:>17} {:>9} {:>11}",
        "span",
        "vert p-p",
        "horiz p-p",
        "f [Hz]",
        "major",
        "minor",
        "tilt",
        "sense",
        "state",
        "growth"
    );
    println!(
        "{:>4} {:>10} {:>10} {:>9} {:>9} {:>9} {:>8} {:>17} {:>9} {:>11}",
        "", "[m]", "[m]", "", "[m]", "[m]", "[deg]", "(looking +x)", "", "[1/s]"
    );
    let spans = s.max_tension_per_span.len();
    for (k, m) in s.monitors.iter().enumerate() {
        let label = row_label(k, spans, &m.label);
        match &m.metrics {
            Some(o) => println!(
                "{:>4} {:>10.4} {:>10.4} {:>9.4} {:>9.4} {:>9.4} {:>8.2} {:>17} {:>9} {:>11.4e}{label}",
                m.span,
                o.vertical_peak_to_peak,
                o.horizontal_peak_to_peak,
                o.frequency,
                o.ellipse.major,
                o.ellipse.minor,
                o.ellipse.tilt_deg,
                format!("{:?}", o.ellipse.sense).to_lowercase(),
                format!("{:?}", o.state).to_lowercase(),
                o.growth_rate
            ),
            None => println!("{:>4}   no oscillation over the record{label}", m.span),
        }
    }
    print_monitor_twist(s);
    print_envelopes(s);
    match (s.max_tension_ratio, s.rated_strength) {
        (Some(ratio), Some(rts)) => println!(
            "max tension {:.1} N ({:.1} % of the rated strength {rts} N)",
            s.max_tension,
            100.0 * ratio
        ),
        _ => println!("max tension {:.1} N", s.max_tension),
    }
    print_min_tension(s);
    print_validity(&s.validity);
    print_reactions(&s.supports);
}

/// The support reactions' table: static, largest |R| over the run and
/// over the settled orbit, and each component's range (N).
pub(super) fn print_reactions(supports: &[ReactionSummary]) {
    println!();
    println!(
        "{:>7} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>21} {:>21} {:>21}",
        "support",
        "kind",
        "static Rx",
        "static Ry",
        "static Rz",
        "max |R|",
        "settled",
        "Rx min..max",
        "Ry min..max",
        "Rz min..max"
    );
    println!(
        "{:>7} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>21} {:>21} {:>21}",
        "", "", "[N]", "[N]", "[N]", "[N]", "[N]", "[N]", "[N]", "[N]"
    );
    for r in supports {
        let range = |c: usize| format!("{:.1}..{:.1}", r.run.min[c], r.run.max[c]);
        let settled = r
            .settled
            .as_ref()
            .map_or("-".into(), |p| format!("{:.1}", p.peaks.max_magnitude));
        println!(
            "{:>7} {:>10} {:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>10} {:>21} {:>21} {:>21}",
            r.index,
            r.kind,
            r.static_reaction[0],
            r.static_reaction[1],
            r.static_reaction[2],
            r.run.max_magnitude,
            settled,
            range(0),
            range(1),
            range(2)
        );
    }
    if let Some(p) = supports.iter().find_map(|r| r.settled.as_ref()) {
        println!(
            "(max |R| over the whole run, settled over the orbit's last {METRIC_CYCLES} cycles from t = {:.2} s)",
            p.from
        );
    }
}

/// With torsion, each monitor's twist over its orbit's cycles, in degrees.
fn print_monitor_twist(s: &RunSummary) {
    if s.monitors.iter().all(|m| m.twist.is_none()) {
        return;
    }
    println!();
    println!(
        "twist at the monitors (phase: lag of the twist behind the vertical displacement at the orbit's frequency)"
    );
    println!("{:>4} {:>12} {:>11}", "span", "twist p-p", "phase");
    println!("{:>4} {:>12} {:>11}", "", "[deg]", "[deg]");
    let spans = s.max_tension_per_span.len();
    for (k, m) in s.monitors.iter().enumerate() {
        let label = row_label(k, spans, &m.label);
        match &m.twist {
            Some(t) => println!(
                "{:>4} {:>12.4} {:>11}{label}",
                m.span,
                t.twist_peak_to_peak.to_degrees(),
                t.twist_phase_deg.map_or("-".into(), |p| format!("{p:.2}"))
            ),
            None => println!(
                "{:>4}   no twist oscillation over the record{label}",
                m.span
            ),
        }
    }
}

/// Every node's motion, span by span: what a mid-span monitor misses (a
/// span galloping in two loops is still at mid-span).
fn print_envelopes(s: &RunSummary) {
    println!();
    if s.spans.iter().any(|e| e.last.is_some()) {
        println!(
            "span envelope: peak-to-peak over t = {:.2} .. {:.2} s, largest displacements over the whole run",
            s.envelope_from, s.time
        );
    } else {
        println!(
            "span envelope: the run stopped before its last window (from t = {:.2} s); largest displacements up to t = {:.2} s",
            s.envelope_from, s.time
        );
    }
    let header = [
        "span",
        "vert p-p",
        "at x",
        "horiz p-p",
        "at x",
        "loops",
        "up",
        "down",
        "downwind",
        "upwind",
    ];
    let units = [
        "", "[m]", "[m]", "[m]", "[m]", "", "[m]", "[m]", "[m]", "[m]",
    ];
    for row in [header, units] {
        println!(
            "{:>4} {:>10} {:>9} {:>10} {:>9} {:>6} {:>9} {:>9} {:>9} {:>9}",
            row[0], row[1], row[2], row[3], row[4], row[5], row[6], row[7], row[8], row[9]
        );
    }
    for e in &s.spans {
        let at = |x: Option<f64>| x.map_or("-".into(), |x| format!("{x:.2}"));
        let window = match &e.last {
            Some(w) => format!(
                "{:>10.4} {:>9} {:>10.4} {:>9} {:>6}",
                w.vertical_peak_to_peak,
                at(w.vertical_at),
                w.horizontal_peak_to_peak,
                at(w.horizontal_at),
                w.loops
            ),
            // The run stopped before its last window.
            None => format!("{:>10} {:>9} {:>10} {:>9} {:>6}", "-", "-", "-", "-", "-"),
        };
        println!(
            "{:>4} {window} {:>9.4} {:>9.4} {:>9.4} {:>9.4}",
            e.span, e.max_up, e.max_down, e.max_downwind, e.max_upwind
        );
    }
    print_twist_envelopes(s);
    println!("(at x: along the line from the span's left support)");
}

/// With torsion, each span's largest twist, in degrees.
fn print_twist_envelopes(s: &RunSummary) {
    if s.spans.iter().all(|e| e.twist.is_none()) {
        return;
    }
    println!(
        "{:>4} {:>14} {:>9} {:>14}",
        "span", "max |twist|", "at x", "twist p-p"
    );
    println!("{:>4} {:>14} {:>9} {:>14}", "", "[deg]", "[m]", "[deg]");
    for e in &s.spans {
        let Some(t) = &e.twist else { continue };
        let p2p = t
            .twist_peak_to_peak
            .map_or("-".into(), |p| format!("{:.4}", p.to_degrees()));
        println!(
            "{:>4} {:>14.4} {:>9.2} {:>14}",
            e.span,
            t.max_twist.to_degrees(),
            t.max_twist_at,
            p2p
        );
    }
}

/// One line: whether the run stayed in the linear model's range, and the
/// guards it tripped (the warnings on stderr say where and when).
fn print_validity(v: &crate::validity::Validity) {
    if v.valid {
        println!("validity: within the linear model's range (docs/validity.md)");
    } else {
        let names: Vec<&str> = v.tripped.iter().map(|g| g.name()).collect();
        println!(
            "validity: OUTSIDE the linear model's range: {} (warnings on stderr; docs/validity.md)",
            names.join(", ")
        );
    }
}

/// The least tension and the slack element-steps, one line.
fn print_min_tension(s: &RunSummary) {
    let slack: usize = s.slack_per_span.iter().sum();
    let per_span = if slack == 0 {
        String::new()
    } else {
        let spans: Vec<String> = (s.slack_per_span.iter().enumerate())
            .filter(|(_, &n)| n > 0)
            .map(|(j, n)| format!("span {}: {n}", j + 1))
            .collect();
        format!(" ({})", spans.join(", "))
    };
    println!(
        "min tension {:.1} N; slack element-steps (tension <= 0) {slack}{per_span}",
        s.min_tension
    );
}

/// A warning on stderr for every span whose largest tension of the run
/// exceeds the conductor's rated strength.
fn warn_above_rated_strength(s: &RunSummary) {
    let Some(rts) = s.rated_strength else { return };
    for (j, &t) in s.max_tension_per_span.iter().enumerate() {
        if t > rts {
            eprintln!(
                "gallop: warning: span {}: the largest tension of the run {t:.1} N exceeds \
                 the rated strength {rts} N",
                j + 1
            );
        }
    }
}

/// Prints the summary `s` (JSON or tables) and its warnings.
fn report(s: &RunSummary, json: bool) -> Result<()> {
    warn_above_rated_strength(s);
    for line in &s.validity.warnings {
        eprintln!("gallop: warning: {line}");
    }
    if json {
        let text = serde_json::to_string_pretty(s).map_err(OutputError::from)?;
        println!("{text}");
    } else {
        print_table(s);
        if let Some(report) = &s.starts {
            super::starts::print(report);
        }
    }
    Ok(())
}

/// The summary of `transient`'s run that gave `o`, reaching `time` (s).
fn summarise(
    transient: &Transient,
    o: &Outcome,
    time: f64,
    failure: &Option<String>,
    starts: &Option<crate::transient::StartsReport>,
) -> RunSummary {
    let rated_strength = transient.section.conductor.rated_strength;
    RunSummary {
        title: transient.section.title.clone(),
        monitors: o.summaries(),
        spans: o.envelope.spans(),
        envelope_from: o.envelope.window_start(),
        max_tension: o.max_tension(),
        max_tension_per_span: o.max_tension.clone(),
        max_tension_ratio: rated_strength.map(|r| o.max_tension() / r),
        rated_strength,
        min_tension: o.min_tension(),
        min_tension_per_span: o.min_tension_per_span(),
        slack_per_span: o.slack_per_span(),
        supports: o.reactions.clone(),
        steps: o.steps,
        dt: transient.dt,
        dt_choice: transient.step_choice,
        free_vibration: transient.loads.is_empty(),
        scheme: transient.solver.scheme.name(),
        load_passes_per_step: o
            .load_passes
            .filter(|_| o.steps > 0)
            .map(|p| p as f64 / o.steps as f64),
        aero_load: o.load_passes.map(|_| match transient.solver.load {
            LoadCoupling::Implicit { .. } => "implicit",
            LoadCoupling::Explicit => "explicit",
        }),
        load_tolerance: o.load_passes.and(match transient.solver.load {
            LoadCoupling::Implicit { tolerance } => Some(tolerance),
            LoadCoupling::Explicit => None,
        }),
        time,
        complete: failure.is_none(),
        failure: failure.clone(),
        metric_cycles: METRIC_CYCLES,
        validity: o.validity.clone(),
        starts: starts.clone(),
    }
}

/// Where a `gallop run` writes, checked before any work starts.
pub(super) struct Targets<'a> {
    /// The case file, recorded in the result file.
    pub case: &'a Path,
    /// The HDF5 result file: `--out`, `[output] file`, or the plots'
    /// temporary source.
    pub out: Option<PathBuf>,
    pub csv: Option<&'a Path>,
    plot: Option<&'a Path>,
    meshio: bool,
    json: bool,
}

impl<'a> Targets<'a> {
    /// The paths of `args` for `section`, checked writable.
    ///
    /// # Errors
    /// [`Error::OutputPath`] or [`Error::Usage`] naming the option.
    fn of(args: &'a RunArgs, section: &Section) -> Result<Self> {
        let out = super::output_paths(
            args.out
                .clone()
                .or_else(|| section.output_file.as_ref().map(PathBuf::from)),
            args.plot.as_deref(),
            &args.case,
        )?;
        if let Some(dir) = &args.csv {
            crate::output::check_output_dir(dir, "--csv")?;
        }
        let kept = out.as_deref().filter(|p| {
            args.plot
                .as_deref()
                .is_none_or(|dir| *p != dir.join(super::PLOT_SOURCE))
        });
        if args.meshio && kept.is_none() {
            return Err(Error::Usage(
                "--meshio copies the results file: give --out FILE.h5 (or `[output] file`)".into(),
            ));
        }
        Ok(Self {
            case: &args.case,
            out,
            csv: args.csv.as_deref(),
            plot: args.plot.as_deref(),
            meshio: args.meshio,
            json: args.json,
        })
    }

    /// After the run, before its report: the meshio copy of a `finished`
    /// result file.
    ///
    /// # Errors
    /// [`Error::Output`] for a file that cannot be written.
    pub(super) fn copy_meshio(&self, finished: bool) -> Result<()> {
        if let (true, true, Some(path)) = (finished, self.meshio, &self.out) {
            let (h5, xdmf) = output::hdf5::write_meshio_series(path)?;
            if !self.json {
                println!("wrote {} and {}", h5.display(), xdmf.display());
            }
        }
        Ok(())
    }

    /// After the report: the plots of a `complete` run (an incomplete one
    /// removes the old ones), the plots' temporary source removed.
    ///
    /// # Errors
    /// [`Error::Output`] for a file that cannot be written or removed.
    pub(super) fn plot(&self, complete: bool) -> Result<()> {
        match (self.plot, &self.out, complete) {
            (Some(dir), Some(path), true) => {
                for p in output::plot::standard_set(path, dir)? {
                    if !self.json {
                        println!("wrote {}", p.display());
                    }
                }
            }
            // The plots of an earlier run there no longer match results.h5.
            (Some(dir), _, false) => output::plot::remove_standard_set(dir)?,
            _ => {}
        }
        super::remove_plot_source(self.out.as_deref(), self.plot)
    }
}

/// Runs `gallop run`.
pub fn run(args: RunArgs) -> Result<()> {
    let section = Section::from_file(&args.case)?;
    super::resources::check(&section, super::resources::Work::Run)?;
    let nonlinear = section.solver.as_ref().map(|s| s.geometry) == Some(Geometry::Nonlinear);
    let targets = Targets::of(&args, &section)?;
    if nonlinear {
        let quiet = args.quiet || args.json;
        return super::run_nonlinear::run(section, &targets, (args.json, quiet), args.starts);
    }
    let Simulated {
        transient,
        summary,
        failure,
        stopped_by_user,
        reached,
        finished,
        starts,
    } = simulate(
        prepare(section, args.starts, args.quiet || args.json)?,
        RunOptions {
            case: &args.case,
            out: targets.out.as_deref(),
            csv: targets.csv,
            quiet: args.quiet || args.json,
        },
        &mut crate::transient::Discard,
    )?;
    let complete = failure.is_none();
    targets.copy_meshio(finished)?;
    if let Some(s) = &summary {
        report(s, args.json)?;
    }
    targets.plot(complete)?;
    let failure = failure.or_else(|| starts.as_ref().and_then(super::starts::failure));
    match failure {
        None => Ok(()),
        Some(_) if stopped_by_user => Err(Error::Interrupted(format!(
            "stopped at t = {:.2} of {} s{}",
            reached,
            transient.solver.duration,
            if targets.out.is_some() || args.csv.is_some() {
                "; results written so far are marked incomplete"
            } else {
                ""
            }
        ))),
        Some(reason) => Err(Error::RunFailed(reason)),
    }
}

/// The suffix of monitor row `k` of a table whose first `spans` rows are
/// the mid-spans, one per span: empty for those, the `[[monitor]]`'s label
/// for the others.
fn row_label(k: usize, spans: usize, label: &str) -> String {
    if k < spans {
        String::new()
    } else {
        format!("  {label}")
    }
}
