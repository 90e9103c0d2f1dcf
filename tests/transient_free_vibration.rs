//! Free vibration: a transient without `[wind]` and `[aero]`, structural
//! damping only, and the time step chosen when `[solver] dt` is left out.
//!
//! Reference: the out-of-plane (swinging) modes of a suspended cable do not
//! stretch it, and their frequencies are those of the taut string,
//! ω_n = (nπ/l) √(H/m) (Irvine, *Cable Structures*, MIT Press 1981, §3.2;
//! Irvine & Caughey 1974); a linear mode of damping ratio ζ decays as
//! e^{−ζωt}; Newton's second law for the conductor.

use gallop::error::Error;
use gallop::integrate::stability;
use gallop::mesh::Family;
use gallop::modal::Symmetry;
use gallop::model::Section;
use gallop::output::model_data::NodalMap;
use gallop::transient::time_step::STEPS_PER_PERIOD;
use gallop::transient::{Discard, Sink, Transient};

type Vec3 = [f64; 3];

/// The shipped 300 m Drake span (H = 28.02 kN, sag 6.4 m), 1 % damping,
/// still air (no `[wind]`, no `[aero]`), started along its first mode; the
/// scheme and the step are appended by each test.
const CASE: &str = concat!(
    include_str!("../meshes/single-span-300m.toml"),
    r#"
[damping]
ratio = 0.01
[initial]
kind = "mode"
mode = 1
amplitude = 0.1
"#
);

fn prepared(solver: &str) -> Transient {
    prepared_from(CASE, solver)
}

fn prepared_from(case: &str, solver: &str) -> Transient {
    let text = format!("{case}[solver]\n{solver}\n");
    Transient::prepare(Section::from_toml(&text, "free vibration").unwrap()).unwrap()
}

/// Times (s) of the upward zero crossings of `x`, linearly interpolated.
fn up_crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    (1..x.len())
        .filter(|&k| x[k - 1] < 0.0 && x[k] >= 0.0)
        .map(|k| t[k - 1] + (t[k] - t[k - 1]) * x[k - 1] / (x[k - 1] - x[k]))
        .collect()
}

/// (time, value) of every local maximum of `x`, from the parabola through
/// the sample and its neighbours.
fn peaks(t: &[f64], x: &[f64]) -> Vec<(f64, f64)> {
    (1..x.len() - 1)
        .filter(|&k| x[k] > x[k - 1] && x[k] >= x[k + 1] && x[k] > 0.0)
        .map(|k| {
            let (a, b, c) = (x[k - 1], x[k], x[k + 1]);
            let p = 0.5 * (a - c) / (a - 2.0 * b + c);
            (t[k] + p * (t[k + 1] - t[k]), b - 0.25 * (a - c) * p)
        })
        .collect()
}

/// Least-squares slope of y against x.
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    sxy / sxx
}

/// Goal: released from its first (out-of-plane) mode in still air, the
/// span's mid-span swings at the computed mode's frequency as the
/// average-acceleration rule steps it (period lengthened by about
/// (ω dt)²/12 = 8e-5 at the chosen step) and damped (√(1 − ζ²), −5e-5)
/// within 2e-5; the computed mode is the taut string's (1/2l) √(H/m) within
/// 1e-3 (the flat-sag theory leaves out the profile's sag); the swing
/// decays at ζ ω₁ within 1e-3; there is no vertical motion. Measured:
/// 0.218665 Hz, mode 0.218694 Hz, string 0.218653 Hz (1.9e-4 apart); decay
/// 1.37376e-2 1/s against ζ ω₁ = 1.37410e-2 1/s (2.5e-4).
#[test]
fn a_released_span_swings_at_the_taut_string_frequency_and_decays_at_its_damping() {
    let mut t = prepared("scheme = \"newmark\"\nduration = 90.0");
    assert!(t.loads.is_empty(), "no [wind] and [aero]: free vibration");
    let mode = t.modes.modes[0];
    assert_eq!(mode.family, Family::OutOfPlane);
    let outcome = t.run(&mut Discard, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    assert_eq!(outcome.load_passes, None, "no load to iterate");
    let m = &outcome.monitors[0];
    let crossings = up_crossings(&m.time, &m.horizontal);
    let cycles = crossings.len() - 1;
    let frequency = cycles as f64 / (crossings[cycles] - crossings[0]);
    let span = t.state.spans[0];
    let (h, mass, l) = (
        span.catenary.horizontal,
        span.mass_per_length,
        span.length(),
    );
    let string = (h / mass).sqrt() / (2.0 * l);
    println!(
        "measured {frequency:.6} Hz, mode {:.6} Hz, taut string {string:.6} Hz",
        mode.frequency
    );
    // The trapezoidal rule's ω dt ↦ 2 atan(ω dt / 2) (Hughes, *The Finite
    // Element Method*, 1987, §9.3), and damping's √(1 − ζ²).
    let zeta = t.section.damping_ratio;
    let stepped = (2.0 / t.dt) * (0.5 * mode.omega * t.dt).atan() * (1.0 - zeta * zeta).sqrt();
    let expected = stepped / std::f64::consts::TAU;
    assert!(((frequency - expected) / expected).abs() < 2e-5);
    assert!(((mode.frequency - string) / string).abs() < 1e-3);
    let logs: Vec<(f64, f64)> = (peaks(&m.time, &m.horizontal).into_iter())
        .map(|(t, x)| (t, x.ln()))
        .collect();
    let decay = -slope(&logs);
    let expected = t.section.damping_ratio * mode.omega;
    println!("decay {decay:.6e} 1/s, ζω {expected:.6e} 1/s");
    assert!(((decay - expected) / expected).abs() < 1e-3);
    let vertical = m.vertical.iter().fold(0.0f64, |a, z| a.max(z.abs()));
    assert!(vertical < 1e-9, "vertical motion {vertical} m");
}

/// Per sample, Σ R over the supports, and the conductor's momentum.
struct Balance {
    map: NodalMap,
    elements: Vec<([usize; 2], f64)>,
    velocity: Vec<Vec3>,
    reactions: Vec3,
    sum_r: Vec<Vec3>,
    momentum: Vec<Vec3>,
}

impl Sink for Balance {
    fn reactions(&mut self, _: f64, r: &[Vec3]) -> Result<(), Error> {
        self.reactions = [0, 1, 2].map(|c| r.iter().map(|x| x[c]).sum());
        Ok(())
    }

    fn sample(&mut self, _: f64, _: &[f64], v: &[f64], _: &[f64]) -> Result<(), Error> {
        self.map.nodal_into(v, &mut self.velocity);
        // ∫ m v ds for velocities linear between nodes: every row of the
        // element mass matrix sums to half the element's mass.
        let mut p = [0.0; 3];
        for &([a, b], mass) in &self.elements {
            for (c, pc) in p.iter_mut().enumerate() {
                *pc += 0.5 * mass * (self.velocity[a][c] + self.velocity[b][c]);
            }
        }
        self.sum_r.push(self.reactions);
        self.momentum.push(p);
        Ok(())
    }
}

/// Goal: without wind, the reactions balance the conductor's weight and
/// its momentum, Σ R = W − dP/dt − α P (α P the mass-proportional Rayleigh
/// damping, a force to ground: the case is given Rayleigh damping, whose
/// only force to ground this is), at every step to 1e-9 of the swing of Σ R,
/// taken over each step with Newmark's own kinematics as in
/// `tests/transient_reactions.rs`; started along the first in-plane
/// symmetric mode (vertical, stretching the span), so both Σ R_y and
/// Σ R_z move.
#[test]
fn reactions_balance_weight_and_momentum_in_free_vibration() {
    let rayleigh = CASE.replace(
        "ratio = 0.01",
        "ratio = 0.01\nmodel = \"rayleigh\"\nanchors_hz = [0.2, 2.0]",
    );
    let mut t = prepared_from(&rayleigh, "scheme = \"newmark\"\nduration = 20.0");
    assert!(t.model.structural_damping.modal.is_none());
    let mode = (t.modes.modes.iter())
        .position(|m| (m.family, m.symmetry) == (Family::InPlane, Symmetry::Symmetric))
        .unwrap();
    t.solver.initial_mode = mode;
    t.solver.initial_amplitude = 0.5;
    let mesh = t.model.mesh.clone();
    let mut sink = Balance {
        map: NodalMap::new(&mesh),
        elements: mesh
            .cables
            .iter()
            .map(|e| (e.nodes, e.cable.mass))
            .collect(),
        velocity: vec![[0.0; 3]; mesh.nodes.len()],
        reactions: [0.0; 3],
        sum_r: Vec::new(),
        momentum: Vec::new(),
    };
    let outcome = t.run(&mut sink, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    let span = t.state.spans[0];
    let weight = span.mass_per_length * t.section.gravity * span.catenary.unstretched_length;
    let alpha = t.model.structural_damping.rayleigh.alpha;
    let (dt, (r, p)) = (t.dt, (&sink.sum_r, &sink.momentum));
    let range = (0..3)
        .map(|c| {
            let (lo, hi) = r.iter().fold((f64::MAX, f64::MIN), |(lo, hi), x| {
                (lo.min(x[c]), hi.max(x[c]))
            });
            hi - lo
        })
        .fold(0.0, f64::max);
    assert!(range > 1.0, "the reactions swing ({range} N)");
    let mut worst: f64 = 0.0;
    for k in 1..r.len() {
        for c in 0..3 {
            let w = if c == 2 { -weight } else { 0.0 };
            let b = |i: usize| r[i][c] + alpha * p[i][c] - w;
            let rate = (p[k][c] - p[k - 1][c]) / dt;
            worst = worst.max((0.5 * (b(k) + b(k - 1)) + rate).abs());
        }
    }
    println!("worst imbalance {worst:.3e} N of a swing of {range:.3e} N");
    assert!(worst < 1e-9 * range);
}

/// Goal: without `[solver] dt`, the step is the duration divided into the
/// fewest whole steps no longer than a twentieth of the period of the
/// highest computed mode (Newmark) and, for RK4, than its stability limit
/// (`integrate::stability::rk4_limit`, recomputed here); RK4 runs at it
/// without refusing it; the same run with that step given explicitly is
/// bit for bit the same, and reports no choice.
#[test]
fn a_left_out_step_follows_the_documented_rule() {
    for scheme in ["newmark", "rk4"] {
        let duration = 7.3;
        let mut t = prepared(&format!("scheme = \"{scheme}\"\nduration = {duration}"));
        let choice = t.step_choice.expect("dt left out");
        assert_eq!(t.dt, choice.dt);
        let highest = (t.modes.modes.iter()).map(|m| m.omega).fold(0.0, f64::max);
        let accuracy = std::f64::consts::TAU / highest / STEPS_PER_PERIOD as f64;
        let longest = if scheme == "rk4" {
            let structure = t.model.structure();
            let mut mass = structure.mass_solver().unwrap();
            let limit = stability::rk4_limit(&structure, &mut mass).unwrap().dt;
            assert_eq!(choice.stability, Some(limit));
            limit.min(accuracy)
        } else {
            assert_eq!(choice.stability, None);
            accuracy
        };
        assert!((choice.accuracy - accuracy).abs() <= 1e-15 * accuracy);
        let steps = duration / t.dt;
        assert!((steps - steps.round()).abs() < 1e-9, "{steps} steps");
        assert!(t.dt <= longest, "{} s above {longest} s", t.dt);
        assert!(
            duration / (steps.round() - 1.0) > longest,
            "not the fewest steps"
        );
        let auto = t.run(&mut Discard, |_| ()).unwrap();
        assert!(auto.failure.is_none(), "{scheme} at the chosen step");
        assert_eq!(auto.steps, steps.round() as usize);

        let mut given = prepared(&format!(
            "scheme = \"{scheme}\"\nduration = {duration}\ndt = {:?}",
            choice.dt
        ));
        assert_eq!(given.step_choice, None);
        assert_eq!(given.dt, choice.dt);
        let explicit = given.run(&mut Discard, |_| ()).unwrap();
        let last = |o: &gallop::transient::Outcome| o.monitors[0].horizontal.clone();
        assert_eq!(last(&auto), last(&explicit));
    }
}

/// Goal: `gallop run` on a case without `[wind]`, `[aero]` and
/// `[solver] dt` succeeds, prints the chosen step and says it is free
/// vibration; the JSON carries both. With `[aero]` but no `[wind]` it
/// refuses the case (exit 2), naming the missing table.
#[test]
fn the_cli_runs_free_vibration_and_prints_the_chosen_step() {
    let dir = std::env::temp_dir().join(format!("gallop-free-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let case = dir.join("free.toml");
    std::fs::write(
        &case,
        format!("{CASE}[solver]\nscheme = \"rk4\"\nduration = 10.0\n"),
    )
    .unwrap();
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_gallop"))
            .args(args)
            .output()
            .unwrap()
    };
    let path = case.to_str().unwrap();
    let out = run(&["run", path, "--quiet"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("solver.dt left out: dt = "), "{stdout}");
    assert!(stdout.contains("free vibration"), "{stdout}");
    let out = run(&["run", path, "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["free_vibration"], true);
    assert_eq!(json["dt"], json["dt_choice"]["dt"]);
    assert!(json["dt"].as_f64().unwrap() > 0.0);

    std::fs::write(
        &case,
        format!("{CASE}[aero]\ncd = 1.0\ncl = 0.0\n[solver]\nduration = 10.0\n"),
    )
    .unwrap();
    let out = run(&["run", path]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("wind") && stderr.contains("free vibration"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
