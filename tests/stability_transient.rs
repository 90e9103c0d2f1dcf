//! The eigen damping against the transient: just above the onset the
//! integrated motion grows, just below it decays, at the rate Re λ the
//! stability scan predicts, within 5 %.
//!
//! Reference: the linear theory of the scan itself (Re λ of the damped
//! system about the static state at that wind); the transient integrates
//! the nonlinear quasi-steady load (`load::AeroLoad`) with
//! average-acceleration Newmark, started in the undamped mode shape at
//! 1 mm, where the load is linear to about 1e-4.
//!
//! Measurement: the modal coordinate η = φᵀMq and its rate η̇ = φᵀMv give
//! E = η̇² + ω²η² ∝ e^{2σt} (with a ripple at 2ω of relative size ~ζ); σ is
//! half the least-squares slope of ln E over the record.

mod stability_support;

use gallop::error::Error;
use gallop::linalg::shared_pattern_mul;
use gallop::mesh::Family;
use gallop::model::solver::InitialKind;
use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};
use gallop::transient::{Sink, Transient};
use stability_support::{level_span, sine_lift, slope};

/// Records t and ln E of one mode.
struct ModalEnergy {
    m_phi: Vec<f64>,
    omega: f64,
    t: Vec<f64>,
    log_energy: Vec<f64>,
}

impl Sink for ModalEnergy {
    fn sample(&mut self, t: f64, q: &[f64], v: &[f64], _: &[f64]) -> Result<(), Error> {
        let dot = |x: &[f64]| x.iter().zip(&self.m_phi).map(|(a, b)| a * b).sum::<f64>();
        let (eta, rate) = (dot(q), dot(v));
        self.t.push(t);
        self.log_energy
            .push((rate * rate + self.omega * self.omega * eta * eta).ln());
        Ok(())
    }
}

/// (measured, predicted) growth rate (1/s) of the first in-plane mode at
/// `wind` (m/s).
fn rates(wind: f64) -> (f64, f64) {
    let text = level_span(&sine_lift(1.0, -2.0), 60, 0.005, wind, 300.0);
    let section = Section::from_toml(&text, "test").unwrap();
    let analysis = Stability::prepare(section.clone(), wind, StabilityOptions::default()).unwrap();
    let scan = analysis.scan(&[wind]).unwrap();
    let branch = scan
        .branches
        .iter()
        .find(|b| b.mode.family == Family::InPlane)
        .unwrap();
    let predicted = branch.growth_rate[0];

    let mut t = Transient::prepare(section).unwrap();
    let index = branch.mode.index - 1;
    assert_eq!(t.modes.modes[index].family, Family::InPlane);
    assert!((t.modes.modes[index].omega - branch.mode.omega).abs() < 1e-9 * branch.mode.omega);
    t.solver.initial = InitialKind::Mode;
    t.solver.initial_mode = index;
    t.solver.initial_amplitude = 1e-3;
    let phi: Vec<f64> = (0..t.model.dof_count())
        .map(|i| t.modes.shapes[(i, index)])
        .collect();
    let mut m_phi = vec![0.0; phi.len()];
    shared_pattern_mul(
        t.model.pattern.symbolic(),
        &[(t.model.mass.val(), &phi)],
        &mut m_phi,
    );
    let mut sink = ModalEnergy {
        m_phi,
        omega: branch.damped_omega[0],
        t: Vec::new(),
        log_energy: Vec::new(),
    };
    let outcome = t.run(&mut sink, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    let measured = 0.5 * slope(&sink.t, &sink.log_energy);
    (measured, predicted)
}

fn onset() -> f64 {
    let text = level_span(&sine_lift(1.0, -2.0), 60, 0.005, 0.0, 300.0);
    let section = Section::from_toml(&text, "test").unwrap();
    let analysis = Stability::prepare(section, 0.0, StabilityOptions::default()).unwrap();
    let speeds: Vec<f64> = (0..=10).map(|i| 0.25 * i as f64).collect();
    let scan = analysis.scan(&speeds).unwrap();
    scan.branches
        .iter()
        .find(|b| b.mode.family == Family::InPlane)
        .and_then(|b| b.onset_speed)
        .unwrap()
}

#[test]
fn motion_grows_above_the_onset_and_decays_below_at_the_eigen_rate() {
    let u_c = onset();
    for (factor, grows) in [(1.1, true), (0.9, false)] {
        let (measured, predicted) = rates(factor * u_c);
        assert_eq!(
            predicted > 0.0,
            grows,
            "U = {factor} U_c: Re λ = {predicted}"
        );
        assert!(
            ((measured - predicted) / predicted).abs() < 0.05,
            "U = {factor} U_c: measured {measured} 1/s, predicted {predicted} 1/s"
        );
        eprintln!("U = {factor} U_c: measured {measured:.6e} 1/s, predicted {predicted:.6e} 1/s");
    }
}
