//! The nonlinear chain does not depend on where its span lies: the chain
//! keeps its node positions relative to the span's left support, so a span
//! 30 km from the origin steps as the same span at the origin does (issue
//! 22: with global coordinates of 3e4 m the Newton increment floored at
//! 3.5e-12 m, above the step's 1e-13 m tolerance, and the first step
//! failed).
//!
//! Reference: translation invariance of the equations of motion (the
//! physics has no origin); the origin run is the reference.

use gallop::model::Section;
use gallop::nonlinear::run::{run, Outcome};
use gallop::transient::Transient;
use std::sync::atomic::AtomicBool;

/// The 300 m reference span (tests/reference/span-300m.toml) at
/// 100 elements with its supports shifted by `x0` m along the line, started
/// with 0.5 m/s in-plane sin(πx/l), 5 s of Newmark at dt 0.01 s.
fn outcome(x0: f64) -> Outcome {
    let text = include_str!("reference/span-300m.toml")
        .replace("elements_per_span = 200", "elements_per_span = 100")
        .replace("x = 0.0", &format!("x = {:.1}", x0))
        .replace("x = 300.0", &format!("x = {:.1}", x0 + 300.0))
        + "[solver]\nscheme = \"newmark\"\ngeometry = \"nonlinear\"\ndt = 0.01\nduration = 5.0\n\
           [initial]\nkind = \"velocity\"\namplitude = 0.5\n";
    let transient = Transient::prepare(Section::from_toml(&text, "far").unwrap()).unwrap();
    assert_eq!(transient.state.spans[0].left[0], x0);
    run(&transient, &AtomicBool::new(false)).unwrap()
}

/// Goal: the span at x = 30 km runs (the first step converges) and gives
/// the origin span's tensions, mid-span extremes and support reactions to
/// round-off.
#[test]
fn a_span_30_km_from_the_origin_runs_as_at_the_origin() {
    let (near, far) = (outcome(0.0), outcome(30_000.0));
    assert_eq!(near.steps, far.steps);
    let close = |a: f64, b: f64, scale: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-9 * scale,
            "{what}: {a} at the origin, {b} at 30 km"
        );
    };
    let (s, t) = (near.spans[0], far.spans[0]);
    eprintln!("origin {s:?}\n30 km  {t:?}");
    close(s.max_tension, t.max_tension, s.max_tension, "max tension");
    close(s.min_tension, t.min_tension, s.max_tension, "min tension");
    assert_eq!(s.slack, t.slack);
    let (m, n) = (&near.monitors[0], &far.monitors[0]);
    let swing = m.vertical_max - m.vertical_min;
    assert!(swing > 0.1, "{m:?}");
    close(m.vertical_max, n.vertical_max, swing, "mid-span up");
    close(m.vertical_min, n.vertical_min, swing, "mid-span down");
    for (a, b) in near.supports.iter().zip(&far.supports) {
        for i in 0..3 {
            close(a.run.max[i], b.run.max[i], s.max_tension, "reaction max");
            close(a.run.min[i], b.run.min[i], s.max_tension, "reaction min");
        }
    }
}
