//! A viscous dashpot to ground near a support (`[[damper]]`) against the
//! exact complex eigenvalue of a taut string with a point dashpot.
//!
//! Reference: Krenk, "Vibrations of a taut cable with an external damper",
//! J. Appl. Mech. 67 (2000) 772–776; its small-distance asymptote is the
//! universal curve of Pacheco, Fujino & Sulekh, J. Struct. Eng. 119(6)
//! (1993) 1961–1979. Derived here: a string of length l, tension H and mass
//! m per length, a dashpot c at x = a (b = l − a), motion ∝ e^{λt}. On
//! either side w = A sinh γx and w = B sinh γ(l − x), γ = λ √(m/H); at the
//! massless dashpot H [w′(a⁺) − w′(a⁻)] = c λ w(a), so with z = γ l and
//! η = c / √(H m) (the dashpot over the string's impedance)
//!
//! η sinh(z a/l) sinh(z b/l) + sinh z = 0,   λ = z √(H/m) / l,
//!
//! solved by Newton from the undamped root z = i nπ. Mode n's damping ratio
//! is ζ = −Re λ / |λ|; for a/l ≪ 1 it follows ζ / (a/l) ≈ κ / (1 + κ²),
//! κ = η n π a/l, largest (½) at κ = 1.
//!
//! Sketch: the taut span of `tests/devices_support` (300 m, sag/span
//! 1/1000, 120 elements, a node at the dashpot), no structural damping; the
//! model's complex eigenvalues are those of its dense first-order system
//! (M, C, K). Its discretisation error at the first mode is about 4e-6.

mod modal_support;
mod stability_support;

mod devices_support;

use devices_support::{bare_model, case, scatter, string, H, MASS};
use faer::c64;
use gallop::element::damper;
use gallop::mesh::Family;
use gallop::modal::{self, ModalOptions};
use modal_support::build;
use stability_support::full_eigenvalues;
use std::f64::consts::PI;

/// The dashpot's distance from the left support, a fraction of the span.
const POSITION: f64 = 0.05;

/// The complex z of mode `n` of the string with dashpot ratio `eta` at
/// fraction `a` (Newton on the frequency equation of the module header).
fn string_root(eta: f64, a: f64, n: usize) -> c64 {
    let b = 1.0 - a;
    let f = |z: c64| (z * a).sinh() * (z * b).sinh() * eta + z.sinh();
    let df = |z: c64| {
        ((z * a).cosh() * (z * b).sinh() * a + (z * a).sinh() * (z * b).cosh() * b) * eta + z.cosh()
    };
    let mut z = c64::new(0.0, n as f64 * PI);
    for _ in 0..100 {
        let step = f(z) / df(z);
        z -= step;
        if step.norm() < 1e-15 * z.norm() {
            return z;
        }
    }
    panic!("Newton did not converge for η = {eta}");
}

fn ratio(lambda: c64) -> f64 {
    -lambda.re / lambda.norm()
}

/// The case text of a dashpot of ratio `eta` (to the string impedance
/// √(H m)) at `POSITION`, acting out of plane (`out_of_plane`) or in plane,
/// without structural damping.
fn damped_case(eta: f64, out_of_plane: bool) -> String {
    let c = eta * (H * MASS).sqrt();
    let (c_in, c_out) = if out_of_plane { (0.0, c) } else { (c, 0.0) };
    case(&format!(
        "[damping]\nratio = 0.0\n[[damper]]\nspan = 1\nposition = {POSITION}\n\
         c_in_plane = {c_in}\nc_out_of_plane = {c_out}\n"
    ))
}

/// The model's complex eigenvalues with the dashpot of [`damped_case`],
/// and the string's (l, H, m).
fn damped_span(eta: f64, out_of_plane: bool) -> (Vec<c64>, (f64, f64, f64)) {
    let (_, state, model) = build(&damped_case(eta, out_of_plane));
    let (k, mass) = modal::dense::dense_matrices(&model);
    let eigenvalues = full_eigenvalues(&mass, &modal::dense::dense_damping(&model), &k);
    (eigenvalues, string(&state))
}

/// The exact string eigenvalue λ (1/s) of mode 1 with the dashpot ratio
/// `eta` on the string (l, H, m).
fn exact((l, h, m): (f64, f64, f64), eta: f64) -> c64 {
    string_root(eta, POSITION, 1) * ((h / m).sqrt() / l)
}

/// Asserts the model's eigenvalue nearest the exact one matches it, and
/// so its damping ratio, within 1e-4.
fn assert_exact(eigenvalues: &[c64], exact: c64, what: &str) {
    let found = nearest(eigenvalues, exact);
    assert!(
        ((found - exact) / exact).norm() < 1e-4,
        "{what}: model λ = {found:?}, exact string {exact:?}"
    );
    assert!(
        (ratio(found) / ratio(exact) - 1.0).abs() < 1e-4,
        "{what}: model ζ = {}, exact string {}",
        ratio(found),
        ratio(exact)
    );
}

fn nearest(eigenvalues: &[c64], target: c64) -> c64 {
    *eigenvalues
        .iter()
        .min_by(|x, y| (**x - target).norm().total_cmp(&(**y - target).norm()))
        .unwrap()
}

/// The reference itself: without a dashpot the roots are i nπ; near the
/// support the exact first-mode ratio lies within 7 % of the universal
/// curve's κ/(1 + κ²) · a/l (the asymptote's error is O(a/l)).
#[test]
fn the_exact_string_root_meets_its_limits() {
    for n in 1..=3 {
        let z = string_root(0.0, POSITION, n);
        assert!((z - c64::new(0.0, n as f64 * PI)).norm() < 1e-12, "{z:?}");
    }
    for kappa in [0.3, 1.0, 3.0] {
        let eta = kappa / (PI * POSITION);
        let universal = POSITION * kappa / (1.0 + kappa * kappa);
        let exact = ratio(string_root(eta, POSITION, 1));
        assert!(
            (exact / universal - 1.0).abs() < 0.07,
            "κ = {kappa}: exact ζ {exact}, universal curve {universal}"
        );
    }
}

/// The element alone: the damper element's block added to the dense C
/// (zero) of the span without it gives the exact string eigenvalue.
#[test]
fn the_damper_element_gives_the_exact_string_eigenvalue() {
    let eta = 1.0 / (PI * POSITION);
    let (section, state, model) = bare_model(&damped_case(eta, true));
    let (k, m) = modal::dense::dense_matrices(&model);
    let mut c = modal::dense::dense_damping(&model);
    for element in damper::build(&section, &model.mesh) {
        let n = element.at.dofs().len();
        let mut block = vec![0.0; n * n];
        element.damping_into(&mut block);
        scatter(element.at.dofs(), &block, &mut c);
    }
    assert_exact(
        &full_eigenvalues(&m, &c, &k),
        exact(string(&state), eta),
        "element",
    );
}

/// The first out-of-plane mode with the dashpot at and below its optimum
/// (κ = 1 and 0.3): the model's complex eigenvalue within 1e-4 of the
/// string's, so its damping ratio (about 2.6 % at the optimum) too.
#[test]
fn a_dashpot_near_a_support_damps_the_first_mode_as_the_exact_string() {
    for kappa in [1.0, 0.3] {
        let eta = kappa / (PI * POSITION);
        let (eigenvalues, string) = damped_span(eta, true);
        assert_exact(&eigenvalues, exact(string, eta), &format!("κ = {kappa}"));
    }
}

/// The dashpot acts along its own direction only: an in-plane dashpot of
/// the optimal size leaves the first out-of-plane mode undamped and damps
/// the first in-plane mode nearly as the string (this tight span's in-plane
/// symmetric modes are the string's but for λ² ≈ 0.1, which moves their
/// frequencies by 0.4 %: a check of the direction, not of the value).
#[test]
fn an_in_plane_dashpot_leaves_the_out_of_plane_modes_undamped() {
    let eta = 1.0 / (PI * POSITION);
    let (_, _, model) = build(&case(""));
    let modes = modal::solve(&model, &ModalOptions::new(4)).expect("modes");
    let first = (modes.modes.iter())
        .find(|mode| mode.family == Family::OutOfPlane)
        .expect("an out-of-plane mode");
    let (eigenvalues, string) = damped_span(eta, false);
    let found = nearest(&eigenvalues, c64::new(0.0, first.omega));
    assert!(
        ratio(found).abs() < 1e-9,
        "out-of-plane ζ = {}",
        ratio(found)
    );
    assert!((found.im / first.omega - 1.0).abs() < 1e-9);
    let exact = exact(string, eta);
    let damped = nearest(&eigenvalues, exact);
    assert!(
        (ratio(damped) / ratio(exact) - 1.0).abs() < 0.1,
        "in-plane ζ = {}, the string's {}",
        ratio(damped),
        ratio(exact)
    );
}
