//! The `gallop assemble` and `gallop modes` commands, run as a user would.

use std::path::{Path, PathBuf};
use std::process::Command;

const CASE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/meshes/three-span-section.toml"
);

fn gallop(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gallop"))
        .args(args)
        .output()
        .expect("gallop runs")
}

/// A fresh empty directory under the target directory.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn assemble_writes_matrix_market_files_that_agree_with_each_other() {
    let dir = scratch("assemble_ok");
    let out = gallop(&["assemble", CASE, "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    let dofs = read("dofs.csv");
    let n = dofs.lines().count() - 1;
    assert!(dofs.starts_with("dof,node,span,x,y,z,kind\n"));
    for name in ["M.mtx", "C.mtx", "K_sparse.mtx"] {
        let text = read(name);
        let mut lines = text.lines().filter(|l| !l.starts_with('%'));
        let size: Vec<usize> = lines
            .next()
            .unwrap()
            .split(' ')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(&size[..2], &[n, n]);
        assert_eq!(lines.count(), size[2], "{name}: entry count");
        assert!(text.starts_with("%%MatrixMarket matrix coordinate real general"));
    }
    // U: one column per span, its entries on that span's DOFs only (the
    // three spans share their two suspension clamps' DOFs).
    let u = read("K_lowrank.mtx");
    assert!(u.starts_with("%%MatrixMarket matrix coordinate real general"));
    let mut lines = u.lines().filter(|l| !l.starts_with('%'));
    let size: Vec<usize> = (lines.next().unwrap().split(' '))
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(&size[..2], &[n, 3]);
    assert!(size[2] >= n && size[2] < 2 * n, "{} entries", size[2]);
    let columns: Vec<usize> = lines
        .map(|l| l.split(' ').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(columns.len(), size[2]);
    assert!(columns.windows(2).all(|c| c[0] <= c[1]) && columns[0] == 1);
    // W of the modal damping: n × 19 (the lowest 20 modes at the case's
    // ratio, the 20th needing no correction), dense.
    let w = read("C_modal.mtx");
    let mut lines = w.lines().filter(|l| !l.starts_with('%'));
    let size: Vec<usize> = (lines.next().unwrap().split(' '))
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(&size[..2], &[n, 19]);
    assert_eq!(lines.count(), size[2]);
    // No temporary left behind.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 6, "{names:?}");
}

#[test]
fn assemble_refuses_an_unwritable_directory_and_leaves_nothing() {
    let out = gallop(&["assemble", CASE, "--out", "/nonexistent/gallop-out"]);
    // An output path to fix: exit 2 (the one rule, README "Commands").
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("output folder /nonexistent/gallop-out does not exist"),
        "{err}"
    );
    // A file where the directory should be.
    let dir = scratch("assemble_file");
    let file = dir.join("not-a-dir");
    std::fs::write(&file, "x").unwrap();
    let out = gallop(&["assemble", CASE, "--out", file.to_str().unwrap()]);
    assert!(!out.status.success());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
}

#[test]
fn modes_prints_json_with_the_issue_fields() {
    let out = gallop(&["modes", CASE, "--count", "6", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 6);
    // The case's ratio on each of them (the modal damping model).
    for m in modes {
        let zeta = m["damping_ratio"].as_f64().unwrap();
        assert!((zeta - 0.005).abs() < 1e-9, "{m}");
    }
    let mut last = 0.0;
    for (i, m) in modes.iter().enumerate() {
        assert_eq!(m["index"].as_u64().unwrap() as usize, i + 1);
        let (omega, f) = (
            m["omega"].as_f64().unwrap(),
            m["frequency"].as_f64().unwrap(),
        );
        assert!(omega >= last && (omega / (2.0 * std::f64::consts::PI) - f).abs() < 1e-12);
        last = omega;
        assert!(["in-plane", "out-of-plane"].contains(&m["family"].as_str().unwrap()));
        assert!(["symmetric", "antisymmetric"].contains(&m["symmetry"].as_str().unwrap()));
        assert!((1..=3).contains(&m["span"].as_u64().unwrap()));
        assert!(m["modal_mass"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn modes_rejects_impossible_counts() {
    let out = gallop(&["modes", CASE, "--count", "0"]);
    assert_eq!(out.status.code(), Some(2), "clap rejects 0");
    let out = gallop(&["modes", CASE, "--count", "99999"]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "more modes than DOFs is input to fix"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("degrees of freedom"));
}

#[test]
fn a_reader_that_stops_early_does_not_make_it_panic() {
    // `gallop modes CASE | head -0`: the reader has gone before the first
    // line (the statics and modes take longer than closing the pipe).
    let mut child = Command::new(env!("CARGO_BIN_EXE_gallop"))
        .args(["modes", CASE, "--count", "40"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_ne!(out.status.code(), Some(101), "exit code of a panic");
}
