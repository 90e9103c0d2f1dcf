//! The knots of a periodic table over the angle of attack (rad, period 2π),
//! shared by the spline and the piecewise-linear interpolant: their checks
//! and the search for the interval that holds an angle.

use super::spline::wrap_from;
use std::f64::consts::TAU;

/// Knots `x` (rad, strictly increasing, spanning less than 2π) and values.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicKnots {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl PeriodicKnots {
    /// The fewest knots a periodic table accepts.
    pub const MIN_POINTS: usize = 3;

    /// The table `(x_i, y_i)`; `who` names the interpolant in a panic.
    ///
    /// # Panics
    /// If the lengths differ, there are fewer than [`Self::MIN_POINTS`] knots,
    /// or `x` is not strictly increasing over less than one period. Case
    /// input is checked before it gets here (see [`super::Coefficients::from_columns`]).
    pub fn new(x: &[f64], y: &[f64], who: &str) -> Self {
        let n = x.len();
        assert_eq!(n, y.len(), "{who}: x and y lengths differ");
        assert!(n >= Self::MIN_POINTS, "{who}: too few knots");
        assert!(
            x.windows(2).all(|w| w[1] > w[0]) && x[n - 1] - x[0] < TAU,
            "{who}: knots must increase strictly within one period"
        );
        Self {
            x: x.to_vec(),
            y: y.to_vec(),
        }
    }

    /// Knots (rad).
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// Values at the knots.
    pub fn values(&self) -> &[f64] {
        &self.y
    }

    /// The interval that holds `angle` (rad, any real).
    pub fn segment(&self, angle: f64) -> Segment {
        let (x, n) = (&self.x, self.x.len());
        let t = wrap_from(angle, x[0]);
        // Index of the last knot not after t.
        let i0 = x.partition_point(|&xi| xi <= t).saturating_sub(1);
        let (i1, x1) = if i0 + 1 < n {
            (i0 + 1, x[i0 + 1])
        } else {
            (0, x[0] + TAU)
        };
        Segment {
            i0,
            i1,
            x0: x[i0],
            x1,
            t,
        }
    }
}

/// The interval of a periodic table that holds an angle: knots `i0`, `i1`
/// at `x0 <= t < x1` (rad), `t` the angle wrapped into the table's period.
/// The last interval wraps: `i1 = 0`, `x1 = x[0] + 2π`. An angle on a knot
/// belongs to the interval that starts there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub i0: usize,
    pub i1: usize,
    pub x0: f64,
    pub x1: f64,
    pub t: f64,
}
