//! Several wires in one mesh and the interphase spacer (issues 18 and 23):
//! the modes of a line against the taut-string theory of two strings joined
//! at a point by a rod, and against its wires' modes computed one by one.
//!
//! Reference (derived here; the loaded string of Rayleigh, *The Theory of
//! Sound*, vol. 1, 2nd ed. 1894, ch. VI, with a point spring): two
//! identical taut strings (length l, tension H, mass m per length) side by
//! side, joined at x = a (b = l − a) by a rod along y (across the line) of
//! stiffness k and mass M, half at each end. Their out-of-plane (y) motion
//! splits into the in-phase half (w_A = w_B: the rod is not stretched, each
//! string carries M/2 at a) and the out-of-phase half (w_A = −w_B: the rod
//! stretches by 2 w(a), each string is held by a spring 2k to ground and
//! carries M/2). On either side of a, w = A sin kx and B sin k(l − x),
//! k = ω √(m/H); continuity and the point's equation of motion,
//! (M/2) ω² w(a) − s w(a) = H k [cot ka + cot kb] w(a) (s = 0 in phase,
//! 2k out of phase), give with ξ = k l, μ = M / (2 m l), κ = 2 k l / H:
//!
//! cot(ξ a/l) + cot(ξ b/l) = μ ξ − κ/ξ   (κ = 0 in phase),
//!
//! one root between consecutive poles (the right side minus the left rises
//! monotonically), plus ξ where both cotangents have a pole (a node at the
//! rod: the mode does not see it). A rigid rod (κ → ∞) pins the out-of-phase
//! half at a: ξ = nπ l/a and nπ l/b. With M = 0 the in-phase half is the
//! bare string, ξ = nπ: the in-phase modes keep their frequencies.
//!
//! The strings: the taut span of `tests/devices_support` (300 m, sag/span
//! 1/1000, 120 elements: a node at a third), its out-of-plane modes the
//! taut string to below 8e-5 for the lowest six.

mod cli_common;
mod devices_support;
mod loaded_string;
mod modal_support;

use devices_support::{string, EA, ELEMENTS, H, MASS, SPAN};
use gallop::assemble::LinearModel;
use gallop::mesh::{Family, Mesh};
use gallop::modal::{self, ModalOptions};
use gallop::model::line::Line;
use gallop::statics::{self, StaticState};
use std::f64::consts::PI;

/// Relative tolerance on a frequency: the discretisation error of the
/// strings' lowest modes at 120 elements is below 8e-5.
const TOLERANCE: f64 = 1e-4;

/// m, where the rod joins the strings (a node: 40 of 120 elements).
const AT: f64 = 1.0 / 3.0;

/// A line of the taut span twice, A at (y, z) = (0, 30) m and B 3 m
/// across at the same height, with `extra` appended.
fn two_strings(extra: &str) -> String {
    format!(
        r#"title = "two taut strings"
[conductor]
diameter = 0.03
mass_per_length = {MASS}
ea = {EA}
[tension]
horizontal = {H}
[mesh]
elements_per_span = {ELEMENTS}
[[support]]
x = 0.0
kind = "dead-end"
[[support]]
x = {SPAN}
kind = "dead-end"
[[phase]]
name = "A"
attachment = [[0.0, 30.0], [0.0, 30.0]]
[[phase]]
name = "B"
attachment = [[3.0, 30.0], [3.0, 30.0]]
{extra}"#
    )
}

/// A spacer at [`AT`] of `stiffness` (TOML: a number or "rigid") and
/// `mass` (kg).
fn spacer(stiffness: &str, mass: f64) -> String {
    format!(
        "[[interphase_spacer]]\nphases = [\"A\", \"B\"]\nspan = 1\nposition = {AT}\n\
         stiffness = {stiffness}\nmass = {mass}\n"
    )
}

/// The line's wires' static states and its assembled model.
fn line_model(text: &str) -> (Line, Vec<StaticState>, LinearModel) {
    let line = Line::from_toml(text, "test line").expect("valid line");
    let states: Vec<_> = (line.wires.iter())
        .map(|w| statics::solve(&w.section).expect("statics"))
        .collect();
    let wires: Vec<_> = line.wires.iter().map(|w| &w.section).zip(&states).collect();
    let model = LinearModel::of_mesh(Mesh::of_line(&wires, &line.spacers).expect("a line"));
    (line, states, model)
}

/// The pinned string's roots ξ = nπ/a ∪ nπ/b (a rigid rod, out of phase):
/// the pin parts the string into two fixed-fixed strings, so a ξ of both
/// lists (3π at a third) is a double root.
fn pinned_roots(a: f64, count: usize) -> Vec<f64> {
    let mut found: Vec<f64> = (1..=2 * count)
        .flat_map(|n| [n as f64 * PI / a, n as f64 * PI / (1.0 - a)])
        .collect();
    found.sort_by(f64::total_cmp);
    found.truncate(count);
    found
}

/// The two halves' roots merged, the lowest `count`.
fn merged(mut in_phase: Vec<f64>, out_of_phase: Vec<f64>, count: usize) -> Vec<f64> {
    in_phase.extend(out_of_phase);
    in_phase.sort_by(f64::total_cmp);
    in_phase.truncate(count);
    in_phase
}

/// The lowest `count` out-of-plane frequencies (rad/s) of the line.
fn out_of_plane(model: &LinearModel, count: usize) -> Vec<f64> {
    let modes = modal::solve(model, &ModalOptions::new(3 * count)).expect("modes");
    let omegas: Vec<f64> = (modes.modes.iter())
        .filter(|m| m.family == Family::OutOfPlane)
        .map(|m| m.omega)
        .take(count)
        .collect();
    assert_eq!(omegas.len(), count, "too few out-of-plane modes");
    omegas
}

/// Asserts the line's lowest out-of-plane frequencies are the roots `xi`.
fn assert_roots(found: &[f64], xi: &[f64], state: &StaticState, what: &str) {
    let (l, h, m) = string(state);
    let c = (h / m).sqrt() / l;
    for (n, (omega, xi)) in found.iter().zip(xi).enumerate() {
        let error = omega / (xi * c) - 1.0;
        assert!(
            error.abs() < TOLERANCE,
            "{what}: out-of-plane mode {} at {omega} rad/s, the strings' {} rad/s ({error:e})",
            n + 1,
            xi * c
        );
    }
}

/// The reference itself: κ = μ = 0 gives the bare string's nπ, and a
/// large κ tends to the pinned string's roots.
#[test]
fn the_reference_roots_have_their_limits() {
    for (n, xi) in loaded_string::roots(0.0, 0.0, AT, 6).iter().enumerate() {
        assert!((xi / ((n + 1) as f64 * PI) - 1.0).abs() < 1e-9, "root {xi}");
    }
    for (stiff, pinned) in loaded_string::roots(0.0, 1e9, AT, 6)
        .iter()
        .zip(pinned_roots(AT, 6))
    {
        assert!(
            (stiff / pinned - 1.0).abs() < 1e-6,
            "{stiff} against {pinned}"
        );
    }
}

/// A rigid rod without mass between two identical strings: the in-phase
/// modes keep the bare string's frequencies, the out-of-phase ones are the
/// string pinned at a third. Each of the lowest ten out-of-plane modes is
/// one of the merged lists.
#[test]
fn a_rigid_spacer_pins_the_out_of_phase_modes_and_leaves_the_in_phase_ones() {
    let (_, states, model) = line_model(&two_strings(&spacer("\"rigid\"", 0.0)));
    let count = 10;
    let bare: Vec<f64> = (1..=count).map(|n| n as f64 * PI).collect();
    let xi = merged(bare, pinned_roots(AT, count), count);
    assert_roots(&out_of_plane(&model, count), &xi, &states[0], "rigid rod");
}

/// An elastic rod of 20 kN/m (κ ≈ 20) with a tenth of a span's mass: the
/// in-phase modes follow the loaded string of half the rod's mass, the
/// out-of-phase ones the loaded string on a spring of twice the stiffness.
#[test]
fn an_elastic_spacer_with_mass_follows_the_two_half_problems() {
    let rod_mass = 0.1 * MASS * SPAN;
    let k = 2.0e4;
    let (_, states, model) = line_model(&two_strings(&spacer(&format!("{k}"), rod_mass)));
    let (l, h, m) = string(&states[0]);
    let (mu, kappa) = (rod_mass / (2.0 * m * l), 2.0 * k * l / h);
    let count = 10;
    let xi = merged(
        loaded_string::roots(mu, 0.0, AT, count),
        loaded_string::roots(mu, kappa, AT, count),
        count,
    );
    assert_roots(&out_of_plane(&model, count), &xi, &states[0], "elastic rod");
}

/// Without a spacer the wires are independent: the line's modes are its
/// wires' modes computed one by one (two different conductors, 12 modes
/// each), each carried by one wire alone.
#[test]
fn without_spacers_the_line_has_its_wires_modes() {
    let text = two_strings("").replace(
        "attachment = [[3.0, 30.0], [3.0, 30.0]]",
        "attachment = [[3.0, 25.0], [3.0, 25.0]]\n[phase.tension]\nhorizontal = 300000.0",
    );
    let (line, states, model) = line_model(&text);
    let line_modes = modal::solve(&model, &ModalOptions::new(24)).expect("modes");
    let mut single: Vec<(f64, usize)> = Vec::new();
    for (w, (wire, state)) in line.wires.iter().zip(&states).enumerate() {
        let alone = LinearModel::new(&wire.section, state);
        let modes = modal::solve(&alone, &ModalOptions::new(24)).expect("modes");
        single.extend(modes.modes.iter().map(|m| (m.omega, w)));
    }
    single.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (k, mode) in line_modes.modes.iter().enumerate() {
        let (omega, wire) = single[k];
        assert!(
            (mode.omega / omega - 1.0).abs() < 1e-8,
            "line mode {} at {} rad/s, the wires' {omega}",
            k + 1,
            mode.omega
        );
        let shares = model.line_shares(line_modes.shapes.col(k));
        assert!(
            (shares[wire] - 1.0).abs() < 1e-6,
            "line mode {} ({} rad/s) is not wire {wire}'s alone: {shares:?}",
            k + 1,
            mode.omega
        );
    }
}

/// `gallop modes --json` of a line: per mode its phase and participation
/// (shares summing to 1); an out-of-phase mode of the spacer case is
/// carried half by each wire.
#[test]
fn modes_json_of_a_line_gives_each_modes_participation() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("phases_spacer_json");
    let case = cli_common::write_case(&dir, &two_strings(&spacer("2.0e4", 0.0)));
    let (code, out, err) =
        cli_common::gallop(&["modes", case.to_str().unwrap(), "--count", "8", "--json"]);
    assert_eq!(code, 0, "{err}");
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    let modes = report["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 8);
    for m in modes {
        let shares: Vec<f64> = (m["participation"].as_array().unwrap().iter())
            .map(|s| s.as_f64().unwrap())
            .collect();
        assert_eq!(shares.len(), 2);
        assert!(
            (shares.iter().sum::<f64>() - 1.0).abs() < 1e-12,
            "{shares:?}"
        );
        assert!(["A", "B"].contains(&m["phase"].as_str().unwrap()));
    }
    // The lowest out-of-plane mode is in phase (the rod is not stretched)
    // and not degenerate: each string carries half.
    let first = (modes.iter())
        .find(|m| m["family"] == "out-of-plane")
        .expect("an out-of-plane mode");
    let share = first["participation"][0].as_f64().unwrap();
    assert!((share - 0.5).abs() < 1e-6, "{share}");
    let (code, out, _) = cli_common::gallop(&["modes", case.to_str().unwrap(), "--count", "4"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("1 interphase spacers") && out.contains("phase"),
        "{out}"
    );
}

/// The spacer's keys are refused naming `interphase_spacer[k].<key>`, from
/// the library and with exit 2 from the CLI.
#[test]
fn bad_spacer_keys_are_named() {
    let key = |extra: &str| match Line::from_toml(&two_strings(extra), "bad") {
        Ok(_) => String::new(),
        Err(e) => e.key().unwrap_or_default().to_string(),
    };
    let good = spacer("1.0e4", 5.0);
    for (bad, named) in [
        (
            good.replace("position = 0.3333333333333333", "position = 1.0"),
            "interphase_spacer[1].position",
        ),
        (
            good.replace("span = 1", "span = 2"),
            "interphase_spacer[1].span",
        ),
        (
            good.replace("\"B\"]", "\"C\"]"),
            "interphase_spacer[1].phases",
        ),
        (
            good.replace("\"B\"]", "\"A\"]"),
            "interphase_spacer[1].phases",
        ),
        (
            good.replace("[\"A\", \"B\"]", "[\"A\"]"),
            "interphase_spacer[1].phases",
        ),
        (
            good.replace("1.0e4", "-1.0"),
            "interphase_spacer[1].stiffness",
        ),
        (
            good.replace("1.0e4", "\"stiff\""),
            "interphase_spacer[1].stiffness",
        ),
        (
            good.replace("mass = 5", "mass = -5"),
            "interphase_spacer[1].mass",
        ),
    ] {
        assert_eq!(key(&bad), named, "{bad}");
    }
    assert!(key(&good).is_empty(), "the good spacer is refused");
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("phases_spacer_bad");
    let case = cli_common::write_case(
        &dir,
        &two_strings(&good.replace("position = 0.3333333333333333", "position = 0.0")),
    );
    let (code, _, err) = cli_common::gallop(&["modes", case.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("interphase_spacer[1].position"), "{err}");
    // A single-conductor case has no phases to join.
    let single = devices_support::case(&spacer("1.0e4", 5.0));
    let err = gallop::model::Section::from_toml(&single, "single").unwrap_err();
    assert_eq!(err.key(), Some("interphase_spacer"));
}

/// The modes of the shipped line with spacers (four wires, 1,592 DOFs)
/// analyse its model once (`tests/symbolic_once.rs` for a section), and
/// the in-plane antisymmetric modes of span 2, with a node at the mid-span
/// rods, keep the frequency they have without spacers.
#[test]
fn the_shipped_spacer_line_is_analysed_once_and_keeps_its_mid_span_nodes() {
    let path = std::path::Path::new("meshes/lines/three-phase-vertical-spacers.toml");
    let line = Line::from_file(path).expect("shipped line");
    assert_eq!(line.spacers.len(), 4);
    let states: Vec<_> = (line.wires.iter())
        .map(|w| statics::solve(&w.section).expect("statics"))
        .collect();
    let wires: Vec<_> = line.wires.iter().map(|w| &w.section).zip(&states).collect();
    let before = gallop::linalg::symbolic_analyses();
    let model = LinearModel::of_mesh(Mesh::of_line(&wires, &line.spacers).expect("a line"));
    let mut options = ModalOptions::new(16);
    options.method = modal::Method::Lanczos;
    let with = modal::solve(&model, &options).expect("modes");
    assert_eq!(gallop::linalg::symbolic_analyses() - before, 1);
    let free = LinearModel::of_mesh(Mesh::of_line(&wires, &[]).expect("a line"));
    let without = modal::solve(&free, &ModalOptions::new(16)).expect("modes");
    let antisymmetric_in_plane = |modes: &modal::Modes| -> Vec<f64> {
        (modes.modes.iter())
            .filter(|m| m.family == Family::InPlane && m.symmetry == modal::Symmetry::Antisymmetric)
            .filter(|m| model.mesh.line_of_span(m.span) < 3 && m.omega > 1.8)
            .map(|m| m.omega)
            .collect()
    };
    let (a, b) = (
        antisymmetric_in_plane(&with),
        antisymmetric_in_plane(&without),
    );
    assert!(!a.is_empty() && !b.is_empty(), "{a:?} {b:?}");
    for omega in a {
        assert!(
            (omega / b[0] - 1.0).abs() < 1e-6,
            "{omega} against {}",
            b[0]
        );
    }
}
