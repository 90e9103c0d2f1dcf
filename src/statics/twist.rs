//! The static twist of the conductor under the eccentric ice's weight and
//! the mean aerodynamic moment (issue 21, docs/torsion.md "Statics"): per
//! unit length GJ ϑ″ = m_ice g e cos(ψ₀ + ϑ) + ½ρU²D² C_M(θ + β − ϑ), the
//! ice's mass centre at e (cos ψ, sin ψ) in (y, z), the moment
//! M_x = −½ρU²D² C_M(α) of the mean wind at the static angle of attack
//! α = θ + β − ϑ (aerodynamics.md: θ the ice angle, β the wind's incidence).
//! ϑ = 0 at dead-ends and fixed clamps, a clamp spring k adds k ϑ, a
//! continuous clamp lets the twist run on.
//!
//! Solved by Newton on the mesh's nodes (the same `elements_per_span`
//! linear elements per span as the dynamics, unstretched lengths) with the
//! torque integrated by two-point Gauss in every element, so the
//! nonlinear cos ψ and C_M(α) are resolved to O(h⁴) and the nodal twist
//! converges as the linear elements' O(h²).
//!
//! Neither term depends on the swing: the weight acts through the mass
//! centre whatever the swing, and the angle of attack at rest is θ + β − ϑ
//! whatever the span's plane (`aero::section`). So the twist needs only the
//! unstretched lengths, and the statics solve it before the swing, whose
//! span loads take the drag and lift at the twisted angle
//! ([`super::solve_at`]).

use crate::aero::{SpanAero, Wind};
use crate::error::SolveError;
use crate::model::{Section, SupportKind, Torsion, TwistHold};

/// Newton stops when no nodal twist changes by more than this (rad).
const TOLERANCE: f64 = 1e-12;
/// Largest Newton step (rad) at any node, so a twist of several radians is
/// approached without overshoot.
const MAX_STEP: f64 = 0.5;
const MAX_ITERATIONS: usize = 200;

/// Two-point Gauss on [0, 1]: abscissae (weights ½ each).
const GAUSS: [f64; 2] = [0.211_324_865_405_187_1, 0.788_675_134_594_812_9];

/// The distributed torque on one span's conductor: GJ ϑ″ = f(ϑ) per unit
/// length.
struct SpanTorque<'a> {
    /// m, element length (unstretched).
    element: f64,
    /// N·m/m, m_ice g e (0 where the span is bare).
    ice: f64,
    /// The mean wind's moment: the span's aerodynamics, the wind and
    /// ½ρU²D² (N·m/m); `None` without `[aero]` and `[wind]`.
    moment: Option<(&'a SpanAero, &'a Wind, f64)>,
}

impl SpanTorque<'_> {
    /// N·m/m, f(ϑ) and df/dϑ (N·m/m per rad) at twist `twist` (rad), the
    /// ice's mass centre at ψ₀ + ϑ.
    fn at(&self, psi0: f64, twist: f64) -> (f64, f64) {
        let psi = psi0 + twist;
        let (mut f, mut slope) = (self.ice * psi.cos(), -self.ice * psi.sin());
        if let Some((aero, wind, pressure)) = self.moment {
            let alpha = aero.static_angle(wind) - twist;
            let (cm, cm_slope) = aero.coefficients.moment().eval(alpha);
            f += pressure * cm;
            slope -= pressure * cm_slope;
        }
        (f, slope)
    }
}

/// rad, the static twist at every node of the mesh of `section` (spans ·
/// elements_per_span + 1, node-major along the line) for the unstretched
/// span `lengths` (m); empty without torsion.
///
/// # Errors
/// [`SolveError::NoConvergence`] if Newton does not converge (with a mean
/// aerodynamic moment whose slope ½ρU²D² C_M′ exceeds GJ (π/L)² no
/// equilibrium near the untwisted state exists: torsional divergence).
pub fn solve(section: &Section, lengths: &[f64]) -> Result<Vec<f64>, SolveError> {
    let Some(t) = &section.torsion else {
        return Ok(Vec::new());
    };
    let ne = section.elements_per_span;
    let n = lengths.len() * ne + 1;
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
    let aero = crate::aero::span_aerodynamics(section);
    let spans = span_torques(section, t, lengths, aero.as_deref());
    let psi0 = t.eccentricity_angle;
    // A bundle's subconductors add T r² (docs/bundles.md).
    let stiffness = t.stiffness
        + (section.bundle.as_ref()).map_or(0.0, |b| b.static_tension_stiffness(&section.tension));
    let mut twist = vec![0.0; n];
    let (mut diag, mut off, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut residual = f64::INFINITY;
    for iteration in 1..=MAX_ITERATIONS {
        diag.copy_from_slice(&spring);
        off.fill(0.0);
        for (k, r) in rhs.iter_mut().enumerate() {
            *r = -spring[k] * twist[k];
        }
        for (j, span) in spans.iter().enumerate() {
            let l = span.element;
            let gj = stiffness / l;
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
                    let (q, dq) = span.at(psi0, shape[0] * ta + shape[1] * tb);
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
    let what = match aero {
        Some(_) => {
            "the static twist under the eccentric ice and the mean aerodynamic moment \
                    (a moment slope 1/2 rho U^2 D^2 dC_M/dalpha above GJ (pi/L)^2 diverges \
                    the twist)"
        }
        None => "the static twist under the eccentric ice",
    };
    Err(SolveError::NoConvergence {
        what: what.into(),
        iterations: MAX_ITERATIONS,
        residual,
    })
}

/// Per span, its element length, ice torque and mean aerodynamic moment.
fn span_torques<'a>(
    section: &'a Section,
    t: &Torsion,
    lengths: &[f64],
    aero: Option<&'a [SpanAero]>,
) -> Vec<SpanTorque<'a>> {
    let ne = section.elements_per_span as f64;
    let ice = section.ice.as_ref();
    (0..lengths.len())
        .map(|j| SpanTorque {
            element: lengths[j] / ne,
            ice: t.first_moment(ice, j) * section.gravity,
            moment: aero.zip(section.wind.as_ref()).map(|(a, wind)| {
                let d = a[j].diameter;
                (
                    &a[j],
                    wind,
                    0.5 * wind.air_density * wind.speed * wind.speed * d * d,
                )
            }),
        })
        .collect()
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
    use crate::model::Section;

    /// The twist's aerodynamic torque f = −M_x is minus the moment of the
    /// force model (`QuasiSteady::moment`) at rest, at the twisted angle.
    #[test]
    fn the_aerodynamic_torque_is_minus_the_force_models_moment() {
        let text = "title = \"t\"\n[conductor]\ndiameter = 0.03\nmass_per_length = 1.6\n\
            ea = 1.0e9\ntorsional_stiffness = 500.0\n[[support]]\nx = 0.0\nz = 40.0\n\
            kind = \"dead-end\"\n[[support]]\nx = 200.0\nz = 40.0\nkind = \"dead-end\"\n\
            [tension]\nhorizontal = 20000.0\n[aero]\nangle_deg = [0.0, 30.0, 90.0]\ncd = 1.0\n\
            cl = 0.0\ncm = [0.05, 0.25, -0.1]\n[wind]\nspeed = 12.0\nincidence_deg = 3.0\n";
        let section = Section::from_toml(text, "case").unwrap();
        let torsion = section.torsion.as_ref().unwrap();
        let aero = crate::aero::span_aerodynamics(&section).unwrap();
        let wind = section.wind.as_ref().unwrap();
        let spans = super::span_torques(&section, torsion, &[200.0], Some(&aero));
        for twist in [0.0, -0.3, 0.2] {
            let (f, slope) = spans[0].at(0.0, twist);
            let moment = aero[0].twisted(twist).global(wind).moment(0.0, 0.0);
            assert!((f + moment).abs() < 1e-12 * moment.abs(), "{f} {moment}");
            let h = 1e-6;
            let difference =
                (spans[0].at(0.0, twist + h).0 - spans[0].at(0.0, twist - h).0) / (2.0 * h);
            assert!(
                (slope - difference).abs() < 1e-6 * slope.abs(),
                "{slope} {difference}"
            );
        }
    }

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
