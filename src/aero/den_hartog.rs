//! Den Hartog's criterion for vertical (plunge) galloping and the onset speed
//! of a one-degree-of-freedom oscillator.
//!
//! For a conductor of mass m per unit length on a vertical spring of natural
//! frequency ω and damping ratio ζ, in a horizontal wind U, the quasi-steady
//! lift and drag of [`super::forces`] add the damping `½ρDU (dC_L/dα + C_D)`
//! per unit length (linearised about rest). The total damping
//! `2mζω + ½ρDU (dC_L/dα + C_D)` vanishes at
//!
//! `U_c = 4 m ζ ω / (−ρ D (dC_L/dα + C_D))`,
//!
//! which exists only where the Den Hartog coefficient `dC_L/dα + C_D`
//! (α in radians) is negative.

use super::coefficients::Coefficients;
use std::f64::consts::{PI, TAU};

/// `dC_L/dα + C_D` at `angle` (rad), from the exact spline. Negative means
/// that plunge motion draws energy from the wind.
pub fn den_hartog_coefficient(coefficients: &Coefficients, angle: f64) -> f64 {
    let s = coefficients.exact(angle);
    s.cl_slope + s.cd
}

/// An interval of angles of attack, rad: `start` in [−π, π), `end > start`,
/// possibly beyond π when the interval wraps through ±180°.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleRange {
    pub start: f64,
    pub end: f64,
}

impl AngleRange {
    /// Whether `angle` (rad, any real) lies in the range, modulo 2π.
    pub fn contains(&self, angle: f64) -> bool {
        let a = super::spline::wrap_from(angle, self.start);
        a < self.end
    }
}

/// The angles of attack where the Den Hartog coefficient is negative, found by
/// scanning `samples` equally spaced angles over one period and refining each
/// sign change by bisection to 1e-12 rad. Ranges narrower than the scan step
/// can be missed; 3600 samples (0.1°) resolve any tabulated data.
///
/// # Panics
/// If `samples < 2`.
pub fn unstable_ranges(coefficients: &Coefficients, samples: usize) -> Vec<AngleRange> {
    assert!(samples >= 2, "unstable_ranges: needs at least two samples");
    let f = |a: f64| den_hartog_coefficient(coefficients, a);
    let step = TAU / samples as f64;
    let angle = |i: usize| -PI + step * i as f64;
    let root = |mut lo: f64, mut hi: f64| {
        let below_at_lo = f(lo) < 0.0;
        while hi - lo > 1e-12 {
            let mid = 0.5 * (lo + hi);
            if (f(mid) < 0.0) == below_at_lo {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    // Sign changes: (angle, entering the unstable region?).
    let mut edges = Vec::new();
    for i in 0..samples {
        let (a, b) = (angle(i), angle(i + 1));
        let (fa, fb) = (f(a) < 0.0, f(b) < 0.0);
        if fa != fb {
            edges.push((root(a, b), fb));
        }
    }
    if edges.is_empty() {
        return if f(-PI) < 0.0 {
            vec![AngleRange {
                start: -PI,
                end: PI,
            }]
        } else {
            Vec::new()
        };
    }
    // Rotate so that the list starts with an entry edge, then pair them.
    let first_entry = edges.iter().position(|e| e.1).unwrap_or(0);
    edges.rotate_left(first_entry);
    edges
        .chunks(2)
        .filter_map(|pair| match pair {
            [(start, true), (end, false)] => Some(AngleRange {
                start: *start,
                end: if end > start { *end } else { end + TAU },
            }),
            _ => None,
        })
        .collect()
}

/// Onset wind speed (m/s) of 1-DOF Den Hartog galloping,
/// `U_c = 4 m ζ ω / (−ρ D (dC_L/dα + C_D))`, for mass per unit length m (kg/m),
/// damping ratio ζ, natural frequency ω (rad/s), air density ρ (kg/m³),
/// diameter D (m) and Den Hartog coefficient `dC_L/dα + C_D` (per rad).
/// `None` when the coefficient is not negative (no galloping at any speed).
pub fn onset_speed(
    mass_per_length: f64,
    damping_ratio: f64,
    omega: f64,
    air_density: f64,
    diameter: f64,
    coefficient: f64,
) -> Option<f64> {
    (coefficient < 0.0).then(|| {
        4.0 * mass_per_length * damping_ratio * omega / (-air_density * diameter * coefficient)
    })
}

/// The intervals of `x` where the sampled curve `y(x)` is negative, each end
/// where the straight line between two samples crosses zero (a range still
/// open at the last sample ends there): the unstable angles of a stored Den
/// Hartog chart (`y` = dC_L/dα + C_D against α), or the speeds where a
/// stored stability scan's damping ratio is negative. Samples past the
/// shorter slice are ignored; `x` ascending.
pub fn negative_intervals(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    let crossing = |i: usize| {
        if y[i - 1] == y[i] {
            x[i]
        } else {
            x[i - 1] + (x[i] - x[i - 1]) * y[i - 1] / (y[i - 1] - y[i])
        }
    };
    let mut out = Vec::new();
    let mut start: Option<f64> = None;
    for (i, &yi) in y[..n].iter().enumerate() {
        if yi < 0.0 && start.is_none() {
            start = Some(if i == 0 { x[0] } else { crossing(i) });
        }
        if yi >= 0.0 {
            if let Some(s) = start.take() {
                out.push((s, crossing(i)));
            }
        }
    }
    if let Some(s) = start {
        out.push((s, x[n - 1]));
    }
    out
}
