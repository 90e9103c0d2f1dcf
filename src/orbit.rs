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
//! - growth rate σ (1/s) and state: from the envelope of the orbit, see
//!   below.
//!
//! # Envelope and state
//! The envelope is the amplitude of each full cycle (half the peak-to-peak
//! of the major-axis displacement between two upward crossings, its peaks
//! refined by a parabola through the samples about them) over the last
//! [`STATE_CYCLES`] cycles of the record (all of them if it holds fewer,
//! never fewer than the shape's `cycles`). Over those cycles:
//!
//! - σ is the least-squares slope of ln(amplitude) against time;
//! - the amplitude change Δ is the mean amplitude of the window's last
//!   quarter of cycles over that of its first quarter, less 1;
//! - the envelope's rise (fall) is its largest increase (decrease) from an
//!   earlier cycle to a later one, as a ratio, of the amplitude averaged
//!   over [`SMOOTHING_CYCLES`] consecutive cycles: an orbit of two
//!   frequencies whose cycles alternate in amplitude (measured: ±4 % with a
//!   period of 3 cycles on the limit cycle of `tests/transient_galloping.rs`)
//!   is stationary, not modulated.
//!
//! The state, in this order:
//! - `modulated` when the envelope both rises and falls by more than
//!   [`MODULATION`] (beating of two modes, a switch between modes): no single
//!   rate describes it;
//! - `settled` when |σ| / f ≤ [`SETTLED_RATE_PER_CYCLE`] **and**
//!   |Δ| ≤ [`SETTLED_CHANGE`]: a slow drift over a long window fails the
//!   change, a fast growth over a few cycles fails the rate;
//! - else `growing` or `decaying` by the sign of Δ (of σ if |Δ| is within
//!   its threshold).
//!
//! `docs/orbit.md` states the same with the reasons for the thresholds.

use serde::Serialize;

/// Full cycles of the envelope the state is judged over (at most; fewer if
/// the record holds fewer): 71 s of the shipped case's 0.42 Hz orbit.
pub const STATE_CYCLES: usize = 30;
/// Consecutive cycles the envelope is averaged over for its rise and fall.
pub const SMOOTHING_CYCLES: usize = 5;
/// Largest |σ| / f (relative amplitude change per cycle) of a settled orbit:
/// 0.1 % per cycle, 4.2e-4 1/s at 0.42 Hz. It decides over short windows,
/// where the amplitude change stays small whatever the rate.
pub const SETTLED_RATE_PER_CYCLE: f64 = 1e-3;
/// Largest |Δ|, the relative amplitude change over the state's cycles, of a
/// settled orbit: 1 %, a peak-to-peak steady to two digits. Over a full
/// window it is the stricter test: the quarters' centres are 23 cycles
/// apart, so it stops any rate above 0.043 % per cycle (1.8e-4 1/s at
/// 0.42 Hz, an amplitude doubling in no less than an hour).
pub const SETTLED_CHANGE: f64 = 0.01;
/// Rise and fall of the envelope above which an orbit is modulated: 5 %,
/// five times the settled change and far above the scatter of the
/// refined per-cycle peaks (below 0.1 % at 24 samples per cycle).
pub const MODULATION: f64 = 0.05;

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

/// Whether the orbit's amplitude still changes (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum OrbitState {
    Settled,
    Growing,
    Decaying,
    /// The envelope rises and falls: beating, or a switch between modes.
    Modulated,
}

impl OrbitState {
    /// The name used in tables and files (as serialised).
    pub fn name(self) -> &'static str {
        match self {
            OrbitState::Settled => "settled",
            OrbitState::Growing => "growing",
            OrbitState::Decaying => "decaying",
            OrbitState::Modulated => "modulated",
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
    /// 1/s, amplitude ∝ e^{σt}: the least-squares rate of the envelope over
    /// the last `state_cycles` cycles.
    pub growth_rate: f64,
    /// Relative amplitude change Δ over those cycles (last quarter's mean
    /// amplitude over the first quarter's, less 1).
    pub amplitude_change: f64,
    /// The smaller of the envelope's largest rise and largest fall over
    /// those cycles, as a ratio (0 for a monotonic envelope).
    pub modulation: f64,
    /// Number of full cycles the shape (peak-to-peaks, ellipse, frequency)
    /// is measured over.
    pub cycles: usize,
    /// s, first and last time of the cycles analysed (the settled window
    /// the plots draw); not in the JSON summary.
    #[serde(skip)]
    pub window: [f64; 2],
    /// Number of full cycles the state and growth rate are judged over.
    pub state_cycles: usize,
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

    let period = (end.0 - start.0) / used as f64;
    let state_cycles = (crossings.len() - 1).min(cycles.max(STATE_CYCLES));
    let envelope: Vec<(f64, f64)> = (crossings.len() - 1 - state_cycles..crossings.len() - 1)
        .filter_map(|c| {
            let (a, b) = (crossings[c].1, crossings[c + 1].1);
            let amplitude = 0.5 * refined_peak_to_peak(&signal, a, b);
            (amplitude > 0.0).then(|| (0.5 * (t[a] + t[b]), amplitude.ln()))
        })
        .collect();
    let judged = judge(&envelope, 1.0 / period);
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
        state: judged.state,
        growth_rate: judged.growth_rate,
        amplitude_change: judged.amplitude_change,
        modulation: judged.modulation,
        cycles: used,
        window: [start.0, end.0],
        state_cycles,
    })
}

/// What the envelope says about an orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Judged {
    state: OrbitState,
    growth_rate: f64,
    amplitude_change: f64,
    modulation: f64,
}

/// The state of an orbit of `frequency` (Hz) from its envelope: (time s,
/// ln amplitude) per cycle, in time order (module docs).
fn judge(envelope: &[(f64, f64)], frequency: f64) -> Judged {
    let growth_rate = if envelope.len() >= 2 {
        slope(envelope)
    } else {
        0.0
    };
    let quarter = (envelope.len() / 4).max(1);
    let amplitude_change = if envelope.is_empty() {
        0.0
    } else {
        let (first, last) = (&envelope[..quarter], &envelope[envelope.len() - quarter..]);
        (mean_ln(last) - mean_ln(first)).exp() - 1.0
    };
    // The largest rise and fall of the smoothed ln amplitude from an earlier
    // cycle to a later one, in one pass over the running least and largest.
    let width = SMOOTHING_CYCLES.min(envelope.len()).max(1);
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut rise, mut fall) = (0.0f64, 0.0f64);
    for a in envelope.windows(width).map(mean_ln) {
        rise = rise.max(a - low);
        fall = fall.max(high - a);
        low = low.min(a);
        high = high.max(a);
    }
    let modulation = rise.min(fall).exp() - 1.0;
    let state = if modulation > MODULATION {
        OrbitState::Modulated
    } else if growth_rate.abs() <= SETTLED_RATE_PER_CYCLE * frequency
        && amplitude_change.abs() <= SETTLED_CHANGE
    {
        OrbitState::Settled
    } else {
        let sign = if amplitude_change.abs() > SETTLED_CHANGE {
            amplitude_change
        } else {
            growth_rate
        };
        if sign > 0.0 {
            OrbitState::Growing
        } else {
            OrbitState::Decaying
        }
    };
    Judged {
        state,
        growth_rate,
        amplitude_change,
        modulation,
    }
}

/// ln of the mean amplitude of `cycles` (time s, ln amplitude).
fn mean_ln(cycles: &[(f64, f64)]) -> f64 {
    let sum: f64 = cycles.iter().map(|c| c.1.exp()).sum();
    (sum / cycles.len() as f64).ln()
}

/// Peak-to-peak of `signal[a..=b]`, its largest and least samples refined by
/// the parabola through each and its two neighbours (the neighbours exist
/// in `signal`, or the sample is taken as it is).
fn refined_peak_to_peak(signal: &[f64], a: usize, b: usize) -> f64 {
    let pick = |better: fn(f64, f64) -> bool| {
        (a..=b).fold(a, |k, i| if better(signal[i], signal[k]) { i } else { k })
    };
    let refine = |k: usize| {
        if k == 0 || k + 1 >= signal.len() {
            return signal[k];
        }
        let (l, c, r) = (signal[k - 1], signal[k], signal[k + 1]);
        let curvature = l - 2.0 * c + r;
        if curvature == 0.0 {
            c
        } else {
            c - (r - l) * (r - l) / (8.0 * curvature)
        }
    };
    refine(pick(|x, y| x > y)) - refine(pick(|x, y| x < y))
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
