//! The geometrically nonlinear model (`[solver] geometry = "nonlinear"`,
//! issue 22): every span a chain of tension-only bars with three
//! translations per node, moving with its exact geometry
//! (docs/nonlinear.md, "Formulation").
//!
//! - [`aero`]: the quasi-steady load in each bar's current frame;
//! - [`chain`]: the bars' exact stretch, tension T = EA·max(ε, 0), internal
//!   force and tangent (material + geometric);
//! - [`equilibrium`]: Newton from the elastic catenary of the static state to
//!   the chain's own equilibrium under the same load;
//! - [`newmark`]: the time step with a Newton loop: Newmark's average
//!   acceleration, or the energy-momentum rule built on [`gradient`], the
//!   discrete gradient of a bar's strain energy (`[solver] scheme = "energy"`),
//!   or HHT-α;
//! - [`rk4`]: the explicit step, its step bounded by the axial waves;
//! - [`run`]: `gallop run` on the chains, its summary and output samples;
//! - [`starts`]: `--starts K`, the linear path's starts run on the chains;
//! - [`strings`]: the suspension strings, stiff tension-only bars from the
//!   crossarm to the clamp, which join the spans between two dead-ends
//!   into one chain ([`strings::section_chains`]).

pub mod aero;
pub mod chain;
pub mod gradient;
pub mod newmark;
pub mod rk4;
pub mod run;
pub mod starts;
pub mod strings;

use crate::error::SolveError;
use crate::linalg::block_tridiagonal::BlockTridiagonalLdl;
pub use chain::Chain;

/// Newton iterations at most, for the statics and for each time step.
pub const MAX_ITERATIONS: usize = 30;

/// The displacement (m, free DOFs, from the chain's reference) at which the
/// chain is in equilibrium under its lumped load (the dead load, and with
/// [`chain::SpanPart::aero`] the bars' wind force at rest, which moves with them), by
/// Newton on K_t(u) Δu = f_ext(u) − f_int(u) from u = 0 (K_t structural), until the residual is 1e-10 of
/// a node's load or the increment 1e-12 of the span's length.
///
/// # Errors
/// [`SolveError::NoConvergence`] if Newton does not converge within
/// [`MAX_ITERATIONS`], [`SolveError::NotPositiveDefinite`] if the tangent is
/// not positive definite (a slack chain).
pub fn equilibrium(chain: &Chain) -> Result<Vec<f64>, SolveError> {
    let n = chain.dofs();
    let (mut u, mut force, mut residual) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut tangent = vec![0.0; chain.stored()];
    let mut factor: Option<BlockTridiagonalLdl> = None;
    let (rest, mut load) = (vec![0.0; n], vec![0.0; n]);
    chain.external(&u, &rest, &mut load);
    let scale = load.iter().map(|f| f.abs()).fold(0.0, f64::max).max(1e-300);
    let mut norm = f64::INFINITY;
    for _ in 0..MAX_ITERATIONS {
        tangent.fill(0.0);
        chain.internal(&u, &mut force, Some(&mut tangent));
        chain.external(&u, &rest, &mut load);
        for (i, r) in residual.iter_mut().enumerate() {
            *r = load[i] - force[i];
        }
        norm = residual.iter().map(|r| r.abs()).fold(0.0, f64::max);
        if !norm.is_finite() {
            break;
        }
        if norm <= 1e-10 * scale {
            return Ok(u);
        }
        if !chain.factorise(&tangent, &mut factor) {
            return Err(SolveError::NotPositiveDefinite {
                matrix: "the nonlinear static tangent".into(),
            });
        }
        let step = &mut residual;
        factor.as_ref().expect("factorised").solve_in_place(step);
        let mut increment = 0.0_f64;
        for (x, d) in u.iter_mut().zip(step.iter()) {
            *x += d;
            increment = increment.max(d.abs());
        }
        // Round-off in the tensions (EA ε from positions of hundreds of
        // metres) floors the residual near 1e-6 N; the increment still
        // tells convergence.
        if increment <= 1e-12 * chain.unstretched_length() {
            return Ok(u);
        }
    }
    Err(SolveError::NoConvergence {
        what: "the nonlinear statics".into(),
        iterations: MAX_ITERATIONS,
        residual: norm / scale,
    })
}
