//! RK4's step limit with a torsional damper (issue 24): the shipped
//! 200 N·m·s/rad `[[torsional_damper]]` of `meshes/quad-bundle-300m.toml`
//! on one conductor (the `bundle` key, pendulum, `[aero]` and `[wind]` left
//! out, so free vibration about the dead-ends' static state).
//!
//! Reference: RK4 advances y' = λ y by R(λ dt) y, R(z) = 1 + z + z²/2 +
//! z³/6 + z⁴/24 (Hairer & Wanner, Solving ODEs II, § IV.2), so a run is
//! stable when |R(λ dt)| ≤ 1 for every eigenvalue λ of the first-order
//! system of (M, C, K). Here the eigenvalues are those of the dense model,
//! and the largest stable dt is bisected from R itself, independently of
//! `integrate::stability`. The dashpot on one node's small polar inertia
//! gives a real eigenvalue near −c/I_node, far beyond the highest natural
//! frequency: the limit the fastest mode alone gives (the one RK4 used
//! before this test) is about 200 times too long, and 1 ms, the step that
//! diverged without a word, 250 times.

mod cli_common;
mod modal_support;
mod stability_support;

use cli_common::{gallop, write_case};
use faer::c64;
use gallop::integrate::rk4::Rk4;
use gallop::integrate::stability::{rk4_limit, rk4_step_limit, SAFETY};
use gallop::integrate::{FreeVibration, State};
use gallop::mesh::DofKind;
use modal_support::build;
use stability_support::full_eigenvalues;
use std::path::PathBuf;

const QUAD: &str = include_str!("../meshes/quad-bundle-300m.toml");

/// The shipped quad case as one conductor with its torsional damper, in
/// still air, with `solver` (a `[solver]` table, or nothing) appended.
fn damper_case(solver: &str) -> String {
    let bundle = (QUAD.lines())
        .find(|l| l.starts_with("bundle ="))
        .expect("the shipped case is a bundle");
    let cut = |text: &str, from: &str, to: &str| {
        let start = text.find(from).expect("the section");
        let end = start + text[start..].find(to).expect("its end");
        format!("{}{}", &text[..start], &text[end..])
    };
    let single = cut(&QUAD.replacen(bundle, "", 1), "[[pendulum]]", "[[torsional");
    let still = &single[..single.find("[aero]").expect("[aero]")];
    assert!(still.contains("c = 200.0"), "the shipped damper");
    format!("{still}{solver}")
}

/// |R(z)| of RK4.
fn amplification(z: c64) -> f64 {
    let one = c64::new(1.0, 0.0);
    (one + z * (one + z / 2.0 * (one + z / 3.0 * (one + z / 4.0)))).norm()
}

/// s, the largest dt with |R(λ dt)| ≤ 1 along the ray of `lambda`:
/// scanned up from 0 in steps of 1e-3/|λ| to the first unstable one, then
/// bisected.
fn ray_limit(lambda: c64) -> f64 {
    let unstable = |dt: f64| amplification(lambda * dt) > 1.0 + 1e-12;
    let step = 1e-3 / lambda.norm();
    let mut hi = step;
    while !unstable(hi) {
        hi += step;
    }
    let mut lo = hi - step;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if unstable(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    lo
}

/// Goal: the limit `rk4_limit` gives is below the exact one of the dense
/// model and within 10 % of it (its safety factor is 5 %), it is set by the
/// most damped mode, whose rate γ is the dense model's fastest real
/// eigenvalue within 1 %, and the fastest mode alone would have allowed a
/// step beyond the exact limit. Measured (2026-12-25): exact limit
/// 4.2620e-6 s, estimate 4.0489e-6 s (0.9500 of it: the Ritz rate is the
/// eigenvalue to 2e-6); γ 6.53521e5 1/s against the eigenvalue
/// −6.53520e5; the fastest mode alone 1.359e-3 s, which accepted 1 ms.
#[test]
fn the_torsional_dampers_real_root_sets_rk4s_limit() {
    let (_, _, model) = build(&damper_case(""));
    let structure = model.structure();
    assert!(structure.has_element_dashpots());
    let mut mass = structure.mass_solver().unwrap();
    let limit = rk4_limit(&structure, &mut mass).unwrap();
    let (k, m) = gallop::modal::dense::dense_matrices(&model);
    let c = gallop::modal::dense::dense_damping(&model);
    let eigenvalues = full_eigenvalues(&m, &c, &k);
    let exact = (eigenvalues.iter())
        .filter(|l| l.norm() > 0.0)
        .map(|&l| ray_limit(l))
        .fold(f64::INFINITY, f64::min);
    let fastest_real = (eigenvalues.iter())
        .filter(|l| l.im.abs() < 1e-9 * l.norm())
        .map(|l| l.re)
        .fold(0.0, f64::min);
    let damped = limit.most_damped.expect("the dashpot's mode");
    let fastest_alone = SAFETY * rk4_step_limit(limit.omega_max, limit.damping);
    println!(
        "exact {exact:.4e} s, estimate {:.4e} s ({:.4}), γ {:.5e} against {fastest_real:.5e}, \
         fastest mode alone {fastest_alone:.3e} s",
        limit.dt,
        limit.dt / exact,
        damped.damping
    );
    assert!(limit.limited_by_damping());
    assert!(
        limit.dt <= exact && limit.dt > 0.9 * exact,
        "{} against {exact}",
        limit.dt
    );
    assert!(
        (damped.damping / -fastest_real - 1.0).abs() < 0.01,
        "γ {} against {fastest_real}",
        damped.damping
    );
    assert!(
        fastest_alone > 100.0 * exact,
        "{fastest_alone} against {exact}"
    );
    // The 1 ms is refused, and would have grown that mode.
    assert!(Rk4::new(structure.clone(), 1e-3).is_err());
    assert!(amplification(c64::new(fastest_real * 1e-3, 0.0)) > 1.0);
}

/// Goal: below the limit RK4 runs and the damper takes energy out: over
/// 0.2 s (54,885 steps of 0.9 of the limit) from a twist half sine
/// (1 mrad) the energy ½vᵀMv + ½qᵀKq never grows, falls, and its loss
/// equals the dashpot's work ∫ vᵀ C v dt (trapezoid) within 1e-6.
/// Measured (2026-12-25): a loss of 0.06 % of the start, balanced to
/// 6.2e-10. The loss is small because this damper, sized for the quad's
/// polar inertia, is far past its optimum on one conductor: η = c/√(GJ I)
/// of order 10³ (`tests/devices_twist.rs`' ratio) nearly pins the twist at 5 %
/// of the span, and the half sine of the rest barely moves it.
#[test]
fn below_the_limit_rk4_runs_and_the_damper_drains_the_twist() {
    let (_, _, model) = build(&damper_case(""));
    let structure = model.structure();
    let mut mass = structure.mass_solver().unwrap();
    let dt = 0.9 * rk4_limit(&structure, &mut mass).unwrap().dt;
    let n = model.dof_count();
    let mut state = State::at_rest(n);
    let span = &model.mesh.spans[0];
    let count = (span.nodes.end - span.nodes.start - 1) as f64;
    for node in span.nodes.clone() {
        if let Some(d) = model.mesh.dofs.dof(node, DofKind::Twist) {
            let s = (node - span.nodes.start) as f64 / count;
            state.q[d] = 1e-3 * (std::f64::consts::PI * s).sin();
        }
    }
    let mut rk4 = Rk4::new(structure.clone(), dt).unwrap();
    let power = |v: &[f64]| {
        let mut cv = vec![0.0; n];
        structure.damping_force(v, &mut cv);
        v.iter().zip(&cv).map(|(a, b)| a * b).sum::<f64>()
    };
    let start = structure.energy(&state.q, &state.v);
    let (mut energy, mut work, mut previous_power) = (start, 0.0, power(&state.v));
    let steps = (0.2 / dt).ceil() as usize;
    for _ in 0..steps {
        rk4.step(&mut state, &mut FreeVibration).unwrap();
        let now = structure.energy(&state.q, &state.v);
        assert!(
            now <= energy * (1.0 + 1e-12),
            "energy grew: {energy} → {now}"
        );
        let p = power(&state.v);
        work += 0.5 * dt * (p + previous_power);
        (energy, previous_power) = (now, p);
    }
    let balance = (start - energy - work).abs() / (start - energy);
    println!(
        "{steps} steps of {dt:.4e} s: lost {:.3} % of the energy, balance {balance:.1e}",
        100.0 * (1.0 - energy / start)
    );
    assert!(energy < (1.0 - 1e-4) * start, "{energy} of {start}");
    assert!(balance < 1e-6, "{balance}");
}

/// Goal: `gallop run` refuses the 1 ms with exit 2 naming
/// `solver.dt` and the limit, and with `dt` left out takes RK4's limit as
/// its step and runs.
#[test]
fn gallop_run_refuses_a_step_above_the_limit_and_chooses_one_below() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("devices_rk4_limit");
    let case = write_case(
        &dir,
        &damper_case("[solver]\nscheme = \"rk4\"\ndt = 0.001\nduration = 0.05\n"),
    );
    let (code, _, stderr) = gallop(&["run", case.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("solver.dt") && stderr.contains("stability limit 4.04"),
        "{stderr}"
    );
    let case = write_case(
        &dir,
        &damper_case("[solver]\nscheme = \"rk4\"\nduration = 0.05\n"),
    );
    let (code, stdout, stderr) = gallop(&["run", case.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("from RK4's stability limit 4.04"),
        "{stdout}"
    );
}
