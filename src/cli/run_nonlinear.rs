//! `gallop run` with `[solver] geometry = "nonlinear"`: the run, its result
//! files (through the linear run's writers) and its summary (table or
//! `--json`).

use super::run_cmd::{Files, Targets};
use crate::error::{Error, Result};
use crate::model::solver::Scheme;
use crate::model::Section;
use crate::nonlinear::newmark::Rule;
use crate::nonlinear::run::Outcome;
use crate::transient::{StartsReport, Transient, METRIC_CYCLES};

/// Runs `section` in the nonlinear geometry, writes the result files of
/// `targets` and prints its summary (`json`: as JSON; `quiet`: no progress
/// bar). With `starts` = K, first the K starts side by side
/// (`cli::starts`); the run with its files and summary is then the worst
/// start's, and the table or JSON adds the starts' comparison, as in the
/// linear geometry.
pub(super) fn run(
    section: Section,
    targets: &Targets,
    (json, quiet): (bool, bool),
    starts: Option<u32>,
) -> Result<()> {
    let mut transient = Transient::prepare(section)?;
    // The monitors keep the latest cycles only, as the linear run's: the
    // full histories go to the result files. Before the starts, so that
    // the worst start's run repeats its start.
    transient.bounded_monitors();
    let starts =
        (starts.map(|k| super::starts::run_nonlinear(&mut transient, k, quiet))).transpose()?;
    let files = (targets.csv, targets.out.as_deref());
    let mut files = Files::open(&transient, targets.case, files, true)?;
    let stop = super::interrupt::stop_flag();
    let result = crate::nonlinear::run::run_into(&transient, stop, &mut files);
    let interrupted = (result.as_ref()).is_ok_and(|o| o.steps < transient.steps());
    let failure = match &result {
        Err(e) => Some(e.to_string()),
        Ok(_) if interrupted => Some("interrupted".to_string()),
        Ok(_) => None,
    };
    let summary = (result.as_ref().ok()).map(|o| (o, attributes(o)));
    let finished = files.close(summary, failure.as_deref())?;
    targets.copy_meshio(finished)?;
    let outcome = match result {
        Ok(outcome) => outcome,
        Err(e) => {
            targets.plot(false)?;
            return Err(e);
        }
    };
    if json {
        let summary = Summary {
            outcome: &outcome,
            starts: starts.as_ref(),
        };
        println!(
            "{}",
            serde_json::to_string_pretty(&summary).map_err(crate::error::OutputError::from)?
        );
    } else {
        print_table(&transient, &outcome);
        if let Some(report) = &starts {
            super::starts::print(report);
        }
    }
    targets.plot(!interrupted)?;
    if interrupted {
        return Err(Error::Interrupted(format!(
            "stopped at t = {:.2} of {} s{}",
            outcome.steps as f64 * outcome.dt,
            transient.solver.duration,
            if targets.out.is_some() || targets.csv.is_some() {
                "; results written so far are marked incomplete"
            } else {
                ""
            }
        )));
    }
    match starts.as_ref().and_then(super::starts::failure) {
        Some(reason) => Err(Error::RunFailed(reason)),
        None => Ok(()),
    }
}

/// The `--json` of a nonlinear run: its outcome and, with `--starts`, the
/// starts' comparison (`starts`, `worst_start`, `sensitive`,
/// `sensitivity`), as the linear run's.
#[derive(serde::Serialize)]
struct Summary<'a> {
    #[serde(flatten)]
    outcome: &'a Outcome,
    #[serde(flatten)]
    starts: Option<&'a StartsReport>,
}

/// The result file's `(steps, max_tension N, time s)` of `o`.
fn attributes(o: &Outcome) -> [f64; 3] {
    let max_tension = (o.spans.iter()).fold(0.0, |m: f64, s| m.max(s.max_tension));
    [o.steps as f64, max_tension, o.steps as f64 * o.dt]
}

/// What steps the run, for its header.
fn scheme(transient: &Transient) -> &'static str {
    match transient.solver.scheme {
        Scheme::Rk4 => "RK4 (explicit)",
        scheme => Rule::of(scheme).map_or("", Rule::describe),
    }
}

fn print_table(transient: &Transient, o: &Outcome) {
    println!(
        "{}: nonlinear geometry, {}, dt = {} s, {} steps (Newton: at most {} iterations a step)",
        transient.section.title,
        scheme(transient),
        o.dt,
        o.steps,
        o.most_iterations
    );
    println!("span  max tension (N)  min tension (N)  slack element-steps");
    for s in &o.spans {
        println!(
            "{:>4}  {:>15.1}  {:>15.1}  {:>19}",
            s.span, s.max_tension, s.min_tension, s.slack
        );
    }
    println!();
    println!("monitor (displacement from the span's equilibrium)   horizontal y min..max (m)   vertical z min..max (m)");
    for m in &o.monitors {
        println!(
            "{:<50}   {:>25}   {:>23}",
            m.label,
            format!("{:.4}..{:.4}", m.horizontal_min, m.horizontal_max),
            format!("{:.4}..{:.4}", m.vertical_min, m.vertical_max)
        );
    }
    println!();
    println!(
        "orbit over the last {METRIC_CYCLES} cycles     vert p-p [m]  horiz p-p [m]    f [Hz]    state"
    );
    for m in &o.monitors {
        match &m.metrics {
            Some(orbit) => println!(
                "{:<34} {:>12.4} {:>14.4} {:>9.4} {:>8}",
                m.label,
                orbit.vertical_peak_to_peak,
                orbit.horizontal_peak_to_peak,
                orbit.frequency,
                format!("{:?}", orbit.state).to_lowercase()
            ),
            None => println!("{:<34} no oscillation over the record", m.label),
        }
    }
    super::run_cmd::print_reactions(&o.supports);
}
