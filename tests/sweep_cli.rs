//! `gallop sweep` and `gallop merge` end to end on a shortened copy of the
//! shipped three-span case: rows equal the single runs they stand for, the
//! table does not depend on the thread count, shards merged equal the whole
//! sweep, failing cases are rows, heat maps are drawn, h5py reads the HDF5
//! table, and bad input exits 2.

use std::path::{Path, PathBuf};
use std::process::Command;

mod cli_common;
use cli_common::{gallop, three_span_case};

/// The shipped three-span case at 30 elements per span and 40 s of
/// simulated time, edited by `edit`, in a scratch folder.
fn case(name: &str, edit: impl Fn(String) -> String) -> (PathBuf, PathBuf) {
    three_span_case("sweep_cli", name, |t| {
        edit(
            t.replace("duration = 300.0", "duration = 40.0")
                .replace("elements_per_span = 100", "elements_per_span = 30"),
        )
    })
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn sweep(args: &[&str]) -> String {
    let (code, _, stderr) = gallop(&[&["sweep", "--quiet"], args].concat());
    assert_eq!(code, 0, "{stderr}");
    stderr
}

/// Rows of a CSV table (comment lines dropped), split into fields.
fn rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn field<'a>(header: &[String], row: &'a [String], name: &str) -> &'a str {
    let j = header.iter().position(|h| h == name).unwrap();
    &row[j]
}

#[test]
fn rows_are_the_single_runs_and_threads_change_no_byte() {
    let (dir, path) = case("threads", |t| t);
    let (one, two) = (dir.join("one.csv"), dir.join("two.csv"));
    let grid = ["--wind", "10:14:2", "--theta", "0:20:20"];
    sweep(&[&[s(&path), "--threads", "1", "--out", s(&one)], &grid[..]].concat());
    let stderr = sweep(&[&[s(&path), "--threads", "2", "--out", s(&two)], &grid[..]].concat());
    assert!(stderr.contains("on 2 threads"), "{stderr}");
    let (a, b) = (std::fs::read(&one).unwrap(), std::fs::read(&two).unwrap());
    assert_eq!(a, b, "the table depends on the thread count");

    let (header, table) = rows(&one);
    assert_eq!(table.len(), 6);
    for (i, row) in table.iter().enumerate() {
        assert_eq!(field(&header, row, "case"), i.to_string());
        assert_eq!(field(&header, row, "status"), "ok", "{row:?}");
    }
    // Case 4 is U = 14 m/s, θ = 0 (the last axis varies fastest): the same
    // numbers as `gallop run` of that case, to the last bit.
    let row = &table[4];
    assert_eq!(field(&header, row, "wind_speed_m_s"), "14.0");
    assert_eq!(field(&header, row, "ice_angle_deg"), "0.0");
    let (_, single) = case("threads-single", |t| {
        t.replace("speed = 15.0", "speed = 14.0")
            .replace("angle_deg = 10.0", "angle_deg = 0.0")
    });
    let (code, stdout, stderr) = gallop(&["run", s(&single), "--json", "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let largest = v["monitors"]
        .as_array()
        .unwrap()
        .iter()
        .max_by(|a, b| {
            let p = |m: &serde_json::Value| m["vertical_peak_to_peak"].as_f64().unwrap();
            p(a).total_cmp(&p(b))
        })
        .unwrap();
    let number = |name: &str| field(&header, row, name).parse::<f64>().unwrap();
    assert_eq!(number("span"), largest["span"].as_f64().unwrap());
    assert_eq!(
        number("vertical_peak_to_peak_m"),
        largest["vertical_peak_to_peak"].as_f64().unwrap()
    );
    assert_eq!(
        number("growth_rate_1_s"),
        largest["growth_rate"].as_f64().unwrap()
    );
    let envelope = v["spans"]
        .as_array()
        .unwrap()
        .iter()
        .max_by(|a, b| {
            let p = |e: &serde_json::Value| e["vertical_peak_to_peak"].as_f64().unwrap();
            p(a).total_cmp(&p(b))
        })
        .unwrap();
    assert_eq!(number("envelope_span"), envelope["span"].as_f64().unwrap());
    assert_eq!(
        number("envelope_vertical_peak_to_peak_m"),
        envelope["vertical_peak_to_peak"].as_f64().unwrap()
    );
    assert_eq!(
        number("envelope_loops"),
        envelope["loops"].as_f64().unwrap()
    );
    assert_eq!(number("max_tension_n"), v["max_tension"].as_f64().unwrap());
    assert_eq!(number("steps"), v["steps"].as_f64().unwrap());
    // Whole-number columns are written as integers (`2`, not `2.0`).
    for name in ["span", "envelope_span", "envelope_loops", "steps"] {
        let text = field(&header, row, name);
        assert!(text.parse::<u64>().is_ok(), "{name} = {text:?}");
    }
}

#[test]
fn shards_merged_equal_the_whole_sweep() {
    let (dir, path) = case("shards", |t| t);
    let grid = ["--wind", "8:16:4", "--beta", "-10:10:10"];
    let whole = dir.join("whole.csv");
    sweep(&[&[s(&path), "--out", s(&whole)], &grid[..]].concat());
    // Shards in both formats; merged into CSV and into HDF5.
    let shards: Vec<PathBuf> = (1..=3)
        .map(|k| dir.join(format!("shard{k}.{}", if k == 2 { "h5" } else { "csv" })))
        .collect();
    for (k, shard) in shards.iter().enumerate() {
        let spec = format!("{}/3", k + 1);
        sweep(&[&[s(&path), "--shard", &spec, "--out", s(shard)], &grid[..]].concat());
    }
    let (_, first) = rows(&shards[0]);
    assert_eq!(first.len(), 3, "shard 1/3 of 9 cases");
    let merged = dir.join("merged.csv");
    let mut args = vec!["merge"];
    args.extend(shards.iter().rev().map(|p| s(p)));
    args.extend(["--out", s(&merged)]);
    let (code, _, stderr) = gallop(&args);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        std::fs::read_to_string(&merged).unwrap(),
        std::fs::read_to_string(&whole).unwrap()
    );
    // Through HDF5 and back: the same table.
    let merged_h5 = dir.join("merged.h5");
    let again = dir.join("again.csv");
    let shard_args: Vec<&str> = shards.iter().map(|p| s(p)).collect();
    for (out, inputs) in [
        (&merged_h5, shard_args.clone()),
        (&again, vec![s(&merged_h5)]),
    ] {
        let (code, _, stderr) = gallop(&[&["merge"], &inputs[..], &["--out", s(out)]].concat());
        assert_eq!(code, 0, "{stderr}");
    }
    assert_eq!(
        std::fs::read_to_string(&again).unwrap(),
        std::fs::read_to_string(&whole).unwrap()
    );
    // A missing shard is refused, naming the cases.
    let (code, _, stderr) = gallop(&["merge", s(&shards[0]), s(&shards[2]), "--out", s(&again)]);
    assert_eq!(code, 2);
    assert!(stderr.contains("a shard is missing"), "{stderr}");
    // So are a file that is not a table and one that is not there.
    let junk = dir.join("junk.csv");
    std::fs::write(&junk, "a,b\n1,2\n").unwrap();
    for bad in [&junk, &dir.join("absent.csv")] {
        let (code, _, stderr) = gallop(&["merge", s(bad), "--out", s(&again)]);
        assert_eq!(code, 2, "{stderr}");
        assert!(stderr.contains(s(bad)), "{stderr}");
    }
    // So is a shard of another sweep.
    let other = dir.join("other.csv");
    sweep(&[
        s(&path),
        "--wind",
        "8:16:4",
        "--shard",
        "2/3",
        "--out",
        s(&other),
    ]);
    let (code, _, stderr) = gallop(&["merge", s(&shards[0]), s(&other), "--out", s(&again)]);
    assert_eq!(code, 2);
    assert!(stderr.contains("is not a shard of the sweep"), "{stderr}");
    check_with_h5py(&merged_h5, &whole);
}

#[test]
fn failing_cases_are_rows_with_their_reason() {
    // Over 120 s a 0.2 m divergence limit stops the galloping at 16 m/s
    // (0.56 m peak to peak without it) but not the decay at 6 m/s; a damping
    // ratio of 1.005 is refused by the case check; the heavily damped cases
    // (0.505) decay to round-off and must still converge.
    let (dir, path) = case("failures", |t| {
        t.replace("duration = 40.0", "duration = 120.0").replace(
            "output_every = 5",
            "output_every = 5\ndivergence_limit = 0.2",
        )
    });
    let out = dir.join("table.csv");
    let stderr = sweep(&[
        s(&path),
        "--wind",
        "6:16:10",
        "--damping",
        "0.005:1.005:0.5",
        "--out",
        s(&out),
    ]);
    assert!(stderr.contains("3 failed"), "{stderr}");
    let (header, table) = rows(&out);
    assert_eq!(table.len(), 6);
    let status: Vec<(&str, &str, &str, &str)> = table
        .iter()
        .map(|r| {
            (
                field(&header, r, "wind_speed_m_s"),
                field(&header, r, "damping_ratio"),
                field(&header, r, "status"),
                field(&header, r, "reason"),
            )
        })
        .collect();
    for (u, zeta, st, reason) in &status {
        match (*u, *zeta) {
            (_, "1.005") => {
                assert_eq!(*st, "failed");
                assert!(reason.contains("damping.ratio"), "{reason}");
            }
            ("16.0", "0.005") => {
                assert_eq!(*st, "failed");
                assert!(reason.contains("diverged"), "{reason}");
            }
            _ => assert_eq!(*st, "ok", "{u} {zeta}: {reason}"),
        }
    }
    let failed = table
        .iter()
        .find(|r| field(&header, r, "status") == "failed");
    assert_eq!(
        field(&header, failed.unwrap(), "vertical_peak_to_peak_m"),
        ""
    );
    // A sweep whose every case fails gives no result: exit 1, the table
    // still written with each reason.
    let (code, _, stderr) = gallop(&[
        "sweep",
        "--quiet",
        s(&path),
        "--damping",
        "1.005:2.005:0.5",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("every case failed"), "{stderr}");
    let (header, table) = rows(&out);
    assert!(table
        .iter()
        .all(|r| field(&header, r, "status") == "failed"));
}

/// Shards run from different texts under one file name are not one sweep:
/// the table's case identity carries a digest of the text.
#[test]
fn merge_refuses_shards_of_another_case_text() {
    let (dir, path) = case("digest", |t| t);
    let first = dir.join("first.csv");
    sweep(&[
        s(&path),
        "--wind",
        "8:16:8",
        "--shard",
        "1/2",
        "--out",
        s(&first),
    ]);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(
        &path,
        text.replace("horizontal = 25000.0", "horizontal = 26000.0"),
    )
    .unwrap();
    let second = dir.join("second.csv");
    sweep(&[
        s(&path),
        "--wind",
        "8:16:8",
        "--shard",
        "2/2",
        "--out",
        s(&second),
    ]);
    let merged = dir.join("merged.csv");
    let (code, _, stderr) = gallop(&["merge", s(&first), s(&second), "--out", s(&merged)]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("is not a shard of the sweep"), "{stderr}");
    assert!(!merged.exists());
}

#[test]
fn stability_sweep_rows_are_the_scans_and_heat_maps_are_drawn() {
    let (dir, path) = case("stability", |t| t);
    let out = dir.join("onset.csv");
    let plots = dir.join("plots");
    let serial = dir.join("serial.csv");
    let grid = [
        s(&path),
        "--analysis",
        "stability",
        "--wind",
        "0:20:1",
        "--theta",
        "0:20:10",
        "--damping",
        "0.005:0.01:0.005",
        "--modes",
        "10",
        "--basis",
        "30",
    ];
    sweep(&[&grid[..], &["--out", s(&out), "--plot", s(&plots)]].concat());
    // The same bytes on one thread (the scans' dense eigenproblems included).
    sweep(&[&grid[..], &["--threads", "1", "--out", s(&serial)]].concat());
    assert_eq!(
        std::fs::read(&serial).unwrap(),
        std::fs::read(&out).unwrap()
    );
    let (header, table) = rows(&out);
    assert_eq!(table.len(), 6);
    // Row 2 is θ = 10°, ζ = 0.005: the case as shipped.
    let row = &table[2];
    assert_eq!(field(&header, row, "ice_angle_deg"), "10.0");
    let (code, stdout, stderr) = gallop(&[
        "stability",
        s(&path),
        "--wind",
        "0:20:1",
        "--modes",
        "10",
        "--basis",
        "30",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let lowest = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|m| m["onset_speed"].as_f64())
        .fold(f64::INFINITY, f64::min);
    assert!(lowest.is_finite(), "the shipped case gallops below 20 m/s");
    let onset: f64 = field(&header, row, "onset_speed_m_s").parse().unwrap();
    assert_eq!(onset, lowest);
    for name in ["onset_mode", "min_damping_mode"] {
        let text = field(&header, row, name);
        assert!(text.parse::<u64>().is_ok(), "{name} = {text:?}");
    }
    // More damping, later onset (Den Hartog: U_c ∝ ζ).
    let at = |theta: &str, zeta: &str| {
        table
            .iter()
            .find(|r| {
                field(&header, r, "ice_angle_deg") == theta
                    && field(&header, r, "damping_ratio") == zeta
            })
            .map(|r| field(&header, r, "onset_speed_m_s").parse::<f64>().unwrap())
            .unwrap()
    };
    assert!(at("0.0", "0.01") > at("0.0", "0.005"));
    let map = plots.join("onset_speed_m_s-over-ice_angle_deg-damping_ratio.png");
    let image = image::open(&map).unwrap();
    assert_eq!((image.width(), image.height()), (1000, 700));
    let svg = std::fs::read_to_string(map.with_extension("svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.matches("<rect").count() >= 6);
}

#[test]
fn bad_input_exits_2_and_names_the_cause() {
    let (dir, path) = case("bad", |t| t);
    let out = dir.join("t.csv");
    let cases: [(&[&str], &str); 7] = [
        (
            &["--wind", "0:100:0.01", "--damping", "0:0.9:0.0001"],
            "1000000 cases",
        ),
        (&["--wind", "2:4:1", "--shard", "4/3"], "--shard"),
        (&["--wind", "2:4:1", "--shard", "x"], "--shard"),
        (&["--analysis", "stability", "--theta", "0:10:10"], "--wind"),
        (&["--wind", "4:2:1"], "--wind"),
        (&["--theta", "0:10:5:1"], "--theta"),
        (&["--ice-thickness", "0:0.01:0.0"], "--ice-thickness"),
    ];
    for (args, named) in cases {
        let (code, _, stderr) = gallop(&[&["sweep", s(&path), "--out", s(&out)], args].concat());
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(named), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} left a table");
    }
    let (code, _, stderr) = gallop(&["sweep", s(&path), "--wind", "2:4:1", "--out", "t.txt"]);
    assert_eq!(code, 2);
    assert!(stderr.contains(".csv or .h5"), "{stderr}");
    let bare = dir.join("bare.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let start = text.find("[ice]").unwrap();
    let end = start + text[start..].find("[[support]]").unwrap();
    std::fs::write(&bare, format!("{}{}", &text[..start], &text[end..])).unwrap();
    let (code, _, stderr) = gallop(&["sweep", s(&bare), "--theta", "0:10:10", "--out", s(&out)]);
    assert_eq!(code, 2);
    assert!(stderr.contains("[ice]"), "{stderr}");
}

/// h5py reads the HDF5 table: the same columns and values as the CSV.
fn check_with_h5py(h5: &Path, csv: &Path) {
    if !cli_common::python_ready(&["h5py"]) {
        return;
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/check_sweep.py");
    let o = Command::new("python3")
        .arg(&script)
        .arg(h5)
        .arg(csv)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}
