//! The explicit step of a [`Chain`] (`[solver] scheme = "rk4"` with
//! `geometry = "nonlinear"`): the classical fourth-order Runge–Kutta rule on
//! u̇ = v, M v̇ = f_ext(u, v) − C v − f_int(u) (f_ext: [`Chain::external`]), M the lumped (diagonal) mass, C the
//! Rayleigh damping of [`super::newmark::Newmark`] (the tangent at the
//! static state).
//!
//! Its step is bounded by the chain's highest frequency, that of the
//! axial waves (c = √(EA/m), ω_max → 2c/L₀ for bars of length L₀): the
//! eigenvalues −ζω ± iω√(1 − ζ²) of every mode must stay inside RK4's
//! stability region, which holds the left half-disk of radius
//! [`STABILITY_RADIUS`] (the region reaches 2√2 on the imaginary axis and
//! 2.785 on the real one). [`Rk4::new`] bounds ω_max by Gershgorin's
//! theorem on M⁻¹ K_t at the static state and refuses a larger step.

use super::Chain;
use crate::error::CaseError;

/// The radius of the left half-disk |z| ≤ R, Re z ≤ 0, inside RK4's region of
/// absolute stability |1 + z + z²/2 + z³/6 + z⁴/24| ≤ 1 (checked in this
/// module's test).
pub const STABILITY_RADIUS: f64 = 2.6;

/// A chain stepped by RK4.
#[derive(Debug, Clone)]
pub struct Rk4 {
    pub chain: Chain,
    /// s.
    pub dt: f64,
    /// s.
    pub time: f64,
    /// m, free-DOF displacement from the chain's reference.
    pub u: Vec<f64>,
    /// m/s.
    pub v: Vec<f64>,
    /// N·s/m, C's pattern values.
    damping: Vec<f64>,
    /// Work vectors: the step's start, a stage's state, the weighted sums of
    /// the stages' slopes, the internal force and C v of a stage.
    u0: Vec<f64>,
    v0: Vec<f64>,
    stage_u: Vec<f64>,
    stage_v: Vec<f64>,
    sum_u: Vec<f64>,
    sum_v: Vec<f64>,
    force: Vec<f64>,
    damped: Vec<f64>,
    /// N, the external load (dead and aerodynamic) of a stage.
    external: Vec<f64>,
}

/// s, the largest step RK4 takes on `chain` with the damping `damping`
/// (pattern values of C) and the tangent `tangent` at the static state:
/// [`STABILITY_RADIUS`] over the largest eigenvalue modulus, bounded by
/// ω_max² ≤ max_i Σ_j |K_ij| / m and, for the damping, c_max ≤
/// max_i Σ_j |C_ij| / m (an eigenvalue's modulus is at most max(ω, c)).
fn stable_step(chain: &Chain, tangent: &[f64], damping: &[f64]) -> (f64, f64) {
    let n = chain.dofs();
    let (mut stiffness, mut viscous) = (vec![0.0; n], vec![0.0; n]);
    let (col_ptr, rows) = (chain.pattern().col_ptr(), chain.pattern().row_idx());
    for j in 0..n {
        for p in col_ptr[j]..col_ptr[j + 1] {
            stiffness[rows[p]] += tangent[p].abs();
            viscous[rows[p]] += damping[p].abs();
        }
    }
    // Row sums over the row's mass (M diagonal): Gershgorin on M⁻¹K, M⁻¹C.
    let largest = |x: &[f64]| (x.iter().zip(&chain.mass)).fold(0.0, |a, (x, m)| f64::max(a, x / m));
    let omega = largest(&stiffness).sqrt();
    (STABILITY_RADIUS / omega.max(largest(&viscous)), omega)
}

impl Rk4 {
    /// Starts at displacement `u` and velocity `v` (free DOFs); `static_u`
    /// is the equilibrium whose tangent bounds the step and gives the
    /// stiffness-proportional damping `beta` (s), `alpha` (1/s) the
    /// mass-proportional one, as [`super::newmark::Newmark::new`].
    ///
    /// # Errors
    /// [`CaseError::Invalid`] naming `solver.dt` when `dt` is above the
    /// stable step (the message gives the limit and the axial wave speed).
    pub fn new(
        chain: Chain,
        dt: f64,
        (u, v): (Vec<f64>, Vec<f64>),
        static_u: &[f64],
        (alpha, beta): (f64, f64),
        path: &str,
    ) -> Result<Self, CaseError> {
        let n = chain.dofs();
        let mut tangent = vec![0.0; chain.stored()];
        let mut force = vec![0.0; n];
        chain.internal(static_u, &mut force, Some(&mut tangent));
        let mut damping: Vec<f64> = tangent.iter().map(|k| beta * k).collect();
        chain.add_mass(&mut damping, |m| alpha * m);
        let (limit, omega) = stable_step(&chain, &tangent, &damping);
        if dt > limit {
            // The first span's: a chain's spans differ only by their ice.
            let element = chain.lengths[0];
            let wave = (chain.ea * element / chain.mass[0]).sqrt();
            return Err(CaseError::Invalid {
                path: path.into(),
                key: "solver.dt".into(),
                reason: format!(
                    "{dt} s is above RK4's stable step {limit:.4e} s for the nonlinear chain \
                     (its axial waves, √(EA/m) = {wave:.0} m/s over elements of {:.3} m: \
                     highest frequency at most {omega:.4e} rad/s); use dt <= {limit:.4e} s or \
                     an implicit scheme",
                    element
                ),
            });
        }
        Ok(Self {
            dt,
            time: 0.0,
            u0: vec![0.0; n],
            v0: vec![0.0; n],
            stage_u: vec![0.0; n],
            stage_v: vec![0.0; n],
            sum_u: vec![0.0; n],
            sum_v: vec![0.0; n],
            damped: vec![0.0; n],
            external: vec![0.0; n],
            u,
            v,
            damping,
            force,
            chain,
        })
    }

    /// Writes into `force` the acceleration (m/s²) at (`stage_u`, `stage_v`).
    fn acceleration(&mut self) {
        self.chain.internal(&self.stage_u, &mut self.force, None);
        (self.chain).multiply(&self.damping, &self.stage_v, &mut self.damped);
        (self.chain).external(&self.stage_u, &self.stage_v, &mut self.external);
        for (i, f) in self.force.iter_mut().enumerate() {
            *f = (self.external[i] - *f - self.damped[i]) / self.chain.mass[i];
        }
    }

    /// Advances one step.
    pub fn step(&mut self) {
        let dt = self.dt;
        self.u0.copy_from_slice(&self.u);
        self.v0.copy_from_slice(&self.v);
        self.stage_u.copy_from_slice(&self.u);
        self.stage_v.copy_from_slice(&self.v);
        self.sum_u.fill(0.0);
        self.sum_v.fill(0.0);
        // Stage k's slope (stage_v, force) enters with weight w; the next
        // stage's state is the start plus h times it.
        for (weight, h) in [(1.0, 0.5), (2.0, 0.5), (2.0, 1.0), (1.0, 0.0)] {
            self.acceleration();
            for i in 0..self.u.len() {
                let (du, dv) = (self.stage_v[i], self.force[i]);
                self.sum_u[i] += weight * du;
                self.sum_v[i] += weight * dv;
                self.stage_u[i] = self.u0[i] + h * dt * du;
                self.stage_v[i] = self.v0[i] + h * dt * dv;
            }
        }
        for i in 0..self.u.len() {
            self.u[i] = self.u0[i] + dt / 6.0 * self.sum_u[i];
            self.v[i] = self.v0[i] + dt / 6.0 * self.sum_v[i];
        }
        self.time += dt;
    }

    /// J, kinetic + strain energy − the work of the (constant) load from the
    /// reference: conserved without damping, up to RK4's small dissipation.
    pub fn energy(&self) -> f64 {
        let chain = &self.chain;
        chain.kinetic_energy(&self.v) + chain.strain_energy(&self.u) - chain.load_work(&self.u)
    }
}

#[cfg(test)]
mod tests {
    use super::STABILITY_RADIUS;

    /// RK4's amplification 1 + z + z²/2 + z³/6 + z⁴/24 has modulus at most 1
    /// on the boundary of the left half-disk of radius [`STABILITY_RADIUS`]
    /// (the arc and the imaginary segment), hence inside it (maximum
    /// modulus principle).
    #[test]
    fn the_left_half_disk_is_inside_the_stability_region() {
        // Horner: 1 + z (1 + z/2 (1 + z/3 (1 + z/4))), z = re + i im.
        let amplification = |re: f64, im: f64| {
            let (mut a, mut b) = (1.0, 0.0);
            for k in [4.0, 3.0, 2.0, 1.0] {
                (a, b) = (1.0 + (re * a - im * b) / k, (re * b + im * a) / k);
            }
            f64::hypot(a, b)
        };
        for k in 0..=2000 {
            let phi = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * k as f64 / 2000.0;
            let (s, c) = phi.sin_cos();
            let g = amplification(STABILITY_RADIUS * c, STABILITY_RADIUS * s);
            assert!(g <= 1.0, "{g} at angle {phi}");
            let y = STABILITY_RADIUS * (2.0 * k as f64 / 2000.0 - 1.0);
            assert!(amplification(0.0, y) <= 1.0 + 1e-15, "on the axis at {y}");
        }
        // Just outside on the imaginary axis (2√2), it grows.
        assert!(amplification(0.0, 2.9) > 1.0);
    }
}
