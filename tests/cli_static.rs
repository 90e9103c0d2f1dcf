//! `gallop static` on the shipped cases: the JSON carries the documented keys
//! in SI units, and the table prints.

mod cli_common;
use cli_common::gallop;

#[test]
fn json_has_the_documented_keys() {
    let (code, stdout, stderr) = gallop(&["static", "meshes/three-span-section.toml", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let spans = v["spans"].as_array().unwrap();
    assert_eq!(spans.len(), 3);
    for key in [
        "horizontal_tension",
        "vertical_left",
        "vertical_right",
        "sag",
        "max_tension",
        "unstretched_length",
        "stretched_length",
        "lambda_sq",
    ] {
        for s in spans {
            assert!(
                s[key].as_f64().is_some_and(f64::is_finite),
                "span key {key}"
            );
        }
    }
    let supports = v["supports"].as_array().unwrap();
    assert_eq!(supports.len(), 4);
    assert_eq!(supports[0]["kind"], "dead-end");
    assert_eq!(supports[1]["kind"], "suspension");
    assert!(supports[1]["swing"].as_f64().unwrap() > 0.0);
    // The reactions along the load carry the whole load (weight and wind).
    for s in spans {
        let load =
            s["load_per_length"].as_f64().unwrap() * s["unstretched_length"].as_f64().unwrap();
        let v = s["vertical_left"].as_f64().unwrap() + s["vertical_right"].as_f64().unwrap();
        assert!((v - load).abs() < 1e-9 * load);
    }
    // Without wind the load is the weight, conductor plus ice.
    let (_, stdout, _) = gallop(&["static", "meshes/thesis-bersfort-142m.toml", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let s = &v["spans"][0];
    let weight = (2.375 + 58.0e-6 * 917.0) * 9.80665;
    assert!((s["load_per_length"].as_f64().unwrap() - weight).abs() < 1e-12 * weight);
}

#[test]
fn every_shipped_case_solves() {
    for case in [
        "meshes/thesis-bersfort-142m.toml",
        "meshes/single-span-300m.toml",
        "meshes/three-span-section.toml",
    ] {
        let (code, stdout, stderr) = gallop(&["static", case]);
        assert_eq!(code, 0, "{case}: {stderr}");
        assert!(stdout.contains("lambda^2"), "{case}: table header");
    }
}

#[test]
fn thesis_span_has_the_thesis_sag() {
    // Section 2.6 of the thesis: sag = span / 8 = 17.75 m for the bare span;
    // the thin ice of Table 3.1 (58 mm², 0.053 kg/m) barely changes it.
    let (_, stdout, _) = gallop(&["static", "meshes/thesis-bersfort-142m.toml", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let sag = v["spans"][0]["sag"].as_f64().unwrap();
    assert!((sag - 17.75).abs() < 0.05, "sag {sag}");
}

#[test]
fn mean_wind_tilts_the_spans_by_drag_over_weight() {
    // A level single span in a horizontal wind, drag only: the plane tilts by
    // atan(½ ρ U² D C_D / (m g)) (issue 4: "by about atan(drag / weight)").
    let text = std::fs::read_to_string("meshes/single-span-300m.toml").unwrap()
        + "[aero]\ncd = 1.2\ncl = 0.0\n[wind]\nspeed = 20.0\nair_density = 1.25\n";
    let dir = std::env::temp_dir().join(format!("gallop-wind-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("wind.toml");
    std::fs::write(&path, text).unwrap();
    let (code, stdout, stderr) = gallop(&["static", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let tilt = v["spans"][0]["swing_angle_deg"].as_f64().unwrap();
    let drag = 0.5 * 1.25 * 20.0f64.powi(2) * 0.02814 * 1.2;
    let expected = (drag / (1.628 * 9.80665)).atan().to_degrees();
    assert!((tilt - expected).abs() < 1e-9, "tilt {tilt} vs {expected}");
}

/// `alpha_mid_deg` (docs/statics.md): θ + β − ϑ_mid at mid-span. Without
/// torsion θ + β (the bare span: θ = 0, β = 3°); with torsion and a constant
/// C_M the mean moment is a uniform torque −½ρU²D²C_M on a span with held
/// ends, so ϑ_mid = −½ρU²D²C_M L₀²/(8 GJ) (GJ ϑ″ = ½ρU²D²C_M; the linear
/// elements are exact at the nodes for a uniform load), and the table
/// prints the angle.
#[test]
fn alpha_mid_is_the_static_angle_of_attack_less_the_mid_span_twist() {
    let (rho, speed, d, cm, gj, beta) = (1.25, 10.0, 0.02814, 0.05, 200.0, 3.0);
    let base = std::fs::read_to_string("meshes/single-span-300m.toml").unwrap()
        + &format!(
            "[aero]\ncd = 1.2\ncl = 0.0\ncm = {cm}\n[wind]\nspeed = {speed}\n\
             incidence_deg = {beta}\nair_density = {rho}\n"
        );
    let dir = std::env::temp_dir().join(format!("gallop-alpha-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |name: &str, text: &str, json: bool| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let mut args = vec!["static", path.to_str().unwrap()];
        if json {
            args.push("--json");
        }
        let (code, stdout, stderr) = gallop(&args);
        assert_eq!(code, 0, "{stderr}");
        stdout
    };
    let v: serde_json::Value = serde_json::from_str(&run("bare.toml", &base, true)).unwrap();
    let span = &v["spans"][0];
    assert!((span["alpha_mid_deg"].as_f64().unwrap() - beta).abs() < 1e-12);
    assert!(span.get("twist_mid").is_none());
    let twisted = base.replacen(
        "[conductor]\n",
        &format!("[conductor]\ntorsional_stiffness = {gj}\n"),
        1,
    );
    let v: serde_json::Value = serde_json::from_str(&run("twist.toml", &twisted, true)).unwrap();
    let span = &v["spans"][0];
    let l0 = span["unstretched_length"].as_f64().unwrap();
    let expected = -0.5 * rho * speed * speed * d * d * cm * l0 * l0 / (8.0 * gj);
    let twist = span["twist_mid"].as_f64().unwrap();
    assert!(
        (twist - expected).abs() < 1e-9 * expected.abs(),
        "{twist} vs {expected}"
    );
    let alpha = span["alpha_mid_deg"].as_f64().unwrap();
    assert!(
        (alpha - (beta - expected.to_degrees())).abs() < 1e-9,
        "{alpha}"
    );
    assert!(run("twist.toml", &twisted, false).contains("alpha mid [deg]"));
}
