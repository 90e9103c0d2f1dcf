//! `gallop stability` from the command line: bad input exits 2 with a
//! one-line message, the JSON report has the documented shape, result
//! files and plots are written.

mod cli_common;

use std::path::{Path, PathBuf};

const CASE: &str = "meshes/three-span-section.toml";

/// Runs `gallop stability` with `args`; (exit code, stdout, stderr).
fn gallop(args: &[&str]) -> (i32, String, String) {
    cli_common::gallop(&[&["stability"], args].concat())
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gallop-stability-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The shipped case without the table `table` (and its keys).
fn without(table: &str, name: &str) -> PathBuf {
    let text = std::fs::read_to_string(CASE).unwrap();
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skipping = line.trim() == format!("[{table}]");
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    let dir = scratch(name);
    // The [aero] table path is relative to the case file.
    let out = out.replace(
        "aero/illustrative-galloping.toml",
        &format!(
            "{}/meshes/aero/illustrative-galloping.toml",
            env!("CARGO_MANIFEST_DIR")
        ),
    );
    let path = dir.join("case.toml");
    std::fs::write(&path, out).unwrap();
    path
}

fn rejects(args: &[&str], needles: &[&str]) {
    let (code, _, stderr) = gallop(args);
    assert_eq!(code, 2, "exit code for {args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "message lacks `{n}`: {stderr}");
    }
}

#[test]
fn malformed_ranges_are_usage_errors() {
    rejects(&[CASE, "--wind", "0:30"], &["--wind", "START:STOP:STEP"]);
    rejects(
        &[CASE, "--wind", "0:30:-0.5"],
        &["--wind", "step must be positive"],
    );
    rejects(&[CASE, "--wind", "0:30:0"], &["step must be positive"]);
    rejects(&[CASE, "--wind", "30:0:0.5"], &["start is above the stop"]);
    rejects(&[CASE, "--wind", "-1:5:0.5"], &["must not be negative"]);
    rejects(
        &[CASE, "--wind", "0:x:1"],
        &["\"x\" is not a finite number"],
    );
    rejects(&[CASE, "--wind", "0:1e9:1e-3"], &["more than"]);
    rejects(
        &[CASE, "--wind", "1e17:100000000000000016:1"],
        &["too small"],
    );
    rejects(&[CASE, "--wind", "0:5:1", "--theta", "0:180"], &["--theta"]);
    rejects(
        &[CASE, "--wind", "0:5:1", "--modes", "30", "--basis", "20"],
        &["--basis"],
    );
}

#[test]
fn cases_without_the_needed_tables_are_rejected() {
    let no_aero = without("aero", "no-aero");
    rejects(
        &[no_aero.to_str().unwrap(), "--wind", "0:5:1"],
        &["aero", "missing"],
    );
    let no_wind = without("wind", "no-wind");
    rejects(
        &[no_wind.to_str().unwrap(), "--wind", "0:5:1"],
        &["wind", "missing"],
    );
    let no_ice = without("ice", "no-ice");
    rejects(
        &[
            no_ice.to_str().unwrap(),
            "--wind",
            "0:5:1",
            "--theta",
            "0:90:45",
        ],
        &["ice", "missing"],
    );
}

#[test]
fn json_report_has_the_documented_shape() {
    let (code, stdout, stderr) = gallop(&[CASE, "--wind", "0:10:0.5", "--modes", "12", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 12);
    for (i, m) in modes.iter().enumerate() {
        assert_eq!(m["index"].as_u64().unwrap(), i as u64 + 1);
        assert!(m["omega"].as_f64().unwrap() > 0.0);
        let family = m["family"].as_str().unwrap();
        assert!(family == "in-plane" || family == "out-of-plane");
        assert!(m["min_damping_ratio"].as_f64().is_some());
        let onset = &m["onset_speed"];
        assert!(onset.is_null() || (0.0..=10.0).contains(&onset.as_f64().unwrap()));
    }
    // The iced span's in-plane modes gallop: mode 7 (1.76 rad/s) first,
    // measured at 3.17 m/s with the case's 0.5 % on the mode (2.32 m/s with
    // the Rayleigh damping of before issue 19, 0.37 % on it), near its
    // 1-DOF Den Hartog onset (3.09 m/s).
    let seventh = &modes[6];
    assert_eq!(seventh["family"], "in-plane");
    assert!((seventh["structural_damping_ratio"].as_f64().unwrap() - 0.005).abs() < 1e-9);
    let onset = seventh["onset_speed"].as_f64().unwrap();
    assert!(onset > 2.5 && onset < 4.0, "{onset}");
    assert!(seventh["min_damping_ratio"].as_f64().unwrap() < 0.0);
    // Out-of-plane modes do not.
    assert!(modes
        .iter()
        .filter(|m| m["family"] == "out-of-plane")
        .all(|m| m["onset_speed"].is_null()));
    let chart = v["den_hartog"].as_array().unwrap();
    assert_eq!(chart.len(), 360);
    assert!(chart[0]["angle_deg"].as_f64().unwrap() == -180.0);
    assert!(chart.iter().all(|p| p["coefficient"].as_f64().is_some()));
    // The mean angle of attack (10°) is inside an unstable range.
    assert!(v["unstable_ranges_deg"]
        .as_array()
        .unwrap()
        .iter()
        .any(|r| r[0].as_f64().unwrap() < 10.0 && r[1].as_f64().unwrap() > 10.0));
    assert!(v.get("map").is_none());
}

#[test]
fn theta_sweep_gives_the_map() {
    let (code, stdout, stderr) = gallop(&[
        CASE, "--wind", "0:6:0.5", "--theta", "0:60:30", "--modes", "8", "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let map = v["map"].as_array().unwrap();
    let thetas: Vec<f64> = map
        .iter()
        .map(|p| p["theta_deg"].as_f64().unwrap())
        .collect();
    assert_eq!(thetas.len(), 3);
    assert!((thetas[1] - 30.0).abs() < 1e-9);
    // θ = 0 lies in the unstable range (±26.6°) and gallops; θ = 30°, 60° do not.
    let gallops = |p: &serde_json::Value| {
        p["modes"]
            .as_array()
            .unwrap()
            .iter()
            .any(|m| !m["onset_speed"].is_null())
    };
    assert!(gallops(&map[0]));
    assert!(!gallops(&map[1]) && !gallops(&map[2]));
    // A range may start below zero (a hyphen, not an option).
    let (code, stdout, stderr) = gallop(&[
        CASE, "--wind", "0:1:1", "--theta", "-10:0:10", "--modes", "2", "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["map"][0]["theta_deg"].as_f64().unwrap(), -10.0);
}

fn assert_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
}

#[test]
fn result_file_and_plots() {
    let dir = scratch("files");
    let h5 = dir.join("stability.h5");
    let plots = dir.join("plots");
    let (code, stdout, stderr) = gallop(&[
        CASE,
        "--wind",
        "0:8:0.5",
        "--modes",
        "10",
        "--out",
        h5.to_str().unwrap(),
        "--plot",
        plots.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("onset"));
    let (title, data) = gallop::output::read_stability(&h5).unwrap();
    assert!(title.contains("Bersfort"));
    assert_eq!(data.wind_speed.len(), 17);
    assert_eq!(data.labels.len(), 10);
    assert_eq!(data.labels[6], "mode 7 (in-plane)");
    assert!(data.damping_ratio[6].last().unwrap() < &0.0);
    let (_, dh) = gallop::output::read_den_hartog(&h5).unwrap();
    assert_eq!(dh.alpha.len(), 360);
    for name in ["stability.png", "den-hartog.png", "modes.png"] {
        assert_png(&plots.join(name));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Statics that fail at one speed of a scan (a wind no conductor survives)
/// name that speed: the case is fine at the others.
#[test]
fn a_speed_the_statics_cannot_take_is_named() {
    let (code, _, stderr) = gallop(&[CASE, "--wind", "0:1e6:1e5"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.contains("at the mean wind speed 100000 m/s")
            && stderr.contains("strains the conductor"),
        "{stderr}"
    );
}
