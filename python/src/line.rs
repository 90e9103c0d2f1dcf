//! `gallop._gallop.Line`: a case read as a line of wires (`[[phase]]`
//! tables, or a bundle modelled as its subconductors), with the analyses
//! the command line runs on a line.

use crate::errors::to_py;
use crate::results::{json_text, ModesOut, StabilityOut};
use crate::work;
use gallop::cli::{modes_cmd, stability_cmd, static_cmd};
use gallop::model::line::Line;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A validated line: every wire on the same towers. A single-conductor case
/// reads as a line of one wire.
#[pyclass(module = "gallop._gallop", name = "Line", frozen)]
pub struct PyLine {
    line: Line,
}

#[pymethods]
impl PyLine {
    /// Reads and validates the case file at `path`.
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        let line = Line::from_file(&path).map_err(|e| to_py(e.into()))?;
        Ok(Self { line })
    }

    /// Validates case text (TOML); `label` names it in messages.
    #[staticmethod]
    fn from_text(text: &str, label: &str) -> PyResult<Self> {
        let line = Line::from_toml(text, label).map_err(|e| to_py(e.into()))?;
        Ok(Self { line })
    }

    /// The case's title.
    #[getter]
    fn title(&self) -> &str {
        &self.line.title
    }

    /// The wires' names, in the order of the reports.
    #[getter]
    fn wires(&self) -> Vec<String> {
        self.line.wires.iter().map(|w| w.name.clone()).collect()
    }

    /// Whether the case is a bundle modelled as its subconductors.
    #[getter]
    fn is_bundle(&self) -> bool {
        self.line.bundle.is_some()
    }

    /// `gallop static --json` of a case with several wires (the line's
    /// report, also for a line of one wire).
    fn static_json(&self, py: Python<'_>) -> PyResult<String> {
        let line = &self.line;
        work::interruptible(py, || {
            let (states, spacers) = static_cmd::solve_joined(line)?;
            json_text(&static_cmd::report_line(line, &states, spacers))
        })
    }

    /// `gallop modes --count COUNT --json` of the whole line, its shapes and
    /// its DOF map.
    fn modes<'py>(&self, py: Python<'py>, count: usize) -> PyResult<Bound<'py, PyDict>> {
        let line = &self.line;
        let computed = work::interruptible(py, || {
            let c = modes_cmd::compute_line(line, count)?;
            ModesOut::of(&c.report, &c.modes.shapes, &c.model.mesh)
        })?;
        computed.into_dict(py)
    }

    /// `gallop stability --json` of the whole line and its curves.
    #[pyo3(signature = (speeds, thetas_deg=None, modes=20, basis=60))]
    fn stability<'py>(
        &self,
        py: Python<'py>,
        speeds: Vec<f64>,
        thetas_deg: Option<Vec<f64>>,
        modes: usize,
        basis: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let line = &self.line;
        let computed = work::interruptible(py, || {
            let c =
                stability_cmd::compute_line(line, &speeds, thetas_deg.as_deref(), modes, basis)?;
            StabilityOut::of(&c.report, &c.scan)
        })?;
        computed.into_dict(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "Line({:?}: {} wires)",
            self.line.title,
            self.line.wires.len()
        )
    }
}
