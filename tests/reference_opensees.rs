//! gallop's linear model against the OpenSees reference of issue 22
//! (tests/reference/opensees_span.json, written by
//! tests/reference/opensees_span.py: a chain of corotational trusses,
//! geometrically exact, tension and compression, Newmark average
//! acceleration, no damping) on the 300 m reference span, from the same
//! velocity starts V₀ sin(nπx/l) and at the same elements and step.
//!
//! The linear model is right at small amplitude; at the table's large
//! amplitudes it is not, and docs/nonlinear.md records by how much (the
//! ignored test prints that table: `cargo test --release --test
//! reference_opensees -- --ignored --nocapture`).

mod dof_trace;

use dof_trace::Trace;
use gallop::mesh::DofKind;
use gallop::model::Section;
use gallop::transient::Transient;
use serde_json::Value;

const REFERENCE: &str = include_str!("reference/opensees_span.json");

/// The same quantities from either model: N, and m from the static state.
#[derive(Debug, Clone, Copy)]
struct Extremes {
    max_tension: f64,
    min_tension: f64,
    up: f64,
    down: f64,
}

/// The reference runs at `elements` and `dt`.
fn reference_runs(elements: u64, dt: f64) -> Vec<Value> {
    let all: Value = serde_json::from_str(REFERENCE).unwrap();
    (all["runs"].as_array().unwrap().iter())
        .filter(|r| r["elements"].as_u64() == Some(elements) && r["dt"].as_f64() == Some(dt))
        .cloned()
        .collect()
}

/// OpenSees's extremes; up/down along the start's direction (z in-plane,
/// y out-of-plane) at the first antinode.
fn opensees(run: &Value) -> Extremes {
    let axis = match run["start"]["direction"].as_str().unwrap() {
        "in-plane" => "z",
        _ => "y",
    };
    let a = &run["antinode"];
    Extremes {
        max_tension: run["max_tension"]["value"].as_f64().unwrap(),
        min_tension: run["min_tension"]["value"].as_f64().unwrap(),
        up: a[format!("up_{axis}")].as_f64().unwrap(),
        down: a[format!("down_{axis}")].as_f64().unwrap(),
    }
}

/// gallop's linear model from the start of `run`, at its elements, step and
/// duration; up/down of the start's DOF at the node nearest l/(2n).
fn linear(run: &Value) -> Extremes {
    let start = &run["start"];
    let n = start["half_waves"].as_u64().unwrap();
    let text = include_str!("reference/span-300m.toml").replace(
        "elements_per_span = 200",
        &format!("elements_per_span = {}", run["elements"]),
    ) + &format!(
        "[solver]\nscheme = \"newmark\"\ndt = {}\nduration = {}\n\
         [initial]\nkind = \"velocity\"\namplitude = {}\nhalf_waves = {n}\ndirection = {}\n",
        run["dt"], run["duration"], start["amplitude"], start["direction"]
    );
    let mut transient = Transient::prepare(Section::from_toml(&text, "opensees").unwrap()).unwrap();
    let mesh = &transient.model.mesh;
    let elements = run["elements"].as_u64().unwrap();
    let node = mesh.spans[0].nodes.start + (elements / (2 * n)) as usize;
    let kind = match start["direction"].as_str().unwrap() {
        "in-plane" => DofKind::InPlane,
        _ => DofKind::OutOfPlane,
    };
    let mut trace = Trace::new(mesh.dofs.dof(node, kind).unwrap());
    let outcome = transient.run(&mut trace, |_| {}).unwrap();
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    Extremes {
        max_tension: outcome.max_tension(),
        min_tension: outcome.min_tension(),
        up: trace.values.iter().copied().fold(0.0, f64::max),
        down: trace.values.iter().copied().fold(0.0, f64::min),
    }
}

/// Goal: at V₀ = 0.05 m/s (n = 1, 100 elements, dt 0.01 s, 60 s) the
/// linear model is the exact geometry's small-amplitude limit: the mid-span
/// amplitude (half its peak-to-peak) within 1 % of OpenSees's, the largest
/// tension within 0.1 %, the least within 0.3 %. Measured when written:
/// amplitude 0.01857 m against 0.01858 m; 25.748 kN against 25.744 kN;
/// 24.509 kN against 24.470 kN (the dynamic drop below the static 25.0 kN,
/// 491 N against 530 N, differs by 8 %); OpenSees oscillates about a point
/// 0.67 mm below the static one (up 0.0179, down −0.0192 m), the linear
/// model about the static one (0.0186, −0.0185 m): the quadratic terms of
/// the sagged span's stretch, which the linear model drops.
#[test]
fn linear_matches_opensees_at_small_amplitude() {
    let run = (reference_runs(100, 0.01).into_iter())
        .find(|r| r["start"]["amplitude"].as_f64() == Some(0.05))
        .expect("the V0 = 0.05 m/s reference run");
    let (o, l) = (opensees(&run), linear(&run));
    let close = |a: f64, b: f64, tol: f64, what: &str| {
        assert!(
            (a / b - 1.0).abs() < tol,
            "{what}: linear {a}, OpenSees {b}"
        );
    };
    close(l.up - l.down, o.up - o.down, 1e-2, "mid-span peak-to-peak");
    close(l.max_tension, o.max_tension, 1e-3, "max tension");
    close(l.min_tension, o.min_tension, 3e-3, "min tension");
}

/// Prints the linear model against OpenSees at every start (200 elements,
/// dt 0.005 s, 60 s): the table of docs/nonlinear.md. Asserts only what
/// the linear model is known to miss (issue 22): the n = 2 tension swing.
#[test]
#[ignore = "about a minute; prints docs/nonlinear.md's table"]
fn linear_against_opensees_table() {
    println!("| start | max tension OpenSees / linear [kN] | min tension OpenSees / linear [kN] | antinode up OpenSees / linear [m] | antinode down OpenSees / linear [m] |");
    println!("|---|---|---|---|---|");
    for run in reference_runs(200, 0.005) {
        let (o, l) = (opensees(&run), linear(&run));
        let s = &run["start"];
        println!(
            "| n = {}, V0 = {} m/s, {} | {:.2} / {:.2} | {:.2} / {:.2} | {:.3} / {:.3} | {:.3} / {:.3} |",
            s["half_waves"],
            s["amplitude"],
            s["direction"].as_str().unwrap(),
            o.max_tension / 1e3,
            l.max_tension / 1e3,
            o.min_tension / 1e3,
            l.min_tension / 1e3,
            o.up,
            l.up,
            o.down,
            l.down
        );
        if s["half_waves"] == 2 {
            // The antisymmetric mode does not stretch the span to first order.
            assert!(l.max_tension - 25_300.0 < 0.2 * (o.max_tension - 25_300.0));
        }
    }
}
