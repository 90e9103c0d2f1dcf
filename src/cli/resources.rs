//! Memory and time of a command, estimated from the element count before
//! anything is built, against the memory the machine (or the job's cgroup)
//! has available. The formula and the measurements behind it are in
//! `docs/performance.md`, "Memory and time of large meshes".

use crate::error::{Error, Result};
use crate::model::Section;

/// Bytes every command holds before the mesh (binary, tables, buffers).
const BASE_BYTES: f64 = 20e6;
/// Bytes per element of statics, the linear model, its factorisations and
/// the Lanczos basis: the largest of the measured `modes` and `run` peaks
/// (9.2–9.5 kB per element), rounded up.
const BYTES_PER_ELEMENT: f64 = 10e3;
/// Seconds per element of the statics, the model and the lowest modes
/// (the slowest measured, rounded up).
const SETUP_SECONDS_PER_ELEMENT: f64 = 0.5e-3;
/// Node-steps per second of an implicit step (RK4 and implicit Newmark/HHT
/// at 100,000 nodes, `docs/performance.md`, rounded down).
const NODE_STEPS_PER_SECOND: f64 = 4e6;
/// Above this estimate a warning is printed.
const WARN_BYTES: f64 = 1e9;
/// Above this estimate a warning is printed.
const WARN_SECONDS: f64 = 600.0;
/// Sets the memory budget (GB) instead of what the machine reports.
pub const MEMORY_BUDGET_ENV: &str = "GALLOP_MEMORY_GB";

/// What a command computes.
#[derive(Debug, Clone, Copy)]
pub enum Work {
    /// Statics, the model and the modes (`modes`, `stability`).
    Setup,
    /// A transient: the setup and its steps.
    Run,
    /// `cases` transients (or stability scans) of a sweep, `threads` at a
    /// time.
    Sweep {
        cases: usize,
        threads: usize,
        transient: bool,
    },
}

/// The estimate of a command on `section`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    pub elements: usize,
    pub bytes: f64,
    pub seconds: f64,
}

/// Memory and time of `work` on `section`.
pub fn estimate(section: &Section, work: Work) -> Estimate {
    let spans = section.supports.len().saturating_sub(1);
    let elements = section.elements_per_span * spans;
    let one = BASE_BYTES + BYTES_PER_ELEMENT * elements as f64;
    let setup = SETUP_SECONDS_PER_ELEMENT * elements as f64;
    // A left-out `dt` is chosen from the modes, after this estimate: its
    // steps are not counted.
    let steps = (section.solver.as_ref())
        .and_then(|s| s.dt.map(|dt| (s.duration / dt).round()))
        .unwrap_or(0.0);
    let run = setup + steps * (elements + 1) as f64 / NODE_STEPS_PER_SECOND;
    let (bytes, seconds) = match work {
        Work::Setup => (one, setup),
        Work::Run => (one, run),
        Work::Sweep {
            cases,
            threads,
            transient,
        } => {
            let at_once = threads.clamp(1, cases.max(1));
            let each = if transient { run } else { setup };
            (one * at_once as f64, each * cases as f64 / at_once as f64)
        }
    };
    Estimate {
        elements,
        bytes,
        seconds,
    }
}

/// Bytes available to this process: [`MEMORY_BUDGET_ENV`] if set, else the
/// smaller of `MemAvailable` (/proc/meminfo) and the cgroup's limit
/// (`memory.max`, a batch job's `--mem`); `None` when neither can be read.
///
/// # Errors
/// [`Error::Usage`] for a budget that is not a positive number.
pub fn available_bytes() -> Result<Option<f64>> {
    if let Ok(text) = std::env::var(MEMORY_BUDGET_ENV) {
        return match text.trim().parse::<f64>() {
            Ok(gb) if gb > 0.0 && gb.is_finite() => Ok(Some(gb * 1e9)),
            _ => Err(Error::Usage(format!(
                "{MEMORY_BUDGET_ENV}={text:?}: the memory budget is a positive number of GB"
            ))),
        };
    }
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        let line = t.lines().find(|l| l.starts_with("MemAvailable:"))?;
        let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kb * 1024.0)
    });
    // "max" when the cgroup sets no limit.
    let cgroup = std::fs::read_to_string("/sys/fs/cgroup/memory.max")
        .ok()
        .and_then(|t| t.trim().parse::<f64>().ok());
    Ok(match (meminfo, cgroup) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    })
}

/// Checks `work` on `section` before anything is built: warns on stderr
/// above 1 GB or 10 minutes.
///
/// # Errors
/// [`Error::Usage`] naming the element count when the estimate exceeds the
/// available memory.
pub fn check(section: &Section, work: Work) -> Result<()> {
    let e = estimate(section, work);
    let per = match work {
        Work::Sweep { threads, cases, .. } => {
            format!(", {} cases at once", threads.clamp(1, cases.max(1)))
        }
        _ => String::new(),
    };
    let what = format!(
        "{} elements ({} per span, mesh.elements_per_span){per}",
        e.elements, section.elements_per_span
    );
    if let Some(available) = available_bytes()? {
        if e.bytes > available {
            return Err(Error::Usage(format!(
                "{what} need about {:.1} GB, more than the {:.1} GB available \
                 ({}); coarsen the mesh{}",
                e.bytes / 1e9,
                available / 1e9,
                if std::env::var(MEMORY_BUDGET_ENV).is_ok() {
                    MEMORY_BUDGET_ENV
                } else {
                    "MemAvailable and the cgroup limit"
                },
                if per.is_empty() {
                    ""
                } else {
                    " or use fewer --threads"
                }
            )));
        }
    }
    if e.bytes > WARN_BYTES {
        eprintln!(
            "gallop: warning: {what} will need about {:.1} GB of memory",
            e.bytes / 1e9
        );
    }
    if e.seconds > WARN_SECONDS {
        eprintln!(
            "gallop: warning: {what} will take about {:.0} minutes (a rough estimate)",
            e.seconds / 60.0
        );
    }
    Ok(())
}
