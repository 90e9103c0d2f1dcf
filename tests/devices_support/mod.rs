//! The taut span the device tests share, and the element-level checks'
//! scatter into dense matrices.
//!
//! One level 300 m span between dead-ends, a fictitious stiff conductor
//! (EA = 10⁹ N) at a tension that leaves a sag of span/1000, so its
//! out-of-plane family is the taut string to a few 1e-6 (shallow-cable
//! corrections go as (sag/span)²) and its in-plane one nearly (λ² ≈ 0.1).
//! 120 elements put a node at a half, a third and a twentieth of the span.

#![allow(dead_code)] // each test binary uses its own part

use crate::modal_support::{build, level_case, G};
use faer::c64;
use gallop::assemble::LinearModel;
use gallop::mesh::{DofKind, Mesh};
use gallop::model::Section;
use gallop::statics::StaticState;
use std::f64::consts::PI;

pub const SPAN: f64 = 300.0;
/// kg/m.
pub const MASS: f64 = 1.628;
/// N: sag/span = w l / (8 H) = 1/1000.
pub const H: f64 = MASS * G * SPAN * 1000.0 / 8.0;
pub const EA: f64 = 1e9;
pub const ELEMENTS: usize = 120;

/// The taut span's case text with `extra` (the devices) appended.
pub fn case(extra: &str) -> String {
    level_case(&[SPAN], (0.0, 0.0), MASS, EA, H, ELEMENTS) + extra
}

/// The taut span's case text with `conductor` keys (torsion, a bundle)
/// added to its `[conductor]` table and `extra` appended.
pub fn with_conductor(conductor: &str, extra: &str) -> String {
    case(extra).replacen("[tension]", &format!("{conductor}\n[tension]"), 1)
}

/// The string's (l, H, m): horizontal span (m), horizontal tension (N) and
/// mass per horizontal length (kg/m), as the taut-string theory takes them.
pub fn string(state: &StaticState) -> (f64, f64, f64) {
    let s = &state.spans[0];
    let l = s.length();
    (
        l,
        s.catenary.horizontal,
        s.mass_per_length * s.catenary.unstretched_length / l,
    )
}

/// The case's section with its devices, and the model of the same section
/// without them (for the element-level checks, which add the devices' own
/// blocks).
pub fn bare_model(text: &str) -> (Section, StaticState, LinearModel) {
    let (section, state, _) = build(text);
    let mut bare = section.clone();
    bare.point_masses.clear();
    bare.dampers.clear();
    let model = LinearModel::new(&bare, &state);
    (section, state, model)
}

/// Adds the n × n row-major local `block` on global `dofs` into `matrix`.
pub fn scatter(dofs: &[Option<usize>], block: &[f64], matrix: &mut faer::Mat<f64>) {
    let n = dofs.len();
    for (a, da) in dofs.iter().enumerate() {
        for (b, db) in dofs.iter().enumerate() {
            if let (Some(i), Some(j)) = (da, db) {
                matrix[(*i, *j)] += block[a * n + b];
            }
        }
    }
}

/// The rows and columns of the out-of-plane DOFs of `matrix`.
pub fn out_of_plane_block(mesh: &Mesh, matrix: &faer::Mat<f64>) -> faer::Mat<f64> {
    let w: Vec<usize> = (0..mesh.dofs.len())
        .filter(|&i| mesh.dofs.kind(i) == DofKind::OutOfPlane)
        .collect();
    faer::Mat::from_fn(w.len(), w.len(), |a, b| matrix[(w[a], w[b])])
}

/// The complex z of mode `n` of the string with dashpot ratio `eta` at
/// fraction `a` (Newton on the frequency equation η sinh(z a) sinh(z b) + sinh z = 0 of a
/// taut string with a point dashpot, `tests/devices_damper.rs`; b = 1 − a).
pub fn string_root(eta: f64, a: f64, n: usize) -> c64 {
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
