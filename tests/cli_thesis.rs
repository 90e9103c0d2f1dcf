//! The thesis commands end to end: `gallop thesis rod`, `gallop thesis
//! segment`, `gallop scale`.

mod cli_common;
use cli_common::gallop;

#[test]
fn rod_json_gives_the_thesis_eigenvalues() {
    // Thesis eq. 4.71 / sec. 4.5.1: 1.5231e3 and 4.5692e3 1/s², each twice.
    let (code, stdout, stderr) = gallop(&["thesis", "rod", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let text = stdout.replace(' ', "");
    for printed in [1.5231e3, 4.5692e3] {
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        let found = v["modes"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|m| {
                let l = m["eigenvalue_1_s2"].as_f64().unwrap_or(f64::NAN);
                ((l - printed) / printed).abs() < 1e-3
            })
            .count();
        assert_eq!(found, 2, "eigenvalue {printed} twice in {text}");
    }
}

#[test]
fn segment_refuses_a_step_beyond_the_rk4_limit() {
    let (code, _, stderr) = gallop(&["thesis", "segment", "--dt", "0.5"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("too large for RK4") && stderr.contains("0.0718"),
        "{stderr}"
    );
}

#[test]
fn segment_json_reports_the_orbit() {
    let (code, stdout, stderr) = gallop(&[
        "thesis",
        "segment",
        "--wind",
        "9.5",
        "--theta",
        "25",
        "--beta",
        "30",
        "--damping",
        "0.01",
        "--duration",
        "5",
        "--iced",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(v["metrics"]["peak_to_peak_x_m"]
        .as_f64()
        .is_some_and(f64::is_finite));
    assert!(!v["samples"].as_array().unwrap().is_empty());
}

#[test]
fn scale_without_arguments_prints_the_appendix_cases_and_flags() {
    let (code, stdout, stderr) = gallop(&["scale"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("473.33"),
        "distortion factor 0.3/142 → 473.33"
    );
    assert!(stdout.contains("flagged"));
}

#[test]
fn scale_custom_model_needs_its_size() {
    let (code, _, stderr) = gallop(&["scale", "--span", "300", "--model-length", "0.5"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("--model-diameter"), "{stderr}");
    let (code, stdout, stderr) = gallop(&[
        "scale",
        "--span",
        "300",
        "--model-length",
        "0.5",
        "--distortion",
        "100",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let length = v[0]["factors"]["length"].as_f64().unwrap();
    assert!((length - 0.5 / 300.0).abs() < 1e-12);
}

/// Options that only act with another one are refused without it, not
/// ignored; values the models cannot take are refused, naming them.
#[test]
fn options_without_their_companion_or_out_of_range_are_refused() {
    for (args, named) in [
        (&["thesis", "rod", "--cd", "-1"][..], "--wind"),
        (&["scale", "--diameter=-1"][..], "--span"),
        (
            &["thesis", "rod", "--wind", "5", "--dcl", "nan"][..],
            "--dcl",
        ),
    ] {
        let (code, stdout, stderr) = gallop(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?}: {stdout}");
        assert!(stderr.contains(named), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// The iced half of the study needs the case's `[ice]`: refused before any
/// case runs or any plot is drawn.
#[test]
fn study_without_ice_is_refused_before_any_work() {
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("study-no-ice");
    let _ = std::fs::remove_dir_all(&out);
    let case = concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/single-span-300m.toml");
    let (code, _, stderr) = gallop(&[
        "thesis",
        "study",
        "--out",
        out.to_str().unwrap(),
        "--case",
        case,
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("needs the case's [ice]"), "{stderr}");
    let plots = std::fs::read_dir(out.join("plots")).map_or(0, |d| d.count());
    assert_eq!(plots, 0, "no plot drawn");
}

/// A segment case file's errors name the file and its own keys (the
/// model's parameter names are not the file's), with the line for a
/// malformed value.
#[test]
fn segment_case_errors_name_the_file_and_its_keys() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("segment-case-keys");
    std::fs::create_dir_all(&dir).unwrap();
    let written = dir.join("segment.toml");
    let case = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/meshes/three-span-section.toml"
    );
    let (code, _, stderr) = gallop(&["reduce", case, "--write-case", written.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(&written).unwrap();
    let edit = |key: &str, value: &str| -> String {
        text.lines()
            .map(|l| {
                if l.starts_with(&format!("{key} = ")) {
                    format!("{key} = {value}")
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    };
    for (key, value, needles) in [
        ("mass_y", "0.0", &["segment.mass_y", "positive"][..]),
        (
            "damping_ratio_x",
            "-0.1",
            &["segment.damping_ratio_x", "[0, 1)"][..],
        ),
        ("air_density", "-1.0", &["segment.air_density"][..]),
        (
            "initial",
            "[0.0, 0.0, 0.0]",
            // file:line:column and the key path, as in case files.
            &["initial.toml:18:11", "key `segment.initial`", "length 4"][..],
        ),
    ] {
        let bad = dir.join(format!("bad-{key}.toml"));
        std::fs::write(&bad, edit(key, value)).unwrap();
        let (code, _, stderr) = gallop(&["thesis", "segment", "--case", bad.to_str().unwrap()]);
        assert_eq!(code, 2, "{key}: {stderr}");
        assert!(stderr.contains(bad.to_str().unwrap()), "{key}: {stderr}");
        for n in needles {
            assert!(stderr.contains(n), "{key}: lacks {n}: {stderr}");
        }
    }
}
