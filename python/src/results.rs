//! The analyses' results as the Python side receives them: the report
//! `--json` prints (its JSON text) and the arrays beside it, the same for a
//! section (`Case`) and for a line of wires (`Line`).

use crate::history::DofTable;
use faer::Mat;
use gallop::mesh::Mesh;
use gallop::stability::Scan;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `value` as the pretty JSON text `--json` prints.
pub fn json_text<T: serde::Serialize>(value: &T) -> gallop::Result<String> {
    serde_json::to_string_pretty(value).map_err(|e| gallop::error::OutputError::from(e).into())
}

/// `gallop modes --json`, the shapes (DOFs × modes) and the DOF map.
pub struct ModesOut {
    json: String,
    shapes: Mat<f64>,
    dofs: DofTable,
}

impl ModesOut {
    pub fn of<T: serde::Serialize>(
        report: &T,
        shapes: &Mat<f64>,
        mesh: &Mesh,
    ) -> gallop::Result<Self> {
        Ok(Self {
            json: json_text(report)?,
            shapes: shapes.clone(),
            dofs: DofTable::of(mesh),
        })
    }

    pub fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let out = PyDict::new(py);
        out.set_item("json", self.json)?;
        let (n, k) = (self.shapes.nrows(), self.shapes.ncols());
        let shapes = &self.shapes;
        let flat: Vec<f64> = (0..n)
            .flat_map(|i| (0..k).map(move |j| shapes[(i, j)]))
            .collect();
        out.set_item("shapes", PyArray1::from_vec(py, flat).reshape([n, k])?)?;
        self.dofs.into_dict(&out)?;
        Ok(out)
    }
}

/// `gallop stability --json` and every branch's damping ratio, growth rate
/// and damped frequency per speed (modes × speeds).
pub struct StabilityOut {
    json: String,
    curves: Vec<[Vec<f64>; 3]>,
}

impl StabilityOut {
    pub fn of<T: serde::Serialize>(report: &T, scan: &Scan) -> gallop::Result<Self> {
        let curves = (scan.branches.iter())
            .map(|b| {
                [
                    b.damping_ratio.clone(),
                    b.growth_rate.clone(),
                    b.damped_omega.clone(),
                ]
            })
            .collect();
        Ok(Self {
            json: json_text(report)?,
            curves,
        })
    }

    pub fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let out = PyDict::new(py);
        out.set_item("json", self.json)?;
        for (k, name) in ["damping_ratio", "growth_rate", "damped_omega"]
            .iter()
            .enumerate()
        {
            let rows: Vec<Vec<f64>> = self.curves.iter().map(|c| c[k].clone()).collect();
            out.set_item(*name, PyArray2::from_vec2(py, &rows)?)?;
        }
        Ok(out)
    }
}
