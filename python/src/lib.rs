//! `gallop._gallop`: the native half of the Python package.
//!
//! Every call runs the same crate functions as the command line
//! (`gallop::cli::static_cmd::report`, `modes_cmd::compute`,
//! `stability_cmd::compute`, `run_cmd::simulate`, `sweep::Sweep::run`) and
//! hands back the report `--json` prints as its JSON text, so the Python
//! side parses exactly the numbers the CLI prints; arrays (shapes, damping
//! curves, time histories) come as numpy arrays beside it. The pure-Python
//! package `gallop` wraps these into documented objects.

mod errors;
mod history;
mod line;
mod results;
mod work;

use errors::to_py;
use gallop::cli::{modes_cmd, run_cmd, stability_cmd, static_cmd};
use gallop::model::Section;
use gallop::sweep::{Analysis, Axis, Cell, Grid, Shard, Sweep};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use results::{json_text, ModesOut, StabilityOut};
use std::path::{Path, PathBuf};

/// A validated case: what a case file describes, in SI units.
#[pyclass(module = "gallop._gallop", name = "Case", frozen)]
#[derive(Clone)]
struct PyCase {
    section: Section,
}

#[pymethods]
impl PyCase {
    /// Reads and validates the case file at `path`.
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        let section = Section::from_file(&path).map_err(|e| to_py(e.into()))?;
        Ok(Self { section })
    }

    /// Validates case text (TOML); `label` names it in messages.
    #[staticmethod]
    fn from_text(text: &str, label: &str) -> PyResult<Self> {
        let section = Section::from_toml(text, label).map_err(|e| to_py(e.into()))?;
        Ok(Self { section })
    }

    /// Validates a case given as JSON text of the TOML tables (what
    /// `json.dumps` makes of the dict `Case.from_dict` takes).
    #[staticmethod]
    fn from_json(json: &str, label: &str) -> PyResult<Self> {
        let table: toml::Table = serde_json::from_str(json)
            .map_err(|e| errors::case_error(label, None, &format!("not a case table: {e}")))?;
        let text = toml::to_string(&table)
            .map_err(|e| errors::case_error(label, None, &format!("not a case table: {e}")))?;
        Self::from_text(&text, label)
    }

    /// A copy with the sweep parameter `column` (a sweep table's column:
    /// `wind_speed_m_s`, `ice_angle_deg`, `incidence_deg`, `damping_ratio`,
    /// `ice_thickness_m`) set to `value`, as `gallop sweep` sets it.
    fn with_parameter(&self, column: &str, value: f64) -> PyResult<Self> {
        let axis = Axis::from_column(column).ok_or_else(|| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "{column}: not a sweep parameter (one of {})",
                Axis::ALL.map(Axis::column).join(", ")
            ))
        })?;
        let mut section = self.section.clone();
        axis.apply(&mut section, value)
            .map_err(|e| to_py(e.into()))?;
        Ok(Self { section })
    }

    /// The case's title.
    #[getter]
    fn title(&self) -> &str {
        &self.section.title
    }

    /// The case text (TOML) it was read from.
    #[getter]
    fn source(&self) -> &str {
        &self.section.source
    }

    /// Where the case came from, as messages name it.
    #[getter]
    fn label(&self) -> &str {
        &self.section.label
    }

    /// `gallop static --json`.
    fn static_json(&self, py: Python<'_>) -> PyResult<String> {
        let section = &self.section;
        work::interruptible(py, || {
            let state = static_cmd::solve(section)?;
            json_text(&static_cmd::report(section, &state))
        })
    }

    /// `gallop modes --count COUNT --json`, the mode shapes (DOFs × count)
    /// and the DOF map: each DOF's node, kind and direction.
    fn modes<'py>(&self, py: Python<'py>, count: usize) -> PyResult<Bound<'py, PyDict>> {
        let section = &self.section;
        let computed = work::interruptible(py, || {
            let c = modes_cmd::compute(section, count)?;
            ModesOut::of(&c.report, &c.modes.shapes, &c.model.mesh)
        })?;
        computed.into_dict(py)
    }

    /// `gallop stability --wind … [--theta …] --modes M --basis B --json`
    /// and every branch's damping ratio, growth rate and damped frequency
    /// per speed (modes × speeds).
    #[pyo3(signature = (speeds, thetas_deg=None, modes=20, basis=60))]
    fn stability<'py>(
        &self,
        py: Python<'py>,
        speeds: Vec<f64>,
        thetas_deg: Option<Vec<f64>>,
        modes: usize,
        basis: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let section = &self.section;
        let computed = work::interruptible(py, || {
            let c = stability_cmd::compute(section, &speeds, thetas_deg.as_deref(), modes, basis)?;
            StabilityOut::of(&c.report, &c.scan)
        })?;
        computed.into_dict(py)
    }

    /// `gallop run --json [--out OUT] [--csv CSV] [--starts K]` and the
    /// time histories of its samples (see `history::History`); with
    /// `fields`, every node's displacement at every sample too.
    #[pyo3(signature = (out=None, csv=None, starts=None, fields=false))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        out: Option<PathBuf>,
        csv: Option<PathBuf>,
        starts: Option<u32>,
        fields: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let section = &self.section;
        let case = PathBuf::from(&section.label);
        let (json, failure, history) = work::interruptible(py, || {
            section
                .solver
                .as_ref()
                .ok_or_else(|| section.missing("solver", "a run needs a [solver] table"))?;
            check_outputs(out.as_deref(), csv.as_deref(), &case)?;
            let prepared = run_cmd::prepare(section.clone(), starts, true)?;
            let mut history = history::History::new(&prepared.transient, fields);
            let options = run_cmd::RunOptions {
                case: &case,
                out: out.as_deref(),
                csv: csv.as_deref(),
                quiet: true,
            };
            let done = run_cmd::simulate(prepared, options, &mut history)?;
            if done.stopped_by_user {
                return Err(gallop::Error::Interrupted(format!(
                    "stopped at t = {:.2} s",
                    done.reached
                )));
            }
            let json = done.summary.as_ref().map(json_text).transpose()?;
            Ok((json, done.failure, history))
        })?;
        let dict = PyDict::new(py);
        dict.set_item("json", json)?;
        dict.set_item("failure", failure)?;
        history.into_dict(&dict)?;
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        format!(
            "Case({:?}, from {:?})",
            self.section.title, self.section.label
        )
    }
}

/// The output paths `gallop run` checks before any work.
fn check_outputs(out: Option<&Path>, csv: Option<&Path>, case: &Path) -> gallop::Result<()> {
    if let Some(dir) = csv {
        gallop::output::check_output_dir(dir, "csv")?;
    }
    if let Some(path) = out {
        gallop::output::check_not_input(path, case)?;
        gallop::output::check_output_path(path)?;
    }
    Ok(())
}

/// `gallop sweep`'s table of `case` over `axes` (column name, values) on
/// `threads` threads (0: one per core): column name → list of values
/// (None for a missing number), and the column order.
#[pyfunction]
#[pyo3(signature = (case, axes, speeds=None, threads=0, starts=None))]
fn sweep<'py>(
    py: Python<'py>,
    case: &PyCase,
    axes: Vec<(String, Vec<f64>)>,
    speeds: Option<Vec<f64>>,
    threads: usize,
    starts: Option<usize>,
) -> PyResult<(Vec<String>, Bound<'py, PyDict>)> {
    let mut grid_axes = Vec::new();
    for (name, values) in axes {
        let axis = Axis::from_column(&name).ok_or_else(|| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "{name}: not a sweep parameter (one of {})",
                Axis::ALL.map(Axis::column).join(", ")
            ))
        })?;
        grid_axes.push((axis, values));
    }
    let analysis = match speeds {
        None => Analysis::Run,
        Some(speeds) => Analysis::Stability {
            speeds,
            options: gallop::stability::StabilityOptions::default(),
        },
    };
    let section = &case.section;
    let table = work::interruptible(py, || {
        let mut sweep = Sweep::new(
            section.clone(),
            Grid::new(grid_axes),
            analysis,
            &section.label,
        )?;
        if let Some(k) = starts {
            sweep = sweep.with_starts(k.max(1));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(gallop::error::OutputError::from)?;
        // As `gallop sweep`: every case on one thread, faer's kernels too,
        // so the rows do not depend on the thread count.
        let before = faer::get_global_parallelism();
        faer::set_global_parallelism(faer::Par::Seq);
        let stop = gallop::cli::interrupt::stop_flag();
        let table = pool.install(|| sweep.run(Shard::ALL, || {}, stop));
        faer::set_global_parallelism(before);
        if stop.load(std::sync::atomic::Ordering::SeqCst) {
            return Err(gallop::Error::Interrupted("sweep stopped".into()));
        }
        Ok(table)
    })?;
    let columns = PyDict::new(py);
    for (j, name) in table.columns.iter().enumerate() {
        let mut values: Vec<Py<PyAny>> = Vec::with_capacity(table.rows.len());
        for row in &table.rows {
            values.push(match &row[j] {
                Cell::Int(i) => i.into_pyobject(py)?.into_any().unbind(),
                Cell::Num(x) => x.into_pyobject(py)?.into_any().unbind(),
                Cell::Text(s) => s.into_pyobject(py)?.into_any().unbind(),
            });
        }
        columns.set_item(name, values)?;
    }
    Ok((table.columns.clone(), columns))
}

#[pymodule]
fn _gallop(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCase>()?;
    m.add_class::<line::PyLine>()?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    errors::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
