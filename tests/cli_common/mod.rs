//! Shared by the CLI tests: run the `gallop` binary; scratch folders holding
//! an edited copy of a shipped case with its coefficient tables beside it.

#![allow(dead_code)] // each test binary uses its own part

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs `gallop` with `args`; returns (exit code, stdout, stderr).
pub fn gallop(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gallop"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// An empty folder `dir` with `aero/` holding the shipped coefficient
/// tables (cases name them relative to their own folder), and `text`
/// written there as `case.toml`; returns the case's path.
pub fn write_case(dir: &Path, text: &str) -> PathBuf {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir.join("aero")).unwrap();
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes/aero");
    for entry in std::fs::read_dir(shipped).unwrap() {
        let p = entry.unwrap().path();
        std::fs::copy(&p, dir.join("aero").join(p.file_name().unwrap())).unwrap();
    }
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// `meshes/three-span-section.toml` edited by `edit`, in the scratch folder
/// `CARGO_TARGET_TMPDIR/group/name`; returns (folder, case path).
pub fn three_span_case(
    group: &str,
    name: &str,
    edit: impl Fn(String) -> String,
) -> (PathBuf, PathBuf) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes/three-span-section.toml");
    let text = std::fs::read_to_string(shipped).unwrap();
    let path = write_case(&dir, &edit(text));
    (dir, path)
}

/// Whether python3 imports every module of `modules`; panics when it does
/// not and GALLOP_REQUIRE_PYTHON=1 (the README's test command sets it).
pub fn python_ready(modules: &[&str]) -> bool {
    let ready = Command::new("python3")
        .args(["-c", &format!("import {}", modules.join(", "))])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ready {
        assert_ne!(
            std::env::var("GALLOP_REQUIRE_PYTHON").as_deref(),
            Ok("1"),
            "GALLOP_REQUIRE_PYTHON=1 but python3 cannot import {}: python3 -m pip install {}",
            modules.join(", "),
            modules.join(" ")
        );
        eprintln!(
            "skipping the Python readers: {} not installed",
            modules.join(", ")
        );
    }
    ready
}

/// Runs `gallop static` on `text`; returns (exit code, stderr).
pub fn run_static(text: &str) -> (i32, String) {
    // One folder per case text: tests run in parallel and must not share files.
    let dir = std::env::temp_dir().join(format!(
        "gallop-bad-{}-{:x}",
        std::process::id(),
        fxhash(text)
    ));
    let path = write_case(&dir, text);
    let out = Command::new(env!("CARGO_BIN_EXE_gallop"))
        .arg("static")
        .arg(&path)
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn fxhash(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

/// Asserts a clean failure whose message mentions every one of `needles`.
pub fn rejects(text: &str, code: i32, needles: &[&str]) {
    let (status, stderr) = run_static(text);
    assert_eq!(status, code, "exit code for:\n{stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "message lacks `{n}`: {stderr}");
    }
}
