//! A transient run of the shipped quad bundle (`meshes/quad-bundle-300m.toml`,
//! the equivalent chain with its subconductor loads, a pendulum and a
//! torsional damper), and the sweep's pendulum-count axis on it (issue 24).
//!
//! Reference for the run: the linear theory of the whole model (the
//! eigenvalues λ of the damped system about the static state at that
//! wind, dense). Started at 1 mm in an undamped mode shape, the motion is
//! mostly the sum of that mode's and its flutter partner's eigen-solutions;
//! once the faster-decaying one has died out, the mechanical energy
//! E = ½vᵀMv + ½qᵀKq decays as e^{2σt}, σ the slower pair member's Re λ,
//! with a ripple at twice the frequency. σ is half the least-squares slope
//! of ln E from 150 s to the end (600 s).

mod stability_support;

use gallop::error::Error;
use gallop::model::solver::InitialKind;
use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};
use gallop::sweep::Axis;
use gallop::transient::{Sink, Transient};
use stability_support::slope;

const QUAD: &str = include_str!("../meshes/quad-bundle-300m.toml");
/// Resolves the case's `aero/…` tables.
const LABEL: &str = "meshes/quad-bundle-300m.toml";

/// The shipped case with its tables read through periodic splines instead
/// of `interpolation = "linear"`, whose kinks at the 5° rows the static
/// angle of attack crosses between 2 and 4 m/s (there the scan's one-sided
/// slopes and the run's resampled table differ by a few per cent, see the
/// report of issue 24), at `wind` (m/s), with `solver` appended.
fn quad(wind: f64, solver: &str) -> Section {
    let text = QUAD.replacen("interpolation = \"linear\"", "", 1);
    let mut section = Section::from_toml(&format!("{text}{solver}"), LABEL).expect("valid case");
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

/// The eigenvalues λ (1/s) of the whole linear model of `t` about its
/// static state, M, K + K_a and C + C_a (C the run's structural damping and
/// the devices' dashpots, C_a and K_a the load's exact linearisation), as
/// (Re λ, Im λ) with Im λ > 0.
fn eigenvalues(t: &Transient) -> Vec<(f64, f64)> {
    let model = &t.model;
    let load = gallop::load::aerodynamic(&t.section, &t.state, &model.mesh).expect("wind");
    let (k, m) = gallop::modal::dense::dense_matrices(model);
    let c = gallop::modal::dense::dense_damping(model);
    let ca = gallop::stability::forcing_damping(model, &*load).to_dense();
    let ka = gallop::stability::forcing_stiffness(model, &*load)
        .expect("twist")
        .to_dense();
    let all = stability_support::full_eigenvalues(&m, &(&c + &ca), &(&k + &ka));
    all.iter()
        .filter(|z| z.im > 0.0)
        .map(|z| (z.re, z.im))
        .collect()
}

/// (measured σ, predicted σ) in 1/s at `wind` (m/s), the prediction the
/// largest Re λ within 10 % of the started mode's frequency (the flutter
/// pair's), and the stability scan's growth rate of that mode's branch.
fn rates(wind: f64) -> (f64, f64, f64) {
    let solver = "[solver]\nscheme = \"newmark\"\ndt = 0.01\nduration = 600.0\noutput_every = 5\n";
    let section = quad(wind, solver);
    let analysis = Stability::prepare(section.clone(), wind, StabilityOptions::default()).unwrap();
    let scan = analysis.scan(&[wind]).unwrap();
    let branch = (scan.branches.iter())
        .max_by(|a, b| a.growth_rate[0].total_cmp(&b.growth_rate[0]))
        .unwrap();
    let mut t = Transient::prepare(section).unwrap();
    let index = branch.mode.index - 1;
    let omega = t.modes.modes[index].omega;
    assert!((omega - branch.mode.omega).abs() < 1e-9 * omega);
    let predicted = (eigenvalues(&t).into_iter())
        .filter(|(_, im)| (im - omega).abs() < 0.1 * omega)
        .map(|(re, _)| re)
        .fold(f64::NEG_INFINITY, f64::max);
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
        "U = {wind} m/s, mode {} ({}): measured σ {measured:.4e} 1/s, whole model {predicted:.4e} \
         1/s, scan {:.4e} 1/s",
        branch.mode.index,
        branch.mode.family.name(),
        branch.growth_rate[0]
    );
    (measured, predicted, branch.growth_rate[0])
}

/// Goal: at 2 and 3 m/s, started in the mode whose scan branch has the
/// largest growth rate (the three-half-wave plunge, coupled with the twist
/// of nearly its frequency), the run's rate within 5 % of the whole linear
/// model's (as `tests/stability_transient.rs` for one conductor).
///
/// Measured: −1.3402e-2 against −1.3409e-2 1/s at 3 m/s, −1.4921e-2
/// against −1.4927e-2 at 2 m/s. Not asserted, and reported with issue 24:
/// the stability scan's growth rate of that branch differs from the whole
/// model's, +5.68e-3 1/s at 3 m/s (about the whole model's without the
/// pair's structural damping) and −6.37e-3 at 2 m/s.
#[test]
fn a_quad_bundle_run_decays_at_the_whole_models_rate() {
    for wind in [3.0, 2.0] {
        let (measured, predicted, _) = rates(wind);
        assert!(
            ((measured - predicted) / predicted).abs() < 0.05,
            "U = {wind} m/s: measured {measured} 1/s, whole model {predicted} 1/s"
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
        assert_eq!(
            (p.span, p.mass, p.arm, p.angle),
            (first.span, first.mass, first.arm, first.angle)
        );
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
    assert!(
        matches!(refused, Err(Error::Usage(_))),
        "{:?}",
        refused.err()
    );
}

/// Reference: Lilien & Havard's bundle fit (CIGRE TB 322; EPRI Orange Book
/// 2nd ed., eq. 4.5-17), A = 170 D ln(8f / (500 D)) with D one
/// subconductor's diameter, by hand for f = 8 m, D = 27.6 mm: 8f/(500D) =
/// 4.637681159, ln = 1.534214491, A = 7.198534393 m (the single-conductor
/// fit would give 8.471653482 m); `gallop ellipses` takes it for a bundle.
#[test]
fn a_bundles_cigre_ellipse_takes_the_bundle_fit() {
    use gallop::design::ellipses::{ellipse, Method, SpanData};
    let span = |bundle| SpanData {
        sag: 8.0,
        diameter: 0.0276,
        bundle,
        length: 300.0,
        swing: 0.0,
    };
    let bundle = ellipse(Method::Cigre, &span(true)).amplitude;
    let single = ellipse(Method::Cigre, &span(false)).amplitude;
    assert!((bundle - 7.198534393).abs() < 1e-8, "{bundle}");
    assert!((single - 8.471653482).abs() < 1e-8, "{single}");
    assert_eq!(ellipse(Method::Aeso, &span(true)).amplitude, bundle);
}
