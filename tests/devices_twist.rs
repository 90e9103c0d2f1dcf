//! The twist's devices (issue 24): a detuning pendulum (`[[pendulum]]`)
//! and a torsional damper (`[[torsional_damper]]`) on the taut span of
//! `tests/devices_support`, each against the exact frequency equation of
//! strings carrying the device at a point, derived here.
//!
//! **Pendulum.** The conductor's sway w (tension H, mass m per length, span
//! l) and twist ϑ (GJ, polar inertia I per length, length L₀) are two
//! strings that meet only at the pendulum: a mass M on an arm a hanging
//! straight down (γ = −90°) moves by (w + a ϑ) along +y, so at the point
//!
//!   [K_w(ω) − ω² M      −ω² S        ] [w]
//!   [−ω² S        K_ϑ(ω) + k_g − ω² J] [ϑ] = 0,
//!
//! S = M a, J = M a², k_g = M g a, and K(ω) = T k (cot k x₁ + cot k x₂)
//! the point dynamic stiffness of a string of tension T and density μ,
//! k = ω √(μ/T), held at distances x₁, x₂ from the point (Rayleigh's loaded
//! string, as `tests/devices_point_mass.rs`). Multiplied through by
//! sin k x₁ sin k x₂ the determinant has no poles:
//!
//!   F(ω) = [H k_w sin k_w l − ω² M s_w] [GJ k_ϑ sin k_ϑ L₀ + (k_g − ω² J) s_ϑ]
//!          − ω⁴ S² s_w s_ϑ,   s = sin k x₁ sin k x₂,
//!
//! whose sign changes are the coupled frequencies.
//!
//! **Torsional damper.** The twist obeys the string equation with GJ for
//! the tension and I for the mass, so a rotational dashpot c at x = a is
//! the translational damper of `tests/devices_damper.rs` with
//! η = c / √(GJ I): η sinh(z a/L₀) sinh(z b/L₀) + sinh z = 0,
//! λ = z √(GJ/I) / L₀ (Krenk, J. Appl. Mech. 67, 2000).

mod modal_support;
mod stability_support;

mod devices_support;

use devices_support::{string, string_root, with_conductor};
use faer::c64;
use gallop::mesh::Family;
use gallop::modal::{self, ModalOptions};
use gallop::model::Section;
use modal_support::{build, G};
use stability_support::full_eigenvalues;
use std::f64::consts::PI;

/// N·m²/rad and kg·m²/m of the conductor.
const GJ: f64 = 100.0;
const INERTIA: f64 = 3.0e-4;

fn torsion_keys() -> String {
    format!("torsional_stiffness = {GJ}\npolar_inertia = {INERTIA}\n")
}

/// The sign changes of `f` on (0, `top`], bisected to 1e-13 relative.
fn roots(f: impl Fn(f64) -> f64, top: f64) -> Vec<f64> {
    let steps = 20_000;
    let at = |i: usize| top * i as f64 / steps as f64;
    let mut found = Vec::new();
    for i in 1..steps {
        let (mut lo, mut hi) = (at(i), at(i + 1));
        if f(lo) * f(hi) > 0.0 {
            continue;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if f(lo) * f(mid) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        found.push(0.5 * (lo + hi));
    }
    found
}

/// A 2 kg pendulum on a 0.2 m arm hanging at mid-span: every coupled
/// sway–twist frequency below 15 rad/s within 0.5 % of the root of F
/// (measured: five roots, within 2.6e-5), and the first torsional one
/// moved by more than 5 % (measured 12 %) from the bare span's
/// (nπ/L₀) √(GJ/I).
#[test]
fn a_pendulum_at_mid_span_detunes_the_twist_as_the_loaded_strings() {
    let (mass, arm) = (2.0, 0.2);
    let text = with_conductor(
        &torsion_keys(),
        &format!(
            "[[pendulum]]\nspan = 1\nposition = 0.5\nmass = {mass}\narm = {arm}\nangle_deg = -90.0\n"
        ),
    );
    let (_, state, model) = build(&text);
    let (l, h, m) = string(&state);
    let l0 = state.spans[0].catenary.unstretched_length;
    let (s, j, k_g) = (mass * arm, mass * arm * arm, mass * G * arm);
    let f = |omega: f64| {
        let kw = omega * (m / h).sqrt();
        let kt = omega * (INERTIA / GJ).sqrt();
        let sw = (kw * l / 2.0).sin().powi(2);
        let st = (kt * l0 / 2.0).sin().powi(2);
        let w = h * kw * (kw * l).sin() - omega * omega * mass * sw;
        let t = GJ * kt * (kt * l0).sin() + (k_g - omega * omega * j) * st;
        w * t - omega.powi(4) * s * s * sw * st
    };
    let top = 15.0;
    let exact = roots(f, top);
    assert!(exact.len() >= 3, "{exact:?}");
    let modes = modal::solve(&model, &ModalOptions::new(60)).expect("modes");
    let found: Vec<f64> = (modes.modes.iter())
        .filter(|mode| mode.family != Family::InPlane && mode.omega < top)
        .map(|mode| mode.omega)
        .collect();
    assert_eq!(found.len(), exact.len(), "FE {found:?}, exact {exact:?}");
    for (fe, x) in found.iter().zip(&exact) {
        assert!((fe / x - 1.0).abs() < 5e-3, "FE {fe} against {x}");
    }
    let bare_twist = PI / l0 * (GJ / INERTIA).sqrt();
    let first_torsional = (modes.modes.iter())
        .find(|mode| mode.family == Family::Torsional)
        .expect("a torsional mode")
        .omega;
    assert!(
        (first_torsional / bare_twist - 1.0).abs() > 0.05,
        "{first_torsional} against the bare {bare_twist}"
    );
}

/// The damper's distance from the left support, a fraction of the span.
const POSITION: f64 = 0.05;

/// A rotational dashpot near a support at the optimum of the first
/// torsional mode (κ = η π a/l = 1) and below it (κ = 0.3): the model's
/// complex eigenvalue within 1e-4 of the twist string's, its damping ratio
/// within 1e-3 (relative), as the translational damper's (measured: λ
/// within 2e-6, ζ within 6e-5; ζ = 2.6 % at κ = 1).
#[test]
fn a_torsional_damper_damps_the_first_twist_mode_as_the_exact_string() {
    for kappa in [1.0, 0.3] {
        let eta = kappa / (PI * POSITION);
        let c = eta * (GJ * INERTIA).sqrt();
        let text = with_conductor(
            &torsion_keys(),
            &format!(
                "[damping]\nratio = 0.0\n[[torsional_damper]]\nspan = 1\nposition = {POSITION}\nc = {c}\n"
            ),
        );
        let (_, state, model) = build(&text);
        let l0 = state.spans[0].catenary.unstretched_length;
        let (k, mass) = modal::dense::dense_matrices(&model);
        let eigenvalues = full_eigenvalues(&mass, &modal::dense::dense_damping(&model), &k);
        let exact = string_root(eta, POSITION, 1) * ((GJ / INERTIA).sqrt() / l0);
        let found = *eigenvalues
            .iter()
            .min_by(|x, y| (**x - exact).norm().total_cmp(&(**y - exact).norm()))
            .unwrap();
        let ratio = |l: c64| -l.re / l.norm();
        assert!(
            ((found - exact) / exact).norm() < 1e-4,
            "κ = {kappa}: model λ = {found:?}, exact {exact:?}"
        );
        assert!(
            (ratio(found) / ratio(exact) - 1.0).abs() < 1e-3,
            "κ = {kappa}: model ζ = {}, exact {}",
            ratio(found),
            ratio(exact)
        );
    }
}

fn key(text: &str) -> String {
    match Section::from_toml(text, "devices") {
        Err(gallop::error::CaseError::Invalid { key, .. }) => key,
        other => panic!("expected a key error, got {other:?}"),
    }
}

#[test]
fn bad_device_keys_are_named() {
    let pendulum =
        "[[pendulum]]\nspan = 1\nposition = 0.5\nmass = 2.0\narm = 0.2\nangle_deg = -90.0\n";
    // Without torsion both devices are refused.
    assert_eq!(key(&devices_support::case(pendulum)), "pendulum[1]");
    let damper = "[[torsional_damper]]\nspan = 1\nposition = 0.5\nc = 1.0\n";
    assert_eq!(key(&devices_support::case(damper)), "torsional_damper[1]");
    let twist = |extra: &str| key(&with_conductor(&torsion_keys(), extra));
    assert_eq!(
        twist(&pendulum.replace("arm = 0.2", "arm = 0.0")),
        "pendulum[1].arm"
    );
    assert_eq!(
        twist(&pendulum.replace("span = 1", "span = 2")),
        "pendulum[1].span"
    );
    assert_eq!(
        twist(&damper.replace("position = 0.5", "position = 1.0")),
        "torsional_damper[1].position"
    );
    assert_eq!(
        twist(&damper.replace("c = 1.0", "c = -1.0")),
        "torsional_damper[1].c"
    );
}
