//! Classical fourth-order Runge–Kutta with a fixed step on the first-order
//! form q̇ = v, v̇ = M⁻¹ (F(t, q, v) − C v − K q), as in the seed thesis.
//! Every stage solves with the factorised mass matrix
//! ([`Structure::mass_solver`], O(n) per solve; block by block for the
//! lumped mass).

use super::{stability, Forcing, InternalForce, State, Structure};
use crate::error::IntegrateError;
use crate::linalg::{wide, SpdSolver};
use std::sync::Arc;

/// RK4 with its workspace, sized once, on the internal force `R`.
#[derive(Debug)]
pub struct Rk4<R = Structure> {
    /// Shared (`Arc`): one copy of the matrices however many hold it.
    structure: Arc<Structure>,
    internal: Arc<R>,
    mass: SpdSolver,
    dt: f64,
    /// Stage slopes of q and v; the slope of q is the stage velocity, so
    /// each stage's v is written there directly.
    kq: [Vec<f64>; 4],
    kv: [Vec<f64>; 4],
    /// Stage displacement.
    q: Vec<f64>,
    scratch: Vec<f64>,
}

impl Rk4 {
    /// Prepares RK4 with step `dt` (s) after checking it against the
    /// stability limit of the model.
    ///
    /// # Errors
    /// [`IntegrateError::TimeStepTooLarge`] above the limit; a
    /// [`crate::error::SolveError`] if M is not positive definite.
    pub fn new(structure: impl Into<Arc<Structure>>, dt: f64) -> Result<Self, IntegrateError> {
        let structure: Arc<Structure> = structure.into();
        Self::with_internal_force(structure.clone(), structure, dt)
    }
}

impl<R: InternalForce> Rk4<R> {
    /// The same with the internal force `internal` instead of the linear
    /// structure's own (M, and the stability limit, stay `structure`'s).
    ///
    /// # Errors
    /// As [`Rk4::new`].
    pub fn with_internal_force(
        structure: Arc<Structure>,
        internal: Arc<R>,
        dt: f64,
    ) -> Result<Self, IntegrateError> {
        let n = structure.len();
        let mut mass = structure.mass_solver()?;
        let limit = stability::rk4_limit(&structure, &mut mass)?;
        if !(dt > 0.0 && dt <= limit.dt) {
            return Err(IntegrateError::TimeStepTooLarge {
                scheme: "RK4",
                dt,
                limit: limit.dt,
                omega_max: limit.omega_max,
                damping: limit.limiting_damping(),
            });
        }
        let zeros = || vec![0.0; n];
        Ok(Self {
            mass,
            dt,
            kq: [zeros(), zeros(), zeros(), zeros()],
            kv: [zeros(), zeros(), zeros(), zeros()],
            q: zeros(),
            scratch: vec![0.0; internal.scratch_len()],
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

    /// Slopes at (t, q, kq[stage]) into kv[stage] (kq[stage] is the stage v).
    #[inline(always)]
    fn slope<F: Forcing>(&mut self, stage: usize, t: f64, forcing: &mut F) {
        let (v, kv) = (&self.kq[stage], &mut self.kv[stage]);
        forcing.force(t, &self.q, v, kv);
        self.internal
            .sub_internal_force(&self.q, v, &mut self.scratch, kv);
        self.mass.solve_vec(kv);
    }

    /// Advances `state` by one step. Allocates nothing.
    ///
    /// # Errors
    /// [`IntegrateError::Diverged`] if the new state is not finite.
    pub fn step<F: Forcing>(
        &mut self,
        state: &mut State,
        forcing: &mut F,
    ) -> Result<(), IntegrateError> {
        wide(
            #[inline(always)]
            || {
                let (t, h) = (state.t, self.dt);
                let weights = [0.0, 0.5, 0.5, 1.0];
                for (stage, weight) in weights.into_iter().enumerate() {
                    if stage == 0 {
                        self.q.copy_from_slice(&state.q);
                        self.kq[0].copy_from_slice(&state.v);
                    } else {
                        let c = weight * h;
                        let ([.., previous_v], [v, ..]) = self.kq.split_at_mut(stage) else {
                            unreachable!("stage ≥ 1")
                        };
                        // Slices zipped, not indexed through `self`, so that the
                        // loops vectorise (`benches/README.md`).
                        let q = self.q.iter_mut().zip(&state.q).zip(previous_v.iter());
                        for ((q, q0), dv) in q {
                            *q = q0 + c * dv;
                        }
                        for ((v, v0), a) in v.iter_mut().zip(&state.v).zip(&self.kv[stage - 1]) {
                            *v = v0 + c * a;
                        }
                    }
                    self.slope(stage, t + weight * h, forcing);
                }
                let sixth = h / 6.0;
                let [q1, q2, q3, q4] = &self.kq;
                let [v1, v2, v3, v4] = &self.kv;
                // Whether the new state is finite, in the same passes (a
                // non-short-circuit `&` keeps them vectorised).
                let mut finite = true;
                for (x, [k1, k2, k3, k4]) in [
                    (&mut state.q, [q1, q2, q3, q4]),
                    (&mut state.v, [v1, v2, v3, v4]),
                ] {
                    let slopes = k1.iter().zip(k2.iter()).zip(k3.iter()).zip(k4.iter());
                    for (x, (((k1, k2), k3), k4)) in x.iter_mut().zip(slopes) {
                        *x += sixth * (k1 + 2.0 * (k2 + k3) + k4);
                        finite &= x.is_finite();
                    }
                }
                state.t = t + h;
                if finite {
                    Ok(())
                } else {
                    Err(IntegrateError::Diverged {
                        t: state.t,
                        cause: "the state became non-finite".into(),
                    })
                }
            },
        )
    }
}
