//! `gallop ellipses` and the ground clearance of `gallop static` from the
//! command line: the JSON's shape and units, the amplitude from the static
//! sag, bad options and keys (exit 2 naming them), plots written whole or
//! not at all.

mod cli_common;
use cli_common::{gallop, rejects, three_span_case};

const THREE_SPAN: &str = "meshes/three-span-section.toml";

fn json(args: &[&str]) -> serde_json::Value {
    let (code, stdout, stderr) = gallop(args);
    assert_eq!(code, 0, "{stderr}");
    serde_json::from_str(&stdout).unwrap()
}

#[test]
fn json_lists_every_span_and_rule_in_metres() {
    let v = json(&["ellipses", THREE_SPAN, "--json"]);
    let title = v["title"].as_str().unwrap();
    let rows = v["ellipses"].as_array().unwrap();
    assert_eq!(rows.len(), 3 * 4, "3 spans × 4 rules");
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r["span"].as_u64().unwrap() as usize, k / 4 + 1, "1-based");
        assert_eq!(r["phase"], title, "a one-phase case's phase is its title");
        assert_eq!(r["method"], ["cigre", "aeso", "rea", "toye"][k % 4]);
        for key in ["amplitude", "major", "minor", "offset", "tilt_deg"] {
            let x = r[key].as_f64().unwrap();
            assert!(x.is_finite(), "{key}");
        }
        // Metres: the rules give amplitudes of metres on these spans.
        let major = r["major"].as_f64().unwrap();
        assert!((1.0..40.0).contains(&major), "major {major} m");
    }
}

#[test]
fn the_cigre_amplitude_comes_from_the_static_sag() {
    let s = json(&["static", THREE_SPAN, "--json"]);
    let e = json(&["ellipses", THREE_SPAN, "--method", "cigre", "--json"]);
    let rows = e["ellipses"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    let d = 0.03556; // the case's [conductor] diameter
    for (span, row) in s["spans"].as_array().unwrap().iter().zip(rows) {
        let sag = span["sag"].as_f64().unwrap();
        let want = 80.0 * d * (8.0 * sag / (50.0 * d)).ln();
        let got = row["amplitude"].as_f64().unwrap();
        assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
        // The tilt of REA/Toye is half the static swing; CIGRE has none.
        assert_eq!(row["tilt_deg"].as_f64().unwrap(), 0.0);
    }
    let rea = json(&["ellipses", THREE_SPAN, "--method", "rea", "--json"]);
    for (span, row) in s["spans"]
        .as_array()
        .unwrap()
        .iter()
        .zip(rea["ellipses"].as_array().unwrap())
    {
        let swing = span["swing_angle_deg"].as_f64().unwrap();
        assert!(swing > 1.0, "the case's wind swings the spans");
        let tilt = row["tilt_deg"].as_f64().unwrap();
        assert!((tilt + 0.5 * swing).abs() < 1e-12, "{tilt} vs −{swing}/2");
    }
}

#[test]
fn a_bad_method_exits_2_naming_it() {
    let (code, stdout, stderr) = gallop(&["ellipses", THREE_SPAN, "--method", "pls"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty());
    assert!(
        stderr.contains("--method") && stderr.contains("pls"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"));
}

#[test]
fn plots_are_written_per_span_and_whole() {
    let (dir, case) = three_span_case("cli_ellipses", "plots", |t| t);
    let out = dir.join("plots");
    let (code, _, stderr) = gallop(&[
        "ellipses",
        case.to_str().unwrap(),
        "--plot",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "ellipses-span-1.png",
            "ellipses-span-2.png",
            "ellipses-span-3.png"
        ],
        "one plot per span and no partial file"
    );
    for n in &names {
        let bytes = std::fs::read(out.join(n)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{n} is a PNG");
    }
}

#[test]
fn a_plot_folder_that_is_a_file_exits_2_before_any_work() {
    let (dir, case) = three_span_case("cli_ellipses", "plot-file", |t| t);
    let file = dir.join("not-a-folder");
    std::fs::write(&file, "x").unwrap();
    let (code, stdout, stderr) = gallop(&[
        "ellipses",
        case.to_str().unwrap(),
        "--plot",
        file.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty());
    assert!(stderr.contains("--plot"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
}

/// The three-span case with `extra` appended.
fn with(extra: &str) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/meshes/three-span-section.toml"
    ))
    .unwrap();
    format!("{text}\n{extra}\n")
}

#[test]
fn static_reports_the_ground_clearance_and_its_check() {
    let (_, case) = three_span_case("cli_ellipses", "ground", |t| {
        t + "\n[ground]\nprofile = [[0.0, 0.0], [400.0, 16.0], [870.0, 0.0]]\n\n\
             [clearance]\nphase_to_ground = 6.5\n"
    });
    let (code, stdout, stderr) = gallop(&["static", case.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let spans = v["spans"].as_array().unwrap();
    let pass: Vec<bool> = spans
        .iter()
        .map(|s| {
            let c = &s["ground_clearance"];
            let d = c["distance"].as_f64().unwrap();
            assert_eq!(c["required"].as_f64(), Some(6.5));
            assert_eq!(c["pass"].as_bool(), Some(d >= 6.5));
            // The point lies on the span.
            let x = c["x"].as_f64().unwrap();
            assert!(x > 0.0 && x < 870.0);
            d >= 6.5
        })
        .collect();
    // The iced span 2 (sag 15.8 m, its low point near z = 18 m) passes 3 m
    // above the ridge of 16 m at x = 400 m and fails; the bare spans pass.
    assert_eq!(pass, [true, false, true], "{stdout}");
    assert!(
        stderr.contains("span 2") && stderr.contains("phase_to_ground"),
        "{stderr}"
    );
    // The table says so too.
    let (_, table, _) = gallop(&["static", case.to_str().unwrap()]);
    assert!(table.contains("FAIL") && table.contains("pass"), "{table}");
}

#[test]
fn without_ground_the_static_json_is_unchanged() {
    let v = json(&["static", THREE_SPAN, "--json"]);
    for s in v["spans"].as_array().unwrap() {
        assert!(s.get("ground_clearance").is_none());
    }
}

#[test]
fn bad_ground_and_clearance_keys_exit_2_naming_them() {
    rejects(
        &with("[ground]\nheight = 0.0\nprofile = [[0.0, 0.0], [870.0, 0.0]]"),
        2,
        &["ground", "not both"],
    );
    rejects(&with("[ground]\n"), 2, &["ground", "height", "profile"]);
    rejects(
        &with("[ground]\nprofile = [[0.0, 0.0], [500.0, 1.0], [400.0, 0.0], [900.0, 0.0]]"),
        2,
        &["ground.profile[3]", "increase"],
    );
    rejects(
        &with("[ground]\nprofile = [[0.0, 0.0], [800.0, 0.0]]"),
        2,
        &["ground.profile", "cover"],
    );
    rejects(
        &with("[clearance]\nphase_to_ground = 6.5"),
        2,
        &["clearance.phase_to_ground", "[ground]"],
    );
    rejects(
        &with("[ground]\nheight = 0.0\n[clearance]\nphase_to_ground = -1.0"),
        2,
        &["clearance.phase_to_ground", "positive"],
    );
    // Phase-to-phase needs several phases: not a key yet.
    rejects(
        &with("[ground]\nheight = 0.0\n[clearance]\nphase_to_phase = 4.0"),
        2,
        &["phase_to_phase"],
    );
}
