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
//! converges as the linear elements' O(h²). The load is applied by
//! continuation from the untwisted state and only stable equilibria are
//! accepted ([`solve`]): the equation can have unstable solutions too.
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
/// Largest Newton step (rad) at any node within one load step: a larger
/// one means the load step left the branch's basin, and it is halved.
const MAX_STEP: f64 = 0.5;
/// Newton iterations allowed per load step.
const MAX_ITERATIONS: usize = 50;
/// Smallest load step (fraction of the full load) before the branch is
/// declared to end.
const MIN_LOAD_STEP: f64 = 1.0 / 4096.0;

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
    /// ice's mass centre at ψ₀ + ϑ, both loads scaled by `factor`.
    fn at(&self, psi0: f64, twist: f64, factor: f64) -> (f64, f64) {
        let psi = psi0 + twist;
        let (mut f, mut slope) = (self.ice * psi.cos(), -self.ice * psi.sin());
        if let Some((aero, wind, pressure)) = self.moment {
            let alpha = aero.static_angle(wind) - twist;
            let (cm, cm_slope) = aero.coefficients.moment().eval(alpha);
            f += pressure * cm;
            slope -= pressure * cm_slope;
        }
        (factor * f, factor * slope)
    }
}

/// The twist's equilibrium problem on the mesh's nodes.
struct Problem<'a> {
    spans: Vec<SpanTorque<'a>>,
    /// GJ, N·m²/rad.
    stiffness: f64,
    elements: usize,
    /// rad, ψ₀.
    psi0: f64,
    /// Per node: held.
    held: Vec<bool>,
    /// Per node: its clamp spring (N·m/rad, 0 when free).
    spring: Vec<f64>,
}

impl Problem<'_> {
    /// Newton from `twist` (rad per node) to the equilibrium under
    /// `factor` × the full load. With `stable_only` the equilibrium is
    /// accepted only if every step stays below [`MAX_STEP`] and the tangent
    /// stiffness there is positive definite, i.e. it is a stable
    /// equilibrium of the twist; without, steps are scaled down to
    /// [`MAX_STEP`] and any equilibrium is accepted.
    ///
    /// # Errors
    /// The residual (N·m) of the last iterate when Newton leaves the basin,
    /// does not converge, or converges on an unstable equilibrium.
    fn newton(&self, twist: &mut [f64], factor: f64, stable_only: bool) -> Result<(), f64> {
        let n = twist.len();
        let (mut diag, mut off, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut residual = f64::INFINITY;
        let iterations = if stable_only {
            MAX_ITERATIONS
        } else {
            4 * MAX_ITERATIONS
        };
        for _ in 0..iterations {
            residual = self.linearise(twist, factor, &mut diag, &mut off, &mut rhs);
            let positive = solve_tridiagonal(&mut diag, &off, &mut rhs);
            let largest = rhs.iter().fold(0.0, |m: f64, d| m.max(d.abs()));
            if !largest.is_finite() || (stable_only && largest > MAX_STEP) {
                break;
            }
            let scale = if largest > MAX_STEP {
                MAX_STEP / largest
            } else {
                1.0
            };
            for (x, d) in twist.iter_mut().zip(&rhs) {
                *x += scale * d;
            }
            if largest <= TOLERANCE {
                // The tangent at the previous iterate, 1e-12 rad away.
                return if positive || !stable_only {
                    Ok(())
                } else {
                    Err(residual)
                };
            }
        }
        Err(residual)
    }

    /// Fills the tangent stiffness (`diag`, `off`: symmetric tridiagonal,
    /// N·m/rad) and the out-of-balance torque `rhs` (N·m) at `twist` under
    /// `factor` × the load; returns the largest |rhs|.
    fn linearise(
        &self,
        twist: &[f64],
        factor: f64,
        diag: &mut [f64],
        off: &mut [f64],
        rhs: &mut [f64],
    ) -> f64 {
        let ne = self.elements;
        diag.copy_from_slice(&self.spring);
        off.fill(0.0);
        for (k, r) in rhs.iter_mut().enumerate() {
            *r = -self.spring[k] * twist[k];
        }
        for (j, span) in self.spans.iter().enumerate() {
            let l = span.element;
            let gj = self.stiffness / l;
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
                    let (q, dq) = span.at(self.psi0, shape[0] * ta + shape[1] * tb, factor);
                    let w = 0.5 * l;
                    rhs[a] -= w * shape[0] * q;
                    rhs[a + 1] -= w * shape[1] * q;
                    diag[a] += w * shape[0] * shape[0] * dq;
                    diag[a + 1] += w * shape[1] * shape[1] * dq;
                    off[a] += w * shape[0] * shape[1] * dq;
                }
            }
        }
        for k in (0..twist.len()).filter(|&k| self.held[k]) {
            diag[k] = 1.0;
            rhs[k] = 0.0;
            off[k] = 0.0;
            if k > 0 {
                off[k - 1] = 0.0;
            }
        }
        rhs.iter().fold(0.0, |m: f64, r| m.max(r.abs()))
    }
}

/// rad, the static twist at every node of the mesh of `section` (spans ·
/// elements_per_span + 1, node-major along the line) for the unstretched
/// span `lengths` (m); empty without torsion.
///
/// The twist's equilibrium can have several solutions (C_M(α) and cos ψ are
/// not monotonic), some unstable: Newton from the untwisted state straight
/// to the full load can land on one of those. The static twist is instead
/// the stable equilibrium the line reaches as its load grows from zero:
/// continuation in a load factor s (ice torque and mean moment both × s,
/// s = 0 … 1; for the moment s is (U_s/U)²), each load step by Newton from
/// the previous equilibrium, accepted only if Newton stays near it (steps
/// below 0.5 rad) and ends where the tangent stiffness is positive definite;
/// a rejected step is halved. If the stable branch ends before the full
/// load (a load step shrinks below 1/4096: the twist's stiffness
/// GJ k² − ½ρU²D² C_M′ − m_ice g e sin ψ has reached zero, static
/// torsional divergence), the static twist is the equilibrium Newton
/// reaches from the untwisted state at the full load, an unstable one.
///
/// # Errors
/// [`SolveError::TwistDivergence`] if the stable branch ends and Newton from
/// the untwisted state does not converge either.
pub fn solve(section: &Section, lengths: &[f64]) -> Result<StaticTwist, SolveError> {
    let Some(t) = &section.torsion else {
        return Ok(StaticTwist::default());
    };
    let ne = section.elements_per_span;
    let n = lengths.len() * ne + 1;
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
    let problem = Problem {
        spans: span_torques(section, t, lengths, aero.as_deref()),
        // A bundle's subconductors add T r² (docs/bundles.md).
        stiffness: t.stiffness
            + (section.bundle.as_ref())
                .map_or(0.0, |b| b.static_tension_stiffness(&section.tension)),
        elements: ne,
        psi0: t.eccentricity_angle,
        held,
        spring,
    };
    let mut twist = vec![0.0; n];
    let (mut reached, mut step) = (0.0, 1.0);
    let mut trial = twist.clone();
    while reached < 1.0 {
        let target = f64::min(reached + step, 1.0);
        trial.copy_from_slice(&twist);
        match problem.newton(&mut trial, target, true) {
            Ok(()) => {
                std::mem::swap(&mut twist, &mut trial);
                reached = target;
                step *= 2.0;
            }
            Err(_) => {
                step *= 0.5;
                if step < MIN_LOAD_STEP {
                    break;
                }
            }
        }
    }
    if reached < 1.0 {
        // Past the end of the stable branch (static torsional divergence):
        // the equilibrium Newton reaches from the untwisted state, whose
        // instability the stability scan then shows as a real root.
        twist.fill(0.0);
        problem
            .newton(&mut twist, 1.0, false)
            .map_err(|residual| divergence(aero.is_some(), reached, residual))?;
    }
    Ok(StaticTwist {
        nodes: twist,
        branch_end: (reached < 1.0).then_some(reached),
    })
}

/// The static twist [`solve`] finds.
#[derive(Debug, Clone, Default)]
pub struct StaticTwist {
    /// rad, the twist at every mesh node; empty without torsion.
    pub nodes: Vec<f64>,
    /// The load factor at which the stable branch ended (static torsional
    /// divergence), when `nodes` is the unstable equilibrium past it;
    /// `None` when the stable branch carries the full load.
    pub branch_end: Option<f64>,
}

/// The error of a stable branch that ends at load factor `reached`, with
/// no equilibrium beyond.
fn divergence(wind: bool, reached: f64, residual: f64) -> SolveError {
    SolveError::TwistDivergence {
        load: if wind {
            "the eccentric ice and the mean aerodynamic moment"
        } else {
            "the eccentric ice"
        },
        reached,
        iterations: 4 * MAX_ITERATIONS,
        residual,
    }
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
/// algorithm; `diag` is overwritten by the pivots). Returns whether every
/// pivot is positive, i.e. whether the matrix is positive definite
/// (Sylvester: the pivots are the ratios of the leading minors).
fn solve_tridiagonal(diag: &mut [f64], off: &[f64], rhs: &mut [f64]) -> bool {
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
    diag.iter().all(|&d| d > 0.0)
}

#[cfg(test)]
mod tests {
    use crate::model::Section;

    /// The twist's aerodynamic torque f = −M_x is minus the moment of the
    /// force model at rest, at the twisted angle, from the exact curves
    /// (`QuasiSteady::mean_load`; `moment` reads the direction table, whose
    /// resampling differs by ~1e-11).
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
            let (f, slope) = spans[0].at(0.0, twist, 1.0);
            let moment = aero[0].twisted(twist).global(wind).mean_load(0.0)[2];
            assert!((f + moment).abs() < 1e-12 * moment.abs(), "{f} {moment}");
            let h = 1e-6;
            let difference = (spans[0].at(0.0, twist + h, 1.0).0
                - spans[0].at(0.0, twist - h, 1.0).0)
                / (2.0 * h);
            assert!(
                (slope - difference).abs() < 1e-6 * slope.abs(),
                "{slope} {difference}"
            );
        }
    }

    #[test]
    fn thomas_solves_a_tridiagonal_system() {
        let (mut d, off, mut r) = (vec![4.0, 5.0, 6.0], vec![1.0, 2.0], vec![6.0, 17.0, 22.0]);
        assert!(super::solve_tridiagonal(&mut d, &off, &mut r));
        // x = (1, 2, 3): 4 + 2 = 6, 1 + 10 + 6 = 17, 4 + 18 = 22.
        for (x, e) in r.iter().zip([1.0, 2.0, 3.0]) {
            assert!((x - e).abs() < 1e-14);
        }
    }
}
