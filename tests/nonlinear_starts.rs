//! `gallop run --starts K` in the nonlinear geometry: the linear path's
//! starts (the half sine, then the linear model's modes) run on the chains,
//! each start's summary that of the plain nonlinear run from that start,
//! in parallel the same bits, and the CLI's table and `--json` the linear
//! path's: every start, the worst one, whether they disagree, and the
//! summary of the worst start's run.

mod cli_common;

use cli_common::{gallop, three_span_case};
use gallop::model::Section;
use gallop::nonlinear::{run::run, starts::run_starts};
use gallop::transient::Transient;
use serde_json::Value;
use std::sync::atomic::AtomicBool;

/// The shipped three-span case (strings, ice on span 2, 15 m/s) in the
/// nonlinear geometry with Rayleigh damping (the modal model is refused
/// there), shortened to `duration` s.
fn nonlinear_text(text: &str, duration: f64) -> String {
    text.replace(
        "[damping]\n",
        "[damping]\nmodel = \"rayleigh\"\nanchors_hz = [0.14, 0.70]\n",
    )
    .replace("[solver]\n", "[solver]\ngeometry = \"nonlinear\"\n")
    .replace("duration = 300.0", &format!("duration = {duration:.1}"))
}

/// Goal: each start's summary is the plain nonlinear run's from that start
/// (its largest mid-span orbit and largest tension, bit for bit), whether
/// the starts run in parallel or not, and the starts differ (else this
/// proves nothing).
#[test]
fn each_start_is_the_plain_run_from_it() {
    faer::set_global_parallelism(faer::Par::Seq);
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/meshes/three-span-section.toml"
    );
    let text = include_str!("../meshes/three-span-section.toml");
    let section = Section::from_toml(&nonlinear_text(text, 30.0), path).unwrap();
    let mut transient = Transient::prepare(section).unwrap();
    transient.bounded_monitors();
    let starts = &transient.starts()[..3];
    let stop = AtomicBool::new(false);
    let summaries = run_starts(&transient, starts, &stop, || {}).unwrap();
    assert_eq!(summaries.len(), 3);
    for (summary, &start) in summaries.iter().zip(starts) {
        assert!(summary.failure.is_none(), "{summary:?}");
        let plain = run(&transient.from_start(start), &stop).unwrap();
        let largest = (plain.spans.iter()).fold(0.0, |m: f64, s| m.max(s.max_tension));
        assert_eq!(summary.max_tension, largest);
        let orbit = summary.orbit.as_ref().unwrap();
        let monitor = (plain.monitors.iter())
            .find(|m| m.label == orbit.label)
            .unwrap();
        assert_eq!(orbit.metrics, monitor.metrics);
        // The widest span's last-window peak-to-peak bounds the mid-span's.
        let widest = summary.vertical_peak_to_peak.unwrap();
        let mid = orbit.metrics.unwrap().vertical_peak_to_peak;
        assert!(widest >= mid * (1.0 - 1e-12), "{widest} < {mid}");
    }
    let again = run_starts(&transient, starts, &stop, || {}).unwrap();
    for (a, b) in summaries.iter().zip(&again) {
        assert_eq!(a.vertical_peak_to_peak, b.vertical_peak_to_peak);
        assert_eq!(a.max_tension, b.max_tension);
    }
    let amplitudes: Vec<f64> = (summaries.iter())
        .map(|s| s.vertical_peak_to_peak.unwrap())
        .collect();
    eprintln!("vertical peak-to-peak of the starts: {amplitudes:?}");
    assert!(amplitudes[0] != amplitudes[1] && amplitudes[1] != amplitudes[2]);
}

/// Goal: `gallop run --starts 3 --json` in the nonlinear geometry reports
/// the three starts as the linear path does (`starts`, `worst_start`,
/// `sensitive`), the worst being the one with the largest vertical
/// peak-to-peak, and the run it summarises is the worst start's (its
/// mid-span orbit is that start's orbit); the table adds the starts' table.
#[test]
fn gallop_run_starts_in_the_nonlinear_geometry() {
    let (_, case) = three_span_case("nonlinear_starts", "run", |t| nonlinear_text(&t, 30.0));
    let case = case.to_str().unwrap();
    let (code, stdout, stderr) = gallop(&["run", case, "--starts", "3", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    let starts = v["starts"].as_array().unwrap();
    assert_eq!(starts.len(), 3);
    assert_eq!(starts[0]["shape"], "half sine");
    assert!(starts[1]["shape"].as_str().unwrap().contains("in-plane"));
    let amplitude = |s: &Value| s["vertical_peak_to_peak"].as_f64().unwrap();
    let worst = v["worst_start"].as_u64().unwrap() as usize;
    let largest = starts.iter().map(amplitude).fold(0.0, f64::max);
    assert_eq!(amplitude(&starts[worst - 1]), largest);
    assert!(v["sensitive"].is_boolean());
    // The summary is the worst start's run: its orbit is among the monitors.
    let orbit = &starts[worst - 1]["orbit"];
    let monitor = (v["monitors"].as_array().unwrap().iter())
        .find(|m| m["label"] == orbit["label"])
        .unwrap();
    assert_eq!(
        monitor["vertical_peak_to_peak"],
        orbit["vertical_peak_to_peak"]
    );
    assert_eq!(monitor["frequency"], orbit["frequency"]);
    assert!(v["spans"].as_array().unwrap().len() == 3);

    let (code, stdout, stderr) = gallop(&["run", case, "--starts", "2"]);
    assert_eq!(code, 0, "{stderr}");
    for needle in [
        "nonlinear geometry",
        "2 starts (the table above is start",
        "half sine",
    ] {
        assert!(stdout.contains(needle), "{needle}: {stdout}");
    }
}
