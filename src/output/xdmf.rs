//! XDMF 3 sidecars that let ParaView (and meshio) open a results file: the
//! conductor as a polyline mesh read from `/mesh`, with time series of
//! node displacement and velocity and element tension, or one grid per mode
//! shape.
//!
//! The per-step data are hyperslabs into the HDF5 datasets, so the sidecar
//! holds no numbers besides times and offsets. They are written in the
//! `file:/path|start:stride:count:dims` form that ParaView's XDMF3 reader
//! takes; meshio's `TimeSeriesReader` reads the mesh as it is but needs its
//! `_read_data_item` extended for the hyperslabs (tests/python/check_results.py
//! shows how). ParaView's XDMF3 reader needs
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

fn mesh_grid(out: &mut String, h5: &str, nodes: usize, elements: usize) {
    let _ = write!(
        out,
        r#"    <Grid Name="conductor" GridType="Uniform">
      <Topology TopologyType="Polyline" NodesPerElement="2" NumberOfElements="{elements}">
        <DataItem Dimensions="{elements} 2" NumberType="Int" Precision="8" Format="HDF">{h5}:/mesh/elements</DataItem>
      </Topology>
      <Geometry GeometryType="XYZ">
        <DataItem Dimensions="{nodes} 3" NumberType="Float" Precision="8" Format="HDF">{h5}:/mesh/nodes</DataItem>
      </Geometry>
    </Grid>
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

/// Writes the sidecar of a transient: per step, displacement and velocity
/// (node vectors, m and m/s, from the static state) and the added chord
/// tension h* of each element's span (cell scalar `added_tension`, N).
///
/// # Errors
///
/// [`crate::Error::Output`] naming the path if it cannot be written.
pub fn write_transient(path: &Path, t: &XdmfTransient) -> Result<()> {
    let h5 = escape(t.hdf5_name);
    let (n, e) = (t.nodes, t.elements);
    let steps = t.times.len();
    let mut sink = Sink::create(path)?;
    let mut out = String::from(HEAD);
    mesh_grid(&mut out, &h5, n, e);
    out.push_str(r#"    <Grid Name="transient" GridType="Collection" CollectionType="Temporal">"#);
    out.push('\n');
    for (i, time) in t.times.iter().enumerate() {
        sink.put(&out)?;
        out.clear();
        let _ = writeln!(out, r#"      <Grid Name="step {i}" GridType="Uniform">"#);
        out.push_str(INCLUDE_MESH);
        let _ = writeln!(out, r#"        <Time Value="{time}"/>"#);
        for (name, dataset) in [
            ("displacement", "/transient/displacement"),
            ("velocity", "/transient/velocity"),
        ] {
            let _ = writeln!(
                out,
                r#"        <Attribute Name="{name}" AttributeType="Vector" Center="Node">"#
            );
            slab(
                &mut out,
                &h5,
                dataset,
                [&[i * 3 * n], &[1], &[3 * n], &[steps * 3 * n]],
                &format!("{n} 3"),
            );
            out.push_str("        </Attribute>\n");
        }
        out.push_str(
            r#"        <Attribute Name="added_tension" AttributeType="Scalar" Center="Cell">"#,
        );
        out.push('\n');
        slab(
            &mut out,
            &h5,
            "/transient/element_added_tension",
            [&[i * e], &[1], &[e], &[steps * e]],
            &e.to_string(),
        );
        out.push_str("        </Attribute>\n      </Grid>\n");
    }
    out.push_str(TAIL);
    sink.put(&out)?;
    sink.finish()
}

/// Writes the sidecar of a modes file: a collection whose "time" is the mode
/// number (1, 2, …), so ParaView's time control steps through the modes,
/// each with its shape as a node vector (`/modes/shapes`).
///
/// # Errors
///
/// [`crate::Error::Output`] naming the path if it cannot be written.
pub fn write_modes(path: &Path, md: &XdmfModes) -> Result<()> {
    let h5 = escape(md.hdf5_name);
    let (n, e) = (md.nodes, md.elements);
    let k = md.frequencies.len();
    let mut out = String::from(HEAD);
    mesh_grid(&mut out, &h5, n, e);
    out.push_str(r#"    <Grid Name="modes" GridType="Collection" CollectionType="Temporal">"#);
    out.push('\n');
    for (i, f) in md.frequencies.iter().enumerate() {
        let _ = writeln!(
            out,
            r#"      <Grid Name="mode {} ({f:.4} Hz)" GridType="Uniform">"#,
            i + 1
        );
        out.push_str(INCLUDE_MESH);
        let _ = writeln!(out, r#"        <Time Value="{}"/>"#, i + 1);
        out.push_str(r#"        <Attribute Name="shape" AttributeType="Vector" Center="Node">"#);
        out.push('\n');
        slab(
            &mut out,
            &h5,
            "/modes/shapes",
            [&[i, 0, 0], &[1, 1, 1], &[1, n, 3], &[k, n, 3]],
            &format!("{n} 3"),
        );
        out.push_str("        </Attribute>\n      </Grid>\n");
    }
    out.push_str(TAIL);
    let mut sink = Sink::create(path)?;
    sink.put(&out)?;
    sink.finish()
}
