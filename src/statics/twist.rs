//! The static twist of the conductor under the eccentric ice's weight
//! (issue 21, docs/torsion.md "Statics"): per unit length
//! GJ ϑ″ = m_ice g e cos(ψ₀ + ϑ), the ice's mass centre at e (cos ψ, sin ψ)
//! in (y, z). ϑ = 0 at dead-ends and fixed clamps, a clamp spring k adds
//! k ϑ, a continuous clamp lets the twist run on.
//!
//! Solved by Newton on the mesh's nodes (the same `elements_per_span`
//! linear elements per span as the dynamics, unstretched lengths) with the
//! ice torque integrated by two-point Gauss in every element, so the
//! nonlinear cos ψ is resolved to O(h⁴) and the nodal twist converges as the
//! linear elements' O(h²). The weight acts through the mass centre whatever
//! the swing, so without the mean aerodynamic moment (not in the model yet)
//! the twist does not depend on the swing.

use super::SpanState;
use crate::error::SolveError;
use crate::model::{Section, SupportKind, TwistHold};

/// Newton stops when no nodal twist changes by more than this (rad).
const TOLERANCE: f64 = 1e-12;
/// Largest Newton step (rad) at any node, so a twist of several radians is
/// approached without overshoot.
const MAX_STEP: f64 = 0.5;
const MAX_ITERATIONS: usize = 200;

/// Two-point Gauss on [0, 1]: abscissae (weights ½ each).
const GAUSS: [f64; 2] = [0.211_324_865_405_187_1, 0.788_675_134_594_812_9];

/// rad, the static twist at every node of the mesh of `section` (spans ·
/// elements_per_span + 1, node-major along the line); empty without
/// torsion.
///
/// # Errors
/// [`SolveError::NoConvergence`] if Newton does not converge.
pub fn solve(section: &Section, spans: &[SpanState]) -> Result<Vec<f64>, SolveError> {
    let Some(t) = &section.torsion else {
        return Ok(Vec::new());
    };
    let ne = section.elements_per_span;
    let n = spans.len() * ne + 1;
    // Per node: held, or its spring (N·m/rad, 0 when free).
    let mut held = vec![false; n];
    let mut spring = vec![0.0; n];
    for (i, s) in section.supports.iter().enumerate() {
        let k = i * ne;
        match (s.kind, t.holds[i]) {
            (SupportKind::DeadEnd, _) | (_, TwistHold::Held) => held[k] = true,
            (_, TwistHold::Spring(c)) => spring[k] = c,
            (_, TwistHold::Continuous) => {}
        }
    }
    let ice = section.ice.as_ref();
    // Per span: element length (m) and the torque amplitude m_ice g e (N·m/m).
    let elements: Vec<(f64, f64)> = (0..spans.len())
        .map(|j| {
            let l = spans[j].catenary.unstretched_length / ne as f64;
            (l, t.first_moment(ice, j) * section.gravity)
        })
        .collect();
    let psi0 = t.eccentricity_angle;
    let mut twist = vec![0.0; n];
    let (mut diag, mut off, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut residual = f64::INFINITY;
    for iteration in 1..=MAX_ITERATIONS {
        diag.copy_from_slice(&spring);
        off.fill(0.0);
        for (k, r) in rhs.iter_mut().enumerate() {
            *r = -spring[k] * twist[k];
        }
        for (j, &(l, torque)) in elements.iter().enumerate() {
            let gj = t.stiffness / l;
            for e in 0..ne {
                let a = j * ne + e;
                let (ta, tb) = (twist[a], twist[a + 1]);
                diag[a] += gj;
                diag[a + 1] += gj;
                off[a] -= gj;
                rhs[a] -= gj * (ta - tb);
                rhs[a + 1] -= gj * (tb - ta);
                for xi in GAUSS {
                    let shape = [1.0 - xi, xi];
                    let psi = psi0 + shape[0] * ta + shape[1] * tb;
                    let (q, dq) = (torque * psi.cos(), -torque * psi.sin());
                    let w = 0.5 * l;
                    rhs[a] -= w * shape[0] * q;
                    rhs[a + 1] -= w * shape[1] * q;
                    diag[a] += w * shape[0] * shape[0] * dq;
                    diag[a + 1] += w * shape[1] * shape[1] * dq;
                    off[a] += w * shape[0] * shape[1] * dq;
                }
            }
        }
        for k in (0..n).filter(|&k| held[k]) {
            diag[k] = 1.0;
            rhs[k] = 0.0;
            off[k] = 0.0;
            if k > 0 {
                off[k - 1] = 0.0;
            }
        }
        residual = rhs.iter().fold(0.0, |m: f64, r| m.max(r.abs()));
        solve_tridiagonal(&mut diag, &off, &mut rhs);
        let largest = rhs.iter().fold(0.0, |m: f64, d| m.max(d.abs()));
        let scale = if largest > MAX_STEP {
            MAX_STEP / largest
        } else {
            1.0
        };
        for (x, d) in twist.iter_mut().zip(&rhs) {
            *x += scale * d;
        }
        if !largest.is_finite() {
            break;
        }
        if largest <= TOLERANCE {
            return Ok(twist);
        }
        if iteration == MAX_ITERATIONS {
            break;
        }
    }
    Err(SolveError::NoConvergence {
        what: "the static twist under the eccentric ice".into(),
        iterations: MAX_ITERATIONS,
        residual,
    })
}

/// Solves the symmetric tridiagonal system (diagonal `diag`, `off[k]`
/// coupling k and k + 1) in place: `rhs` becomes the solution (Thomas
/// algorithm; `diag` is overwritten).
fn solve_tridiagonal(diag: &mut [f64], off: &[f64], rhs: &mut [f64]) {
    let n = diag.len();
    for k in 1..n {
        let m = off[k - 1] / diag[k - 1];
        diag[k] -= m * off[k - 1];
        rhs[k] -= m * rhs[k - 1];
    }
    rhs[n - 1] /= diag[n - 1];
    for k in (0..n - 1).rev() {
        rhs[k] = (rhs[k] - off[k] * rhs[k + 1]) / diag[k];
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn thomas_solves_a_tridiagonal_system() {
        let (mut d, off, mut r) = (vec![4.0, 5.0, 6.0], vec![1.0, 2.0], vec![6.0, 17.0, 22.0]);
        super::solve_tridiagonal(&mut d, &off, &mut r);
        // x = (1, 2, 3): 4 + 2 = 6, 1 + 10 + 6 = 17, 4 + 18 = 22.
        for (x, e) in r.iter().zip([1.0, 2.0, 3.0]) {
            assert!((x - e).abs() < 1e-14);
        }
    }
}
