//! Real readers: h5py opens the results files and meshio their XDMF
//! sidecars (tests/python/check_results.py), checked against a JSON summary.
//! Skipped when h5py or meshio is missing, unless GALLOP_REQUIRE_PYTHON=1.

mod output_common;
use output_common as common;

use gallop::output::hdf5::write_meshio_series;
use gallop::output::{write_results, ResultWriter};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::Command;

fn out(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("output_python");
    std::fs::create_dir_all(&dir).expect("test directory");
    dir.join(name)
}

/// Whether the Python side can run; panics if it is required and cannot.
fn python_ready() -> bool {
    let ok = Command::new("python3")
        .args(["-c", "import h5py, meshio"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        if std::env::var("GALLOP_REQUIRE_PYTHON").as_deref() == Ok("1") {
            panic!(
                "GALLOP_REQUIRE_PYTHON=1 but `python3 -c \"import h5py, meshio\"` fails: \
                 install them with `python3 -m pip install h5py meshio`"
            );
        }
        eprintln!("skipping the Python readers check: h5py or meshio is not installed");
    }
    ok
}

fn check(h5: &Path, summary: serde_json::Value) {
    let json = h5.with_extension("json");
    std::fs::write(&json, serde_json::to_string_pretty(&summary).unwrap()).unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/check_results.py");
    let o = Command::new("python3")
        .arg(&script)
        .arg(h5)
        .arg(&json)
        .output()
        .expect("python3 runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.status.success(), "check_results.py failed:\n{text}");
    assert!(text.contains("check_results: ok"), "{text}");
}

#[test]
fn h5py_and_meshio_read_a_transient() {
    if !python_ready() {
        return;
    }
    let path = out("transient.h5");
    let h = common::header();
    let mut setup = common::setup();
    // Labels are UTF-8: h5py's asstr() must give this back as it is.
    setup.monitors[2].label = "mi-portée 3 (près du pylône)".to_string();
    let mut w = ResultWriter::create(&path, &h, &setup).expect("create");
    let steps = 400;
    for i in 0..steps {
        let t = common::time(i);
        let (u, v, th, m) = common::step(&h, t);
        w.append(t, &u, &v, &th, &m, &[]).expect("append");
    }
    let run_summary = summary_of_every_kind();
    w.set_summary(&run_summary).expect("summary");
    w.finish(&[]).expect("finish");
    let (series, sidecar) = write_meshio_series(&path).expect("meshio series");
    assert!(series.ends_with("transient.meshio.h5") && sidecar.ends_with("transient.meshio.xdmf"));
    let samples: Vec<_> = [(0, 10), (179, 30), (399, 45)]
        .iter()
        .map(|&(i, node)| {
            let (u, v, _, _) = common::step(&h, common::time(i));
            json!({"step": i, "node": node, "displacement": u[node], "velocity": v[node]})
        })
        .collect();
    let tensions: Vec<_> = [0, 250]
        .iter()
        .map(|&i| json!({"step": i, "values": common::step(&h, common::time(i)).2}))
        .collect();
    // Each monitor's vertical amplitude over the record: the samples reach
    // cos(ωt) = ±1 only approximately, so compute it as the writer must.
    let monitors: Vec<_> = setup
        .monitors
        .iter()
        .enumerate()
        .map(|(k, mi)| {
            let z: Vec<f64> = (0..steps)
                .map(|i| common::step(&h, common::time(i)).3[k][2])
                .collect();
            let ptp = z.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - z.iter().copied().fold(f64::INFINITY, f64::min);
            json!({"label": mi.label, "z_peak_to_peak": ptp})
        })
        .collect();
    check(
        &path,
        json!({
            "title": h.case.title,
            "complete": true,
            "nodes": h.mesh.nodes.len(),
            "elements": h.mesh.elements.len(),
            "spans": 3,
            "steps": steps,
            "final_time": common::time(steps - 1),
            "modes": 3,
            "samples": samples,
            "span_added_tension": tensions,
            "monitors": monitors,
            "run_summary": run_summary,
            "meshio_series": true,
        }),
    );
}

/// A summary with every kind of JSON value the mapping to HDF5 handles
/// (docs/output.md): nested objects, arrays of objects and of arrays,
/// numbers with nulls, strings, booleans, integers, nulls, empty arrays.
fn summary_of_every_kind() -> serde_json::Value {
    json!({
        "title": "Synthetic — three spans",
        "complete": true,
        "steps": 400,
        "big": u64::MAX,
        "dt": 0.05,
        "failure": null,
        "max_tension_per_span": [26_000.5, 27_000.25, 28_000.125],
        "ratios": [0.5, null, 1.5],
        "kinds": ["dead-end", "suspension"],
        "flags": [true, false],
        "nothing": [],
        "monitors": (0..11).map(|k| json!({
            "label": format!("mid-span {k}"),
            "position": [k as f64, 0.0, 30.0],
            "settled": if k % 2 == 0 { json!({"from": 10.0, "p2p": [1.0, 2.0]}) } else { json!(null) },
        })).collect::<Vec<_>>(),
        "matrix": [[1, 2], [3, 4]],
        "mixed": [1, "two", {"three": 3}, null],
    })
}

#[test]
fn h5py_and_meshio_read_an_incomplete_transient() {
    if !python_ready() {
        return;
    }
    let path = out("incomplete.h5");
    let h = common::header();
    let mut w = ResultWriter::create(&path, &h, &common::setup()).expect("create");
    for i in 0..37 {
        let t = common::time(i);
        let (u, v, th, m) = common::step(&h, t);
        w.append(t, &u, &v, &th, &m, &[]).expect("append");
    }
    // An incomplete run keeps the summary it was given.
    let run_summary = json!({"complete": false, "failure": "interrupted", "steps": 37});
    w.set_summary(&run_summary).expect("summary");
    w.mark_incomplete("interrupted by the test").expect("mark");
    check(
        &path,
        json!({"complete": false, "nodes": h.mesh.nodes.len(), "steps": 37,
               "final_time": common::time(36), "run_summary": run_summary}),
    );
}

#[test]
fn h5py_and_meshio_read_a_modes_file() {
    if !python_ready() {
        return;
    }
    let path = out("modes.h5");
    let h = common::header();
    write_results(&path, &h).expect("write");
    check(
        &path,
        json!({"title": h.case.title, "complete": true, "nodes": h.mesh.nodes.len(), "modes": 3}),
    );
}

/// A mesh whose per-step fields pass 65 535 values (the largest chunk
/// dimension the HDF5 library reads from an hdf5-pure file, see
/// `gallop::output::hdf5::MAX_CHUNK_VALUES`): 65 539 nodes, so 196 617
/// displacement and velocity values per step, split into chunks that do not
/// line up with the steps (196 617 = 3 × 65 539 has no divisor from 7 to 14),
/// and 65 538 element tensions, three chunks of 21 846 per step. h5py reads
/// every dataset and every value checked; before the fix it could not open
/// `displacement`, `velocity` or the element tensions at all.
#[test]
fn h5py_opens_every_field_of_a_large_mesh() {
    if !python_ready() {
        return;
    }
    let per_span = 21_846;
    let path = out("large.h5");
    let h = common::header_with(per_span);
    let n = h.mesh.nodes.len();
    let e = h.mesh.elements.len();
    assert!(3 * n > 0xFFFF && e > 0xFFFF, "{n} nodes, {e} elements");
    let mut w = ResultWriter::create(&path, &h, &common::setup_with(per_span)).expect("create");
    let steps = 3;
    for i in 0..steps {
        let t = common::time(i);
        let (u, v, th, m) = common::step(&h, t);
        w.append(t, &u, &v, &th, &m, &[]).expect("append");
    }
    w.finish(&[]).expect("finish");
    let samples: Vec<_> = [(0, 0), (1, n / 2), (2, n - 2), (2, 12_345)]
        .iter()
        .map(|&(i, node)| {
            let (u, v, _, _) = common::step(&h, common::time(i));
            json!({"step": i, "node": node, "displacement": u[node], "velocity": v[node]})
        })
        .collect();
    check(
        &path,
        json!({
            "complete": true,
            "nodes": n,
            "elements": e,
            "steps": steps,
            "samples": samples,
            "span_added_tension": [{"step": 2, "values": common::step(&h, common::time(2)).2}],
        }),
    );
}

/// ParaView itself (5.11, `apt-get install paraview`, ~440 MB, so not in
/// the default test run): its XDMF3 reader opens the transient sidecar and
/// sees the polyline, the steps and the arrays.
/// `cargo test --test output_python -- --ignored`
#[test]
#[ignore]
fn paraview_opens_the_transient_sidecar() {
    if Command::new("pvpython").arg("--version").output().is_err() {
        panic!("pvpython is not installed (apt-get install paraview)");
    }
    let path = out("paraview.h5");
    let h = common::header();
    let mut w = ResultWriter::create(&path, &h, &common::setup()).expect("create");
    for i in 0..120 {
        let t = common::time(i);
        let (u, v, th, m) = common::step(&h, t);
        w.append(t, &u, &v, &th, &m, &[]).expect("append");
    }
    let xdmf = w.finish(&[]).expect("finish").xdmf.expect("sidecar");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/paraview_check.py");
    let o = Command::new("pvpython")
        .env("QT_QPA_PLATFORM", "offscreen")
        .arg("--force-offscreen-rendering")
        .arg(&script)
        .arg(&xdmf)
        .output()
        .expect("pvpython runs");
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("paraview_check: ok: 120 steps, 61 points, 60 cells"),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
