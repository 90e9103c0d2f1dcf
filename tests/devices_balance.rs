//! Energy and momentum balances with every device on the span (issue 24):
//! a point mass, a dashpot to ground, a detuning pendulum and a torsional
//! damper on the taut span of `tests/devices_support`, twist on, no
//! structural damping, no wind: the balances of the bare conductor
//! (`tests/torsion_energy.rs`, `tests/transient_free_vibration.rs`) with
//! the devices' inertia, stiffness and dissipation in them.

mod modal_support;

mod devices_support;

use devices_support::with_conductor;
use gallop::element::attachment::Attachment;
use gallop::error::Error;
use gallop::integrate::newmark::{Newmark, NewmarkParams};
use gallop::integrate::{FreeVibration, State};
use gallop::mesh::{DofKind, Family, Mesh};
use gallop::model::Section;
use gallop::output::model_data::NodalMap;
use gallop::transient::{Sink, Transient};
use std::f64::consts::{PI, TAU};

type Vec3 = [f64; 3];

/// Point mass (kg) and its position; dashpot (N s/m in plane and out of
/// plane) and position; pendulum (kg, arm m, angle °, position); torsional
/// damper (N m s/rad) and position.
const POINT_MASS: (f64, f64) = (20.0, 0.6);
const DAMPER: (f64, f64, f64) = (40.0, 25.0, 0.1);
const PENDULUM: (f64, f64, f64, f64) = (12.0, 0.4, -60.0, 0.3);
const TWIST_DAMPER: (f64, f64) = (1.5, 0.8);

fn devices_case(extra: &str) -> String {
    let (pm, px) = POINT_MASS;
    let (cn, cy, dx) = DAMPER;
    let (m, a, g, x) = PENDULUM;
    let (c, tx) = TWIST_DAMPER;
    with_conductor(
        "torsional_stiffness = 100.0\npolar_inertia = 3.0e-4\n",
        &format!(
            "[damping]\nratio = 0.0\n\
             [[point_mass]]\nspan = 1\nposition = {px}\nmass = {pm}\n\
             [[damper]]\nspan = 1\nposition = {dx}\nc_in_plane = {cn}\nc_out_of_plane = {cy}\n\
             [[pendulum]]\nspan = 1\nposition = {x}\nmass = {m}\narm = {a}\nangle_deg = {g}\n\
             [[torsional_damper]]\nspan = 1\nposition = {tx}\nc = {c}\n{extra}"
        ),
    )
}

/// Reference: average acceleration steps q₁ − q₀ = ½dt (v₀ + v₁) and
/// v₁ − v₀ = ½dt (a₀ + a₁) with M a = −C v − K q, so for symmetric M, C, K
/// ½v₁ᵀMv₁ − ½v₀ᵀMv₀ = ½(v₁ + v₀)ᵀM(v₁ − v₀)
/// = −¼dt (v₁ + v₀)ᵀC(v₁ + v₀) − (½q₁ᵀKq₁ − ½q₀ᵀKq₀):
/// the energy ½vᵀMv + ½qᵀKq falls by exactly the dashpots' work
/// ¼dt (v₁ + v₀)ᵀC(v₁ + v₀) per step (C only the devices' here).
///
/// Goal: energy plus dissipated work constant to 1e-9 of the start's
/// energy over 200 periods of the lowest mode, with the dashpots taking a
/// visible share (over 10 %) of it.
#[test]
fn average_acceleration_balances_energy_and_the_dampers_work() {
    let (section, _, model) = modal_support::build(&devices_case(""));
    assert!(section.torsion.is_some() && section.pendulums.len() == 1);
    let s = model.structure();
    let dofs = &model.mesh.dofs;
    let modes = gallop::modal::solve(&model, &gallop::modal::ModalOptions::new(1)).unwrap();
    let period = TAU / modes.modes[0].omega;
    let dt = period / 40.0;
    let mut state = State::at_rest(s.len());
    let count = section.elements_per_span as f64;
    for i in 0..s.len() {
        let x = dofs.node(i) as f64 / count;
        (state.v[i], state.q[i]) = match dofs.kind(i) {
            DofKind::InPlane => (0.05 * (PI * x).sin(), 0.0),
            DofKind::OutOfPlane => (0.03 * (2.0 * PI * x).sin(), 0.0),
            DofKind::Twist => (2.0 * (PI * x).sin(), 0.01 * (3.0 * PI * x).sin()),
            DofKind::Longitudinal => (0.0, 0.0),
        };
    }
    let e0 = s.energy(&state.q, &state.v);
    let mut nm = Newmark::new(s.clone(), NewmarkParams::AVERAGE_ACCELERATION, dt).unwrap();
    let (mut dissipated, mut worst) = (0.0, 0.0f64);
    let mut force = vec![0.0; s.len()];
    for _ in 0..200 * 40 {
        let v0 = state.v.clone();
        nm.step(&mut state, &mut FreeVibration).unwrap();
        let sum: Vec<f64> = v0.iter().zip(&state.v).map(|(a, b)| a + b).collect();
        s.damping_force(&sum, &mut force);
        dissipated += 0.25 * dt * sum.iter().zip(&force).map(|(v, f)| v * f).sum::<f64>();
        let e = s.energy(&state.q, &state.v);
        worst = worst.max((e + dissipated - e0).abs() / e0);
    }
    eprintln!(
        "dissipated {:.3} of the start's energy; worst imbalance {worst:.2e}",
        dissipated / e0
    );
    assert!(dissipated > 0.1 * e0, "dissipated {dissipated} of {e0}");
    assert!(worst < 1e-9, "imbalance {worst}");
}

/// Per sample, Σ R over the supports, and the momentum and dashpot force
/// of conductor and devices.
struct Balance {
    mesh: Mesh,
    map: NodalMap,
    velocity: Vec<Vec3>,
    reactions: Vec3,
    sum_r: Vec<Vec3>,
    momentum: Vec<Vec3>,
    damper_force: Vec<Vec3>,
}

impl Balance {
    fn point(&self, position: f64) -> Attachment {
        Attachment::locate(&self.mesh, 0, position)
    }

    /// m/s (global), the velocity at the point at `position`.
    fn velocity_at(&self, position: f64) -> Vec3 {
        let at = self.point(position);
        let [a, b] = at.nodes;
        let [na, nb] = at.weights;
        [0, 1, 2].map(|c| na * self.velocity[a][c] + nb * self.velocity[b][c])
    }

    /// rad/s, the twist rate at the point at `position`.
    fn twist_rate_at(&self, position: f64, v: &[f64]) -> f64 {
        let at = self.point(position);
        let rate = |k: usize| (self.mesh.dofs.dof(k, DofKind::Twist)).map_or(0.0, |d| v[d]);
        at.weights[0] * rate(at.nodes[0]) + at.weights[1] * rate(at.nodes[1])
    }
}

impl Sink for Balance {
    fn reactions(&mut self, _: f64, r: &[Vec3]) -> Result<(), Error> {
        self.reactions = [0, 1, 2].map(|c| r.iter().map(|x| x[c]).sum());
        Ok(())
    }

    fn sample(&mut self, _: f64, _: &[f64], v: &[f64], _: &[f64]) -> Result<(), Error> {
        self.map.nodal_into(v, &mut self.velocity);
        // The conductor: velocities linear between nodes, every row of the
        // element mass matrix summing to half the element's mass.
        let mut p = [0.0; 3];
        for e in &self.mesh.cables {
            let [a, b] = e.nodes;
            for (c, pc) in p.iter_mut().enumerate() {
                *pc += 0.5 * e.cable.mass * (self.velocity[a][c] + self.velocity[b][c]);
            }
        }
        // The point mass moves with its point; the pendulum's mass also
        // with the twist, by ϑ̇ a (0, −sin γ, cos γ).
        let (pm, px) = POINT_MASS;
        let u = self.velocity_at(px);
        let (m, a, g, x) = PENDULUM;
        let (w, rate) = (self.velocity_at(x), self.twist_rate_at(x, v));
        let arm = [0.0, -g.to_radians().sin(), g.to_radians().cos()];
        for c in 0..3 {
            p[c] += pm * u[c] + m * (w[c] + rate * a * arm[c]);
        }
        // The dashpot's force on the conductor, from ground.
        let (cn, cy, dx) = DAMPER;
        let u = self.velocity_at(dx);
        let span = &self.mesh.spans[0];
        let along = |d: Vec3| u[0] * d[0] + u[1] * d[1] + u[2] * d[2];
        let (n, y) = (along(span.in_plane), along(span.out_of_plane));
        let f = [0, 1, 2].map(|c| -(cn * n * span.in_plane[c] + cy * y * span.out_of_plane[c]));
        self.sum_r.push(self.reactions);
        self.momentum.push(p);
        self.damper_force.push(f);
        Ok(())
    }
}

/// Reference: Newton's second law for conductor and devices, Σ R = W + F_d
/// − dP/dt, R the force on the supports, W the conductor's weight (the
/// devices' weights are not in the model's statics, docs/case-format.md),
/// F_d the dashpot's force from ground, P the momentum of the conductor,
/// the point mass and the pendulum's mass (the torsional damper's moment
/// has no resultant). dP/dt is taken over each step with Newmark's own
/// kinematics and the rest at the step's midpoint, as in
/// `tests/transient_free_vibration.rs`.
///
/// Goal: balanced at every step to 1e-9 of the swing of Σ R, started along
/// the first in-plane mode (whose motion reaches the twist through the
/// pendulum).
#[test]
fn reactions_balance_weight_damper_and_momentum_with_devices() {
    let text = devices_case(
        "[initial]\nkind = \"mode\"\nmode = 1\namplitude = 0.3\n\
         [solver]\nscheme = \"newmark\"\ndt = 0.01\nduration = 10.0\noutput_every = 1\n",
    );
    let mut t = Transient::prepare(Section::from_toml(&text, "devices").unwrap()).unwrap();
    let damping = &t.model.structural_damping;
    assert_eq!(damping.rayleigh.alpha, 0.0);
    assert!(damping
        .modal
        .as_ref()
        .is_none_or(|m| m.coefficients.iter().all(|c| *c == 0.0)));
    t.solver.initial_mode = (t.modes.modes.iter())
        .position(|m| m.family == Family::InPlane)
        .unwrap();
    let mesh = t.model.mesh.clone();
    let mut sink = Balance {
        map: NodalMap::new(&mesh),
        velocity: vec![[0.0; 3]; mesh.nodes.len()],
        mesh,
        reactions: [0.0; 3],
        sum_r: Vec::new(),
        momentum: Vec::new(),
        damper_force: Vec::new(),
    };
    let outcome = t.run(&mut sink, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    let span = t.state.spans[0];
    let weight = span.mass_per_length * t.section.gravity * span.catenary.unstretched_length;
    let (r, p, f) = (&sink.sum_r, &sink.momentum, &sink.damper_force);
    let range = (0..3)
        .map(|c| {
            let (lo, hi) = (r.iter()).fold((f64::MAX, f64::MIN), |(lo, hi), x| {
                (lo.min(x[c]), hi.max(x[c]))
            });
            hi - lo
        })
        .fold(0.0, f64::max);
    assert!(range > 1.0, "the reactions swing ({range} N)");
    let (mut worst, mut damper) = (0.0f64, 0.0f64);
    for k in 1..r.len() {
        for c in 0..3 {
            let w = if c == 2 { -weight } else { 0.0 };
            let b = |i: usize| r[i][c] - w - f[i][c];
            let rate = (p[k][c] - p[k - 1][c]) / t.dt;
            worst = worst.max((0.5 * (b(k) + b(k - 1)) + rate).abs());
            damper = damper.max(f[k][c].abs());
        }
    }
    println!(
        "worst imbalance {worst:.3e} N of a swing of {range:.3e} N; largest dashpot force \
         {damper:.3e} N"
    );
    assert!(damper > 1e-3 * range, "the dashpot works ({damper} N)");
    assert!(worst < 1e-9 * range, "imbalance {worst} N");
}
