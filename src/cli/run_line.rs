//! `gallop run` on a line of several wires (`[[phase]]` tables, issue 23):
//! the whole line's transient ([`Transient::prepare_line`]), each wire's
//! mid-span orbits, envelopes, tensions and support reactions, and the
//! clearances over the run ([`crate::transient::clearance`]).

use super::run_report::{print_reactions, print_validity, step_choice_line};
use crate::error::{Error, OutputError, Result};
use crate::model::line::{Line, WireKind};
use crate::transient::{
    MonitorSummary, Outcome, ReactionSummary, RunClearance, Sink, SpanEnvelope, StepChoice,
    Transient, METRIC_CYCLES,
};
use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};

/// The sink of a line's run: result files are not yet written for a line,
/// so it only watches the stop flag ([`super::interrupt::stop_flag`]).
struct StopFlag(&'static AtomicBool);

impl Sink for StopFlag {
    fn sample(&mut self, t: f64, _: &[f64], _: &[f64], _: &[f64]) -> Result<()> {
        if self.0.load(Ordering::Relaxed) {
            // As a section's run says it (no result files to mark).
            return Err(Error::Interrupted(format!("stopped at t = {t:.2} s")));
        }
        Ok(())
    }
}

/// One wire's part of a line's run summary; spans and supports numbered
/// along the wire (1-based), as in its own section.
#[derive(Debug, Serialize)]
struct WireRun {
    name: String,
    kind: WireKind,
    /// Its mid-span monitors, span order.
    monitors: Vec<MonitorSummary>,
    /// Per span, the envelope of all its nodes' motion.
    spans: Vec<SpanEnvelope>,
    /// N, per span, the largest end tension reached.
    max_tension_per_span: Vec<f64>,
    /// N, per span, the least element tension reached.
    min_tension_per_span: Vec<f64>,
    /// Per span, element-samples at or below zero tension.
    slack_per_span: Vec<usize>,
    /// Per support of the wire, its reaction's extremes (N, force on the
    /// support).
    supports: Vec<ReactionSummary>,
}

/// What `gallop run --json` prints for a line.
#[derive(Debug, Serialize)]
struct LineRunSummary {
    title: String,
    phases: Vec<WireRun>,
    /// Per span, the least clearance over the run of every pair of phases,
    /// every phase to every shield wire and every phase to the ground, when
    /// and where, against `[clearance]` (docs/phases.md).
    clearances: Vec<RunClearance>,
    steps: usize,
    /// s.
    dt: f64,
    dt_choice: Option<StepChoice>,
    free_vibration: bool,
    scheme: &'static str,
    /// s, simulated time reached.
    time: f64,
    complete: bool,
    failure: Option<String>,
    metric_cycles: usize,
    /// Where the run left the range of the linear model; its `spans` and
    /// `strings` numbered along the line, wire after wire (its warnings
    /// name the wire).
    validity: crate::validity::Validity,
}

/// The options of `gallop run` a line takes.
pub(super) struct LineRunArgs {
    pub json: bool,
    pub quiet: bool,
}

/// Runs `gallop run` on `line`.
///
/// # Errors
/// Its set-up's errors; [`Error::RunFailed`] if the run stopped early.
pub(super) fn run(line: &Line, args: LineRunArgs) -> Result<()> {
    for w in &line.wires {
        super::resources::check(&w.section, super::resources::Work::Run)?;
    }
    let states = super::static_cmd::solve_line(line)?;
    let mut transient = Transient::prepare_line(line, states)?;
    transient.bounded_monitors();
    let mut stepper = transient.stepper()?;
    let mut sink = StopFlag(super::interrupt::stop_flag());
    let quiet = args.quiet || args.json;
    let progress =
        super::progress::Progress::simulated(transient.solver.duration, "gallop run", quiet);
    let result = transient.run_with(&mut stepper, &mut sink, |t| progress.set_time(t));
    progress.finish();
    let outcome = result?;
    let failure = outcome.failure.as_ref().map(|e| e.to_string());
    let summary = summarise(line, &transient, &outcome, failure);
    report(&summary, args.json)?;
    match summary.failure {
        None => Ok(()),
        Some(reason) => Err(Error::RunFailed(reason)),
    }
}

/// The summary of `transient`'s run of `line` that gave `o`.
fn summarise(
    line: &Line,
    transient: &Transient,
    o: &Outcome,
    failure: Option<String>,
) -> LineRunSummary {
    let mesh = &transient.model.mesh;
    let monitors = o.summaries();
    let spans = o.envelope.spans();
    let mut supports = o.reactions.iter();
    let phases = (line.wires.iter().enumerate())
        .map(|(w, wire)| {
            let own = mesh.line(w).spans.clone();
            let first = own.start;
            let local = |span: usize| span - first;
            let count = wire.section.supports.len();
            WireRun {
                name: wire.name.clone(),
                kind: wire.kind,
                monitors: (monitors.iter())
                    .filter(|m| own.contains(&(m.span - 1)))
                    .map(|m| MonitorSummary {
                        span: local(m.span),
                        ..m.clone()
                    })
                    .collect(),
                spans: (spans.iter())
                    .filter(|e| own.contains(&(e.span - 1)))
                    .map(|e| SpanEnvelope {
                        span: local(e.span),
                        ..*e
                    })
                    .collect(),
                max_tension_per_span: o.max_tension[own.clone()].to_vec(),
                min_tension_per_span: o.min_tension_per_span()[own.clone()].to_vec(),
                slack_per_span: o.slack_per_span()[own.clone()].to_vec(),
                supports: (supports.by_ref().take(count).enumerate())
                    .map(|(i, r)| ReactionSummary {
                        index: i + 1,
                        ..r.clone()
                    })
                    .collect(),
            }
        })
        .collect();
    let names: Vec<&str> = line.wires.iter().map(|w| w.name.as_str()).collect();
    let spans = mesh.line(0).spans.len();
    let mut validity = o.validity.clone();
    for warning in &mut validity.warnings {
        *warning = on_wire(warning, &names, spans);
    }
    let time = (o.monitors.first())
        .and_then(|m| m.time.last().copied())
        .unwrap_or(0.0);
    LineRunSummary {
        title: line.title.clone(),
        phases,
        clearances: o.clearances.clone(),
        steps: o.steps,
        dt: transient.dt,
        dt_choice: transient.step_choice,
        free_vibration: transient.loads.is_empty(),
        scheme: transient.solver.scheme.name(),
        time,
        complete: failure.is_none(),
        failure,
        metric_cycles: METRIC_CYCLES,
        validity,
    }
}

/// `warning` of the line's validity guards (`span 7: …`, `support 4: …`,
/// numbered along the line) with its span or support named on its wire
/// (`wire \`shield\` span 1: …`): `names` the wires, `spans` per wire.
fn on_wire(warning: &str, names: &[&str], spans: usize) -> String {
    for (word, per) in [("span ", spans), ("support ", spans + 1)] {
        let Some((number, rest)) = warning.strip_prefix(word).and_then(|w| w.split_once(':'))
        else {
            continue;
        };
        if let Ok(g) = number.parse::<usize>() {
            let (w, local) = ((g - 1) / per, (g - 1) % per + 1);
            return format!("wire `{}` {word}{local}:{rest}", names[w]);
        }
    }
    warning.to_string()
}

/// Prints `s` (JSON or tables) and its warnings.
fn report(s: &LineRunSummary, json: bool) -> Result<()> {
    for line in &s.validity.warnings {
        eprintln!("gallop: warning: {line}");
    }
    for c in s.clearances.iter().filter(|c| c.least.pass == Some(false)) {
        let c = (&c.least, c.time);
        eprintln!(
            "gallop: warning: span {}: the clearance from {} to {} came down to {:.3} m at x = {:.3} m, \
             t = {:.3} s, below the required {:.3} m ([clearance] {})",
            c.0.span,
            c.0.from,
            c.0.to,
            c.0.distance,
            c.0.from_at[0],
            c.1,
            c.0.required.unwrap_or_default(),
            c.0.check.name()
        );
    }
    if json {
        let text = serde_json::to_string_pretty(s).map_err(OutputError::from)?;
        println!("{text}");
        return Ok(());
    }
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
    print_orbits(s);
    print_clearances(&s.clearances);
    print_validity(&s.validity);
    for w in &s.phases {
        println!();
        println!("support reactions of {}", w.name);
        print_reactions(&w.supports);
    }
    Ok(())
}

/// Every wire's mid-span orbits, vertical envelope and tensions, one row
/// per wire and span.
fn print_orbits(s: &LineRunSummary) {
    let header = [
        "wire",
        "span",
        "vert p-p",
        "horiz p-p",
        "f",
        "state",
        "env p-p",
        "max T",
        "min T",
    ];
    let units = ["", "", "[m]", "[m]", "[Hz]", "", "[m]", "[N]", "[N]"];
    for row in [header, units] {
        println!(
            "{:>8} {:>4} {:>10} {:>10} {:>9} {:>9} {:>10} {:>11} {:>11}",
            row[0], row[1], row[2], row[3], row[4], row[5], row[6], row[7], row[8]
        );
    }
    for w in &s.phases {
        for (j, m) in w.monitors.iter().enumerate() {
            let orbit = match &m.metrics {
                Some(o) => format!(
                    "{:>10.4} {:>10.4} {:>9.4} {:>9}",
                    o.vertical_peak_to_peak,
                    o.horizontal_peak_to_peak,
                    o.frequency,
                    format!("{:?}", o.state).to_lowercase()
                ),
                None => format!("{:>10} {:>10} {:>9} {:>9}", "-", "-", "-", "still"),
            };
            let envelope = (w.spans.get(j).and_then(|e| e.last.as_ref()))
                .map_or("-".into(), |e| format!("{:.4}", e.vertical_peak_to_peak));
            println!(
                "{:>8} {:>4} {orbit} {:>10} {:>11.1} {:>11.1}",
                w.name, m.span, envelope, w.max_tension_per_span[j], w.min_tension_per_span[j]
            );
        }
    }
    println!(
        "(orbit at mid-span over its last {} cycles; env p-p: the largest vertical peak-to-peak \
         of any node of the span over the last window)",
        s.metric_cycles
    );
}

/// The least clearances of the run, with when and where.
fn print_clearances(rows: &[RunClearance]) {
    if rows.is_empty() {
        return;
    }
    println!();
    println!("clearances over the run (least distance at the output samples, on the mesh's nodes)");
    println!(
        "{:>15} {:>8} {:>8} {:>4} {:>13} {:>9} {:>9} {:>9} {:>9} {:>9} {:>6}",
        "check",
        "from",
        "to",
        "span",
        "distance [m]",
        "t [s]",
        "x [m]",
        "y [m]",
        "z [m]",
        "need [m]",
        "check"
    );
    for r in rows {
        let c = &r.least;
        let (need, check) = super::clearance_verdict(c.required, c.pass);
        println!(
            "{:>15} {:>8} {:>8} {:>4} {:>13.3} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>9} {:>6}",
            c.check.name(),
            c.from,
            c.to,
            c.span,
            c.distance,
            r.time,
            c.from_at[0],
            c.from_at[1],
            c.from_at[2],
            need,
            check
        );
    }
    println!("(x, y, z: the first wire's point at that time; to the ground: in the (x, z) plane)");
}
