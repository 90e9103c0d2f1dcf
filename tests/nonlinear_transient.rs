//! The nonlinear chain in time (Newmark average acceleration, Newton per
//! step) on the shipped 300 m Drake span, started at its static equilibrium
//! with the in-plane velocity V₀ sin(πx/l):
//!
//! - at small amplitude it must vibrate at the linear model's first in-plane
//!   symmetric frequency (the linear theory is the nonlinear one's limit;
//!   Irvine & Caughey 1974);
//! - without damping or wind the trapezoidal rule keeps the total energy
//!   (kinetic + strain − the load's work) up to its round-off and O(dt²)
//!   oscillation (Simo & Tarnow 1992 discuss its energy error for
//!   nonlinear elastodynamics).

use gallop::mesh::Family;
use gallop::modal::Symmetry;
use gallop::model::Section;
use gallop::nonlinear::{self, newmark::Newmark, Chain};
use gallop::transient::Transient;
use std::f64::consts::PI;

const CASE: &str = concat!(
    include_str!("../meshes/single-span-300m.toml"),
    "[solver]\nscheme = \"newmark\"\ndt = 0.01\nduration = 10.0\n"
);

/// The linear model's first in-plane symmetric frequency (rad/s), and the
/// chain at its own equilibrium started with V₀ sin(πx/l) along the span's
/// in-plane normal, undamped.
fn started(v0: f64, dt: f64) -> (f64, Newmark) {
    let section = Section::from_toml(CASE, "single span").unwrap();
    let transient = Transient::prepare(section.clone()).unwrap();
    let omega = (transient.modes.modes.iter())
        .find(|m| m.family == Family::InPlane && m.symmetry == Symmetry::Symmetric)
        .unwrap()
        .omega;
    let span = &transient.state.spans[0];
    let chain = Chain::new(span, section.elements_per_span, section.conductor.ea);
    let u = nonlinear::equilibrium(&chain).unwrap();
    let v = chain.half_sine(v0, chain.up);
    let static_u = u.clone();
    (
        omega,
        Newmark::new(chain, dt, (u, v), &static_u, (0.0, 0.0)),
    )
}

/// m, the mid-span node's displacement from equilibrium along the in-plane
/// normal.
fn mid_up(run: &Newmark, static_u: &[f64]) -> f64 {
    let k = run.chain.elements() / 2 - 1;
    (0..3)
        .map(|i| (run.u[3 * k + i] - static_u[3 * k + i]) * run.chain.up[i])
        .sum()
}

/// Goal: V₀ = 0.05 m/s in-plane sin(πx/l) on the 300 m span vibrates at the
/// linear model's first in-plane symmetric frequency within 0.3 %.
#[test]
fn small_amplitude_frequency_is_the_linear_models() {
    let (omega, mut run) = started(0.05, 0.01);
    let static_u = nonlinear::equilibrium(&run.chain).unwrap();
    let mut crossings = Vec::new();
    let mut last = mid_up(&run, &static_u);
    while crossings.len() < 11 {
        run.step().unwrap();
        let now = mid_up(&run, &static_u);
        if last < 0.0 && now >= 0.0 {
            crossings.push(run.time - run.dt * now / (now - last));
        }
        last = now;
    }
    let period = (crossings[10] - crossings[0]) / 10.0;
    let nonlinear = 2.0 * PI / period;
    let difference = nonlinear / omega - 1.0;
    eprintln!("linear {omega:.6} rad/s, nonlinear {nonlinear:.6} rad/s: {difference:.3e}");
    assert!(difference.abs() < 3e-3, "{difference}");
}

/// J, the largest |E(t) − E(0)| over `periods` periods of the linear
/// frequency, with the total E(0) and the initial kinetic energy.
fn energy_error(v0: f64, dt: f64, periods: f64) -> (f64, f64, f64) {
    let (omega, mut run) = started(v0, dt);
    let e0 = run.energy();
    let kinetic = run.chain.kinetic_energy(&run.v);
    let steps = (periods * 2.0 * PI / omega / dt).round() as usize;
    let mut worst = 0.0_f64;
    for _ in 0..steps {
        run.step().unwrap();
        worst = worst.max((run.energy() - e0).abs());
    }
    eprintln!(
        "V0 {v0} m/s, dt {dt} s: |E - E0| {worst:.3e} J, kinetic {kinetic:.3e} J, total {e0:.3e} J"
    );
    (worst, e0, kinetic)
}

/// Goal: undamped and windless, at V₀ = 0.05 m/s the total energy stays
/// within 1e-6 of itself over 100 periods (measured 7.8e-11; 9.2e-7 of the
/// oscillation's kinetic energy).
#[test]
fn energy_is_conserved_at_small_amplitude() {
    let (worst, total, _) = energy_error(0.05, 0.01, 100.0);
    assert!(worst < 1e-6 * total, "{worst} J of {total} J");
}

/// Goal: at V₀ = 2 m/s the rule's energy error is its O(dt²) oscillation,
/// not a drift: halving dt divides it by 4 (measured at dt = 0.01 s over 100
/// periods: 3.8e-2 J, 9.3e-6 of the total and 7.8e-5 of the kinetic energy).
#[test]
fn energy_error_at_large_amplitude_falls_as_dt_squared() {
    let (coarse, _, _) = energy_error(2.0, 0.01, 20.0);
    let (fine, _, _) = energy_error(2.0, 0.005, 20.0);
    let order = (coarse / fine).log2();
    assert!((order - 2.0).abs() < 0.25, "order {order}");
}

/// Goal: the modified Newton of the step (docs/nonlinear.md § Formulation)
/// keeps its factorised matrix over most steps at 0.5 m/s and dt 0.01 s
/// (fewer factorisations than a twentieth of the steps), and every step
/// still ends in balance: M a₁ + f_int(u₁) = f_ext within 1e-5 of a node's
/// weight (the kept matrix's error after the last increment is below a
/// ninth of it, ~1e-6 of the weight; the tensions' round-off ~1e-8).
#[test]
fn modified_newton_keeps_its_matrix_and_the_balance() {
    let (_, mut run) = started(0.5, 0.01);
    let steps = 2000;
    let weight = run.chain.load[2].abs();
    let mut force = vec![0.0; run.u.len()];
    let (mut worst, mut iterations) = (0.0_f64, 0);
    for _ in 0..steps {
        iterations += run.step().unwrap();
        run.chain.internal(&run.u, &mut force, None);
        for (i, f) in force.iter().enumerate() {
            let r = run.chain.load[i] - run.chain.mass[i] * run.a[i] - f;
            worst = worst.max(r.abs());
        }
    }
    eprintln!(
        "{steps} steps: {} factorisations, {iterations} iterations; largest imbalance {worst:.3e} N \
         = {:.3e} of a node's weight",
        run.factorisations,
        worst / weight
    );
    assert!(run.factorisations < steps / 20, "{}", run.factorisations);
    assert!(worst < 1e-5 * weight, "{worst}");
}
