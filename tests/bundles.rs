//! The equivalent bundle (`[conductor] bundle`, issue 24, docs/bundles.md)
//! against the bundle's torsional string equation, written here.
//!
//! Reference: n subconductors of mass m_s, polar inertia I_s, torsional
//! stiffness GJ_s and tension T_s on a circle of radius r about the
//! bundle's axis, held by rigid spacers. A twist ϑ(x) moves subconductor i
//! by r ϑ along the circle and tilts it by r ϑ′, so its tension resists the
//! twist with T_s r² ϑ′ per unit length (Nigol & Buchan, "Conductor
//! galloping, part II: torsional mechanism", IEEE Trans. PAS-100(2), 1981):
//!
//!   n (GJ_s + T_s r²) ϑ″ = n (I_s + m_s r²) ϑ̈,
//!
//! so between held ends ω_n = (nπ/L₀) √((GJ_s + T_s r²)/(I_s + m_s r²)),
//! L₀ the conductor's length, r = s / (2 sin(π/n)) for spacing s. The
//! bundle's sway is one subconductor's whatever their number (n T_s over
//! n m_s).
//!
//! Sketch: one level 300 m span between dead-ends, each subconductor
//! 1.6 kg/m at a horizontal tension giving sag/span 1/100 (T differs from
//! H by at most 0.08 % along the span), 200 elements.

mod modal_support;

use gallop::error::CaseError;
use gallop::mesh::Family;
use gallop::modal::{self, ModalOptions};
use gallop::model::Section;
use modal_support::{build, level_case, G};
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

/// The span's case with `conductor` keys added to `[conductor]`.
fn case(conductor: &str) -> String {
    level_case(&[SPAN], (0.0, 0.0), MASS, 3e7, TENSION, 200).replacen(
        "[tension]",
        &format!("torsional_stiffness = {GJ}\npolar_inertia = {INERTIA}\n{conductor}\n[tension]"),
        1,
    )
}

fn bundle(count: usize) -> String {
    case(&format!(
        "bundle = {{ count = {count}, spacing = {SPACING}, orientation_deg = 45.0 }}"
    ))
}

/// The lowest `count` frequencies (rad/s) of `family`, and L₀.
fn frequencies(text: &str, family: Family, count: usize) -> (Vec<f64>, f64) {
    let (_, state, model) = build(text);
    let modes = modal::solve(&model, &ModalOptions::new(40)).expect("modes");
    let omegas: Vec<f64> = (modes.modes.iter())
        .filter(|m| m.family == family)
        .map(|m| m.omega)
        .take(count)
        .collect();
    assert_eq!(omegas.len(), count, "{family:?}: {omegas:?}");
    (omegas, state.spans[0].catenary.unstretched_length)
}

/// A twin and a quad bundle's first three torsional frequencies within
/// 0.5 % of the string equation's (measured: within 2.1e-4 for both, the
/// tension's rise along the sagging span and the sag's L₀ being most of
/// it), and the tension's lever is what sets them: 5.5 (twin) and 7.8
/// (quad) times the frequency of the subconductors' GJ alone.
#[test]
fn bundle_torsional_frequencies_follow_the_subconductors_tension_at_the_radius() {
    for count in [2, 4] {
        let r = SPACING / (2.0 * (PI / count as f64).sin());
        let (omegas, l0) = frequencies(&bundle(count), Family::Torsional, 3);
        let stiffness = count as f64 * (GJ + TENSION * r * r);
        let inertia = count as f64 * (INERTIA + MASS * r * r);
        for (n, omega) in omegas.iter().enumerate() {
            let k = (n + 1) as f64 * PI / l0;
            let exact = k * (stiffness / inertia).sqrt();
            assert!(
                (omega / exact - 1.0).abs() < 5e-3,
                "{count} subconductors, n = {}: FE {omega} against {exact}",
                n + 1
            );
            let gj_alone = k * (GJ / inertia).sqrt() * (count as f64).sqrt();
            assert!(omega / gj_alone > 5.0, "{omega} {gj_alone}");
        }
    }
}

/// The chain carries n subconductors at n times the tension: its sway is
/// one subconductor's (the same ratio of tension to mass), to 1e-9 of the
/// single conductor's frequencies in the same model (measured: below 1e-14).
#[test]
fn the_bundle_sways_as_one_subconductor() {
    let (single, _) = frequencies(&case(""), Family::OutOfPlane, 3);
    for count in [2, 4] {
        let (omegas, _) = frequencies(&bundle(count), Family::OutOfPlane, 3);
        for (n, (omega, alone)) in omegas.iter().zip(&single).enumerate() {
            assert!(
                (omega / alone - 1.0).abs() < 1e-9,
                "{count}: n = {}: {omega} against one subconductor's {alone}",
                n + 1
            );
        }
    }
}

fn key(text: &str) -> String {
    match Section::from_toml(text, "bundle case") {
        Err(CaseError::Invalid { key, .. } | CaseError::Parse { key: Some(key), .. }) => key,
        other => panic!("expected a key error, got {other:?}"),
    }
}

#[test]
fn bad_bundle_keys_are_named() {
    assert_eq!(
        key(&case("bundle = { count = 9, spacing = 0.45 }")),
        "conductor.bundle.count"
    );
    assert_eq!(
        key(&case("bundle = { count = 2, spacing = -0.45 }")),
        "conductor.bundle.spacing"
    );
    assert_eq!(
        key(&case("bundle = { count = 2, spacing = 0.45, sides = 3 }")),
        "conductor.bundle.sides"
    );
    let no_twist = level_case(&[SPAN], (0.0, 0.0), MASS, 3e7, TENSION, 20).replacen(
        "[tension]",
        "bundle = { count = 2, spacing = 0.45 }\n[tension]",
        1,
    );
    assert_eq!(key(&no_twist), "conductor.torsional_stiffness");
    // `[aero]` on a bundle is accepted since the subconductors'
    // aerodynamics (tests/bundle_aero.rs); one table per subconductor.
    let one_table = bundle(2) + "[aero]\nsubconductor_tables = [\"aero/a.toml\"]\n";
    assert_eq!(key(&one_table), "aero.subconductor_tables");
}

/// The shipped quad case: the keys are one subconductor's and the section
/// carries four (mass, EA, strength, horizontal tension), at the quad's
/// radius s/√2; its pendulum (20 kg, 0.3 m arm, g/a above the bare twist's
/// ω²) raises the first torsional frequency.
#[test]
fn the_shipped_quad_case_is_four_subconductors() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/quad-bundle-300m.toml");
    let section = Section::from_file(std::path::Path::new(path)).expect("valid case");
    let b = section.bundle.as_ref().expect("a bundle");
    assert_eq!(b.count, 4);
    assert!((b.radius - 0.45 / 2f64.sqrt()).abs() < 1e-15);
    let c = &section.conductor;
    assert_eq!(
        (c.mass_per_length, c.ea, c.rated_strength),
        (4.0 * 1.511, 4.0 * 3.16085e7, Some(4.0 * 123400.0))
    );
    assert_eq!(
        section.tension,
        gallop::model::TensionTarget::Horizontal(4.0 * 25000.0)
    );
    let first_torsional = |section: &Section| {
        let state = gallop::statics::solve(section).expect("statics");
        let model = gallop::assemble::LinearModel::new(section, &state);
        let modes = modal::solve(&model, &ModalOptions::new(10)).expect("modes");
        (modes.modes.iter())
            .find(|m| m.family == Family::Torsional)
            .expect("a torsional mode")
            .omega
    };
    let mut bare = section.clone();
    bare.pendulums.clear();
    bare.torsional_dampers.clear();
    assert!(first_torsional(&section) > 1.05 * first_torsional(&bare));
}
