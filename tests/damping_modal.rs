//! `[damping] ratio` means what the case says: the modal damping model
//! (`model = "modal"`, the default) gives every one of the lowest modes the
//! stated fraction of critical damping, and the galloping results that rest
//! on it follow the closed forms with the case's ζ.
//!
//! References: classical damping (Caughey & O'Kelly 1965, J. Appl. Mech. 32):
//! a damping matrix with C φ_j = 2 ζ_j ω_j M φ_j leaves each undamped mode
//! uncoupled, with the eigenvalues λ = −ζ_j ω_j ± i ω_j √(1 − ζ_j²) and, in
//! free decay, the logarithmic decrement δ = 2π ζ / √(1 − ζ²) per period;
//! Den Hartog (1932; Blevins, *Flow-Induced Vibration*, 2nd ed. 1990,
//! ch. 4): a section of mass m per length with the coefficient
//! H = dC_L/dα + C_D < 0 in a wind U has the vertical aerodynamic damping
//! ½ ρ D U H per length, so a mode of ratio ζ gallops above
//! U_c = 4 m ζ ω / (ρ D (−H)) and grows at σ = −ζ ω − ρ D U H / (4 m).

mod stability_support;

use faer::c64;
use gallop::assemble::LinearModel;
use gallop::integrate::newmark::{Newmark, NewmarkParams};
use gallop::integrate::rk4::Rk4;
use gallop::integrate::{FreeVibration, State};
use gallop::linalg::shared_pattern_mul;
use gallop::mesh::Family;
use gallop::modal::{self, Symmetry};
use gallop::model::damping::DampingModel;
use gallop::model::solver::InitialKind;
use gallop::model::Section;
use gallop::orbit::orbit_metrics;
use gallop::stability::{Stability, StabilityOptions};
use gallop::statics;
use gallop::transient::{Discard, Transient};
use stability_support::{full_eigenvalues, level_span, sine_lift, DIAMETER, RHO};
use std::f64::consts::TAU;

/// The shipped three-span section (unequal spans, ice on span 2, strings)
/// at 40 elements per span, its model with the damping a run applies, and
/// its lowest 10 modes.
fn three_spans(damping: DampingModel) -> (Section, LinearModel, modal::Modes) {
    let mut section = Section::from_file(std::path::Path::new("meshes/three-span-section.toml"))
        .expect("shipped case");
    section.elements_per_span = 40;
    section.damping_model = damping;
    let state = statics::solve(&section).unwrap();
    let mut model = LinearModel::new(&section, &state);
    let (modes, damping) = modal::with_damping(&model, &section, 20, 20).unwrap();
    model.set_damping(damping);
    let lowest = modes.truncated(10);
    (section, model, lowest)
}

/// The eigenvalues of the dense first-order system of (M, C, K).
fn state_space_eigenvalues(model: &LinearModel) -> Vec<c64> {
    let (k, m) = modal::dense::dense_matrices(model);
    full_eigenvalues(&m, &modal::dense::dense_damping(model), &k)
}

/// ζ = −Re λ / |λ| of the eigenvalue nearest to i ω.
fn ratio_near(eigenvalues: &[c64], omega: f64) -> f64 {
    let lambda = eigenvalues
        .iter()
        .min_by(|x, y| {
            let d = |z: &c64| z.re.hypot(z.im - omega);
            d(x).total_cmp(&d(y))
        })
        .unwrap();
    -lambda.re / lambda.re.hypot(lambda.im)
}

/// Reference: classical damping (module documentation). Goal: the complex
/// eigenvalues of the damped three-span section give each of its lowest 10
/// modes, in-plane symmetric ones (whose stiffness includes the span terms
/// U Uᵀ) among them, the case's ratio 0.005 within 1e-6 relative (the 1 %
/// of issue 19, tightened: the model is exact). With the Rayleigh damping of
/// the earlier default (anchored at modes 1 and 20, β on K_sparse alone)
/// the in-plane symmetric modes got 0.0022–0.0032. `model = "rayleigh"`
/// gives every mode α/2ω + βω/2 exactly.
#[test]
fn complex_eigenvalues_give_each_of_the_lowest_ten_modes_the_stated_ratio() {
    let (section, model, modes) = three_spans(DampingModel::Modal { modes: None });
    let eigenvalues = state_space_eigenvalues(&model);
    let symmetric_in_plane = modes
        .modes
        .iter()
        .filter(|m| m.family == Family::InPlane && m.symmetry == Symmetry::Symmetric)
        .count();
    assert!(
        symmetric_in_plane >= 2,
        "{symmetric_in_plane} in-plane symmetric modes"
    );
    for m in &modes.modes {
        let zeta = ratio_near(&eigenvalues, m.omega);
        assert!(
            (zeta / section.damping_ratio - 1.0).abs() < 1e-6,
            "mode {} ({:?} {:?}): ζ = {zeta}",
            m.index,
            m.family,
            m.symmetry
        );
    }
    let anchors_hz = [0.15, 0.6];
    let (section, model, modes) = three_spans(DampingModel::Rayleigh { anchors_hz });
    let eigenvalues = state_space_eigenvalues(&model);
    let (a, b, z) = (
        TAU * anchors_hz[0],
        TAU * anchors_hz[1],
        section.damping_ratio,
    );
    let (alpha, beta) = (2.0 * z * a * b / (a + b), 2.0 * z / (a + b));
    for m in &modes.modes {
        let expected = alpha / (2.0 * m.omega) + beta * m.omega / 2.0;
        let zeta = ratio_near(&eigenvalues, m.omega);
        assert!(
            (zeta / expected - 1.0).abs() < 1e-6,
            "Rayleigh mode {}: ζ = {zeta}, α/2ω + βω/2 = {expected}",
            m.index
        );
    }
}

/// The modal coordinate η = φᵀ M q sampled every step, its local maxima
/// refined by a parabola through three samples.
fn peaks(eta: &[f64]) -> Vec<f64> {
    (1..eta.len() - 1)
        .filter(|&k| eta[k] > eta[k - 1] && eta[k] >= eta[k + 1] && eta[k] > 0.0)
        .map(|k| {
            let (a, b, c) = (eta[k - 1], eta[k], eta[k + 1]);
            let curvature = a - 2.0 * b + c;
            b - 0.125 * (c - a) * (c - a) / curvature
        })
        .collect()
}

/// ζ from the logarithmic decrement over the peaks of `eta` (one per
/// damped period): δ = ln(p₀ / p_k) / k, ζ = δ / √(4π² + δ²).
fn decrement_ratio(eta: &[f64]) -> f64 {
    let p = peaks(eta);
    assert!(p.len() >= 8, "{} peaks", p.len());
    let k = (p.len() - 1) as f64;
    let delta = (p[0] / p[p.len() - 1]).ln() / k;
    delta / (TAU * TAU + delta * delta).sqrt()
}

/// η(t) of mode `index` of `model` started alone at rest in its shape,
/// `periods` periods at `steps` steps per period, by Newmark average
/// acceleration (no numerical damping; its decay-rate error is of order
/// (ω dt)²/12, 1e-4 at 200 steps) or by RK4 at `dt`.
fn free_decay(
    model: &LinearModel,
    modes: &modal::Modes,
    index: usize,
    rk4: Option<f64>,
) -> Vec<f64> {
    let n = model.dof_count();
    let shape: Vec<f64> = (0..n).map(|i| modes.shapes[(i, index)]).collect();
    let mut m_phi = vec![0.0; n];
    shared_pattern_mul(
        model.pattern.symbolic(),
        &[(model.mass.val(), &shape)],
        &mut m_phi,
    );
    let mut state = State::at_rest(n);
    state
        .q
        .iter_mut()
        .zip(&shape)
        .for_each(|(q, s)| *q = 0.1 * s);
    let period = TAU / modes.modes[index].omega;
    let eta = |q: &[f64]| q.iter().zip(&m_phi).map(|(a, b)| a * b).sum::<f64>();
    let mut record = vec![eta(&state.q)];
    match rk4 {
        Some(dt) => {
            let mut scheme = Rk4::new(model.structure(), dt).unwrap();
            for _ in 0..(12.0 * period / dt).ceil() as usize {
                scheme.step(&mut state, &mut FreeVibration).unwrap();
                record.push(eta(&state.q));
            }
        }
        None => {
            let dt = period / 200.0;
            let params = NewmarkParams::AVERAGE_ACCELERATION;
            let mut scheme = Newmark::new(model.structure(), params, dt).unwrap();
            for _ in 0..12 * 200 {
                scheme.step(&mut state, &mut FreeVibration).unwrap();
                record.push(eta(&state.q));
            }
        }
    }
    record
}

/// Reference: the logarithmic decrement of classical damping (module
/// documentation). Goal: each of the lowest 10 modes of the three-span
/// section, started alone and integrated by Newmark (the run's default
/// scheme, Woodbury solve of the modal term), decays over 12 periods at the
/// case's ratio within 1 %; the first in-plane symmetric mode also by RK4.
#[test]
fn free_decay_of_each_of_the_lowest_ten_modes_gives_the_stated_ratio() {
    let (section, model, modes) = three_spans(DampingModel::Modal { modes: None });
    let zeta = section.damping_ratio;
    for (k, m) in modes.modes.iter().enumerate() {
        let measured = decrement_ratio(&free_decay(&model, &modes, k, None));
        eprintln!(
            "mode {} {:?} {:?}: ζ = {measured:.6}",
            m.index, m.family, m.symmetry
        );
        assert!(
            (measured / zeta - 1.0).abs() < 0.01,
            "mode {} ({:?} {:?}): decrement ζ = {measured}",
            m.index,
            m.family,
            m.symmetry
        );
    }
    let first = (modes.modes.iter())
        .position(|m| m.family == Family::InPlane && m.symmetry == Symmetry::Symmetric)
        .unwrap();
    let measured = decrement_ratio(&free_decay(&model, &modes, first, Some(2e-3)));
    assert!((measured / zeta - 1.0).abs() < 0.01, "RK4: ζ = {measured}");
}

/// The level 300 m iced Drake span of `tests/stability_support`, with
/// H = dC_L/dα + C_D = −2 + 1 = −1 at α = 0 and the case's ζ.
const ZETA: f64 = 0.005;
const H: f64 = -1.0;
/// kg/m, conductor and ice.
const MASS: f64 = 1.628 + 0.5;

/// Reference: Den Hartog's closed form (module documentation) with the
/// case's ζ, not the model's own. Goal: the FE stability onset of the first
/// in-plane mode within 1 % (the mean drag's swing of the span plane, a few
/// tenths of a degree, is the difference), and the scan's structural ratio
/// of that mode is the case's. Measured before the modal model: 40 % below.
#[test]
fn stability_onset_of_a_level_span_is_den_hartogs_with_the_cases_ratio() {
    let text = level_span(&sine_lift(1.0, -2.0), 60, ZETA, 0.0, 1.0);
    let section = Section::from_toml(&text, "test").unwrap();
    let analysis = Stability::prepare(section, 0.0, StabilityOptions::default()).unwrap();
    let speeds: Vec<f64> = (0..=20).map(|i| 0.25 * i as f64).collect();
    let scan = analysis.scan(&speeds).unwrap();
    let first = (scan.branches.iter())
        .find(|b| b.mode.family == Family::InPlane)
        .unwrap();
    assert!((first.structural_damping_ratio - ZETA).abs() < 1e-9);
    let closed = 4.0 * MASS * ZETA * first.mode.omega / (RHO * DIAMETER * -H);
    let fe = first.onset_speed.expect("the in-plane mode gallops");
    eprintln!("FE onset {fe} m/s, Den Hartog {closed} m/s");
    assert!(
        ((fe - closed) / closed).abs() < 0.01,
        "FE onset {fe} m/s, closed form {closed} m/s"
    );
}

/// Reference: σ = −ζω − ρ D U H / (4 m) (module documentation), ζ the
/// case's. Goal: a transient of the whole pipeline (`Transient`, Newmark,
/// the nonlinear quasi-steady load) at U = 5 m/s, started at 1 mm in the
/// first symmetric in-plane mode, grows at that rate within 2 % (the mean
/// drag's swing of 1.7° adds 2 C_D sin²φ to −H cos²φ: 0.3 %). Measured
/// before the modal model: 23 % above.
#[test]
fn a_transients_growth_rate_matches_the_linear_theory_with_the_cases_ratio() {
    let wind = 5.0;
    let text = level_span(&sine_lift(1.0, -2.0), 60, ZETA, wind, 120.0);
    let section = Section::from_toml(&text, "test").unwrap();
    let mut t = Transient::prepare(section).unwrap();
    let index = (t.modes.modes.iter())
        .position(|m| m.family == Family::InPlane && m.symmetry == Symmetry::Symmetric)
        .unwrap();
    t.solver.initial = InitialKind::Mode;
    t.solver.initial_mode = index;
    t.solver.initial_amplitude = 1e-3;
    let outcome = t.run(&mut Discard, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    let m = &outcome.monitors[0];
    let measured = orbit_metrics(&m.time, &m.horizontal, &m.vertical, 20)
        .unwrap()
        .growth_rate;
    let omega = t.modes.modes[index].omega;
    let predicted = -ZETA * omega - RHO * DIAMETER * wind * H / (4.0 * MASS);
    eprintln!("growth {measured} 1/s, predicted {predicted} 1/s");
    assert!(
        ((measured - predicted) / predicted).abs() < 0.02,
        "growth {measured} 1/s, predicted {predicted} 1/s"
    );
}

/// Goal: a bad `[damping]` key exits with code 2 and a message naming it
/// (`gallop modes`), before any solve; a count above the DOFs names
/// `damping.modes` too.
#[test]
fn bad_damping_keys_exit_2_naming_the_key() {
    let base = level_span(&sine_lift(1.0, -2.0), 4, ZETA, 0.0, 1.0);
    let dir = std::env::temp_dir().join(format!("gallop-damping-keys-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (extra, key) in [
        ("model = \"viscous\"\n", "damping.model"),
        ("modes = 0\n", "damping.modes"),
        ("modes = 40\n", "damping.modes"),
        ("anchors_hz = [0.1, 0.5]\n", "damping.anchors_hz"),
        ("model = \"rayleigh\"\n", "damping.anchors_hz"),
        (
            "model = \"rayleigh\"\nanchors_hz = [0.5, 0.1]\n",
            "damping.anchors_hz",
        ),
        (
            "model = \"rayleigh\"\nanchors_hz = [0.1, 0.5]\nmodes = 3\n",
            "damping.modes",
        ),
    ] {
        let text = base.replace("[damping]\n", &format!("[damping]\n{extra}"));
        let case = dir.join("case.toml");
        std::fs::write(&case, text).unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_gallop"))
            .args(["modes", case.to_str().unwrap(), "--count", "2"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra}: {err}");
        assert!(err.contains(key), "{extra}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
