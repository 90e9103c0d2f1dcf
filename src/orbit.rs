//! Metrics of a monitored orbit: the path of one point of the conductor in the
//! plane across the line, horizontal y (downwind positive) against vertical z
//! (up positive), both in metres relative to the static state.
//!
//! The last `cycles` full cycles are analysed. Cycles are delimited by the
//! upward zero crossings of the displacement along the orbit's major axis.
//!
//! - peak-to-peak amplitudes: max − min of y and of z over those cycles;
//! - ellipse: from the covariance of (y, z); for a harmonic orbit the semi-axes
//!   are √(2 λ) of its eigenvalues, and `major` / `minor` are the **full** axes
//!   (twice the semi-axes, m); `tilt_deg` is the angle of the major axis from
//!   the horizontal +y toward +z, in (−90°, 90°];
//! - sense: seen looking along +x (so +y points to the viewer's left), from
//!   the sign of ∮ (y dz − z dy): positive is clockwise;
//! - growth rate σ (1/s): least-squares slope of ln(amplitude) of each cycle
//!   against time, amplitude ∝ e^{σt}; the orbit is settled when the amplitude
//!   changes by less than [`SETTLED_CHANGE_PER_CYCLE`] per cycle.

use serde::Serialize;

/// Relative amplitude change per cycle below which an orbit is settled.
pub const SETTLED_CHANGE_PER_CYCLE: f64 = 0.01;

/// Sense of travel round the orbit, seen looking along +x.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Sense {
    Clockwise,
    Counterclockwise,
}

impl Sense {
    /// The name used in tables and files (as serialised).
    pub fn name(self) -> &'static str {
        match self {
            Sense::Clockwise => "clockwise",
            Sense::Counterclockwise => "counterclockwise",
        }
    }
}

/// Whether the orbit still grows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum OrbitState {
    Settled,
    Growing,
    Decaying,
}

impl OrbitState {
    /// The name used in tables and files (as serialised).
    pub fn name(self) -> &'static str {
        match self {
            OrbitState::Settled => "settled",
            OrbitState::Growing => "growing",
            OrbitState::Decaying => "decaying",
        }
    }
}

/// The ellipse fitted to an orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ellipse {
    /// m, full major axis.
    pub major: f64,
    /// m, full minor axis.
    pub minor: f64,
    /// degrees, major axis from horizontal (+y) toward up (+z), in (−90, 90].
    pub tilt_deg: f64,
    pub sense: Sense,
}

/// Metrics of the last cycles of an orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrbitMetrics {
    /// m.
    pub vertical_peak_to_peak: f64,
    /// m.
    pub horizontal_peak_to_peak: f64,
    /// Hz, inverse of the mean cycle period.
    pub frequency: f64,
    pub ellipse: Ellipse,
    pub state: OrbitState,
    /// 1/s, amplitude ∝ e^{σt}.
    pub growth_rate: f64,
    /// Number of full cycles analysed.
    pub cycles: usize,
    /// s, first and last time of the cycles analysed (the settled window
    /// the plots draw); not in the JSON summary.
    #[serde(skip)]
    pub window: [f64; 2],
}

/// Metrics of the last `cycles` full cycles of the orbit sampled at times `t`
/// (s, increasing) with horizontal `y` and vertical `z` (m). `None` when the
/// record holds fewer than two full cycles (no oscillation to measure).
///
/// # Panics
/// If the three slices differ in length or `cycles` is zero.
pub fn orbit_metrics(t: &[f64], y: &[f64], z: &[f64], cycles: usize) -> Option<OrbitMetrics> {
    assert!(
        t.len() == y.len() && t.len() == z.len(),
        "t, y, z lengths differ"
    );
    assert!(cycles > 0, "cycles must be positive");
    let n = t.len();
    if n < 8 {
        return None;
    }
    // Major axis of the second half of the record decides the cycle signal.
    let tail = n / 2;
    let (_, axis) = principal_axes(&y[tail..], &z[tail..]);
    let signal: Vec<f64> = y
        .iter()
        .zip(z)
        .map(|(a, b)| a * axis[0] + b * axis[1])
        .collect();
    let crossings = upward_crossings(t, &signal, tail);
    if crossings.len() < 3 {
        return None;
    }
    let used = (crossings.len() - 1).min(cycles);
    let first = crossings.len() - 1 - used;
    let (start, end) = (crossings[first], *crossings.last()?);
    let window: Vec<usize> = (0..n)
        .filter(|&k| t[k] >= start.0 && t[k] <= end.0)
        .collect();
    let (wy, wz): (Vec<f64>, Vec<f64>) = window.iter().map(|&k| (y[k], z[k])).unzip();

    let ([l1, l2], major_axis) = principal_axes(&wy, &wz);
    let mut tilt = major_axis[1].atan2(major_axis[0]).to_degrees();
    if tilt <= -90.0 {
        tilt += 180.0;
    } else if tilt > 90.0 {
        tilt -= 180.0;
    }
    let circulation: f64 = wy
        .windows(2)
        .zip(wz.windows(2))
        .map(|(a, b)| 0.5 * (a[0] + a[1]) * (b[1] - b[0]) - 0.5 * (b[0] + b[1]) * (a[1] - a[0]))
        .sum();

    // Amplitude of each analysed cycle, for the growth rate.
    let points: Vec<(f64, f64)> = (first..crossings.len() - 1)
        .filter_map(|c| {
            let (a, b) = (crossings[c].1, crossings[c + 1].1);
            let s = &signal[a..=b];
            let amplitude = 0.5 * peak_to_peak(s);
            (amplitude > 0.0).then(|| (0.5 * (t[a] + t[b]), amplitude.ln()))
        })
        .collect();
    let period = (end.0 - start.0) / used as f64;
    let growth_rate = if points.len() >= 2 {
        slope(&points)
    } else {
        0.0
    };
    let change = (growth_rate * period).exp() - 1.0;
    let state = if change.abs() < SETTLED_CHANGE_PER_CYCLE {
        OrbitState::Settled
    } else if change > 0.0 {
        OrbitState::Growing
    } else {
        OrbitState::Decaying
    };
    Some(OrbitMetrics {
        vertical_peak_to_peak: peak_to_peak(&wz),
        horizontal_peak_to_peak: peak_to_peak(&wy),
        frequency: 1.0 / period,
        ellipse: Ellipse {
            major: 2.0 * (2.0 * l1.max(0.0)).sqrt(),
            minor: 2.0 * (2.0 * l2.max(0.0)).sqrt(),
            tilt_deg: tilt,
            sense: if circulation > 0.0 {
                Sense::Clockwise
            } else {
                Sense::Counterclockwise
            },
        },
        state,
        growth_rate,
        cycles: used,
        window: [start.0, end.0],
    })
}

/// The running least and largest horizontal (y) and vertical (z)
/// displacement of one point, m: its orbit's bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremes {
    /// [y, z], the least so far (+∞ before any sample).
    pub min: [f64; 2],
    /// [y, z], the largest so far (−∞ before any sample).
    pub max: [f64; 2],
}

impl Extremes {
    /// No sample yet.
    pub const EMPTY: Self = Self {
        min: [f64::INFINITY; 2],
        max: [f64::NEG_INFINITY; 2],
    };

    /// Takes the displacement `[y, z]` (m) into account.
    pub fn add(&mut self, d: [f64; 2]) {
        for ((lo, hi), x) in self.min.iter_mut().zip(self.max.iter_mut()).zip(d) {
            *lo = lo.min(x);
            *hi = hi.max(x);
        }
    }

    /// m, max − min of component `c` (0: y, 1: z); 0 before any sample.
    pub fn peak_to_peak(&self, c: usize) -> f64 {
        (self.max[c] - self.min[c]).max(0.0)
    }
}

/// Largest minus smallest value (m for positions).
pub(crate) fn peak_to_peak(v: &[f64]) -> f64 {
    v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
}

/// Eigenvalues (descending) of the covariance of (y, z) and the unit
/// eigenvector of the larger one, at an angle in (−90°, 90°] from +y
/// towards +z.
pub(crate) fn principal_axes(y: &[f64], z: &[f64]) -> ([f64; 2], [f64; 2]) {
    let n = y.len() as f64;
    let (my, mz) = (y.iter().sum::<f64>() / n, z.iter().sum::<f64>() / n);
    let (mut syy, mut szz, mut syz) = (0.0, 0.0, 0.0);
    for (a, b) in y.iter().zip(z) {
        let (dy, dz) = (a - my, b - mz);
        syy += dy * dy;
        szz += dz * dz;
        syz += dy * dz;
    }
    let (syy, szz, syz) = (syy / n, szz / n, syz / n);
    let mean = 0.5 * (syy + szz);
    let radius = (0.5 * (syy - szz)).hypot(syz);
    let angle = 0.5 * (2.0 * syz).atan2(syy - szz);
    ([mean + radius, mean - radius], [angle.cos(), angle.sin()])
}

/// Upward zero crossings of `signal` minus its mean over `from..`: (time,
/// index of the sample just after the crossing).
fn upward_crossings(t: &[f64], signal: &[f64], from: usize) -> Vec<(f64, usize)> {
    let tail = &signal[from..];
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    (1..signal.len())
        .filter_map(|k| {
            let (a, b) = (signal[k - 1] - mean, signal[k] - mean);
            (a < 0.0 && b >= 0.0).then(|| (t[k - 1] + (t[k] - t[k - 1]) * (-a / (b - a)), k))
        })
        .collect()
}

/// Least-squares slope of y against x.
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(sx, sy), (x, y)| (sx + x / n, sy + y / n));
    let (num, den) = points.iter().fold((0.0, 0.0), |(num, den), (x, y)| {
        (num + (x - mx) * (y - my), den + (x - mx) * (x - mx))
    });
    num / den
}
