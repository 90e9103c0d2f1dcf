//! The `gallop` command line: argument parsing and one module per command.
//! Only this layer prints; the library returns values and errors. The
//! reports `--json` prints are built by public functions of the command
//! modules (`static_cmd::report`, `modes_cmd::compute`,
//! `stability_cmd::compute`, `run_cmd::simulate`), which the Python module
//! (`python/`) calls too, so both give the same numbers.

mod assemble_cmd;
mod ellipses_cmd;
pub mod interrupt;
pub mod modes_cmd;
pub mod progress;
mod resources;
pub mod run_cmd;
mod run_files;
mod run_line;
mod run_nonlinear;
mod run_report;
pub mod stability_cmd;
mod starts;
pub mod static_cmd;
mod sweep_cmd;
mod thesis_cmd;

use crate::error::Error;
use crate::error::OutputError;
use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// Galloping of overhead transmission-line conductors: finite-element
/// statics, modes and wind-driven transients of whole line sections.
#[derive(Debug, Parser)]
#[command(name = "gallop", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

// The doc comments are clap's help text, where `[aero]` names a case table.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Static sag-tension of a section: elastic catenaries, string swings.
    ///
    /// Prints per span the horizontal tension, end reactions, mid-span sag,
    /// maximum tension, unstretched and stretched length and Irvine's λ², and
    /// per suspension support the string's swing along the line.
    Static {
        /// Case file (TOML), see docs/case-format.md.
        case: PathBuf,
        /// Print JSON (SI units) instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Linear model about the static state, written as Matrix Market files.
    ///
    /// Writes M.mtx, C.mtx, K_sparse.mtx, K_lowrank.mtx (K = K_sparse + U U^T)
    /// and dofs.csv into an existing directory; see docs/model.md.
    Assemble {
        /// Case file (TOML), see docs/case-format.md.
        case: PathBuf,
        /// Existing directory for the files.
        #[arg(long)]
        out: PathBuf,
    },
    /// Lowest natural modes: frequency, family, symmetry, span, modal mass.
    Modes {
        /// Case file (TOML), see docs/case-format.md.
        case: PathBuf,
        /// Number of modes.
        #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=100_000))]
        count: u32,
        /// Print JSON (SI units) instead of a table.
        #[arg(long)]
        json: bool,
        /// Also write the modes (frequencies, families, shapes) to this HDF5
        /// file, with an XDMF sidecar.
        #[arg(long, value_name = "FILE.h5")]
        out: Option<PathBuf>,
    },
    /// The galloping transient of a section: mid-span orbits, span envelopes, the largest tension, support reactions.
    ///
    /// Statics under the mean wind, the linear model about it, quasi-steady
    /// aerodynamics, RK4 / Newmark / HHT steps; prints the mid-span orbit of
    /// every span and of each [[monitor]] point (amplitudes, ellipse,
    /// frequency, growth), each span's envelope over all its nodes
    /// (peak-to-peak, where, loops, largest excursions), the largest
    /// tension, and per support the static and peak reaction (N, force on
    /// the support). Needs [aero], [wind] and [solver] tables.
    Run(run_cmd::RunArgs),
    /// Draws a plot from a result file: orbit, history, envelope, modes,
    /// stability or den-hartog, to PNG or SVG (by the extension of --out).
    Plot {
        /// HDF5 result file of `gallop run`, `gallop modes` or `gallop stability`.
        file: PathBuf,
        /// orbit | history | envelope | modes | stability | den-hartog
        #[arg(long)]
        what: String,
        /// Restrict orbit and history to this span (1-based).
        #[arg(long)]
        span: Option<usize>,
        /// Output image, .png or .svg.
        #[arg(long, value_name = "FILE.png|FILE.svg")]
        out: PathBuf,
    },
    /// Linear galloping stability: damping ratio of every mode against the
    /// mean wind speed (statics re-solved at each), onset speeds beside the
    /// 1-DOF Den Hartog estimate, the Den Hartog chart and, with --theta,
    /// the onset over the ice angle.
    Stability(stability_cmd::StabilityArgs),
    /// A parametric sweep: every combination of the given wind speeds, ice
    /// angles, wind incidences, damping ratios and ice thicknesses run as an
    /// independent transient (`--analysis run`) or stability scan
    /// (`--analysis stability`) on every core, into one table (CSV or HDF5)
    /// with a row per case; failed cases are rows with their reason.
    // Boxed: its axes make it the largest variant by far.
    Sweep(Box<sweep_cmd::SweepArgs>),
    /// Joins the tables of the shards (`gallop sweep --shard K/N`) of one
    /// sweep into the table of the whole sweep.
    Merge(sweep_cmd::MergeArgs),
    /// Design galloping ellipses (CIGRE, AESO, REA, Toye) of every span and
    /// phase from the static state, without a simulation; see
    /// docs/ellipses.md.
    Ellipses(ellipses_cmd::EllipsesArgs),
    /// The seed thesis's own models: the wind-tunnel rod and the 2-DOF segment.
    #[command(subcommand)]
    Thesis(thesis_cmd::ThesisCommand),
    /// Similitude factors and spring design of a wind-tunnel scale model.
    ///
    /// Thesis chapter 4 and Appendix II; without arguments, the Appendix II
    /// cases with the thesis's inconsistent numbers flagged.
    Scale(thesis_cmd::ScaleArgs),
    /// One span reduced to the thesis's 2-DOF segment: modal mass, frequency
    /// and aerodynamic damping of its fundamental horizontal and vertical
    /// modes, referred to mid-span; optionally written as a case for
    /// `gallop thesis segment --case`.
    Reduce(thesis_cmd::ReduceArgs),
}

/// Exit status for input the user must fix before anything is computed: a
/// bad option or case value, a file that cannot be read, an output path
/// that cannot be written or has an extension no writer takes.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit status for work that started and failed: no convergence, a
/// divergence, a run stopped early, a write that failed, a sweep whose every
/// case failed.
pub const EXIT_FAILED: u8 = 1;
pub use interrupt::EXIT_INTERRUPTED;

/// The exit status of every error: the one rule of the command line
/// (README, "Commands"). Every variant is named, so a new one must be
/// placed.
pub fn exit_code(e: &Error) -> u8 {
    use crate::error::IntegrateError;
    match e {
        Error::Case(_) | Error::Thesis(_) | Error::Usage(_) | Error::OutputPath(_) => {
            EXIT_BAD_INPUT
        }
        // Case values (`solver.dt`) that the model refuses before a step.
        Error::Integrate(
            IntegrateError::TimeStepTooLarge { .. } | IntegrateError::TimeStepTooCoarse { .. },
        ) => EXIT_BAD_INPUT,
        Error::Integrate(
            IntegrateError::Diverged { .. }
            | IntegrateError::NoConvergence { .. }
            | IntegrateError::Solve(_),
        )
        | Error::Solve(_)
        | Error::Output(_)
        | Error::RunFailed(_) => EXIT_FAILED,
        Error::Interrupted(_) => EXIT_INTERRUPTED,
        Error::Hinted { error, .. } => exit_code(error),
    }
}

/// Prints a warning for every implausible value of `section` (a likely
/// unit slip, a clamp below the ground, a wind above any design storm) and,
/// given its static state, of a string longer than the sag. Called once
/// the solve succeeded; a failed one carries them as its likely cause.
/// The required distance and the verdict of a clearance, as the tables
/// print them ("-" when `[clearance]` gives no requirement).
fn clearance_verdict(required: Option<f64>, pass: Option<bool>) -> (String, &'static str) {
    match (required, pass) {
        (Some(r), Some(p)) => (format!("{r:.3}"), if p { "pass" } else { "FAIL" }),
        _ => ("-".to_string(), "-"),
    }
}

/// What joins a line's wires, as the tables' headers say it: the count
/// ("4 bundle spacers") and the joints' name.
fn line_joints(line: &crate::model::line::Line) -> (String, &'static str) {
    match &line.bundle {
        Some(b) => (
            format!("{} bundle spacers", b.spacers.len()),
            "the bundle's spacers",
        ),
        None => (
            format!("{} interphase spacers", line.spacers.len()),
            "the interphase spacers",
        ),
    }
}

fn warn_implausible(section: &crate::model::Section, state: Option<&crate::statics::StaticState>) {
    use crate::validity::plausibility;
    let mut found = plausibility::check(section);
    if let Some(state) = state {
        found.extend(plausibility::check_statics(section, state));
    }
    for f in found {
        eprintln!("gallop: warning: {f}");
    }
}

/// The results file `--plot DIR` draws from when no `--out` is given:
/// hidden in DIR and removed once the plots are drawn, since a run's file
/// holds every node at every step (38 MB for the shipped case).
const PLOT_SOURCE: &str = ".gallop-plot-source.h5";

/// Removes the temporary results file (and its XDMF sidecar) of
/// [`output_paths`] when `out` is it.
///
/// # Errors
/// [`Error::Output`] naming a file that exists but cannot be removed.
fn remove_plot_source(
    out: Option<&std::path::Path>,
    plot: Option<&std::path::Path>,
) -> Result<(), Error> {
    let (Some(out), Some(dir)) = (out, plot) else {
        return Ok(());
    };
    if out != dir.join(PLOT_SOURCE) {
        return Ok(());
    }
    for path in [out.to_path_buf(), crate::output::xdmf::sidecar_path(out)] {
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(OutputError::Io {
                    path,
                    action: "remove",
                    source: e,
                }
                .into())
            }
            _ => {}
        }
    }
    Ok(())
}

/// The HDF5 result path of a command with `--out` and `--plot DIR` (which
/// draws from a temporary `DIR/.gallop-plot-source.h5` when no `--out` is
/// given, see [`remove_plot_source`]), checked writable and
/// with the plot folder created, before any work starts; never the case
/// file `case` itself.
///
/// # Errors
/// [`Error::Output`] naming the folder or file that cannot be written.
fn output_paths(
    out: Option<std::path::PathBuf>,
    plot: Option<&std::path::Path>,
    case: &std::path::Path,
) -> Result<Option<std::path::PathBuf>, Error> {
    let out = out.or_else(|| plot.map(|d| d.join(PLOT_SOURCE)));
    if let Some(dir) = plot {
        crate::output::check_output_dir(dir, "--plot")?;
    }
    if let Some(path) = &out {
        crate::output::check_not_input(path, case)?;
        crate::output::check_output_path(path)?;
    }
    Ok(out)
}

/// `gallop plot`.
fn plot(
    file: &std::path::Path,
    what: &str,
    span: Option<usize>,
    out: &std::path::Path,
) -> Result<(), Error> {
    let what: crate::output::plot::What = what.parse().map_err(Error::Usage)?;
    if span == Some(0) {
        return Err(Error::Usage("--span counts spans from 1".into()));
    }
    if !file.is_file() {
        return Err(Error::Usage(format!(
            "{}: no such result file",
            file.display()
        )));
    }
    match out.extension().and_then(|e| e.to_str()) {
        Some("png" | "svg") => {}
        _ => {
            return Err(Error::OutputPath(format!(
                "--out {}: a plot ends in .png or .svg",
                out.display()
            )))
        }
    }
    crate::output::check_not_input(out, file)?;
    crate::output::check_output_path(out)?;
    use crate::output::plot::PlotError;
    let drawn = crate::output::plot::from_file(file, what, span.map(|k| k - 1), out).map_err(
        |e| match e {
            PlotError::NoSuchSpan { file, span, spans } => Error::Usage(format!(
                "--span {}: {} has {spans} span{}",
                span + 1,
                file.display(),
                if spans == 1 { "" } else { "s" }
            )),
            PlotError::WholeLineOnly { what } => Error::Usage(format!(
                "--span applies to orbit and history plots; the {what} plot shows the whole line"
            )),
            PlotError::Other(e) => e,
        },
    )?;
    if let Some(u) = drawn.unfinished {
        eprintln!(
            "gallop: warning: {} is not a finished run ({}); the plot shows the {} steps written",
            file.display(),
            u.status,
            u.steps
        );
    }
    Ok(())
}

/// Runs the parsed command; returns the process exit code.
pub fn run(cli: Cli) -> std::process::ExitCode {
    interrupt::install();
    let result = match cli.command {
        Command::Static { case, json } => static_cmd::run(&case, json),
        Command::Assemble { case, out } => assemble_cmd::run(&case, &out),
        Command::Modes {
            case,
            count,
            json,
            out,
        } => modes_cmd::run(&case, count as usize, json, out.as_deref()),
        Command::Plot {
            file,
            what,
            span,
            out,
        } => plot(&file, &what, span, &out),
        Command::Run(args) => run_cmd::run(args),
        Command::Stability(args) => stability_cmd::run(args),
        Command::Sweep(args) => sweep_cmd::run(*args),
        Command::Merge(args) => sweep_cmd::run_merge(args),
        Command::Ellipses(args) => ellipses_cmd::run(args),
        Command::Thesis(command) => thesis_cmd::run(command),
        Command::Scale(args) => thesis_cmd::run_scale(args),
        Command::Reduce(args) => thesis_cmd::run_reduce(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            match e {
                Error::Interrupted(_) => eprintln!("gallop: {e}"),
                _ => eprintln!("gallop: error: {e}"),
            }
            std::process::ExitCode::from(exit_code(&e))
        }
    }
}
