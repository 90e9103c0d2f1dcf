//! HDF5 results files, written and read with the pure-Rust `hdf5-pure` crate
//! (no C library, no cmake).
//!
//! # Layout
//!
//! ```text
//! /                 attrs: format, title, complete (1/0), status, steps_written,
//!                   axes; last_time [s] with a transient (0 before a step)
//! /case             attrs: title, source, text (the case file)
//! /case/parameters  attrs: one per parsed parameter
//! /mesh             nodes [n × 3] m, elements [e × 2], node_span [n],
//!                   element_span [e], dof_map [n × d] (attr `columns`)
//! /static           one 1-D dataset per static series (span tensions, sags, …)
//! /modes            omega [m] rad/s, frequency [m] Hz, family [m],
//!                   shapes [m × n × 3] kg^-1/2 (mass-normalised);
//!                   shape_1 … shape_m [n × 3] (the same, in files without
//!                   a transient)
//! /stability        wind_speed [j] m/s, damping_ratio [k × j], label [k]
//! /aero             alpha [a] rad, den_hartog [a]
//! /transient        time [t] s; displacement, velocity [t × n × 3];
//!                   span_added_tension [t × spans];
//!                   element_added_tension [t × e];
//!                   monitors/{label, node, span, displacement [t × m × 3]};
//!                   monitors/orbit/{y_min, y_max, z_min, z_max,
//!                   y_peak_to_peak, z_peak_to_peak} [m];
//!                   support_reaction [t × supports × 3] N (when the
//!                   setup names supports); twist [t × n] rad (when the
//!                   mesh has twist DOFs)
//! ```
//!
//! Every dataset has `units` and `description` attributes (variable-length
//! strings). hdf5-pure grows datasets in place only when they are rank 1, so
//! the per-step fields of `/transient` are stored as rank-1 datasets holding
//! the row-major `[t][n][3]` array flattened, with its trailing shape in the
//! attribute `row_shape` (`[n, 3]`): `ds[()].reshape(-1, *ds.attrs["row_shape"])`
//! in h5py. They are deflate-compressed and chunked by whole steps, a step
//! wider than [`MAX_CHUNK_VALUES`] in several chunks ([`chunk_values`]).
//!
//! # Streaming, atomicity, incomplete runs
//!
//! [`ResultWriter::create`] builds everything but the transient under
//! `results.h5.tmp` and renames it into place, so the final path only ever
//! holds a file that opens. The file then says `complete = 0` and
//! `status = "running"`. Steps are buffered a chunk at a time (as many
//! steps as fit in [`CHUNK_VALUES`] values of the widest field, at least one,
//! whatever the run length) and appended
//! in place; each flush also updates `last_time` and `steps_written`. The
//! `time` dataset is appended last and is the authority: a reader takes
//! `len(time)` steps. [`ResultWriter::finish`] sets `complete = 1`;
//! [`ResultWriter::mark_incomplete`] (or dropping the writer) flushes, records
//! the reason in `status` and leaves `complete = 0`. A process that is killed
//! outright keeps every step of the last flush, with `complete = 0`.

mod atomic;
mod header;
pub mod meshio;
mod read;
mod sidecar;
mod summary;
pub mod sweep_file;
mod writer;

pub use header::write_results;
pub use meshio::write_meshio_series;
pub use read::{
    read_den_hartog, read_field_steps, read_modes, read_stability, read_tension_steps,
    read_transient, read_twist_steps, ModesRecord, MonitorRecord, TransientRecord,
};
pub use sidecar::write_sidecar;
pub use sweep_file::SweepDataset;
pub use writer::{chunk_values, ResultWriter, Step};

use super::{output_error, ParamValue};
use crate::error::{Error, Result};
use atomic::write_atomically;
use hdf5_pure::{AttrValue, DatasetBuilder, File, GroupBuilder};
use std::path::{Path, PathBuf};

/// Identifies the layout above; bumped when it changes incompatibly (2: the
/// span tension datasets renamed `*_added_tension`, as they hold h*).
pub const FORMAT: &str = "gallop-results-2";

/// The added chord tension h* of each span, per step.
const SPAN_ADDED_TENSION: &str = "transient/span_added_tension";
/// The same per element.
const ELEMENT_ADDED_TENSION: &str = "transient/element_added_tension";
/// The twist of every node, per step (a mesh with twist DOFs).
const TWIST: &str = "transient/twist";
/// The tension of every element, per step (the nonlinear geometry).
const TENSION: &str = "transient/tension";
/// Where format 1 kept [`SPAN_ADDED_TENSION`] (read still).
const SPAN_TENSION_FORMAT_1: &str = "transient/span_tension_h";

/// Values of one field a chunk aims at: 32 Ki values, 256 KiB. Chunks hold
/// whole steps, as many as fit in this ([`chunk_values`] has the rule for a
/// step wider than it), and the writer buffers that many steps.
pub const CHUNK_VALUES: usize = 32 * 1024;

/// The largest chunk dimension a file may have: 2¹⁶ − 1 values.
///
/// hdf5-pure 0.47 writes the dimensions of a chunked layout message (version
/// 4; `serialize_v4_extensible_array` and its two siblings in
/// `chunked_write.rs`) in 1, 2 or 4 bytes, so 4 from 65 536 on. The HDF5
/// library recomputes that width on opening as the fewest bytes that hold the
/// largest dimension (`H5D__chunk_set_sizes` in `H5Dchunk.c`: 3 bytes from
/// 65 536 to 2²⁴ − 1) and refuses a dataset whose stored width differs: h5py
/// and ParaView then fail with "stored chunk dimension encoding length does
/// not match value calculated from chunk dimensions". Widths agree only up
/// to 65 535 (and from 2²⁴, far too large a chunk), so chunks stay below.
pub const MAX_CHUNK_VALUES: usize = 0xFFFF;

const DEFLATE_LEVEL: u32 = 4;
const AXES: &str = "x along the line from the first tower, y horizontal across (downwind +), z up";

/// Paths of the files a writer produced.
#[derive(Debug, Clone, PartialEq)]
pub struct WrittenFiles {
    pub hdf5: PathBuf,
    /// The XDMF sidecar, when there is a mesh and something to show on it.
    pub xdmf: Option<PathBuf>,
    /// Output steps in the file (0 without a transient).
    pub steps: usize,
}

fn vstr(s: &str) -> AttrValue {
    AttrValue::VarLenString(s.to_string())
}

fn param_attr(v: &ParamValue) -> AttrValue {
    match v {
        ParamValue::Number(x) => AttrValue::F64(*x),
        ParamValue::Integer(i) => AttrValue::I64(*i),
        ParamValue::Text(s) => vstr(s),
        ParamValue::Flag(b) => AttrValue::U8(u8::from(*b)),
    }
}

fn describe(ds: &mut DatasetBuilder, units: &str, description: &str) {
    ds.set_attr("units", vstr(units));
    ds.set_attr("description", vstr(description));
}

fn as_u64(n: usize) -> u64 {
    n as u64
}

fn as_i64(v: &[usize]) -> Vec<i64> {
    v.iter().map(|&i| i as i64).collect()
}

fn flatten3(v: &[[f64; 3]]) -> Vec<f64> {
    v.iter().flatten().copied().collect()
}

fn f64_dataset(
    g: &mut GroupBuilder,
    name: &str,
    data: &[f64],
    shape: &[usize],
    units: &str,
    description: &str,
) {
    let shape: Vec<u64> = shape.iter().map(|&s| as_u64(s)).collect();
    let ds = g.create_dataset(name);
    ds.with_f64_data(data).with_shape(&shape);
    describe(ds, units, description);
}

fn i64_dataset(g: &mut GroupBuilder, name: &str, data: &[i64], shape: &[usize], description: &str) {
    let shape: Vec<u64> = shape.iter().map(|&s| as_u64(s)).collect();
    let ds = g.create_dataset(name);
    ds.with_i64_data(data).with_shape(&shape);
    describe(ds, "1", description);
}

fn string_dataset(g: &mut GroupBuilder, name: &str, values: &[String], description: &str) {
    let refs: Vec<&str> = values.iter().map(String::as_str).collect();
    let ds = g.create_dataset(name);
    ds.with_vlen_strings(&refs);
    describe(ds, "-", description);
}

fn invalid(path: &Path, what: String) -> Error {
    output_error(path, format!("invalid results data: {what}"))
}

fn check_finite(path: &Path, what: &str, values: impl IntoIterator<Item = f64>) -> Result<()> {
    match values.into_iter().position(|x| !x.is_finite()) {
        Some(i) => Err(invalid(path, format!("{what}[{i}] is not finite"))),
        None => Ok(()),
    }
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

// ---------------------------------------------------------------- reading

fn open(path: &Path) -> Result<File> {
    File::open_streaming(path).map_err(|e| output_error(path, format!("cannot open: {e}")))
}

fn read_f64_in(file: &File, path: &Path, name: &str) -> Result<Vec<f64>> {
    file.dataset(name)
        .and_then(|d| d.read_f64())
        .map_err(|e| output_error(path, format!("{name}: {e}")))
}

fn read_i64_in(file: &File, path: &Path, name: &str) -> Result<Vec<i64>> {
    file.dataset(name)
        .and_then(|d| d.read_i64())
        .map_err(|e| output_error(path, format!("{name}: {e}")))
}

fn read_strings_in(file: &File, path: &Path, name: &str) -> Result<Vec<String>> {
    file.dataset(name)
        .and_then(|d| d.read_string())
        .map_err(|e| output_error(path, format!("{name}: {e}")))
}

fn shape_in(file: &File, path: &Path, name: &str) -> Result<Vec<usize>> {
    let s = file
        .dataset(name)
        .and_then(|d| d.shape())
        .map_err(|e| output_error(path, format!("{name}: {e}")))?;
    Ok(s.into_iter().map(|x| x as usize).collect())
}

fn has(file: &File, name: &str) -> bool {
    file.dataset(name).is_ok()
}

fn title_in(file: &File, path: &Path) -> Result<String> {
    let attrs = file
        .root()
        .attrs()
        .map_err(|e| output_error(path, format!("root attributes: {e}")))?;
    Ok(attrs
        .get("title")
        .and_then(|a| a.as_str().map(str::to_string))
        .unwrap_or_default())
}

fn to3(flat: &[f64]) -> Vec<[f64; 3]> {
    flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}
