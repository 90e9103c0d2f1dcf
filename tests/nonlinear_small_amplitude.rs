//! Why the chain's small-amplitude in-plane frequencies leave the linear
//! model's on a sagging span (issue 22, validation 1): the linear model is
//! Irvine's shallow cable (Irvine, *Cable Structures*, MIT Press 1981,
//! §3.3), which drops terms of relative order (sag/span)²; the chain keeps
//! the exact geometry.
//!
//! The chain's small-amplitude frequencies are those of its linearisation
//! about its own equilibrium: the eigenvalues of M⁻¹ K_t, K_t the chain's
//! tangent (material and geometric) at rest and M its lumped mass.

use gallop::mesh::Family;
use gallop::modal::Symmetry;
use gallop::model::Section;
use gallop::nonlinear::{self, strings};
use gallop::statics;
use gallop::transient::Transient;
use nalgebra::{DMatrix, SymmetricEigen};
use std::f64::consts::PI;

/// kg/m, N, m: the Drake-like conductor and span of the table.
const MASS: f64 = 2.375;
const H: f64 = 25000.0;
const SPAN: f64 = 350.0;
const GRAVITY: f64 = 9.80665;

/// A level single span of 350 m between dead-ends at 200 elements, lumped
/// mass (the chain's, so the discretisations match), with H and EA scaled
/// by `a` and `a³`: Irvine's λ² = (wl/H)² l/(H L_e/EA) stays the same
/// while sag/span falls as 1/a.
fn level_span(a: f64) -> Section {
    let text = format!(
        "title = \"level span\"\n\
         [conductor]\ndiameter = 0.03556\nmass_per_length = {MASS}\nea = {}\n\
         [[support]]\nx = 0.0\nz = 30.0\nkind = \"dead-end\"\n\
         [[support]]\nx = {SPAN}\nz = 30.0\nkind = \"dead-end\"\n\
         [tension]\nhorizontal = {}\n\
         [mesh]\nelements_per_span = 200\nmass = \"lumped\"\n\
         [damping]\nratio = 0.0\n\
         [solver]\nscheme = \"newmark\"\ngeometry = \"nonlinear\"\ndt = 0.01\nduration = 1.0\n",
        1.0e8 * a.powi(3),
        H * a
    );
    Section::from_toml(&text, "level span").unwrap()
}

/// rad/s and the in-plane share of the kinetic energy (global x and z) of
/// every mode of the chain's linearisation about its equilibrium.
fn chain_modes(section: &Section) -> Vec<(f64, f64)> {
    let state = statics::solve(section).unwrap();
    let chain = strings::section_chains(section, &state).remove(0);
    let rest = nonlinear::equilibrium(&chain).unwrap();
    let n = chain.dofs();
    let mut tangent = vec![0.0; chain.stored()];
    chain.internal(&rest, &mut vec![0.0; n], Some(&mut tangent));
    // M^-1/2 K M^-1/2, dense: a few hundred DOFs.
    let pattern = chain.pattern();
    let mut k = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        let stored = pattern.col_ptr()[j]..pattern.col_ptr()[j + 1];
        for (&i, &t) in pattern.row_idx()[stored.clone()]
            .iter()
            .zip(&tangent[stored])
        {
            k[(i, j)] += t / (chain.mass[i] * chain.mass[j]).sqrt();
        }
    }
    let eigen = SymmetricEigen::new(k);
    (0..n)
        .map(|c| {
            let shape = eigen.eigenvectors.column(c);
            let across: f64 = (1..n).step_by(3).map(|i| shape[i] * shape[i]).sum();
            (eigen.eigenvalues[c].max(0.0).sqrt(), 1.0 - across)
        })
        .collect()
}

/// The relative change ω_exact/ω_shallow − 1 of a level span's first
/// antisymmetric in-plane mode, v = sin(2πx/l) (an independent estimate, to
/// first order in the static slope α = c (x/l − ½), c = wl/H):
///
/// - the mode does not change the tension (to first order), so each bar
///   keeps its length: the chord-wise displacement is u = −∫ α v′ dx, whose
///   kinetic energy ∫ m u̇² the shallow theory drops (ratio k_m = ∫u²/∫v²);
/// - a bar turned by Δv keeping its length turns by Δv/cos α, not Δv: the
///   geometric stiffness ∫ H v′² grows by k_s = ∫α² v′²/∫v′².
///
/// Rayleigh's quotient gives ω²/ω₀² = (1 + k_s)/(1 + k_m); both k are
/// c² times a number, so the change falls as (sag/span)² (c = 8 sag/span).
fn shallow_cable_correction(a: f64) -> f64 {
    let c = MASS * GRAVITY * SPAN / (H * a);
    let points = 20_000;
    let h = 1.0 / points as f64;
    let (mut u, mut uu, mut vv, mut ss, mut dd) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..points {
        // Midpoint rule on ξ = x/l ∈ (0, 1); v = sin 2πξ, v′ = 2π cos 2πξ.
        let xi = (i as f64 + 0.5) * h;
        let alpha = c * (xi - 0.5);
        let (v, dv) = ((2.0 * PI * xi).sin(), 2.0 * PI * (2.0 * PI * xi).cos());
        let du = -alpha * dv;
        uu += (u + 0.5 * h * du).powi(2) * h;
        u += h * du;
        vv += v * v * h;
        ss += alpha * alpha * dv * dv * h;
        dd += dv * dv * h;
    }
    let (km, ks) = (uu / vv, ss / dd);
    ((1.0 + ks) / (1.0 + km)).sqrt() - 1.0
}

/// The chain's first antisymmetric in-plane frequency against the linear
/// model's, relative: ω_chain/ω_linear − 1.
fn antisymmetric_gap(a: f64) -> f64 {
    let section = level_span(a);
    let linear = (Transient::prepare(section.clone()).unwrap().modes.modes)
        .into_iter()
        .find(|m| m.family == Family::InPlane && m.symmetry == Symmetry::Antisymmetric)
        .unwrap()
        .omega;
    let chain = chain_modes(&section)
        .into_iter()
        .filter(|&(_, in_plane)| in_plane > 0.5)
        .map(|(omega, _)| omega)
        .min_by(|x, y| (x - linear).abs().total_cmp(&(y - linear).abs()))
        .unwrap();
    chain / linear - 1.0
}

/// Goal: on a level 350 m span (sag/span 0.041, 0.020, 0.010 at the same
/// λ²), the chain's first antisymmetric in-plane mode differs from the
/// linear model's by the shallow-cable approximation alone: the gap is the
/// first-order estimate of [`shallow_cable_correction`] within 5 % of
/// itself, and falls by 4 when sag/span halves (order 2 within 0.1).
/// Measured: −6.645e-3, −1.683e-3, −4.265e-4 against −6.599e-3,
/// −1.675e-3, −4.203e-4.
#[test]
fn the_in_plane_gap_is_the_shallow_cable_approximation() {
    let mut gaps = Vec::new();
    for a in [1.0, 2.0, 4.0] {
        let (gap, estimate) = (antisymmetric_gap(a), shallow_cable_correction(a));
        eprintln!(
            "sag/span {:.4}: chain − linear {gap:.3e}, estimate {estimate:.3e}",
            MASS * GRAVITY * SPAN / (8.0 * H * a)
        );
        assert!(
            (gap / estimate - 1.0).abs() < 0.05,
            "{gap} against {estimate}"
        );
        gaps.push(gap);
    }
    for pair in gaps.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((order - 2.0).abs() < 0.1, "order {order} ({pair:?})");
    }
}
