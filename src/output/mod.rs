//! Results that post-processors open: HDF5 files with an XDMF sidecar for
//! ParaView, CSV series and plots.
//!
//! The writers work on plain data ([`ResultsHeader`], slices of `[f64; 3]`),
//! not on the finite-element model, so they never need to know how it was
//! computed; [`model_data`] alone turns the model (mesh, static state,
//! modes, DOF vectors) into that data.
//!
//! * [`hdf5`]: [`ResultWriter`] streams a transient to disk step by step;
//!   [`write_results`] writes a file without a transient (modes, stability);
//!   [`read_transient`], [`read_modes`], [`read_stability`] and
//!   [`read_den_hartog`] read them back for `gallop plot`.
//! * [`model_data`]: DOF vectors to nodal vectors ([`model_data::NodalMap`]),
//!   the mesh, static and modal tables and the results header of a section.
//! * [`csv`]: the CSV time series of `gallop run --csv`.
//! * [`xdmf`]: the sidecar that lets ParaView open the conductor as a
//!   polyline with time series of displacement and tension.
//! * [`plot`]: orbit, histories, mode shapes, stability and Den Hartog charts
//!   (PNG or SVG by extension, embedded font).
//!
//! Units are SI throughout; axes are x along the line, y horizontal across
//! (downwind positive), z up. The file layout is documented in
//! `docs/output.md`.

pub mod csv;
pub mod hdf5;
pub mod model_data;
pub mod plot;
pub mod xdmf;

pub use hdf5::{
    read_den_hartog, read_field_steps, read_modes, read_stability, read_tension_steps,
    read_transient, read_twist_steps, write_results, write_sidecar, ModesRecord, MonitorRecord,
    ResultWriter, Step, TransientRecord, WrittenFiles,
};

use crate::error::Error;
use crate::error::OutputError;
use std::path::{Path, PathBuf};

/// A parsed case parameter, stored as an attribute of `/case`.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    Number(f64),
    Integer(i64),
    Text(String),
    Flag(bool),
}

/// The case the results come from.
#[derive(Debug, Clone, Default)]
pub struct CaseInfo {
    /// The case's title (labels every plot).
    pub title: String,
    /// Path of the case file as given on the command line.
    pub source: String,
    /// The case file's full text.
    pub text: String,
    /// Parsed parameters, e.g. `("conductor.diameter", Number(0.03556))`;
    /// keys carry the unit suffix where the case file does.
    pub parameters: Vec<(String, ParamValue)>,
}

/// The degree-of-freedom map: for each node, the global equation number of
/// each named DOF, or -1 where the DOF is constrained.
#[derive(Debug, Clone, Default)]
pub struct DofMap {
    /// DOF names in column order, e.g. `["v", "w"]` (in-plane, out-of-plane).
    pub names: Vec<String>,
    /// Row per node, one column per name.
    pub equations: Vec<Vec<i64>>,
}

/// The line mesh at the static state.
#[derive(Debug, Clone, Default)]
pub struct MeshData {
    /// m, (x, y, z) of each node at static equilibrium.
    pub nodes: Vec<[f64; 3]>,
    /// Two-node elements, 0-based node indices.
    pub elements: Vec<[usize; 2]>,
    /// 0-based span of each node (a tower node belongs to the span on its left,
    /// the first node to span 0).
    pub node_span: Vec<usize>,
    /// 0-based span of each element.
    pub element_span: Vec<usize>,
    pub dofs: DofMap,
}

impl MeshData {
    /// Number of spans (one more than the largest span index).
    pub fn span_count(&self) -> usize {
        self.element_span.iter().max().map_or(0, |&s| s + 1)
    }
}

/// A named 1-D array with its unit, e.g. the static tension of each span.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Dataset name, a plain identifier (`horizontal_tension`).
    pub name: String,
    /// SI unit (`N`, `m`, `1` for dimensionless).
    pub units: String,
    pub description: String,
    pub values: Vec<f64>,
}

impl Series {
    pub fn new(name: &str, units: &str, description: &str, values: Vec<f64>) -> Self {
        Series {
            name: name.to_string(),
            units: units.to_string(),
            description: description.to_string(),
            values,
        }
    }
}

/// Natural modes about the static state.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModesData {
    /// rad/s, circular frequency of each mode.
    pub omega: Vec<f64>,
    /// Family of each mode, e.g. `out-of-plane`, `in-plane antisymmetric`.
    pub family: Vec<String>,
    /// m, shape of each mode at each node, (x, y, z) components, in any
    /// normalisation the solver documents.
    pub shapes: Vec<Vec<[f64; 3]>>,
    /// rad, twist of each mode at each node (about +x, counter-clockwise in
    /// the section figure), in the shapes' normalisation; 0 at a node
    /// without a twist DOF. Empty for a mesh without torsion.
    pub twist: Vec<Vec<f64>>,
}

/// Damping ratio of each mode against mean wind speed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StabilityData {
    /// m/s, mean wind speeds scanned.
    pub wind_speed: Vec<f64>,
    /// Label of each mode (`mode 1 (in-plane)`).
    pub labels: Vec<String>,
    /// 1, damping ratio ζ of mode k at wind speed j: `damping_ratio[k][j]`
    /// (negative: the mode gallops).
    pub damping_ratio: Vec<Vec<f64>>,
}

/// The Den Hartog criterion along the angle of attack.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DenHartogData {
    /// rad, angle of attack.
    pub alpha: Vec<f64>,
    /// 1, dC_L/dα + C_D at each angle (negative: galloping possible).
    pub criterion: Vec<f64>,
}

/// Everything a results file holds besides the transient.
#[derive(Debug, Clone, Default)]
pub struct ResultsHeader {
    pub case: CaseInfo,
    pub mesh: MeshData,
    /// Static results (`/static`): per-span tensions, sags, per-node profile.
    pub statics: Vec<Series>,
    pub modes: Option<ModesData>,
    pub stability: Option<StabilityData>,
    pub den_hartog: Option<DenHartogData>,
}

/// A point whose motion is recorded at every output step and summarised as
/// an orbit (typically mid-span).
#[derive(Debug, Clone, PartialEq)]
pub struct MonitorInfo {
    pub label: String,
    /// 0-based node the monitor follows.
    pub node: usize,
    /// 0-based span.
    pub span: usize,
}

/// What a transient records besides the header.
#[derive(Debug, Clone, Default)]
pub struct TransientSetup {
    pub monitors: Vec<MonitorInfo>,
    /// Supports whose reactions each step records (0: none).
    pub supports: usize,
    /// s, orbit metrics (amplitudes) use only steps at or after this time, so
    /// the start-up transient can be left out.
    pub metrics_after: f64,
    /// Each step records every element's tension (`/transient/tension`, N:
    /// the nonlinear geometry's actual tensions).
    pub element_tension: bool,
}

/// `Error::Output` naming the path.
pub(crate) fn output_error(path: &Path, what: impl std::fmt::Display) -> Error {
    OutputError::File {
        path: path.to_path_buf(),
        reason: what.to_string(),
    }
    .into()
}

/// `Error::OutputPath` naming the path: found before any work starts.
fn path_error(path: &Path, what: impl std::fmt::Display) -> Error {
    Error::OutputPath(format!("{}: {what}", path.display()))
}

/// The sibling temporary name a file is built under before it is renamed
/// into place: `results.h5` → `results.h5.tmp`.
pub(crate) fn temporary_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Checks that `path` (and its XDMF sidecar) can be written, by creating and
/// removing the temporary file beside it. Call it before any work starts so
/// that a long run does not fail at its end on a typo.
///
/// # Errors
///
/// [`Error::OutputPath`] naming the path when the directory does not exist or is
/// not writable, or when `path` names a directory.
pub fn check_output_path(path: &Path) -> Result<(), Error> {
    if path.as_os_str().is_empty() {
        return Err(Error::OutputPath("empty output path".to_string()));
    }
    if path.is_dir() {
        return Err(path_error(path, "is a directory"));
    }
    let tmp = temporary_path(path);
    std::fs::File::create(&tmp).map_err(|e| path_error(path, format!("cannot write: {e}")))?;
    std::fs::remove_file(&tmp).map_err(|e| path_error(&tmp, format!("cannot remove: {e}")))
}

/// Writes `text` to `path` through its temporary sibling and a rename: the
/// path never holds part of the text, and a failure leaves no temporary
/// file behind.
///
/// # Errors
///
/// [`Error::Output`] naming the path.
pub fn write_text(path: &Path, text: &str) -> Result<(), Error> {
    let tmp = temporary_path(path);
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            output_error(path, format!("cannot write: {e}"))
        })
}

/// Refuses an output path that is the input file `input` itself (a result
/// written there would replace the case it came from).
///
/// # Errors
///
/// [`Error::OutputPath`] naming both paths.
pub fn check_not_input(path: &Path, input: &Path) -> Result<(), Error> {
    match (std::fs::canonicalize(path), std::fs::canonicalize(input)) {
        (Ok(a), Ok(b)) if a == b => Err(path_error(
            path,
            format!(
                "is the input file {}; choose another output path",
                input.display()
            ),
        )),
        _ => Ok(()),
    }
}

/// Creates the folder `dir` (for the option `option`) if needed and checks
/// that a file can be written in it, before any work starts.
///
/// # Errors
///
/// [`Error::OutputPath`] naming the option and the folder when it is a file, cannot
/// be created or is not writable.
pub fn check_output_dir(dir: &Path, option: &str) -> Result<(), Error> {
    let fail = |reason: String| Error::OutputPath(format!("{option} {}: {reason}", dir.display()));
    if dir.as_os_str().is_empty() {
        return Err(fail("empty folder name".into()));
    }
    if dir.exists() && !dir.is_dir() {
        return Err(fail("is a file, not a folder".into()));
    }
    std::fs::create_dir_all(dir).map_err(|e| fail(format!("cannot create the folder: {e}")))?;
    let probe = dir.join(".gallop-write-check.tmp");
    std::fs::File::create(&probe).map_err(|e| fail(format!("cannot write in the folder: {e}")))?;
    std::fs::remove_file(&probe)
        .map_err(|e| fail(format!("cannot remove {}: {e}", probe.display())))
}
