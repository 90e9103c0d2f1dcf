//! The `[aero]` and `[wind]` tables of a case file, and coefficient table
//! files, with their validation.
//!
//! ```toml
//! [aero]                     # against the angle of attack, periodic over 360°
//! angle_deg = [0.0, 10.0, 20.0]
//! cd = [1.0, 1.1, 1.2]
//! cl = [0.0, -0.3, -0.5]
//! cm = [0.0, 0.01, 0.02]     # optional, 0 when absent
//! # or constants:            cd = 1.0, cl = 0.65 (no angle_deg)
//! # or a file:               table = "aero/thesis-bare.toml"
//! interpolation = "spline"   # or "linear"; beside a table file too
//! rotation_radius = 0.02     # m, R (torsion only); default D/2
//!
//! [wind]
//! speed = 8.0                # m/s, required
//! incidence_deg = 0.0        # β, default 0
//! air_density = 1.25         # kg/m³, default 1.25
//! ```
//!
//! A `table` path is resolved relative to the folder of the case file (for
//! case text without a file, relative to the folder part of its label, i.e.
//! the working directory for a bare name). A table file holds the keys
//! `angle_deg`, `cd`, `cl`, `cm` at its top level and cannot name another
//! table, nor choose the interpolation (the case does). Errors name the file
//! and the key, with 1-based entries (`aero.cd[3]`).

use super::coefficients::{Coefficients, ColumnValues, Interpolation};
use super::wind::{Wind, DEFAULT_AIR_DENSITY};
use crate::error::CaseError;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// A coefficient column as written: one number for every angle, or a list
/// with one number per `angle_deg`.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnTable {
    Constant(f64),
    Table(Vec<f64>),
}

impl ColumnTable {
    fn values(&self) -> ColumnValues<'_> {
        match self {
            ColumnTable::Constant(v) => ColumnValues::Constant(*v),
            ColumnTable::Table(v) => ColumnValues::Table(v),
        }
    }
}

impl<'de> Deserialize<'de> for ColumnTable {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ColumnVisitor;
        impl<'de> Visitor<'de> for ColumnVisitor {
            type Value = ColumnTable;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or a list of numbers")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(ColumnTable::Constant(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(ColumnTable::Constant(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(ColumnTable::Constant(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut values = Vec::with_capacity(seq.size_hint().unwrap_or(0));
                while let Some(v) = seq.next_element::<f64>()? {
                    values.push(v);
                }
                Ok(ColumnTable::Table(values))
            }
        }
        deserializer.deserialize_any(ColumnVisitor)
    }
}

/// `[aero]`: the aerodynamic coefficients of the (iced) conductor, or a file
/// holding them.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroTable {
    /// Path of a coefficient table file, relative to the case file's folder.
    pub table: Option<String>,
    /// degrees, angles of attack α of the tabulated values.
    pub angle_deg: Option<Vec<f64>>,
    /// Drag coefficient C_D (≥ 0). Required unless `table` is given.
    pub cd: Option<ColumnTable>,
    /// Lift coefficient C_L. Required unless `table` is given.
    pub cl: Option<ColumnTable>,
    /// Moment coefficient C_M, default 0.
    pub cm: Option<ColumnTable>,
    /// How tabulated columns are interpolated between their angles; the
    /// periodic spline when absent. Case files only (beside `table` too).
    pub interpolation: Option<Interpolation>,
    /// m, R: the relative wind is taken R upwind of the axis (torsion only,
    /// validated with the torsion keys, `crate::model::torsion`). Case files
    /// only.
    pub rotation_radius: Option<f64>,
    /// Bundles only (issue 24, `crate::model::bundle`): one coefficient
    /// table file per subconductor, in the bundle's numbering, instead of
    /// `table`. Case files only.
    pub subconductor_tables: Option<Vec<String>>,
}

impl AeroTable {
    /// Validates the table of the case file labelled `label` (its path).
    ///
    /// # Errors
    /// [`CaseError`] naming the file and the key.
    pub fn validate(&self, label: &str) -> Result<Coefficients, CaseError> {
        let interpolation = self.interpolation.unwrap_or_default();
        let Some(file) = &self.table else {
            return self.columns(label, "aero.", interpolation);
        };
        if self.angle_deg.is_some() || self.cd.is_some() || self.cl.is_some() || self.cm.is_some() {
            return Err(invalid(
                label,
                "aero.table",
                "give either a table file or inline coefficients, not both",
            ));
        }
        Self::from_file_with(&table_base(label).join(file), interpolation).map_err(|e| match e {
            CaseError::Read { path, source } => invalid(
                label,
                "aero.table",
                format!("cannot read the coefficient table {path}: {source}"),
            ),
            other => other,
        })
    }

    /// Reads and validates a coefficient table file (keys at the top level),
    /// its columns as periodic splines.
    ///
    /// # Errors
    /// [`CaseError`] naming the file and the key.
    pub fn from_file(path: &Path) -> Result<Coefficients, CaseError> {
        Self::from_file_with(path, Interpolation::Spline)
    }

    /// Reads and validates a coefficient table file, its columns
    /// interpolated as `interpolation` says.
    ///
    /// # Errors
    /// [`CaseError`] naming the file and the key.
    pub fn from_file_with(
        path: &Path,
        interpolation: Interpolation,
    ) -> Result<Coefficients, CaseError> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| CaseError::Read {
            path: label.clone(),
            source,
        })?;
        let table: AeroTable = crate::model::case::parse_toml(&text, &label)?;
        if table.table.is_some() || table.subconductor_tables.is_some() {
            return Err(invalid(
                &label,
                "table",
                "a table file cannot name another table file",
            ));
        }
        if table.interpolation.is_some() {
            return Err(invalid(
                &label,
                "interpolation",
                "the interpolation is chosen in the case's [aero] table, not in a table file",
            ));
        }
        if table.rotation_radius.is_some() {
            return Err(invalid(
                &label,
                "rotation_radius",
                "the rotation radius is given in the case's [aero] table, not in a table file",
            ));
        }
        table.columns(&label, "", interpolation)
    }

    fn columns(
        &self,
        label: &str,
        prefix: &str,
        interpolation: Interpolation,
    ) -> Result<Coefficients, CaseError> {
        let missing = |key: &str, what: &str| {
            invalid(
                label,
                format!("{prefix}{key}"),
                format!(
                    "missing: give the {what} coefficient, a number or a list beside angle_deg"
                ),
            )
        };
        let cd = self
            .cd
            .as_ref()
            .ok_or_else(|| missing("cd", "drag"))?
            .values();
        let cl = self
            .cl
            .as_ref()
            .ok_or_else(|| missing("cl", "lift"))?
            .values();
        let cm = self
            .cm
            .as_ref()
            .map_or(ColumnValues::Constant(0.0), ColumnTable::values);
        Coefficients::from_columns_with(self.angle_deg.as_deref(), cd, cl, cm, interpolation)
            .map_err(|e| invalid(label, format!("{prefix}{}", e.key()), e.reason))
    }
}

/// `[wind]`: the steady mean wind.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindTable {
    /// m/s, mean wind speed normal to the line (≥ 0).
    pub speed: f64,
    /// degrees, inclination β of the wind to the horizontal, in (−90, 90);
    /// positive blows upward.
    #[serde(default)]
    pub incidence_deg: f64,
    /// kg/m³, air density (> 0).
    #[serde(default = "default_air_density")]
    pub air_density: f64,
}

fn default_air_density() -> f64 {
    DEFAULT_AIR_DENSITY
}

impl WindTable {
    /// Validates the table of the case file labelled `label`.
    ///
    /// # Errors
    /// [`CaseError::Invalid`] naming the key.
    pub fn validate(&self, label: &str) -> Result<Wind, CaseError> {
        let speed = self.speed;
        if !(speed.is_finite() && speed >= 0.0) {
            return Err(invalid(
                label,
                "wind.speed",
                format!("must be finite and not negative, got {speed}"),
            ));
        }
        let beta = self.incidence_deg;
        if !(beta.is_finite() && beta > -90.0 && beta < 90.0) {
            return Err(invalid(
                label,
                "wind.incidence_deg",
                format!("must lie strictly between -90 and 90 degrees, got {beta}"),
            ));
        }
        let rho = self.air_density;
        if !(rho.is_finite() && rho > 0.0) {
            return Err(invalid(
                label,
                "wind.air_density",
                format!("must be positive and finite, got {rho}"),
            ));
        }
        Ok(Wind {
            speed,
            incidence: beta.to_radians(),
            air_density: rho,
        })
    }
}

fn invalid(path: &str, key: impl Into<String>, reason: impl Into<String>) -> CaseError {
    CaseError::Invalid {
        path: path.to_string(),
        key: key.into(),
        reason: reason.into(),
    }
}

/// The folder that a case file's `[aero] table` is resolved against.
pub fn table_base(label: &str) -> PathBuf {
    Path::new(label)
        .parent()
        .unwrap_or(Path::new(""))
        .to_path_buf()
}
