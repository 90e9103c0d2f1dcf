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

/// ϑ at `points` + 1 equal steps of [0, l0] for GJ ϑ″ = q cos(ψ₀ + ϑ),
/// ϑ(0) = 0 and slope `s` (RK4).
fn shoot(q_over_gj: f64, psi0: f64, l0: f64, slope: f64, points: usize) -> Vec<f64> {
    let steps = 50 * points;
    let h = l0 / steps as f64;
    let f = |y: [f64; 2]| [y[1], q_over_gj * (psi0 + y[0]).cos()];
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
    // Bisection on ϑ′(0): ϑ(L₀) increases with it.
    let (mut lo, mut hi) = (-1.0, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if *shoot(q, psi0, l0, mid, ne).last().unwrap() > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let reference = shoot(q, psi0, l0, 0.5 * (lo + hi), ne);
    assert!(reference.last().unwrap().abs() < 1e-10);
    let worst = (state.twist.iter().zip(&reference))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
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
            "[damping]\ntorsion_ratio = 0.01\n".into(),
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
