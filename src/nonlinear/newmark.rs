//! Newmark's average-acceleration rule (γ = ½, β = ¼) on a [`Chain`], with a
//! Newton loop per step on the new displacement:
//!
//! r(u₁) = f_ext − M a₁ − C v₁ − f_int(u₁), a₁ = 4/dt² (u₁ − u₀ − dt v₀) − a₀,
//! v₁ = 2/dt (u₁ − u₀) − v₀, J = 4/dt² M + 2/dt C + K_t(u₁),
//!
//! refactorised per iteration in place (band Cholesky, the pattern fixed).
//! Damping is Rayleigh, C = α M + β K_t(u_s), with the tangent at the static
//! state u_s.

use super::{Chain, MAX_ITERATIONS};
use crate::error::IntegrateError;
use crate::linalg::banded::BandCholesky;

/// Relative size of the last Newton increment (to the largest displacement,
/// at least 1 mm) below which a step has converged.
pub const TOLERANCE: f64 = 1e-10;

/// One chain stepped in time.
#[derive(Debug, Clone)]
pub struct Newmark {
    pub chain: Chain,
    /// s.
    pub dt: f64,
    /// s.
    pub time: f64,
    /// m, free-DOF displacement from the chain's reference.
    pub u: Vec<f64>,
    /// m/s.
    pub v: Vec<f64>,
    /// m/s².
    pub a: Vec<f64>,
    /// N·s/m, C's pattern values.
    damping: Vec<f64>,
    /// Work vectors: last step's state, the internal force, C v, residual.
    u0: Vec<f64>,
    v0: Vec<f64>,
    a0: Vec<f64>,
    force: Vec<f64>,
    damped: Vec<f64>,
    residual: Vec<f64>,
    tangent: Vec<f64>,
    factor: Option<BandCholesky>,
}

impl Newmark {
    /// Starts at displacement `u` and velocity `v` (free DOFs); `static_u`
    /// is the equilibrium whose tangent the stiffness-proportional damping
    /// `beta` uses, `alpha` the mass-proportional one (1/s and s).
    pub fn new(
        chain: Chain,
        dt: f64,
        (u, v): (Vec<f64>, Vec<f64>),
        static_u: &[f64],
        (alpha, beta): (f64, f64),
    ) -> Self {
        let n = chain.dofs();
        let mut damping = vec![0.0; chain.stored()];
        let mut force = vec![0.0; n];
        chain.internal(static_u, &mut force, Some(&mut damping));
        damping.iter_mut().for_each(|c| *c *= beta);
        chain.add_diagonal(&mut damping, alpha * chain.node_mass);
        let mut s = Self {
            dt,
            time: 0.0,
            a: vec![0.0; n],
            u0: vec![0.0; n],
            v0: vec![0.0; n],
            a0: vec![0.0; n],
            damped: vec![0.0; n],
            residual: vec![0.0; n],
            tangent: vec![0.0; chain.stored()],
            factor: None,
            u,
            v,
            damping,
            force,
            chain,
        };
        // M a = f_ext − C v − f_int(u): M is diagonal.
        s.chain.internal(&s.u, &mut s.force, None);
        s.chain.multiply(&s.damping, &s.v, &mut s.damped);
        let (load, m) = (s.chain.node_load, s.chain.node_mass);
        for i in 0..n {
            s.a[i] = (load[i % 3] - s.force[i] - s.damped[i]) / m;
        }
        s
    }

    /// Advances one step; returns the Newton iterations it took.
    ///
    /// # Errors
    /// [`IntegrateError::NoConvergence`] if Newton does not converge within
    /// [`MAX_ITERATIONS`] or the iteration matrix stops being positive
    /// definite; [`IntegrateError::Diverged`] on a non-finite state.
    pub fn step(&mut self) -> Result<usize, IntegrateError> {
        let (dt, n) = (self.dt, self.chain.dofs());
        let (load, m) = (self.chain.node_load, self.chain.node_mass);
        self.u0.copy_from_slice(&self.u);
        self.v0.copy_from_slice(&self.v);
        self.a0.copy_from_slice(&self.a);
        // Predictor: constant acceleration.
        for i in 0..n {
            self.u[i] += dt * self.v0[i] + 0.5 * dt * dt * self.a0[i];
        }
        let (ka, kv) = (4.0 / (dt * dt), 2.0 / dt);
        let mut increment = f64::INFINITY;
        for iteration in 1..=MAX_ITERATIONS {
            for i in 0..n {
                let du = self.u[i] - self.u0[i];
                self.a[i] = ka * (du - dt * self.v0[i]) - self.a0[i];
                self.v[i] = kv * du - self.v0[i];
            }
            self.tangent.copy_from_slice(&self.damping);
            self.tangent.iter_mut().for_each(|c| *c *= kv);
            self.chain.add_diagonal(&mut self.tangent, ka * m);
            self.chain
                .internal(&self.u, &mut self.force, Some(&mut self.tangent));
            self.chain
                .multiply(&self.damping, &self.v, &mut self.damped);
            for i in 0..n {
                self.residual[i] = load[i % 3] - m * self.a[i] - self.damped[i] - self.force[i];
            }
            if !self.chain.factorise(&self.tangent, &mut self.factor) {
                break;
            }
            let factor = self.factor.as_ref().expect("factorised");
            factor.solve_in_place(&mut self.residual);
            let mut largest = 1e-3_f64;
            increment = 0.0;
            for i in 0..n {
                self.u[i] += self.residual[i];
                increment = increment.max(self.residual[i].abs());
                largest = largest.max(self.u[i].abs());
            }
            if !increment.is_finite() {
                return Err(IntegrateError::Diverged {
                    t: self.time + dt,
                    cause: "the nonlinear Newton step gave a non-finite displacement".into(),
                });
            }
            if increment <= TOLERANCE * largest {
                for i in 0..n {
                    let du = self.u[i] - self.u0[i];
                    self.a[i] = ka * (du - dt * self.v0[i]) - self.a0[i];
                    self.v[i] = kv * du - self.v0[i];
                }
                self.time += dt;
                return Ok(iteration);
            }
        }
        Err(IntegrateError::NoConvergence {
            scheme: "nonlinear newmark",
            t: self.time + dt,
            iterations: MAX_ITERATIONS,
            increment,
        })
    }

    /// J, kinetic + strain energy − the work of the (constant) load from the
    /// reference: conserved without damping.
    pub fn energy(&self) -> f64 {
        let load = self.chain.node_load;
        let kinetic: f64 = 0.5 * self.chain.node_mass * self.v.iter().map(|v| v * v).sum::<f64>();
        let work: f64 = (self.u.iter().enumerate())
            .map(|(i, u)| load[i % 3] * u)
            .sum();
        kinetic + self.chain.strain_energy(&self.u) - work
    }
}
