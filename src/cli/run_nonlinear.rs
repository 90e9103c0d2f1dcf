//! `gallop run` with `[solver] geometry = "nonlinear"`: the run and its
//! summary (table or `--json`).

use crate::error::{Error, Result};
use crate::model::Section;
use crate::nonlinear::newmark::Rule;
use crate::nonlinear::run::Outcome;
use crate::transient::Transient;

/// Runs `section` in the nonlinear geometry and prints its summary.
pub fn run(section: Section, json: bool) -> Result<()> {
    let transient = Transient::prepare(section)?;
    let outcome = crate::nonlinear::run::run(&transient, super::interrupt::stop_flag())?;
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&outcome).map_err(crate::error::OutputError::from)?
        );
    } else {
        print_table(&transient, &outcome);
    }
    if outcome.steps < transient.steps() {
        return Err(Error::Interrupted(format!(
            "stopped at t = {:.2} of {} s",
            outcome.steps as f64 * outcome.dt,
            transient.solver.duration
        )));
    }
    Ok(())
}

fn print_table(transient: &Transient, o: &Outcome) {
    println!(
        "{}: nonlinear geometry, {}, dt = {} s, {} steps (Newton: at most {} iterations a step)",
        transient.section.title,
        Rule::of(transient.solver.scheme).map_or("", Rule::describe),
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
    super::run_cmd::print_reactions(&o.supports);
}
