//! The energy-momentum step of the nonlinear geometry (`[solver] scheme =
//! "energy"`, issue 22 validation 4): the midpoint rule with the discrete
//! gradient of the strain energy (Gonzalez, J. Nonlinear Sci. 1996; Simo &
//! Tarnow, ZAMP 1992) keeps, undamped and windless, the total energy
//! E = kinetic + strain − the load's work exactly up to round-off and the
//! Newton tolerance, at any amplitude and through slack (Gonzalez's theorem:
//! the step's internal work is the strain energy's change by construction).
//!
//! Energy errors are measured against the oscillation's energy E(0) − E_rest
//! (E_rest the energy of the chain at rest in equilibrium), which does not
//! depend on the datum of the strain energy or of the load's work; it is a
//! few percent of the total E(0) here, so "1e-6 of it" is stricter than
//! "1e-6 of the total".

mod cli_common;

use cli_common::gallop;
use gallop::mesh::Family;
use gallop::modal::Symmetry;
use gallop::model::Section;
use gallop::nonlinear::newmark::{Newmark, Rule};
use gallop::nonlinear::{self, gradient, Chain};
use gallop::statics::MAX_ELASTIC_STRAIN;
use gallop::transient::Transient;
use std::f64::consts::PI;
use std::path::PathBuf;

/// The reference span of issue 22 (300 m, H = 25 kN, EA = 1e8 N).
const REFERENCE: &str = include_str!("reference/span-300m.toml");
/// The shipped Drake span (300 m, H = 28.02 kN, sag 6.4 m).
const DRAKE: &str = include_str!("../meshes/single-span-300m.toml");
const SOLVER: &str = "[solver]\nscheme = \"newmark\"\ndt = 0.01\nduration = 10.0\n";

/// A chain of `elements` bars on the span of `case` at rest in its own
/// equilibrium, and the linear model's first in-plane symmetric frequency
/// (rad/s).
fn chain_at_rest(case: &str, elements: usize) -> (Chain, Vec<f64>, f64) {
    let section = Section::from_toml(&format!("{case}{SOLVER}"), "energy").unwrap();
    let transient = Transient::prepare(section.clone()).unwrap();
    let omega = (transient.modes.modes.iter())
        .find(|m| m.family == Family::InPlane && m.symmetry == Symmetry::Symmetric)
        .unwrap()
        .omega;
    let chain = Chain::new(&transient.state.spans[0], elements, section.conductor.ea);
    let rest = nonlinear::equilibrium(&chain).unwrap();
    (chain, rest, omega)
}

/// m/s: V₀ sin(nπx/l) along the span's in-plane normal on the free DOFs, x
/// along the chord from the left support (the start of issue 22's table).
fn velocity(chain: &Chain, v0: f64, half_waves: usize) -> Vec<f64> {
    let l = chain.chord_coordinate(chain.elements());
    let mut v = vec![0.0; chain.dofs()];
    for k in 1..chain.elements() {
        let s = v0 * (half_waves as f64 * PI * chain.chord_coordinate(k) / l).sin();
        for i in 0..3 {
            v[3 * (k - 1) + i] = s * chain.up[i];
        }
    }
    v
}

/// What a run of `steps` steps measured.
struct Measured {
    /// J, the largest |E(t) − E(0)|.
    energy_error: f64,
    /// J, E(0) − E_rest and E(0).
    oscillation: f64,
    total: f64,
    /// N, the largest |M (v₁ − v₀)/dt + f_alg(u₀, u₁) − f_ext| of any DOF
    /// and step (energy rule only; 0 for the trapezoidal one).
    imbalance: f64,
    slack: usize,
    max_tension: f64,
    most_iterations: usize,
}

/// Steps `run` `steps` times, tracking the energy, the balance of the
/// energy rule's step and the tensions.
fn measure(mut run: Newmark, rest: &[f64], steps: usize) -> Measured {
    let at_rest = Newmark::new(
        run.chain.clone(),
        run.dt,
        (rest.to_vec(), vec![0.0; rest.len()]),
        rest,
        (0.0, 0.0),
    );
    let e0 = run.energy();
    let mut m = Measured {
        energy_error: 0.0,
        oscillation: e0 - at_rest.energy(),
        total: e0,
        imbalance: 0.0,
        slack: 0,
        max_tension: 0.0,
        most_iterations: 0,
    };
    let (mut u0, mut v0) = (run.u.clone(), run.v.clone());
    let mut force = vec![0.0; run.u.len()];
    for _ in 0..steps {
        m.most_iterations = m.most_iterations.max(run.step().unwrap());
        m.energy_error = m.energy_error.max((run.energy() - e0).abs());
        let chain = &run.chain;
        if run.rule == Rule::EnergyMomentum {
            chain.discrete_gradient((&u0, &run.u), &mut force, None);
            for i in 0..force.len() {
                let inertia = chain.mass[i] * (run.v[i] - v0[i]) / run.dt;
                let r = inertia + force[i] - chain.load[i];
                m.imbalance = m.imbalance.max(r.abs());
            }
        }
        for e in 0..chain.elements() {
            let (t, strain) = chain.tension(&run.u, e);
            assert!(t >= 0.0);
            m.slack += usize::from(strain <= 0.0);
            m.max_tension = m.max_tension.max(t);
        }
        u0.copy_from_slice(&run.u);
        v0.copy_from_slice(&run.v);
    }
    eprintln!(
        "{:?}, dt {} s, {} steps: |E - E0| {:.3e} J = {:.3e} of the oscillation's {:.4e} J \
         ({:.3e} of the total {:.4e} J); imbalance {:.3e} N; {} slack element-steps; max \
         tension {:.1} N; Newton at most {} iterations",
        run.rule,
        run.dt,
        steps,
        m.energy_error,
        m.energy_error / m.oscillation,
        m.oscillation,
        m.energy_error / m.total,
        m.total,
        m.imbalance,
        m.slack,
        m.max_tension,
        m.most_iterations
    );
    m
}

/// The reference span (`elements` bars) started from rest with V₀ sin(nπx/l)
/// in-plane, stepped by `rule` for `periods` periods of the linear
/// frequency.
fn reference_run(
    elements: usize,
    (v0, half_waves): (f64, usize),
    (dt, periods): (f64, f64),
    rule: Rule,
) -> Measured {
    let (chain, rest, omega) = chain_at_rest(REFERENCE, elements);
    let v = velocity(&chain, v0, half_waves);
    let run = Newmark::new(chain, dt, (rest.clone(), v), &rest, (0.0, 0.0)).with_rule(rule);
    let steps = (periods * 2.0 * PI / omega / dt).round() as usize;
    measure(run, &rest, steps)
}

/// Goal (issue 22 validation 4): the reference span at V₀ = 3 m/s sin(πx/l)
/// in-plane (the start that drives OpenSees's truss into compression, so
/// the tension-only chain goes slack) keeps its energy within 1e-6 of the
/// oscillation's energy over 1000 periods of the linear frequency, with
/// every step in balance. The same measure over 20 periods of the
/// trapezoidal rule is far above it: the test can tell.
#[test]
fn energy_is_conserved_over_1000_periods_at_3_m_per_s() {
    let m = reference_run(40, (3.0, 1), (0.02, 1000.0), Rule::EnergyMomentum);
    assert!(m.slack > 0, "the start should go slack");
    assert!(
        m.energy_error < 1e-6 * m.oscillation,
        "{} J of {} J",
        m.energy_error,
        m.oscillation
    );
    assert!(m.imbalance < 1e-6 * m.max_tension, "{} N", m.imbalance);

    let newmark = reference_run(40, (3.0, 1), (0.02, 20.0), Rule::Trapezoidal);
    assert!(
        newmark.energy_error > 1e-4 * newmark.oscillation,
        "{} J",
        newmark.energy_error
    );
}

/// Goal: the antisymmetric start V₀ = 3 m/s sin(2πx/l), which swings the
/// tension by the span's stretch alone (issue 22's table: 25 → 42 kN in
/// OpenSees), keeps its energy within 1e-6 over 200 periods (1000 in the
/// ignored test below; measured 1.5e-11 over 1000 at these 40 elements).
#[test]
fn energy_is_conserved_at_two_half_waves() {
    let m = reference_run(40, (3.0, 2), (0.02, 200.0), Rule::EnergyMomentum);
    assert!(m.max_tension > 35e3, "{} N", m.max_tension);
    assert!(
        m.energy_error < 1e-6 * m.oscillation,
        "{} J of {} J",
        m.energy_error,
        m.oscillation
    );
}

/// The same at issue 22's resolution (200 elements, dt 0.005 s), 1000
/// periods: 21 min for both starts in release on a shared 2-core machine
/// (measured 1.2e-9 and 3.0e-11 of the oscillation's energy).
#[test]
#[ignore]
fn energy_is_conserved_at_the_reference_resolution() {
    for half_waves in [1, 2] {
        let m = reference_run(
            200,
            (3.0, half_waves),
            (0.005, 1000.0),
            Rule::EnergyMomentum,
        );
        assert!(m.energy_error < 1e-6 * m.oscillation, "{half_waves}");
    }
}

/// Goal: at small amplitude (V₀ = 0.05 m/s) the energy rule vibrates at
/// the linear model's first in-plane symmetric frequency within 0.3 %
/// (issue 22 validation 1; conserving energy alone would not show the
/// dynamics are right).
#[test]
fn small_amplitude_frequency_is_the_linear_models() {
    let (chain, rest, omega) = chain_at_rest(DRAKE, 100);
    let v = velocity(&chain, 0.05, 1);
    let mut run = Newmark::new(chain, 0.01, (rest.clone(), v), &rest, (0.0, 0.0))
        .with_rule(Rule::EnergyMomentum);
    let k = run.chain.elements() / 2 - 1;
    let up = |run: &Newmark| -> f64 {
        (0..3)
            .map(|i| (run.u[3 * k + i] - rest[3 * k + i]) * run.chain.up[i])
            .sum()
    };
    let (mut crossings, mut last) = (Vec::new(), 0.0);
    while crossings.len() < 11 {
        run.step().unwrap();
        let now = up(&run);
        if last < 0.0 && now >= 0.0 {
            crossings.push(run.time - run.dt * now / (now - last));
        }
        last = now;
    }
    let nonlinear = 2.0 * PI * 10.0 / (crossings[10] - crossings[0]);
    let difference = nonlinear / omega - 1.0;
    eprintln!("linear {omega:.6} rad/s, energy rule {nonlinear:.6} rad/s: {difference:.3e}");
    assert!(difference.abs() < 3e-3, "{difference}");
}

/// Goal: the 2 m release of the Drake span (a third of its 6.4 m sag: the
/// cable falls slack and snaps taut), which the trapezoidal rule cannot
/// step (Newton fails at dt 0.01 s; at dt 0.001 s a bar passes 2 % strain,
/// docs/nonlinear.md), is stepped by the energy rule at dt 0.01 s for 30 s:
/// slack element-steps, no negative tension, the energy within 1e-6 of the
/// release's, and every step's balance M (v₁ − v₀)/dt + f_alg = f_ext to
/// round-off.
#[test]
fn the_2_m_release_survives_slack_and_snap() {
    let (chain, rest, _) = chain_at_rest(DRAKE, 100);
    let mut u = chain.half_sine(2.0, chain.up);
    u.iter_mut().zip(&rest).for_each(|(u, r)| *u += r);
    let v = vec![0.0; u.len()];
    let run = Newmark::new(
        chain.clone(),
        0.01,
        (u.clone(), v.clone()),
        &rest,
        (0.0, 0.0),
    );
    let mut trapezoidal = run.clone();
    let beyond = |run: &Newmark| {
        (0..run.chain.elements()).any(|e| run.chain.tension(&run.u, e).1 > MAX_ELASTIC_STRAIN)
    };
    assert!((0..300).any(|_| trapezoidal.step().is_err() || beyond(&trapezoidal)));

    let m = measure(run.with_rule(Rule::EnergyMomentum), &rest, 3000);
    assert!(m.slack > 0);
    assert!(
        m.energy_error < 1e-6 * m.oscillation,
        "{} J of {} J",
        m.energy_error,
        m.oscillation
    );
    assert!(m.imbalance < 1e-6 * m.max_tension, "{} N", m.imbalance);
}

/// `text` written as `CARGO_TARGET_TMPDIR/nonlinear_energy/name.toml`.
fn write_case(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("nonlinear_energy");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// The Drake span released from `amplitude` m, nonlinear, with the
/// `[solver]` lines `solver`.
fn drake_case(solver: &str, amplitude: f64) -> String {
    format!(
        "{DRAKE}[damping]\nratio = 0.0\n[solver]\n{solver}\ndt = 0.01\nduration = 5.0\n\
         [initial]\nkind = \"perturbation\"\namplitude = {amplitude}\n"
    )
}

/// Goal: `gallop run` with `scheme = "energy"` steps the 2 m release
/// (exit 0, slack reported, the scheme named in the table); the key's bad
/// uses exit 2 naming the key: an unknown scheme, "energy" in the linear
/// geometry, Newmark's γ with it, and a scheme the nonlinear geometry does
/// not step.
#[test]
fn cli_runs_the_energy_scheme_and_refuses_its_misuse() {
    let nonlinear = "geometry = \"nonlinear\"\nscheme = \"energy\"";
    let path = write_case("snap", &drake_case(nonlinear, 2.0));
    let (code, out, err) = gallop(&["run", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(json["spans"][0]["slack"].as_u64().unwrap() > 0, "{out}");
    let (code, out, err) = gallop(&["run", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("energy-momentum"), "{out}");

    for (name, solver, key) in [
        (
            "unknown",
            "geometry = \"nonlinear\"\nscheme = \"energie\"",
            "solver.scheme",
        ),
        ("linear", "scheme = \"energy\"", "solver.scheme"),
        (
            "gamma",
            "geometry = \"nonlinear\"\nscheme = \"energy\"\ngamma = 0.6",
            "solver.gamma",
        ),
        (
            "newmark",
            "geometry = \"nonlinear\"\nscheme = \"newmark\"\ngamma = 0.6\nbeta = 0.3025",
            "solver.scheme",
        ),
    ] {
        let path = write_case(name, &drake_case(solver, 0.1));
        let (code, _, err) = gallop(&["run", path.to_str().unwrap()]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(key), "{name}: {err}");
    }
}

/// N, the axial stiffness of the bar of the checks of [`gradient::stress`].
const BAR_EA: f64 = 1e8;

/// ψ(λ), N: the bar's energy per unstretched length ½ EA max(λ − 1, 0)²,
/// written out.
fn psi(stretch: f64) -> f64 {
    0.5 * BAR_EA * (stretch - 1.0).max(0.0).powi(2)
}

/// Green strain of a stretch.
fn green(stretch: f64) -> f64 {
    0.5 * (stretch * stretch - 1.0)
}

/// Goal: (the bar's discrete gradient, Gonzalez 1996) for stretches far
/// enough apart that the plain quotient is
/// accurate, S is (ψ₁ − ψ₀)/(E₁ − E₀), taut, slack and across.
#[test]
fn stress_is_the_energy_quotient() {
    for (a, b) in [
        (1.002, 1.0005),
        (1.0004, 0.999),
        (0.998, 1.003),
        (0.99, 0.995),
    ] {
        let quotient = (psi(b) - psi(a)) / (green(b) - green(a));
        let (s, _) = gradient::stress(a, b, BAR_EA);
        assert!(
            (s - quotient).abs() <= 1e-9 * BAR_EA,
            "{a} {b}: {s} {quotient}"
        );
    }
}

/// Goal: at equal stretches S is the continuous stress ψ′(E) = EA ε/λ
/// (the tension over the stretch), with no 0/0.
#[test]
fn equal_stretches_give_the_continuous_stress() {
    let stretch = 1.0013;
    let (s, _) = gradient::stress(stretch, stretch, BAR_EA);
    let expected = BAR_EA * (stretch - 1.0) / stretch;
    assert!((s / expected - 1.0).abs() < 1e-14, "{s} {expected}");
    assert_eq!(gradient::stress(0.999, 0.999, BAR_EA), (0.0, 0.0));
}

/// Goal: ∂S/∂λ₁ matches a central difference in each regime.
#[test]
fn slope_matches_a_finite_difference() {
    let h = 1e-7;
    for (a, b) in [(1.002, 1.0005), (1.0004, 0.999), (0.998, 1.003)] {
        let (_, slope) = gradient::stress(a, b, BAR_EA);
        let fd = (gradient::stress(a, b + h, BAR_EA).0 - gradient::stress(a, b - h, BAR_EA).0)
            / (2.0 * h);
        assert!(
            (slope - fd).abs() <= 1e-5 * slope.abs(),
            "{a} {b}: {slope} {fd}"
        );
        assert!(slope > 0.0);
    }
}
