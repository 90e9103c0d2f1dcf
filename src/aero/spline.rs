//! Periodic cubic splines over the angle of attack.
//!
//! Abscissae are radians, the period is 2π. [`PeriodicSpline`] is the exact C²
//! interpolant: its second derivatives at the knots solve a cyclic tridiagonal
//! system (Sherman–Morrison on top of the Thomas algorithm). Evaluation
//! searches the knots; the force kernel reads a resampled table instead
//! ([`super::direction`]).

use super::knots::{PeriodicKnots, Segment};
use std::f64::consts::TAU;

/// Wraps an angle (rad) into `[start, start + 2π)`.
#[inline]
pub fn wrap_from(angle: f64, start: f64) -> f64 {
    let shifted = (angle - start).rem_euclid(TAU);
    // rem_euclid can return TAU itself for tiny negative inputs.
    if shifted >= TAU {
        start
    } else {
        start + shifted
    }
}

/// A C² cubic spline through `(x_i, y_i)`, periodic with period 2π.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicSpline {
    table: PeriodicKnots,
    /// Second derivatives d²y/dx² at the knots (per rad²).
    m: Vec<f64>,
}

impl PeriodicSpline {
    /// The fewest knots this spline accepts.
    pub const MIN_POINTS: usize = PeriodicKnots::MIN_POINTS;

    /// Builds the spline through the knots `x` (rad) and values `y`.
    ///
    /// # Panics
    /// If the lengths differ, there are fewer than [`Self::MIN_POINTS`] knots,
    /// or `x` is not strictly increasing over less than one period. Case
    /// input is checked before it gets here (see [`super::Coefficients::from_columns`]).
    pub fn new(x: &[f64], y: &[f64]) -> Self {
        let table = PeriodicKnots::new(x, y, "PeriodicSpline");
        let n = x.len();
        let h: Vec<f64> = (0..n)
            .map(|i| {
                if i + 1 < n {
                    x[i + 1] - x[i]
                } else {
                    x[0] + TAU - x[n - 1]
                }
            })
            .collect();
        // Row i: h[i-1] m[i-1] + 2 (h[i-1] + h[i]) m[i] + h[i] m[i+1] = rhs[i].
        let prev = |i: usize| (i + n - 1) % n;
        let lower: Vec<f64> = (0..n).map(|i| h[prev(i)]).collect();
        let diag: Vec<f64> = (0..n).map(|i| 2.0 * (h[prev(i)] + h[i])).collect();
        let upper: Vec<f64> = h.clone();
        let rhs: Vec<f64> = (0..n)
            .map(|i| {
                let next = (i + 1) % n;
                6.0 * ((y[next] - y[i]) / h[i] - (y[i] - y[prev(i)]) / h[prev(i)])
            })
            .collect();
        let m = solve_cyclic(&lower, &diag, &upper, &rhs);
        Self { table, m }
    }

    /// Knots (rad).
    pub fn knots(&self) -> &[f64] {
        self.table.knots()
    }

    /// Values at the knots.
    pub fn values(&self) -> &[f64] {
        self.table.values()
    }

    /// Value and slope (per rad) at `angle` (rad, any real number).
    pub fn eval(&self, angle: f64) -> (f64, f64) {
        let Segment { i0, i1, x0, x1, t } = self.table.segment(angle);
        let y = self.table.values();
        let (y0, y1, m0, m1) = (y[i0], y[i1], self.m[i0], self.m[i1]);
        let h = x1 - x0;
        let a = x1 - t;
        let b = t - x0;
        let value = (m0 * a * a * a + m1 * b * b * b) / (6.0 * h)
            + (y0 / h - m0 * h / 6.0) * a
            + (y1 / h - m1 * h / 6.0) * b;
        let slope = (-m0 * a * a + m1 * b * b) / (2.0 * h) + (y1 - y0) / h - (m1 - m0) * h / 6.0;
        (value, slope)
    }
}

/// Solves the cyclic tridiagonal system
/// `lower[i] x[i-1] + diag[i] x[i] + upper[i] x[i+1] = rhs[i]` (indices mod n,
/// n ≥ 3) by Sherman–Morrison: the two corner entries are a rank-one
/// correction of a plain tridiagonal matrix solved twice by Thomas.
fn solve_cyclic(lower: &[f64], diag: &[f64], upper: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let corner_low = lower[0]; // A[0][n-1]
    let corner_high = upper[n - 1]; // A[n-1][0]
    let gamma = -diag[0];
    let mut d = diag.to_vec();
    d[0] -= gamma;
    d[n - 1] -= corner_high * corner_low / gamma;
    let y = solve_tridiagonal(lower, &d, upper, rhs);
    let mut u = vec![0.0; n];
    u[0] = gamma;
    u[n - 1] = corner_high;
    let z = solve_tridiagonal(lower, &d, upper, &u);
    // v = (1, 0, ..., 0, corner_low / gamma)
    let v_dot = |w: &[f64]| w[0] + corner_low / gamma * w[n - 1];
    let factor = v_dot(&y) / (1.0 + v_dot(&z));
    y.iter().zip(&z).map(|(yi, zi)| yi - factor * zi).collect()
}

/// Thomas algorithm; `lower[0]` and `upper[n-1]` are ignored.
fn solve_tridiagonal(lower: &[f64], diag: &[f64], upper: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut x = vec![0.0; n];
    let mut beta = diag[0];
    x[0] = rhs[0] / beta;
    for i in 1..n {
        c[i] = upper[i - 1] / beta;
        beta = diag[i] - lower[i] * c[i];
        x[i] = (rhs[i] - lower[i] * x[i - 1]) / beta;
    }
    for i in (0..n - 1).rev() {
        x[i] -= c[i + 1] * x[i + 1];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cyclic_solver_matches_dense_product() {
        let n = 7;
        let lower: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * i as f64).collect();
        let upper: Vec<f64> = (0..n).map(|i| 0.5 + 0.05 * i as f64).collect();
        let diag: Vec<f64> = (0..n).map(|i| 4.0 + 0.3 * i as f64).collect();
        let x_true: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 0.2).collect();
        let rhs: Vec<f64> = (0..n)
            .map(|i| {
                lower[i] * x_true[(i + n - 1) % n]
                    + diag[i] * x_true[i]
                    + upper[i] * x_true[(i + 1) % n]
            })
            .collect();
        let x = solve_cyclic(&lower, &diag, &upper, &rhs);
        for (a, b) in x.iter().zip(&x_true) {
            assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        }
    }

    #[test]
    fn wrap_stays_in_period() {
        for a in [-20.0, -TAU, -1e-18, 0.0, 3.0, TAU, 100.0] {
            let w = wrap_from(a, -1.0);
            assert!((-1.0..-1.0 + TAU).contains(&w), "{a} -> {w}");
        }
    }
}
