//! The XDMF sidecar of a results file, (re)written from what the file holds.

use super::{file_name, has, open, read_f64_in, shape_in};
use crate::error::Result;
use crate::output::xdmf::{self, XdmfModes, XdmfTransient};
use std::path::{Path, PathBuf};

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
///
/// [`ResultWriter`]: super::ResultWriter
/// [`write_results`]: super::write_results
/// [`Error::Output`]: crate::error::Error::Output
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
                twist: has(&file, super::TWIST),
                tension: has(&file, super::TENSION),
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
