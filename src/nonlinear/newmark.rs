//! Time steps on a [`Chain`] with Newmark's kinematics and a Newton loop per
//! step on the new displacement u₁, under one of three [`Rule`]s:
//!
//! - [`Rule::Trapezoidal`], Newmark proper: the balance at the step's end,
//!   r(u₁) = f_ext − M a₁ − C v₁ − f_int(u₁), a₁ = 4/dt² (u₁ − u₀ − dt v₀) − a₀,
//!   v₁ = 2/dt (u₁ − u₀) − v₀, J = 4/dt² M + 2/dt C + K_t(u₁);
//! - [`Rule::EnergyMomentum`], the discrete-gradient midpoint rule (Gonzalez
//!   1996; Simo & Tarnow 1992): the balance over the step,
//!   r(u₁) = f_ext − M (v₁ − v₀)/dt − C (v₀ + v₁)/2 − f_alg(u₀, u₁), with
//!   f_alg the discrete gradient of the strain energy
//!   ([`Chain::discrete_gradient`]), J = 2/dt² M + 1/dt C + ∂f_alg/∂u₁
//!   (made symmetric). Undamped, it keeps kinetic + strain energy − the
//!   load's work exactly (to Newton's tolerance and round-off), slack
//!   included; its `a` is the step's mean acceleration (v₁ − v₀)/dt;
//! - [`Rule::Hht`], HHT-α (Hilber, Hughes & Taylor 1977) with the linear
//!   path's convention (`crate::integrate::newmark`): α ∈ [0, ⅓],
//!   γ = ½ + α, β = (1 + α)²/4, the balance
//!   M a₁ + (1 − α)(C v₁ + f_int(u₁) − f_ext(u₁, v₁)) +
//!   α (C v₀ + f_int(u₀) − f_ext(u₀, v₀)) = 0, a₁ = (u₁ − u₀ − dt v₀)/(β dt²) − (1/(2β) − 1) a₀,
//!   v₁ = v₀ + dt ((1 − γ) a₀ + γ a₁),
//!   J = M/(β dt²) + (1 − α)(γ/(β dt) C + K_t(u₁)). It damps the chain's
//!   highest (axial) modes and keeps second order.
//!
//! The first two use the average-acceleration kinematics (γ = ½, β = ¼:
//! u₁ − u₀ = dt (v₀ + v₁)/2).
//!
//! f_ext is the chain's external load ([`Chain::external`]): the dead load,
//! and with [`Chain::aero`] the bars' aerodynamic force at u₁, v₁ (at the
//! step's midpoint under the energy-momentum rule, which then keeps no
//! energy: the wind works). The aerodynamic terms stay out of J (module
//! docs of [`super::aero`]).
//!
//! Newton is modified: the factorised iteration matrix is kept from
//! iteration to iteration and from step to step while it still contracts
//! the increments by [`CONTRACTION`] an iteration, and refactorised (in
//! place: the block-tridiagonal LDLᵀ of
//! `crate::linalg::block_tridiagonal`) at the present iterate when it
//! does not. An increment of a kept matrix larger than the one before it
//! is dropped, and the rest of that step is Newton proper (a fresh matrix
//! every iteration): through slack the tangent changes too much for a kept
//! one. At dt 0.01 s the inertia 4/dt² M and the bars' axial stiffness
//! dominate J, and both change little over a step, so most steps converge
//! on the kept matrix; the converged u₁ solves the same r(u₁) = 0 to the
//! same increment tolerance (with a contraction ρ ≤ [`CONTRACTION`], the
//! error left after the last increment δ is at most ρ/(1 − ρ) δ < δ/9).
//! Damping is Rayleigh, C = α M + β K_t(u_s), with the tangent at the
//! static state u_s.

use super::{Chain, MAX_ITERATIONS};
use crate::error::IntegrateError;
use crate::linalg::block_tridiagonal::BlockTridiagonalLdl;
use crate::model::solver::Scheme;

/// Relative size of the last Newton increment (to the largest displacement,
/// at least 1 mm) below which a step has converged.
pub const TOLERANCE: f64 = 1e-10;

/// The largest ratio of an increment to the one before it under a kept
/// iteration matrix: a slower contraction refactorises it at the present
/// iterate (module docs).
pub const CONTRACTION: f64 = 0.1;

/// How far `solver.gamma` and `solver.beta` may be from ½ and ¼ for the
/// average-acceleration rule: a case's decimal 0.5 and 0.25 are exact, but
/// a value computed elsewhere (1/2 printed to 16 digits) is not.
const AVERAGE_ACCELERATION_TOLERANCE: f64 = 1e-12;

/// Where a step takes the internal force (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// Newmark average acceleration: the balance at the step's end.
    Trapezoidal,
    /// The energy-momentum midpoint rule with the discrete gradient.
    EnergyMomentum,
    /// HHT-α, α ∈ [0, ⅓] (validated with `solver.alpha`).
    Hht { alpha: f64 },
}

impl Rule {
    /// The implicit rule of a case's `solver.scheme` in the nonlinear
    /// geometry: `"newmark"` with γ = ½, β = ¼ (within
    /// [`AVERAGE_ACCELERATION_TOLERANCE`]), `"hht"`, or `"energy"`; `None`
    /// for other γ, β and for RK4 (stepped by [`super::rk4::Rk4`]).
    pub fn of(scheme: Scheme) -> Option<Self> {
        let near = |x: f64, target: f64| (x - target).abs() <= AVERAGE_ACCELERATION_TOLERANCE;
        match scheme {
            Scheme::Newmark { gamma, beta } if near(gamma, 0.5) && near(beta, 0.25) => {
                Some(Self::Trapezoidal)
            }
            Scheme::Hht { alpha } => Some(Self::Hht { alpha }),
            Scheme::Energy => Some(Self::EnergyMomentum),
            Scheme::Newmark { .. } | Scheme::Rk4 => None,
        }
    }

    /// What the rule is, for the run's header.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Trapezoidal => "Newmark average acceleration",
            Self::EnergyMomentum => "energy-momentum (discrete gradient)",
            Self::Hht { .. } => "HHT-alpha",
        }
    }
}

/// Which velocity C multiplies ([`Newmark::damp`]).
#[derive(Debug, Clone, Copy)]
enum Velocity {
    End,
    Mid,
}

/// HHT's second-order γ and β for `alpha` (the linear path's
/// [`crate::integrate::newmark::NewmarkParams::hht`]).
fn hht_gamma_beta(alpha: f64) -> (f64, f64) {
    let p = crate::integrate::newmark::NewmarkParams::hht(alpha);
    (p.gamma, p.beta)
}

/// One chain stepped in time.
#[derive(Debug, Clone)]
pub struct Newmark {
    pub chain: Chain,
    pub rule: Rule,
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
    /// C = 0: C v is skipped.
    undamped: bool,
    /// Work vectors: last step's state, the internal force, C v, residual;
    /// HHT's f_int(u₀) + C v₀ (empty for the other rules).
    u0: Vec<f64>,
    v0: Vec<f64>,
    a0: Vec<f64>,
    force: Vec<f64>,
    external: Vec<f64>,
    damped: Vec<f64>,
    residual: Vec<f64>,
    start_force: Vec<f64>,
    tangent: Vec<f64>,
    /// The factorised iteration matrix, kept over iterations and steps
    /// (module docs); `stale` asks for a new one at the next iteration.
    factor: Option<BlockTridiagonalLdl>,
    stale: bool,
    /// Factorisations of the iteration matrix so far.
    pub factorisations: usize,
}

impl Newmark {
    /// Starts at displacement `u` and velocity `v` (free DOFs), stepped by
    /// [`Rule::Trapezoidal`] (see [`Newmark::with_rule`]); `static_u` is the
    /// equilibrium whose tangent the stiffness-proportional damping `beta`
    /// uses, `alpha` the mass-proportional one (1/s and s).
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
        chain.add_mass(&mut damping, |m| alpha * m);
        let undamped = damping.iter().all(|c| *c == 0.0);
        let mut s = Self {
            rule: Rule::Trapezoidal,
            dt,
            time: 0.0,
            a: vec![0.0; n],
            u0: vec![0.0; n],
            v0: vec![0.0; n],
            a0: vec![0.0; n],
            damped: vec![0.0; n],
            external: vec![0.0; n],
            residual: vec![0.0; n],
            start_force: Vec::new(),
            tangent: vec![0.0; chain.stored()],
            factor: None,
            stale: true,
            factorisations: 0,
            u,
            v,
            damping,
            undamped,
            force,
            chain,
        };
        // M a = f_ext − C v − f_int(u): M is diagonal.
        s.chain.internal(&s.u, &mut s.force, None);
        s.chain.multiply(&s.damping, &s.v, &mut s.damped);
        s.chain.external(&s.u, &s.v, &mut s.external);
        for i in 0..n {
            s.a[i] = (s.external[i] - s.force[i] - s.damped[i]) / s.chain.mass[i];
        }
        s
    }

    /// The same start stepped by `rule`.
    pub fn with_rule(self, rule: Rule) -> Self {
        let start_force = match rule {
            Rule::Hht { .. } => vec![0.0; self.chain.dofs()],
            Rule::Trapezoidal | Rule::EnergyMomentum => Vec::new(),
        };
        Self {
            rule,
            start_force,
            stale: true,
            ..self
        }
    }

    /// Advances one step; returns the Newton iterations it took.
    ///
    /// # Errors
    /// [`IntegrateError::NoConvergence`] if Newton does not converge within
    /// [`MAX_ITERATIONS`] or the iteration matrix stops being positive
    /// definite; [`IntegrateError::Diverged`] on a non-finite state.
    pub fn step(&mut self) -> Result<usize, IntegrateError> {
        let (dt, n) = (self.dt, self.chain.dofs());
        self.u0.copy_from_slice(&self.u);
        self.v0.copy_from_slice(&self.v);
        self.a0.copy_from_slice(&self.a);
        if let Rule::Hht { .. } = self.rule {
            // f_int(u₀) + C v₀ − f_ext(u₀, v₀), the old end of HHT's balance.
            self.chain.internal(&self.u0, &mut self.start_force, None);
            self.chain
                .multiply(&self.damping, &self.v0, &mut self.damped);
            self.chain.external(&self.u0, &self.v0, &mut self.external);
            for ((f, c), e) in (self.start_force.iter_mut().zip(&self.damped)).zip(&self.external) {
                *f += c - e;
            }
        }
        // Predictor: constant acceleration.
        for i in 0..n {
            self.u[i] += dt * self.v0[i] + 0.5 * dt * dt * self.a0[i];
        }
        let (mut increment, mut previous) = (f64::INFINITY, f64::INFINITY);
        // Cleared for the rest of the step once the kept matrix has sent an
        // iterate away: Newton proper from there.
        let mut keep = true;
        for iteration in 1..=MAX_ITERATIONS {
            self.kinematics();
            let refactorise = self.stale;
            self.assemble(refactorise);
            if refactorise {
                if !self.chain.factorise(&self.tangent, &mut self.factor) {
                    break;
                }
                self.stale = false;
                self.factorisations += 1;
            }
            let factor = self.factor.as_ref().expect("factorised");
            factor.solve_in_place(&mut self.residual);
            increment = self.residual.iter().fold(0.0, |m: f64, d| m.max(d.abs()));
            if !increment.is_finite() {
                return Err(IntegrateError::Diverged {
                    t: self.time + dt,
                    cause: "the nonlinear Newton step gave a non-finite displacement".into(),
                });
            }
            if !refactorise && increment > previous {
                // The kept matrix would send the iterate away (through
                // slack, say): the increment is dropped, and the matrix
                // refactorised at this iterate.
                (self.stale, keep) = (true, false);
                continue;
            }
            let mut largest = 1e-3_f64;
            for i in 0..n {
                self.u[i] += self.residual[i];
                largest = largest.max(self.u[i].abs());
            }
            if increment <= TOLERANCE * largest {
                self.kinematics();
                self.time += dt;
                return Ok(iteration);
            }
            // A matrix that does not contract the increments fast enough
            // is replaced at this iterate.
            self.stale = !keep || increment > CONTRACTION * previous;
            previous = increment;
        }
        Err(IntegrateError::NoConvergence {
            scheme: match self.rule {
                Rule::Trapezoidal => "nonlinear newmark",
                Rule::EnergyMomentum => "nonlinear energy-momentum",
                Rule::Hht { .. } => "nonlinear hht",
            },
            t: self.time + dt,
            iterations: MAX_ITERATIONS,
            increment,
        })
    }

    /// The velocity and acceleration of the present u₁ under the rule.
    fn kinematics(&mut self) {
        let dt = self.dt;
        if let Rule::Hht { alpha } = self.rule {
            let (gamma, beta) = hht_gamma_beta(alpha);
            // Newmark's relations for γ, β.
            let (ka, kr) = (1.0 / (beta * dt * dt), 1.0 / (2.0 * beta) - 1.0);
            for i in 0..self.chain.dofs() {
                let du = self.u[i] - self.u0[i];
                self.a[i] = ka * (du - dt * self.v0[i]) - kr * self.a0[i];
                self.v[i] = self.v0[i] + dt * ((1.0 - gamma) * self.a0[i] + gamma * self.a[i]);
            }
            return;
        }
        let (ka, kv) = (4.0 / (dt * dt), 2.0 / dt);
        for i in 0..self.chain.dofs() {
            let du = self.u[i] - self.u0[i];
            self.v[i] = kv * du - self.v0[i];
            self.a[i] = if self.rule == Rule::Trapezoidal {
                ka * (du - dt * self.v0[i]) - self.a0[i]
            } else {
                // The energy-momentum rule's mean acceleration.
                (self.v[i] - self.v0[i]) / dt
            };
        }
    }

    /// The residual r(u₁) and, if `with_matrix`, the iteration matrix of
    /// the rule at u₁.
    fn assemble(&mut self, with_matrix: bool) {
        if let Rule::Hht { alpha } = self.rule {
            return self.assemble_hht(alpha, with_matrix);
        }
        let dt = self.dt;
        let trapezoidal = self.rule == Rule::Trapezoidal;
        // The rule's factors of M and C in the iteration matrix (else the
        // energy-momentum rule's).
        let (ka, kv) = if trapezoidal {
            (4.0 / (dt * dt), 2.0 / dt)
        } else {
            (2.0 / (dt * dt), 1.0 / dt)
        };
        if with_matrix {
            self.tangent.copy_from_slice(&self.damping);
            self.tangent.iter_mut().for_each(|c| *c *= kv);
            self.chain.add_mass(&mut self.tangent, |m| ka * m);
        }
        let tangent = with_matrix.then_some(&mut self.tangent[..]);
        if trapezoidal {
            self.chain.internal(&self.u, &mut self.force, tangent);
            self.damp(Velocity::End);
            self.chain.external(&self.u, &self.v, &mut self.external);
        } else {
            let ends = (&self.u0[..], &self.u[..]);
            self.chain.discrete_gradient(ends, &mut self.force, tangent);
            self.damp(Velocity::Mid);
            let ends = (&self.u0[..], &self.u[..]);
            let states = (&self.v0[..], &self.v[..]);
            (self.chain).external_between(ends, states, &mut self.external);
        }
        for i in 0..self.chain.dofs() {
            let inertia = self.chain.mass[i] * self.a[i];
            self.residual[i] = self.external[i] - inertia - self.damped[i] - self.force[i];
        }
    }

    /// HHT's residual and, if `with_matrix`, its iteration matrix at u₁
    /// (module docs).
    fn assemble_hht(&mut self, alpha: f64, with_matrix: bool) {
        let dt = self.dt;
        let (gamma, beta) = hht_gamma_beta(alpha);
        let w = 1.0 - alpha;
        // (1 − α)(γ/(β dt) C + K_t) + M/(β dt²).
        if with_matrix {
            self.tangent.copy_from_slice(&self.damping);
            let kv = gamma / (beta * dt);
            self.tangent.iter_mut().for_each(|c| *c *= kv);
        }
        let tangent = with_matrix.then_some(&mut self.tangent[..]);
        self.chain.internal(&self.u, &mut self.force, tangent);
        if with_matrix {
            self.tangent.iter_mut().for_each(|c| *c *= w);
            self.chain
                .add_mass(&mut self.tangent, |m| m / (beta * dt * dt));
        }
        self.damp(Velocity::End);
        self.chain.external(&self.u, &self.v, &mut self.external);
        for i in 0..self.chain.dofs() {
            let new_end = self.damped[i] + self.force[i] - self.external[i];
            self.residual[i] =
                -self.chain.mass[i] * self.a[i] - w * new_end - alpha * self.start_force[i];
        }
    }

    /// C v into `damped` for the step's end velocity v₁ or the midpoint
    /// (v₀ + v₁)/2 (held in `residual` meanwhile); nothing to do undamped.
    fn damp(&mut self, velocity: Velocity) {
        if self.undamped {
            return;
        }
        let v = match velocity {
            Velocity::End => &self.v,
            Velocity::Mid => {
                for i in 0..self.chain.dofs() {
                    self.residual[i] = 0.5 * (self.v0[i] + self.v[i]);
                }
                &self.residual
            }
        };
        self.chain.multiply(&self.damping, v, &mut self.damped);
    }

    /// J, kinetic + strain energy − the work of the (constant) dead load
    /// from the reference: conserved without damping and wind.
    pub fn energy(&self) -> f64 {
        let chain = &self.chain;
        chain.kinetic_energy(&self.v) + chain.strain_energy(&self.u) - chain.load_work(&self.u)
    }
}
