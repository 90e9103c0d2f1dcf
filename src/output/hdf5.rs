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
//!                   setup names supports)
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

pub mod meshio;
mod summary;
pub mod sweep_file;

pub use meshio::write_meshio_series;
pub use sweep_file::SweepDataset;

use super::xdmf::{self, XdmfModes, XdmfTransient};
use super::{
    output_error, temporary_path, DenHartogData, ModesData, ParamValue, ResultsHeader,
    StabilityData, TransientSetup,
};
use crate::error::{Error, Result};
use crate::orbit::Extremes;
use hdf5_pure::{
    AttrValue, DatasetBuilder, File, FileAccessProperties, FileBuilder, GroupBuilder, MaxExtent,
    SyncPolicy,
};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Identifies the layout above; bumped when it changes incompatibly (2: the
/// span tension datasets renamed `*_added_tension`, as they hold h*).
pub const FORMAT: &str = "gallop-results-2";

/// The added chord tension h* of each span, per step.
const SPAN_ADDED_TENSION: &str = "transient/span_added_tension";
/// The same per element.
const ELEMENT_ADDED_TENSION: &str = "transient/element_added_tension";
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

/// Values per chunk of a rank-1 per-step field with `row` values per step,
/// written `chunk_steps` steps at a time: those steps whole when they fit in
/// [`MAX_CHUNK_VALUES`]. A wider step (`chunk_steps` is then 1) is split into
/// `k` equal chunks of at most [`CHUNK_VALUES`], `k` a divisor of `row` between
/// the fewest chunks `k0` and `2 k0`, so that every step starts a chunk; a
/// `row` without such a divisor gets chunks of `⌈row / k0⌉`, and each step's
/// append then re-encodes the partial chunk it starts in.
pub fn chunk_values(row: usize, chunk_steps: usize) -> usize {
    let whole = (row * chunk_steps).max(1);
    if whole <= MAX_CHUNK_VALUES {
        return whole;
    }
    let k0 = row.div_ceil(CHUNK_VALUES);
    (k0..=2 * k0)
        .find(|&k| row.is_multiple_of(k))
        .map_or(row.div_ceil(k0), |k| row / k)
}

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

/// Checks the header's arrays against each other before anything is written.
fn validate_header(path: &Path, h: &ResultsHeader) -> Result<()> {
    let m = &h.mesh;
    let n = m.nodes.len();
    check_finite(path, "mesh.nodes", m.nodes.iter().flatten().copied())?;
    if m.node_span.len() != n {
        return Err(invalid(
            path,
            format!("{} node spans for {n} nodes", m.node_span.len()),
        ));
    }
    if m.element_span.len() != m.elements.len() {
        return Err(invalid(
            path,
            format!(
                "{} element spans for {} elements",
                m.element_span.len(),
                m.elements.len()
            ),
        ));
    }
    if let Some(e) = m.elements.iter().position(|el| el[0] >= n || el[1] >= n) {
        return Err(invalid(
            path,
            format!("element {e} refers to a node beyond the {n} nodes"),
        ));
    }
    if !m.dofs.names.is_empty() || !m.dofs.equations.is_empty() {
        let d = m.dofs.names.len();
        if m.dofs.equations.len() != n || m.dofs.equations.iter().any(|r| r.len() != d) {
            return Err(invalid(
                path,
                format!("the DOF map must have {n} rows of {d} equations"),
            ));
        }
    }
    for s in &h.statics {
        check_finite(
            path,
            &format!("static.{}", s.name),
            s.values.iter().copied(),
        )?;
        if s.name.is_empty() || s.name.contains('/') || s.name.contains('.') {
            return Err(invalid(path, format!("static series name `{}`", s.name)));
        }
    }
    if let Some(md) = &h.modes {
        let k = md.omega.len();
        if k == 0 || md.family.len() != k || md.shapes.len() != k {
            return Err(invalid(
                path,
                format!(
                    "modes: {k} frequencies, {} families, {} shapes (need the same number, at least one)",
                    md.family.len(),
                    md.shapes.len()
                ),
            ));
        }
        if md.shapes.iter().any(|s| s.len() != n) {
            return Err(invalid(path, format!("modes: each shape needs {n} nodes")));
        }
        check_finite(path, "modes.omega", md.omega.iter().copied())?;
        check_finite(
            path,
            "modes.shapes",
            md.shapes.iter().flatten().flatten().copied(),
        )?;
    }
    if let Some(st) = &h.stability {
        let j = st.wind_speed.len();
        if j == 0
            || st.labels.is_empty()
            || st.labels.len() != st.damping_ratio.len()
            || st.damping_ratio.iter().any(|r| r.len() != j)
        {
            return Err(invalid(
                path,
                "stability: need one label and one damping ratio per wind speed for each mode"
                    .to_string(),
            ));
        }
    }
    if let Some(dh) = &h.den_hartog {
        if dh.alpha.is_empty() || dh.alpha.len() != dh.criterion.len() {
            return Err(invalid(
                path,
                "den Hartog: need as many criterion values as angles (at least one)".to_string(),
            ));
        }
    }
    Ok(())
}

/// `each_mode`: also store each mode's shape whole (`/modes/shape_<i>`), the
/// form meshio reads from the sidecar of a file without a transient.
fn add_header(b: &mut FileBuilder, h: &ResultsHeader, each_mode: bool) {
    b.set_attr("format", vstr(FORMAT));
    b.set_attr("title", vstr(&h.case.title));
    b.set_attr("gallop_version", vstr(env!("CARGO_PKG_VERSION")));
    b.set_attr("axes", vstr(AXES));

    let mut case = b.create_group("case");
    case.set_attr("title", vstr(&h.case.title));
    case.set_attr("source", vstr(&h.case.source));
    case.set_attr("text", vstr(&h.case.text));
    let mut params = case.create_group("parameters");
    for (key, value) in &h.case.parameters {
        params.set_attr(key, param_attr(value));
    }
    case.add_group(params.finish());
    b.add_group(case.finish());

    let m = &h.mesh;
    let n = m.nodes.len();
    let e = m.elements.len();
    let mut mesh = b.create_group("mesh");
    f64_dataset(
        &mut mesh,
        "nodes",
        &flatten3(&m.nodes),
        &[n, 3],
        "m",
        "node coordinates (x, y, z) at static equilibrium",
    );
    let elements: Vec<i64> = m.elements.iter().flatten().map(|&i| i as i64).collect();
    i64_dataset(
        &mut mesh,
        "elements",
        &elements,
        &[e, 2],
        "two-node elements, 0-based node indices",
    );
    i64_dataset(
        &mut mesh,
        "node_span",
        &as_i64(&m.node_span),
        &[n],
        "0-based span of each node",
    );
    i64_dataset(
        &mut mesh,
        "element_span",
        &as_i64(&m.element_span),
        &[e],
        "0-based span of each element",
    );
    let d = m.dofs.names.len();
    let eq: Vec<i64> = m.dofs.equations.iter().flatten().copied().collect();
    i64_dataset(
        &mut mesh,
        "dof_map",
        &eq,
        &[if d == 0 { 0 } else { n }, d],
        "global equation number of each DOF of each node (-1: constrained); columns named by the attribute `dof_names` of /mesh",
    );
    if d > 0 {
        mesh.set_attr(
            "dof_names",
            AttrValue::VarLenStringArray(m.dofs.names.clone()),
        );
    }
    b.add_group(mesh.finish());

    let mut statics = b.create_group("static");
    for s in &h.statics {
        f64_dataset(
            &mut statics,
            &s.name,
            &s.values,
            &[s.values.len()],
            &s.units,
            &s.description,
        );
    }
    b.add_group(statics.finish());

    if let Some(md) = &h.modes {
        add_modes(b, md, n, each_mode);
    }
    if let Some(st) = &h.stability {
        add_stability(b, st);
    }
    if let Some(dh) = &h.den_hartog {
        add_den_hartog(b, dh);
    }
}

fn add_modes(b: &mut FileBuilder, md: &ModesData, n: usize, each_mode: bool) {
    let k = md.omega.len();
    let mut g = b.create_group("modes");
    f64_dataset(
        &mut g,
        "omega",
        &md.omega,
        &[k],
        "rad/s",
        "circular natural frequency",
    );
    let f: Vec<f64> = md.omega.iter().map(|w| w / std::f64::consts::TAU).collect();
    f64_dataset(&mut g, "frequency", &f, &[k], "Hz", "natural frequency");
    string_dataset(&mut g, "family", &md.family, "family of each mode");
    let shapes: Vec<f64> = md.shapes.iter().flat_map(|s| flatten3(s)).collect();
    f64_dataset(
        &mut g,
        "shapes",
        &shapes,
        &[k, n, 3],
        "kg^-1/2",
        "mode shapes [mode × node × (x, y, z)], mass-normalised (φᵀ M φ = 1 with M in kg, \
         so per unit modal coordinate of 1 kg^1/2·m)",
    );
    if each_mode {
        for (i, shape) in md.shapes.iter().enumerate() {
            f64_dataset(
                &mut g,
                &xdmf::mode_dataset(i),
                &flatten3(shape),
                &[n, 3],
                "kg^-1/2",
                &format!(
                    "shape of mode {} [node × (x, y, z)], /modes/shapes[{i}] whole for the XDMF sidecar",
                    i + 1
                ),
            );
        }
    }
    b.add_group(g.finish());
}

fn add_stability(b: &mut FileBuilder, st: &StabilityData) {
    let (k, j) = (st.labels.len(), st.wind_speed.len());
    let mut g = b.create_group("stability");
    f64_dataset(
        &mut g,
        "wind_speed",
        &st.wind_speed,
        &[j],
        "m/s",
        "mean wind speed",
    );
    let z: Vec<f64> = st.damping_ratio.iter().flatten().copied().collect();
    f64_dataset(
        &mut g,
        "damping_ratio",
        &z,
        &[k, j],
        "1",
        "damping ratio [mode × wind speed]; negative: the mode gallops",
    );
    string_dataset(&mut g, "label", &st.labels, "label of each mode");
    b.add_group(g.finish());
}

fn add_den_hartog(b: &mut FileBuilder, dh: &DenHartogData) {
    let a = dh.alpha.len();
    let mut g = b.create_group("aero");
    f64_dataset(&mut g, "alpha", &dh.alpha, &[a], "rad", "angle of attack");
    f64_dataset(
        &mut g,
        "den_hartog",
        &dh.criterion,
        &[a],
        "1/rad",
        "Den Hartog criterion dC_L/dα + C_D; negative: galloping possible",
    );
    b.add_group(g.finish());
}

/// Writes `b` to `path` through the temporary sibling and a rename.
fn write_atomically(b: FileBuilder, path: &Path) -> Result<()> {
    let tmp = temporary_path(path);
    // Nothing half-written stays behind, not even under the temporary name.
    let cleanup = |reason: String| {
        let _ = std::fs::remove_file(&tmp);
        output_error(path, reason)
    };
    b.write(&tmp)
        .map_err(|e| cleanup(format!("cannot write {}: {e}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| cleanup(format!("cannot rename: {e}")))
}

/// `results.h5` → `results.incomplete.h5`, as the CSV files of a run that
/// stopped early are named.
fn incomplete_path(path: &Path) -> PathBuf {
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    match path.extension() {
        Some(ext) => path.with_file_name(format!("{stem}.incomplete.{}", ext.to_string_lossy())),
        None => path.with_file_name(format!("{stem}.incomplete")),
    }
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Writes a results file without a transient (`gallop modes`, `gallop
/// stability`): `/case`, `/mesh`, `/static` and whichever of `/modes`,
/// `/stability`, `/aero` the header carries, with `complete = 1`; and, when
/// there are modes, the XDMF sidecar with one grid per mode shape. Both go
/// through a temporary name and a rename.
///
/// # Errors
///
/// [`Error::Output`] naming the path if the header's arrays disagree or a
/// file cannot be written.
pub fn write_results(path: &Path, header: &ResultsHeader) -> Result<WrittenFiles> {
    validate_header(path, header)?;
    let mut b = FileBuilder::new();
    add_header(&mut b, header, true);
    b.set_attr("complete", AttrValue::U8(1));
    b.set_attr("status", vstr("finished"));
    b.set_attr("steps_written", AttrValue::U64(0));
    write_atomically(b, path)?;
    let (xdmf, steps) = write_sidecar(path)?;
    Ok(WrittenFiles {
        hdf5: path.to_path_buf(),
        xdmf,
        steps,
    })
}

/// (Re)writes the XDMF sidecar of a results file from what the file holds:
/// the transient's steps written so far, or else one grid per mode. Returns
/// the sidecar's path (`None` when there is nothing to show: no elements,
/// or neither a transient nor modes) and the number of transient steps.
/// [`ResultWriter`] and [`write_results`] call it; call it yourself to make
/// a killed run's file viewable in ParaView.
///
/// # Errors
///
/// [`Error::Output`] naming the path if the file cannot be read or the
/// sidecar written.
pub fn write_sidecar(path: &Path) -> Result<(Option<PathBuf>, usize)> {
    let file = open(path)?;
    let nodes = shape_in(&file, path, "mesh/nodes")?
        .first()
        .copied()
        .unwrap_or(0);
    let elements = shape_in(&file, path, "mesh/elements")?
        .first()
        .copied()
        .unwrap_or(0);
    let x = xdmf::sidecar_path(path);
    let name = file_name(path);
    if elements == 0 {
        return Ok((None, 0));
    }
    if has(&file, "transient/time") {
        let times = read_f64_in(&file, path, "transient/time")?;
        xdmf::write_transient(
            &x,
            &XdmfTransient {
                hdf5_name: &name,
                nodes,
                elements,
                times: &times,
            },
        )?;
        return Ok((Some(x), times.len()));
    }
    if has(&file, "modes/frequency") {
        let frequencies = read_f64_in(&file, path, "modes/frequency")?;
        xdmf::write_modes(
            &x,
            &XdmfModes {
                hdf5_name: &name,
                nodes,
                elements,
                frequencies: &frequencies,
            },
        )?;
        return Ok((Some(x), 0));
    }
    Ok((None, 0))
}

/// Buffers of the steps not yet in the file.
#[derive(Debug, Default)]
struct Pending {
    time: Vec<f64>,
    displacement: Vec<f64>,
    velocity: Vec<f64>,
    span_added_tension: Vec<f64>,
    element_added_tension: Vec<f64>,
    monitors: Vec<f64>,
    support_reaction: Vec<f64>,
}

impl Pending {
    fn clear(&mut self) {
        self.time.clear();
        self.displacement.clear();
        self.velocity.clear();
        self.span_added_tension.clear();
        self.element_added_tension.clear();
        self.monitors.clear();
        self.support_reaction.clear();
    }
}

/// Streams a transient to an HDF5 file as the run goes; see the module docs
/// for the layout and the rules on incomplete files.
///
/// ```no_run
/// # use gallop::output::{ResultWriter, ResultsHeader, TransientSetup};
/// # fn demo(header: &ResultsHeader, u: &[[f64; 3]], v: &[[f64; 3]]) -> gallop::Result<()> {
/// let mut w = ResultWriter::create("results.h5".as_ref(), header, &TransientSetup::default())?;
/// w.append(0.0, u, v, &[25_000.0], &[], &[])?;
/// w.finish(&[])?;
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct ResultWriter {
    path: PathBuf,
    file: Option<File>,
    nodes: usize,
    spans: usize,
    element_span: Vec<usize>,
    monitors: usize,
    supports: usize,
    chunk_steps: usize,
    pending: Pending,
    steps_written: usize,
    last_written: f64,
    last_appended: f64,
    metrics_after: f64,
    /// Running extremes of each monitor's motion.
    orbits: Vec<Extremes>,
    /// The run's summary and its JSON text, for `/transient/summary`.
    summary: Option<(serde_json::Value, String)>,
}

impl ResultWriter {
    /// Writes the header (`/case`, `/mesh`, `/static`, optional `/modes` …)
    /// and empty `/transient` datasets to `path` (through `path.tmp` and a
    /// rename), then opens it for appending. The file says `complete = 0`
    /// from here until [`finish`](Self::finish).
    ///
    /// # Errors
    ///
    /// [`Error::Output`] naming the path if the header is inconsistent, a
    /// monitor names a node beyond the mesh, or the file cannot be written.
    pub fn create(path: &Path, header: &ResultsHeader, setup: &TransientSetup) -> Result<Self> {
        validate_header(path, header)?;
        let n = header.mesh.nodes.len();
        let e = header.mesh.elements.len();
        let spans = header.mesh.span_count();
        let m = setup.monitors.len();
        if n == 0 {
            return Err(invalid(path, "the mesh has no nodes".to_string()));
        }
        if let Some(bad) = setup.monitors.iter().find(|mi| mi.node >= n) {
            return Err(invalid(
                path,
                format!("monitor `{}` follows node {} of {n}", bad.label, bad.node),
            ));
        }
        if !setup.metrics_after.is_finite() {
            return Err(invalid(path, "metrics_after is not finite".to_string()));
        }
        // Whole steps per chunk, sized by the widest field.
        let widest = [3 * n, 3 * m, e, spans, 3 * setup.supports]
            .into_iter()
            .max()
            .unwrap_or(1);
        let chunk_steps = (CHUNK_VALUES / widest.max(1)).max(1);
        let mut b = FileBuilder::new();
        add_header(&mut b, header, false);
        b.set_attr("complete", AttrValue::U8(0));
        b.set_attr("status", vstr("running"));
        b.set_attr("steps_written", AttrValue::U64(0));
        // 0 with no step written; NaN would read as a result.
        b.set_attr("last_time", AttrValue::F64(0.0));
        add_transient(&mut b, chunk_steps, n, e, spans, setup);
        write_atomically(b, path)?;
        // A sidecar or meshio series left by an earlier run would describe
        // other steps.
        let series = meshio::series_path(path);
        for old in [
            xdmf::sidecar_path(path),
            xdmf::sidecar_path(&series),
            series,
        ] {
            match std::fs::remove_file(&old) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(output_error(
                        path,
                        format!("cannot remove the old {}: {e}", old.display()),
                    ))
                }
                _ => {}
            }
        }
        let file = File::open_rw_with_options(
            path,
            FileAccessProperties::new().with_sync_policy(SyncPolicy::OnClose),
        )
        .map_err(|e| output_error(path, format!("cannot reopen for appending: {e}")))?;
        Ok(ResultWriter {
            path: path.to_path_buf(),
            file: Some(file),
            nodes: n,
            spans,
            element_span: header.mesh.element_span.clone(),
            monitors: m,
            supports: setup.supports,
            chunk_steps,
            pending: Pending::default(),
            steps_written: 0,
            last_written: f64::NAN,
            last_appended: f64::NEG_INFINITY,
            metrics_after: setup.metrics_after,
            orbits: vec![Extremes::EMPTY; m],
            summary: None,
        })
    }

    /// Keeps `summary` (any `Serialize` value: `gallop run` gives the summary
    /// `--json` prints) to be stored under `/transient/summary` when the file
    /// is closed ([`finish`](Self::finish), [`mark_incomplete`](Self::mark_incomplete)
    /// or a drop), in the commit that sets `complete`: its JSON text as the
    /// attribute `json`, and its members as groups and attributes (the
    /// mapping is in docs/output.md). A second call replaces the first.
    ///
    /// # Errors
    ///
    /// [`Error::Output`] if the value does not serialise to JSON.
    pub fn set_summary<S: Serialize + ?Sized>(&mut self, summary: &S) -> Result<()> {
        let fail = |e: serde_json::Error| output_error(&self.path, format!("the summary: {e}"));
        let text = serde_json::to_string_pretty(summary).map_err(fail)?;
        let value = serde_json::to_value(summary).map_err(fail)?;
        self.summary = Some((value, text));
        Ok(())
    }

    /// Output steps buffered a chunk at a time (the writer's memory is this
    /// many steps of every field, whatever the run length).
    pub fn chunk_steps(&self) -> usize {
        self.chunk_steps
    }

    /// Records one output step. `displacement` and `velocity` (m, m/s) are
    /// relative to the static state, one entry per node; `span_tension_h`
    /// (N, the added chord tension h*, not the total) has one entry per span; `monitors` (m) one displacement per
    /// monitor of the [`TransientSetup`]; `support_reaction` (N, global
    /// (x, y, z)) one per support of the setup (none for a setup without
    /// supports).
    ///
    /// # Errors
    ///
    /// [`Error::Output`] if a length is wrong, a value is not finite (the
    /// step is then not recorded, so the file stays clean for
    /// [`mark_incomplete`](Self::mark_incomplete)), time does not increase, or
    /// the file cannot be written.
    pub fn append(
        &mut self,
        t: f64,
        displacement: &[[f64; 3]],
        velocity: &[[f64; 3]],
        span_tension_h: &[f64],
        monitors: &[[f64; 3]],
        support_reaction: &[[f64; 3]],
    ) -> Result<()> {
        let path = self.path.clone();
        let lengths = [
            ("displacement", displacement.len(), self.nodes),
            ("velocity", velocity.len(), self.nodes),
            ("span_tension_h", span_tension_h.len(), self.spans),
            ("monitors", monitors.len(), self.monitors),
            ("support_reaction", support_reaction.len(), self.supports),
        ];
        for (what, got, want) in lengths {
            if got != want {
                return Err(invalid(
                    &path,
                    format!("at t = {t} s: {got} values of {what}, expected {want}"),
                ));
            }
        }
        if !t.is_finite() || t <= self.last_appended {
            return Err(invalid(
                &path,
                format!("time {t} s does not follow {} s", self.last_appended),
            ));
        }
        let at = |what: &str| format!("{what} at t = {t} s");
        check_finite(
            &path,
            &at("displacement"),
            displacement.iter().flatten().copied(),
        )?;
        check_finite(&path, &at("velocity"), velocity.iter().flatten().copied())?;
        check_finite(&path, &at("span_tension_h"), span_tension_h.iter().copied())?;
        check_finite(&path, &at("monitors"), monitors.iter().flatten().copied())?;
        check_finite(
            &path,
            &at("support_reaction"),
            support_reaction.iter().flatten().copied(),
        )?;
        if self.file.is_none() {
            return Err(output_error(&path, "the writer is already closed"));
        }
        let p = &mut self.pending;
        p.time.push(t);
        p.displacement.extend(displacement.iter().flatten());
        p.velocity.extend(velocity.iter().flatten());
        p.span_added_tension.extend_from_slice(span_tension_h);
        p.element_added_tension.extend(
            self.element_span
                .iter()
                .map(|&s| span_tension_h.get(s).copied().unwrap_or(f64::NAN)),
        );
        p.monitors.extend(monitors.iter().flatten());
        p.support_reaction.extend(support_reaction.iter().flatten());
        if t >= self.metrics_after {
            for (o, d) in self.orbits.iter_mut().zip(monitors) {
                o.add([d[1], d[2]]);
            }
        }
        self.last_appended = t;
        if self.pending.time.len() >= self.chunk_steps {
            self.flush()?;
        }
        Ok(())
    }

    /// Appends the buffered steps to the file and updates `last_time` and
    /// `steps_written`.
    fn flush(&mut self) -> Result<()> {
        let Some(file) = &self.file else {
            return Ok(());
        };
        if self.pending.time.is_empty() {
            return Ok(());
        }
        let path = &self.path;
        let p = &self.pending;
        let mut fields: Vec<(&str, &[f64])> = vec![
            ("transient/displacement", &p.displacement),
            ("transient/velocity", &p.velocity),
            (SPAN_ADDED_TENSION, &p.span_added_tension),
            (ELEMENT_ADDED_TENSION, &p.element_added_tension),
        ];
        if self.monitors > 0 {
            fields.push(("transient/monitors/displacement", &p.monitors));
        }
        if self.supports > 0 {
            fields.push(("transient/support_reaction", &p.support_reaction));
        }
        // `time` last: its length is the number of complete steps.
        fields.push(("transient/time", &p.time));
        for (name, data) in fields {
            if data.is_empty() {
                continue;
            }
            let mut ds = file
                .dataset(name)
                .map_err(|e| output_error(path, format!("{name}: {e}")))?;
            ds.append(data)
                .map_err(|e| output_error(path, format!("cannot append to {name}: {e}")))?;
        }
        if self.monitors > 0 {
            write_orbits(file, path, &self.orbits)?;
        }
        self.steps_written += p.time.len();
        self.last_written = p.time.last().copied().unwrap_or(self.last_written);
        let root = file.root();
        let set = |name: &str, v: AttrValue| {
            root.set_attr(name, v)
                .map_err(|e| output_error(path, format!("attribute {name}: {e}")))
        };
        set("last_time", AttrValue::F64(self.last_written))?;
        set("steps_written", AttrValue::U64(as_u64(self.steps_written)))?;
        file.commit()
            .map_err(|e| output_error(path, format!("cannot commit: {e}")))?;
        self.pending.clear();
        Ok(())
    }

    /// Flushes, writes the orbit metrics and the final attributes, closes
    /// the file and writes the XDMF sidecar.
    fn close(
        &mut self,
        complete: bool,
        status: &str,
        summary: &[(String, ParamValue)],
    ) -> Result<WrittenFiles> {
        let flushed = self.flush();
        let Some(file) = self.file.take() else {
            return Err(output_error(&self.path, "the writer is already closed"));
        };
        let path = self.path.clone();
        let result = (|| {
            flushed?;
            let root = file.root();
            let set = |name: &str, v: AttrValue| {
                root.set_attr(name, v)
                    .map_err(|e| output_error(&path, format!("attribute {name}: {e}")))
            };
            set("complete", AttrValue::U8(u8::from(complete)))?;
            set("status", vstr(status))?;
            set("last_time", AttrValue::F64(self.last_written))?;
            set("steps_written", AttrValue::U64(as_u64(self.steps_written)))?;
            let g = file
                .group("transient")
                .map_err(|e| output_error(&path, format!("/transient: {e}")))?;
            for (key, value) in summary {
                g.set_attr(key, param_attr(value))
                    .map_err(|e| output_error(&path, format!("attribute {key}: {e}")))?;
            }
            if let Some((value, text)) = &self.summary {
                let fail =
                    |e: hdf5_pure::Error| output_error(&path, format!("/transient/summary: {e}"));
                let s = g.create_group("summary").map_err(fail)?;
                s.set_attr("json", vstr(text)).map_err(fail)?;
                match value {
                    serde_json::Value::Object(members) => members
                        .iter()
                        .try_for_each(|(k, v)| summary::stage(&s, k, v))
                        .map_err(fail)?,
                    other => summary::stage(&s, "value", other).map_err(fail)?,
                }
            }
            file.commit()
                .map_err(|e| output_error(&path, format!("cannot commit: {e}")))?;
            file.close()
                .map_err(|e| output_error(&path, format!("cannot close: {e}")))
        })();
        if let Err(e) = result {
            // A file whose status could not be written (a full disk) would
            // still say "running": moved off its name, it cannot pass for a
            // run in progress, nor for a finished one.
            let moved = incomplete_path(&path);
            return Err(match std::fs::rename(&path, &moved) {
                Ok(()) => Error::Output(format!("{e}; the file is left as {}", moved.display())),
                Err(_) => e,
            });
        }
        let (xdmf, steps) = write_sidecar(&path)?;
        Ok(WrittenFiles {
            hdf5: path,
            xdmf,
            steps,
        })
    }

    /// Completes the run: flushes, stores the orbit metrics (extremes and
    /// peak-to-peak amplitudes of each monitor after `metrics_after`) and
    /// `summary` (as attributes of `/transient`; a richer summary goes to
    /// `/transient/summary` through [`set_summary`](Self::set_summary)),
    /// sets `complete = 1` and
    /// writes the XDMF sidecar.
    ///
    /// # Errors
    ///
    /// [`Error::Output`] naming the path if the file cannot be written.
    pub fn finish(mut self, summary: &[(String, ParamValue)]) -> Result<WrittenFiles> {
        self.close(true, "finished", summary)
    }

    /// Ends a run that failed or was interrupted: flushes what was recorded,
    /// keeps `complete = 0`, sets `status = "incomplete: <reason>"` and
    /// `last_time` to the last step written, and writes the XDMF sidecar
    /// for the steps written.
    ///
    /// # Errors
    ///
    /// [`Error::Output`] naming the path if the file cannot be written.
    pub fn mark_incomplete(mut self, reason: &str) -> Result<WrittenFiles> {
        self.close(false, &format!("incomplete: {reason}"), &[])
    }
}

impl Drop for ResultWriter {
    /// A writer dropped without [`finish`](ResultWriter::finish) (an early
    /// return on an error, a panic) marks its file incomplete; the error of
    /// that last write has nowhere to go and is dropped.
    fn drop(&mut self) {
        if self.file.is_some() {
            let _ = self.close(
                false,
                "incomplete: the run ended without finishing its output",
                &[],
            );
        }
    }
}

/// Writes the monitors' orbit extremes over the steps recorded so far, so
/// that a file cut short (a killed run) holds the extremes of the steps it
/// holds rather than placeholders.
fn write_orbits(file: &File, path: &Path, orbits: &[Extremes]) -> Result<()> {
    // NaN, the file's missing value, for a monitor without a sample yet.
    let finite = |x: f64| if x.is_finite() { x } else { f64::NAN };
    let each = |value: &dyn Fn(&Extremes) -> f64| orbits.iter().map(|o| finite(value(o))).collect();
    let metrics: [(&str, Vec<f64>); 6] = [
        ("y_min", each(&|o| o.min[0])),
        ("y_max", each(&|o| o.max[0])),
        ("z_min", each(&|o| o.min[1])),
        ("z_max", each(&|o| o.max[1])),
        ("y_peak_to_peak", each(&|o| o.max[0] - o.min[0])),
        ("z_peak_to_peak", each(&|o| o.max[1] - o.min[1])),
    ];
    for (name, values) in metrics {
        let full = format!("transient/monitors/orbit/{name}");
        let mut ds = file
            .dataset(&full)
            .map_err(|e| output_error(path, format!("{full}: {e}")))?;
        ds.write(&values)
            .map_err(|e| output_error(path, format!("cannot write {full}: {e}")))?;
    }
    Ok(())
}

/// The last component of a dataset path.
fn leaf(path: &str) -> &str {
    path.rsplit('/').next().unwrap_or(path)
}

fn appendable(
    g: &mut GroupBuilder,
    name: &str,
    row_shape: &[usize],
    chunk_steps: usize,
    units: &str,
    description: &str,
) {
    let row: usize = row_shape.iter().product();
    let ds = g.create_dataset(name);
    ds.with_f64_data(&[])
        .with_shape(&[0])
        .with_maxshape(&[MaxExtent::Unlimited])
        .with_chunks(&[as_u64(chunk_values(row, chunk_steps))])
        .with_shuffle()
        .with_deflate(DEFLATE_LEVEL);
    describe(ds, units, description);
    let shape: Vec<i64> = row_shape.iter().map(|&s| s as i64).collect();
    ds.set_attr("row_shape", AttrValue::I64Array(shape));
}

fn add_transient(
    b: &mut FileBuilder,
    chunk_steps: usize,
    n: usize,
    e: usize,
    spans: usize,
    setup: &TransientSetup,
) {
    let monitors = &setup.monitors;
    let mut g = b.create_group("transient");
    appendable(
        &mut g,
        "time",
        &[],
        chunk_steps,
        "s",
        "time of each output step",
    );
    appendable(
        &mut g,
        "displacement",
        &[n, 3],
        chunk_steps,
        "m",
        "node displacement from the static state, [step × node × (x, y, z)] flattened row-major",
    );
    appendable(
        &mut g,
        "velocity",
        &[n, 3],
        chunk_steps,
        "m/s",
        "node velocity, [step × node × (x, y, z)] flattened row-major",
    );
    appendable(
        &mut g,
        leaf(SPAN_ADDED_TENSION),
        &[spans],
        chunk_steps,
        "N",
        "h*, the tension the motion adds to the static tension of each span (chord \
         component, uniform along the span; the static tension is under /static), \
         [step × span] flattened row-major",
    );
    appendable(
        &mut g,
        leaf(ELEMENT_ADDED_TENSION),
        &[e],
        chunk_steps,
        "N",
        "h* of the span of each element (as span_added_tension, one value per element \
         for ParaView), [step × element] flattened row-major",
    );
    if setup.supports > 0 {
        appendable(
            &mut g,
            "support_reaction",
            &[setup.supports, 3],
            chunk_steps,
            "N",
            "force of the conductor system on each support (static plus dynamic), \
             [step × support × (x, y, z)] flattened row-major, supports in case order",
        );
    }
    if !monitors.is_empty() {
        let m = monitors.len();
        let mut mg = g.create_group("monitors");
        let labels: Vec<String> = monitors.iter().map(|mi| mi.label.clone()).collect();
        string_dataset(&mut mg, "label", &labels, "label of each monitor");
        let nodes: Vec<usize> = monitors.iter().map(|mi| mi.node).collect();
        let spans: Vec<usize> = monitors.iter().map(|mi| mi.span).collect();
        i64_dataset(
            &mut mg,
            "node",
            &as_i64(&nodes),
            &[m],
            "0-based node of each monitor",
        );
        i64_dataset(
            &mut mg,
            "span",
            &as_i64(&spans),
            &[m],
            "0-based span of each monitor",
        );
        appendable(
            &mut mg,
            "displacement",
            &[m, 3],
            chunk_steps,
            "m",
            "monitor displacement from the static state, [step × monitor × (x, y, z)] flattened row-major",
        );
        let mut og = mg.create_group("orbit");
        let nan = vec![f64::NAN; m];
        for (name, what) in [
            ("y_min", "least horizontal displacement"),
            ("y_max", "largest horizontal displacement"),
            ("z_min", "least vertical displacement"),
            ("z_max", "largest vertical displacement"),
            ("y_peak_to_peak", "horizontal peak-to-peak amplitude"),
            ("z_peak_to_peak", "vertical peak-to-peak amplitude"),
        ] {
            f64_dataset(
                &mut og,
                name,
                &nan,
                &[m],
                "m",
                &format!(
                    "{what} of each monitor after `metrics_after`, over the steps written \
                     (NaN before the first steps after it are)"
                ),
            );
        }
        mg.add_group(og.finish());
        g.add_group(mg.finish());
    }
    b.add_group(g.finish());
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

/// One monitor's record, read back.
#[derive(Debug, Clone, PartialEq)]
pub struct MonitorRecord {
    pub label: String,
    pub node: usize,
    pub span: usize,
    /// m, displacement components (x, y, z) at each step.
    pub displacement: [Vec<f64>; 3],
}

/// The light part of a transient: everything but the full fields, which
/// [`read_field_steps`] reads a window at a time.
#[derive(Debug, Clone, PartialEq)]
pub struct TransientRecord {
    pub title: String,
    pub complete: bool,
    pub status: String,
    /// s, last time written (NaN if no step was).
    pub last_time: f64,
    /// s, time of each step.
    pub time: Vec<f64>,
    pub nodes: usize,
    /// m, node coordinates at the static state.
    pub mesh_nodes: Vec<[f64; 3]>,
    /// N, the added chord tension h* (`/transient/span_added_tension`),
    /// `span_tension_h[span][step]`.
    pub span_tension_h: Vec<Vec<f64>>,
    pub monitors: Vec<MonitorRecord>,
    /// N, `support_reaction[support][step]` (x, y, z); empty if the file
    /// has none.
    pub support_reaction: Vec<Vec<[f64; 3]>>,
}

/// Reads the transient of a results file (complete or not), without the
/// displacement and velocity fields.
///
/// # Errors
///
/// [`Error::Output`] naming the path if it is not a gallop results file with
/// a transient.
pub fn read_transient(path: &Path) -> Result<TransientRecord> {
    let file = open(path)?;
    let attrs = file
        .root()
        .attrs()
        .map_err(|e| output_error(path, format!("root attributes: {e}")))?;
    if !has(&file, "transient/time") {
        return Err(output_error(path, "no transient in this file"));
    }
    let time = read_f64_in(&file, path, "transient/time")?;
    let steps = time.len();
    let mesh_nodes = to3(&read_f64_in(&file, path, "mesh/nodes")?);
    let nodes = mesh_nodes.len();
    let th = if has(&file, SPAN_ADDED_TENSION) {
        read_f64_in(&file, path, SPAN_ADDED_TENSION)?
    } else {
        read_f64_in(&file, path, SPAN_TENSION_FORMAT_1)?
    };
    let spans = shape_in(&file, path, "mesh/element_span")
        .and_then(|_| read_i64_in(&file, path, "mesh/element_span"))?
        .iter()
        .max()
        .map_or(0, |&s| s as usize + 1);
    let span_tension_h = (0..spans)
        .map(|s| {
            (0..steps)
                .filter_map(|i| th.get(i * spans + s).copied())
                .collect()
        })
        .collect();
    let mut monitors = Vec::new();
    if has(&file, "transient/monitors/label") {
        let labels = read_strings_in(&file, path, "transient/monitors/label")?;
        let node = read_i64_in(&file, path, "transient/monitors/node")?;
        let span = read_i64_in(&file, path, "transient/monitors/span")?;
        let d = read_f64_in(&file, path, "transient/monitors/displacement")?;
        let m = labels.len();
        for (k, label) in labels.into_iter().enumerate() {
            let comp = |c: usize| -> Vec<f64> {
                (0..steps)
                    .filter_map(|i| d.get((i * m + k) * 3 + c).copied())
                    .collect()
            };
            monitors.push(MonitorRecord {
                label,
                node: node.get(k).map_or(0, |&x| x as usize),
                span: span.get(k).map_or(0, |&x| x as usize),
                displacement: [comp(0), comp(1), comp(2)],
            });
        }
    }
    let mut support_reaction = Vec::new();
    if has(&file, "transient/support_reaction") {
        let name = "transient/support_reaction";
        let r = read_f64_in(&file, path, name)?;
        // The supports from the dataset's row shape [supports, 3]; a field
        // may run a chunk ahead of time.
        let supports = file
            .dataset(name)
            .and_then(|d| d.attrs())
            .ok()
            .and_then(|a| a.get("row_shape").and_then(AttrValue::to_u64s))
            .and_then(|shape| shape.first().map(|&s| s as usize))
            .filter(|&s| s > 0)
            .ok_or_else(|| output_error(path, format!("{name}: no usable row_shape attribute")))?;
        support_reaction = (0..supports)
            .map(|k| {
                (0..steps)
                    .filter_map(|i| {
                        let at = (i * supports + k) * 3;
                        r.get(at..at + 3).map(|x| [x[0], x[1], x[2]])
                    })
                    .collect()
            })
            .collect();
    }
    Ok(TransientRecord {
        title: attrs
            .get("title")
            .and_then(|a| a.as_str().map(str::to_string))
            .unwrap_or_default(),
        complete: attrs.get("complete").and_then(AttrValue::as_u64) == Some(1),
        status: attrs
            .get("status")
            .and_then(|a| a.as_str().map(str::to_string))
            .unwrap_or_default(),
        last_time: attrs
            .get("last_time")
            .and_then(AttrValue::as_f64)
            .unwrap_or(f64::NAN),
        time,
        nodes,
        mesh_nodes,
        span_tension_h,
        monitors,
        support_reaction,
    })
}

/// Reads `count` steps of a per-node field (`"displacement"` or
/// `"velocity"`) from `start`, touching only the chunks they lie in:
/// `result[step - start][node]`. Steps beyond the last are left out.
///
/// # Errors
///
/// [`Error::Output`] naming the path if the field is missing.
pub fn read_field_steps(
    path: &Path,
    field: &str,
    start: usize,
    count: usize,
) -> Result<Vec<Vec<[f64; 3]>>> {
    let file = open(path)?;
    let n = shape_in(&file, path, "mesh/nodes")?
        .first()
        .copied()
        .unwrap_or(0);
    let steps = shape_in(&file, path, "transient/time")?
        .first()
        .copied()
        .unwrap_or(0);
    let name = format!("transient/{field}");
    if !matches!(field, "displacement" | "velocity") || !has(&file, &name) {
        return Err(output_error(path, format!("no field `{field}`")));
    }
    let count = count.min(steps.saturating_sub(start));
    if count == 0 || n == 0 {
        return Ok(Vec::new());
    }
    let row = 3 * n;
    let flat = file
        .dataset(&name)
        .and_then(|d| d.read_f64_rows(as_u64(start * row), as_u64(count * row)))
        .map_err(|e| output_error(path, format!("{name}: {e}")))?;
    Ok(flat.chunks_exact(row).map(to3).collect())
}

/// Mode shapes read back.
#[derive(Debug, Clone, PartialEq)]
pub struct ModesRecord {
    pub title: String,
    /// m, node coordinates at the static state.
    pub nodes: Vec<[f64; 3]>,
    pub modes: ModesData,
}

/// Reads `/modes` and the mesh nodes.
///
/// # Errors
///
/// [`Error::Output`] naming the path if the file has no modes.
pub fn read_modes(path: &Path) -> Result<ModesRecord> {
    let file = open(path)?;
    if !has(&file, "modes/omega") {
        return Err(output_error(path, "no modes in this file"));
    }
    let nodes = to3(&read_f64_in(&file, path, "mesh/nodes")?);
    let omega = read_f64_in(&file, path, "modes/omega")?;
    let family = read_strings_in(&file, path, "modes/family")?;
    let flat = read_f64_in(&file, path, "modes/shapes")?;
    let n = nodes.len().max(1);
    let shapes = flat.chunks(3 * n).map(to3).collect();
    Ok(ModesRecord {
        title: title_in(&file, path)?,
        nodes,
        modes: ModesData {
            omega,
            family,
            shapes,
        },
    })
}

/// Reads `/stability`; returns the title and the data.
///
/// # Errors
///
/// [`Error::Output`] naming the path if the file has no stability scan.
pub fn read_stability(path: &Path) -> Result<(String, StabilityData)> {
    let file = open(path)?;
    if !has(&file, "stability/wind_speed") {
        return Err(output_error(path, "no stability scan in this file"));
    }
    let wind_speed = read_f64_in(&file, path, "stability/wind_speed")?;
    let labels = read_strings_in(&file, path, "stability/label")?;
    let flat = read_f64_in(&file, path, "stability/damping_ratio")?;
    let damping_ratio = flat
        .chunks(wind_speed.len().max(1))
        .map(<[f64]>::to_vec)
        .collect();
    Ok((
        title_in(&file, path)?,
        StabilityData {
            wind_speed,
            labels,
            damping_ratio,
        },
    ))
}

/// Reads `/aero` (the Den Hartog criterion); returns the title and the data.
///
/// # Errors
///
/// [`Error::Output`] naming the path if the file has no Den Hartog data.
pub fn read_den_hartog(path: &Path) -> Result<(String, DenHartogData)> {
    let file = open(path)?;
    if !has(&file, "aero/den_hartog") {
        return Err(output_error(path, "no Den Hartog data in this file"));
    }
    Ok((
        title_in(&file, path)?,
        DenHartogData {
            alpha: read_f64_in(&file, path, "aero/alpha")?,
            criterion: read_f64_in(&file, path, "aero/den_hartog")?,
        },
    ))
}
