//! The result files of `gallop run` in the nonlinear geometry (issue 22,
//! "Tension outputs … appear in the table, `--json`, CSV and HDF5"): the
//! HDF5 file read back gives the JSON summary's figures (element tensions,
//! slack, monitor extremes, support reactions), the CSV files the same
//! histories, the plots are drawn, the orbit metrics and the settled
//! reaction window are reported as in a linear run; a bad output path
//! fails before any work, leaving no file.

mod cli_common;

use cli_common::gallop;
use gallop::output::{read_tension_steps, read_transient};
use std::path::{Path, PathBuf};

/// The reference span of issue 22 at 100 elements, nonlinear Newmark at
/// dt 0.01 s for 30 s, from 0.05 m/s · sin(πx/l) in-plane (small: a few
/// centimetres), undamped.
fn case_text() -> String {
    include_str!("reference/span-300m.toml")
        .replace("elements_per_span = 200", "elements_per_span = 100")
        + "[solver]\ngeometry = \"nonlinear\"\ndt = 0.01\nduration = 30.0\n\
           [initial]\nkind = \"velocity\"\namplitude = 0.05\n"
}

/// An empty scratch folder `name` with the case written in it.
fn scratch(name: &str, text: &str) -> (PathBuf, PathBuf) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("nonlinear_files")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Goal: `--out`, `--csv` and `--plot` on a nonlinear run write what the
/// JSON reports: per span the largest and least element tension and the
/// slack element-steps are those of `/transient/tension`; each monitor's
/// extremes those of `/transient/monitors/displacement`; each support's
/// largest |R| that of `/transient/support_reaction`; the file's
/// `/transient/summary` is the printed JSON. At this small amplitude the
/// monitor's orbit metrics are the linear geometry's run's (issue 22
/// validation 1: frequency within 0.3 %; the vertical peak-to-peak of this
/// modulated signal within 2 %), and the settled window is reported.
#[test]
fn result_files_read_back_as_the_json() {
    let (dir, path) = scratch("files", &case_text());
    let (h5, csv, plots) = (dir.join("run.h5"), dir.join("csv"), dir.join("plots"));
    let (code, out, err) = gallop(&[
        "run",
        s(&path),
        "--json",
        "--out",
        s(&h5),
        "--csv",
        s(&csv),
        "--plot",
        s(&plots),
    ]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(json["steps"], 3000);

    let record = read_transient(&h5).unwrap();
    assert!(record.complete, "{}", record.status);
    assert_eq!(record.time.len(), 3001);
    let tension = read_tension_steps(&h5, 0, record.time.len()).unwrap();
    assert_eq!(tension.len(), 3001);
    assert_eq!(tension[0].len(), 100);
    let all = tension.iter().flatten().copied();
    let (max, min) = all.fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), t| {
        (a.max(t), b.min(t))
    });
    let span = &json["spans"][0];
    assert_eq!(span["max_tension"].as_f64().unwrap(), max);
    assert_eq!(span["min_tension"].as_f64().unwrap(), min);
    let slack = tension.iter().flatten().filter(|&&t| t == 0.0).count();
    assert_eq!(span["slack"].as_u64().unwrap() as usize, slack);
    assert!(min > 24_000.0 && max < 26_000.0, "{min} … {max}");

    let monitor = &json["monitors"][0];
    let z = &record.monitors[0].displacement[2];
    let largest = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let least = z.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(monitor["vertical_max"].as_f64().unwrap(), largest);
    assert_eq!(monitor["vertical_min"].as_f64().unwrap(), least);
    // The linear geometry's run of the same case: its orbit metrics.
    let linear = case_text().replace("\"nonlinear\"", "\"linear\"");
    let (_, linear) = scratch("linear", &linear);
    let (code, out, err) = gallop(&["run", s(&linear), "--json"]);
    assert_eq!(code, 0, "{err}");
    let linear: serde_json::Value = serde_json::from_str(&out).unwrap();
    let orbit = |v: &serde_json::Value, key: &str| v[key].as_f64().unwrap();
    let reference = &linear["monitors"][0];
    let (f, f_linear) = (orbit(monitor, "frequency"), orbit(reference, "frequency"));
    eprintln!("orbit frequency {f} Hz, linear {f_linear} Hz");
    assert!((f / f_linear - 1.0).abs() < 3e-3);
    let p2p = orbit(monitor, "vertical_peak_to_peak");
    let p2p_linear = orbit(reference, "vertical_peak_to_peak");
    eprintln!("vertical peak-to-peak {p2p} m, linear {p2p_linear} m");
    assert!((p2p / p2p_linear - 1.0).abs() < 0.02);
    assert!(p2p <= largest - least + 1e-15);
    assert_eq!(monitor["state"], reference["state"]);

    let supports = json["supports"].as_array().unwrap();
    assert_eq!(record.support_reaction.len(), supports.len());
    for (j, r) in supports.iter().zip(&record.support_reaction) {
        let largest = (r.iter())
            .map(|x| x.iter().map(|c| c * c).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        assert_eq!(j["max_magnitude"].as_f64().unwrap(), largest);
        let settled = &j["settled"];
        assert!(settled["from"].as_f64().unwrap() > 0.0, "{settled}");
        assert!(settled["max_magnitude"].as_f64().unwrap() <= largest);
    }

    // The sidecar shows each element's tension at every step, a hyperslab
    // of /transient/tension (issue 22 § Tension outputs).
    let sidecar = std::fs::read_to_string(dir.join("run.xdmf")).unwrap();
    assert_eq!(sidecar.matches(r#"Attribute Name="tension""#).count(), 3001);
    let last = format!(
        "run.h5:/transient/tension|{}:1:100:{}",
        3000 * 100,
        3001 * 100
    );
    assert!(sidecar.contains(&last), "no {last}");

    let file = hdf5_pure::File::open(&h5).unwrap();
    let summary = file.group("transient/summary").unwrap().attrs().unwrap();
    let text = summary.get("json").and_then(|a| a.as_str()).unwrap();
    let stored: serde_json::Value = serde_json::from_str(text).unwrap();
    assert_eq!(stored, json);

    let monitors = std::fs::read_to_string(csv.join("monitors.csv")).unwrap();
    let rows: Vec<&str> = monitors.lines().collect();
    assert_eq!(rows.len(), 3002);
    let last: Vec<f64> = rows[3001].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(last[0], 30.0);
    assert_eq!(last[2], *z.last().unwrap());
    for name in ["span_tension.csv", "support_reactions.csv"] {
        assert_eq!(
            std::fs::read_to_string(csv.join(name))
                .unwrap()
                .lines()
                .count(),
            3002
        );
    }
    for name in ["orbit.png", "history.png", "envelope.png"] {
        assert!(plots.join(name).is_file(), "{name}");
    }
}

/// Goal: an output path that cannot be written (its folder is a file)
/// exits 2 before the run, naming it, and leaves no result file or
/// temporary beside it.
#[test]
fn a_bad_output_path_leaves_no_file() {
    let (dir, path) = scratch("bad", &case_text());
    let blocker = dir.join("not-a-folder");
    std::fs::write(&blocker, "").unwrap();
    let h5 = blocker.join("run.h5");
    let (code, _, err) = gallop(&["run", s(&path), "--out", s(&h5)]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("not-a-folder") && !err.contains("panicked"),
        "{err}"
    );
    let mut left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    left.sort();
    assert_eq!(left, ["case.toml", "not-a-folder"]);
}

/// Goal: a release that goes slack (the shipped 300 m Drake span lifted
/// 1.3 m, a fifth of its sag, as in `tests/nonlinear_run.rs`) writes its
/// zero tensions: the file's count of zero element tensions is the JSON's
/// slack count (more than none), its least tension exactly 0, and the
/// CSV's added tension of the span dips below the static value.
#[test]
fn slack_reads_back_from_the_file() {
    let text = format!(
        "{}[damping]\nratio = 0.0\n[solver]\ngeometry = \"nonlinear\"\ndt = 0.005\n\
         duration = 20.0\n[initial]\nkind = \"perturbation\"\namplitude = 1.3\n",
        include_str!("../meshes/single-span-300m.toml")
    );
    let (dir, path) = scratch("slack", &text);
    let (h5, csv) = (dir.join("run.h5"), dir.join("csv"));
    let (code, out, err) = gallop(&["run", s(&path), "--json", "--out", s(&h5), "--csv", s(&csv)]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let span = &json["spans"][0];
    let tension = read_tension_steps(&h5, 0, 4001).unwrap();
    assert_eq!(tension.len(), 4001);
    let slack = tension.iter().flatten().filter(|&&t| t == 0.0).count();
    assert!(slack > 0);
    assert_eq!(span["slack"].as_u64().unwrap() as usize, slack);
    assert_eq!(span["min_tension"].as_f64().unwrap(), 0.0);
    assert!(tension.iter().flatten().all(|&t| t >= 0.0));
    let rows = std::fs::read_to_string(csv.join("span_tension.csv")).unwrap();
    let least = (rows.lines().skip(1))
        .map(|r| r.split(',').nth(1).unwrap().parse::<f64>().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert!(least < 0.0, "{least}");
    // Its tension columns: per sample the span's largest and least element
    // tension and slack elements, whose extremes and sum are the JSON's.
    let mut lines = rows.lines();
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        "t_s,span1_h_N,span1_max_tension_N,span1_min_tension_N,span1_slack_elements"
    );
    let columns: Vec<Vec<f64>> = lines
        .map(|r| r.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(columns.len(), 4001);
    let column = |k: usize| columns.iter().map(move |row| row[k]);
    let largest = column(2).fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(largest, span["max_tension"].as_f64().unwrap());
    assert_eq!(column(3).fold(f64::INFINITY, f64::min), 0.0);
    let slack_sum: f64 = column(4).sum();
    assert_eq!(slack_sum as usize, slack);
    for (row, step) in columns.iter().zip(&tension) {
        let (max, min) = step
            .iter()
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), &t| {
                (a.max(t), b.min(t))
            });
        assert_eq!((row[2], row[3]), (max, min));
    }
}

/// Goal: a nonlinear run that fails (2 m up on the shipped 300 m Drake
/// span: it falls slack and snaps taut, and Newton cannot follow at
/// dt 0.01 s, as in `tests/nonlinear_run.rs`) exits 1 and leaves no file
/// that passes for a finished run: the result file says incomplete with
/// the steps before the failure, the CSV files carry the `.incomplete.csv`
/// names.
#[test]
fn a_failed_run_marks_its_files_incomplete() {
    let text = format!(
        "{}[damping]\nratio = 0.0\n[solver]\ngeometry = \"nonlinear\"\ndt = 0.01\n\
         duration = 2.0\n[initial]\nkind = \"perturbation\"\namplitude = 2.0\n",
        include_str!("../meshes/single-span-300m.toml")
    );
    let (dir, path) = scratch("failed", &text);
    let (h5, csv) = (dir.join("run.h5"), dir.join("csv"));
    let (code, out, err) = gallop(&["run", s(&path), "--out", s(&h5), "--csv", s(&csv)]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("reduce dt") && !err.contains("panicked"),
        "{err}"
    );
    assert!(!out.contains("NaN"), "{out}");
    let record = read_transient(&h5).unwrap();
    assert!(!record.complete, "the file must say incomplete");
    assert!(
        record.time.len() > 1 && record.last_time < 2.0,
        "{}",
        record.last_time
    );
    for name in ["monitors", "span_tension", "support_reactions"] {
        assert!(
            csv.join(format!("{name}.incomplete.csv")).is_file(),
            "{name}"
        );
        assert!(!csv.join(format!("{name}.csv")).exists(), "{name}");
    }
}
