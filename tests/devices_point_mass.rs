//! A concentrated mass on a taut span (`[[point_mass]]`) against the exact
//! frequencies of a taut string carrying a point mass.
//!
//! Reference (derived here; the loaded string of Rayleigh, *The Theory of
//! Sound*, vol. 1, 2nd ed. 1894, ch. VI): a string of length l, tension H
//! and mass m per length with a mass M at x = a (b = l − a). On either side
//! w = A sin kx and w = B sin k(l − x), k = ω √(m/H); continuity at a and
//! the mass's equation of motion, −M ω² w(a) = H [w′(a⁺) − w′(a⁻)], give
//! either sin ka = sin kb = 0 (modes with a node at the mass, untouched) or
//!
//! μ ξ = cot(ξ a/l) + cot(ξ b/l),   ξ = k l,  μ = M / (m l),
//!
//! whose right side falls from +∞ to −∞ between consecutive poles, one root
//! per interval. At mid-span the symmetric modes solve μ ξ = 2 cot(ξ/2) and
//! the antisymmetric ones keep ξ = 2nπ; at a third, ξ = 3nπ is untouched.
//!
//! Sketch: the taut span of `tests/devices_support` (sag/span 1/1000); the
//! theory's m is the total mass over the horizontal span, H the static
//! horizontal tension. A node lies at the mass; the averaged element mass
//! is accurate to O((kh)⁴) (below 1e-4 for the lowest six modes, checked by
//! the bare span).

mod modal_support;

mod devices_support;
mod loaded_string;
mod stability_support;

use devices_support::{bare_model, case, out_of_plane_block, scatter, string, MASS, SPAN};
use gallop::element::point_mass;
use gallop::mesh::Family;
use gallop::modal::{self, ModalOptions};
use modal_support::build;
use stability_support::full_eigenvalues;
use std::f64::consts::PI;

/// Relative tolerance on a frequency: the discretisation error of the
/// lowest six out-of-plane modes at 120 elements is below 8e-5.
const TOLERANCE: f64 = 1e-4;

/// The lowest `count` out-of-plane frequencies (rad/s) of the case, with
/// the string's (l, H, m per horizontal length).
fn out_of_plane(text: &str, count: usize) -> (Vec<f64>, f64, f64, f64) {
    let (_, state, model) = build(text);
    let (l, h, m) = string(&state);
    let modes = modal::solve(&model, &ModalOptions::new(3 * count)).expect("modes");
    let omegas: Vec<f64> = (modes.modes.iter())
        .filter(|mode| mode.family == Family::OutOfPlane)
        .map(|mode| mode.omega)
        .take(count)
        .collect();
    assert_eq!(omegas.len(), count, "too few out-of-plane modes");
    (omegas, l, h, m)
}

/// The case text of a mass of `ratio` times the span's mass at fraction `a`.
fn loaded(a: f64, ratio: f64) -> String {
    let mass = ratio * MASS * SPAN;
    case(&format!(
        "[[point_mass]]\nspan = 1\nposition = {a}\nmass = {mass}\n"
    ))
}

/// Asserts `found` (rad/s, the lowest out-of-plane frequencies) match the
/// loaded string of the mass of `ratio` at `a` on the string (l, H, m).
fn assert_loaded_string(found: &[f64], a: f64, ratio: f64, (l, h, m): (f64, f64, f64)) {
    let mass = ratio * MASS * SPAN;
    let mu = mass / (m * l);
    let c = (h / m).sqrt() / l;
    let roots = loaded_string::roots(mu, 0.0, a, found.len());
    for (n, (omega, xi)) in found.iter().zip(roots).enumerate() {
        let error = omega / (xi * c) - 1.0;
        assert!(
            error.abs() < TOLERANCE,
            "mass {mass} kg at {a}: out-of-plane mode {} at {omega} rad/s, the loaded string \
             {} rad/s ({error:e})",
            n + 1,
            xi * c
        );
    }
}

/// The model's lowest six out-of-plane frequencies with a mass of `ratio`
/// times the span's at fraction `a` match the loaded string.
fn check(a: f64, ratio: f64) {
    let (found, l, h, m) = out_of_plane(&loaded(a, ratio), 6);
    assert_loaded_string(&found, a, ratio, (l, h, m));
}

/// The element alone: the point-mass element's block added to the dense M
/// of the span without it (out-of-plane rows; the families do not couple
/// on a level span) gives the loaded string, at a half and a third.
#[test]
fn the_point_mass_element_gives_the_loaded_string() {
    for a in [0.5, 1.0 / 3.0] {
        let (section, state, model) = bare_model(&loaded(a, 0.1));
        let (k, mut m) = modal::dense::dense_matrices(&model);
        for element in point_mass::place(&section, &model.mesh) {
            let n = element.at.dofs().len();
            let mut block = vec![0.0; n * n];
            element.block_into(&mut block);
            scatter(element.at.dofs(), &block, &mut m);
        }
        let (k, m) = (
            out_of_plane_block(&model.mesh, &k),
            out_of_plane_block(&model.mesh, &m),
        );
        let zero = faer::Mat::<f64>::zeros(k.nrows(), k.nrows());
        let mut omegas: Vec<f64> = (full_eigenvalues(&m, &zero, &k).iter())
            .filter(|z| z.im > 0.0)
            .map(|z| z.im)
            .collect();
        omegas.sort_by(f64::total_cmp);
        omegas.truncate(6);
        assert_loaded_string(&omegas, a, 0.1, string(&state));
    }
}

/// The reference itself: without a mass the roots are nπ, and the bare
/// model meets them within the tolerance (the discretisation the loaded
/// cases rely on).
#[test]
fn the_bare_span_is_the_taut_string() {
    for (n, xi) in loaded_string::roots(0.0, 0.0, 1.0 / 3.0, 6)
        .iter()
        .enumerate()
    {
        assert!((xi / ((n + 1) as f64 * PI) - 1.0).abs() < 1e-9, "root {xi}");
    }
    let (found, l, h, m) = out_of_plane(&case(""), 6);
    for (n, omega) in found.iter().enumerate() {
        let string = (n + 1) as f64 * PI / l * (h / m).sqrt();
        assert!((omega / string - 1.0).abs() < TOLERANCE, "mode {}", n + 1);
    }
}

/// A mass of a tenth of the span's mass at mid-span lowers the symmetric
/// modes (the first by about 9 %) and leaves the antisymmetric ones.
#[test]
fn a_mass_at_mid_span_follows_the_loaded_string() {
    let roots = loaded_string::roots(0.1, 0.0, 0.5, 2);
    assert!(roots[0] < 0.95 * PI && (roots[1] / (2.0 * PI) - 1.0).abs() < 1e-12);
    check(0.5, 0.1);
}

/// The same mass at a third of the span: every mode but the third (a node
/// at the mass) moves.
#[test]
fn a_mass_at_a_third_follows_the_loaded_string() {
    check(1.0 / 3.0, 0.1);
}

/// A heavy mass (the span's own) at mid-span: far from a perturbation,
/// the first mode drops to about 55 % of the bare string's.
#[test]
fn a_heavy_mass_at_mid_span_follows_the_loaded_string() {
    check(0.5, 1.0);
}
