//! A bundle as its subconductors (`[conductor] bundle.model =
//! "subconductors"`, issue 24, docs/bundles.md § The two formulations):
//! n subconductor chains joined by rigid spacer frames, against the
//! equivalent bundle and the bundle's torsional string.
//!
//! Reference (written here, as in tests/bundles.rs): n subconductors of
//! mass m_s, polar inertia I_s, torsional stiffness GJ_s and tension T_s on
//! a circle of radius r, held by rigid spacers. A twist ϑ(x) of the bundle
//! moves subconductor i by r ϑ along the circle and tilts it by r ϑ′ against
//! its tension (Nigol & Buchan, IEEE Trans. PAS-100(2), 1981):
//!
//!   n (GJ_s + T_s r²) ϑ″ = n (I_s + m_s r²) ϑ̈,
//!
//! so between dead-ends ω_k = (kπ/L₀) √((GJ_s + T_s r²)/(I_s + m_s r²)).
//! The model's spacers clamp each subconductor's twist to the frame's only
//! at the spacers: between them a subconductor's own GJ_s twist is free, so
//! the GJ_s term is exact only with close spacers; T_s r² acts all along
//! (the subconductors' translations carry the bundle's turn between
//! spacers). The bundle's sway and plunge move every subconductor alike:
//! they are one subconductor's modes exactly (the frames carry no load).
//!
//! Sketch: one level 300 m span between dead-ends, subconductor 1.6 kg/m at
//! sag/span 1/100, GJ_s = 100 N·m², I_s = 2.7e-4 kg·m²/m, spacing 0.45 m
//! (twin r = 0.225 m, quad r = 0.318 m), 200 elements, spacers every 50 m
//! unless a test says otherwise.

mod modal_support;

use gallop::assemble::LinearModel;
use gallop::error::CaseError;
use gallop::mesh::{DofKind, Mesh};
use gallop::modal::{self, ModalOptions, Modes};
use gallop::model::line::Line;
use gallop::model::Section;
use gallop::statics;
use modal_support::{level_case, G};
use std::f64::consts::PI;

const SPAN: f64 = 300.0;
/// kg/m, one subconductor.
const MASS: f64 = 1.6;
/// N, one subconductor's horizontal tension: sag/span = 1/100.
const TENSION: f64 = MASS * G * SPAN * 100.0 / 8.0;
/// N·m²/rad and kg·m²/m, one subconductor.
const GJ: f64 = 100.0;
const INERTIA: f64 = 2.7e-4;
/// m between neighbouring subconductors.
const SPACING: f64 = 0.45;
const ORIENTATION_DEG: f64 = 45.0;
const ELEMENTS: usize = 200;

fn radius(count: usize) -> f64 {
    SPACING / (2.0 * (PI / count as f64).sin())
}

/// The span's case: a bundle of `count` in formulation `model`, with
/// `extra` appended (spacer tables).
fn case(count: usize, model: &str, extra: &str) -> String {
    let bundle = format!(
        "torsional_stiffness = {GJ}\npolar_inertia = {INERTIA}\nbundle = {{ count = {count}, \
         spacing = {SPACING}, orientation_deg = {ORIENTATION_DEG}, model = \"{model}\" }}\n\
         [tension]"
    );
    level_case(&[SPAN], (0.0, 0.0), MASS, 3e7, TENSION, ELEMENTS).replacen("[tension]", &bundle, 1)
        + extra
}

fn spaced(every: f64) -> String {
    format!("[spacers]\nevery = {every}\n")
}

/// The equivalent bundle's lowest `count` modes.
fn equivalent(count: usize, modes: usize) -> Modes {
    let section = Section::from_toml(&case(count, "equivalent", ""), "equivalent").unwrap();
    let state = statics::solve(&section).expect("statics");
    let model = LinearModel::new(&section, &state);
    modal::solve(&model, &ModalOptions::new(modes)).expect("modes")
}

/// The subconductor model of `text`: its model, lowest `count` modes and
/// a subconductor's unstretched length L₀ (m).
fn subconductors(text: &str, count: usize) -> (LinearModel, Modes, f64) {
    let line = Line::from_toml(text, "subconductors").expect("valid case");
    assert_eq!(line.bundle.as_ref().map(|b| b.count), Some(line.wires.len()));
    let states: Vec<_> = (line.wires.iter())
        .map(|w| statics::solve(&w.section).expect("statics"))
        .collect();
    let model = LinearModel::of_mesh(Mesh::of_line_case(&line, &states));
    let modes = modal::solve(&model, &ModalOptions::new(count)).expect("modes");
    (model, modes, states[0].spans[0].catenary.unstretched_length)
}

/// How a mode of the subconductor model moves the bundle, summed over the
/// span's nodes: the common in-plane and out-of-plane motion, the bundle's
/// turn (the mean tangential translation r Θ), and the rest (the
/// subconductors against each other beyond a rigid section).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Motion {
    Plunge,
    Sway,
    Twist,
    Other,
}

fn motion(mesh: &Mesh, shape: faer::ColRef<'_, f64>, count: usize) -> Motion {
    let x = |node: usize, kind: DofKind| mesh.dofs.dof(node, kind).map_or(0.0, |d| shape[d]);
    let mut energy = [0.0; 4];
    for k in mesh.lines[0].nodes.clone() {
        let (mut plunge, mut sway, mut turn) = (0.0, 0.0, 0.0);
        let moves: Vec<(f64, f64, f64)> = (0..count)
            .map(|s| {
                let node = mesh.lines[s].nodes.start + k;
                let c = (ORIENTATION_DEG.to_radians()) + 2.0 * PI * s as f64 / count as f64;
                let (v, w) = (x(node, DofKind::InPlane), x(node, DofKind::OutOfPlane));
                // (y, z) ≈ (w, v) on a level span; the turn's direction at c.
                (v, w, -c.sin() * w + c.cos() * v)
            })
            .collect();
        for &(v, w, t) in &moves {
            plunge += v / count as f64;
            sway += w / count as f64;
            turn += t / count as f64;
        }
        let rest: f64 = (0..count)
            .map(|s| {
                let c = (ORIENTATION_DEG.to_radians()) + 2.0 * PI * s as f64 / count as f64;
                let (v, w, _) = moves[s];
                let dv = v - plunge - turn * c.cos();
                let dw = w - sway + turn * c.sin();
                dv * dv + dw * dw
            })
            .sum();
        let n = count as f64;
        for (e, add) in energy
            .iter_mut()
            .zip([n * plunge * plunge, n * sway * sway, n * turn * turn, rest])
        {
            *e += add;
        }
    }
    let largest = (0..4).max_by(|&a, &b| energy[a].total_cmp(&energy[b])).unwrap();
    [Motion::Plunge, Motion::Sway, Motion::Twist, Motion::Other][largest]
}

/// The twin and the quad, spacers every 50 m: the lowest 10 frequencies of
/// the two formulations agree within 1 % (issue 24's validation; measured:
/// within 6e-4), mode for mode in ascending order.
#[test]
fn the_two_formulations_agree_on_the_lowest_ten_frequencies() {
    for count in [2, 4] {
        let reference = equivalent(count, 10);
        let (_, full, _) = subconductors(&case(count, "subconductors", &spaced(50.0)), 10);
        for (k, (a, b)) in full.modes.iter().zip(&reference.modes).enumerate() {
            let gap = a.omega / b.omega - 1.0;
            eprintln!("{count}: mode {} {} {} {gap:e}", k + 1, a.omega, b.omega);
            assert!(gap.abs() < 1e-2, "{count}: mode {}: {a:?} against {b:?}", k + 1);
        }
    }
}

/// The bundle's torsional frequencies of the subconductor model against
/// the string equation of the reference, within 0.5 % with spacers every
/// 25 m (measured: within …); the twist modes are those whose motion is
/// mostly the bundle's turn.
#[test]
fn subconductor_twist_follows_the_tension_at_the_radius() {
    for count in [2, 4] {
        let r = radius(count);
        let (model, full, l0) = subconductors(&case(count, "subconductors", &spaced(25.0)), 12);
        let twists: Vec<f64> = (full.modes.iter().enumerate())
            .filter(|(k, _)| motion(&model.mesh, full.shapes.col(*k), count) == Motion::Twist)
            .map(|(_, m)| m.omega)
            .take(3)
            .collect();
        assert_eq!(twists.len(), 3, "{count}: {twists:?}");
        for (k, omega) in twists.iter().enumerate() {
            let exact = (k + 1) as f64 * PI / l0
                * ((GJ + TENSION * r * r) / (INERTIA + MASS * r * r)).sqrt();
            eprintln!("{count}: twist {} {omega} {exact} {:e}", k + 1, omega / exact - 1.0);
            assert!(
                (omega / exact - 1.0).abs() < 5e-3,
                "{count}: twist {}: {omega} against {exact}",
                k + 1
            );
        }
    }
}

/// Sway and plunge move the subconductors alike, so the rigid frames carry
/// nothing: those modes are one subconductor's (the single conductor with
/// its own twist), to 1e-8 (measured: …).
#[test]
fn the_bundle_sways_and_plunges_as_one_subconductor() {
    let single = case(2, "equivalent", "").replace(
        &format!(
            "bundle = {{ count = 2, spacing = {SPACING}, orientation_deg = {ORIENTATION_DEG}, \
             model = \"equivalent\" }}\n"
        ),
        "",
    );
    let section = Section::from_toml(&single, "single").unwrap();
    assert!(section.bundle.is_none());
    let state = statics::solve(&section).unwrap();
    let alone = modal::solve(
        &LinearModel::new(&section, &state),
        &ModalOptions::new(6),
    )
    .unwrap();
    let translations: Vec<f64> = (alone.modes.iter())
        .filter(|m| m.family != gallop::mesh::Family::Torsional)
        .map(|m| m.omega)
        .collect();
    for count in [2, 4] {
        let (model, full, _) = subconductors(&case(count, "subconductors", &spaced(50.0)), 12);
        let alike: Vec<f64> = (full.modes.iter().enumerate())
            .filter(|(k, _)| {
                let m = motion(&model.mesh, full.shapes.col(*k), count);
                m == Motion::Sway || m == Motion::Plunge
            })
            .map(|(_, m)| m.omega)
            .collect();
        assert!(alike.len() >= 3, "{count}: {alike:?}");
        for (a, b) in alike.iter().zip(&translations).take(3) {
            eprintln!("{count}: {a} {b} {:e}", a / b - 1.0);
            assert!((a / b - 1.0).abs() < 1e-8, "{count}: {a} against {b}");
        }
    }
}

fn key(text: &str) -> String {
    let found = match Line::from_toml(text, "bundle case") {
        Err(e) => e,
        Ok(_) => match Section::from_toml(text, "bundle case") {
            Err(e) => e,
            Ok(_) => panic!("accepted: {text}"),
        },
    };
    match found {
        CaseError::Invalid { key, .. } | CaseError::Parse { key: Some(key), .. } => key,
        other => panic!("expected a key error, got {other:?}"),
    }
}

#[test]
fn bad_subconductor_keys_are_named() {
    let sub = |extra: &str| case(2, "subconductors", extra);
    assert_eq!(key(&case(2, "strands", "")), "conductor.bundle.model");
    assert_eq!(key(&sub("")), "spacers");
    assert_eq!(key(&sub(&spaced(-5.0))), "spacers.every");
    assert_eq!(key(&sub("[spacers]\nevery = 50.0\nmass = -1.0\n")), "spacers.mass");
    let spacer = |body: &str| sub(&format!("[[spacer]]\n{body}\n"));
    assert_eq!(key(&spacer("span = 2\nposition = 0.5")), "spacer[1].span");
    assert_eq!(key(&spacer("span = 1\nposition = 1.0")), "spacer[1].position");
    assert_eq!(
        key(&spacer("span = 1\nposition = 0.5\nmass = -2.0")),
        "spacer[1].mass"
    );
    let pendulum = "[[pendulum]]\nspan = 1\nposition = 0.5\nmass = 2.0\narm = 0.2\nangle_deg = -90.0\n";
    assert_eq!(key(&sub(&(spaced(50.0) + pendulum))), "pendulum");
    // The single-section commands refuse the subconductor model.
    match Section::from_toml(&sub(&spaced(50.0)), "bundle case") {
        Err(CaseError::Invalid { key, .. }) => assert_eq!(key, "conductor.bundle.model"),
        other => panic!("{other:?}"),
    }
    // The equivalent model takes massless spacers, refuses their mass, and
    // spacers need a bundle.
    let eq = |extra: &str| case(2, "equivalent", extra);
    assert!(Section::from_toml(&eq(&spaced(50.0)), "eq").is_ok());
    assert_eq!(key(&eq("[spacers]\nevery = 50.0\nmass = 8.0\n")), "spacers.mass");
    let single = level_case(&[SPAN], (0.0, 0.0), MASS, 3e7, TENSION, 20) + &spaced(50.0);
    assert_eq!(key(&single), "spacers");
    // A suspension tower is refused in the subconductor model.
    let towers = level_case(&[SPAN, SPAN], (2.0, 20.0), MASS, 3e7, TENSION, 20).replacen(
        "[tension]",
        &format!(
            "torsional_stiffness = {GJ}\nbundle = {{ count = 2, spacing = {SPACING}, \
             model = \"subconductors\" }}\n[tension]"
        ),
        1,
    ) + &spaced(50.0);
    assert_eq!(key(&towers), "support[2].kind");
}
