//! `gallop run` end to end on the shipped three-span case (shortened): the
//! JSON summary, the HDF5 file read back in Rust and by h5py/meshio, CSV, and
//! every way a run can fail cleanly.

use gallop::orbit::orbit_metrics;
use gallop::output::{read_field_steps, read_transient};
use std::path::{Path, PathBuf};
use std::process::Command;

mod cli_common;
use cli_common::{gallop, three_span_case};

/// The shipped case shortened to 60 s and edited by `edit`, in a scratch folder.
fn case(name: &str, edit: impl Fn(String) -> String) -> (PathBuf, PathBuf) {
    three_span_case("cli_run", name, |t| {
        edit(t.replace("duration = 300.0", "duration = 60.0"))
    })
}

/// The shortened case with a 0.08 m divergence limit, which its galloping
/// crosses well before 60 s: the run stops early.
fn diverging_case(name: &str) -> (PathBuf, PathBuf) {
    case(name, |t| {
        t.replace(
            "output_every = 5",
            "output_every = 5\ndivergence_limit = 0.08",
        )
    })
}

/// `gallop run CASE --out H5 --csv DIR --quiet`: (exit code, stderr).
fn run_to(case: &Path, h5: &Path, csv: &Path) -> (i32, String) {
    let (code, _, stderr) = gallop(&["run", s(case), "--out", s(h5), "--csv", s(csv), "--quiet"]);
    (code, stderr)
}

/// The numbers of the last row of a CSV file's text.
fn last_row(text: &str) -> Vec<f64> {
    let line = text.lines().last().unwrap();
    line.split(',').map(|x| x.parse().unwrap()).collect()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `solver.aero_load = "explicit"`: one load pass per step, reported with
/// no tolerance; the orbit is the implicit one's to the time discretisation
/// (tests/transient_galloping.rs measures how close).
#[test]
fn explicit_aero_load_is_reported_in_the_json() {
    let (_dir, path) = case("explicit", |t| {
        t.replace("[solver]\n", "[solver]\naero_load = \"explicit\"\n")
    });
    let (code, stdout, stderr) = gallop(&["run", s(&path), "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["aero_load"], "explicit");
    assert_eq!(v["load_passes_per_step"], 1.0);
    assert!(v["load_tolerance"].is_null());
    assert_eq!(v["complete"], true);
}

#[test]
fn json_summary_and_result_files_agree() {
    // A quarter-span monitor of span 2 besides the mid-spans.
    let (dir, path) = case("files", |t| {
        t + "\n[[monitor]]\nspan = 2\nposition = 0.25\nlabel = \"quarter 2\"\n"
    });
    let h5 = dir.join("results.h5");
    let csv = dir.join("csv");
    let (code, stdout, stderr) =
        gallop(&["run", s(&path), "--json", "--out", s(&h5), "--csv", s(&csv)]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    for key in ["max_tension", "steps", "dt", "scheme"] {
        assert!(!v[key].is_null(), "JSON key {key}");
    }
    assert_eq!(v["scheme"], "newmark");
    assert_eq!(v["aero_load"], "implicit");
    assert_eq!(v["load_tolerance"], 1e-10);
    let passes = v["load_passes_per_step"].as_f64().unwrap();
    assert!((1.0..30.0).contains(&passes), "{passes} passes per step");
    assert_eq!(v["steps"], 3000);
    assert_eq!(v["complete"], true);
    let monitors = v["monitors"].as_array().unwrap();
    assert_eq!(monitors.len(), 4);
    assert_eq!(monitors[3]["label"], "quarter 2");
    assert_eq!(monitors[3]["span"], 2);
    for m in monitors {
        for key in [
            "vertical_peak_to_peak",
            "horizontal_peak_to_peak",
            "frequency",
            "growth_rate",
        ] {
            assert!(
                m[key].as_f64().is_some_and(f64::is_finite),
                "monitor key {key}"
            );
        }
        assert!(
            ["settled", "growing", "decaying", "modulated"].contains(&m["state"].as_str().unwrap())
        );
        assert!(
            ["clockwise", "counterclockwise"].contains(&m["ellipse"]["sense"].as_str().unwrap())
        );
    }
    // The file holds the same mid-span histories: its metrics are the JSON's.
    let record = read_transient(&h5).unwrap();
    assert!(record.complete);
    assert_eq!(record.time.len(), 3000 / 5 + 1);
    assert!((record.last_time - 60.0).abs() < 1e-9);
    for (m, j) in record.monitors.iter().zip(monitors) {
        let metrics =
            orbit_metrics(&record.time, &m.displacement[1], &m.displacement[2], 5).unwrap();
        let p2p = j["vertical_peak_to_peak"].as_f64().unwrap();
        assert!((metrics.vertical_peak_to_peak - p2p).abs() < 1e-12 * p2p.max(1.0));
    }
    // Span envelopes: every field of every span is what the file's
    // displacement field gives over the nodes inside that span.
    check_envelopes(&v, &h5, &path, &record.time);
    for (e, m) in v["spans"].as_array().unwrap().iter().zip(monitors) {
        // The window holds the monitors' last cycles, and their node.
        let at_mid = m["vertical_peak_to_peak"].as_f64().unwrap();
        assert!(e["vertical_peak_to_peak"].as_f64().unwrap() >= at_mid);
    }
    // Support reactions: the file's histories give the JSON's extremes.
    let supports = v["supports"].as_array().unwrap();
    assert_eq!(supports.len(), 4);
    assert_eq!(record.support_reaction.len(), 4);
    for (j, r) in supports.iter().zip(&record.support_reaction) {
        assert_eq!(r.len(), record.time.len());
        let largest = r
            .iter()
            .map(|x| x.iter().map(|c| c * c).sum::<f64>().sqrt());
        let largest = largest.fold(0.0, f64::max);
        let max = j["max_magnitude"].as_f64().unwrap();
        assert!((largest - max).abs() <= 1e-12 * max, "{largest} vs {max}");
        for c in 0..3 {
            let lo = r.iter().map(|x| x[c]).fold(f64::INFINITY, f64::min);
            assert!((lo - j["min"][c].as_f64().unwrap()).abs() <= 1e-12 * max);
        }
        assert_eq!(j["static_reaction"].as_array().unwrap().len(), 3);
        // Settled: the same extremes over the samples from `from` on.
        let settled = &j["settled"];
        let from = settled["from"].as_f64().unwrap();
        let largest = record
            .time
            .iter()
            .zip(r)
            .filter(|(&t, _)| t >= from)
            .map(|(_, x)| x.iter().map(|c| c * c).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        let settled_max = settled["max_magnitude"].as_f64().unwrap();
        assert!(
            (largest - settled_max).abs() <= 1e-12 * max,
            "{largest} vs {settled_max}"
        );
        assert!(settled_max <= max);
    }
    // The settled window is the last 5 cycles of the monitor with the
    // largest vertical peak-to-peak (5 / frequency before the end).
    let dominant = monitors
        .iter()
        .max_by(|a, b| {
            let p2p = |m: &serde_json::Value| m["vertical_peak_to_peak"].as_f64().unwrap();
            p2p(a).total_cmp(&p2p(b))
        })
        .unwrap();
    let from = supports[0]["settled"]["from"].as_f64().unwrap();
    let expected = 60.0 - 5.0 / dominant["frequency"].as_f64().unwrap();
    assert!((from - expected).abs() < 1e-9, "{from} vs {expected}");
    assert_eq!(supports[1]["kind"], "suspension");
    assert_eq!(supports[3]["index"], 4);
    // CSV: complete files, one row per sample.
    let rows = std::fs::read_to_string(csv.join("monitors.csv")).unwrap();
    assert_eq!(rows.lines().count(), record.time.len() + 1);
    assert!(
        rows.starts_with("t_s,span1_horizontal_m,"),
        "{}",
        &rows[..80]
    );
    assert!(rows
        .lines()
        .next()
        .unwrap()
        .ends_with(",quarter_2_horizontal_m,quarter_2_vertical_m"));
    let reactions = std::fs::read_to_string(csv.join("support_reactions.csv")).unwrap();
    assert_eq!(reactions.lines().count(), record.time.len() + 1);
    assert!(reactions
        .lines()
        .next()
        .unwrap()
        .ends_with(",support4_Rx_N,support4_Ry_N,support4_Rz_N"));
    let last = last_row(&reactions);
    assert_eq!(last.len(), 1 + 3 * 4);
    assert_eq!(last[12], record.support_reaction[3].last().unwrap()[2]);
    let tension = std::fs::read_to_string(csv.join("span_tension.csv")).unwrap();
    let last = last_row(&tension);
    // Real readers (skipped without h5py/meshio unless GALLOP_REQUIRE_PYTHON=1).
    if !cli_common::python_ready(&["h5py", "meshio"]) {
        return;
    }
    let summary = serde_json::json!({
        "title": v["title"],
        "complete": true,
        "nodes": record.nodes,
        "spans": 3,
        "supports": 4,
        "steps": record.time.len(),
        "final_time": 60.0,
        "modes": 20,
        "span_added_tension": [{"step": record.time.len() - 1, "values": &last[1..]}],
        "monitors": record.monitors.iter().map(|m| serde_json::json!({"label": m.label})).collect::<Vec<_>>(),
        "xdmf": true,
        "run_summary": v,
    });
    let json = dir.join("summary.json");
    std::fs::write(&json, summary.to_string()).unwrap();
    let out = Command::new("python3")
        .args(["tests/python/check_results.py", s(&h5), s(&json)])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Recomputes the span envelopes of the JSON summary `v` of a run of `case`
/// from its result file `h5` (samples at `time`): per span, over the nodes
/// strictly inside it (in two elements of that span), the largest up, down,
/// downwind and upwind displacement over the whole run, and over the samples
/// from `envelope_from` on the largest peak-to-peaks, where they are from
/// the span's left support, and the runs of nodes above half the largest.
/// The displacements are the same numbers, so the extremes agree to 1e-12.
fn check_envelopes(v: &serde_json::Value, h5: &Path, case: &Path, time: &[f64]) {
    let file = hdf5_pure::File::open(h5).unwrap();
    let ints = |name: &str| file.dataset(name).unwrap().read_i64().unwrap();
    let (elements, element_span) = (ints("mesh/elements"), ints("mesh/element_span"));
    let x: Vec<f64> = (file.dataset("mesh/nodes").unwrap().read_f64().unwrap())
        .chunks(3)
        .map(|p| p[0])
        .collect();
    let field = read_field_steps(h5, "displacement", 0, time.len()).unwrap();
    let from = v["envelope_from"].as_f64().unwrap();
    assert!(from > 0.0 && from < time[time.len() - 1], "{from}");
    let supports = gallop::model::Section::from_file(case).unwrap().supports;
    let spans = v["spans"].as_array().unwrap();
    assert_eq!(spans.len(), supports.len() - 1);
    for (j, e) in spans.iter().enumerate() {
        assert_eq!(e["span"], j + 1);
        let mut degree = vec![0; x.len()];
        for (pair, &span) in elements.chunks(2).zip(&element_span) {
            if span as usize == j {
                pair.iter().for_each(|&k| degree[k as usize] += 1);
            }
        }
        let inside: Vec<usize> = (0..x.len()).filter(|&k| degree[k] == 2).collect();
        let over = |steps: &[&Vec<[f64; 3]>], c: usize, sign: f64| {
            let values = steps
                .iter()
                .flat_map(|f| inside.iter().map(move |&k| sign * f[k][c]));
            values.fold(0.0, f64::max)
        };
        let all: Vec<&Vec<[f64; 3]>> = field.iter().collect();
        let close = |key: &str, expected: f64| {
            let got = e[key].as_f64().unwrap();
            assert!(
                (got - expected).abs() <= 1e-12 * expected.max(1e-3),
                "span {}: {key} {got} vs {expected}",
                j + 1
            );
        };
        close("max_up", over(&all, 2, 1.0));
        close("max_down", over(&all, 2, -1.0));
        close("max_downwind", over(&all, 1, 1.0));
        close("max_upwind", over(&all, 1, -1.0));
        let window: Vec<&Vec<[f64; 3]>> = (time.iter().zip(&field))
            .filter(|(t, _)| **t >= from)
            .map(|(_, f)| f)
            .collect();
        for (c, name) in [(2, "vertical"), (1, "horizontal")] {
            let p2p: Vec<f64> = (inside.iter())
                .map(|&k| {
                    let d = window.iter().map(|f| f[k][c]);
                    d.clone().fold(f64::MIN, f64::max) - d.fold(f64::MAX, f64::min)
                })
                .collect();
            let (i, largest) =
                (p2p.iter().copied().enumerate())
                    .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
            close(&format!("{name}_peak_to_peak"), largest);
            close(&format!("{name}_at"), x[inside[i]] - supports[j].x);
            if c == 2 {
                let above: Vec<bool> = p2p.iter().map(|&p| p > 0.5 * largest).collect();
                let runs = (0..above.len()).filter(|&i| above[i] && (i == 0 || !above[i - 1]));
                assert_eq!(e["loops"], runs.count(), "span {}", j + 1);
            }
        }
    }
}

#[test]
fn a_diverging_run_stops_and_marks_its_files_incomplete() {
    let (dir, path) = diverging_case("diverge");
    let h5 = dir.join("results.h5");
    let csv = dir.join("csv");
    let (code, stderr) = run_to(&path, &h5, &csv);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.contains("diverged at t =") && stderr.contains("divergence_limit"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"));
    let record = read_transient(&h5).unwrap();
    assert!(!record.complete, "file must say incomplete");
    assert!(record.time.len() > 1 && record.last_time < 60.0);
    assert!(!csv.join("monitors.csv").exists());
    assert!(csv.join("monitors.incomplete.csv").exists());
    // Stopped before the envelopes' last window: no peak-to-peaks, only the
    // largest displacements up to the stop, finite.
    let (_, stdout, _) = gallop(&["run", s(&path), "--json", "--quiet"]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(v["time"].as_f64().unwrap() < v["envelope_from"].as_f64().unwrap());
    for e in v["spans"].as_array().unwrap() {
        assert!(e.get("vertical_peak_to_peak").is_none() && e.get("loops").is_none());
        let up = e["max_up"].as_f64().unwrap();
        assert!(up.is_finite() && up > 0.0 && up <= 0.08, "{up}");
    }
    let (_, table, _) = gallop(&["run", s(&path), "--quiet"]);
    assert!(
        table.contains("the run stopped before its last window"),
        "{table}"
    );
}

#[test]
fn rk4_beyond_its_limit_is_refused_with_the_limit() {
    let (_, path) = case("rk4", |t| {
        t.replace("scheme = \"newmark\"", "scheme = \"rk4\"")
            .replace("dt = 0.02 ", "dt = 0.5 ")
    });
    let (code, _, stderr) = gallop(&["run", s(&path)]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("stability limit") && stderr.contains("use dt <="),
        "{stderr}"
    );
}

/// Newmark is stable at any step, but at 0.5 s the shipped case's
/// galloping mode (0.42 Hz) gets 4.8 steps per period and its measured
/// frequency came out 15× too low: a step longer than a tenth of the
/// period of the highest computed mode is refused, naming the key, the
/// mode and the largest step accepted. 0.1 s passes.
#[test]
fn a_step_too_coarse_for_the_modes_is_refused() {
    for scheme in ["newmark", "hht"] {
        let (_, path) = case(&format!("coarse-{scheme}"), |t| {
            t.replace("scheme = \"newmark\"", &format!("scheme = \"{scheme}\""))
                .replace("dt = 0.02 ", "dt = 0.5 ")
        });
        let (code, stdout, stderr) = gallop(&["run", s(&path)]);
        assert_eq!(code, 2, "{stderr}");
        assert!(stdout.is_empty(), "{stdout}");
        assert!(
            stderr.contains("solver.dt")
                && stderr.contains("steps per period of mode 20")
                && stderr.contains("use dt <="),
            "{stderr}"
        );
    }
    let (_, path) = case("fine-enough", |t| t.replace("dt = 0.02 ", "dt = 0.1 "));
    let (code, _, stderr) = gallop(&["run", s(&path)]);
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn missing_tables_are_named() {
    let (_, path) = case("nosolver", |t| {
        t.split("[solver]").next().unwrap().to_string()
    });
    let (code, _, stderr) = gallop(&["run", s(&path)]);
    assert_eq!(code, 2);
    assert!(stderr.contains("`solver`"), "{stderr}");
    let (_, path) = case("nowind", |t| t.replace("[wind]", "[unused]"));
    let (code, _, stderr) = gallop(&["run", s(&path)]);
    assert_eq!(code, 2);
    assert!(stderr.contains("unused"), "{stderr}");
}

#[test]
fn unwritable_output_is_refused_before_any_work() {
    let (_, path) = case("unwritable", |t| t);
    let (code, _, stderr) = gallop(&["run", s(&path), "--out", "/nonexistent/dir/results.h5"]);
    // An output path to fix: exit 2 (the one rule, README "Commands").
    assert_eq!(code, 2);
    assert!(stderr.contains("/nonexistent/dir/results.h5"), "{stderr}");
    assert!(!Path::new("/nonexistent/dir").exists());
}

#[test]
fn modes_file_and_plots_from_files() {
    let (dir, path) = case("modes", |t| t);
    let h5 = dir.join("modes.h5");
    let (code, _, stderr) = gallop(&["modes", s(&path), "--count", "6", "--out", s(&h5)]);
    assert_eq!(code, 0, "{stderr}");
    let record = gallop::output::read_modes(&h5).unwrap();
    assert_eq!(record.modes.omega.len(), 6);
    assert!(record.modes.omega.windows(2).all(|w| w[0] <= w[1]));
    let png = dir.join("modes.png");
    let (code, _, stderr) = gallop(&["plot", s(&h5), "--what", "modes", "--out", s(&png)]);
    assert_eq!(code, 0, "{stderr}");
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);
    let (code, _, stderr) = gallop(&["plot", s(&h5), "--what", "orbits", "--out", s(&png)]);
    assert_eq!(code, 2);
    assert!(stderr.contains("unknown plot"), "{stderr}");
}

/// A result never replaces the case it comes from, and an unusable `--csv`
/// is refused before an earlier result at `--out` is touched.
#[test]
fn outputs_replace_neither_the_case_nor_an_earlier_result() {
    let (dir, path) = case("overwrite", |t| {
        t.replace("duration = 60.0", "duration = 2.0")
    });
    let text = std::fs::read_to_string(&path).unwrap();
    let (code, _, stderr) = gallop(&["run", s(&path), "--out", s(&path), "--quiet"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("is the input file"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
    let h5 = dir.join("results.h5");
    let (code, _, stderr) = gallop(&["run", s(&path), "--out", s(&h5), "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    let before = std::fs::read(&h5).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let (code, stderr) = run_to(&path, &h5, &file);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("--csv") && stderr.contains("not a folder"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read(&h5).unwrap(),
        before,
        "the earlier result stays"
    );
}

/// A failed run into folders an earlier run wrote leaves none of that run's
/// files beside its own incomplete ones (they would pass for its results),
/// and a finished run removes an earlier run's incomplete CSVs.
#[test]
fn a_failed_run_leaves_no_earlier_result_beside_its_own() {
    let (dir, good) = case("stale-good", |t| {
        t.replace("duration = 60.0", "duration = 4.0")
    });
    let (_, bad) = diverging_case("stale-bad");
    let (csv, plots) = (dir.join("csv"), dir.join("plots"));
    let run = |case: &Path| {
        gallop(&[
            "run",
            s(case),
            "--csv",
            s(&csv),
            "--plot",
            s(&plots),
            "--quiet",
        ])
        .0
    };
    assert_eq!(run(&good), 0);
    assert!(csv.join("monitors.csv").exists() && plots.join("envelope.png").exists());
    assert!(!plots.join(".gallop-plot-source.h5").exists());
    assert_eq!(run(&bad), 1);
    assert!(csv.join("monitors.incomplete.csv").exists());
    assert!(!csv.join("monitors.csv").exists());
    for name in ["orbit.png", "history.png", "envelope.png"] {
        assert!(!plots.join(name).exists(), "{name}");
    }
    // Without --out the results behind the plots are temporary: a failed
    // run leaves none in the plot folder either.
    let left: Vec<_> = std::fs::read_dir(&plots)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".h5") || n.ends_with(".xdmf"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    assert_eq!(run(&good), 0);
    assert!(csv.join("monitors.csv").exists());
    assert!(!csv.join("monitors.incomplete.csv").exists());
}

/// `conductor.rated_strength`: the summary gives the largest tension as a
/// share of it, and every span above it is warned about.
#[test]
fn tension_above_the_rated_strength_is_warned_about() {
    let (_, path) = case("rts", |t| {
        t.replace("duration = 60.0", "duration = 2.0")
            .replace("rated_strength = 180000.0", "rated_strength = 30000.0")
    });
    let (code, stdout, stderr) = gallop(&["run", s(&path), "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("% of the rated strength 30000 N"),
        "{stdout}"
    );
    let (code, stdout, stderr) = gallop(&["run", s(&path), "--json"]);
    assert_eq!(code, 0);
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let ratio = json["max_tension_ratio"].as_f64().unwrap();
    let expected = json["max_tension"].as_f64().unwrap() / 30000.0;
    assert!((ratio - expected).abs() < 1e-12 && ratio > 1.0, "{ratio}");
    // A warning for exactly the spans above it (the iced middle span is).
    let per_span = json["max_tension_per_span"].as_array().unwrap();
    assert!(per_span[1].as_f64().unwrap() > 30000.0);
    for (j, t) in per_span.iter().enumerate() {
        let warned = stderr.contains(&format!(
            "span {}: the largest tension of the run {:.1} N exceeds the rated strength 30000 N",
            j + 1,
            t.as_f64().unwrap()
        ));
        assert_eq!(
            warned,
            t.as_f64().unwrap() > 30000.0,
            "span {}: {stderr}",
            j + 1
        );
    }
}

/// `gallop plot` on a run that stopped early draws what was written and
/// says so; a span the file does not have is refused.
#[test]
fn plots_of_an_unfinished_run_are_flagged_and_spans_checked() {
    let (dir, path) = diverging_case("plot-flags");
    let h5 = dir.join("results.h5");
    let (code, _, _) = gallop(&["run", s(&path), "--out", s(&h5), "--quiet"]);
    assert_eq!(code, 1);
    let png = dir.join("orbit.png");
    let (code, _, stderr) = gallop(&["plot", s(&h5), "--what", "orbit", "--out", s(&png)]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("warning") && stderr.contains("is not a finished run"),
        "{stderr}"
    );
    assert!(png.exists());
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("partial"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let (code, _, stderr) = gallop(&[
        "plot",
        s(&h5),
        "--what",
        "history",
        "--span",
        "4",
        "--out",
        s(&png),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("--span 4") && stderr.contains("has 3 spans"),
        "{stderr}"
    );
}

/// An initial displacement at or beyond the divergence limit (by default a
/// quarter of the shortest span) is refused before any step, by name, and no
/// result file is left (below it the run starts: the test above).
#[test]
fn an_initial_amplitude_beyond_the_divergence_limit_is_refused() {
    let (dir, path) = case("huge-amplitude", |t| {
        t.replace("amplitude = 0.05", "amplitude = 1e6")
    });
    assert!(std::fs::read_to_string(&path)
        .unwrap()
        .contains("amplitude = 1e6"));
    let h5 = dir.join("results.h5");
    let (code, stderr) = run_to(&path, &h5, &dir.join("csv"));
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("initial.amplitude") && stderr.contains("divergence limit"),
        "{stderr}"
    );
    assert!(!h5.exists());
    let (_, path) = diverging_case("amplitude-at-limit");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, text.replace("amplitude = 0.05", "amplitude = 0.08")).unwrap();
    let (code, stderr) = run_to(&path, &h5, &dir.join("csv"));
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("0.08 m is not below"), "{stderr}");
}

/// `--meshio` writes the per-step copy beside the results file (its whole
/// per-step datasets are what `meshio.xdmf.TimeSeriesReader` reads; the
/// Python check in tests/output_python.rs reads such a copy), with as many
/// steps as the results file; without a results file to copy it is a usage
/// error (exit 2) before any work.
#[test]
fn meshio_copy_is_written_beside_the_results_on_request() {
    let (dir, path) = case("meshio", |t| {
        t.replace("duration = 60.0", "duration = 10.0")
    });
    let h5 = dir.join("r.h5");
    let (code, stdout, stderr) = gallop(&["run", s(&path), "--out", s(&h5), "--meshio", "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    let (series, sidecar) = (dir.join("r.meshio.h5"), dir.join("r.meshio.xdmf"));
    assert!(stdout.contains("r.meshio.h5"), "{stdout}");
    let steps = read_transient(&h5).unwrap().time.len();
    let xdmf = std::fs::read_to_string(&sidecar).unwrap();
    assert_eq!(xdmf.matches("<Time ").count(), steps, "{xdmf}");
    assert!(series.metadata().unwrap().len() > 0);

    let (code, _, stderr) = gallop(&["run", s(&path), "--meshio", "--quiet"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--meshio"), "{stderr}");
}
