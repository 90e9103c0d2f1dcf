//! Reading a results file back: the transient's light part, windows of its
//! full fields, the modes, the stability map and the Den Hartog curve.

use super::{
    as_u64, has, open, read_f64_in, read_i64_in, read_strings_in, shape_in, title_in, to3,
    SPAN_ADDED_TENSION, SPAN_TENSION_FORMAT_1, TENSION, TWIST,
};
use crate::error::Result;
use crate::output::{output_error, DenHartogData, ModesData, StabilityData};
use hdf5_pure::AttrValue;
use std::path::Path;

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
///
/// [`Error::Output`]: crate::error::Error::Output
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
///
/// [`Error::Output`]: crate::error::Error::Output
pub fn read_field_steps(
    path: &Path,
    field: &str,
    start: usize,
    count: usize,
) -> Result<Vec<Vec<[f64; 3]>>> {
    if !matches!(field, "displacement" | "velocity") {
        return Err(output_error(path, format!("no field `{field}`")));
    }
    let rows = read_node_rows(path, &format!("transient/{field}"), 3, start, count)?;
    Ok(rows.iter().map(|r| to3(r)).collect())
}

/// Reads `count` steps of `/transient/twist` (rad, per node, 0 at a node
/// without a twist DOF) from `start`, as [`read_field_steps`]:
/// `result[step - start][node]`.
///
/// # Errors
///
/// [`Error::Output`] naming the path if the file has no twist (a case
/// without torsion).
///
/// [`Error::Output`]: crate::error::Error::Output
pub fn read_twist_steps(path: &Path, start: usize, count: usize) -> Result<Vec<Vec<f64>>> {
    read_node_rows(path, TWIST, 1, start, count)
}

/// Reads `count` steps of `/transient/tension` (N, per element) from
/// `start`: `result[step - start][element]`.
///
/// # Errors
///
/// [`Error::Output`] naming the path if the file has no element tensions
/// (a run in the linear geometry).
///
/// [`Error::Output`]: crate::error::Error::Output
pub fn read_tension_steps(path: &Path, start: usize, count: usize) -> Result<Vec<Vec<f64>>> {
    read_rows(path, TENSION, "mesh/elements", 1, start, count)
}

/// Steps `start..start + count` (those that exist) of the per-step dataset
/// `name` holding `width` values per node, a row per step.
fn read_node_rows(
    path: &Path,
    name: &str,
    width: usize,
    start: usize,
    count: usize,
) -> Result<Vec<Vec<f64>>> {
    read_rows(path, name, "mesh/nodes", width, start, count)
}

/// Steps `start..start + count` of the per-step dataset `name` holding
/// `width` values per entry of the dataset `entries` (its first dimension).
fn read_rows(
    path: &Path,
    name: &str,
    entries: &str,
    width: usize,
    start: usize,
    count: usize,
) -> Result<Vec<Vec<f64>>> {
    let file = open(path)?;
    let n = shape_in(&file, path, entries)?
        .first()
        .copied()
        .unwrap_or(0);
    let steps = shape_in(&file, path, "transient/time")?
        .first()
        .copied()
        .unwrap_or(0);
    if !has(&file, name) {
        let field = name.rsplit('/').next().unwrap_or(name);
        return Err(output_error(path, format!("no field `{field}`")));
    }
    let count = count.min(steps.saturating_sub(start));
    if count == 0 || n == 0 {
        return Ok(Vec::new());
    }
    let row = width * n;
    let flat = file
        .dataset(name)
        .and_then(|d| d.read_f64_rows(as_u64(start * row), as_u64(count * row)))
        .map_err(|e| output_error(path, format!("{name}: {e}")))?;
    Ok(flat.chunks_exact(row).map(<[f64]>::to_vec).collect())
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
///
/// [`Error::Output`]: crate::error::Error::Output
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
    let twist = if has(&file, "modes/twist") {
        read_f64_in(&file, path, "modes/twist")?
            .chunks(n)
            .map(<[f64]>::to_vec)
            .collect()
    } else {
        Vec::new()
    };
    Ok(ModesRecord {
        title: title_in(&file, path)?,
        nodes,
        modes: ModesData {
            omega,
            family,
            shapes,
            twist,
        },
    })
}

/// Reads `/stability`; returns the title and the data.
///
/// # Errors
///
/// [`Error::Output`] naming the path if the file has no stability scan.
///
/// [`Error::Output`]: crate::error::Error::Output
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
///
/// [`Error::Output`]: crate::error::Error::Output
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
