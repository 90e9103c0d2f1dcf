//! A transient run of the shipped quad bundle (`meshes/quad-bundle-300m.toml`,
//! the equivalent chain with its subconductor loads, a pendulum and a
//! torsional damper), and the sweep's pendulum-count axis on it (issue 24).
//!
//! Reference for the run: the linear theory of the stability scan (Re λ of
//! the damped system about the static state at that wind, its largest over
//! the branches). Started at 1 mm in the undamped shape of the mode whose
//! branch has it (the three-half-wave plunge, coupled with the twist of
//! nearly its frequency), the motion is the sum of that flutter pair's two
//! eigen-solutions; once the other has died out (its rate is about 5× the
//! growth's, so after 150 s it is below 1e-2), the mechanical energy
//! E = ½vᵀMv + ½qᵀKq grows or decays as e^{2σt}, with a ripple at twice
//! the frequency. σ is half the least-squares slope of ln E from 150 s to
//! the end.

use gallop::error::Error;
use gallop::model::solver::InitialKind;
use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};
use gallop::sweep::Axis;
use gallop::transient::{Sink, Transient};

const QUAD: &str = include_str!("../meshes/quad-bundle-300m.toml");
/// Resolves the case's `aero/…` tables.
const LABEL: &str = "meshes/quad-bundle-300m.toml";

fn quad(wind: f64, solver: &str) -> Section {
    let mut section = Section::from_toml(&format!("{QUAD}{solver}"), LABEL).expect("valid case");
    section.wind.as_mut().unwrap().speed = wind;
    section
}

/// Records t and ln E.
struct Energy {
    structure: gallop::integrate::Structure,
    from: f64,
    t: Vec<f64>,
    log_energy: Vec<f64>,
}

impl Sink for Energy {
    fn sample(&mut self, t: f64, q: &[f64], v: &[f64], _: &[f64]) -> Result<(), Error> {
        if t >= self.from {
            self.t.push(t);
            self.log_energy.push(self.structure.energy(q, v).ln());
        }
        Ok(())
    }
}

/// Least-squares slope of y against x.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// (measured σ, predicted σ) in 1/s at `wind` (m/s).
fn rates(wind: f64) -> (f64, f64) {
    let solver = "[solver]\nscheme = \"newmark\"\ndt = 0.01\nduration = 400.0\noutput_every = 5\n";
    let section = quad(wind, solver);
    let analysis = Stability::prepare(section.clone(), wind, StabilityOptions::default()).unwrap();
    let scan = analysis.scan(&[wind]).unwrap();
    let branch = (scan.branches.iter())
        .max_by(|a, b| a.growth_rate[0].total_cmp(&b.growth_rate[0]))
        .unwrap();
    let mut t = Transient::prepare(section).unwrap();
    let index = branch.mode.index - 1;
    assert!((t.modes.modes[index].omega - branch.mode.omega).abs() < 1e-9 * branch.mode.omega);
    t.solver.initial = InitialKind::Mode;
    t.solver.initial_mode = index;
    t.solver.initial_amplitude = 1e-3;
    let mut sink = Energy {
        structure: t.model.structure(),
        from: 150.0,
        t: Vec::new(),
        log_energy: Vec::new(),
    };
    let outcome = t.run(&mut sink, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    let measured = 0.5 * slope(&sink.t, &sink.log_energy);
    eprintln!(
        "U = {wind} m/s, mode {} ({}): measured σ {measured:.4e} 1/s, predicted {:.4e} 1/s",
        branch.mode.index,
        branch.mode.family.name(),
        branch.growth_rate[0]
    );
    (measured, branch.growth_rate[0])
}

/// Goal: above the 2.73 m/s onset (4 m/s) the run grows, below it (2 m/s)
/// it decays, at the scan's rate within 10 % (the ripple at twice the
/// frequency and what is left of the pair's other solution bias a slope
/// of a few 1e-3 1/s by a few per cent).
#[test]
fn a_quad_bundle_run_grows_above_its_onset_and_decays_below_at_the_eigen_rate() {
    for (wind, grows) in [(4.0, true), (2.0, false)] {
        let (measured, predicted) = rates(wind);
        assert_eq!(predicted > 0.0, grows, "U = {wind} m/s: Re λ = {predicted}");
        assert!(
            ((measured - predicted) / predicted).abs() < 0.1,
            "U = {wind} m/s: measured {measured} 1/s, predicted {predicted} 1/s"
        );
    }
}

/// `--pendulum-count n` puts n copies of the first pendulum at k/(n + 1)
/// of its span in place of every pendulum; 0 leaves none; a fraction or a
/// count the mesh cannot hold names `pendulum`; with the position axis the
/// sweep is refused.
#[test]
fn the_pendulum_count_axis_spaces_copies_of_the_first_pendulum() {
    let mut s = quad(4.0, "");
    let first = s.pendulums[0];
    Axis::PendulumCount.apply(&mut s, 3.0).expect("three");
    let positions: Vec<f64> = s.pendulums.iter().map(|p| p.position).collect();
    assert_eq!(positions, [0.25, 0.5, 0.75]);
    for p in &s.pendulums {
        assert_eq!((p.span, p.mass, p.arm, p.angle), (first.span, first.mass, first.arm, first.angle));
    }
    Axis::PendulumCount.apply(&mut s, 0.0).expect("none");
    assert!(s.pendulums.is_empty());
    let named = |r: Result<(), gallop::error::CaseError>| match r {
        Err(gallop::error::CaseError::Invalid { key, .. }) => key,
        other => panic!("{other:?}"),
    };
    let mut s = quad(4.0, "");
    assert_eq!(named(Axis::PendulumCount.apply(&mut s, 1.5)), "pendulum");
    assert_eq!(named(Axis::PendulumCount.apply(&mut s, 120.0)), "pendulum");
    let grid = gallop::sweep::Grid::new(vec![
        (Axis::PendulumCount, vec![1.0, 2.0]),
        (Axis::PendulumPosition, vec![0.3]),
    ]);
    let analysis = gallop::sweep::Analysis::Stability {
        speeds: vec![2.0, 3.0],
        options: StabilityOptions::default(),
    };
    let refused = gallop::sweep::Sweep::new(s, grid, analysis, LABEL);
    assert!(matches!(refused, Err(Error::Usage(_))), "{:?}", refused.err());
}
