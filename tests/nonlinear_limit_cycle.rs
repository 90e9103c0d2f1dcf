//! Validation 5 of issue 22: galloping of the shipped three-span section
//! (`meshes/three-span-section.toml`: two suspension strings, ice on span 2,
//! 15 m/s across the line) in both geometries, through `gallop run --json`,
//! with the same Rayleigh damping (ratio 0.005 at 0.14 and 0.70 Hz: the
//! nonlinear geometry takes no modal damping) and the case's own start,
//! step and duration (300 s).
//!
//! The figures pinned here are **regression pins**: both runs are
//! deterministic (serial time loops, the same arithmetic on every run), so
//! they are held to 1e-6 relative, what a reviewer re-running the test can
//! check. They are not an independent validation: that is the statics with
//! strings against `gallop static` and the small-amplitude frequencies
//! against the linear modes (`tests/nonlinear_strings.rs`), and the chain
//! against OpenSees (`tests/reference_opensees.rs`). At 300 s neither run
//! has reached its limit cycle (docs/nonlinear.md § Limit cycle).

mod cli_common;

use cli_common::{gallop, three_span_case};
use serde_json::Value;

/// The figures compared: span 2's mid-span vertical peak-to-peak (m) and
/// frequency (Hz) over the last cycles, each span's largest and least
/// tension (N), each support's largest |R| (N).
#[derive(Debug)]
struct Figures {
    peak_to_peak: f64,
    frequency: f64,
    max_tension: Vec<f64>,
    min_tension: Vec<f64>,
    reactions: Vec<f64>,
}

/// The shipped case with Rayleigh damping in `geometry`, run to its end.
fn figures(geometry: &str) -> Figures {
    let (_, path) = three_span_case("nonlinear_limit_cycle", geometry, |text| {
        text.replace(
            "[damping]\n",
            "[damping]\nmodel = \"rayleigh\"\nanchors_hz = [0.14, 0.70]\n",
        )
        .replace(
            "[solver]\n",
            &format!("[solver]\ngeometry = \"{geometry}\"\n"),
        )
    });
    let (code, out, err) = gallop(&["run", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let json: Value = serde_json::from_str(&out).unwrap();
    let number = |v: &Value| v.as_f64().unwrap();
    let span2 = &json["monitors"][1];
    assert_eq!(span2["label"], "span 2 mid-span");
    let (max_tension, min_tension) = if geometry == "linear" {
        let list = |key: &str| json[key].as_array().unwrap().iter().map(number).collect();
        (list("max_tension_per_span"), list("min_tension_per_span"))
    } else {
        let spans = json["spans"].as_array().unwrap();
        let list = |key: &str| spans.iter().map(|s| number(&s[key])).collect();
        (list("max_tension"), list("min_tension"))
    };
    Figures {
        peak_to_peak: number(&span2["vertical_peak_to_peak"]),
        frequency: number(&span2["frequency"]),
        max_tension,
        min_tension,
        reactions: (json["supports"].as_array().unwrap().iter())
            .map(|s| number(&s["max_magnitude"]))
            .collect(),
    }
}

/// `got` within 1e-6 relative of `pinned`.
fn pinned(what: &str, got: f64, pinned: f64) {
    let relative = (got - pinned).abs() / pinned.abs();
    assert!(
        relative < 1e-6,
        "{what}: {got} against the pinned {pinned} ({relative:.2e})"
    );
}

/// The pinned figures, as [`Figures`].
struct Pins {
    peak_to_peak: f64,
    frequency: f64,
    max_tension: [f64; 3],
    min_tension: [f64; 3],
    reactions: [f64; 4],
}

fn check(label: &str, f: &Figures, pins: &Pins) {
    pinned(
        &format!("{label} span 2 peak-to-peak"),
        f.peak_to_peak,
        pins.peak_to_peak,
    );
    pinned(
        &format!("{label} span 2 frequency"),
        f.frequency,
        pins.frequency,
    );
    for (what, got, want) in [
        ("max tension", &f.max_tension, &pins.max_tension[..]),
        ("min tension", &f.min_tension, &pins.min_tension[..]),
        ("support |R|", &f.reactions, &pins.reactions[..]),
    ] {
        assert_eq!(got.len(), want.len());
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            pinned(&format!("{label} {what} {}", i + 1), *g, *w);
        }
    }
}

/// Goal: the three-span section gallops in both geometries with the
/// figures pinned below (regression pins; see the module docs), printed
/// side by side.
#[test]
fn the_three_span_section_gallops_in_both_geometries() {
    let linear = figures("linear");
    let nonlinear = figures("nonlinear");
    eprintln!("linear    {linear:?}");
    eprintln!("nonlinear {nonlinear:?}");
    check("linear", &linear, &LINEAR);
    check("nonlinear", &nonlinear, &NONLINEAR);
}

/// `gallop run --json` in the linear geometry (25 Dec 2026).
const LINEAR: Pins = Pins {
    peak_to_peak: 6.988402630516161,
    frequency: 0.42088874686504646,
    max_tension: [38313.79262260921, 39303.06990624094, 38430.0068369173],
    min_tension: [21554.074189017276, 22274.65459122371, 21873.06710721164],
    reactions: [
        38133.00527885725,
        11203.988554420222,
        9771.066944174006,
        38322.49265657883,
    ],
};

/// `gallop run --json` in the nonlinear geometry (25 Dec 2026, re-pinned
/// when the step's modified Newton and block LDLᵀ merged: the converged
/// steps moved within Newton's tolerance, the frequency fit over the last
/// cycles by 2.0e-6 and every other figure by less than 1e-8).
const NONLINEAR: Pins = Pins {
    peak_to_peak: 1.1937667205250677,
    frequency: 0.40726844418229735,
    max_tension: [34461.48086492947, 35435.63676282712, 34640.27678616924],
    min_tension: [22904.017722947112, 22464.794115718632, 23249.094641540094],
    reactions: [
        34370.855574632114,
        12436.765579563988,
        10924.291055150812,
        34577.350643289414,
    ],
};
