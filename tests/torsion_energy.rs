//! Issue 21, validation 5: without wind, Newmark's average acceleration
//! conserves the total energy ½vᵀMv + ½qᵀKq of the 3-DOF model, the twist's
//! share and the eccentric ice's twist–translation coupling included.
//!
//! Reference: average acceleration (γ = ½, β = ¼) steps
//! q₁ − q₀ = ½dt (v₀ + v₁) and v₁ − v₀ = ½dt (a₀ + a₁) with M a = −K q, so
//! for symmetric M and K
//! ½v₁ᵀMv₁ − ½v₀ᵀMv₀ = ½(v₁ + v₀)ᵀM(v₁ − v₀) = −¼dt (v₁ + v₀)ᵀK(q₁ + q₀)
//! = −½(q₁ − q₀)ᵀK(q₁ + q₀) = −(½q₁ᵀKq₁ − ½q₀ᵀKq₀):
//! the energy is conserved exactly, and any drift is round-off. Asserted:
//! 1e-9 of the total over 1000 periods of the lowest mode.

use gallop::assemble::LinearModel;
use gallop::integrate::newmark::{Newmark, NewmarkParams};
use gallop::integrate::{FreeVibration, State, Structure};
use gallop::mesh::{DofKind, DofMap};
use gallop::model::Section;
use std::f64::consts::{PI, TAU};

#[path = "torsion_support/eccentric.rs"]
mod eccentric;

/// ½ vᵀ M_× v: the kinetic energy of M's twist–translation entries alone.
fn coupling_energy(s: &Structure, dofs: &DofMap, v: &[f64]) -> f64 {
    let (p, mass) = (s.pattern(), s.mass());
    let (col_ptr, rows) = (p.col_ptr(), p.row_idx());
    let twist = |i: usize| dofs.kind(i) == DofKind::Twist;
    let mut sum = 0.0;
    for j in 0..s.len() {
        for k in col_ptr[j]..col_ptr[j + 1] {
            let i = rows[k];
            if twist(i) != twist(j) {
                sum += v[i] * mass[k] * v[j];
            }
        }
    }
    0.5 * sum
}

#[test]
fn average_acceleration_keeps_the_3_dof_energy_over_1000_periods() {
    let text = format!("title = \"free 3-DOF span\"{}", eccentric::SPAN);
    let section = Section::from_toml(&text, "free 3-DOF span").expect("valid case");
    let state = gallop::statics::solve(&section).expect("statics");
    let model = LinearModel::new(&section, &state);
    let s = model.structure();
    let dofs = &model.mesh.dofs;
    let modes = gallop::modal::solve(&model, &gallop::modal::ModalOptions::new(1)).expect("modes");
    let period = TAU / modes.modes[0].omega;
    let dt = period / 40.0;
    let steps = 1000 * 40;

    // A start in every family: a half sine of each translation (m/s) and of
    // the twist (rad/s) as the initial velocity, a second half-wave of the
    // twist as the initial displacement.
    let mut start = State::at_rest(s.len());
    let count = section.elements_per_span as f64;
    for i in 0..s.len() {
        let x = dofs.node(i) as f64 / count;
        let (v, q) = match dofs.kind(i) {
            DofKind::InPlane => (0.03 * (PI * x).sin(), 0.0),
            DofKind::OutOfPlane => (0.02 * (PI * x).sin(), 0.0),
            DofKind::Twist => (3.0 * (PI * x).sin(), 0.02 * (2.0 * PI * x).sin()),
            DofKind::Longitudinal => (0.0, 0.0),
        };
        start.v[i] = v;
        start.q[i] = q;
    }
    let e0 = s.energy(&start.q, &start.v);
    let twist_only = |x: &[f64]| -> Vec<f64> {
        (0..x.len())
            .map(|i| {
                if dofs.kind(i) == DofKind::Twist {
                    x[i]
                } else {
                    0.0
                }
            })
            .collect()
    };
    let twist_share = s.energy(&twist_only(&start.q), &twist_only(&start.v)) / e0;
    assert!(
        twist_share > 0.1,
        "the twist's share of the energy {twist_share}"
    );

    let mut nm = Newmark::new(s.clone(), NewmarkParams::AVERAGE_ACCELERATION, dt).expect("Newmark");
    let mut state = start;
    let (mut worst, mut coupling) = (0.0f64, 0.0f64);
    for _ in 0..steps {
        nm.step(&mut state, &mut FreeVibration).expect("step");
        worst = worst.max((s.energy(&state.q, &state.v) - e0).abs() / e0);
        coupling = coupling.max(coupling_energy(&s, dofs, &state.v).abs() / e0);
    }
    eprintln!(
        "{steps} steps of {dt:.3e} s over 1000 periods of {period:.3} s: drift {worst:.2e}, \
         twist share {twist_share:.3}, largest coupling energy {coupling:.2e} of the total"
    );
    // The eccentric ice's coupling carries a visible part of the energy.
    assert!(coupling > 1e-3, "coupling energy {coupling}");
    assert!(worst < 1e-9, "energy drift {worst}");
}
