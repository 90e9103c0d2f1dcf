//! `--starts K` of `gallop run` and `gallop sweep`: K runs of the case from
//! different initial shapes, their orbits side by side and the worst one.

use super::progress::Progress;
use crate::error::{Error, Result};
use crate::transient::{Start, StartSummary, StartsReport, Transient};

/// The first `k` starts of `transient`.
///
/// # Errors
/// [`Error::Usage`] if the case has fewer.
pub(super) fn choose(transient: &Transient, k: u32) -> Result<Vec<Start>> {
    let all = transient.starts();
    if k == 0 || k as usize > all.len() {
        return Err(Error::Usage(format!(
            "--starts {k}: this case has 1 to {} starts (the half sine and its {} computed modes)",
            all.len(),
            all.len() - 1
        )));
    }
    Ok(all[..k as usize].to_vec())
}

/// Runs the first `k` starts of `transient` in parallel and compares them;
/// then makes `transient` the worst start's run.
///
/// # Errors
/// As [`choose`] and [`Transient::run_starts`].
pub(super) fn run(transient: &mut Transient, k: u32, quiet: bool) -> Result<StartsReport> {
    compare(transient, k, quiet, |transient, starts, done| {
        let outcomes = transient.run_starts(starts, true, done)?;
        Ok((starts.iter().zip(&outcomes).enumerate())
            .map(|(i, (&start, outcome))| StartSummary::new(transient, i, start, outcome))
            .collect())
    })
}

/// [`run`] in the nonlinear geometry (`crate::nonlinear::starts`).
///
/// # Errors
/// As [`choose`] and [`crate::nonlinear::starts::run_starts`].
pub(super) fn run_nonlinear(
    transient: &mut Transient,
    k: u32,
    quiet: bool,
) -> Result<StartsReport> {
    let stop = super::interrupt::stop_flag();
    compare(transient, k, quiet, |transient, starts, done| {
        crate::nonlinear::starts::run_starts(transient, starts, stop, done)
    })
}

/// The first `k` starts of `transient`, summarised by `summaries` (which
/// calls its last argument after each start), compared; `transient` is
/// then the worst start's run.
fn compare(
    transient: &mut Transient,
    k: u32,
    quiet: bool,
    summaries: impl FnOnce(&Transient, &[Start], &(dyn Fn() + Sync)) -> Result<Vec<StartSummary>>,
) -> Result<StartsReport> {
    let starts = choose(transient, k)?;
    // Each start on one thread, faer's kernels too: the starts then give the
    // same bits in parallel as one by one, and the worst start's run with
    // its result files repeats its start exactly.
    faer::set_global_parallelism(faer::Par::Seq);
    let progress = Progress::new(starts.len() as u64, "gallop run --starts", quiet);
    let summaries = summaries(transient, &starts, &|| progress.inc(1));
    progress.finish();
    let report = StartsReport::new(summaries?);
    *transient = transient.from_start(starts[report.worst_start - 1]);
    Ok(report)
}

/// The table of the starts.
pub(super) fn print(report: &StartsReport) {
    println!();
    println!(
        "{} starts (the table above is start {}'s, the worst):",
        report.starts.len(),
        report.worst_start
    );
    println!(
        "{:>5}  {:<34} {:>4} {:>10} {:>5} {:>9} {:>9} {:>11} {:>12}",
        "start",
        "initial shape",
        "span",
        "vert p-p",
        "loops",
        "f [Hz]",
        "state",
        "growth",
        "max tension"
    );
    println!(
        "{:>5}  {:<34} {:>4} {:>10} {:>5} {:>9} {:>9} {:>11} {:>12}",
        "", "", "", "[m]", "", "", "", "[1/s]", "[N]"
    );
    for s in &report.starts {
        let dash = || "-".to_string();
        let orbit = s.orbit.as_ref().and_then(|m| m.metrics);
        println!(
            "{:>5}  {:<34} {:>4} {:>10} {:>5} {:>9} {:>9} {:>11} {:>12.1}{}",
            s.index,
            s.shape,
            s.span.map_or_else(dash, |j| j.to_string()),
            s.vertical_peak_to_peak
                .map_or_else(dash, |p| format!("{p:.4}")),
            s.loops.map_or_else(dash, |l| l.to_string()),
            orbit.map_or_else(dash, |o| format!("{:.4}", o.frequency)),
            orbit.map_or_else(dash, |o| o.state.name().to_string()),
            orbit.map_or_else(dash, |o| format!("{:.4e}", o.growth_rate)),
            s.max_tension,
            s.failure
                .as_ref()
                .map_or(String::new(), |f| format!("  stopped: {f}"))
        );
    }
    println!("(span, vert p-p, loops: the span envelope with the largest peak-to-peak; f, state, growth: the largest mid-span orbit)");
    match &report.sensitivity {
        Some(why) => println!("sensitive: {why}"),
        None => println!("robust: the starts agree within 20 % in amplitude and in their loops"),
    }
}

/// The failure of the first start that stopped early, as the command's.
pub(super) fn failure(report: &StartsReport) -> Option<String> {
    (report.starts.iter()).find_map(|s| {
        s.failure
            .as_ref()
            .map(|f| format!("start {} ({}): {f}", s.index, s.shape))
    })
}
