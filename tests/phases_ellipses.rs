//! The overlap check of two wires' design ellipses against hand geometry,
//! and `gallop static` / `gallop ellipses` on the shipped three-phase line.
//!
//! Geometry used: two circles of radius r, centres d apart, are d − 2r
//! apart; an ellipse of half axes a (tilted θ from vertical) and b reaches
//! √(a² sin²θ + b² cos²θ) across (its support function), and two such
//! ellipses mirrored about a vertical line are twice their distance to that
//! line apart.

mod cli_common;
use cli_common::gallop;
use gallop::design::ellipses::{separation, Ellipse, Method, Placed};

const LINE: &str = "meshes/lines/three-phase-vertical.toml";

/// An ellipse centred on its conductor (offset = half the major axis).
fn centred(major: f64, minor: f64, tilt_deg: f64, mirrored: bool, at: [f64; 2]) -> Placed {
    Placed {
        ellipse: Ellipse {
            method: Method::Aeso,
            amplitude: major,
            major,
            minor,
            offset: 0.5 * major,
            tilt: tilt_deg.to_radians(),
            mirrored,
        },
        at,
    }
}

#[test]
fn two_circles_are_their_centre_distance_less_two_radii_apart() {
    let a = centred(2.0, 2.0, 0.0, false, [0.0, 10.0]);
    let b = centred(2.0, 2.0, 0.0, false, [3.0, 14.0]);
    let s = separation(&a, &b);
    assert!(!s.overlap);
    assert!((s.gap - (5.0 - 2.0)).abs() < 1e-9, "gap {}", s.gap);
    let near = centred(2.0, 2.0, 0.0, false, [1.2, 10.9]);
    let s = separation(&a, &near);
    assert!(s.overlap && s.gap == 0.0, "{s:?}");
}

#[test]
fn an_ellipse_inside_another_overlaps_it() {
    let big = centred(10.0, 6.0, 0.0, false, [0.0, 0.0]);
    let small = centred(2.0, 1.0, 30.0, false, [0.5, 1.0]);
    assert!(separation(&big, &small).overlap);
    assert!(separation(&small, &big).overlap);
}

#[test]
fn mirrored_tilts_close_the_gap_of_two_upright_ellipses() {
    // Half axes 5 and 1, conductors 2.5 m apart at the same height.
    let (a, b, theta) = (5.0f64, 1.0f64, 5f64.to_radians());
    let reach = (a * a * theta.sin().powi(2) + b * b * theta.cos().powi(2)).sqrt();
    let upright = separation(
        &centred(10.0, 2.0, 0.0, false, [0.0, 20.0]),
        &centred(10.0, 2.0, 0.0, false, [2.5, 20.0]),
    );
    assert!((upright.gap - (2.5 - 2.0)).abs() < 1e-9, "{upright:?}");
    // Drawn at ±5°, the pair leaning toward each other is nearest.
    let tilted = separation(
        &centred(10.0, 2.0, 5.0, true, [0.0, 20.0]),
        &centred(10.0, 2.0, 5.0, true, [2.5, 20.0]),
    );
    let want = 2.5 - 2.0 * reach;
    assert!(!tilted.overlap);
    assert!((tilted.gap - want).abs() < 1e-9, "{} vs {want}", tilted.gap);
    // 2.1 m apart: clear upright, overlapping once tilted.
    let close = |tilt, mirrored| {
        separation(
            &centred(10.0, 2.0, tilt, mirrored, [0.0, 20.0]),
            &centred(10.0, 2.0, tilt, mirrored, [2.1, 20.0]),
        )
    };
    assert!(!close(0.0, false).overlap);
    assert!(close(5.0, true).overlap);
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, stdout, stderr) = gallop(args);
    assert_eq!(code, 0, "{stderr}");
    serde_json::from_str(&stdout).unwrap()
}

#[test]
fn static_of_the_shipped_line_reports_every_wire_and_clearance() {
    let v = json(&["static", LINE, "--json"]);
    let phases = v["phases"].as_array().unwrap();
    let names: Vec<_> = phases.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["A", "B", "C", "shield"]);
    assert_eq!(phases[3]["kind"], "shield");
    for p in phases {
        assert_eq!(p["spans"].as_array().unwrap().len(), 2, "two spans");
    }
    let rows = v["clearances"].as_array().unwrap();
    // Per span: 3 phase pairs, 3 phase–shield, 3 phase–ground.
    assert_eq!(rows.len(), 2 * 9);
    for r in rows {
        let (d, need) = (
            r["distance"].as_f64().unwrap(),
            r["required"].as_f64().unwrap(),
        );
        assert_eq!(r["pass"].as_bool().unwrap(), d >= need, "{r}");
        assert!(d > 0.0 && d < 40.0, "{r}");
    }
    // C is the lowest phase: its ground clearance is the least of the three.
    let ground: Vec<_> = rows
        .iter()
        .filter(|r| r["check"] == "phase_to_ground" && r["span"] == 2)
        .map(|r| (r["from"].as_str().unwrap(), r["distance"].as_f64().unwrap()))
        .collect();
    assert_eq!(ground.len(), 3);
    assert!(ground[2].0 == "C" && ground[2].1 < ground[1].1 && ground[1].1 < ground[0].1);
}

#[test]
fn ellipses_of_the_shipped_line_check_every_pair_of_wires() {
    let v = json(&["ellipses", LINE, "--method", "cigre", "--json"]);
    let rows = v["ellipses"].as_array().unwrap();
    assert_eq!(rows.len(), 2 * 4, "2 spans × 4 wires");
    let spans = v["spans"].as_array().unwrap();
    for (r, s) in rows.iter().zip(spans) {
        // Each wire's amplitude from its own sag and diameter.
        let (sag, d) = (s["sag"].as_f64().unwrap(), s["diameter"].as_f64().unwrap());
        let want = 80.0 * d * (8.0 * sag / (50.0 * d)).ln();
        assert_eq!(r["phase"], s["phase"]);
        assert!((r["amplitude"].as_f64().unwrap() - want).abs() < 1e-9 * want);
    }
    assert_eq!(
        spans[3]["diameter"].as_f64(),
        Some(0.0111),
        "the shield's own"
    );
    let overlaps = v["overlaps"].as_array().unwrap();
    assert_eq!(overlaps.len(), 2 * 6, "2 spans × 6 pairs of 4 wires");
    for o in overlaps {
        let gap = o["gap"].as_f64().unwrap();
        assert_eq!(o["overlap"].as_bool().unwrap(), gap == 0.0, "{o}");
    }
    // CIGRE majors of ~10 m around phases 5.5 m apart vertically overlap.
    let ab = overlaps
        .iter()
        .find(|o| o["span"] == 2 && o["phases"] == serde_json::json!(["A", "B"]))
        .unwrap();
    assert_eq!(ab["overlap"], true, "{ab}");
}

#[test]
fn a_one_phase_case_keeps_its_json_without_overlaps() {
    let v = json(&[
        "ellipses",
        "meshes/three-span-section.toml",
        "--method",
        "cigre",
        "--json",
    ]);
    assert!(v.get("overlaps").is_none());
}

#[test]
fn single_conductor_commands_refuse_a_line_naming_the_key() {
    // `gallop modes` reads a line since issue 23's interphase spacers
    // (tests/phases_spacer.rs), `stability` and `run` since its line
    // analyses (tests/phases_stability.rs, tests/phases_run.rs); `sweep`
    // does not yet.
    let out = std::env::temp_dir().join(format!("gallop-line-sweep-{}.csv", std::process::id()));
    let (code, stdout, stderr) = gallop(&[
        "sweep",
        LINE,
        "--wind",
        "10:12:2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty());
    assert!(
        stderr.contains("`phase`") && !stderr.contains("panicked"),
        "{stderr}"
    );
    assert!(!out.exists(), "a refused sweep wrote {}", out.display());
}
