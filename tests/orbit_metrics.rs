//! Orbit metrics on synthetic orbits whose ellipse, frequency and growth are
//! known in closed form.

use gallop::orbit::{orbit_metrics, OrbitState, Sense};

/// An elliptical orbit with semi-axes a ≥ b, major axis tilted by `tilt`
/// (rad) from +y toward +z, angular frequency ω, amplitude ∝ e^{σt}, and the
/// sense given by the sign of `turn` (+1: y leads z, see below).
fn ellipse(
    a: f64,
    b: f64,
    tilt: f64,
    omega: f64,
    sigma: f64,
    turn: f64,
    duration: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let dt = 0.002;
    let n = (duration / dt) as usize;
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..n {
        let t = k as f64 * dt;
        let g = (sigma * t).exp();
        let (p, q) = (a * (omega * t).cos() * g, turn * b * (omega * t).sin() * g);
        out.0.push(t);
        out.1.push(p * tilt.cos() - q * tilt.sin());
        out.2.push(p * tilt.sin() + q * tilt.cos());
    }
    out
}

#[test]
fn steady_tilted_ellipse() {
    let (a, b, tilt, omega) = (
        1.5,
        0.4,
        30f64.to_radians(),
        2.0 * std::f64::consts::PI * 0.4,
    );
    let (t, y, z) = ellipse(a, b, tilt, omega, 0.0, 1.0, 60.0);
    let m = orbit_metrics(&t, &y, &z, 5).unwrap();
    assert!(
        (m.frequency - 0.4).abs() < 1e-3,
        "frequency {}",
        m.frequency
    );
    assert!(
        (m.ellipse.major - 2.0 * a).abs() < 1e-3 * a,
        "major {}",
        m.ellipse.major
    );
    assert!(
        (m.ellipse.minor - 2.0 * b).abs() < 1e-2 * b,
        "minor {}",
        m.ellipse.minor
    );
    assert!(
        (m.ellipse.tilt_deg - 30.0).abs() < 0.1,
        "tilt {}",
        m.ellipse.tilt_deg
    );
    // Peak-to-peak of the rotated ellipse: 2 √(a² cos² + b² sin²) horizontally.
    let h = 2.0 * (a * a * tilt.cos().powi(2) + b * b * tilt.sin().powi(2)).sqrt();
    let v = 2.0 * (a * a * tilt.sin().powi(2) + b * b * tilt.cos().powi(2)).sqrt();
    assert!((m.horizontal_peak_to_peak - h).abs() < 1e-3 * h);
    assert!((m.vertical_peak_to_peak - v).abs() < 1e-3 * v);
    assert_eq!(m.state, OrbitState::Settled);
    assert!(m.growth_rate.abs() < 1e-4);
    assert_eq!(m.cycles, 5);
}

#[test]
fn sense_seen_looking_along_x() {
    // y = cos, z = sin: the point turns from +y toward +z. Looking along +x,
    // +y is on the viewer's left and +z up, so left → up is clockwise.
    let omega = 3.0;
    let (t, y, z) = ellipse(1.0, 0.5, 0.0, omega, 0.0, 1.0, 30.0);
    assert_eq!(
        orbit_metrics(&t, &y, &z, 3).unwrap().ellipse.sense,
        Sense::Clockwise
    );
    let (t, y, z) = ellipse(1.0, 0.5, 0.0, omega, 0.0, -1.0, 30.0);
    assert_eq!(
        orbit_metrics(&t, &y, &z, 3).unwrap().ellipse.sense,
        Sense::Counterclockwise
    );
}

#[test]
fn growth_and_decay_rates() {
    for sigma in [0.05, -0.08] {
        let (t, y, z) = ellipse(0.2, 0.05, -60f64.to_radians(), 4.0, sigma, 1.0, 40.0);
        let m = orbit_metrics(&t, &y, &z, 6).unwrap();
        assert!(
            ((m.growth_rate - sigma) / sigma).abs() < 0.01,
            "σ {} vs {sigma}",
            m.growth_rate
        );
        let expected = if sigma > 0.0 {
            OrbitState::Growing
        } else {
            OrbitState::Decaying
        };
        assert_eq!(m.state, expected);
        assert!((m.ellipse.tilt_deg + 60.0).abs() < 0.5);
    }
}

#[test]
fn no_oscillation_gives_no_metrics() {
    let t: Vec<f64> = (0..1000).map(|k| k as f64 * 0.01).collect();
    let y: Vec<f64> = t.iter().map(|t| 0.1 * t).collect();
    let z = vec![0.0; t.len()];
    assert!(orbit_metrics(&t, &y, &z, 3).is_none());
}

// The orbit state on synthetic envelopes whose rate is known in closed form
// (gallop::orbit module docs, docs/output.md "Orbit state").

use gallop::orbit::{OrbitMetrics, SETTLED_CHANGE, SETTLED_RATE_PER_CYCLE, STATE_CYCLES};
use std::f64::consts::TAU;

/// Hz, the frequency of the synthetic orbits (the shipped case's 0.42 Hz
/// orbit is of this order).
const F: f64 = 0.4;

/// The metrics of a vertical-dominated orbit sampled 40 times a cycle for
/// `cycles` cycles: z = a(t) cos(ωt) + `extra`(t), y = 0.2 z, `a` the
/// envelope.
fn metrics_of(cycles: f64, a: impl Fn(f64) -> f64, extra: impl Fn(f64) -> f64) -> OrbitMetrics {
    let dt = 1.0 / (40.0 * F);
    let n = (cycles / F / dt) as usize;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let z: Vec<f64> = t
        .iter()
        .map(|&t| a(t) * (TAU * F * t).cos() + extra(t))
        .collect();
    let y: Vec<f64> = z.iter().map(|z| 0.2 * z).collect();
    orbit_metrics(&t, &y, &z, 5).unwrap()
}

fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn pure_growth_and_pure_decay_give_their_rate_and_label() {
    for (sigma, state) in [(0.02, OrbitState::Growing), (-0.02, OrbitState::Decaying)] {
        let m = metrics_of(80.0, |t| (sigma * t).exp(), |_| 0.0);
        println!("σ {sigma}: {m:?}");
        assert_eq!(m.state, state);
        assert_eq!(m.state_cycles, STATE_CYCLES);
        assert!(relative(m.growth_rate, sigma) < 1e-3, "{}", m.growth_rate);
        // Δ between the quarters' centres, 23 cycles apart in 30.
        let change = (sigma * 23.0 / F).exp() - 1.0;
        assert!(
            relative(m.amplitude_change, change) < 1e-2,
            "{}",
            m.amplitude_change
        );
        assert!(m.modulation < 1e-3);
    }
}

/// Landau's amplitude equation da/dt = σ₀ a (1 − a²/A²) (the weakly
/// nonlinear saturation of a galloping mode), solved in closed form:
/// a = A / √(1 + (A²/a₀² − 1) e^{−2σ₀t}); its rate d ln a/dt = σ₀ (1 − a²/A²).
fn landau(t: f64) -> f64 {
    let (a0, big_a, s0): (f64, f64, f64) = (0.05, 2.0, 0.02);
    big_a / (1.0 + ((big_a / a0).powi(2) - 1.0) * (-2.0 * s0 * t).exp()).sqrt()
}

/// 1/s, the least-squares slope of ln `a` over the last [`STATE_CYCLES`]
/// cycles of a record of `cycles` cycles of a(t) cos(ωt): its upward
/// crossings are at ωt = 2πn − π/2 (the envelope changes little in a cycle),
/// the cycles' centres half a period later.
fn window_slope(cycles: f64, a: impl Fn(f64) -> f64) -> f64 {
    // The last crossing before the record's end.
    let last = (cycles + 0.25).floor();
    let points: Vec<(f64, f64)> = (0..STATE_CYCLES)
        .map(|k| {
            let t = (last - 0.75 - k as f64) / F;
            (t, a(t).ln())
        })
        .collect();
    let n = points.len() as f64;
    let (mt, ml) = points
        .iter()
        .fold((0.0, 0.0), |s, p| (s.0 + p.0 / n, s.1 + p.1 / n));
    let num: f64 = points.iter().map(|p| (p.0 - mt) * (p.1 - ml)).sum();
    let den: f64 = points.iter().map(|p| (p.0 - mt).powi(2)).sum();
    num / den
}

#[test]
fn a_limit_cycle_settles_and_its_approach_is_still_growing() {
    // After 400 cycles (1000 s, 20 e-folds of σ₀) the rate is 1e-9 1/s.
    let m = metrics_of(400.0, landau, |_| 0.0);
    assert_eq!(m.state, OrbitState::Settled);
    assert!(m.growth_rate.abs() < 1e-6, "{}", m.growth_rate);
    assert!(relative(m.vertical_peak_to_peak, 4.0) < 1e-3);
    // After 100 cycles (250 s) the amplitude is at 97 % of its limit and
    // grows at 1.4e-3 1/s, 0.34 % per cycle: the former definition (below 1 %
    // per cycle over the last 5 cycles) called it settled. Over the last 30
    // cycles it grew by 13 %.
    let m = metrics_of(100.0, landau, |_| 0.0);
    let expected = window_slope(100.0, landau);
    println!("{m:?} against σ = {expected}");
    assert_eq!(m.state, OrbitState::Growing);
    assert!(m.amplitude_change > 0.1, "{}", m.amplitude_change);
    assert!(
        relative(m.growth_rate, expected) < 1e-3,
        "{}",
        m.growth_rate
    );
}

#[test]
fn beating_of_two_modes_is_modulated_and_its_trend_is_bounded() {
    // Two modes 10 % apart in frequency, the second at r = 0.2 of the first,
    // both growing at σ: the envelope e^{σt} |1 + r e^{iΔωt}| beats every 10
    // cycles between (1 − r) and (1 + r).
    let (r, sigma) = (0.2, 0.01);
    let m = metrics_of(
        100.0,
        |t| (sigma * t).exp(),
        |t| r * (sigma * t).exp() * (1.1 * TAU * F * t).cos(),
    );
    println!("{m:?}");
    assert_eq!(m.state, OrbitState::Modulated);
    // The fall of the envelope averaged over 5 cycles: the mean over half a
    // beat keeps sin(π/2) / (5 sin(π/10)) = 0.647 of r, and the trend takes
    // back σ over that half beat (5 cycles).
    let kept = r / (5.0 * (std::f64::consts::PI / 10.0).sin());
    let fall = ((1.0 + kept) / (1.0 - kept)).ln() - sigma * 5.0 / F;
    assert!(
        relative(m.modulation, fall.exp() - 1.0) < 0.02,
        "{}",
        m.modulation
    );
    // The least-squares slope of a periodic p(t) over a window W is at most
    // 3 max|p| / W: here max|ln|1 + r e^{iθ}|| = −ln(1 − r), W = 29 cycles.
    let bound = -3.0 * (1.0 - r).ln() / (29.0 / F);
    assert!(
        (m.growth_rate - sigma).abs() < bound,
        "{} vs {sigma} ± {bound}",
        m.growth_rate
    );
}

#[test]
fn a_slow_drift_is_not_settled() {
    // 0.06 % per cycle: below the rate threshold, but the amplitude changes by
    // e^{23 · 6e-4} − 1 = 1.4 % over the window, above the 1 % of a settled
    // orbit (the former definition called it settled).
    let sigma = 6e-4 * F;
    assert!(sigma < SETTLED_RATE_PER_CYCLE * F);
    let m = metrics_of(60.0, |t| (sigma * t).exp(), |_| 0.0);
    println!("{m:?}");
    assert!(m.amplitude_change > SETTLED_CHANGE);
    assert_eq!(m.state, OrbitState::Growing);
    assert!(relative(m.growth_rate, sigma) < 1e-2, "{}", m.growth_rate);
    // 0.15 % per cycle over only 6 cycles changes the amplitude by 0.75 %:
    // the rate decides.
    let sigma = 1.5e-3 * F;
    let m = metrics_of(7.0, |t| (sigma * t).exp(), |_| 0.0);
    println!("{m:?}");
    assert!(m.amplitude_change < SETTLED_CHANGE);
    assert_eq!(m.state, OrbitState::Growing);
    assert!(relative(m.growth_rate, sigma) < 2e-2, "{}", m.growth_rate);
    // A steady orbit whose centre drifts by 1 % of its amplitude per cycle
    // (a slowly changing mean position) is settled, at no rate.
    let m = metrics_of(60.0, |_| 1.0, |t| 0.01 * F * t);
    println!("{m:?}");
    assert_eq!(m.state, OrbitState::Settled);
    assert!(m.growth_rate.abs() < 1e-5, "{}", m.growth_rate);
}
