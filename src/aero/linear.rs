//! Periodic piecewise-linear interpolation over the angle of attack, as
//! measured tables are often used (e.g. the YQY_BB tables of
//! `meshes/aero/yqy-*.toml`, which their source reads this way).
//!
//! Abscissae are radians, the period is 2π: the last knot joins the first
//! across the period. The slope on an interval is that interval's secant. At
//! a knot the slope is one-sided: the slope of the interval that *starts* at
//! the knot (the one towards increasing α), the value being continuous.

use super::knots::{PeriodicKnots, Segment};

/// Straight lines between `(x_i, y_i)`, periodic with period 2π.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicLinear(PeriodicKnots);

impl PeriodicLinear {
    /// The interpolant through the knots `x` (rad) and values `y`.
    ///
    /// # Panics
    /// As [`PeriodicKnots::new`].
    pub fn new(x: &[f64], y: &[f64]) -> Self {
        Self(PeriodicKnots::new(x, y, "PeriodicLinear"))
    }

    /// Knots (rad).
    pub fn knots(&self) -> &[f64] {
        self.0.knots()
    }

    /// Values at the knots.
    pub fn values(&self) -> &[f64] {
        self.0.values()
    }

    /// Value and slope (per rad) at `angle` (rad, any real number); on a
    /// knot, the slope of the interval that starts there.
    pub fn eval(&self, angle: f64) -> (f64, f64) {
        let Segment { i0, i1, x0, x1, t } = self.0.segment(angle);
        let y = self.0.values();
        let slope = (y[i1] - y[i0]) / (x1 - x0);
        (y[i0] + slope * (t - x0), slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn secant_slopes_the_right_hand_one_on_a_knot_and_the_period_closes() {
        let deg = |d: f64| d.to_radians();
        let line = PeriodicLinear::new(&[0.0, deg(90.0), deg(180.0)], &[0.0, 1.0, 3.0]);
        let per_rad = |dy: f64, dx_deg: f64| dy / deg(dx_deg);
        let (v, s) = line.eval(deg(45.0));
        assert!((v - 0.5).abs() < 1e-15 && (s - per_rad(1.0, 90.0)).abs() < 1e-12);
        // On the knot at 90°: the value, and the slope of 90°–180°.
        let (v, s) = line.eval(deg(90.0));
        assert!((v - 1.0).abs() < 1e-12 && (s - per_rad(2.0, 90.0)).abs() < 1e-12);
        // 180°–360° closes onto the first knot: from 3 down to 0.
        let (v, s) = line.eval(deg(270.0) - TAU);
        assert!((v - 1.5).abs() < 1e-12 && (s - per_rad(-3.0, 180.0)).abs() < 1e-12);
    }
}
