//! HHT-α and RK4 in the nonlinear geometry (issue 22: "support an implicit
//! Newton step (Newmark / HHT) and an explicit RK4 step"), checked on the
//! reference span of `tests/reference_opensees.rs` (300 m, H = 25 kN,
//! m = 2.375 kg/m, EA = 1e8 N; `tests/reference/span-300m.toml`):
//!
//! - HHT with α = 0 is the average-acceleration rule written another way:
//!   it reproduces the Newmark run to round-off;
//! - HHT with α = 0.05 stays within the tolerances (largest tension
//!   3 %, antinode extremes 5 %) of OpenSees's `corotTruss` runs
//!   (`tests/reference/opensees_span.json`, Newmark average acceleration,
//!   the same elements and step) while the chain stays taut;
//! - RK4 at its stable step agrees with Newmark converged in dt, closer to
//!   the finer Newmark run than the coarser one is (Richardson's view of
//!   Newmark's O(dt²) error);
//! - RK4's step limit is the axial waves' (c = √(EA/m): the straight chain's
//!   highest frequency 2c/L₀, so dt ≤ R L₀/(2c) with R = 2.6 the radius of
//!   the half-disk inside RK4's stability region), refused above it naming
//!   `solver.dt`; undamped, its energy drifts by little.

use gallop::error::{CaseError, Error};
use gallop::model::Section;
use gallop::nonlinear::rk4::{Rk4, STABILITY_RADIUS};
use gallop::nonlinear::run::{run, Outcome};
use gallop::nonlinear::{self, Chain};
use gallop::transient::Transient;
use serde_json::Value;
use std::f64::consts::PI;
use std::sync::atomic::AtomicBool;

const REFERENCE: &str = include_str!("reference/span-300m.toml");

/// The reference span at `elements` per span, stepped by `scheme` (the
/// `[solver]` lines) at `dt` for `duration` s, undamped, from the velocity
/// `v0 · sin(n π x / l)` along `direction`, monitored at `x = antinode` m.
fn case(
    elements: usize,
    scheme: &str,
    (dt, duration): (f64, f64),
    (n, v0, direction): (u64, f64, &str),
    antinode: f64,
) -> String {
    REFERENCE.replace(
        "elements_per_span = 200",
        &format!("elements_per_span = {elements}"),
    ) + &format!(
        "[solver]\n{scheme}\ngeometry = \"nonlinear\"\ndt = {dt}\nduration = {duration}\n\
         [initial]\nkind = \"velocity\"\namplitude = {v0}\nhalf_waves = {n}\ndirection = \"{direction}\"\n\
         [[monitor]]\nspan = 1\nposition = {}\nlabel = \"antinode\"\n",
        antinode / 300.0
    )
}

fn prepare(text: &str) -> Result<Transient, Error> {
    Transient::prepare(Section::from_toml(text, "schemes").unwrap())
}

fn outcome(text: &str) -> Outcome {
    run(&prepare(text).unwrap(), &AtomicBool::new(false)).unwrap()
}

/// N and m: the largest tension and the antinode's up and down extremes
/// along `direction`.
fn figures(o: &Outcome, direction: &str) -> [f64; 3] {
    let m = (o.monitors.iter()).find(|m| m.label == "antinode").unwrap();
    let (up, down) = match direction {
        "in-plane" => (m.vertical_max, m.vertical_min),
        _ => (m.horizontal_max, m.horizontal_min),
    };
    [o.spans[0].max_tension, up, down]
}

fn reference_runs() -> Vec<Value> {
    let text = include_str!("reference/opensees_span.json");
    let json: Value = serde_json::from_str(text).unwrap();
    json["runs"].as_array().unwrap().clone()
}

/// Goal: HHT with α = 0 (γ = ½, β = ¼, no weighting) is the trapezoidal
/// rule: the same largest tension and antinode extremes as
/// `scheme = "newmark"` over 20 s of the two-half-wave 3 m/s start, to
/// round-off (relative 1e-9).
#[test]
fn hht_with_alpha_zero_is_the_average_acceleration_rule() {
    let start = (2, 3.0, "in-plane");
    let timing = (0.01, 20.0);
    let newmark = outcome(&case(100, "scheme = \"newmark\"", timing, start, 75.0));
    let hht = outcome(&case(
        100,
        "scheme = \"hht\"\nalpha = 0.0",
        timing,
        start,
        75.0,
    ));
    let (a, b) = (figures(&newmark, "in-plane"), figures(&hht, "in-plane"));
    eprintln!("newmark {a:?}\nhht α=0 {b:?}");
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-9 * x.abs(), "{x} against {y}");
    }
    assert_eq!(newmark.spans[0].slack, hht.spans[0].slack);
}

/// HHT-α with α = 0.05 at dt 2.5 ms against OpenSees's runs of `starts`
/// (half waves, V₀ m/s, direction) at 100 elements and dt 0.01 s, 60 s:
/// the largest tension within 3 % and the antinode extremes within 5 %
/// (issue 22 validation 2), no slack.
fn hht_against_opensees(starts: &[(u64, f64, &str)]) {
    let runs = reference_runs();
    for &start in starts {
        let r = (runs.iter())
            .find(|r| {
                let s = &r["start"];
                r["elements"] == 100
                    && s["half_waves"] == start.0
                    && s["amplitude"].as_f64() == Some(start.1)
                    && s["direction"] == start.2
            })
            .unwrap();
        let text = case(
            100,
            "scheme = \"hht\"\nalpha = 0.05",
            (0.0025, r["duration"].as_f64().unwrap()),
            start,
            r["antinode"]["x"].as_f64().unwrap(),
        );
        let o = outcome(&text);
        let [tension, up, down] = figures(&o, start.2);
        let axis = if start.2 == "in-plane" { "z" } else { "y" };
        let reference = [
            r["max_tension"]["value"].as_f64().unwrap(),
            r["antinode"][format!("up_{axis}")].as_f64().unwrap(),
            r["antinode"][format!("down_{axis}")].as_f64().unwrap(),
        ];
        eprintln!("{start:?}: HHT {tension:.1} N, {up:.4} / {down:.4} m; OpenSees {reference:?}");
        assert_eq!(o.spans[0].slack, 0);
        assert!((tension / reference[0] - 1.0).abs() < 0.03, "{start:?}");
        assert!((up / reference[1] - 1.0).abs() < 0.05, "{start:?}");
        assert!((down / reference[2] - 1.0).abs() < 0.05, "{start:?}");
    }
}

/// Goal: HHT-α against OpenSees on the start where the exact geometry
/// matters most (two half waves at 3 m/s: the tension swings to 42 kN where
/// the linear model stays at 25 kN). The step is 2.5 ms: HHT's numerical
/// damping (ξ ≈ α ω dt/2) acts on the span's axial waves, which ride on the
/// largest tension; at dt 0.01 s it took 42.1 kN down to 39.3 kN (−6.7 %),
/// at 2.5 ms 42.08 kN (measured, docs/nonlinear.md).
#[test]
fn hht_matches_opensees_on_the_two_half_wave_start() {
    hht_against_opensees(&[(2, 3.0, "in-plane")]);
}

/// Goal: the same on the other taut starts of issue 22's table (about 20 s
/// each on a shared 2-core machine: `cargo test --release --test
/// nonlinear_schemes -- --ignored`).
#[test]
#[ignore]
fn hht_matches_opensees_on_the_other_taut_starts() {
    hht_against_opensees(&[(1, 2.0, "in-plane"), (1, 3.0, "out-of-plane")]);
}

/// Goal: RK4 at 0.9 of its stable step against Newmark at dt = 2 ms and
/// 1 ms (100 elements, 20 s of the two-half-wave 3 m/s start): the antinode
/// extremes within 0.5 % of the 1 ms run, and no farther from it than the
/// 2 ms run is (Newmark's error at 1 ms is a third of that gap; RK4's,
/// fourth order at a step twice smaller, is below it); the largest tension
/// within 2 %. That maximum carries the span's axial waves (a 0.09 s round
/// trip), which the two rules resolve differently: Newmark's own went
/// 42.29, 42.22, 43.11 kN at 2, 1, 0.5 ms (measured once, docs/nonlinear.md),
/// RK4's is 42.74 kN.
#[test]
fn rk4_agrees_with_newmark_converged_in_dt() {
    let start = (2, 3.0, "in-plane");
    let limit = {
        let text = case(100, "scheme = \"rk4\"", (1.0, 20.0), start, 75.0);
        match prepare(&text).map(|t| run(&t, &AtomicBool::new(false))) {
            Ok(Err(Error::Case(CaseError::Invalid { key, reason, .. }))) => {
                assert_eq!(key, "solver.dt");
                stable_step_of(&reason)
            }
            other => panic!("{other:?}"),
        }
    };
    // A whole number of steps in 20 s.
    let dt = 20.0 / (20.0 / (0.9 * limit)).ceil();
    let rk4 = outcome(&case(100, "scheme = \"rk4\"", (dt, 20.0), start, 75.0));
    let fine = outcome(&case(
        100,
        "scheme = \"newmark\"",
        (0.001, 20.0),
        start,
        75.0,
    ));
    let coarse = outcome(&case(
        100,
        "scheme = \"newmark\"",
        (0.002, 20.0),
        start,
        75.0,
    ));
    let [a, b, c] = [&rk4, &fine, &coarse].map(|o| figures(o, "in-plane"));
    eprintln!("RK4 (dt {dt:.3e}) {a:?}\nNewmark 1 ms {b:?}\nNewmark 2 ms {c:?}");
    // The largest tension: a 20 s maximum with the axial waves on it.
    assert!(
        (a[0] / b[0] - 1.0).abs() < 0.02,
        "{} against {}",
        a[0],
        b[0]
    );
    for k in 1..3 {
        assert!(
            (a[k] / b[k] - 1.0).abs() < 0.005,
            "{k}: {} vs {}",
            a[k],
            b[k]
        );
        assert!((a[k] - b[k]).abs() <= (c[k] - b[k]).abs(), "{k}");
    }
    assert_eq!(rk4.most_iterations, 0);
}

/// s, the stable step an RK4 refusal's message gives ("… stable step X s …").
fn stable_step_of(reason: &str) -> f64 {
    let after = reason.split("stable step ").nth(1).unwrap();
    after.split(' ').next().unwrap().parse().unwrap()
}

/// Goal: the stable step is the axial waves': at most R L₀/(2c) (the
/// straight chain's highest frequency 2c/L₀, c = √(EA/m); the sagged
/// chain's Gershgorin bound is higher by the bars' slopes, so the step
/// lower, by at most 20 % on this sag), refused just above it naming
/// `solver.dt`, accepted just below it.
#[test]
fn rk4_refuses_a_step_above_the_axial_wave_limit() {
    let start = (1, 0.5, "in-plane");
    let text = case(100, "scheme = \"rk4\"", (1.0, 1.0), start, 150.0);
    let transient = prepare(&text).unwrap();
    let limit = match run(&transient, &AtomicBool::new(false)) {
        Err(Error::Case(CaseError::Invalid { key, reason, .. })) => {
            assert_eq!(key, "solver.dt");
            assert!(reason.contains("m/s"), "{reason}");
            stable_step_of(&reason)
        }
        other => panic!("{other:?}"),
    };
    let section = &transient.section;
    let span = &transient.state.spans[0];
    let element = span.catenary.unstretched_length / 100.0;
    let mass = span.mass_per_length;
    let wave = (section.conductor.ea / mass).sqrt();
    let straight = STABILITY_RADIUS * element / (2.0 * wave);
    eprintln!("limit {limit:.6e} s, straight chain {straight:.6e} s (c = {wave:.1} m/s)");
    assert!(limit <= straight * (1.0 + 1e-4) && limit > 0.8 * straight);
    let just = |factor: f64| {
        let dt = factor * limit;
        let text = case(100, "scheme = \"rk4\"", (dt, 300.0 * dt), start, 150.0);
        run(&prepare(&text).unwrap(), &AtomicBool::new(false))
    };
    assert!(matches!(
        just(1.001),
        Err(Error::Case(CaseError::Invalid { key, .. })) if key == "solver.dt"
    ));
    assert!(just(0.999).is_ok());
}

/// Goal: undamped, RK4's energy (kinetic + strain − the load's work) of
/// the two-half-wave 3 m/s start over 20 s (about 8 periods of the lowest
/// mode, 40 elements) never grows (RK4 is dissipative inside its region)
/// and falls by at most 1e-3 of the oscillation's energy at 0.9 of the
/// stable step, 1e-6 at 0.3 (measured 1.1e-4 and 5.6e-7): what it loses is
/// the energy the stretching feeds into the axial modes, which RK4 damps
/// near its stable step ((ω dt)⁶/144 a step), while the transverse
/// motion's (ω dt ≈ 0.04) loses nothing measurable.
#[test]
fn rk4_energy_drift_is_small() {
    let text = case(
        40,
        "scheme = \"newmark\"",
        (0.01, 1.0),
        (1, 1.0, "in-plane"),
        150.0,
    );
    let transient = prepare(&text).unwrap();
    let span = &transient.state.spans[0];
    let chain = Chain::new(span, 40, transient.section.conductor.ea);
    let rest = nonlinear::equilibrium(&chain).unwrap();
    let l = chain.chord_coordinate(chain.elements());
    let mut v = vec![0.0; chain.dofs()];
    for k in 1..chain.elements() {
        let s = 3.0 * (2.0 * PI * chain.chord_coordinate(k) / l).sin();
        for i in 0..3 {
            v[3 * (k - 1) + i] = s * chain.up[i];
        }
    }
    let started = |dt: f64, (u, v): (Vec<f64>, Vec<f64>)| {
        Rk4::new(chain.clone(), dt, (u, v), &rest, (0.0, 0.0), "test")
    };
    let at_rest = started(1e-9, (rest.clone(), vec![0.0; rest.len()])).unwrap();
    let limit = match started(1.0, (rest.clone(), v.clone())) {
        Err(CaseError::Invalid { reason, .. }) => stable_step_of(&reason),
        other => panic!("{:?}", other.err()),
    };
    for factor in [0.9, 0.3] {
        let steps = (20.0 / (factor * limit)).ceil() as usize;
        let dt = 20.0 / steps as f64;
        let mut rk4 = started(dt, (rest.clone(), v.clone())).unwrap();
        let e0 = rk4.energy();
        let oscillation = e0 - at_rest.energy();
        let (mut gain, mut loss) = (0.0_f64, 0.0_f64);
        for _ in 0..steps {
            rk4.step();
            let change = rk4.energy() - e0;
            (gain, loss) = (gain.max(change), loss.max(-change));
        }
        eprintln!(
            "{steps} steps of {dt:.4e} s: largest gain {gain:.3e} J, loss {loss:.3e} J of \
             {oscillation:.4e} J ({:.2e})",
            loss / oscillation
        );
        assert!(gain < 1e-9 * oscillation, "{gain}");
        // (ω dt)⁶: a third of the step loses 3⁶ = 729 times less.
        let bound = if factor > 0.5 { 1e-3 } else { 1e-6 };
        assert!(loss < bound * oscillation, "{loss}");
    }
}

/// Goal: `Rule::of` takes Newmark's γ, β as average acceleration within
/// 1e-12 of ½ and ¼ (a value computed elsewhere and printed), not only the
/// exact decimals, and refuses a real departure.
#[test]
fn average_acceleration_is_recognised_within_round_off() {
    use gallop::model::solver::Scheme;
    use gallop::nonlinear::newmark::Rule;
    let of = |gamma: f64, beta: f64| Rule::of(Scheme::Newmark { gamma, beta });
    assert_eq!(of(0.5, 0.25), Some(Rule::Trapezoidal));
    assert_eq!(of(0.5 + 1e-15, 0.25 - 1e-15), Some(Rule::Trapezoidal));
    assert_eq!(of(0.5 + 1e-9, 0.25), None);
    assert_eq!(of(0.6, 0.3025), None);
    assert_eq!(
        Rule::of(Scheme::Hht { alpha: 0.1 }),
        Some(Rule::Hht { alpha: 0.1 })
    );
    assert_eq!(Rule::of(Scheme::Rk4), None);
}

/// Goal: the linear path's load iteration keys (`solver.aero_load`,
/// `solver.load_tolerance`) do nothing in the nonlinear geometry, whose
/// Newton loop takes the wind in every iteration: they are refused, naming
/// the key, under every implicit scheme, rather than silently ignored.
#[test]
fn load_iteration_keys_are_refused_in_the_nonlinear_geometry() {
    for scheme in [
        "scheme = \"newmark\"",
        "scheme = \"hht\"",
        "scheme = \"energy\"",
    ] {
        for (line, key) in [
            ("aero_load = \"explicit\"", "solver.aero_load"),
            ("aero_load = \"implicit\"", "solver.aero_load"),
            ("load_tolerance = 1e-8", "solver.load_tolerance"),
        ] {
            let text = case(
                100,
                &format!("{scheme}\n{line}"),
                (0.01, 1.0),
                (1, 0.5, "in-plane"),
                150.0,
            );
            match Section::from_toml(&text, "schemes") {
                Err(CaseError::Invalid {
                    key: named, reason, ..
                }) => {
                    assert_eq!(named, key, "{scheme}, {line}: {reason}");
                    assert!(reason.contains("geometry = \"linear\""), "{reason}");
                }
                other => panic!("{scheme}, {line}: {other:?}"),
            }
        }
    }
}
