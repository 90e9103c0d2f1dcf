//! A transient copied into the layout `meshio.xdmf.TimeSeriesReader` reads:
//! one whole dataset per array and step. The results file keeps each field
//! as one growing rank-1 dataset (hdf5-pure appends only to those) that its
//! sidecar addresses by hyperslabs, a form meshio does not read; this copy
//! is uncompressed, larger than the results file, so it is written on
//! request only.

use super::{describe, file_name, has, open, read_f64_in, read_i64_in, vstr, TENSION, TWIST};
use crate::error::Result;
use crate::output::xdmf::{self, StepArray, XdmfTransient};
use crate::output::{output_error, temporary_path};
use hdf5_pure::{File, FileAccessProperties, FileBuilder, SyncPolicy};
use std::path::{Path, PathBuf};

/// Identifies the layout of a series file.
pub const SERIES_FORMAT: &str = "gallop-meshio-series-1";

/// Values of one array read from the results file at a time (8 MB).
const WINDOW_VALUES: usize = 1 << 20;

/// `results.h5` → `results.meshio.h5` (its sidecar `results.meshio.xdmf`).
pub fn series_path(results: &Path) -> PathBuf {
    results.with_extension("meshio.h5")
}

/// Writes `results.meshio.h5` beside the results file `path`: the mesh
/// (`/mesh/nodes`, `/mesh/elements`) and, per step written, the group
/// [`xdmf::series_step_group`] holding `displacement` [n × 3] m, `velocity`
/// [n × 3] m/s, `added_tension` [e] N and, with twist DOFs, `twist` [n] rad
/// as whole datasets; then its sidecar
/// `results.meshio.xdmf`, which `meshio.xdmf.TimeSeriesReader` reads. The
/// file goes through a temporary name and a rename; the results file is
/// read a window of steps at a time. Returns the two paths.
///
/// # Errors
///
/// [`crate::Error::Output`] naming the path if the results file has no
/// transient or a file cannot be read or written.
pub fn write_meshio_series(path: &Path) -> Result<(PathBuf, PathBuf)> {
    let results = open(path)?;
    let time = read_f64_in(&results, path, "transient/time")?;
    let nodes = read_f64_in(&results, path, "mesh/nodes")?;
    let elements = read_i64_in(&results, path, "mesh/elements")?;
    let (n, e, steps) = (nodes.len() / 3, elements.len() / 2, time.len());
    let out = series_path(path);
    let sidecar = xdmf::sidecar_path(&out);
    let out_name = file_name(&out);
    let series = XdmfTransient {
        hdf5_name: &out_name,
        nodes: n,
        elements: e,
        times: &time,
        twist: has(&results, TWIST),
        tension: has(&results, TENSION),
    };
    let tmp = temporary_path(&out);
    let fail = |reason: String| {
        let _ = std::fs::remove_file(&tmp);
        output_error(&out, reason)
    };
    let mut b = FileBuilder::new();
    b.set_attr("format", vstr(SERIES_FORMAT));
    b.set_attr("source", vstr(&file_name(path)));
    let mut mesh = b.create_group("mesh");
    let ds = mesh.create_dataset("nodes");
    ds.with_f64_data(&nodes).with_shape(&[n as u64, 3]);
    describe(ds, "m", "node coordinates (x, y, z) at static equilibrium");
    let ds = mesh.create_dataset("elements");
    ds.with_i64_data(&elements).with_shape(&[e as u64, 2]);
    describe(ds, "1", "two-node elements, 0-based node indices");
    b.add_group(mesh.finish());
    let mut steps_group = b.create_group("steps");
    for array in series.arrays() {
        steps_group.set_attr(&format!("{}_units", array.name), vstr(array.units));
    }
    let tension = if series.tension {
        ", tension [element] (N, the element's actual tension)"
    } else {
        ""
    };
    let twist = if series.twist {
        ", twist [node] (rad, about +x)"
    } else {
        ""
    };
    steps_group.set_attr(
        "description",
        vstr(&format!(
            "one group per step written: displacement and velocity [node × (x, y, z)] from \
             the static state, added_tension [element] (h*){tension}{twist}, copied from \
             /transient",
        )),
    );
    b.add_group(steps_group.finish());
    b.write(&tmp)
        .map_err(|err| fail(format!("cannot write {}: {err}", tmp.display())))?;
    let file = File::open_rw_with_options(
        &tmp,
        FileAccessProperties::new().with_sync_policy(SyncPolicy::OnClose),
    )
    .map_err(|err| fail(format!("cannot reopen {}: {err}", tmp.display())))?;
    let window = (WINDOW_VALUES / (3 * n).max(e).max(1)).max(1);
    for start in (0..steps).step_by(window) {
        let count = window.min(steps - start);
        copy_steps(&results, path, &file, start..start + count, &series).map_err(&fail)?;
        file.commit()
            .map_err(|err| fail(format!("cannot commit: {err}")))?;
    }
    file.close()
        .map_err(|err| fail(format!("cannot close: {err}")))?;
    std::fs::rename(&tmp, &out).map_err(|err| fail(format!("cannot rename: {err}")))?;
    xdmf::write_meshio_transient(&sidecar, &series)?;
    Ok((out, sidecar))
}

/// Stages the steps `steps` of every array of `series` (its
/// [`XdmfTransient::arrays`]) as whole datasets of `file`.
fn copy_steps(
    results: &File,
    path: &Path,
    file: &File,
    steps: std::ops::Range<usize>,
    series: &XdmfTransient,
) -> std::result::Result<(), String> {
    let arrays: Vec<&StepArray> = series.arrays().collect();
    let mut values = Vec::with_capacity(arrays.len());
    for array in &arrays {
        let (row, dataset) = (series.row(array), array.dataset);
        let v = results
            .dataset(dataset)
            .and_then(|d| d.read_f64_rows((steps.start * row) as u64, (steps.len() * row) as u64))
            .map_err(|err| format!("{}: {dataset}: {err}", path.display()))?;
        values.push(v);
    }
    for (k, step) in steps.enumerate() {
        let name = xdmf::series_step_group(step, series.times.len());
        let g = file
            .root()
            .create_group(&name)
            .map_err(|err| format!("{name}: {err}"))?;
        for (array, values) in arrays.iter().zip(&values) {
            let row = series.row(array);
            let data = &values[k * row..(k + 1) * row];
            let shape: Vec<u64> = match **array {
                StepArray { kind: "Vector", .. } => vec![(row / 3) as u64, 3],
                _ => vec![row as u64],
            };
            // Units once on /steps: a string attribute per dataset would
            // cost hdf5-pure a global-heap collection (~4 KB) each.
            let name_of = array.name;
            g.create_dataset(name_of, |b| {
                b.with_f64_data(data).with_shape(&shape);
            })
            .map_err(|err| format!("{name}/{name_of}: {err}"))?;
        }
    }
    Ok(())
}
