//! Validation 5 of issue 22: galloping of the shipped three-span section
//! (`meshes/three-span-section.toml`: two suspension strings, ice on span 2,
//! 15 m/s across the line) in both geometries, through `gallop run --json`,
//! with the same Rayleigh damping (ratio 0.005 at 0.14 and 0.70 Hz: the
//! nonlinear geometry takes no modal damping).
//!
//! - The limit cycle: the shipped `meshes/three-span-limit-cycle.toml` and
//!   `-nonlinear.toml` (that section, a 0.05 m/s two-half-wave velocity
//!   start, 600 s, monitors at span 2's quarter points) settle on span 2's
//!   two-loop galloping in both geometries. "Settled" is the monitors' flag
//!   (|Δ| ≤ 1 % and |σ|/f ≤ 1e-3 over the last 30 cycles, `src/orbit.rs`)
//!   and, stricter, |Δ| ≤ 1e-3 and |σ|/f ≤ 1e-5 per cycle. An ignored
//!   longer test checks that other starts end on the same cycle.
//! - The section's own start, step and 300 s, where neither run has
//!   reached its limit cycle (still growing on span 2's three-loop motion,
//!   which the two-loop one overtakes later; docs/nonlinear.md § Limit
//!   cycle).
//!
//! The figures pinned here are **regression pins**: both runs are
//! deterministic (serial time loops, the same arithmetic on every run), so
//! they are held to 1e-6 relative, what a reviewer re-running the test can
//! check. They are not an independent validation: that is the statics with
//! strings against `gallop static` and the small-amplitude frequencies
//! against the linear modes (`tests/nonlinear_strings.rs`), and the chain
//! against OpenSees (`tests/reference_opensees.rs`). The nonlinear
//! section's limit cycle is not mesh-converged: its span 2 orbit is 3 %
//! larger at 200 elements a span, its strings' peak loads far off at 400
//! (docs/nonlinear.md § Limit cycle, Discretisation); the pins are of the
//! shipped discretisation.

mod cli_common;

use cli_common::{gallop, three_span_case, write_case};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The figures compared: one monitor's vertical peak-to-peak (m) and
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

/// Over which samples the supports' largest |R| is taken.
#[derive(Clone, Copy)]
enum Window {
    /// The whole run, start-up included.
    Run,
    /// The settled orbit's last cycles (the limit cycle's tower loads).
    Settled,
}

/// The shipped case with Rayleigh damping in `geometry`, run to its end.
fn section_run(geometry: &str) -> Value {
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
    run(&path)
}

/// `gallop run CASE --json`, parsed.
fn run(case: &Path) -> Value {
    let (code, out, err) = gallop(&["run", case.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

/// The summary of the monitor labelled `label`.
fn monitor<'a>(json: &'a Value, label: &str) -> &'a Value {
    (json["monitors"].as_array().unwrap().iter())
        .find(|m| m["label"] == label)
        .unwrap_or_else(|| panic!("no monitor {label}"))
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

/// The [`Figures`] of a run's `--json` in `geometry`, the orbit of the
/// monitor `label`, the reactions over `window`.
fn figures(json: &Value, geometry: &str, label: &str, window: Window) -> Figures {
    let (max_tension, min_tension) = if geometry == "linear" {
        let list = |key: &str| json[key].as_array().unwrap().iter().map(number).collect();
        (list("max_tension_per_span"), list("min_tension_per_span"))
    } else {
        let spans = json["spans"].as_array().unwrap();
        let list = |key: &str| spans.iter().map(|s| number(&s[key])).collect();
        (list("max_tension"), list("min_tension"))
    };
    let orbit = monitor(json, label);
    Figures {
        peak_to_peak: number(&orbit["vertical_peak_to_peak"]),
        frequency: number(&orbit["frequency"]),
        max_tension,
        min_tension,
        reactions: (json["supports"].as_array().unwrap().iter())
            .map(|s| match window {
                Window::Run => number(&s["max_magnitude"]),
                Window::Settled => number(&s["settled"]["max_magnitude"]),
            })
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
    let at_300_s = |geometry| {
        let json = section_run(geometry);
        figures(&json, geometry, "span 2 mid-span", Window::Run)
    };
    let linear = at_300_s("linear");
    let nonlinear = at_300_s("nonlinear");
    eprintln!("linear    {linear:?}");
    eprintln!("nonlinear {nonlinear:?}");
    check("linear", &linear, &LINEAR);
    check("nonlinear", &nonlinear, &NONLINEAR);
}

/// The shipped limit-cycle case in `geometry`: `meshes/three-span-limit-cycle.toml`
/// or its `-nonlinear` twin.
fn limit_cycle_case(geometry: &str) -> PathBuf {
    let name = match geometry {
        "linear" => "three-span-limit-cycle.toml",
        _ => "three-span-limit-cycle-nonlinear.toml",
    };
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("meshes")
        .join(name)
}

/// Span 2's quarter points, the antinodes of its two-loop galloping.
const QUARTERS: [&str; 2] = ["span 2 at 1/4", "span 2 at 3/4"];

/// Asserts the orbit of monitor `label` has settled: the monitors' own
/// flag, and an amplitude change over its 30 cycles below 1e-3 and a
/// growth below 1e-5 per cycle (both far below the flag's bounds).
fn assert_settled(what: &str, json: &Value, label: &str) {
    let orbit = monitor(json, label);
    assert_eq!(orbit["state"], "settled", "{what} {label}: {orbit}");
    let change = number(&orbit["amplitude_change"]);
    let per_cycle = number(&orbit["growth_rate"]) / number(&orbit["frequency"]);
    assert!(
        change.abs() < 1e-3 && per_cycle.abs() < 1e-5,
        "{what} {label}: amplitude change {change:.2e}, growth {per_cycle:.2e} per cycle"
    );
}

/// Goal: the shipped limit-cycle cases reach span 2's two-loop galloping
/// limit cycle in both geometries within their 600 s, settled by the
/// criterion of [`assert_settled`] at both quarter points, with span 2's
/// mid-span a node (its peak-to-peak under 5 % of the quarter points':
/// measured 0.4 % linear, 2.1 % nonlinear); the limit cycle's figures (the
/// quarter point's orbit, the run's tensions, the supports' largest |R|
/// over the settled cycles) are regression pins (module docs).
#[test]
fn the_limit_cycle_cases_settle_in_both_geometries() {
    let [linear, nonlinear] = ["linear", "nonlinear"]
        .map(|geometry| std::thread::spawn(move || run(&limit_cycle_case(geometry))));
    for (geometry, json, pins) in [
        ("linear", linear.join().unwrap(), &LINEAR_CYCLE),
        ("nonlinear", nonlinear.join().unwrap(), &NONLINEAR_CYCLE),
    ] {
        for label in QUARTERS {
            assert_settled(geometry, &json, label);
        }
        let quarter = number(&monitor(&json, QUARTERS[0])["vertical_peak_to_peak"]);
        let middle = number(&monitor(&json, "span 2 mid-span")["vertical_peak_to_peak"]);
        assert!(
            middle < 0.05 * quarter,
            "{geometry}: span 2 mid-span {middle} m against {quarter} m at its quarter"
        );
        let f = figures(&json, geometry, QUARTERS[0], Window::Settled);
        eprintln!("{geometry} {f:?}");
        check(geometry, &f, pins);
    }
}

/// The limit-cycle case in `geometry` with its `[initial]` table replaced
/// by `initial` and its duration by `duration` (s), run to its end in the
/// scratch folder `name`.
fn started(geometry: &str, name: &str, initial: &str, duration: f64) -> Value {
    let text = std::fs::read_to_string(limit_cycle_case(geometry)).unwrap();
    let from = text.find("[initial]").unwrap();
    let to = from + text[from..].find("\n\n").unwrap();
    let text = format!("{}{initial}{}", &text[..from], &text[to..])
        .replace("duration = 600.0", &format!("duration = {duration:.1}"));
    let path = write_case(
        &Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join("nonlinear_limit_cycle")
            .join(format!("{geometry}-{name}")),
        &text,
    );
    run(&path)
}

/// Goal: the limit cycle is the motion's, not the start's: the shipped
/// section's own start (a 5 cm half-sine perturbation, on which span 2
/// first grows in three loops) over 1500 s and a 20 times faster velocity
/// start over 600 s end, in each geometry, on the shipped limit-cycle
/// case's orbit: settled, span 2's quarter-point peak-to-peak within 1e-3
/// and its frequency within 1e-4. Ignored: about a minute of the
/// nonlinear geometry's steps (`cargo test --release --test
/// nonlinear_limit_cycle -- --ignored`).
#[test]
#[ignore = "long: 2700 s of the nonlinear geometry, about 70 s of CPU"]
fn other_starts_end_on_the_same_limit_cycle() {
    for geometry in ["linear", "nonlinear"] {
        let reference = run(&limit_cycle_case(geometry));
        let orbit = |json: &Value| {
            let m = monitor(json, QUARTERS[0]);
            (number(&m["vertical_peak_to_peak"]), number(&m["frequency"]))
        };
        let (height, frequency) = orbit(&reference);
        for (start, json) in [
            (
                "perturbation",
                started(
                    geometry,
                    "perturbation",
                    "[initial]\nkind = \"perturbation\"\namplitude = 0.05",
                    1500.0,
                ),
            ),
            (
                "velocity 1 m/s",
                started(
                    geometry,
                    "fast",
                    "[initial]\nkind = \"velocity\"\namplitude = 1.0\nhalf_waves = 2",
                    600.0,
                ),
            ),
        ] {
            let what = format!("{geometry}, {start} start");
            assert_settled(&what, &json, QUARTERS[0]);
            let (h, f) = orbit(&json);
            eprintln!("{what}: {h} m at {f} Hz against {height} m at {frequency} Hz");
            assert!(
                ((h - height) / height).abs() < 1e-3 && ((f - frequency) / frequency).abs() < 1e-4,
                "{what}: {h} m at {f} Hz against {height} m at {frequency} Hz"
            );
        }
    }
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

/// `gallop run meshes/three-span-limit-cycle.toml --json` (25 Dec 2026):
/// the reactions over the settled cycles.
const LINEAR_CYCLE: Pins = Pins {
    peak_to_peak: 13.40425685356153,
    frequency: 0.288541908945119,
    max_tension: [30076.237749715885, 30930.436992858304, 30262.930527013334],
    min_tension: [28640.120226938427, 29320.7587500691, 28870.831926456693],
    reactions: [
        29953.9734207626,
        13770.102648176531,
        12353.751814443754,
        30193.153000771294,
    ],
};

/// `gallop run meshes/three-span-limit-cycle-nonlinear.toml --json` (25 Dec
/// 2026): the reactions over the settled cycles.
const NONLINEAR_CYCLE: Pins = Pins {
    peak_to_peak: 5.342011511173634,
    frequency: 0.2672945843845498,
    max_tension: [42544.51734862417, 43885.88616061483, 42693.43302649497],
    min_tension: [22961.901113290707, 23461.266698652373, 22926.18731048732],
    reactions: [
        41559.677834918606,
        12929.090006526803,
        10891.027383470737,
        41790.341155910486,
    ],
};
