//! `gallop sweep` and `gallop merge`: grids of cases on every core, shards
//! for cluster schedulers, the joined table and its heat maps.

use super::progress::Progress;
use super::stability_cmd::parse_range;
use crate::error::OutputError;
use crate::error::{Error, Result};
use crate::model::Section;
use crate::output::plot::heat_map;
use crate::stability::StabilityOptions;
use crate::sweep::{merge, Analysis, Axis, Cell, Grid, Shard, Sweep, Table};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

/// Options of `gallop sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// Case file (TOML): the values every case starts from.
    case: PathBuf,
    /// Mean wind speeds START:STOP:STEP in m/s: a grid axis of `run`
    /// sweeps, the scanned speeds of `stability` sweeps (required there).
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    wind: Option<String>,
    /// Ice angles θ START:STOP:STEP in degrees (needs [ice]).
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    theta: Option<String>,
    /// Wind incidences β START:STOP:STEP in degrees.
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    beta: Option<String>,
    /// Structural damping ratios START:STOP:STEP.
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    damping: Option<String>,
    /// Equivalent radial ice thicknesses START:STOP:STEP in m (needs [ice];
    /// sets the ice mass ρ_i π t (d + t) and the iced diameter d + 2t).
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    ice_thickness: Option<String>,
    /// Masses START:STOP:STEP in kg of the first [[pendulum]] (a detuning
    /// pendulum study).
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    pendulum_mass: Option<String>,
    /// Positions START:STOP:STEP (fractions of its span, strictly between 0
    /// and 1) of the first [[pendulum]].
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    pendulum_position: Option<String>,
    /// Pendulum counts START:STOP:STEP (whole numbers): n copies of the
    /// first [[pendulum]] at k/(n + 1) of its span, replacing every
    /// [[pendulum]].
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    pendulum_count: Option<String>,
    /// What every case computes: `run` (a transient, its mid-span orbit) or
    /// `stability` (onset speed over the --wind scan).
    #[arg(long, default_value = "run", value_parser = ["run", "stability"])]
    analysis: String,
    /// Results table, .csv or .h5.
    #[arg(long, value_name = "FILE.csv|FILE.h5")]
    out: PathBuf,
    /// Run only slice K of N of the grid (cases K-1, K-1+N, …), for job
    /// arrays; join the slices with `gallop merge`.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Threads (default: every core, or RAYON_NUM_THREADS).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=4096))]
    threads: Option<u32>,
    /// Write heat maps (PNG and SVG) over the first two swept parameters
    /// into this directory.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// Modes followed by `stability` sweeps.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    modes: u32,
    /// Undamped modes in the projection basis of `stability` sweeps.
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    basis: u32,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// `run` sweeps: run K starts of every case from different initial
    /// shapes (as `gallop run --starts`); each row reports the worst, with
    /// `worst_start` and `sensitive` columns.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..=crate::transient::starts::MAX_STARTS as i64))]
    starts: Option<u32>,
}

/// Options of `gallop merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The shards' tables (.csv or .h5), in any order.
    #[arg(required = true)]
    tables: Vec<PathBuf>,
    /// The joined table, .csv or .h5.
    #[arg(long, value_name = "FILE.csv|FILE.h5")]
    out: PathBuf,
    /// Write heat maps into this directory.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
}

fn grid(args: &SweepArgs, run: bool) -> Result<Grid> {
    let mut axes = Vec::new();
    let options = [
        (Axis::WindSpeed, args.wind.as_deref().filter(|_| run)),
        (Axis::IceAngle, args.theta.as_deref()),
        (Axis::Incidence, args.beta.as_deref()),
        (Axis::Damping, args.damping.as_deref()),
        (Axis::IceThickness, args.ice_thickness.as_deref()),
        (Axis::PendulumMass, args.pendulum_mass.as_deref()),
        (Axis::PendulumPosition, args.pendulum_position.as_deref()),
        (Axis::PendulumCount, args.pendulum_count.as_deref()),
    ];
    for (axis, text) in options {
        if let Some(text) = text {
            axes.push((axis, parse_range(text, option(axis))?));
        }
    }
    // Counted without overflow: each axis has at most 100,000 points.
    let cases = axes
        .iter()
        .try_fold(1usize, |n, (_, v)| n.checked_mul(v.len()))
        .filter(|&n| n <= MAX_CASES);
    if cases.is_none() {
        let sizes: Vec<String> = axes
            .iter()
            .map(|(a, v)| format!("{} {}", option(*a), v.len()))
            .collect();
        return Err(Error::Usage(format!(
            "the grid ({}) has more than {MAX_CASES} cases; split it or coarsen a range",
            sizes.join(" x ")
        )));
    }
    Ok(Grid::new(axes))
}

/// The command-line option that sets `axis`.
fn option(axis: Axis) -> &'static str {
    match axis {
        Axis::WindSpeed => "--wind",
        Axis::IceAngle => "--theta",
        Axis::Incidence => "--beta",
        Axis::Damping => "--damping",
        Axis::IceThickness => "--ice-thickness",
        Axis::PendulumMass => "--pendulum-mass",
        Axis::PendulumPosition => "--pendulum-position",
        Axis::PendulumCount => "--pendulum-count",
    }
}

/// Parses `--shard K/N` with 1 ≤ K ≤ N.
///
/// # Errors
/// [`Error::Usage`] naming `--shard`.
fn parse_shard(text: &str) -> Result<Shard> {
    let bad = || {
        Error::Usage(format!(
            "--shard {text:?}: expected K/N with 1 <= K <= N, e.g. 3/16"
        ))
    };
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let index: usize = k.trim().parse().map_err(|_| bad())?;
    let count: usize = n.trim().parse().map_err(|_| bad())?;
    if index == 0 || index > count {
        return Err(bad());
    }
    Ok(Shard { index, count })
}

/// Cases a sweep may have: the whole table is held in memory, and a million
/// cases are already days of runs.
const MAX_CASES: usize = 1_000_000;

/// Runs `gallop sweep`.
pub fn run(args: SweepArgs) -> Result<()> {
    let shard = args
        .shard
        .as_deref()
        .map(parse_shard)
        .transpose()?
        .unwrap_or(Shard::ALL);
    let analysis = if args.analysis == "run" {
        Analysis::Run
    } else {
        let wind = args.wind.as_deref().ok_or_else(|| {
            Error::Usage("a stability sweep needs --wind, the speeds each case scans".into())
        })?;
        let speeds = parse_range(wind, "--wind")?;
        if speeds[0] < 0.0 {
            return Err(Error::Usage(format!(
                "--wind {wind:?}: wind speeds must not be negative"
            )));
        }
        if args.basis < args.modes {
            return Err(Error::Usage(format!(
                "--basis {} is smaller than --modes {}",
                args.basis, args.modes
            )));
        }
        Analysis::Stability {
            speeds,
            options: StabilityOptions {
                modes: args.modes as usize,
                basis: args.basis as usize,
                ..StabilityOptions::default()
            },
        }
    };
    let grid = grid(&args, analysis == Analysis::Run)?;
    let section = Section::from_file(&args.case)?;
    let mut sweep = Sweep::new(section, grid, analysis, &args.case.display().to_string())?;
    if let Some(k) = args.starts {
        if sweep.analysis != Analysis::Run {
            return Err(Error::Usage(
                "--starts applies to `--analysis run` sweeps".into(),
            ));
        }
        sweep = sweep.with_starts(k as usize);
    }
    crate::output::check_not_input(&args.out, &args.case)?;
    check_table_path(&args.out)?;
    if let Some(dir) = &args.plot {
        crate::output::check_output_dir(dir, "--plot")?;
    }
    let cases = shard.cases(sweep.grid.len()).count();
    let work = super::resources::Work::Sweep {
        cases,
        threads: (args.threads).map_or_else(rayon::current_num_threads, |t| t as usize),
        transient: sweep.analysis == Analysis::Run,
    };
    super::resources::check(&sweep.base, work)?;
    let stop = super::interrupt::stop_flag();
    let progress = Progress::new(cases as u64, "sweep", args.quiet);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.map_or(0, |t| t as usize))
        .build()
        .map_err(OutputError::from)?;
    // Every case runs on one thread (faer's kernels too): the rows then do
    // not depend on how many threads share the grid.
    faer::set_global_parallelism(faer::Par::Seq);
    let started = std::time::Instant::now();
    let table = pool.install(|| sweep.run(shard, || progress.inc(1), stop));
    progress.finish();
    table.write(&args.out)?;
    let counts = StatusCounts::of(&table);
    if stop.load(Ordering::Relaxed) {
        if let Some(dir) = &args.plot {
            plots(&table, dir, &sweep.base.title)?;
        }
        return Err(Error::Interrupted(format!(
            "{} of {} cases{} done ({} failed), {} not run (stopped or not started); wrote {}",
            counts.ok + counts.failed,
            table.rows.len(),
            if shard == Shard::ALL {
                String::new()
            } else {
                format!(" of shard {shard}")
            },
            counts.failed,
            counts.interrupted,
            args.out.display()
        )));
    }
    let failed = counts.failed;
    eprintln!(
        "{} of {} cases{} in {:.1} s on {} thread{}; {} failed; wrote {}",
        table.rows.len(),
        sweep.grid.len(),
        if shard == Shard::ALL {
            String::new()
        } else {
            format!(" (shard {shard})")
        },
        started.elapsed().as_secs_f64(),
        pool.current_num_threads(),
        if pool.current_num_threads() == 1 {
            ""
        } else {
            "s"
        },
        failed,
        args.out.display()
    );
    warn_invalid(&table);
    if let Some(dir) = &args.plot {
        plots(&table, dir, &sweep.base.title)?;
    }
    all_failed(failed, table.rows.len(), &args.out)
}

/// A sweep whose every case failed has no result: exit non-zero (the table
/// still has each case's reason).
fn all_failed(failed: usize, cases: usize, out: &Path) -> Result<()> {
    if cases > 0 && failed == cases {
        return Err(Error::RunFailed(format!(
            "every case failed; the status column of {} gives each reason",
            out.display()
        )));
    }
    Ok(())
}

/// Runs `gallop merge`.
pub fn run_merge(args: MergeArgs) -> Result<()> {
    check_table_path(&args.out)?;
    if let Some(dir) = &args.plot {
        crate::output::check_output_dir(dir, "--plot")?;
    }
    let tables = args
        .tables
        .iter()
        .map(|p| Table::read(p).map(|t| (p.display().to_string(), t)))
        .collect::<Result<Vec<_>>>()?;
    let merged = merge(tables)?;
    merged.write(&args.out)?;
    let counts = StatusCounts::of(&merged);
    eprintln!(
        "merged {} tables: {} cases, {} failed{}; wrote {}",
        args.tables.len(),
        merged.rows.len(),
        counts.failed,
        if counts.interrupted > 0 {
            format!(", {} interrupted (not run)", counts.interrupted)
        } else {
            String::new()
        },
        args.out.display()
    );
    if let Some(dir) = &args.plot {
        plots(&merged, dir, &case_title(&merged))?;
    }
    all_failed(
        counts.failed + counts.interrupted,
        merged.rows.len(),
        &args.out,
    )
}

fn check_table_path(path: &Path) -> Result<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("csv" | "h5" | "hdf5") => crate::output::check_output_path(path),
        _ => Err(Error::Usage(format!(
            "--out {}: a sweep table ends in .csv or .h5",
            path.display()
        ))),
    }
}

/// Rows whose status `pick` accepts.
fn count_status(table: &Table, pick: impl Fn(&str) -> bool) -> usize {
    table.column("status").map_or(0, |s| {
        s.iter()
            .filter(|c| matches!(c, Cell::Text(t) if pick(t)))
            .count()
    })
}

/// Cases of a table by status; `ok` counts every case with results,
/// `invalid:...` ones included (they are not failures).
struct StatusCounts {
    ok: usize,
    failed: usize,
    interrupted: usize,
}

impl StatusCounts {
    fn of(table: &Table) -> Self {
        let mut c = StatusCounts {
            ok: 0,
            failed: 0,
            interrupted: 0,
        };
        for cell in table.column("status").unwrap_or_default() {
            match cell {
                Cell::Text(s) if s == "ok" || s.starts_with("invalid:") => c.ok += 1,
                Cell::Text(s) if s == crate::sweep::INTERRUPTED => c.interrupted += 1,
                _ => c.failed += 1,
            }
        }
        c
    }
}

/// One warning on stderr if rows left the linear model's range (their
/// `status` and `validity` columns say which guard and where).
fn warn_invalid(table: &Table) {
    let invalid = count_status(table, |s| s.starts_with("invalid:"));
    if invalid > 0 {
        eprintln!(
            "gallop: warning: {invalid} of {} cases left the linear model's range (status \
             invalid:..., where and when in the validity column; docs/validity.md)",
            table.rows.len()
        );
    }
}

/// The title of the case a merged table comes from (the `title` key of the
/// case file it names, `path (text digest)`), else the case file's path: a
/// merge may run where the case file is not.
fn case_title(table: &Table) -> String {
    let case = &table.identity.case;
    let path = case
        .rsplit_once(" (text ")
        .map_or(case.as_str(), |(p, _)| p);
    std::fs::read_to_string(path)
        .ok()
        .and_then(|text| text.parse::<toml::Table>().ok())
        .and_then(|t| t.get("title")?.as_str().map(str::to_string))
        .unwrap_or_else(|| format!("sweep of {path}"))
}

/// The heat maps of a table, written as PNG and SVG into `dir`, titled
/// `title` (the case's).
fn plots(table: &Table, dir: &Path, title: &str) -> Result<()> {
    let maps = crate::sweep::heat_maps(table, title);
    if maps.is_empty() {
        eprintln!("no heat map: it needs two swept parameters with several values each");
    }
    for (stem, map) in maps {
        for ext in ["png", "svg"] {
            let path = dir.join(format!("{stem}.{ext}"));
            heat_map(&path, &map)?;
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_as_k_of_n() {
        assert_eq!(parse_shard("2/5").unwrap(), Shard { index: 2, count: 5 });
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }
}
