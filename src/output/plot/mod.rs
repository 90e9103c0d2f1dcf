//! Plots with plotters: orbits, histories, span envelopes, mode shapes,
//! stability, the Den Hartog chart and sweep heat maps. PNG or SVG by the
//! file's extension; text is drawn with the embedded DejaVu Sans font, so
//! no system font library is needed.
//!
//! Each figure is a plain data struct, prepared from a results file by its
//! `from_record` / `from_file` (the data it draws, open to tests), and one
//! function that writes it: [`orbit`], [`history`], [`envelope`], [`modes`],
//! [`stability`], [`den_hartog`], [`heat_map`], [`thesis_orbit`]. Every axis
//! is labelled with its unit, every plot with the case title, and legends
//! sit beside the charts, never on the curves. The shared drawing helpers
//! are in `draw`. `docs/images.sh` draws the figures of `docs/`.
//!
//! Nothing here prints: [`from_file`] returns what a caller should warn
//! about ([`Drawn`]) and typed errors ([`PlotError`]) the CLI phrases.

mod draw;
mod ellipses;
mod envelope;
mod heat_map;
mod history;
mod modes;
mod orbit;
mod stability;

pub use ellipses::{ellipses, EllipsesPlot, PlacedEllipse};
pub use envelope::{envelope, EnvelopePlot};
pub use heat_map::{cell_decimals, heat_map, HeatMap};
pub use history::{history, HistoryPanel, HistoryPlot, ADDED_TENSION};
pub use modes::{modes, ModeCurve, ModesPlot};
pub use orbit::{
    chord_offset, orbit, thesis_orbit, FittedEllipse, OrbitPlot, OrbitView, ThesisOrbitPlot,
};
pub use stability::{den_hartog, stability, DenHartogPlot, Onset, StabilityPlot};

use super::hdf5::{read_den_hartog, read_modes, read_stability, read_transient, TransientRecord};
use super::output_error;
use crate::error::{Error, Result};
use crate::transient::METRIC_CYCLES;
use std::path::{Path, PathBuf};

/// What `gallop plot FILE.h5 --what …` draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum What {
    Orbit,
    History,
    Envelope,
    Modes,
    Stability,
    DenHartog,
}

impl std::str::FromStr for What {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        Ok(match s {
            "orbit" => What::Orbit,
            "history" => What::History,
            "envelope" => What::Envelope,
            "modes" => What::Modes,
            "stability" => What::Stability,
            "den-hartog" => What::DenHartog,
            _ => {
                return Err(format!(
                    "unknown plot `{s}` (orbit, history, envelope, modes, stability, den-hartog)"
                ))
            }
        })
    }
}

/// A plot that cannot be drawn from a file as asked.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// One span was asked for (0-based `span`) and the file has `spans`.
    #[error("{}: span {} asked for, the file has {spans}", file.display(), span + 1)]
    NoSuchSpan {
        file: PathBuf,
        span: usize,
        spans: usize,
    },
    /// One span was asked for a plot of the whole line.
    #[error("the {what} plot shows the whole line, not one span")]
    WholeLineOnly { what: &'static str },
    #[error(transparent)]
    Other(#[from] Error),
}

/// A transient drawn from a file the run did not finish.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unfinished {
    /// The file's status (`incomplete: …`, `running`).
    pub status: String,
    /// Steps written, which the plot shows.
    pub steps: usize,
}

/// What [`from_file`] drew from.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Drawn {
    /// The transient was not finished: the plot shows the steps written.
    pub unfinished: Option<Unfinished>,
}

/// The span of each mesh node, `/mesh/node_span` (for the chords of the
/// orbit plot); empty when the file has none.
fn node_span(h5: &Path) -> Vec<usize> {
    let Ok(file) = hdf5_pure::File::open_streaming(h5) else {
        return Vec::new();
    };
    file.dataset("mesh/node_span")
        .and_then(|d| d.read_i64())
        .map(|v| v.into_iter().map(|s| s.max(0) as usize).collect())
        .unwrap_or_default()
}

/// Draws `what` from the results file `h5` to `out` (`gallop plot`);
/// `span` (0-based) restricts orbit and history plots to one span.
///
/// # Errors
///
/// [`PlotError::NoSuchSpan`] and [`PlotError::WholeLineOnly`] for a span
/// the file lacks or a plot of the whole line; else
/// [`crate::Error::Output`] naming the file if it lacks the data (a modes
/// file has no orbit) or the plot cannot be written.
pub fn from_file(
    h5: &Path,
    what: What,
    span: Option<usize>,
    out: &Path,
) -> std::result::Result<Drawn, PlotError> {
    let mut drawn = Drawn::default();
    let mut transient = || -> std::result::Result<TransientRecord, PlotError> {
        let record = read_transient(h5)?;
        let spans = ADDED_TENSION(&record).len();
        if let Some(j) = span.filter(|&j| j >= spans) {
            return Err(PlotError::NoSuchSpan {
                file: h5.to_path_buf(),
                span: j,
                spans,
            });
        }
        if !record.complete {
            drawn.unfinished = Some(Unfinished {
                status: record.status.clone(),
                steps: record.time.len(),
            });
        }
        Ok(record)
    };
    let whole_line = |what: &'static str| match span {
        Some(_) => Err(PlotError::WholeLineOnly { what }),
        None => Ok(()),
    };
    match what {
        What::Orbit => {
            let r = transient()?;
            orbit(
                out,
                &OrbitPlot::from_record(&r, &node_span(h5), span, METRIC_CYCLES),
            )?;
        }
        What::History => history(out, &HistoryPlot::from_record(&transient()?, span))?,
        What::Envelope => {
            whole_line("envelope")?;
            envelope(out, &EnvelopePlot::from_file(h5, &transient()?)?)?;
        }
        What::Modes => {
            whole_line("modes")?;
            modes(out, &ModesPlot::from_record(&read_modes(h5)?))?;
        }
        What::Stability => {
            whole_line("stability")?;
            let (title, data) = read_stability(h5)?;
            stability(out, &StabilityPlot { title, data })?;
        }
        What::DenHartog => {
            whole_line("den-hartog")?;
            let (title, data) = read_den_hartog(h5)?;
            den_hartog(out, &DenHartogPlot { title, data })?;
        }
    }
    Ok(drawn)
}

/// Writes the standard plots of a results file into `dir` (`gallop run
/// --plot DIR`): `orbit.png`, `history.png` and `envelope.png` for a
/// transient, `modes.png`, `stability.png` and `den-hartog.png` for
/// whatever else the file holds. Returns the paths written.
///
/// # Errors
///
/// [`crate::Error::Output`] naming the path if `dir` cannot be created or a
/// plot cannot be written.
pub fn standard_set(h5: &Path, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)
        .map_err(|e| output_error(dir, format!("cannot create the plot directory: {e}")))?;
    let mut written = Vec::new();
    let mut draw = |name: &str, what: What| -> Result<()> {
        let out = dir.join(name);
        from_file(h5, what, None, &out).map_err(|e| match e {
            PlotError::Other(e) => e,
            // Not raised without a span.
            other => output_error(&out, other),
        })?;
        written.push(out);
        Ok(())
    };
    if let Ok(r) = read_transient(h5) {
        if !r.monitors.is_empty() {
            draw(STANDARD_NAMES[0], What::Orbit)?;
        }
        draw(STANDARD_NAMES[1], What::History)?;
        draw(STANDARD_NAMES[2], What::Envelope)?;
    }
    if read_modes(h5).is_ok() {
        draw(STANDARD_NAMES[3], What::Modes)?;
    }
    if read_stability(h5).is_ok() {
        draw(STANDARD_NAMES[4], What::Stability)?;
    }
    if read_den_hartog(h5).is_ok() {
        draw(STANDARD_NAMES[5], What::DenHartog)?;
    }
    Ok(written)
}

/// The file names [`standard_set`] writes.
pub const STANDARD_NAMES: [&str; 6] = [
    "orbit.png",
    "history.png",
    "envelope.png",
    "modes.png",
    "stability.png",
    "den-hartog.png",
];

/// Removes from `dir` the plots [`standard_set`] writes, where present.
///
/// # Errors
///
/// [`crate::Error::Output`] naming a plot that exists but cannot be removed.
pub fn remove_standard_set(dir: &Path) -> Result<()> {
    for name in STANDARD_NAMES {
        let path = dir.join(name);
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(output_error(&path, format!("cannot remove: {e}")))
            }
            _ => {}
        }
    }
    Ok(())
}
