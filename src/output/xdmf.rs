//! XDMF 3 sidecars that let ParaView (and meshio) open a results file: the
//! conductor as a polyline mesh read from `/mesh`, with time series of
//! node displacement and velocity and element tension, or one grid with a
//! node vector per mode shape (which `meshio.read` takes).
//!
//! The per-step data of a transient are hyperslabs into the HDF5 datasets,
//! so the sidecar holds no numbers besides times and offsets. They are
//! written in the `file:/path|start:stride:count:dims` form that ParaView's
//! XDMF3 reader takes; meshio's `TimeSeriesReader` reads whole datasets only,
//! which [`write_meshio_transient`] refers to in the per-step copy
//! `crate::output::hdf5::write_meshio_series` makes. ParaView's XDMF3 reader needs
//! `NodesPerElement="2"` on a `Polyline` topology (it aborts without it).
//! Sidecars are written to a temporary name and renamed into place.

use super::{output_error, temporary_path};
use crate::error::Result;
use std::fmt::Write as _;
use std::io::{BufWriter, Write as _};
use std::path::{Path, PathBuf};

/// `results.h5` → `results.xdmf`.
pub fn sidecar_path(hdf5: &Path) -> PathBuf {
    hdf5.with_extension("xdmf")
}

/// What a transient sidecar refers to.
#[derive(Debug, Clone, Copy)]
pub struct XdmfTransient<'a> {
    /// File name of the HDF5 file, relative to the sidecar (same directory).
    pub hdf5_name: &'a str,
    pub nodes: usize,
    pub elements: usize,
    /// s, time of each step written.
    pub times: &'a [f64],
    /// The file has `/transient/twist` (a mesh with twist DOFs).
    pub twist: bool,
    /// The file has `/transient/tension` (a nonlinear run).
    pub tension: bool,
}

impl XdmfTransient<'_> {
    /// The per-step arrays it shows: those of [`STEP_ARRAYS`] whose dataset
    /// the file has.
    pub(crate) fn arrays(&self) -> impl Iterator<Item = &'static StepArray> + '_ {
        STEP_ARRAYS.iter().filter(|a| match a.only {
            Some(Optional::Twist) => self.twist,
            Some(Optional::Tension) => self.tension,
            None => true,
        })
    }

    /// Values of one step of `array`.
    pub(crate) fn row(&self, array: &StepArray) -> usize {
        match (array.kind, array.centre) {
            ("Vector", "Node") => 3 * self.nodes,
            (_, "Node") => self.nodes,
            _ => self.elements,
        }
    }

    /// The XDMF dimensions of one step of `array`.
    fn dims(&self, array: &StepArray) -> String {
        match (array.kind, array.centre) {
            ("Vector", "Node") => format!("{} 3", self.nodes),
            _ => self.row(array).to_string(),
        }
    }
}

/// What a modes sidecar refers to.
#[derive(Debug, Clone, Copy)]
pub struct XdmfModes<'a> {
    pub hdf5_name: &'a str,
    pub nodes: usize,
    pub elements: usize,
    /// Hz, frequency of each mode (one grid each).
    pub frequencies: &'a [f64],
}

/// Escapes the characters XML gives a meaning to.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Opens the uniform grid `name` and writes the line mesh into it.
fn open_mesh_grid(out: &mut String, name: &str, h5: &str, nodes: usize, elements: usize) {
    let _ = write!(
        out,
        r#"    <Grid Name="{name}" GridType="Uniform">
      <Topology TopologyType="Polyline" NodesPerElement="2" NumberOfElements="{elements}">
        <DataItem Dimensions="{elements} 2" NumberType="Int" Precision="8" Format="HDF">{h5}:/mesh/elements</DataItem>
      </Topology>
      <Geometry GeometryType="XYZ">
        <DataItem Dimensions="{nodes} 3" NumberType="Float" Precision="8" Format="HDF">{h5}:/mesh/nodes</DataItem>
      </Geometry>
"#
    );
}

const INCLUDE_MESH: &str = r#"        <xi:include xpointer="xpointer(//Grid[@Name=&quot;conductor&quot;]/*[self::Topology or self::Geometry])"/>
"#;

/// A `Format="HDF"` item holding a hyperslab of the dataset `dataset` in
/// the form ParaView's XDMF3 reader takes, `file:/path|start:stride:count:dims`
/// (each field one integer per dimension of the dataset), presented with
/// dimensions `dims`. (An `ItemType="HyperSlab"` item reads as an array of
/// no type in ParaView 5.11.)
fn slab(out: &mut String, h5: &str, dataset: &str, select: [&[usize]; 4], dims: &str) {
    let join = |v: &[usize]| {
        v.iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(" ")
    };
    let [start, stride, count, space] = select.map(join);
    let _ = writeln!(
        out,
        r#"          <DataItem Dimensions="{dims}" NumberType="Float" Precision="8" Format="HDF">{h5}:{dataset}|{start}:{stride}:{count}:{space}</DataItem>"#
    );
}

/// The sidecar being written, under its temporary name, a piece at a time
/// (a long transient's sidecar is never held whole in memory).
struct Sink<'a> {
    path: &'a Path,
    tmp: PathBuf,
    file: BufWriter<std::fs::File>,
}

impl<'a> Sink<'a> {
    fn create(path: &'a Path) -> Result<Self> {
        let tmp = temporary_path(path);
        let file = std::fs::File::create(&tmp)
            .map_err(|e| output_error(path, format!("cannot create {}: {e}", tmp.display())))?;
        Ok(Sink {
            path,
            tmp,
            file: BufWriter::new(file),
        })
    }

    fn put(&mut self, text: &str) -> Result<()> {
        self.file.write_all(text.as_bytes()).map_err(|e| {
            // The caller gives up on the sidecar: its temporary file goes.
            let _ = std::fs::remove_file(&self.tmp);
            output_error(
                self.path,
                format!("cannot write {}: {e}", self.tmp.display()),
            )
        })
    }

    fn finish(self) -> Result<()> {
        let Sink { path, tmp, file } = self;
        // Closed before the rename; on any failure the temporary file goes.
        let fail = |reason: String| {
            let _ = std::fs::remove_file(&tmp);
            output_error(path, reason)
        };
        file.into_inner()
            .map_err(|e| fail(format!("cannot write {}: {}", tmp.display(), e.error())))?;
        std::fs::rename(&tmp, path).map_err(|e| fail(format!("cannot rename: {e}")))
    }
}

const HEAD: &str = r#"<?xml version="1.0" encoding="utf-8"?>
<Xdmf Version="3.0" xmlns:xi="http://www.w3.org/2001/XInclude">
  <Domain>
"#;
const TAIL: &str = "    </Grid>\n  </Domain>\n</Xdmf>\n";

/// A per-step array that only some results files have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Optional {
    /// `/transient/twist`: a mesh with twist DOFs.
    Twist,
    /// `/transient/tension`: a nonlinear run's actual element tensions.
    Tension,
}

/// A per-step array of a transient sidecar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct StepArray {
    /// Its name, also the dataset's name in a meshio series.
    pub name: &'static str,
    /// Its units.
    pub units: &'static str,
    /// `None` if every results file has it.
    pub only: Option<Optional>,
    /// XDMF attribute type (`Vector`, `Scalar`).
    pub kind: &'static str,
    /// XDMF centre (`Node`, `Cell`).
    pub centre: &'static str,
    /// The dataset of the results file holding every step.
    pub dataset: &'static str,
}

/// The per-step arrays of a transient sidecar; only files with twist DOFs
/// have the twist (rad, a node scalar), only nonlinear runs the element
/// tension (N, a cell scalar) ([`XdmfTransient::arrays`]).
pub(crate) const STEP_ARRAYS: [StepArray; 5] = [
    StepArray {
        name: "displacement",
        units: "m",
        only: None,
        kind: "Vector",
        centre: "Node",
        dataset: "/transient/displacement",
    },
    StepArray {
        name: "velocity",
        units: "m/s",
        only: None,
        kind: "Vector",
        centre: "Node",
        dataset: "/transient/velocity",
    },
    StepArray {
        name: "added_tension",
        units: "N",
        only: None,
        kind: "Scalar",
        centre: "Cell",
        dataset: "/transient/element_added_tension",
    },
    StepArray {
        name: "tension",
        units: "N",
        only: Some(Optional::Tension),
        kind: "Scalar",
        centre: "Cell",
        dataset: "/transient/tension",
    },
    StepArray {
        name: "twist",
        units: "rad",
        only: Some(Optional::Twist),
        kind: "Scalar",
        centre: "Node",
        dataset: "/transient/twist",
    },
];

/// Writes a temporal collection over the line mesh of `t`, one grid per
/// step with its [`XdmfTransient::arrays`]; `item(out, array, step)` writes
/// the data item of one array of one step.
fn write_series(
    path: &Path,
    t: &XdmfTransient,
    item: impl Fn(&mut String, &StepArray, usize),
) -> Result<()> {
    let h5 = escape(t.hdf5_name);
    let mut sink = Sink::create(path)?;
    let mut out = String::from(HEAD);
    open_mesh_grid(&mut out, "conductor", &h5, t.nodes, t.elements);
    out.push_str("    </Grid>\n");
    out.push_str(r#"    <Grid Name="transient" GridType="Collection" CollectionType="Temporal">"#);
    out.push('\n');
    for (i, time) in t.times.iter().enumerate() {
        sink.put(&out)?;
        out.clear();
        let _ = writeln!(out, r#"      <Grid Name="step {i}" GridType="Uniform">"#);
        out.push_str(INCLUDE_MESH);
        let _ = writeln!(out, r#"        <Time Value="{time}"/>"#);
        for array in t.arrays() {
            let StepArray {
                name, kind, centre, ..
            } = array;
            let _ = writeln!(
                out,
                r#"        <Attribute Name="{name}" AttributeType="{kind}" Center="{centre}">"#
            );
            item(&mut out, array, i);
            out.push_str("        </Attribute>\n");
        }
        out.push_str("      </Grid>\n");
    }
    out.push_str(TAIL);
    sink.put(&out)?;
    sink.finish()
}

/// Writes the sidecar of a transient: per step, displacement and velocity
/// (node vectors, m and m/s, from the static state) and the added chord
/// tension h* of each element's span (cell scalar `added_tension`, N),
/// in a nonlinear run each element's tension (cell scalar `tension`, N),
/// with twist DOFs the twist (node scalar `twist`, rad), as hyperslabs of
/// the results file's datasets (the form ParaView reads).
///
/// # Errors
///
/// [`crate::Error::Output`] naming the path if it cannot be written.
pub fn write_transient(path: &Path, t: &XdmfTransient) -> Result<()> {
    let h5 = escape(t.hdf5_name);
    let steps = t.times.len();
    write_series(path, t, |out, array, i| {
        let row = t.row(array);
        slab(
            out,
            &h5,
            array.dataset,
            [&[i * row], &[1], &[row], &[steps * row]],
            &t.dims(array),
        );
    })
}

/// The group of a meshio series file holding step `i` (0-based), its
/// arrays under their [`STEP_ARRAYS`] names: `/steps/<i>`, zero-padded to
/// the width of the last step so that they list in order.
pub fn series_step_group(i: usize, steps: usize) -> String {
    let width = steps.saturating_sub(1).to_string().len();
    format!("/steps/{i:0width$}")
}

/// Writes the sidecar of a meshio series file (see
/// [`crate::output::hdf5::write_meshio_series`]): the same collection as
/// [`write_transient`], each array a whole dataset of `t.hdf5_name`, the
/// only form `meshio.xdmf.TimeSeriesReader` reads.
///
/// # Errors
///
/// [`crate::Error::Output`] naming the path if it cannot be written.
pub fn write_meshio_transient(path: &Path, t: &XdmfTransient) -> Result<()> {
    let h5 = escape(t.hdf5_name);
    let steps = t.times.len();
    write_series(path, t, |out, array, i| {
        let _ = writeln!(
            out,
            r#"          <DataItem Dimensions="{}" NumberType="Float" Precision="8" Format="HDF">{h5}:{}/{}</DataItem>"#,
            t.dims(array),
            series_step_group(i, steps),
            array.name
        );
    })
}

/// The dataset of a modes file holding mode `i`'s shape (0-based `i`,
/// named from 1), whole: `shape_1`, `shape_2`, … under `/modes`.
pub fn mode_dataset(i: usize) -> String {
    format!("shape_{}", i + 1)
}

/// Writes the sidecar of a modes file: one grid, the line, with one node
/// vector per mode named by its number and frequency (`mode 1 (0.2187 Hz)`),
/// each a whole dataset `/modes/shape_<i>`. One grid is what `meshio.read`
/// takes; ParaView lists the modes as point arrays.
///
/// # Errors
///
/// [`crate::Error::Output`] naming the path if it cannot be written.
pub fn write_modes(path: &Path, md: &XdmfModes) -> Result<()> {
    let h5 = escape(md.hdf5_name);
    let (n, e) = (md.nodes, md.elements);
    let mut out = String::from(HEAD);
    open_mesh_grid(&mut out, "modes", &h5, n, e);
    for (i, f) in md.frequencies.iter().enumerate() {
        let _ = writeln!(
            out,
            r#"      <Attribute Name="mode {} ({f:.4} Hz)" AttributeType="Vector" Center="Node">"#,
            i + 1
        );
        let _ = writeln!(
            out,
            r#"        <DataItem Dimensions="{n} 3" NumberType="Float" Precision="8" Format="HDF">{h5}:/modes/{}</DataItem>"#,
            mode_dataset(i)
        );
        out.push_str("      </Attribute>\n");
    }
    out.push_str(TAIL);
    let mut sink = Sink::create(path)?;
    sink.put(&out)?;
    sink.finish()
}
