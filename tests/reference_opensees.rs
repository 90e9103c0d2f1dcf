//! gallop's linear and nonlinear models against the OpenSees reference of
//! issue 22
//! (tests/reference/opensees_span.json, written by
//! tests/reference/opensees_span.py: a chain of corotational trusses,
//! geometrically exact, tension and compression, Newmark average
//! acceleration, no damping) on the 300 m reference span, from the same
//! velocity starts V₀ sin(nπx/l) and at the same elements and step.
//!
//! The linear model is right at small amplitude; at the table's large
//! amplitudes it is not, and docs/nonlinear.md records by how much. The
//! nonlinear model (`[solver] geometry = "nonlinear"`, tension-only bars)
//! must match the converged large-amplitude runs (issue 22, validation 2).
//! The ignored tests print docs/nonlinear.md's tables: `cargo test
//! --release --test reference_opensees -- --ignored --nocapture`.

mod dof_trace;

use dof_trace::Trace;
use gallop::mesh::DofKind;
use gallop::model::Section;
use gallop::transient::Transient;
use serde_json::Value;
use std::sync::atomic::AtomicBool;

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

/// The reference case with the start, elements, step and duration of
/// `run`, in `geometry` ("linear" or "nonlinear"), monitored at OpenSees's
/// antinode (label `antinode`).
fn case_text(run: &Value, geometry: &str) -> String {
    let start = &run["start"];
    include_str!("reference/span-300m.toml").replace(
        "elements_per_span = 200",
        &format!("elements_per_span = {}", run["elements"]),
    ) + &format!(
        "[solver]\nscheme = \"newmark\"\ngeometry = \"{geometry}\"\ndt = {}\nduration = {}\n\
         [initial]\nkind = \"velocity\"\namplitude = {}\nhalf_waves = {}\ndirection = {}\n\
         [[monitor]]\nspan = 1\nposition = {}\nlabel = \"antinode\"\n",
        run["dt"],
        run["duration"],
        start["amplitude"],
        start["half_waves"],
        start["direction"],
        run["antinode"]["x"].as_f64().unwrap() / 300.0
    )
}

/// gallop's nonlinear model from the start of `run`, at its elements, step
/// and duration; up/down along the start's direction at OpenSees's antinode,
/// and the slack element-steps.
fn nonlinear(run: &Value) -> (Extremes, usize) {
    let text = case_text(run, "nonlinear");
    let transient = Transient::prepare(Section::from_toml(&text, "opensees").unwrap()).unwrap();
    let outcome = gallop::nonlinear::run::run(&transient, &AtomicBool::new(false)).unwrap();
    let m = (outcome.monitors.iter())
        .find(|m| m.label == "antinode")
        .unwrap();
    let (up, down) = match run["start"]["direction"].as_str().unwrap() {
        "in-plane" => (m.vertical_max, m.vertical_min),
        _ => (m.horizontal_max, m.horizontal_min),
    };
    let s = outcome.spans[0];
    let extremes = Extremes {
        max_tension: s.max_tension,
        min_tension: s.min_tension,
        up,
        down,
    };
    (extremes, s.slack)
}

/// The reference run of `start` (half waves, V₀ m/s, direction) at
/// (`elements`, `dt`).
fn reference_run(start: (u64, f64, &str), elements: u64, dt: f64) -> Value {
    (reference_runs(elements, dt).into_iter())
        .find(|r| {
            let s = &r["start"];
            s["half_waves"].as_u64() == Some(start.0)
                && s["amplitude"].as_f64() == Some(start.1)
                && s["direction"].as_str() == Some(start.2)
        })
        .expect("the reference run")
}

/// gallop's linear model from the start of `run`, at its elements, step and
/// duration; up/down of the start's DOF at the node nearest l/(2n).
fn linear(run: &Value) -> Extremes {
    let start = &run["start"];
    let n = start["half_waves"].as_u64().unwrap();
    let text = case_text(run, "linear");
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

/// Goal (issue 22, validation 2): at the large amplitudes where OpenSees's
/// corotational truss stays in tension (so a tension-only cable is the same
/// model), the nonlinear chain at the same resolution (200 elements,
/// dt 0.005 s, 60 s) matches it: the largest tension within 3 %, the
/// antinode's up and down extremes within 5 %. The starts: n = 2 at
/// 3 m/s and n = 1 at 2 m/s in-plane, n = 1 at 3 m/s out-of-plane; n = 2
/// is converged to 2.5 % in tension and 1 % in the extremes over four
/// resolutions (docs/nonlinear.md § Convergence of the reference).
#[test]
fn nonlinear_matches_opensees_at_large_amplitude() {
    for start in [
        (2, 3.0, "in-plane"),
        (1, 2.0, "in-plane"),
        (1, 3.0, "out-of-plane"),
    ] {
        let run = reference_run(start, 200, 0.005);
        let (o, (g, slack)) = (opensees(&run), nonlinear(&run));
        eprintln!("{start:?}: OpenSees {o:?}\n            gallop   {g:?}");
        let close = |a: f64, b: f64, tol: f64, what: &str| {
            assert!(
                (a / b - 1.0).abs() < tol,
                "{start:?} {what}: nonlinear {a}, OpenSees {b}"
            );
        };
        close(g.max_tension, o.max_tension, 0.03, "max tension");
        close(g.up, o.up, 0.05, "antinode up");
        close(g.down, o.down, 0.05, "antinode down");
        assert_eq!(slack, 0, "{start:?}: OpenSees stays in tension");
    }
}

/// Goal: where the truss goes into compression (n = 1, V₀ = 3 m/s: −3.3 …
/// −3.8 kN over the reference's resolutions) the tension-only chain goes
/// slack instead: it reports slack element-steps and a least tension of
/// exactly 0, never a negative one. The compression-carrying truss is
/// another model there, so the chain is compared with OpenSees's
/// tension-only variant instead, at the one resolution where that run
/// finished (100 elements, dt 0.01 s; measured 18 Dec 2026 and recorded in
/// tests/reference/README.md, not converged: it blew up at 200 elements):
/// largest tension 54.87 kN within 3 %, antinode 1.124 / −1.050 m within
/// 5 %, its 408 slack element-steps within 5 %. Measured when written:
/// 54.868 kN, 1.1241 / −1.0498 m, 408.
#[test]
fn nonlinear_goes_slack_where_the_truss_compresses() {
    let run = reference_run((1, 3.0, "in-plane"), 100, 0.01);
    let (o, (g, slack)) = (opensees(&run), nonlinear(&run));
    eprintln!("OpenSees {o:?}\ngallop   {g:?}, {slack} slack element-steps");
    assert!(o.min_tension < 0.0);
    assert_eq!(g.min_tension, 0.0);
    let close = |a: f64, b: f64, tol: f64, what: &str| {
        assert!(
            (a / b - 1.0).abs() < tol,
            "{what}: nonlinear {a}, OpenSees tension-only {b}"
        );
    };
    close(g.max_tension, 54_870.0, 0.03, "max tension");
    close(g.up, 1.124, 0.05, "antinode up");
    close(g.down, -1.050, 0.05, "antinode down");
    close(slack as f64, 408.0, 0.05, "slack element-steps");
}

/// Prints the nonlinear model against OpenSees at every start and at both
/// resolutions of every start ((100, 0.01 s) and (200, 0.005 s)), and the
/// 3 m/s in-plane starts at (400, 0.005 s) and (200, 0.0025 s): the
/// nonlinear table and its convergence in docs/nonlinear.md.
#[test]
#[ignore = "several minutes; prints docs/nonlinear.md's nonlinear table"]
fn nonlinear_against_opensees_table() {
    println!("| start | elements, dt [s] | max tension OpenSees / nonlinear [kN] | min tension OpenSees / nonlinear [kN] | antinode up OpenSees / nonlinear [m] | antinode down OpenSees / nonlinear [m] | slack element-steps |");
    println!("|---|---|---|---|---|---|---|");
    for (elements, dt) in [(100, 0.01), (200, 0.005), (200, 0.0025), (400, 0.005)] {
        for run in reference_runs(elements, dt) {
            let (o, (g, slack)) = (opensees(&run), nonlinear(&run));
            let s = &run["start"];
            println!(
                "| n = {}, V0 = {} m/s, {} | {elements}, {dt} | {:.2} / {:.2} | {:.2} / {:.2} | {:.3} / {:.3} | {:.3} / {:.3} | {slack} |",
                s["half_waves"],
                s["amplitude"],
                s["direction"].as_str().unwrap(),
                o.max_tension / 1e3,
                g.max_tension / 1e3,
                o.min_tension / 1e3,
                g.min_tension / 1e3,
                o.up,
                g.up,
                o.down,
                g.down
            );
        }
    }
}
