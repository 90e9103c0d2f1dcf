//! Aerodynamic coefficients C_D, C_L, C_M of a conductor section against the
//! angle of attack α (rad inside, degrees in tables), periodic over 2π.
//!
//! Coefficients are referred to the diameter D and the dynamic pressure
//! ½ρ|U_r|² of the relative wind (see [`super::forces`] for the angle and
//! force conventions). A column is either a constant (zero slope) or a table
//! interpolated by a [`PeriodicSpline`] (the default) or, on request, by a
//! [`PeriodicLinear`]. The force kernel reads them through a
//! [`super::direction::DirectionTable`].

use super::linear::PeriodicLinear;
use super::spline::PeriodicSpline;
use serde::Deserialize;
use std::f64::consts::TAU;
use std::fmt;

/// One coefficient as a function of the angle of attack.
#[derive(Debug, Clone, PartialEq)]
pub enum Curve {
    /// The same value at every angle, zero slope.
    Constant(f64),
    /// A periodic cubic spline through tabulated values.
    Spline(PeriodicSpline),
    /// Straight lines between tabulated values.
    Linear(PeriodicLinear),
}

impl Curve {
    /// Value and slope (per rad) at `angle` (rad).
    pub fn eval(&self, angle: f64) -> (f64, f64) {
        match self {
            Curve::Constant(c) => (*c, 0.0),
            Curve::Spline(s) => s.eval(angle),
            Curve::Linear(l) => l.eval(angle),
        }
    }

    /// The tabulated knots (rad) and values, `None` for a constant.
    pub fn table(&self) -> Option<(&[f64], &[f64])> {
        match self {
            Curve::Constant(_) => None,
            Curve::Spline(s) => Some((s.knots(), s.values())),
            Curve::Linear(l) => Some((l.knots(), l.values())),
        }
    }
}

/// How a tabulated column is interpolated between its angles
/// (`[aero] interpolation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Interpolation {
    /// Periodic C² cubic spline ([`PeriodicSpline`]).
    #[default]
    Spline,
    /// Piecewise linear, slope one-sided at the knots ([`PeriodicLinear`]).
    Linear,
}

impl Interpolation {
    /// The key's value in a case file.
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Spline => "spline",
            Interpolation::Linear => "linear",
        }
    }
}

/// Which column of a coefficient table an error is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    AngleDeg,
    Cd,
    Cl,
    Cm,
}

impl Column {
    /// The key of the column in a case file or table file.
    pub fn key(self) -> &'static str {
        match self {
            Column::AngleDeg => "angle_deg",
            Column::Cd => "cd",
            Column::Cl => "cl",
            Column::Cm => "cm",
        }
    }
}

/// A rejected coefficient table: the column, the 1-based entry if one entry
/// is at fault, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnError {
    pub column: Column,
    /// 1-based position in the column, as a user counts.
    pub entry: Option<usize>,
    pub reason: String,
}

impl ColumnError {
    fn new(column: Column, entry: Option<usize>, reason: impl Into<String>) -> Self {
        Self {
            column,
            entry,
            reason: reason.into(),
        }
    }

    /// `cd[3]`, or `cd` when no single entry is at fault.
    pub fn key(&self) -> String {
        match self.entry {
            Some(i) => format!("{}[{i}]", self.column.key()),
            None => self.column.key().to_string(),
        }
    }
}

impl fmt::Display for ColumnError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.key(), self.reason)
    }
}

impl std::error::Error for ColumnError {}

/// A coefficient column as given: one value for all angles, or one per angle.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnValues<'a> {
    Constant(f64),
    Table(&'a [f64]),
}

/// Value and slope (per rad) of drag and lift at one angle of attack.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    pub cd: f64,
    pub cd_slope: f64,
    pub cl: f64,
    pub cl_slope: f64,
}

/// Validated C_D, C_L, C_M curves of one conductor section.
#[derive(Debug, Clone, PartialEq)]
pub struct Coefficients {
    drag: Curve,
    lift: Curve,
    moment: Curve,
}

impl Coefficients {
    /// Angle-independent coefficients (zero slopes).
    ///
    /// # Errors
    /// A non-finite value, or a negative C_D.
    pub fn constant(cd: f64, cl: f64, cm: f64) -> Result<Self, ColumnError> {
        Self::from_columns(
            None,
            ColumnValues::Constant(cd),
            ColumnValues::Constant(cl),
            ColumnValues::Constant(cm),
        )
    }

    /// Builds the curves from table columns, tables as periodic splines; see
    /// [`Self::from_columns_with`].
    ///
    /// # Errors
    /// As [`Self::from_columns_with`].
    pub fn from_columns(
        angle_deg: Option<&[f64]>,
        cd: ColumnValues<'_>,
        cl: ColumnValues<'_>,
        cm: ColumnValues<'_>,
    ) -> Result<Self, ColumnError> {
        Self::from_columns_with(angle_deg, cd, cl, cm, Interpolation::Spline)
    }

    /// Builds the curves from table columns, tables interpolated as
    /// `interpolation` says. `angle_deg` (degrees of the angle of attack α)
    /// is needed as soon as one column is a table; constant columns next to
    /// a table stay constant.
    ///
    /// # Errors
    /// [`ColumnError`] naming the column (and entry) for: a table column
    /// without angles, unequal lengths, non-finite values, angles not strictly
    /// increasing or spanning 360° or more, fewer than
    /// [`PeriodicSpline::MIN_POINTS`] angles, a negative C_D.
    pub fn from_columns_with(
        angle_deg: Option<&[f64]>,
        cd: ColumnValues<'_>,
        cl: ColumnValues<'_>,
        cm: ColumnValues<'_>,
        interpolation: Interpolation,
    ) -> Result<Self, ColumnError> {
        let angles = match angle_deg {
            Some(a) => Some(check_angles(a)?),
            None => None,
        };
        let drag = build(Column::Cd, angles.as_deref(), &cd, interpolation)?;
        let lift = build(Column::Cl, angles.as_deref(), &cl, interpolation)?;
        let moment = build(Column::Cm, angles.as_deref(), &cm, interpolation)?;
        Ok(Self { drag, lift, moment })
    }

    /// How the tabulated columns are interpolated (spline when none is
    /// tabulated).
    pub fn interpolation(&self) -> Interpolation {
        let linear = [&self.drag, &self.lift, &self.moment]
            .iter()
            .any(|c| matches!(c, Curve::Linear(_)));
        if linear {
            Interpolation::Linear
        } else {
            Interpolation::Spline
        }
    }

    /// The drag curve (exact interpolant).
    pub fn drag(&self) -> &Curve {
        &self.drag
    }

    /// The lift curve (exact interpolant).
    pub fn lift(&self) -> &Curve {
        &self.lift
    }

    /// The moment curve (exact interpolant).
    pub fn moment(&self) -> &Curve {
        &self.moment
    }

    /// C_D, C_L with slopes (per rad) at `angle` (rad), from the exact
    /// interpolants (splines or straight lines).
    pub fn exact(&self, angle: f64) -> Sample {
        let (cd, cd_slope) = self.drag.eval(angle);
        let (cl, cl_slope) = self.lift.eval(angle);
        Sample {
            cd,
            cd_slope,
            cl,
            cl_slope,
        }
    }
}

/// Checks the angles and returns them in radians.
fn check_angles(a: &[f64]) -> Result<Vec<f64>, ColumnError> {
    let col = Column::AngleDeg;
    if let Some(i) = a.iter().position(|v| !v.is_finite()) {
        return Err(ColumnError::new(
            col,
            Some(i + 1),
            format!("must be finite, got {}", a[i]),
        ));
    }
    if a.len() < PeriodicSpline::MIN_POINTS {
        return Err(ColumnError::new(
            col,
            None,
            format!(
                "the periodic spline needs at least {} angles, got {}",
                PeriodicSpline::MIN_POINTS,
                a.len()
            ),
        ));
    }
    for (i, w) in a.windows(2).enumerate() {
        if w[1] <= w[0] {
            return Err(ColumnError::new(
                col,
                Some(i + 2),
                format!(
                    "angles must increase strictly: {} deg does not exceed the previous {} deg",
                    w[1], w[0]
                ),
            ));
        }
    }
    let span = a[a.len() - 1] - a[0];
    if span >= 360.0 {
        return Err(ColumnError::new(
            col,
            None,
            format!(
                "spans {span} deg; the table is periodic over 360 deg, so list each angle once \
                 (e.g. from -180 to 170, not -180 to 180)"
            ),
        ));
    }
    let rad: Vec<f64> = a.iter().map(|v| v.to_radians()).collect();
    // Guard against a span that rounds to 2π in radians.
    if rad[rad.len() - 1] - rad[0] >= TAU {
        return Err(ColumnError::new(
            col,
            None,
            "spans a full period after conversion to radians",
        ));
    }
    Ok(rad)
}

fn build(
    column: Column,
    angles: Option<&[f64]>,
    values: &ColumnValues<'_>,
    interpolation: Interpolation,
) -> Result<Curve, ColumnError> {
    let check = |i: Option<usize>, v: f64| -> Result<(), ColumnError> {
        if !v.is_finite() {
            return Err(ColumnError::new(
                column,
                i,
                format!("must be finite, got {v}"),
            ));
        }
        if column == Column::Cd && v < 0.0 {
            return Err(ColumnError::new(
                column,
                i,
                format!("a drag coefficient cannot be negative, got {v}"),
            ));
        }
        Ok(())
    };
    match values {
        ColumnValues::Constant(v) => {
            check(None, *v)?;
            Ok(Curve::Constant(*v))
        }
        ColumnValues::Table(ys) => {
            let Some(x) = angles else {
                return Err(ColumnError::new(
                    column,
                    None,
                    "a list of values needs `angle_deg` beside it; give a single number for a constant",
                ));
            };
            if ys.len() != x.len() {
                return Err(ColumnError::new(
                    column,
                    None,
                    format!("has {} values but angle_deg has {}", ys.len(), x.len()),
                ));
            }
            for (i, &v) in ys.iter().enumerate() {
                check(Some(i + 1), v)?;
            }
            Ok(match interpolation {
                Interpolation::Spline => Curve::Spline(PeriodicSpline::new(x, ys)),
                Interpolation::Linear => Curve::Linear(PeriodicLinear::new(x, ys)),
            })
        }
    }
}
