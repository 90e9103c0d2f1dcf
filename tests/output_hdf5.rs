//! HDF5 results: write a synthetic transient, read it back with hdf5-pure,
//! and check the incomplete-file marking on failure, drop and kill.

mod output_common;
use output_common as common;

use gallop::output::{
    check_output_path, read_den_hartog, read_field_steps, read_modes, read_stability,
    read_transient, write_results, write_sidecar, ParamValue, ResultWriter,
};
use gallop::Error;
use hdf5_pure::{AttrValue, File, Group};
use std::path::PathBuf;

fn out(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("output_hdf5");
    std::fs::create_dir_all(&dir).expect("test directory");
    dir.join(name)
}

/// Writes `steps` synthetic steps; returns the writer still open.
fn run(name: &str, steps: usize) -> (PathBuf, ResultWriter) {
    let path = out(name);
    let h = common::header();
    let mut w = ResultWriter::create(&path, &h, &common::setup()).expect("create");
    for i in 0..steps {
        let t = common::time(i);
        let (u, v, th, m) = common::step(&h, t);
        w.append(t, &u, &v, &th, &m, &[]).expect("append");
    }
    (path, w)
}

fn attr_str(a: Option<&AttrValue>) -> String {
    a.and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// Every dataset below `g` has string `units` and `description`.
fn check_units(file: &File, g: &Group, prefix: &str, count: &mut usize) {
    for name in g.datasets().expect("datasets") {
        let full = format!("{prefix}/{name}");
        let attrs = file
            .dataset(&full)
            .expect("dataset")
            .attrs()
            .expect("attrs");
        for key in ["units", "description"] {
            assert!(
                matches!(attrs.get(key), Some(AttrValue::VarLenString(s)) if !s.is_empty()),
                "{full} has no {key}"
            );
        }
        *count += 1;
    }
    for name in g.groups().expect("groups") {
        let full = format!("{prefix}/{name}");
        check_units(file, &file.group(&full).expect("group"), &full, count);
    }
}

#[test]
fn transient_round_trip() {
    let steps = 250;
    let (path, w) = run("round_trip.h5", steps);
    assert!(
        w.chunk_steps() < steps,
        "the run must span more than one chunk"
    );
    let written = w
        .finish(&[("max_amplitude".to_string(), ParamValue::Number(2.0))])
        .expect("finish");
    assert_eq!(written.steps, steps);
    let h = common::header();
    let n = h.mesh.nodes.len();

    let file = File::open(&path).expect("open");
    let root = file.root().attrs().expect("attrs");
    assert_eq!(root.get("complete").and_then(AttrValue::as_u64), Some(1));
    assert_eq!(attr_str(root.get("status")), "finished");
    assert_eq!(attr_str(root.get("title")), h.case.title);
    assert_eq!(
        root.get("last_time").and_then(AttrValue::as_f64),
        Some(common::time(steps - 1))
    );
    let mut datasets = 0;
    check_units(&file, &file.root(), "", &mut datasets);
    assert!(datasets >= 25, "only {datasets} datasets");
    let case = file.group("case").expect("case").attrs().expect("attrs");
    assert_eq!(attr_str(case.get("text")), h.case.text);
    let params = file.group("case/parameters").unwrap().attrs().unwrap();
    assert_eq!(
        params.get("conductor.diameter").and_then(AttrValue::as_f64),
        Some(0.03)
    );
    assert_eq!(attr_str(params.get("integrator")), "newmark");
    assert_eq!(
        file.dataset("mesh/nodes").unwrap().shape().unwrap(),
        vec![n as u64, 3]
    );
    assert_eq!(
        file.dataset("transient/displacement")
            .unwrap()
            .shape()
            .unwrap(),
        vec![(steps * n * 3) as u64]
    );
    let summary = file.group("transient").unwrap().attrs().unwrap();
    assert_eq!(
        summary.get("max_amplitude").and_then(AttrValue::as_f64),
        Some(2.0)
    );

    let r = read_transient(&path).expect("read");
    assert!(r.complete);
    assert_eq!(r.time.len(), steps);
    assert_eq!(r.nodes, n);
    for (i, t) in r.time.iter().enumerate() {
        assert_eq!(*t, common::time(i));
    }
    assert_eq!(r.span_tension_h.len(), 3);
    assert_eq!(r.monitors.len(), 3);
    for i in [0, 1, 178, 179, 180, 249] {
        let (u, _, th, m) = common::step(&h, common::time(i));
        for s in 0..3 {
            assert_eq!(r.span_tension_h[s][i], th[s]);
            for (c, expect) in m[s].iter().enumerate() {
                assert_eq!(r.monitors[s].displacement[c][i], *expect);
            }
        }
        let field = read_field_steps(&path, "displacement", i, 1).expect("field");
        assert_eq!(field, vec![u]);
    }
    let window = read_field_steps(&path, "velocity", 240, 100).expect("window");
    assert_eq!(window.len(), 10, "the window is clamped at the last step");
    assert_eq!(window[9], common::step(&h, common::time(249)).1);

    // Orbit metrics: mid-span 2 sits at x = 455 m of 870 m.
    let ptp = file
        .dataset("transient/monitors/orbit/z_peak_to_peak")
        .unwrap()
        .read_f64()
        .unwrap();
    let (_, _, _, m) = common::step(&h, 0.0);
    let expect = 2.0 * m[1][2];
    assert!(
        (ptp[1] - expect).abs() < 1e-3 * expect,
        "{} vs {expect}",
        ptp[1]
    );

    let xdmf = std::fs::read_to_string(written.xdmf.expect("sidecar")).expect("xdmf");
    assert!(xdmf.contains(r#"TopologyType="Polyline" NodesPerElement="2""#));
    assert_eq!(xdmf.matches("<Time Value=").count(), steps);
    assert!(xdmf.contains("round_trip.h5:/transient/displacement"));
    assert!(!out("round_trip.h5.tmp").exists());
}

#[test]
fn modes_stability_and_den_hartog_files() {
    let path = out("modes.h5");
    let h = common::header();
    let written = write_results(&path, &h).expect("write");
    assert_eq!(written.steps, 0);
    let r = read_modes(&path).expect("modes");
    assert_eq!(r.title, h.case.title);
    assert_eq!(r.nodes, h.mesh.nodes);
    assert_eq!(&r.modes, h.modes.as_ref().unwrap());
    let (_, st) = read_stability(&path).expect("stability");
    assert_eq!(&st, h.stability.as_ref().unwrap());
    let (_, dh) = read_den_hartog(&path).expect("den hartog");
    assert_eq!(&dh, h.den_hartog.as_ref().unwrap());
    let freq = File::open(&path)
        .unwrap()
        .dataset("modes/frequency")
        .unwrap()
        .read_f64()
        .unwrap();
    assert!((freq[0] - 1.1 / std::f64::consts::TAU).abs() < 1e-15);
    assert!(
        read_transient(&path).is_err(),
        "a modes file has no transient"
    );
    let xdmf = std::fs::read_to_string(written.xdmf.expect("sidecar")).unwrap();
    // One grid, a node vector per mode (the form meshio.read takes).
    assert_eq!(xdmf.matches("<Grid ").count(), 1);
    assert_eq!(xdmf.matches("<Time Value=").count(), 0);
    for i in 1..=3 {
        assert!(
            xdmf.contains(&format!("modes.h5:/modes/shape_{i}<")),
            "{xdmf}"
        );
        assert!(xdmf.contains(&format!(r#"Name="mode {i} ("#)), "{xdmf}");
    }
}

#[test]
fn failure_mid_run_leaves_an_incomplete_file() {
    let (path, mut w) = run("diverged.h5", 200);
    let h = common::header();
    let (mut u, v, th, m) = common::step(&h, common::time(200));
    u[7][2] = f64::NAN;
    let err = w
        .append(common::time(200), &u, &v, &th, &m, &[])
        .unwrap_err();
    assert!(err.to_string().contains("not finite"), "{err}");
    let written = w.mark_incomplete("diverged at t = 10 s").expect("mark");
    assert_eq!(written.steps, 200);
    let r = read_transient(&path).expect("read");
    assert!(!r.complete);
    assert_eq!(r.status, "incomplete: diverged at t = 10 s");
    assert_eq!(r.last_time, common::time(199));
    assert_eq!(r.time.len(), 200);
    let xdmf = std::fs::read_to_string(written.xdmf.unwrap()).unwrap();
    assert_eq!(xdmf.matches("<Time Value=").count(), 200);
}

#[test]
fn dropped_writer_marks_its_file_incomplete() {
    let (path, w) = run("dropped.h5", 10);
    drop(w);
    let r = read_transient(&path).expect("read");
    assert!(!r.complete);
    assert!(r.status.starts_with("incomplete"), "{}", r.status);
    assert_eq!(r.time.len(), 10);
    assert_eq!(r.last_time, common::time(9));
}

#[test]
fn killed_run_keeps_the_flushed_steps() {
    for stale in ["killed.xdmf", "killed.meshio.h5", "killed.meshio.xdmf"] {
        std::fs::write(out(stale), "stale").unwrap();
    }
    // `forget` skips every destructor, as a killed process would.
    let (path, w) = run("killed.h5", 400);
    let chunk = w.chunk_steps();
    std::mem::forget(w);
    let r = read_transient(&path).expect("a killed run's file still opens");
    assert!(!r.complete);
    assert_eq!(r.status, "running");
    let flushed = 400 / chunk * chunk;
    assert!(flushed > 0);
    assert_eq!(r.time.len(), flushed);
    assert_eq!(r.last_time, common::time(flushed - 1));
    // The orbit extremes are those of the flushed steps, not placeholders.
    let file = File::open(&path).unwrap();
    let orbit = |name: &str| {
        let full = format!("transient/monitors/orbit/{name}");
        file.dataset(&full).unwrap().read_f64().unwrap()
    };
    let (z_max, z_p2p) = (orbit("z_max"), orbit("z_peak_to_peak"));
    assert_eq!(z_max.len(), r.monitors.len());
    for (k, m) in r.monitors.iter().enumerate() {
        let z = &m.displacement[2];
        let (lo, hi) = z
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        assert_eq!((z_max[k], z_p2p[k]), (hi, hi - lo), "monitor {k}");
    }
    // The sidecar and meshio series of an earlier run at this path are
    // gone; rebuild the sidecar.
    assert!(!path.with_extension("xdmf").exists());
    assert!(!path.with_extension("meshio.h5").exists());
    assert!(!path.with_extension("meshio.xdmf").exists());
    let (xdmf, steps) = write_sidecar(&path).expect("sidecar");
    assert_eq!(steps, flushed);
    let text = std::fs::read_to_string(xdmf.expect("a sidecar")).unwrap();
    assert_eq!(text.matches("<Time Value=").count(), flushed);
}

#[test]
fn unwritable_path_is_an_output_error_naming_it() {
    let bad = PathBuf::from("/nonexistent-gallop-dir/results.h5");
    let err = check_output_path(&bad).unwrap_err();
    // Found before any work: an output path to fix (exit 2).
    assert!(matches!(err, Error::OutputPath(_)));
    assert!(
        err.to_string()
            .contains("/nonexistent-gallop-dir/results.h5"),
        "{err}"
    );
    let err = ResultWriter::create(&bad, &common::header(), &common::setup()).unwrap_err();
    assert!(
        err.to_string()
            .contains("/nonexistent-gallop-dir/results.h5"),
        "{err}"
    );
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    assert!(
        check_output_path(&dir).is_err(),
        "a directory is not a file"
    );
    assert!(check_output_path(&out("fine.h5")).is_ok());
}

#[test]
fn bad_steps_are_refused_without_panicking() {
    let (path, mut w) = run("bad_steps.h5", 3);
    let h = common::header();
    let (u, v, th, m) = common::step(&h, 1.0);
    let e = w.append(1.0, &u[1..], &v, &th, &m, &[]).unwrap_err();
    assert!(e.to_string().contains("displacement"), "{e}");
    let e = w.append(1.0, &u, &v, &th[1..], &m, &[]).unwrap_err();
    assert!(e.to_string().contains("span_tension_h"), "{e}");
    let e = w.append(0.05, &u, &v, &th, &m, &[]).unwrap_err();
    assert!(e.to_string().contains("does not follow"), "{e}");
    w.append(1.0, &u, &v, &th, &m, &[])
        .expect("a good step still goes in");
    assert_eq!(w.finish(&[]).expect("finish").steps, 4);
    assert!(read_transient(&path).unwrap().complete);

    let mut h = common::header();
    h.mesh.node_span.pop();
    let e = ResultWriter::create(&out("bad_header.h5"), &h, &common::setup()).unwrap_err();
    assert!(e.to_string().contains("node spans"), "{e}");
}

/// Chunks never pass the largest dimension the HDF5 library reads from an
/// hdf5-pure file (65 535, see `MAX_CHUNK_VALUES`), hold whole steps while
/// those fit, and otherwise split a step into chunks of at most 32 Ki values
/// that line up with the steps whenever the row has a divisor to allow it.
#[test]
fn chunks_stay_below_the_dimension_the_hdf5_library_reads() {
    use gallop::output::hdf5::{chunk_values, CHUNK_VALUES, MAX_CHUNK_VALUES};
    assert_eq!(chunk_values(3 * 61, 179), 3 * 61 * 179);
    assert_eq!(chunk_values(65_535, 1), 65_535);
    // 3 × 21 847 nodes: three chunks of one node's worth each.
    assert_eq!(chunk_values(65_541, 1), 21_847);
    // 3 × 65 539 (a prime): no divisor from 7 to 14, so ⌈row / 7⌉.
    assert_eq!(chunk_values(196_617, 1), 28_089);
    for row in (1..400_000).step_by(997) {
        let steps = (CHUNK_VALUES / row).max(1);
        let c = chunk_values(row, steps);
        assert!(c <= MAX_CHUNK_VALUES, "row {row}: chunk {c}");
        if row * steps <= MAX_CHUNK_VALUES {
            assert_eq!(c, row * steps, "row {row}");
        } else {
            // Between half and all of the 32 Ki aimed at, so a step is at
            // most 2 k0 chunks.
            let k0 = row.div_ceil(CHUNK_VALUES);
            assert!(
                c <= CHUNK_VALUES && 2 * k0 * c >= row,
                "row {row}: chunk {c}"
            );
        }
    }
    // The file says what the rule says.
    let (path, w) = run("chunks.h5", 3);
    let steps = w.chunk_steps();
    w.finish(&[]).expect("finish");
    let n = common::header().mesh.nodes.len();
    let file = File::open(&path).unwrap();
    let chunk = file
        .dataset("transient/displacement")
        .unwrap()
        .chunk_shape()
        .unwrap();
    assert_eq!(chunk, Some(vec![(3 * n * steps) as u64]));
}

/// `/modes/shapes` holds mass-normalised shapes (φᵀ M φ = 1, M in kg), so
/// its unit is kg^-1/2: the lowest out-of-plane mode of a shallow level span
/// is the taut string's sin(πx/L), whose mass-normalised amplitude is
/// √(2 / (m L)) (∫ m A² sin²(πx/L) dx = 1; e.g. Clough & Penzien, Dynamics of
/// Structures, mode-shape normalisation). The 300 m Drake span (m = 1.628
/// kg/m, sag 1.9 m) matches it to 2e-4, the arc being 0.03 % longer than L.
#[test]
fn mode_shapes_are_mass_normalised_in_kg_to_the_minus_half() {
    let case = concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/single-span-300m.toml");
    let path = out("drake_modes.h5");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_gallop"))
        .args(["modes", case, "--count", "1", "--out"])
        .arg(&path)
        .output()
        .expect("gallop runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let file = File::open(&path).expect("open");
    let shapes = file.dataset("modes/shapes").expect("shapes");
    let units = shapes.attrs().expect("attrs");
    assert_eq!(attr_str(units.get("units")), "kg^-1/2");
    let family = read_modes(&path).expect("modes").modes.family;
    assert_eq!(family[0], "out-of-plane symmetric");
    let peak = shapes
        .read_f64()
        .expect("read")
        .chunks_exact(3)
        .map(|p| p[1].abs())
        .fold(0.0, f64::max);
    let (m, l): (f64, f64) = (1.628, 300.0);
    let string = (2.0 / (m * l)).sqrt();
    assert!(
        (peak / string - 1.0).abs() < 5e-4,
        "peak {peak} kg^-1/2, taut string {string}"
    );
}
