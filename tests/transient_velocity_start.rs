//! `[initial] kind = "velocity"`: the static state moving with
//! V₀ sin(nπx/l) on every span.
//!
//! Reference: a start whose velocity is one mode's shape excites that mode
//! alone, q(t) = (V₀/ω) sin ωt at its antinode. The antisymmetric in-plane
//! modes of a level shallow span do not stretch it, so their shapes are
//! sin(nπx/l), n even, at the taut-string frequency ω_n = (nπ/l) √(H/m)
//! (Irvine, *Cable Structures*, MIT Press 1981, §3.2.1); so are the
//! out-of-plane modes, every n (Irvine §3.2). Newmark's average acceleration
//! conserves ½vᵀMv + ½qᵀKq exactly, so the sampled peak is V₀/ω to the
//! sampling (1 − cos(ω dt/2) < 1e-5 here).

mod cli_common;
mod dof_trace;

use dof_trace::Trace;
use gallop::mesh::DofKind;
use gallop::model::Section;
use gallop::transient::Transient;
use std::f64::consts::PI;

/// The issue-22 reference span (300 m level, H = 25 kN, m = 2.375 kg/m,
/// EA = 1e8 N), no damping, at 100 elements.
fn case(initial: &str) -> String {
    include_str!("reference/span-300m.toml")
        .replace("elements_per_span = 200", "elements_per_span = 100")
        + "[solver]\nscheme = \"newmark\"\ndt = 0.005\nduration = 12.0\n"
        + initial
}

/// Runs `text`; the histories (m) of the `kind` DOF at the nodes nearest
/// the fractions `at` of the span.
fn histories(text: &str, kind: DofKind, at: &[f64]) -> Vec<Vec<f64>> {
    let section = Section::from_toml(text, "velocity start").unwrap();
    let mut run = Transient::prepare(section).unwrap();
    let nodes = run.model.mesh.spans[0].nodes.clone();
    let elements = (nodes.end - nodes.start - 1) as f64;
    at.iter()
        .map(|&s| {
            let node = nodes.start + (s * elements).round() as usize;
            let dof = run.model.mesh.dofs.dof(node, kind).unwrap();
            let mut trace = Trace::new(dof);
            let outcome = run.run(&mut trace, |_| {}).unwrap();
            assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
            trace.values
        })
        .collect()
}

/// Asserts the single mode's peak `peak` (m) is `expected` (m) within 0.3 %.
fn assert_peak(peak: f64, expected: f64, what: &str) {
    assert!(
        (peak / expected - 1.0).abs() < 3e-3,
        "{what} {peak} m against V0/omega = {expected} m"
    );
}

fn largest(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// ω_n = (nπ/l) √(H/m) of the reference span.
fn string_omega(n: f64) -> f64 {
    n * PI / 300.0 * (25_000.0f64 / 2.375).sqrt()
}

/// Goal: n = 2 in-plane at V₀ = 0.05 m/s excites the antisymmetric mode
/// alone: the quarter-span node peaks at V₀/ω₂ (0.02327 m) within 0.3 %
/// (the catenary's tension varies by 0.5 % along the span, the mesh's
/// frequency error is 3e-4), and mid-span, its node, stays below 0.3 % of it.
#[test]
fn antisymmetric_in_plane_start_is_one_mode() {
    let v0 = 0.05;
    let text = case(&format!(
        "[initial]\nkind = \"velocity\"\namplitude = {v0}\nhalf_waves = 2\n"
    ));
    let h = histories(&text, DofKind::InPlane, &[0.25, 0.5]);
    let expected = v0 / string_omega(2.0);
    assert_peak(largest(&h[0]), expected, "quarter-span peak");
    assert!(
        largest(&h[1]) < 3e-3 * expected,
        "mid-span moved {} m",
        largest(&h[1])
    );
    // Positive velocity on the first half-wave: the quarter point rises first.
    assert!(h[0][1] > 0.0);
}

/// Goal: n = 1 out-of-plane at V₀ = 0.05 m/s: mid-span swings to V₀/ω₁
/// (0.04654 m) within 0.3 %, and nothing moves in-plane at first order.
#[test]
fn out_of_plane_start_is_the_swinging_mode() {
    let v0 = 0.05;
    let text = case(&format!(
        "[initial]\nkind = \"velocity\"\namplitude = {v0}\ndirection = \"out-of-plane\"\n"
    ));
    let w = histories(&text, DofKind::OutOfPlane, &[0.5]);
    let v = histories(&text, DofKind::InPlane, &[0.5]);
    let expected = v0 / string_omega(1.0);
    assert_peak(largest(&w[0]), expected, "mid-span swing");
    assert!(
        largest(&v[0]) < 1e-12,
        "in-plane moved {} m",
        largest(&v[0])
    );
}

/// Goal: the velocity keys are checked and named.
#[test]
fn bad_velocity_keys_exit_2_naming_them() {
    // [initial] is validated with the [solver] it belongs to.
    let three = concat!(
        include_str!("reference/span-300m.toml"),
        "[solver]\nduration = 1.0\n"
    );
    cli_common::rejects(
        &format!("{three}\n[initial]\nkind = \"velocity\"\namplitude = 1.0\nhalf_waves = 0\n"),
        2,
        &["initial.half_waves", "at least 1"],
    );
    cli_common::rejects(
        &format!(
            "{three}\n[initial]\nkind = \"velocity\"\namplitude = 1.0\ndirection = \"sideways\"\n"
        ),
        2,
        &["direction", "in-plane", "out-of-plane"],
    );
    cli_common::rejects(
        &format!("{three}\n[initial]\nkind = \"mode\"\nmode = 1\nhalf_waves = 2\n"),
        2,
        &["initial.half_waves", "kind = \"velocity\""],
    );
    cli_common::rejects(
        &format!("{three}\n[initial]\nkind = \"velocity\"\namplitude = -1.0\n"),
        2,
        &["initial.amplitude"],
    );
}

/// Goal: more half sines than the mesh resolves (two elements each) are
/// refused by `gallop run`, naming the key.
#[test]
fn unresolved_half_waves_exit_2() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("velocity_half_waves");
    let text = case("[initial]\nkind = \"velocity\"\namplitude = 0.05\nhalf_waves = 51\n");
    let path = cli_common::write_case(&dir, &text);
    let (code, _, err) = cli_common::gallop(&["run", path.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("initial.half_waves") && err.contains("elements_per_span is 100"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}
