//! The twist in `gallop run`'s outputs (issue 21): the monitors' twist
//! peak-to-peak and phase, the span envelopes' largest twist, and
//! `/transient/twist` with its DOF-map column, XDMF attribute and meshio
//! copy.
//!
//! Reference: an undamped run started at rest along a natural mode q = A φ
//! stays in that mode, q(t) = A φ cos(ω̃t) (average acceleration maps a mode
//! onto itself with a period ω̃ close to ω and no change of amplitude). So
//! every DOF's peak-to-peak is 2A|φ_d| (to the sampling: at 100 samples a
//! period the sampled peaks fall short by at most 1 − cos(π/100) = 5e-4),
//! the largest |ϑ| of a span is A max|φ_ϑ| (reached at t = 0), and the twist
//! and the vertical displacement of a node move in phase (lag 0) where
//! φ_ϑ φ_z > 0, in opposition (±180°) where it is negative.

use gallop::mesh::DofKind;
use gallop::model::Section;
use gallop::output::{read_transient, read_twist_steps};
use gallop::transient::{Discard, Transient};
use std::path::{Path, PathBuf};

mod cli_common;
use cli_common::{gallop, write_case};
#[path = "torsion_support/eccentric.rs"]
mod eccentric;

/// m, the initial shape's largest DOF (m or rad).
const AMPLITUDE: f64 = 0.01;

/// The eccentrically iced span ([`eccentric::SPAN`]): undamped free
/// vibration from mode `mode` (1-based), steps of `dt` s over `duration` s.
fn case(mode: usize, dt: f64, duration: f64) -> String {
    let span = eccentric::SPAN;
    format!(
        r#"title = "twisting span"{span}[solver]
scheme = "newmark"
dt = {dt:e}
duration = {duration:e}
[initial]
kind = "mode"
mode = {mode}
amplitude = {AMPLITUDE}
"#
    )
}

/// The mode (1-based) of those a run computes whose mid-span twist and vertical
/// displacement, relative to its largest DOF, have the largest product,
/// with its scaled shape at every DOF and its period (s).
fn coupled_mode() -> (usize, Vec<f64>, f64) {
    let section = Section::from_toml(&case(1, 0.01, 1.0), "twisting span").unwrap();
    let run = Transient::prepare(section).expect("prepared");
    let mesh = &run.model.mesh;
    let mid = gallop::transient::Monitor::midspan(mesh, 0).node;
    let shapes = &run.modes.shapes;
    let scaled = |k: usize| -> Vec<f64> {
        let col = shapes.col(k);
        let n = run.model.dof_count();
        let largest = (0..n).map(|i| col[i].abs()).fold(0.0, f64::max);
        (0..n).map(|i| AMPLITUDE * col[i] / largest).collect()
    };
    let vertical = |q: &[f64]| -> f64 {
        (mesh.dofs.with_directions(mid))
            .map(|(d, dir)| q[d] * dir[2])
            .sum()
    };
    let twist_dof = mesh.dofs.dof(mid, DofKind::Twist).expect("a twist DOF");
    let k = (0..run.modes.modes.len())
        .max_by(|&a, &b| {
            let product = |k| {
                let q = scaled(k);
                (vertical(&q) * q[twist_dof]).abs()
            };
            product(a).total_cmp(&product(b))
        })
        .unwrap();
    let q = scaled(k);
    assert!(
        vertical(&q).abs() > 1e-2 * AMPLITUDE && q[twist_dof].abs() > 1e-2 * AMPLITUDE,
        "mode {} moves mid-span by {} m and twists it by {} rad",
        k + 1,
        vertical(&q),
        q[twist_dof]
    );
    (k + 1, q, std::f64::consts::TAU / run.modes.modes[k].omega)
}

#[test]
fn monitors_and_envelopes_report_the_twist_of_a_mode() {
    let (mode, shape, period) = coupled_mode();
    let (dt, duration) = (period / 100.0, 12.0 * period);
    let section = Section::from_toml(&case(mode, dt, duration), "twisting span").unwrap();
    let mut run = Transient::prepare(section).expect("prepared");
    let outcome = run.run(&mut Discard, |_| {}).expect("ran");
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    let mesh = &run.model.mesh;
    let monitor = &outcome.monitors[0];
    let twist_dof = mesh.dofs.dof(monitor.node, DofKind::Twist).unwrap();
    let vertical: f64 = (mesh.dofs.with_directions(monitor.node))
        .map(|(d, dir)| shape[d] * dir[2])
        .sum();

    let summary = &outcome.summaries()[0];
    let twist = summary.twist.expect("twist metrics");
    let exact = 2.0 * shape[twist_dof].abs();
    assert!(
        (twist.twist_peak_to_peak / exact - 1.0).abs() < 1e-3,
        "twist peak-to-peak {} rad against {exact}",
        twist.twist_peak_to_peak
    );
    let lag = twist.twist_phase_deg.expect("a phase");
    let expected = if vertical * shape[twist_dof] > 0.0 {
        0.0
    } else {
        180.0
    };
    let off = (lag - expected).rem_euclid(360.0);
    assert!(off.min(360.0 - off) < 0.5, "lag {lag}° against {expected}°");

    let envelope = outcome.envelope.spans()[0].twist.expect("a twist envelope");
    let (at, largest) = (mesh.dofs.of_kind(DofKind::Twist))
        .map(|(node, d)| (node, shape[d].abs()))
        .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert!(
        (envelope.max_twist / largest - 1.0).abs() < 1e-8,
        "largest twist {} rad against {largest}",
        envelope.max_twist
    );
    assert_eq!(envelope.max_twist_at, mesh.nodes[at].x);
    let p2p = envelope.twist_peak_to_peak.expect("the last window");
    assert!(
        (p2p / (2.0 * largest) - 1.0).abs() < 1e-3,
        "{p2p} against {}",
        2.0 * largest
    );
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("torsion_outputs")
        .join(name)
}

#[test]
fn the_results_file_holds_the_twist_and_its_dof_map() {
    let (mode, _, period) = coupled_mode();
    let dir = scratch("file");
    let path = write_case(&dir, &case(mode, period / 40.0, 6.0 * period));
    let h5 = dir.join("results.h5");
    let csv = dir.join("csv");
    let (code, stdout, stderr) = gallop(&[
        "run",
        s(&path),
        "--out",
        s(&h5),
        "--json",
        "--meshio",
        "--csv",
        s(&csv),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();

    let record = read_transient(&h5).unwrap();
    let steps = record.time.len();
    let twist = read_twist_steps(&h5, 0, steps).unwrap();
    assert_eq!((twist.len(), twist[0].len()), (steps, record.nodes));
    // The envelope's largest twist is the field's largest |ϑ| inside the span.
    let largest = (twist.iter().flatten()).fold(0.0f64, |m, x| m.max(x.abs()));
    assert_eq!(json["spans"][0]["max_twist"].as_f64().unwrap(), largest);
    // Dead-ends hold the twist.
    assert!(twist
        .iter()
        .all(|row| row[0] == 0.0 && row[record.nodes - 1] == 0.0));

    let file = hdf5_pure::File::open(&h5).unwrap();
    let ds = file.dataset("transient/twist").unwrap();
    let attrs = ds.attrs().unwrap();
    assert_eq!(attrs["units"].as_str(), Some("rad"));
    let names = file.group("mesh").unwrap().attrs().unwrap()["dof_names"].clone();
    let names = names.as_strings().expect("dof_names").to_vec();
    assert_eq!(names.last().map(String::as_str), Some("twist"));
    let map = file.dataset("mesh/dof_map").unwrap().read_i64().unwrap();
    let columns = names.len();
    let section = Section::from_toml(&case(mode, 0.01, 1.0), "twisting span").unwrap();
    let state = gallop::statics::solve(&section).unwrap();
    let mesh = gallop::mesh::Mesh::new(&section, &state);
    for (node, row) in map.chunks(columns).enumerate() {
        let dof = mesh.dofs.dof(node, DofKind::Twist).map_or(-1, |d| d as i64);
        assert_eq!(row[columns - 1], dof, "node {node}");
    }

    let xdmf = std::fs::read_to_string(dir.join("results.xdmf")).unwrap();
    assert_eq!(
        xdmf.matches(r#"<Attribute Name="twist" AttributeType="Scalar" Center="Node">"#)
            .count(),
        steps
    );
    assert!(xdmf.contains("results.h5:/transient/twist|"));
    let series = hdf5_pure::File::open(dir.join("results.meshio.h5")).unwrap();
    let last = format!("steps/{}/twist", steps - 1);
    let copied = series.dataset(&last).unwrap().read_f64().unwrap();
    assert_eq!(copied, twist[steps - 1]);

    // monitors.csv: the mid-span monitor's twist column is the field's
    // twist at that node, sample for sample.
    let text = std::fs::read_to_string(csv.join("monitors.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "t_s",
            "span1_horizontal_m",
            "span1_vertical_m",
            "span1_twist_rad"
        ]
    );
    let mid = gallop::transient::Monitor::midspan(&mesh, 0).node;
    let rows: Vec<f64> = lines
        .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
        .collect();
    assert_eq!(rows.len(), steps);
    assert!(rows.iter().zip(&twist).all(|(c, field)| *c == field[mid]));
    assert!(rows.iter().any(|c| c.abs() > 0.1 * AMPLITUDE));

    // /modes/twist: the twist part of each stored mode shape, beside the
    // translations of /modes/shapes. The run starts from that mode, so its
    // initial twist is the stored twist shape times one factor.
    let modes = gallop::output::read_modes(&h5).unwrap().modes;
    assert_eq!(modes.twist.len(), modes.omega.len());
    let shape = &modes.twist[mode - 1];
    let scale = twist[0][mid] / shape[mid];
    assert!(scale.is_finite() && scale != 0.0);
    for (node, t) in shape.iter().enumerate() {
        let initial = twist[0][node];
        assert!(
            (scale * t - initial).abs() < 1e-12 * AMPLITUDE,
            "node {node}: {} against {initial}",
            scale * t
        );
    }
}

/// Without torsion keys nothing of the twist appears: no dataset, no
/// DOF-map column, no XDMF attribute, no JSON field.
#[test]
fn a_case_without_torsion_writes_no_twist() {
    let (mode, _, period) = coupled_mode();
    let text = case(mode, period / 40.0, 4.0 * period)
        .replace("torsional_stiffness = 800.0\npolar_inertia = 3.0e-4\n", "")
        .replace(
            "polar_inertia = 1.0e-3\neccentricity = 0.02\neccentricity_angle_deg = 30.0\n",
            "",
        )
        .replace(&format!("mode = {mode}"), "mode = 1");
    let dir = scratch("none");
    let path = write_case(&dir, &text);
    let h5 = dir.join("results.h5");
    let (code, stdout, stderr) = gallop(&["run", s(&path), "--out", s(&h5), "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let keys =
        |v: &serde_json::Value| -> Vec<String> { v.as_object().unwrap().keys().cloned().collect() };
    for member in [&json["monitors"][0], &json["spans"][0]] {
        assert!(
            !keys(member).iter().any(|k| k.contains("twist")),
            "{member}"
        );
    }
    let file = hdf5_pure::File::open(&h5).unwrap();
    assert!(file.dataset("transient/twist").is_err());
    let names = file.group("mesh").unwrap().attrs().unwrap()["dof_names"].clone();
    assert!(!names.as_strings().unwrap().iter().any(|n| n == "twist"));
    let xdmf = std::fs::read_to_string(dir.join("results.xdmf")).unwrap();
    assert!(!xdmf.contains("twist"));
    assert!(read_twist_steps(&h5, 0, 1).is_err());
    assert!(file.dataset("modes/twist").is_err());
}
