//! `gallop run`: the galloping transient of a section, its mid-span (and
//! `[[monitor]]`) orbits and their metrics, the support reactions; result
//! files on request ([`super::run_files`]), the report
//! ([`super::run_report`]). A case with `[[phase]]` tables runs the whole
//! line ([`super::run_line`]).

use super::run_files::Both;
pub(super) use super::run_files::Files;
pub(super) use super::run_report::print_reactions;
pub use super::run_report::RunSummary;
use super::run_report::{report, summarise};
use crate::error::{Error, Result};
use crate::model::solver::Geometry;
use crate::model::Section;
use crate::output;
use crate::transient::{Outcome, Sink, Transient};
use std::path::{Path, PathBuf};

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
    let finished = files.close(
        summary.as_ref().map(|s| (s, s.attributes())),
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
    let line = crate::model::line::Line::from_file(&args.case)?;
    if line.multi && line.bundle.is_none() {
        return run_line(&args, &line);
    }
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

/// `gallop run` on a line of several wires: the options it does not take
/// yet refused, naming them.
fn run_line(args: &RunArgs, line: &crate::model::line::Line) -> Result<()> {
    for (option, given) in [
        ("--csv", args.csv.is_some()),
        ("--out", args.out.is_some()),
        ("--plot", args.plot.is_some()),
        ("--meshio", args.meshio),
        ("--starts", args.starts.is_some()),
    ] {
        if given {
            return Err(Error::Usage(format!(
                "{option} is not yet available on a line of several wires ([[phase]] tables)"
            )));
        }
    }
    if line.wires[0].section.output_file.is_some() {
        return Err(crate::error::CaseError::Invalid {
            path: line.wires[0].section.label.clone(),
            key: "output.file".into(),
            reason: "result files are not yet written for a line of several wires \
                     ([[phase]] tables)"
                .into(),
        }
        .into());
    }
    let options = super::run_line::LineRunArgs {
        json: args.json,
        quiet: args.quiet,
    };
    super::run_line::run(line, options)
}
