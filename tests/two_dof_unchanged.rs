//! Issue 21, validation 6: a case without torsion keys runs as before the
//! twist's outputs, bit for bit.
//!
//! Reference: `tests/reference_values/two_dof_run/`, the CSV histories,
//! the `--json` summary and the printed table of `gallop run` on its
//! `case.toml` (the shipped
//! three-span section with wind, ice on one span, suspension strings and
//! Newmark's implicit load, shortened) written by the binary of commit
//! 1cf44aa, which has none of this work's code (the command is in that
//! folder's README.md). Every CSV file must be byte for byte the committed
//! one (they print each number in its shortest exact form), the table
//! too, and every
//! member of the committed summary must be in today's with the same value
//! (new members may join it: they are not a change of the 2-DOF results).

use std::path::{Path, PathBuf};

mod cli_common;
use cli_common::{gallop, write_case};

const CSV_FILES: [&str; 3] = ["monitors.csv", "span_tension.csv", "support_reactions.csv"];

/// Every member of `reference` (recursively) is in `value`, equal; returns
/// the paths that differ.
fn missing_or_changed(
    reference: &serde_json::Value,
    value: &serde_json::Value,
    at: &str,
) -> Vec<String> {
    use serde_json::Value;
    match (reference, value) {
        (Value::Object(r), Value::Object(v)) => (r.iter())
            .flat_map(|(k, rv)| match v.get(k) {
                Some(vv) => missing_or_changed(rv, vv, &format!("{at}.{k}")),
                None => vec![format!("{at}.{k} missing")],
            })
            .collect(),
        (Value::Array(r), Value::Array(v)) if r.len() == v.len() => (r.iter().zip(v))
            .enumerate()
            .flat_map(|(i, (rv, vv))| missing_or_changed(rv, vv, &format!("{at}[{i}]")))
            .collect(),
        _ if reference == value => Vec::new(),
        _ => vec![format!("{at}: {reference} became {value}")],
    }
}

#[test]
fn a_run_without_torsion_keys_is_the_committed_one_bit_for_bit() {
    let reference =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference_values/two_dof_run");
    let text = std::fs::read_to_string(reference.join("case.toml")).unwrap();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("two_dof_unchanged");
    let case = write_case(&dir, &text);
    let csv = dir.join("csv");
    let (code, stdout, stderr) = gallop(&[
        "run",
        case.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    for name in CSV_FILES {
        let (now, then) = (
            std::fs::read_to_string(csv.join(name)).unwrap(),
            std::fs::read_to_string(reference.join(name)).unwrap(),
        );
        let first = (now.lines().zip(then.lines())).position(|(a, b)| a != b);
        assert!(
            now == then,
            "{name} differs from the committed one (line {first:?} of {} against {})",
            now.lines().count(),
            then.lines().count()
        );
    }
    let now: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let then: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(reference.join("summary.json")).unwrap())
            .unwrap();
    let changed = missing_or_changed(&then, &now, "");
    assert!(changed.is_empty(), "{changed:#?}");
    // The printed tables too.
    let (code, table, stderr) = gallop(&["run", case.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    let then = std::fs::read_to_string(reference.join("table.txt")).unwrap();
    assert!(table == then, "the table differs:\n{table}");
}
