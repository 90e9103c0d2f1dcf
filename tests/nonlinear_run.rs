//! `gallop run` in the nonlinear geometry: the slack a large release makes,
//! the balance of momentum the steps keep, and the CLI's keys and errors.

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
    format!(
        "{}[damping]\nratio = 0.0\n[solver]\ngeometry = \"nonlinear\"\ndt = {dt}\nduration = {duration}\n\
         [initial]\nkind = \"perturbation\"\namplitude = {amplitude}\n",
        include_str!("../meshes/single-span-300m.toml")
    )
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
    let section = Section::from_toml(&case(1.3, 0.005, 20.0), "slack").unwrap();
    let transient = Transient::prepare(section).unwrap();
    let outcome = run(&transient, &AtomicBool::new(false)).unwrap();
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
    u.iter_mut().zip(&rest).for_each(|(u, r)| *u += r);
    let v = vec![0.0; u.len()];
    let mut stepper =
        gallop::nonlinear::newmark::Newmark::new(chain, 0.005, (u, v), &rest, (0.0, 0.0));
    let mut force = vec![0.0; stepper.u.len()];
    let mut worst = 0.0_f64;
    for _ in 0..4000 {
        stepper.step().unwrap();
        stepper.chain.internal(&stepper.u, &mut force, None);
        let load = stepper.chain.node_load;
        for i in 0..force.len() {
            let r = stepper.chain.node_mass * stepper.a[i] + force[i] - load[i % 3];
            worst = worst.max(r.abs());
        }
    }
    eprintln!("largest imbalance {worst:.3e} N");
    assert!(worst < 1e-6 * s.max_tension, "{worst} N");
}

/// Goal: `--json` gives the per-span summary; an unknown geometry exits 2
/// naming `solver.geometry`; a start this slice has not (a mode) exits 2
/// naming `initial.kind`; result-file options are refused.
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

    let bad = case(0.1, 0.01, 2.0).replace("\"nonlinear\"", "\"curved\"");
    let path = write_case("bad", &bad);
    let (code, _, err) = gallop(&["run", path.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("solver.geometry") && err.contains("curved"),
        "{err}"
    );

    let mode = case(0.1, 0.01, 2.0).replace("\"perturbation\"", "\"mode\"\nmode = 1");
    let path = write_case("mode", &mode);
    let (code, _, err) = gallop(&["run", path.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("initial.kind"), "{err}");

    let path = write_case("csv", &case(0.1, 0.01, 2.0));
    let (code, _, err) = gallop(&["run", path.to_str().unwrap(), "--csv", "x"]);
    assert_eq!(code, 2, "{err}");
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
