//! The twist DOF of issue 21 in the structure (docs/torsion.md
//! "Structure", "Statics"), each against an independent reference written
//! here:
//!
//! - the torsional modes of a span with held ends: the string equation
//!   GJ ϑ″ = I ϑ̈ gives ω_n = (nπ/L₀) √(GJ/I) (L₀ the conductor's length,
//!   along which the twist lives);
//! - with eccentric ice hanging below the axis (ψ₀ = −90°), the sway y and
//!   the twist of one half-wave sin(nπx/l) are coupled by the first moment
//!   S = m_ice e: per length, M = [m S; S I], K = [H k²  0; 0  GJ k² + m_ice g e],
//!   k = nπ/l, H the iced span's static tension, a 2 × 2 generalised eigenproblem solved in closed form;
//! - the static twist under the ice's weight: the two-point problem
//!   GJ ϑ″ = m_ice g e cos(ψ₀ + ϑ), ϑ(0) = ϑ(L₀) = 0, by shooting (RK4 and
//!   bisection on ϑ′(0)).

use gallop::assemble::LinearModel;
use gallop::error::CaseError;
use gallop::mesh::Family;
use gallop::modal::{self, ModalOptions};
use gallop::model::Section;
use std::f64::consts::PI;

const G: f64 = 9.81;

/// A level span of `length` m between dead-ends, 1.6 kg/m, horizontal
/// tension `h`, with `extra` appended (torsion keys, an [ice] table).
fn span(length: f64, h: f64, torsion: &str, extra: &str) -> String {
    format!(
        "title = \"torsion\"\ngravity = {G}\n[conductor]\ndiameter = 0.03\nmass_per_length = 1.6\n\
         ea = 1.0e9\n{torsion}\n[[support]]\nx = 0.0\nz = 40.0\nkind = \"dead-end\"\n\
         [[support]]\nx = {length}\nz = 40.0\nkind = \"dead-end\"\n[tension]\nhorizontal = {h}\n\
         [mesh]\nelements_per_span = 200\n{extra}"
    )
}

fn section(text: &str) -> Section {
    Section::from_toml(text, "torsion case").expect("valid case")
}

fn modes(section: &Section, count: usize) -> (LinearModel, modal::Modes, f64) {
    let state = gallop::statics::solve(section).expect("statics");
    let l0 = state.spans[0].catenary.unstretched_length;
    let model = LinearModel::new(section, &state);
    let modes = modal::solve(&model, &ModalOptions::new(count)).expect("modes");
    (model, modes, l0)
}

#[test]
fn torsional_frequencies_of_a_span_with_held_ends() {
    let (gj, inertia): (f64, f64) = (100.0, 3.0e-4);
    let s = section(&span(
        300.0,
        28_000.0,
        &format!("torsional_stiffness = {gj}\npolar_inertia = {inertia}"),
        "",
    ));
    let (_, modes, l0) = modes(&s, 40);
    let torsional: Vec<f64> = (modes.modes.iter())
        .filter(|m| m.family == Family::Torsional)
        .map(|m| m.omega)
        .collect();
    assert!(torsional.len() >= 3, "{torsional:?}");
    for (n, omega) in torsional.iter().take(3).enumerate() {
        let exact = (n + 1) as f64 * PI / l0 * (gj / inertia).sqrt();
        assert!(
            (omega / exact - 1.0).abs() < 1e-3,
            "n = {}: {omega} against {exact}",
            n + 1
        );
    }
}

#[test]
fn eccentric_ice_couples_sway_and_twist_as_the_section_eigenproblem() {
    let (l, gj, ic, i_ice, m_ice, e) = (200.0, 10.0, 3.0e-4, 3.0e-3, 0.8, 0.005);
    let m = 1.6 + m_ice;
    // Bare sag/span 1/200: the span's length and the conductor's agree to
    // 1e-4.
    let s = section(&span(
        l,
        m * G * l * 200.0 / 8.0,
        &format!("torsional_stiffness = {gj}\npolar_inertia = {ic}"),
        &format!(
            "[ice]\nmass_per_length = {m_ice}\ndiameter = 0.06\npolar_inertia = {i_ice}\n\
             eccentricity = {e}\neccentricity_angle_deg = -90.0\n"
        ),
    ));
    let (model, modes, _) = modes(&s, 60);
    // The iced span's static tension (the case's is the bare reference's).
    let h = model.mesh.spans[0].horizontal;
    let (inertia, first_moment) = (ic + i_ice + m_ice * e * e, m_ice * e);
    for n in 1..=2 {
        let k = n as f64 * PI / l;
        let (k_sway, k_twist) = (h * k * k, gj * k * k + m_ice * G * e);
        // det(K − ω² M) = 0: a ω⁴ + b ω² + c = 0.
        let a = m * inertia - first_moment * first_moment;
        let b = -(m * k_twist + inertia * k_sway);
        let c = k_sway * k_twist;
        let root = (b * b - 4.0 * a * c).sqrt();
        let coupled = [(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)].map(f64::sqrt);
        let uncoupled = [(k_sway / m).sqrt(), (k_twist / inertia).sqrt()];
        for (omega, alone) in coupled.iter().zip(uncoupled) {
            // The coupling moves the frequencies by more than twice the
            // tolerance.
            assert!((omega / alone - 1.0).abs() > 0.01, "{omega} {alone}");
            let nearest = (modes.modes.iter())
                .filter(|mode| mode.family != Family::InPlane)
                .map(|mode| mode.omega)
                .min_by(|x, y| (x - omega).abs().total_cmp(&(y - omega).abs()))
                .expect("modes");
            assert!(
                (nearest / omega - 1.0).abs() < 5e-3,
                "n = {n}: FE {nearest} against the section's {omega}"
            );
        }
    }
}

/// ϑ at `points` + 1 equal steps of [0, l0] for ϑ″ = `curvature`(ϑ),
/// ϑ(0) = 0 and slope `s` (RK4).
fn shoot(curvature: &dyn Fn(f64) -> f64, l0: f64, slope: f64, points: usize) -> Vec<f64> {
    let steps = 50 * points;
    let h = l0 / steps as f64;
    let f = |y: [f64; 2]| [y[1], curvature(y[0])];
    let mut y = [0.0, slope];
    let mut out = vec![0.0];
    for step in 1..=steps {
        let k1 = f(y);
        let k2 = f([y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]]);
        let k3 = f([y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]]);
        let k4 = f([y[0] + h * k3[0], y[1] + h * k3[1]]);
        for i in 0..2 {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if step % 50 == 0 {
            out.push(y[0]);
        }
    }
    out
}

/// The two-point problem ϑ″ = `curvature`(ϑ), ϑ(0) = ϑ(L₀) = 0, by shooting
/// with bisection on ϑ′(0) (ϑ(L₀) increases with it), at `points` + 1
/// equal steps.
fn two_point(curvature: &dyn Fn(f64) -> f64, l0: f64, points: usize) -> Vec<f64> {
    let (mut lo, mut hi) = (-1.0, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if *shoot(curvature, l0, mid, points).last().unwrap() > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let reference = shoot(curvature, l0, 0.5 * (lo + hi), points);
    assert!(reference.last().unwrap().abs() < 1e-10);
    reference
}

fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn static_twist_under_eccentric_ice_solves_the_nonlinear_two_point_problem() {
    let (gj, m_ice, e, psi0_deg) = (800.0, 0.8, 0.02, 0.0);
    let s = section(&span(
        200.0,
        20_000.0,
        &format!("torsional_stiffness = {gj}"),
        &format!(
            "[ice]\nmass_per_length = {m_ice}\ndiameter = 0.06\neccentricity = {e}\n\
             eccentricity_angle_deg = {psi0_deg}\n"
        ),
    ));
    let state = gallop::statics::solve(&s).expect("statics");
    let l0 = state.spans[0].catenary.unstretched_length;
    let ne = s.elements_per_span;
    let (q, psi0) = (m_ice * G * e / gj, f64::to_radians(psi0_deg));
    let reference = two_point(&|t| q * (psi0 + t).cos(), l0, ne);
    let worst = largest_difference(&state.twist, &reference);
    assert!(
        worst < 1e-4,
        "static twist off the shooting solution by {worst} rad"
    );
    // The linear estimate ϑ = q cos ψ₀ x (x − L₀)/2 at mid-span is off by
    // more than 20 %: the nonlinearity matters.
    let mid = reference[ne / 2];
    let linear = -q * psi0.cos() * l0 * l0 / 8.0;
    assert!(
        mid < 0.0 && (linear / mid - 1.0) > 0.2,
        "{linear} against {mid}"
    );
}

/// C_M(α) of the moment table below, piecewise linear between its knots
/// (degrees), periodic over 360°: written here, not read from gallop.
fn moment_coefficient(alpha: f64) -> f64 {
    let knots = [
        (0.0, 0.05),
        (30.0, 0.25),
        (60.0, 0.10),
        (90.0, 0.0),
        (360.0, 0.05),
    ];
    let a = alpha.to_degrees().rem_euclid(360.0);
    let i = knots
        .iter()
        .rposition(|k| k.0 <= a)
        .unwrap()
        .min(knots.len() - 2);
    let ((x0, y0), (x1, y1)) = (knots[i], knots[i + 1]);
    y0 + (y1 - y0) * (a - x0) / (x1 - x0)
}

/// The moment table of [`moment_coefficient`] as case keys, drag only.
const MOMENT_TABLE: &str = "[aero]\nangle_deg = [0.0, 30.0, 60.0, 90.0]\ncd = 1.0\ncl = 0.0\n\
    cm = [0.05, 0.25, 0.10, 0.0]\ninterpolation = \"linear\"\n";

/// The static twist with the mean aerodynamic moment: the two-point problem
/// GJ ϑ″ = m_ice g e cos(ψ₀ + ϑ) + ½ρU²D² C_M(θ + β − ϑ) (docs/torsion.md
/// "Statics": M_x = −½ρU²D²C_M acts on the twist, a positive C_M drives ϑ
/// negative), ϑ(0) = ϑ(L₀) = 0, by shooting with the table's C_M written
/// in the test. The twist crosses the table's 30° knot, and the moment is
/// more than 20 % of it.
#[test]
fn static_twist_with_the_mean_aerodynamic_moment_solves_the_two_point_problem() {
    let (gj, m_ice, e, psi0_deg, d) = (800.0, 0.8, 0.01, 0.0, 0.06);
    let (speed, incidence_deg, theta_deg, rho) = (10.0, 4.0, 6.0, 1.25);
    let ice = format!(
        "[ice]\nmass_per_length = {m_ice}\ndiameter = {d}\neccentricity = {e}\n\
         eccentricity_angle_deg = {psi0_deg}\nangle_deg = {theta_deg}\n"
    );
    let wind =
        format!("[wind]\nspeed = {speed}\nincidence_deg = {incidence_deg}\nair_density = {rho}\n");
    let gj_key = format!("torsional_stiffness = {gj}");
    let s = section(&span(
        200.0,
        20_000.0,
        &gj_key,
        &format!("{ice}{MOMENT_TABLE}{wind}"),
    ));
    let state = gallop::statics::solve(&s).expect("statics");
    let l0 = state.spans[0].catenary.unstretched_length;
    let ne = s.elements_per_span;
    let (ice_torque, pressure) = (m_ice * G * e, 0.5 * rho * speed * speed * d * d);
    let (psi0, alpha0) = (
        f64::to_radians(psi0_deg),
        f64::to_radians(theta_deg + incidence_deg),
    );
    let curvature =
        |t: f64| (ice_torque * (psi0 + t).cos() + pressure * moment_coefficient(alpha0 - t)) / gj;
    let reference = two_point(&curvature, l0, ne);
    let worst = largest_difference(&state.twist, &reference);
    assert!(
        worst < 1e-4,
        "static twist off the shooting solution by {worst} rad"
    );
    let mid = reference[ne / 2];
    assert!(
        (alpha0 - mid).to_degrees() > 30.0,
        "the twist reaches the knot"
    );
    let ice_only = two_point(&|t| ice_torque * (psi0 + t).cos() / gj, l0, ne)[ne / 2];
    eprintln!("mid-span twist {mid} rad, {ice_only} rad without the moment; FE off by {worst} rad");
    assert!(
        ((mid - ice_only) / mid).abs() > 0.2,
        "the moment moves the twist by less than 20 %: {mid} vs {ice_only} rad"
    );
}

/// The span's catenary load with the twist: drag and lift at the span-mean
/// static angle of attack θ + β − ϑ̄ (docs/torsion.md "Statics"), in a
/// horizontal wind F_y = ½ρU²D C_D, F_z = ½ρU²D C_L(ᾱ), with C_L
/// piecewise linear between its knots as written here.
#[test]
fn the_span_load_takes_the_lift_at_the_mean_twisted_angle() {
    let (speed, rho, d, m_ice) = (10.0, 1.25, 0.06, 0.8);
    let cl = |alpha_deg: f64| -0.5 + alpha_deg / 60.0; // between the 0° and 60° knots
    let case = |torsion: &str| {
        let extra = format!(
            "[ice]\nmass_per_length = {m_ice}\ndiameter = {d}\nangle_deg = 20.0\n\
             [aero]\nangle_deg = [0.0, 60.0, 180.0]\ncd = 1.1\ncl = [-0.5, 0.5, 0.0]\n\
             cm = [0.2, 0.2, 0.0]\ninterpolation = \"linear\"\n\
             [wind]\nspeed = {speed}\nair_density = {rho}\n"
        );
        section(&span(200.0, 20_000.0, torsion, &extra))
    };
    let twisted = case("torsional_stiffness = 800.0");
    let state = gallop::statics::solve(&twisted).expect("statics");
    let t = &state.twist;
    let ne = twisted.elements_per_span;
    let mean = (t[1..ne].iter().sum::<f64>() + 0.5 * (t[0] + t[ne])) / ne as f64;
    assert!(mean < -0.1, "C_M > 0 twists the section negative: {mean}");
    let q = 0.5 * rho * speed * speed * d;
    let weight = (1.6 + m_ice) * G;
    let alpha_deg = 20.0 - mean.to_degrees();
    let expected = [q * 1.1, q * cl(alpha_deg) - weight];
    let load = state.spans[0].load;
    for (a, b) in load.iter().zip(expected) {
        assert!((a - b).abs() < 1e-9 * b.abs(), "{load:?} vs {expected:?}");
    }
    // Without torsion the lift is that of θ.
    let load = gallop::statics::solve(&case("")).expect("statics").spans[0].load;
    assert!((load[1] - (q * cl(20.0) - weight)).abs() < 1e-9 * weight);
}

/// `[damping] torsion_ratio` in the modal damping model: every one of the
/// damped modes has the ratio φᵀCφ / (2ω φᵀMφ) of its family (classical
/// damping, Caughey & O'Kelly 1965: C φ_j = 2ζ_j ω_j M φ_j), the torsional
/// ones `torsion_ratio`, the others `ratio`; without the key the torsional
/// modes take `ratio`.
#[test]
fn torsion_ratio_damps_the_torsional_modes_and_ratio_the_others() {
    let torsion = "torsional_stiffness = 100.0\npolar_inertia = 3.0e-4";
    for (key, expected) in [("torsion_ratio = 0.02\n", 0.02), ("", 0.005)] {
        let s = section(&span(
            300.0,
            28_000.0,
            torsion,
            &format!("[damping]\nratio = 0.005\n{key}"),
        ));
        let state = gallop::statics::solve(&s).expect("statics");
        let model = LinearModel::new(&s, &state);
        let (modes, damping) = modal::with_damping(&model, &s, 20, 20).expect("modes");
        let mut families = [0; 3];
        for (k, m) in modes.modes.iter().enumerate().take(20) {
            let zeta = damping.ratio_of(&model, modes.shapes.col(k), m.omega);
            let want = if m.family == Family::Torsional {
                expected
            } else {
                0.005
            };
            assert!(
                (zeta / want - 1.0).abs() < 1e-9,
                "mode {} ({:?}): {zeta} vs {want}",
                m.index,
                m.family
            );
            families[m.family.index()] += 1;
        }
        assert!(families[2] >= 2 && families[0] >= 2, "{families:?}");
    }
}

#[test]
fn the_translational_modes_are_unchanged_by_an_uncoupled_twist() {
    // No eccentricity: the twist decouples, and the 2-DOF families keep
    // their frequencies (to the eigensolver's precision).
    let bare = section(&span(300.0, 28_000.0, "", ""));
    let with = section(&span(300.0, 28_000.0, "torsional_stiffness = 100.0", ""));
    let (_, a, _) = modes(&bare, 12);
    let (_, b, _) = modes(&with, 20);
    let translational: Vec<f64> = (b.modes.iter())
        .filter(|m| m.family != Family::Torsional)
        .map(|m| m.omega)
        .take(12)
        .collect();
    for (x, y) in a.modes.iter().map(|m| m.omega).zip(&translational) {
        assert!((x / y - 1.0).abs() < 1e-9, "{x} {y}");
    }
}

fn refused(text: &str) -> String {
    match Section::from_toml(text, "case") {
        Err(CaseError::Invalid { key, reason, .. }) => format!("{key}: {reason}"),
        other => panic!("accepted or another error: {other:?}"),
    }
}

#[test]
fn torsion_keys_are_validated_and_name_the_key() {
    let ice = "[ice]\nmass_per_length = 0.5\ndiameter = 0.05\n";
    let without = refused(&span(300.0, 2e4, "polar_inertia = 1e-3", ""));
    assert!(
        without.starts_with("conductor.polar_inertia") && without.contains("torsional_stiffness"),
        "{without}"
    );
    let eccentric = refused(&span(
        300.0,
        2e4,
        "",
        &format!("{ice}eccentricity = 0.01\n"),
    ));
    assert!(eccentric.starts_with("ice.eccentricity:"), "{eccentric}");
    let gj = "torsional_stiffness = 100.0";
    for (torsion, extra, key) in [
        (
            "torsional_stiffness = 0.0",
            String::new(),
            "conductor.torsional_stiffness",
        ),
        (
            "torsional_stiffness = 1.0\npolar_inertia = -1.0",
            String::new(),
            "conductor.polar_inertia",
        ),
        (
            gj,
            format!("{ice}eccentricity = 0.05\n"),
            "ice.eccentricity",
        ),
        (
            gj,
            format!("{ice}eccentricity = -0.01\n"),
            "ice.eccentricity",
        ),
        (
            gj,
            format!("{ice}polar_inertia = -1.0\n"),
            "ice.polar_inertia",
        ),
        (
            gj,
            "[damping]\ntorsion_ratio = 1.0\n".into(),
            "damping.torsion_ratio",
        ),
        (
            gj,
            "[damping]\nmodel = \"rayleigh\"\nanchors_hz = [0.2, 2.0]\ntorsion_ratio = 0.01\n"
                .into(),
            "damping.torsion_ratio",
        ),
    ] {
        let message = refused(&span(300.0, 2e4, torsion, &extra));
        assert!(message.starts_with(key), "{key}: {message}");
    }
    // `twist` at a dead-end, and a bad name at a clamp.
    let dead_end = span(300.0, 2e4, gj, "").replacen(
        "kind = \"dead-end\"",
        "kind = \"dead-end\"\ntwist = \"fixed\"",
        1,
    );
    assert!(refused(&dead_end).starts_with("support[1].twist"));
}

/// The in-plane displacement (m) of every span's middle node after `steps`
/// RK4 steps of the shipped three-span section in its 15 m/s wind.
/// `damped`: with the case's structural damping (else none); `twist_limit`
/// (rad) bounds the twist at the end.
fn three_span_response(torsion: bool, damped: bool, steps: usize, twist_limit: f64) -> Vec<f64> {
    let path = "meshes/three-span-section.toml";
    let mut text = std::fs::read_to_string(path).expect("shipped case");
    if torsion {
        text = text.replacen(
            "[conductor]\n",
            "[conductor]\ntorsional_stiffness = 100.0\n",
            1,
        );
    }
    text = text.replace("scheme = \"newmark\"", "scheme = \"rk4\"");
    text = text.replace("dt = 0.02 ", "dt = 0.004 ");
    if !damped {
        text = text.replace("ratio = 0.005 ", "ratio = 0.0 ");
    }
    let s = Section::from_toml(&text, path).expect("valid case");
    assert_eq!(s.torsion.is_some(), torsion);
    let mut run = gallop::transient::Transient::prepare(s).expect("prepared");
    let n = run.model.dof_count();
    let mut rk4 = gallop::integrate::rk4::Rk4::new(run.model.structure(), 0.004).expect("RK4");
    let mut state = gallop::integrate::State::at_rest(n);
    state.q = run.initial_displacement();
    for _ in 0..steps {
        rk4.step(&mut state, &mut run.loads).expect("finite");
    }
    let mesh = &run.model.mesh;
    let twist = (0..n).filter(|&i| mesh.dofs.kind(i) == gallop::mesh::DofKind::Twist);
    let largest = twist.map(|i| state.q[i].abs()).fold(0.0, f64::max);
    assert!(largest <= twist_limit, "twist of {largest} rad");
    (mesh.spans.iter())
        .map(|span| {
            let mid = (span.nodes.start + span.nodes.end) / 2;
            let d = mesh
                .dofs
                .dof(mid, gallop::mesh::DofKind::InPlane)
                .expect("interior");
            state.q[d]
        })
        .collect()
}

#[test]
fn a_windy_transient_with_an_uncoupled_twist_keeps_the_translational_response() {
    // Clamps with a twist DOF in wind (a lone twist row among a clamp's
    // rows once made the packed product read the wrong entries and the run
    // diverge): without eccentricity the twist is uncoupled and the
    // mid-spans move as in the 2-DOF model.
    let steps = 500;
    // Undamped (the modal damping of the lowest modes would differ: the
    // twist takes some of them), nothing excites the uncoupled twist.
    let (a, b) = (
        three_span_response(false, false, steps, 0.0),
        three_span_response(true, false, steps, 1e-12),
    );
    for (x, y) in a.iter().zip(&b) {
        assert!(
            x.abs() > 1e-3 && (x - y).abs() < 1e-9 * x.abs().max(1e-3),
            "{a:?} {b:?}"
        );
    }
    // Damped, the modal term touches the twist slightly; it stays small.
    three_span_response(true, true, steps, 1e-3);
}
