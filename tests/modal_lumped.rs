//! `mesh.mass = "lumped"` against the averaged mass, by the discrete
//! dispersion of a uniform chain of string elements (tension T, mass m per
//! length, spacing h, wavenumber k, s = sin(kh/2)):
//!
//!   lumped    ω² = (4T / m h²) s²,
//!   averaged  ω² = (4T / m h²) s² / (1 − s²/3)   (mass (mh/12)[5 1; 1 5]),
//!
//! so a mode of the same shape has ω_lumped / ω_averaged = √(1 − s²/3),
//! (kh)²/24 low at small kh; and the highest mode (s = 1) √(2/3) of it, so
//! RK4's stability limit is √(3/2) longer. A shallow span's out-of-plane
//! modes are such a chain (T/l = H/Δx on every element).

use gallop::assemble::LinearModel;
use gallop::integrate::rk4::Rk4;
use gallop::mesh::Family;
use gallop::modal::{self, ModalOptions};
use gallop::model::{MassKind, Section};
use gallop::statics;

const ELEMENTS: usize = 100;

fn model(mass: MassKind) -> LinearModel {
    let text = format!(
        "title = \"level span\"\n\
         [conductor]\ndiameter = 0.02814\nmass_per_length = 1.628\nea = 3.28e7\n\
         [[support]]\nx = 0.0\nz = 30.0\nkind = \"dead-end\"\n\
         [[support]]\nx = 300.0\nz = 30.0\nkind = \"dead-end\"\n\
         [tension]\nhorizontal = 28020.0\n[mesh]\nelements_per_span = {ELEMENTS}\n"
    );
    let mut section = Section::from_toml(&text, "test").unwrap();
    section.mass = mass;
    let state = statics::solve(&section).unwrap();
    LinearModel::new(&section, &state)
}

/// Goal: the lowest six out-of-plane modes (n = 1 … 6 half-waves) of a level
/// 300 m span at 100 elements keep the ratio √(1 − s²/3), s = sin(nπ/200),
/// within 1e-6. Measured: within 2e-9 (n = 6: 0.998523 lumped/averaged).
#[test]
fn lumped_out_of_plane_modes_follow_the_discrete_dispersion() {
    let out_of_plane = |mass| -> Vec<f64> {
        let modes = modal::solve(&model(mass), &ModalOptions::new(16)).unwrap();
        let omega = modes
            .modes
            .iter()
            .filter(|m| m.family == Family::OutOfPlane);
        omega.map(|m| m.omega).take(6).collect()
    };
    let (lumped, averaged) = (
        out_of_plane(MassKind::Lumped),
        out_of_plane(MassKind::Averaged),
    );
    assert_eq!(lumped.len(), 6);
    for (n, (l, a)) in lumped.iter().zip(&averaged).enumerate() {
        let kh = (n + 1) as f64 * std::f64::consts::PI / ELEMENTS as f64;
        let s = (0.5 * kh).sin();
        let expected = (1.0 - s * s / 3.0).sqrt();
        println!("n = {}: {:.9} against {expected:.9}", n + 1, l / a);
        assert!(
            (l / a - expected).abs() < 1e-6,
            "n = {}: ratio {} against {expected}",
            n + 1,
            l / a
        );
    }
}

/// Goal: RK4's stability limit with the lumped mass is √(3/2) that with the
/// averaged mass within 1 %, and the lumped mass of a span between
/// dead-ends factorises as a diagonal.
/// Measured: 1.22454 against √1.5 = 1.22474.
#[test]
fn lumped_mass_lengthens_the_rk4_limit_and_solves_as_a_diagonal() {
    let limit = |mass| match Rk4::new(model(mass).structure(), 1.0) {
        Err(gallop::error::IntegrateError::TimeStepTooLarge { limit, .. }) => limit,
        other => panic!("expected the limit, got {other:?}"),
    };
    let ratio = limit(MassKind::Lumped) / limit(MassKind::Averaged);
    println!("RK4 limit ratio {ratio:.5}");
    assert!(
        (ratio - 1.5f64.sqrt()).abs() < 0.01 * 1.5f64.sqrt(),
        "{ratio}"
    );
    let solver = model(MassKind::Lumped).structure().mass_solver().unwrap();
    assert!(format!("{solver:?}").contains("diagonal"), "{solver:?}");
    let solver = model(MassKind::Averaged).structure().mass_solver().unwrap();
    assert!(!format!("{solver:?}").contains("diagonal"), "{solver:?}");
}

/// Goal: on the shipped section in its 15 m/s wind the lumped M couples
/// each swung clamp's two DOFs (the conductor's longitudinal inertia along
/// the chord, its transverse inertia across it; the swing gives the
/// transverse DOF a chord-wise component), so it is block diagonal, not
/// diagonal; the block solve still gives M x = b to round-off.
#[test]
fn the_windy_sections_lumped_mass_solves_by_two_by_two_blocks() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/meshes/three-span-section.toml"
    );
    let mut section = Section::from_file(std::path::Path::new(path)).unwrap();
    section.mass = MassKind::Lumped;
    let state = statics::solve(&section).unwrap();
    let structure = LinearModel::new(&section, &state).structure();
    let mut solver = structure.mass_solver().unwrap();
    assert!(
        format!("{solver:?}").contains("block-diagonal"),
        "{solver:?}"
    );
    let n = structure.len();
    let b: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64).collect();
    let mut x = b.clone();
    solver.solve_vec(&mut x);
    let mut mx = vec![0.0; n];
    gallop::linalg::shared_pattern_mul(structure.pattern(), &[(structure.mass(), &x)], &mut mx);
    let residual = mx
        .iter()
        .zip(&b)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(residual < 1e-12 * 7.0, "residual {residual}");
}
