//! The report of `gallop run` on a section: its JSON summary
//! ([`RunSummary`]) and its tables.

use crate::error::OutputError;
use crate::error::Result;
use crate::integrate::newmark::LoadCoupling;
use crate::transient::{Outcome, ReactionSummary, SpanEnvelope, Transient, METRIC_CYCLES};
use serde::Serialize;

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

impl RunSummary {
    /// `(steps, max_tension N, time s)`, the result file's attributes of
    /// `/transient`.
    pub(super) fn attributes(&self) -> [f64; 3] {
        [self.steps as f64, self.max_tension, self.time]
    }
}

/// How a left-out `[solver] dt` was chosen, in one line.
pub(super) fn step_choice_line(c: &crate::transient::StepChoice) -> String {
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
pub(super) fn print_validity(v: &crate::validity::Validity) {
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
pub(super) fn report(s: &RunSummary, json: bool) -> Result<()> {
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
pub(super) fn summarise(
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
