//! Newmark-β and HHT-α, implicit, with the effective matrix factorised once.
//!
//! HHT-α (Hilber, Hughes & Taylor 1977) weights the elastic, damping and
//! external forces between the old and the new time:
//!
//! M a₁ + (1 − α)(C v₁ + K q₁) + α (C v₀ + K q₀) = (1 − α) F₁ + α F₀
//!
//! with the Newmark relations for q₁, v₁, a₁. α = 0 is plain Newmark; γ = ½,
//! β = ¼ the average-acceleration rule (unconditionally stable, second order,
//! no amplitude decay). HHT takes α ∈ (0, ⅓], γ = ½ + α, β = (1 + α)²/4:
//! second order, unconditionally stable, damping the high modes.
//!
//! Solving for q₁ gives K_eff q₁ = rhs with, for C = C_sparse + β U Uᵀ +
//! W Wᵀ ([`crate::assemble::damping`]),
//!
//! K_eff = a₀ M + (1 − α)(a₁ C_sparse + K_sparse) + (1 − α)(1 + a₁β) U Uᵀ
//! \+ (1 − α) a₁ W Wᵀ,
//!
//! factorised once (bordered LDLᵀ with U; the dense W of the modal damping
//! by Woodbury, [`LowRankSolver`]: 4 · n · N flops more per solve). A load that depends on
//! the state (the aerodynamics) is iterated within the step by fixed point:
//! F₁ is re-evaluated at the latest (q₁, v₁) and the linear solve repeated
//! until the increment falls below the [`LoadCoupling::Implicit`] tolerance
//! relative to q (or [`Newmark::absolute_tolerance`], a picometre); each
//! pass costs one banded solve, so the step stays linear in the number of
//! DOFs. [`LoadCoupling::Explicit`] stops after the first pass instead: the
//! load is taken once, at the predicted state (q + dt v + dt²/2 a,
//! v + dt a). Its velocity is O(dt²) from v₁, so the rule stays second
//! order (measured in `tests/transient_galloping.rs`); HHT then reuses that
//! load as F₀ of the next step, one evaluation per step in all.

use super::{Forcing, InternalForce, State, Structure};
use crate::error::IntegrateError;
use crate::linalg::{wide, LowRankSolver, PackedProduct, SpdSolver};
use std::sync::Arc;

/// Parameters of the Newmark family.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkParams {
    pub gamma: f64,
    pub beta: f64,
    /// HHT α; 0 for plain Newmark.
    pub alpha: f64,
}

impl NewmarkParams {
    /// Average acceleration (trapezoidal) rule.
    pub const AVERAGE_ACCELERATION: Self = Self {
        gamma: 0.5,
        beta: 0.25,
        alpha: 0.0,
    };

    /// HHT-α with its second-order γ and β.
    ///
    /// # Panics
    /// Unless 0 ≤ α ≤ ⅓.
    pub fn hht(alpha: f64) -> Self {
        assert!((0.0..=1.0 / 3.0).contains(&alpha), "HHT alpha in [0, 1/3]");
        Self {
            gamma: 0.5 + alpha,
            beta: 0.25 * (1.0 + alpha) * (1.0 + alpha),
            alpha,
        }
    }
}

/// Largest number of fixed-point passes per step.
const MAX_ITERATIONS: usize = 30;

// The case setting (`[solver] aero_load`), defined with the case so the
// model does not depend on the integrator.
pub use crate::model::solver::{LoadCoupling, DEFAULT_LOAD_TOLERANCE};

/// The Newmark/HHT integrator with its factorised K_eff and workspace, on
/// the internal force `R`.
#[derive(Debug)]
pub struct Newmark<R = Structure> {
    /// Shared (`Arc`): one copy of the matrices however many hold it.
    structure: Arc<Structure>,
    internal: Arc<R>,
    params: NewmarkParams,
    dt: f64,
    solver: LowRankSolver,
    /// M and C packed for the history terms.
    mass_damping: PackedProduct<2>,
    /// a0 .. a5 of the Newmark relations.
    c: [f64; 6],
    /// How the state-dependent load is taken within a step.
    pub load: LoadCoupling,
    /// m, increments below this count as converged whatever q is: without
    /// it a motion damped to round-off (|q| ~ 1e-11 m) never meets the
    /// relative test, the force's own round-off being larger.
    pub absolute_tolerance: f64,
    q_old: Vec<f64>,
    v_old: Vec<f64>,
    a_old: Vec<f64>,
    force_old: Vec<f64>,
    internal_old: Vec<f64>,
    force: Vec<f64>,
    history: Vec<f64>,
    mq: Vec<f64>,
    cq: Vec<f64>,
    rhs: Vec<f64>,
    scratch: Vec<f64>,
    initialised: bool,
    /// Load-and-solve passes since the start.
    passes: u64,
}

impl Newmark {
    /// Factorises K_eff for step `dt` (s).
    ///
    /// # Errors
    /// [`crate::error::SolveError`] if K_eff is not positive definite.
    ///
    /// # Panics
    /// If dt is not positive and finite or β, γ are not positive.
    pub fn new(
        structure: impl Into<Arc<Structure>>,
        params: NewmarkParams,
        dt: f64,
    ) -> Result<Self, IntegrateError> {
        let structure: Arc<Structure> = structure.into();
        Self::with_internal_force(structure.clone(), structure, params, dt)
    }
}

impl<R: InternalForce> Newmark<R> {
    /// The same with the internal force `internal` instead of the linear
    /// structure's own: K_eff takes its tangent at rest, M and C_sparse stay
    /// `structure`'s.
    ///
    /// # Errors
    /// As [`Newmark::new`].
    ///
    /// # Panics
    /// As [`Newmark::new`].
    pub fn with_internal_force(
        structure: Arc<Structure>,
        internal: Arc<R>,
        params: NewmarkParams,
        dt: f64,
    ) -> Result<Self, IntegrateError> {
        assert!(dt > 0.0 && dt.is_finite() && params.beta > 0.0 && params.gamma > 0.0);
        let NewmarkParams { gamma, beta, alpha } = params;
        let c = [
            1.0 / (beta * dt * dt),
            gamma / (beta * dt),
            1.0 / (beta * dt),
            0.5 / beta - 1.0,
            gamma / beta - 1.0,
            dt * (0.5 * gamma / beta - 1.0),
        ];
        let w = 1.0 - alpha;
        let n = structure.len();
        let tangent = internal.tangent(&vec![0.0; n]);
        let values: Vec<f64> = (0..structure.mass.len())
            .map(|p| {
                c[0] * structure.mass[p] + w * (c[1] * structure.damping[p] + tangent.sparse[p])
            })
            .collect();
        let mut u = tangent.lowrank.into_owned();
        u.scale((w * (1.0 + c[1] * structure.span_damping)).sqrt());
        let banded = SpdSolver::new(
            &structure.symbolic,
            &values,
            &u,
            1,
            "the Newmark effective matrix",
        )?;
        let modal = structure.modal_damping().scaled((w * c[1]).sqrt());
        let solver = LowRankSolver::new(banded, modal)?;
        let zeros = || vec![0.0; n];
        Ok(Self {
            params,
            dt,
            solver,
            mass_damping: PackedProduct::new(
                &structure.pattern,
                structure.symbolic.layout().chain_stride(),
                [&structure.mass, &structure.damping],
            ),
            c,
            load: LoadCoupling::default(),
            absolute_tolerance: 1e-12,
            q_old: zeros(),
            v_old: zeros(),
            a_old: zeros(),
            force_old: zeros(),
            internal_old: zeros(),
            force: zeros(),
            history: zeros(),
            mq: zeros(),
            cq: zeros(),
            rhs: zeros(),
            scratch: vec![0.0; internal.scratch_len()],
            initialised: false,
            passes: 0,
            structure,
            internal,
        })
    }

    /// s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The structure it integrates.
    pub fn structure(&self) -> &Arc<Structure> {
        &self.structure
    }

    /// Load-and-solve passes of the load iteration since the start (one per
    /// step for a load that does not depend on the state, and for
    /// [`LoadCoupling::Explicit`]).
    pub fn passes(&self) -> u64 {
        self.passes
    }

    /// Consistent initial acceleration a₀ = M⁻¹ (F₀ − C v₀ − K q₀).
    fn initialise<F: Forcing>(
        &mut self,
        state: &mut State,
        forcing: &mut F,
    ) -> Result<(), IntegrateError> {
        let n = self.structure.len();
        let mut mass = self.structure.mass_solver()?;
        forcing.force(state.t, &state.q, &state.v, &mut self.force_old);
        self.internal.internal_force(
            &state.q,
            &state.v,
            &mut self.scratch,
            &mut self.internal_old,
        );
        for i in 0..n {
            state.a[i] = self.force_old[i] - self.internal_old[i];
        }
        mass.solve_vec(&mut state.a);
        self.initialised = true;
        Ok(())
    }

    /// Advances `state` by one step. Allocates nothing after the first step.
    ///
    /// # Errors
    /// [`IntegrateError::NoConvergence`] if the load iteration does not
    /// converge; [`IntegrateError::Diverged`] on a non-finite state.
    pub fn step<F: Forcing>(
        &mut self,
        state: &mut State,
        forcing: &mut F,
    ) -> Result<(), IntegrateError> {
        if !self.initialised {
            self.initialise(state, forcing)?;
        }
        wide(
            #[inline(always)]
            || {
                let [a0, a1, a2, a3, a4, a5] = self.c;
                let alpha = self.params.alpha;
                let w = 1.0 - alpha;
                let n = self.mq.len();
                assert!(state.q.len() == n && state.v.len() == n && state.a.len() == n);
                let t1 = state.t + self.dt;
                // The old state kept by swapping buffers (state.a is rewritten by
                // every accepted iterate, and the load reads q and v only); the
                // terms of the right-hand side fixed by it; the predictor: constant
                // acceleration over the step (its rates by the Newmark relations are
                // v + dt a and a).
                std::mem::swap(&mut state.q, &mut self.q_old);
                std::mem::swap(&mut state.v, &mut self.v_old);
                std::mem::swap(&mut state.a, &mut self.a_old);
                let dt = self.dt;
                // Every loop zips slices rather than indexing through `self`, so
                // that it vectorises (`benches/README.md`).
                let old = self.q_old.iter().zip(&self.v_old).zip(&self.a_old);
                let history = self.mq.iter_mut().zip(self.cq.iter_mut());
                let predicted = state.q.iter_mut().zip(state.v.iter_mut());
                for (((&q, &v), &a), ((mq, cq), (q1, v1))) in old.zip(history.zip(predicted)) {
                    *mq = a0 * q + a2 * v + a3 * a;
                    *cq = w * (a1 * q + a4 * v + a5 * a);
                    *q1 = q + dt * v + 0.5 * dt * dt * a;
                    *v1 = v + dt * a;
                }
                self.mass_damping
                    .mul([&self.mq, &self.cq], &mut self.history);
                self.structure
                    .add_low_rank_damping(&self.cq, &mut self.scratch, &mut self.history);
                if alpha != 0.0 {
                    let old = self.force_old.iter().zip(&self.internal_old);
                    for (h, (f, r)) in self.history.iter_mut().zip(old) {
                        *h += alpha * (f - r);
                    }
                }
                let tolerance = match self.load {
                    _ if !forcing.depends_on_state() => None,
                    LoadCoupling::Implicit { tolerance } => Some(tolerance),
                    LoadCoupling::Explicit => None,
                };
                let mut increment = f64::INFINITY;
                for _ in 0..MAX_ITERATIONS {
                    forcing.force(t1, &state.q, &state.v, &mut self.force);
                    let fixed = self.force.iter().zip(&self.history);
                    for (rhs, (f, h)) in self.rhs.iter_mut().zip(fixed) {
                        *rhs = w * f + h;
                    }
                    self.solver.solve_vec(&mut self.rhs);
                    self.passes += 1;
                    let Some(tolerance) = tolerance else {
                        let finite = self.accept(state);
                        return self.finish(state, forcing, t1, finite);
                    };
                    let scale;
                    (increment, scale) = increment_and_scale(&self.rhs, &state.q);
                    let finite = self.accept(state);
                    if increment <= tolerance * scale + self.absolute_tolerance {
                        return self.finish(state, forcing, t1, finite);
                    }
                }
                Err(IntegrateError::NoConvergence {
                    scheme: "Newmark",
                    t: t1,
                    iterations: MAX_ITERATIONS,
                    increment,
                })
            },
        )
    }

    /// Takes the solve in `rhs` as the new q₁ (by swapping the buffers: `rhs`
    /// is rewritten by the next pass), with v₁ and a₁ from it in one pass;
    /// returns whether q₁ and v₁ are finite.
    #[inline(always)]
    fn accept(&mut self, state: &mut State) -> bool {
        let [c0, c1, c2, c3, c4, c5] = self.c;
        std::mem::swap(&mut self.rhs, &mut state.q);
        let old = self.q_old.iter().zip(&self.v_old).zip(&self.a_old);
        let new = state.v.iter_mut().zip(state.a.iter_mut());
        // Whether q and v are finite, in the same pass (a non-short-circuit
        // `&` keeps it vectorised).
        let mut finite = true;
        for ((&q, ((&q0, &v0), &a0)), (v1, a1)) in state.q.iter().zip(old).zip(new) {
            let dq = q - q0;
            *a1 = c0 * dq - c2 * v0 - c3 * a0;
            *v1 = c1 * dq - c4 * v0 - c5 * a0;
            finite &= q.is_finite() & v1.is_finite();
        }
        finite
    }

    #[inline(always)]
    fn finish<F: Forcing>(
        &mut self,
        state: &mut State,
        forcing: &mut F,
        t1: f64,
        finite: bool,
    ) -> Result<(), IntegrateError> {
        state.t = t1;
        if !finite {
            return Err(IntegrateError::Diverged {
                t: t1,
                cause: "the state became non-finite".into(),
            });
        }
        if self.params.alpha != 0.0 {
            self.internal.internal_force(
                &state.q,
                &state.v,
                &mut self.scratch,
                &mut self.internal_old,
            );
            let implicit = matches!(self.load, LoadCoupling::Implicit { .. });
            if forcing.depends_on_state() && implicit {
                forcing.force(t1, &state.q, &state.v, &mut self.force_old);
            } else {
                self.force_old.copy_from_slice(&self.force);
            }
        }
        Ok(())
    }
}

/// (max |new − old|, max |new|), in four lanes so that the pass
/// vectorises (a single running maximum waits on every comparison).
fn increment_and_scale(new: &[f64], old: &[f64]) -> (f64, f64) {
    let (mut increment, mut scale) = ([0.0f64; 4], [0.0f64; 4]);
    let (new4, old4) = (new.chunks_exact(4), old.chunks_exact(4));
    let tail = new4.remainder().iter().zip(old4.remainder());
    for (n, o) in new4.zip(old4) {
        for lane in 0..4 {
            increment[lane] = increment[lane].max((n[lane] - o[lane]).abs());
            scale[lane] = scale[lane].max(n[lane].abs());
        }
    }
    for (n, o) in tail {
        increment[0] = increment[0].max((n - o).abs());
        scale[0] = scale[0].max(n.abs());
    }
    let max = |lanes: [f64; 4]| lanes.into_iter().fold(0.0f64, f64::max);
    (max(increment), max(scale))
}
