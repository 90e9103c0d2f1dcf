//! `gallop run` in the nonlinear geometry: the slack a large release makes,
//! the balance of momentum the steps keep, the starts and the support
//! reactions, and the CLI's keys and errors.

mod cli_common;

use cli_common::gallop;
use gallop::model::Section;
use gallop::nonlinear::run::run;
use gallop::transient::Transient;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// The shipped 300 m Drake span (sag 6.4 m), undamped, released at rest from
/// `amplitude` m · sin(πx/l) upward, nonlinear.
fn case(amplitude: f64, dt: f64, duration: f64) -> String {
    started(
        &format!("kind = \"perturbation\"\namplitude = {amplitude}"),
        dt,
        duration,
    )
}

/// The same span, nonlinear and undamped, with the `[initial]` keys `initial`.
fn started(initial: &str, dt: f64, duration: f64) -> String {
    format!(
        "{}[damping]\nratio = 0.0\n[solver]\ngeometry = \"nonlinear\"\ndt = {dt}\nduration = {duration}\n\
         [initial]\n{initial}\n",
        include_str!("../meshes/single-span-300m.toml")
    )
}

fn outcome(text: &str) -> (Transient, gallop::nonlinear::run::Outcome) {
    let transient = Transient::prepare(Section::from_toml(text, "nonlinear").unwrap()).unwrap();
    let outcome = run(&transient, &AtomicBool::new(false)).unwrap();
    (transient, outcome)
}

/// `text` written as `CARGO_TARGET_TMPDIR/nonlinear_run/name.toml`.
fn write_case(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("nonlinear_run");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// Goal: lifted 1.3 m (a fifth of the sag) and released, the span goes slack:
/// the run counts slack element-steps, no tension is negative, and every
/// step ends in balance, M a + f_int(u) = f_ext to round-off of the tension.
#[test]
fn a_large_release_goes_slack_and_keeps_momentum_balance() {
    let (transient, outcome) = outcome(&case(1.3, 0.005, 20.0));
    let s = outcome.spans[0];
    eprintln!("{s:?}");
    assert!(s.slack > 0, "{s:?}");
    assert_eq!(s.min_tension, 0.0);
    assert!(s.max_tension > 28020.0, "{s:?}");

    // The same release stepped by hand: the balance after every step.
    let span = &transient.state.spans[0];
    let chain = gallop::nonlinear::Chain::new(span, 100, transient.section.conductor.ea);
    let rest = gallop::nonlinear::equilibrium(&chain).unwrap();
    let mut u = chain.half_sine(1.3, chain.up);
    // The linear run's perturbation: a half sine over the node numbers
    // (transient::half_sine), the run's start; the balance holds from any.
    u.iter_mut().zip(&rest).for_each(|(u, r)| *u += r);
    let v = vec![0.0; u.len()];
    let mut stepper =
        gallop::nonlinear::newmark::Newmark::new(chain, 0.005, (u, v), &rest, (0.0, 0.0));
    let mut force = vec![0.0; stepper.u.len()];
    let mut worst = 0.0_f64;
    for _ in 0..4000 {
        stepper.step().unwrap();
        stepper.chain.internal(&stepper.u, &mut force, None);
        let (mass, load) = (&stepper.chain.mass, &stepper.chain.load);
        for i in 0..force.len() {
            let r = mass[i] * stepper.a[i] + force[i] - load[i];
            worst = worst.max(r.abs());
        }
    }
    eprintln!("largest imbalance {worst:.3e} N");
    assert!(worst < 1e-6 * s.max_tension, "{worst} N");
}

/// Goal: `--json` gives the per-span summary; an unknown geometry exits 2
/// naming `solver.geometry`; what the slice does not model (torsion,
/// devices, another Newmark γ and β, RK4 above its stable step, a divergence
/// limit) exits 2 naming the key; a bad `--starts` is refused as in the
/// linear geometry (`--starts` runs: tests/nonlinear_starts.rs).
#[test]
fn cli_reports_and_refuses() {
    let path = write_case("ok", &case(0.1, 0.01, 2.0));
    let (code, out, err) = gallop(&["run", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let span = &json["spans"][0];
    assert_eq!(json["steps"], 200);
    assert!(span["max_tension"].as_f64().unwrap() > span["min_tension"].as_f64().unwrap());
    assert_eq!(span["slack"], 0);
    assert_eq!(json["monitors"][0]["label"], "span 1 mid-span");
    assert_eq!(json["supports"].as_array().unwrap().len(), 2);

    let (code, out, err) = gallop(&["run", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for needle in ["slack element-steps", "span 1 mid-span", "Rx min..max"] {
        assert!(out.contains(needle), "{needle}: {out}");
    }

    let refused = [
        (
            case(0.1, 0.01, 2.0).replace("\"nonlinear\"", "\"curved\""),
            "solver.geometry",
        ),
        (
            case(0.1, 0.01, 2.0).replace("[solver]", "[solver]\nscheme = \"rk4\""),
            "solver.dt",
        ),
        (
            case(0.1, 0.01, 2.0).replace("[solver]", "[solver]\ngamma = 0.6\nbeta = 0.3025"),
            "solver.scheme",
        ),
        (
            case(0.1, 0.01, 2.0).replace("[solver]", "[solver]\ndivergence_limit = 5.0"),
            "solver.divergence_limit",
        ),
        (
            case(0.1, 0.01, 2.0) + "[[point_mass]]\nspan = 1\nposition = 0.5\nmass = 10.0\n",
            "solver.geometry",
        ),
    ];
    for (k, (text, key)) in refused.iter().enumerate() {
        let path = write_case(&format!("refused{k}"), text);
        let (code, _, err) = gallop(&["run", path.to_str().unwrap()]);
        assert_eq!(code, 2, "{key}: {err}");
        assert!(err.contains(key) && !err.contains("panicked"), "{err}");
    }

    let path = write_case("starts", &case(0.1, 0.01, 2.0));
    let (code, _, err) = gallop(&["run", path.to_str().unwrap(), "--starts", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--starts"), "{err}");
}

/// Goal: the CLI's velocity start is the chain's half sine
/// (`Chain::half_sine`, the one formula of `transient::initial`): the run of
/// `[initial] kind = "velocity"` and the same chain stepped by hand from
/// V₀ sin(πx/l) along its in-plane normal reach the same largest tension
/// and mid-span extremes (to round-off); two half waves change them.
#[test]
fn the_velocity_start_is_the_chains_half_sine() {
    let (transient, o) = outcome(&started("kind = \"velocity\"\namplitude = 1.0", 0.01, 5.0));
    let span = &transient.state.spans[0];
    let chain = gallop::nonlinear::Chain::new(span, 100, transient.section.conductor.ea);
    let rest = gallop::nonlinear::equilibrium(&chain).unwrap();
    let v = chain.half_sine(1.0, chain.up);
    let mut stepper =
        gallop::nonlinear::newmark::Newmark::new(chain, 0.01, (rest.clone(), v), &rest, (0.0, 0.0));
    let (mut largest, mut up) = (0.0_f64, 0.0_f64);
    for _ in 0..=500 {
        for e in 0..100 {
            largest = largest.max(stepper.chain.tension(&stepper.u, e).0);
        }
        up = up.max(stepper.u[3 * 49 + 2] - rest[3 * 49 + 2]);
        stepper.step().unwrap();
    }
    let (s, m) = (o.spans[0], &o.monitors[0]);
    eprintln!("{s:?} {m:?}; by hand {largest} N, {up} m");
    assert!((s.max_tension / largest - 1.0).abs() < 1e-9);
    assert!((m.vertical_max / up - 1.0).abs() < 1e-9);
    assert!(m.vertical_max > 0.1 && m.horizontal_max.abs() < 1e-9);

    let (_, two) = outcome(&started(
        "kind = \"velocity\"\namplitude = 1.0\nhalf_waves = 2",
        0.01,
        5.0,
    ));
    // Mid-span is a node of the second half-wave shape: it barely moves.
    assert!(
        two.monitors[0].vertical_max < 0.1 * m.vertical_max,
        "{two:?}"
    );
}

/// Goal: a mode start in the nonlinear geometry is the linear run's (the
/// mode scaled to `amplitude` at its largest DOF, mapped onto the chain):
/// mode 1 of the level span is its first swing, largest at mid-span, so
/// the mid-span starts at `amplitude` across and, at 1 cm, swings back to
/// −amplitude within 1 % (undamped, nearly linear), with no vertical motion
/// beyond the swing's second-order rise.
#[test]
fn a_mode_start_swings_the_span() {
    let (_, o) = outcome(&started(
        "kind = \"mode\"\nmode = 1\namplitude = 0.01",
        0.01,
        10.0,
    ));
    let m = &o.monitors[0];
    eprintln!("{m:?}");
    assert!((m.horizontal_max.abs().max(m.horizontal_min.abs()) / 0.01 - 1.0).abs() < 1e-2);
    assert!((m.horizontal_max / -m.horizontal_min - 1.0).abs() < 1e-2);
    assert!(m.vertical_max - m.vertical_min < 1e-3);
}

/// Goal: the dead-ends' reactions come from the end bars' tensions. At
/// rest they balance the span exactly (Newton's third law on the chain: the
/// vertical reactions carry the whole weight w l₀ of the unstretched
/// length l₀ (w the catenary's load per unstretched length), the horizontal ones are equal and opposite), and the
/// horizontal one is the elastic catenary's H within the discretisation
/// (1.03 N at 100 elements, docs/nonlinear.md); in motion the largest |R|
/// is at least the static one and the end bar's largest tension.
#[test]
fn reactions_come_from_the_end_bars() {
    let (transient, o) = outcome(&started("kind = \"velocity\"\namplitude = 0.5", 0.01, 5.0));
    let span = &transient.state.spans[0];
    let weight = span.catenary.weight_per_length * span.catenary.unstretched_length;
    let (left, right) = (&o.supports[0], &o.supports[1]);
    let (l, r) = (left.static_reaction, right.static_reaction);
    eprintln!("{l:?} {r:?}, weight {weight} N");
    assert!(((l[2] + r[2]) / -weight - 1.0).abs() < 1e-9);
    assert!((l[0] + r[0]).abs() < 1e-9 * l[0]);
    assert!(l[1].abs() < 1e-9 && r[1].abs() < 1e-9);
    assert!((l[0] - span.catenary.horizontal).abs() < 2.0, "{l:?}");
    let magnitude = |v: [f64; 3]| v.iter().map(|c| c * c).sum::<f64>().sqrt();
    assert!(left.run.max_magnitude > magnitude(l));
    assert!(left.run.max_magnitude > 0.99 * o.spans[0].max_tension);
}

/// Goal: a release the step cannot follow (2 m up: the span falls slack and
/// snaps taut; Newton fails at dt 0.01 s) exits 1 with one clear line, no
/// panic, no NaN in what it prints.
#[test]
fn a_step_newton_cannot_follow_exits_1() {
    let path = write_case("snap", &case(2.0, 0.01, 2.0));
    let (code, out, err) = gallop(&["run", path.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        !err.contains("panicked") && !out.contains("NaN"),
        "{out}{err}"
    );
    assert!(err.contains("reduce dt"), "{err}");
}

/// Goal: on a section of two dead-end spans the middle dead-end carries
/// both spans' end bars: at rest its vertical reaction is the weight of the
/// two half spans it carries, so the three vertical reactions sum to both
/// spans' weights, and the horizontal pulls of two equal spans at the same
/// H cancel on it to round-off of H.
#[test]
fn a_middle_dead_end_carries_both_spans() {
    let text = started("kind = \"velocity\"\namplitude = 0.2", 0.01, 1.0).replace(
        "[tension]",
        "[[support]]\nx = 600.0\nz = 30.0\nkind = \"dead-end\"\n[tension]",
    );
    let (transient, o) = outcome(&text);
    assert_eq!(o.supports.len(), 3);
    let weight: f64 = (transient.state.spans.iter())
        .map(|s| s.catenary.weight_per_length * s.catenary.unstretched_length)
        .sum();
    let r: Vec<[f64; 3]> = o.supports.iter().map(|s| s.static_reaction).collect();
    eprintln!("{r:?}, weight {weight} N");
    assert!(((r[0][2] + r[1][2] + r[2][2]) / -weight - 1.0).abs() < 1e-9);
    assert!((r[1][2] / (0.5 * -weight) - 1.0).abs() < 1e-6);
    assert!(r[1][0].abs() < 1e-9 * r[0][0], "{r:?}");
    assert!(o.monitors.len() == 2 && o.spans.len() == 2);
}
