//! Issue 21, validation 4: a Newmark transient (average acceleration, the
//! nonlinear quasi-steady load with the twist) of the span of validation 3
//! (`tests/torsion_support/span.rs`) at 1.1 times the section model's onset
//! grows at the rate of the section eigenvalue, Re λ of the least stable
//! root of the independent per-half-wave 3-DOF model
//! (`tests/torsion_support/section.rs`, docs/torsion.md § Section model),
//! within 3 %; at 0.9 times it decays, at that rate within 3 % too.
//!
//! Measurement: the run starts in the first in-plane mode at 0.1 mm (the
//! load is then linear to about 1e-3); the twist ϑ at mid-span and its rate
//! give E = ϑ² + (ϑ̇/ω)², ω = Im λ, which goes as e^{2σt} once the other
//! roots of the half-wave have died out (the plunge-twist twin decays at
//! about −0.6 1/s; the sway, decoupled from the twist with C_L = C_D' = 0,
//! does not reach ϑ); σ is half the least-squares slope of ln E over
//! 20 s … 100 s. Newmark's own error on σ is −(ω dt)²/4 ≈ −0.12 % at
//! dt = 4 ms (the step check asks for ten steps per period of the 20th mode).

mod stability_support;
mod torsion_support;

use gallop::error::Error;
use gallop::mesh::{DofKind, Family};
use gallop::model::solver::InitialKind;
use gallop::model::Section;
use gallop::transient::{Sink, Transient};
use stability_support::slope;
use torsion_support::section::{eigenvalues, onset_speed};
use torsion_support::span::{case, section_model};

/// Records ln E of the twist at one DOF from `start` on.
struct TwistEnergy {
    dof: usize,
    omega: f64,
    start: f64,
    t: Vec<f64>,
    log_energy: Vec<f64>,
}

impl Sink for TwistEnergy {
    fn sample(&mut self, t: f64, q: &[f64], v: &[f64], _: &[f64]) -> Result<(), Error> {
        if t >= self.start {
            let (angle, rate) = (q[self.dof], v[self.dof] / self.omega);
            self.t.push(t);
            self.log_energy.push((angle * angle + rate * rate).ln());
        }
        Ok(())
    }
}

/// (measured, predicted) growth rate (1/s) at `wind` (m/s).
fn rates(wind: f64) -> (f64, f64) {
    let section = Section::from_toml(&case(wind, true, 0.004, 100.0), "growth").unwrap();
    let mut t = Transient::prepare(section).unwrap();
    let (s, a) = section_model(t.state.spans[0].catenary.horizontal, 1);
    let root = eigenvalues(&s, &a, wind)
        .into_iter()
        .max_by(|x, y| x.re.total_cmp(&y.re))
        .unwrap();
    let index = (t.modes.modes.iter())
        .position(|m| m.family == Family::InPlane)
        .unwrap();
    t.solver.initial = InitialKind::Mode;
    t.solver.initial_mode = index;
    t.solver.initial_amplitude = 1e-4;
    let mid = t.model.mesh.spans[0].nodes.len() / 2;
    let dof = t.model.mesh.dofs.dof(mid, DofKind::Twist).unwrap();
    let mut sink = TwistEnergy {
        dof,
        omega: root.im.abs(),
        start: 20.0,
        t: Vec::new(),
        log_energy: Vec::new(),
    };
    let outcome = t.run(&mut sink, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    (0.5 * slope(&sink.t, &sink.log_energy), root.re)
}

#[test]
fn twist_driven_motion_grows_above_the_onset_and_decays_below_at_the_section_rate() {
    let (s, a) = section_model(3.0e5, 1);
    let onset = onset_speed(&s, &a, 50.0, 500).unwrap();
    for (factor, grows) in [(1.1, true), (0.9, false)] {
        let (measured, predicted) = rates(factor * onset);
        eprintln!("U = {factor} U_c: measured {measured:.6e} 1/s, section {predicted:.6e} 1/s");
        assert_eq!(
            predicted > 0.0,
            grows,
            "U = {factor} U_c: Re λ = {predicted}"
        );
        assert!(
            ((measured - predicted) / predicted).abs() < 0.03,
            "U = {factor} U_c: measured {measured} 1/s, section model {predicted} 1/s"
        );
    }
}
