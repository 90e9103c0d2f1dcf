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

use devices_support::{bare_model, case, scatter, string, string_root, ELEMENTS, H, MASS};
use faer::c64;
use gallop::element::damper;
use gallop::mesh::Family;
use gallop::modal::{self, ModalOptions};
use modal_support::build;
use stability_support::full_eigenvalues;
use std::f64::consts::PI;

/// The dashpot's distance from the left support, a fraction of the span.
const POSITION: f64 = 0.05;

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

/// Asserts the model's eigenvalue nearest the exact one matches it within
/// 1e-4, and its damping ratio within 1e-3. Measured: λ within 1.1e-5, ζ
/// within 2e-5 at κ = 1 and 3.1e-4 at κ = 0.3, the same at 120 and 240
/// elements (so not the mesh: the sagging span is not quite the taut
/// string), and ζ = −Re λ / |λ|, a small part of λ, carries the larger
/// relative difference.
fn assert_exact(eigenvalues: &[c64], exact: c64, what: &str) {
    let found = nearest(eigenvalues, exact);
    assert!(
        ((found - exact) / exact).norm() < 1e-4,
        "{what}: model λ = {found:?}, exact string {exact:?}"
    );
    assert!(
        (ratio(found) / ratio(exact) - 1.0).abs() < 1e-3,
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
    for element in damper::place(&section, &model.mesh) {
        let n = element.at.dofs().len();
        let mut block = vec![0.0; n * n];
        element.block_into(&mut block);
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

/// ζ from the logarithmic decrement of the peaks of `x` (one per damped
/// period, each refined by a parabola through three samples).
fn decrement_ratio(x: &[f64]) -> f64 {
    let peaks: Vec<f64> = (1..x.len() - 1)
        .filter(|&k| x[k] > x[k - 1] && x[k] >= x[k + 1] && x[k] > 0.0)
        .map(|k| {
            let (a, b, c) = (x[k - 1], x[k], x[k + 1]);
            b - 0.125 * (c - a) * (c - a) / (a - 2.0 * b + c)
        })
        .collect();
    assert!(peaks.len() >= 6, "{} peaks", peaks.len());
    let delta = (peaks[0] / peaks[peaks.len() - 1]).ln() / (peaks.len() - 1) as f64;
    delta / (4.0 * PI * PI + delta * delta).sqrt()
}

/// The dashpot reaches the integrators: started in the real part of the
/// model's damped first out-of-plane mode (q = Re v, q̇ = Re λv, so the
/// exact motion is Re v e^{λt}), the mid-span decays over 8 periods at the
/// exact string's ratio within 1e-3 by Newmark (average acceleration, decay
/// error of order (ω dt)²/12 at 200 steps a period), HHT (α = 0.05) and RK4
/// (at dt/4). With the dashpot added to the model's sparse C by hand, the
/// three came within 2e-4 of the exact ratio (2026-12-18).
#[test]
fn a_dashpot_damps_the_free_decay_of_every_scheme() {
    use gallop::integrate::newmark::{Newmark, NewmarkParams};
    use gallop::integrate::rk4::Rk4;
    use gallop::integrate::{FreeVibration, State};
    use gallop::mesh::DofKind;
    let eta = 1.0 / (PI * POSITION);
    let (_, state, model) = build(&damped_case(eta, true));
    let target = exact(string(&state), eta);
    let (k, m) = modal::dense::dense_matrices(&model);
    let c = modal::dense::dense_damping(&model);
    let n = k.nrows();
    use faer::linalg::solvers::Solve;
    let lu = m.partial_piv_lu();
    let (minv_k, minv_c) = (lu.solve(&k), lu.solve(&c));
    let a = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) if j - n == i => 1.0,
        (true, false) => 0.0,
        (false, true) => -minv_k[(i - n, j)],
        (false, false) => -minv_c[(i - n, j - n)],
    });
    let eigen = a.eigen().expect("eigen decomposition");
    let s = eigen.S();
    let index = (0..2 * n)
        .min_by(|&x, &y| (s[x] - target).norm().total_cmp(&(s[y] - target).norm()))
        .unwrap();
    let lambda = s[index];
    let v = eigen.U().col(index);
    let middle = model.mesh.spans[0].nodes.start + ELEMENTS / 2;
    let w = model.mesh.dofs.dof(middle, DofKind::OutOfPlane).unwrap();
    // Scale so that the mid-span starts at 0.1 m, real.
    let scale = c64::new(0.1, 0.0) / v[w];
    let mut start = State::at_rest(n);
    for i in 0..n {
        start.q[i] = (v[i] * scale).re;
        start.v[i] = (v[i] * scale * lambda).re;
    }
    let period = 2.0 * PI / lambda.im;
    let dt = period / 200.0;
    let steps = 8 * 200;
    let expected = ratio(target);
    for scheme in ["newmark", "hht", "rk4"] {
        let mut x = State {
            t: 0.0,
            q: start.q.clone(),
            v: start.v.clone(),
            a: vec![0.0; n],
        };
        let mut record = vec![x.q[w]];
        match scheme {
            "rk4" => {
                let mut rk4 = Rk4::new(model.structure(), dt / 4.0).unwrap();
                for _ in 0..4 * steps {
                    rk4.step(&mut x, &mut FreeVibration).unwrap();
                    record.push(x.q[w]);
                }
                record = record.into_iter().step_by(4).collect();
            }
            _ => {
                let params = if scheme == "hht" {
                    NewmarkParams::hht(0.05)
                } else {
                    NewmarkParams::AVERAGE_ACCELERATION
                };
                let mut newmark = Newmark::new(model.structure(), params, dt).unwrap();
                for _ in 0..steps {
                    newmark.step(&mut x, &mut FreeVibration).unwrap();
                    record.push(x.q[w]);
                }
            }
        }
        let measured = decrement_ratio(&record);
        assert!(
            (measured / expected - 1.0).abs() < 1e-3,
            "{scheme}: free decay ζ = {measured}, the exact string's {expected}"
        );
    }
}

/// The scan's damping ratio of the first out-of-plane branch of the span
/// with a dashpot of ratio `eta`, in a wind with C_D = C_L = 0 (no
/// aerodynamic damping), on a basis of `basis` undamped modes, at 5 and
/// 10 m/s; and the exact string's.
fn scanned_ratio(eta: f64, basis: usize) -> (Vec<f64>, f64) {
    use gallop::stability::{Stability, StabilityOptions};
    let text = format!(
        "{}[aero]\n{}\n[wind]\nspeed = 5.0\n",
        damped_case(eta, true),
        stability_support::sine_lift(0.0, 0.0)
    );
    let section = gallop::model::Section::from_toml(&text, "dashpot-scan.toml").unwrap();
    let (_, state, _) = build(&damped_case(eta, true));
    let options = StabilityOptions {
        modes: 4,
        basis,
        ..StabilityOptions::default()
    };
    let analysis = Stability::prepare(section, 5.0, options).unwrap();
    let scan = analysis.scan(&[5.0, 10.0]).unwrap();
    let branch = (scan.branches.iter())
        .find(|b| b.mode.family == Family::OutOfPlane)
        .expect("an out-of-plane mode");
    (
        branch.damping_ratio.clone(),
        ratio(exact(string(&state), eta)),
    )
}

/// The dashpot in a stability scan: its damping is not classical, so the
/// scan carries it beside the aerodynamic damping (it once dropped it and
/// reported only the aerodynamic ζ, 0 here). Against the exact string's
/// damping ratio: the scan projects on undamped modes, so its error is the
/// truncation of a point dashpot's coupling of the modes, which shrinks as
/// the basis grows. Measured: at κ = 0.3 (below the optimum, the usual
/// case) +0.97 % on the default basis of 60 and +0.43 % on 120; at the
/// optimum κ = 1 +6.9 % and +2.8 %. Asserted: within 1.5 % at κ = 0.3 on 60
/// and the error at least 40 % smaller on 120, at both κ.
#[test]
fn the_stability_scan_carries_the_dashpot() {
    for kappa in [0.3, 1.0] {
        let eta = kappa / (PI * POSITION);
        let error = |basis| {
            let (zetas, want) = scanned_ratio(eta, basis);
            eprintln!("κ = {kappa}, basis {basis}: scan ζ {zetas:?}, exact {want}");
            (zetas.iter())
                .map(|z| (z / want - 1.0).abs())
                .fold(0.0, f64::max)
        };
        let (coarse, fine) = (error(60), error(120));
        if kappa < 0.5 {
            assert!(
                coarse < 0.015,
                "κ = {kappa}: {coarse:.2e} off on a basis of 60"
            );
        }
        assert!(
            fine < 0.6 * coarse,
            "κ = {kappa}: {coarse:.2e} on 60 modes, {fine:.2e} on 120"
        );
    }
}
