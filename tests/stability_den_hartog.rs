//! The finite-element onset of galloping against Den Hartog's closed form
//! (Den Hartog 1932; e.g. Blevins, *Flow-Induced Vibration*, 2nd ed. 1990,
//! ch. 4), and the 1-DOF onset itself.
//!
//! Goal: a uniform level span with C_L(0) = 0, dC_D/dα = 0 and a negative
//! Den Hartog coefficient H = dC_L/dα + C_D carries, at rest in a horizontal
//! wind, the vertical aerodynamic damping ½ρDU·H per unit length, uniform
//! along the span; with the consistent mass and load both on the same
//! elements, an in-plane mode's modal damping is 2ζω + ½ρDU·H/m, which
//! vanishes at U_c = 4 m ζ ω / (−ρ D H). The FE onset differs only by the
//! mean drag's swing of the span plane (a few tenths of a degree at U_c
//! here) and the tension change it brings: within 1 %.

mod stability_support;

use gallop::aero::{den_hartog_coefficient, onset_speed, Coefficients, QuasiSteady, Wind};
use gallop::mesh::Family;
use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};
use stability_support::{level_span, sine_lift, DIAMETER, RHO};

#[test]
fn first_in_plane_mode_onset_matches_the_closed_form_within_one_percent() {
    // H = −2 + 1 = −1 per rad; structural damping 0.5 %.
    let text = level_span(&sine_lift(1.0, -2.0), 60, 0.005, 0.0, 1.0);
    let section = Section::from_toml(&text, "test").unwrap();
    let analysis = Stability::prepare(section, 0.0, StabilityOptions::default()).unwrap();
    let speeds: Vec<f64> = (0..=30).map(|i| 0.5 * i as f64).collect();
    let scan = analysis.scan(&speeds).unwrap();
    let first = scan
        .branches
        .iter()
        .find(|b| b.mode.family == Family::InPlane)
        .unwrap();
    // The case's ζ, not the model's own: the closed form is independent of
    // the damping the scan builds.
    let (mass, zeta) = (1.628 + 0.5, 0.005);
    let closed = 4.0 * mass * zeta * first.mode.omega / (-RHO * DIAMETER * (-2.0 + 1.0));
    let fe = first.onset_speed.expect("the in-plane mode gallops");
    assert!(
        ((fe - closed) / closed).abs() < 0.01,
        "FE onset {fe} m/s, closed form {closed} m/s"
    );
    // The scan's closed-form column (its own coefficient from the spline
    // through the 5° table, its mode's structural ratio) against the FE
    // onset it is printed beside.
    let reported = first.closed_form_onset.unwrap();
    assert!(
        ((reported - fe) / fe).abs() < 0.01,
        "closed-form column {reported} vs FE onset {fe} m/s"
    );
    // Out-of-plane modes take 2·½ρDU C_D of drag damping: never unstable.
    for b in scan
        .branches
        .iter()
        .filter(|b| b.mode.family == Family::OutOfPlane)
    {
        assert!(b.onset_speed.is_none(), "mode {} gallops", b.mode.index);
    }
}

/// U (m/s) where the 1-DOF damping 2mζω − J_zz(U) vanishes, J_zz(U) the
/// vertical velocity derivative of the quasi-steady force model
/// (`QuasiSteady::jacobian`, not the closed form) for `table`, air density
/// `rho` (kg/m³) and diameter `diameter` (m); bisection to 1e-10 m/s over
/// (0, 1000) m/s.
fn zero_of_the_force_models_damping(
    table: &Coefficients,
    (mass, zeta, omega): (f64, f64, f64),
    rho: f64,
    diameter: f64,
) -> f64 {
    let damping = |u: f64| {
        let wind = Wind {
            speed: u,
            incidence: 0.0,
            air_density: rho,
        };
        let jzz = QuasiSteady::new(table.clone(), &wind, diameter, 0.0).jacobian(0.0, 0.0)[1][1];
        2.0 * mass * zeta * omega - jzz
    };
    let (mut lo, mut hi) = (0.0, 1000.0);
    assert!(damping(lo) > 0.0 && damping(hi) < 0.0);
    while hi - lo > 1e-10 {
        let mid = 0.5 * (lo + hi);
        if damping(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The sine-lift table with drag `cd` and lift slope `slope` at α = 0.
fn sine_table(cd: f64, slope: f64) -> Coefficients {
    let text = level_span(&sine_lift(cd, slope), 4, 0.005, 0.0, 1.0);
    Section::from_toml(&text, "test").unwrap().aero.unwrap()
}

/// Two published worked examples of the 1-DOF onset, reproduced from their
/// inputs, both by the closed form and as the zero of the force model's
/// damping (whose 1-DOF damping depends on H = dC_L/dα + C_D alone, so the
/// split of H between drag and lift slope below is free).
///
/// 1. EN 1991-1-4 Annex E.2, v_CG = 2 Sc n b / a_G with Sc = 2 δ_s m / (ρ b²)
///    and δ_s = 2πζ, worked in "Tutorial 4.2. Structural Effects of Wind
///    Loading According to EN 1991-1-4", Structural Wind Engineering WS20-21,
///    Chair of Structural Analysis, TU Munich (R. Wüchner, M. Péntek,
///    A. Kodakkal; github.com/mpentek/SWELecture, Ex04WindEffOnStructHighrise,
///    commit 4e505a3): a 60 m square section, ζ = 1.5 %, n = 46/600 Hz,
///    m = 150 kg/m³ × 60 m × 60 m, ρ = 1.2 kg/m³, a_G = 1.2 (Table E.7). The
///    notebook prints Sc = 23.562 and v_CG = 180.642 m/s. With ω = 2πn this
///    is U_c = 4 m ζ ω / (ρ b a_G): a_G is −H.
/// 2. The "iced conductor" example of the flow-induced-vibration notes in
///    github.com/djeada/Computational-Fluid-Dynamics-CFD-Resources
///    (notes/applied_mechanics/fluid_loading/flow_induced_vibrations.md,
///    commit 15a827c): D = 0.05 m, m = 2.5 kg/m, f = 1 Hz, ζ = 0.5 %,
///    dC_L/dα = −3.0, C_D = 1.2, ρ = 1.225 kg/m³; printed U_g = 2.85 m/s.
#[test]
fn published_worked_examples_of_the_one_dof_onset_are_reproduced() {
    use std::f64::consts::TAU;
    // 1. The Eurocode tutorial, printed to three decimals.
    let (b, zeta, n, rho, a_g) = (60.0, 0.015, 46.0 / 600.0, 1.2, 1.2);
    let mass = 150.0 * b * b;
    let scruton = 2.0 * (TAU * zeta) * mass / (rho * b * b);
    assert!((scruton - 23.562).abs() < 5e-4, "Sc = {scruton}");
    let omega = TAU * n;
    let closed = onset_speed(mass, zeta, omega, rho, b, -a_g).unwrap();
    assert!((closed - 180.642).abs() < 5e-4, "v_CG = {closed} m/s");
    let table = sine_table(1.0, -a_g - 1.0);
    let h = den_hartog_coefficient(&table, 0.0);
    assert!((h + a_g).abs() < 1e-5, "H = {h}");
    // The table's own H (spline slope within 1e-6 of the sine's).
    let own = onset_speed(mass, zeta, omega, rho, b, h).unwrap();
    let zero = zero_of_the_force_models_damping(&table, (mass, zeta, omega), rho, b);
    assert!((zero - own).abs() < 1e-9 * own, "{zero} vs {own} m/s");
    // 2. The iced conductor, printed to two decimals.
    let (d, mass, omega, zeta, rho) = (0.05, 2.5, TAU * 1.0, 0.005, 1.225);
    let table = sine_table(1.2, -3.0);
    let h = den_hartog_coefficient(&table, 0.0);
    assert!((h + 1.8).abs() < 1e-5, "H = {h}");
    let closed = onset_speed(mass, zeta, omega, rho, d, h).unwrap();
    assert!((closed - 2.85).abs() < 5e-3, "U_g = {closed} m/s");
    let zero = zero_of_the_force_models_damping(&table, (mass, zeta, omega), rho, d);
    assert!(
        (zero - closed).abs() < 1e-9 * closed,
        "{zero} vs {closed} m/s"
    );
}

/// The 1-DOF equation itself: m z̈ + (2mζω − J_zz(U)) ż + mω² z = 0. Its
/// damping vanishes where 2mζω = J_zz(U), which must equal
/// `aero::onset_speed` from the same inputs. Inputs: the iced Drake above
/// (m = 2.128 kg/m, D = 40 mm), f = 0.2 Hz, ζ = 0.5 %, ρ = 1.25 kg/m³, and a
/// D-shaped-ice-like H = −0.8 per rad (C_D = 1.2, dC_L/dα = −2.0).
#[test]
fn one_dof_onset_is_the_zero_of_the_force_models_damping() {
    let (mass, zeta, omega) = (2.128, 0.005, 2.0 * std::f64::consts::PI * 0.2);
    // Constant C_D with a lift slope of −2 at α = 0: the sine table.
    let table = sine_table(1.2, -2.0);
    let lo = zero_of_the_force_models_damping(&table, (mass, zeta, omega), RHO, DIAMETER);
    // The table's own H (its spline slope at 0 is −2 to about 1e-6).
    let h = den_hartog_coefficient(&table, 0.0);
    assert!((h + 0.8).abs() < 1e-5, "{h}");
    let closed = onset_speed(mass, zeta, omega, RHO, DIAMETER, h).unwrap();
    // By hand: 4 · 2.128 · 0.005 · 1.2566 / (1.25 · 0.040 · 0.8) = 1.3370 m/s.
    assert!((closed - 1.3370).abs() < 1e-4, "{closed}");
    assert!(
        (lo - closed).abs() < 1e-9 * closed,
        "zero of the damping {lo} m/s, closed form {closed} m/s"
    );
    // A drag-only section (H = C_D > 0) has no onset.
    assert!(onset_speed(mass, zeta, omega, RHO, DIAMETER, 1.2).is_none());
}
