//! Checks of the stability scan against exact statements:
//! - C_a is the linearisation of the transient's aerodynamic load (central
//!   differences of `AeroLoad::force`);
//! - with C_a = 0 (no wind) the eigen damping ratios are the structural
//!   ones, φᵀCφ / (2ω): the case's ratio for every mode of the modal model,
//!   α/2ω + βω/2 for Rayleigh;
//! - a table with dC_L/dα + C_D > 0 everywhere gives no onset;
//! - the projected eigenproblem against the full dense 2n × 2n state-space
//!   eigenproblem of (M, C + C_a, K) on a small model: exact with a complete
//!   basis, and the error of the fixed truncated basis at a wind far from the
//!   basis's own.

mod stability_support;

use faer::c64;
use gallop::integrate::Forcing;
use gallop::load::AeroLoad;
use gallop::modal;
use gallop::modal::dense::{dense_damping, dense_matrices};
use gallop::model::damping::DampingModel;
use gallop::model::Section;
use gallop::stability::{damping_ratio, den_hartog_chart, Stability, StabilityOptions};
use stability_support::{full_eigenvalues, level_span, sine_lift};

const THREE_SPANS: &str = include_str!("../meshes/three-span-section.toml");

fn three_spans(elements: usize) -> Section {
    let text = THREE_SPANS.replace(
        "elements_per_span = 100",
        &format!("elements_per_span = {elements}"),
    );
    Section::from_toml(&text, "meshes/three-span-section.toml").unwrap()
}

fn options(modes: usize, basis: usize) -> StabilityOptions {
    StabilityOptions {
        modes,
        basis,
        ..StabilityOptions::default()
    }
}

#[test]
fn aero_damping_is_the_linearisation_of_the_transient_load() {
    let analysis = Stability::prepare(three_spans(100), 0.0, options(1, 1)).unwrap();
    let (model, state, ca) = analysis.model_at(15.0).unwrap();
    let mut section = analysis.section.clone();
    section.wind.as_mut().unwrap().speed = 15.0;
    let mut load = AeroLoad::new(&section, &state, &model.mesh).unwrap();
    let n = model.dof_count();
    // A smooth velocity field of a few cm/s on every DOF.
    let v: Vec<f64> = (0..n).map(|i| 0.03 * (0.37 * i as f64).sin()).collect();
    let eps = 1e-3;
    let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
    let scaled = |s: f64| v.iter().map(|x| s * x).collect::<Vec<_>>();
    load.force(0.0, &vec![0.0; n], &scaled(eps), &mut plus);
    load.force(0.0, &vec![0.0; n], &scaled(-eps), &mut minus);
    let dense = ca.to_dense();
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    for i in 0..n {
        let cav: f64 = (0..n).map(|j| dense[(i, j)] * v[j]).sum();
        let fd = (plus[i] - minus[i]) / (2.0 * eps);
        worst = worst.max((fd + cav).abs());
        scale = scale.max(cav.abs());
    }
    // The load reads the resampled direction table, C_a the exact spline:
    // they differ by the table's resampling error (tests/aero_spline.rs).
    assert!(scale > 0.0);
    assert!(
        worst < 1e-3 * scale,
        "largest |F' + C_a v| {worst:e}, scale {scale:e}"
    );
}

/// Reference: a classical damping matrix (Caughey & O'Kelly 1965) leaves
/// the undamped modes uncoupled, each with the eigenvalues
/// −ζω ± iω√(1 − ζ²), so ζ = −Re λ / |λ| is its own ratio. Goal: without
/// wind, every followed mode of the three-span section has the case's ratio
/// to 1e-9 under the modal model, in-plane symmetric modes included; under
/// `model = "rayleigh"` every mode has α/2ω + βω/2 (β on the whole K).
#[test]
fn without_wind_the_eigen_damping_is_the_structural_damping() {
    let analysis = Stability::prepare(three_spans(100), 0.0, options(20, 60)).unwrap();
    let scan = analysis.scan(&[0.0]).unwrap();
    for b in &scan.branches {
        let zeta = b.damping_ratio[0];
        assert!((zeta - 0.005).abs() < 1e-9, "mode {}: {zeta}", b.mode.index);
        assert!((b.structural_damping_ratio - 0.005).abs() < 1e-9);
    }
    let mut section = three_spans(100);
    section.damping_model = DampingModel::Rayleigh {
        anchors_hz: [0.15, 0.6],
    };
    let analysis = Stability::prepare(section, 0.0, options(20, 60)).unwrap();
    let scan = analysis.scan(&[0.0]).unwrap();
    let rayleigh = analysis.damping.rayleigh;
    for b in &scan.branches {
        let (zeta, expected) = (b.damping_ratio[0], rayleigh.ratio_at(b.mode.omega));
        assert!(
            (zeta - expected).abs() < 1e-9 * expected,
            "mode {}: eigen ζ {zeta}, Rayleigh {expected}",
            b.mode.index
        );
        assert!((b.structural_damping_ratio - expected).abs() < 1e-9 * expected);
    }
    // Between the anchors (0.94 and 3.8 rad/s) Rayleigh gives less, down to
    // 0.8 ζ at their geometric mean.
    assert!(scan.branches.iter().any(|b| b.damping_ratio[0] < 0.0045));
}

/// `[damping] torsion_ratio` (issue 21) in the stability scan: without
/// wind C_a = 0, so every branch's eigen damping ratio is its structural
/// one, `torsion_ratio` on the torsional modes and `ratio` on the others
/// (the modal damping model of `gallop run`, applied to the Ritz modes of
/// each state by their family).
#[test]
fn without_wind_the_torsional_modes_take_the_torsion_ratio() {
    let text = THREE_SPANS
        .replace("elements_per_span = 100", "elements_per_span = 40")
        .replacen(
            "[conductor]\n",
            "[conductor]\ntorsional_stiffness = 60.0\n",
            1,
        )
        .replacen("[damping]\n", "[damping]\ntorsion_ratio = 0.02\n", 1);
    let section = Section::from_toml(&text, "meshes/three-span-section.toml").unwrap();
    let analysis = Stability::prepare(section, 0.0, options(20, 60)).unwrap();
    let scan = analysis.scan(&[0.0]).unwrap();
    let torsional = (scan.branches.iter())
        .filter(|b| b.mode.family == gallop::mesh::Family::Torsional)
        .count();
    assert!(
        torsional >= 2,
        "{torsional} torsional modes among the lowest 20"
    );
    for b in &scan.branches {
        let expected = match b.mode.family {
            gallop::mesh::Family::Torsional => 0.02,
            _ => 0.005,
        };
        let zeta = b.damping_ratio[0];
        assert!(
            (zeta - expected).abs() < 1e-9,
            "mode {} ({:?}): {zeta}",
            b.mode.index,
            b.mode.family
        );
        assert!((b.structural_damping_ratio - expected).abs() < 1e-9);
    }
}

#[test]
fn a_table_stable_at_every_angle_never_gallops() {
    // C_D = 1, C_L = 0.5 sin α: dC_L/dα + C_D = 1 + 0.5 cos α ≥ 0.5.
    let text = level_span(&sine_lift(1.0, 0.5), 60, 0.005, 0.0, 1.0);
    let section = Section::from_toml(&text, "test").unwrap();
    let chart = den_hartog_chart(section.aero.as_ref().unwrap(), 360);
    assert!(chart.unstable.is_empty());
    assert!(chart.coefficient.iter().all(|&c| c > 0.49));
    let analysis = Stability::prepare(section, 0.0, StabilityOptions::default()).unwrap();
    let speeds: Vec<f64> = (0..=60).map(|i| 0.5 * i as f64).collect();
    let scan = analysis.scan(&speeds).unwrap();
    for b in &scan.branches {
        assert!(b.onset_speed.is_none(), "mode {} gallops", b.mode.index);
        assert!(b.min_damping_ratio > 0.0);
        // The wind only adds damping: ζ never drops below its no-wind value.
        assert!(b.min_damping_ratio >= b.damping_ratio[0] - 1e-12);
    }
}

/// Largest distance, relative to |λ|, from each projected eigenvalue of the
/// lowest `modes` tracked modes at `speed` to the nearest full eigenvalue,
/// and the largest damping-ratio difference.
fn projected_vs_full(basis: usize, modes: usize, reference: f64, speed: f64) -> (f64, f64) {
    let analysis = Stability::prepare(three_spans(8), reference, options(modes, basis)).unwrap();
    let speeds = if reference < speed {
        vec![reference, speed]
    } else {
        vec![speed]
    };
    let scan = analysis.scan(&speeds).unwrap();
    let last = speeds.len() - 1;
    let spectrum = analysis.spectrum(speed).unwrap();
    let (mut model, _, ca) = analysis.model_at(speed).unwrap();
    let (k, m) = dense_matrices(&model);
    // The structural damping built from this state's own modes, as the
    // projection builds it from its Ritz modes.
    let size = analysis.basis.modes.len();
    let (_, damping) = modal::with_damping(&model, &analysis.section, size, size).unwrap();
    model.set_damping(damping);
    assert_eq!(spectrum.structural_ratios.len(), size);
    let c = dense_damping(&model) + ca.to_dense();
    let full = full_eigenvalues(&m, &c, &k);
    let (mut worst, mut worst_zeta) = (0.0f64, 0.0f64);
    for b in &scan.branches {
        let lambda = c64::new(b.growth_rate[last], b.damped_omega[last]);
        let modulus = lambda.re.hypot(lambda.im);
        let nearest = full
            .iter()
            .min_by(|x, y| {
                let dx = (x.re - lambda.re).hypot(x.im - lambda.im);
                let dy = (y.re - lambda.re).hypot(y.im - lambda.im);
                dx.total_cmp(&dy)
            })
            .unwrap();
        worst = worst.max((nearest.re - lambda.re).hypot(nearest.im - lambda.im) / modulus);
        worst_zeta = worst_zeta.max((damping_ratio(*nearest) - b.damping_ratio[last]).abs());
    }
    (worst, worst_zeta)
}

#[test]
fn projection_on_a_complete_basis_reproduces_the_full_state_space() {
    // 3 spans × 8 elements: 48 DOFs, all of them in the basis. The Ritz
    // projection is then a change of coordinates: round-off only.
    let (lambda, zeta) = projected_vs_full(48, 20, 0.0, 12.0);
    assert!(lambda < 1e-8 && zeta < 1e-9, "λ {lambda:e}, ζ {zeta:e}");
}

#[test]
fn truncated_basis_is_accurate_far_from_its_own_wind() {
    // 30 of the 48 modes. At their own state (U = 12 m/s) the truncation
    // costs little; built at U = 0 and carried to U = 12 m/s, where the drag
    // has swung and stretched the spans, the one subspace-iteration step of
    // `Stability::basis_at` keeps the error at the same order (without it,
    // the fixed U = 0 basis was off by 2.4e-3 in λ and 2.7e-4 in ζ).
    let (own_lambda, own_zeta) = projected_vs_full(30, 15, 12.0, 12.0);
    assert!(
        own_lambda < 1e-4 && own_zeta < 2e-5,
        "own basis: λ {own_lambda:e}, ζ {own_zeta:e}"
    );
    let (lambda, zeta) = projected_vs_full(30, 15, 0.0, 12.0);
    assert!(
        lambda < 1e-4 && zeta < 2e-5,
        "carried basis: λ {lambda:e}, ζ {zeta:e}"
    );
}

#[test]
fn modes_are_followed_by_shape_not_by_frequency_order() {
    // The shipped case over 0–40 m/s: the wind stiffens the spans unequally
    // and adds damping, and some modes change places in frequency order;
    // each branch must still be one continuous shape (MAC near 1 from speed
    // to speed), and the serial and parallel scans must agree exactly.
    let speeds: Vec<f64> = (0..=80).map(|i| 0.5 * i as f64).collect();
    let mut serial_options = options(20, 60);
    serial_options.parallel = false;
    let serial = Stability::prepare(three_spans(100), 0.0, serial_options)
        .unwrap()
        .scan(&speeds)
        .unwrap();
    let parallel = Stability::prepare(three_spans(100), 0.0, options(20, 60))
        .unwrap()
        .scan(&speeds)
        .unwrap();
    for (a, b) in serial.branches.iter().zip(&parallel.branches) {
        assert_eq!(a.damping_ratio, b.damping_ratio);
        assert_eq!(a.onset_speed, b.onset_speed);
    }
    let worst = serial
        .branches
        .iter()
        .flat_map(|b| b.mac.iter().copied())
        .fold(1.0, f64::min);
    assert!(
        worst > 0.95,
        "lowest MAC between neighbouring speeds {worst}"
    );
    let last = speeds.len() - 1;
    let swapped = serial
        .branches
        .windows(2)
        .filter(|w| w[1].damped_omega[last] < w[0].damped_omega[last])
        .count();
    // At least one neighbouring pair has changed places by 40 m/s: sorting
    // by frequency would have swapped those branches. (Measured: 3 pairs,
    // lowest MAC 0.9935; none by 30 m/s since the conductor's longitudinal
    // inertia entered the model.)
    assert!(
        swapped > 0,
        "no mode changed places; the check proves nothing"
    );
}
