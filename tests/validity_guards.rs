//! The validity guards that the Drake runs (tests/validity_drake.rs) do not
//! exercise: an orbit on too coarse a mesh or sampled too sparsely (each
//! against the same run resolved), a stability scan whose static states
//! lift a string (against one that does not), the failure of a model about
//! a compressed string explained, and how `gallop run` and `gallop sweep`
//! report an invalid result.

use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};
use gallop::transient::{Discard, Transient};
use gallop::validity::{
    scan_validity, string_axial_forces, Guard, MIN_ELEMENTS_PER_LOOP, MIN_SAMPLES_PER_PERIOD,
    MIN_STEPS_PER_PERIOD,
};
use std::path::{Path, PathBuf};

mod cli_common;
use cli_common::gallop;

fn case_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/cases")
        .join(name)
}

/// `name` edited by `edit`, read with its own path (its tables resolve).
fn section(name: &str, edit: impl Fn(String) -> String) -> Section {
    let path = case_path(name);
    let text = edit(std::fs::read_to_string(&path).unwrap());
    Section::from_toml(&text, path.to_str().unwrap()).unwrap()
}

fn validity(section: Section) -> gallop::validity::Validity {
    let mut transient = Transient::prepare(section).unwrap();
    transient.bounded_monitors();
    let outcome = transient.run(&mut Discard, |_| {}).unwrap();
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    outcome.validity
}

/// The Drake case at 10 m/s over 200 s: it gallops in one loop per span.
fn drake(edit: impl Fn(String) -> String) -> Section {
    section("drake-four-span.toml", |t| {
        edit(
            t.replace("speed = 15.0", "speed = 10.0")
                .replace("duration = 300.0", "duration = 200.0"),
        )
    })
}

#[test]
fn an_orbit_on_eight_elements_per_loop_trips_the_mesh_guard() {
    let coarse = validity(drake(|t| {
        t.replace("elements_per_span = 60", "elements_per_span = 8")
    }));
    assert!(coarse.tripped.contains(&Guard::Mesh), "{coarse:?}");
    let s = coarse
        .spans
        .iter()
        .find(|s| s.elements_per_loop.is_some())
        .unwrap();
    assert!(s.elements_per_loop.unwrap() <= 8.0);
    let fine = validity(drake(|t| t));
    assert!(!fine.tripped.contains(&Guard::Mesh), "{fine:?}");
    for s in &fine.spans {
        assert!(
            s.elements_per_loop.unwrap() >= MIN_ELEMENTS_PER_LOOP,
            "{s:?}"
        );
    }
}

#[test]
fn an_orbit_sampled_every_half_second_trips_the_step_guard() {
    // 0.02 s steps (some 170 per period of a 0.3 Hz orbit), a sample every
    // 25: 0.5 s, some 7 per period; every 5 (0.1 s) gives some 30.
    let sparse = validity(drake(|t| {
        t.replace("output_every = 5", "output_every = 25")
    }));
    assert!(sparse.tripped.contains(&Guard::Step), "{sparse:?}");
    let s = sparse
        .spans
        .iter()
        .find(|s| s.samples_per_period.is_some())
        .unwrap();
    let (steps, samples) = (s.steps_per_period.unwrap(), s.samples_per_period.unwrap());
    assert!(samples < MIN_SAMPLES_PER_PERIOD && steps >= MIN_STEPS_PER_PERIOD);
    assert!((steps / samples - 25.0).abs() < 1e-9);
    let resolved = validity(drake(|t| t));
    assert!(!resolved.tripped.contains(&Guard::Step), "{resolved:?}");
}

#[test]
fn a_scan_about_a_lifted_string_flags_its_onsets_and_a_hanging_one_does_not() {
    let options = StabilityOptions {
        modes: 4,
        basis: 8,
        ..StabilityOptions::default()
    };
    let speeds = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0];
    let valley = Stability::prepare(section("valley-uplift.toml", |t| t), 0.0, options).unwrap();
    let scan = valley.scan(&speeds).unwrap();
    let v = scan_validity(&valley.section, &scan).unwrap();
    assert!(!v.valid);
    // In still air the string is pushed up: the spans' vertical pull at the
    // clamp exceeds their weight there.
    let still = &v.speeds[0];
    assert_eq!(still.uplift, vec![2]);
    assert!(still.min_string_axial.unwrap() < 0.0);
    // Every onset whose own static state (solved here afresh) lifts the
    // string is reported, with a warning, and no other.
    for b in &scan.branches {
        let Some(u) = b.onset_speed else { continue };
        let mut at_onset = valley.section.clone();
        at_onset.wind.as_mut().unwrap().speed = u;
        let state = gallop::statics::solve(&at_onset).unwrap();
        let lifted = string_axial_forces(&at_onset, &state)
            .iter()
            .any(|s| s.static_axial <= 0.0);
        let flagged = v.invalid_onsets.iter().any(|o| o.mode == b.mode.index);
        assert_eq!(lifted, flagged, "mode {} at {u} m/s", b.mode.index);
        let warned = (v.warnings.iter()).any(|w| w.starts_with(&format!("mode {}:", b.mode.index)));
        assert_eq!(warned, flagged);
    }
    assert!(!v.invalid_onsets.is_empty(), "{v:?}");
    // The Drake section hangs at every speed.
    let drake = section("drake-four-span.toml", |t| t);
    let hanging = Stability::prepare(drake, 0.0, options).unwrap();
    let scan = hanging.scan(&[0.0, 5.0, 10.0, 15.0, 20.0]).unwrap();
    let v = scan_validity(&hanging.section, &scan).unwrap();
    assert!(v.valid, "{:?}", v.warnings);
    assert!(v.speeds.iter().all(|s| s.min_string_axial.unwrap() > 0.0));
}

#[test]
fn a_model_about_a_deeply_lifted_string_fails_saying_why() {
    let deep = section("valley-uplift.toml", |t| t.replace("z = 55.0", "z = 20.0"));
    let options = StabilityOptions {
        modes: 4,
        basis: 8,
        ..StabilityOptions::default()
    };
    let e = Stability::prepare(deep, 0.0, options)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("string of support 2") && e.contains("compression") && e.contains("issue 22"),
        "{e}"
    );
}

#[test]
fn the_cli_warns_prints_and_marks_invalid_results() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("validity_guards");
    std::fs::create_dir_all(&dir).unwrap();
    let case = case_path("drake-four-span.toml");
    let case = case.to_str().unwrap();
    let (code, stdout, stderr) = gallop(&["run", case, "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("gallop: warning: span 1: slack from t = "),
        "{stderr}"
    );
    assert!(
        stdout.contains("validity: OUTSIDE the linear model's range: slack, uplift"),
        "{stdout}"
    );
    let (_, json, _) = gallop(&["run", case, "--quiet", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["validity"]["valid"], false);
    assert!(v["validity"]["tripped"]
        .as_array()
        .unwrap()
        .contains(&"slack".into()));
    let out = dir.join("sweep.csv");
    let (code, _, stderr) = gallop(&[
        "sweep",
        case,
        "--quiet",
        "--wind",
        "5:15:10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("1 of 2 cases left the linear model's range"),
        "{stderr}"
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows[0][column("status")], "ok");
    assert_eq!(rows[0][column("validity")], "");
    assert!(rows[1][column("status")].starts_with("invalid:slack+uplift"));
    assert!(rows[1][column("validity")].starts_with("slack span "));
    let tension: f64 = rows[1][column("min_tension_n")].parse().unwrap();
    assert!(tension < 0.0);
}

/// Goal: `gallop stability`'s table ends with one validity line that says
/// whether any scanned static state lifts a string, and names the onsets
/// outside the linear model's range: the valley case lifts its string in
/// still air, the shipped three-span case hangs on every string.
#[test]
fn the_stability_table_states_its_validity() {
    let valley = case_path("valley-uplift.toml");
    let (code, stdout, stderr) =
        gallop(&["stability", valley.to_str().unwrap(), "--wind", "0:10:2"]);
    assert_eq!(code, 0, "{stderr}");
    let line = stdout.lines().last().unwrap();
    assert!(
        line.starts_with("validity: a suspension string in compression at "),
        "{line}"
    );
    assert!(
        line.contains("of 6 speeds") && line.contains("onsets outside its range: mode "),
        "{line}"
    );
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes/three-span-section.toml");
    let (code, stdout, stderr) =
        gallop(&["stability", shipped.to_str().unwrap(), "--wind", "0:10:5"]);
    assert_eq!(code, 0, "{stderr}");
    let line = stdout.lines().last().unwrap();
    assert!(
        line.starts_with("validity: no suspension string in compression"),
        "{line}"
    );
}
