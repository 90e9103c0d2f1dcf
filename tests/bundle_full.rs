//! A bundle as its subconductors (`[conductor] bundle.model =
//! "subconductors"`, issue 24, docs/bundles.md § The two formulations):
//! n subconductor chains joined by rigid spacer frames, against the
//! equivalent bundle and the bundle's torsional string.
//!
//! Reference (written here, as in tests/bundles.rs): n subconductors of
//! mass m_s, polar inertia I_s, torsional stiffness GJ_s and tension T_s on
//! a circle of radius r, held by rigid spacers. A twist ϑ(x) of the bundle
//! moves subconductor i by r ϑ along the circle and tilts it by r ϑ′ against
//! its tension (Nigol & Buchan, IEEE Trans. PAS-100(2), 1981):
//!
//!   n (GJ_s + T_s r²) ϑ″ = n (I_s + m_s r²) ϑ̈,
//!
//! so between dead-ends ω_k = (kπ/L₀) √((GJ_s + T_s r²)/(I_s + m_s r²)).
//! The model's spacers clamp each subconductor's twist to the frame's only
//! at the spacers: between them a subconductor's own GJ_s twist is free, so
//! the GJ_s term is exact only with close spacers; T_s r² acts all along
//! (the subconductors' translations carry the bundle's turn between
//! spacers). The bundle's sway and plunge move every subconductor alike:
//! they are one subconductor's modes exactly (the frames carry no load).
//!
//! Sketch: one level 300 m span between dead-ends, subconductor 1.6 kg/m at
//! sag/span 1/100, GJ_s = 100 N·m², I_s = 2.7e-4 kg·m²/m, spacing 0.45 m
//! (twin r = 0.225 m, quad r = 0.318 m), 200 elements, spacers every 50 m
//! unless a test says otherwise.

mod modal_support;

use gallop::assemble::LinearModel;
use gallop::error::CaseError;
use gallop::mesh::{DofKind, Family, Mesh};
use gallop::modal::{self, ModalOptions, Modes};
use gallop::model::line::Line;
use gallop::model::Section;
use gallop::statics;
use modal_support::{level_case, G};
use std::f64::consts::PI;

const SPAN: f64 = 300.0;
/// kg/m, one subconductor.
const MASS: f64 = 1.6;
/// N, one subconductor's horizontal tension: sag/span = 1/100.
const TENSION: f64 = MASS * G * SPAN * 100.0 / 8.0;
/// N·m²/rad and kg·m²/m, one subconductor.
const GJ: f64 = 100.0;
const INERTIA: f64 = 2.7e-4;
/// m between neighbouring subconductors.
const SPACING: f64 = 0.45;
const ORIENTATION_DEG: f64 = 45.0;
const ELEMENTS: usize = 200;

fn radius(count: usize) -> f64 {
    SPACING / (2.0 * (PI / count as f64).sin())
}

/// The span's case: a bundle of `count` in formulation `model`, with
/// `extra` appended (spacer tables).
fn case(count: usize, orientation_deg: f64, model: &str, extra: &str) -> String {
    let bundle = format!(
        "torsional_stiffness = {GJ}\npolar_inertia = {INERTIA}\nbundle = {{ count = {count}, \
         spacing = {SPACING}, orientation_deg = {orientation_deg}, model = \"{model}\" }}\n\
         [tension]"
    );
    level_case(&[SPAN], (0.0, 0.0), MASS, 3e7, TENSION, ELEMENTS).replacen("[tension]", &bundle, 1)
        + extra
}

fn spaced(every: f64) -> String {
    format!("[spacers]\nevery = {every}\n")
}

/// The equivalent bundle's lowest `count` modes.
fn equivalent(count: usize, orientation_deg: f64, modes: usize) -> Modes {
    let text = case(count, orientation_deg, "equivalent", "");
    let section = Section::from_toml(&text, "equivalent").unwrap();
    let state = statics::solve(&section).expect("statics");
    let model = LinearModel::new(&section, &state);
    modal::solve(&model, &ModalOptions::new(modes)).expect("modes")
}

/// The subconductor model of `text`: its model, lowest `count` modes and
/// a subconductor's unstretched length L₀ (m).
fn subconductors(text: &str, count: usize) -> (LinearModel, Modes, f64) {
    let line = Line::from_toml(text, "subconductors").expect("valid case");
    assert_eq!(
        line.bundle.as_ref().map(|b| b.count),
        Some(line.wires.len())
    );
    let states: Vec<_> = (line.wires.iter())
        .map(|w| statics::solve(&w.section).expect("statics"))
        .collect();
    let model = LinearModel::of_mesh(Mesh::of_line_case(&line, &states).expect("a line"));
    let modes = modal::solve(&model, &ModalOptions::new(count)).expect("modes");
    (model, modes, states[0].spans[0].catenary.unstretched_length)
}

/// How a mode of the subconductor model moves the bundle, summed over the
/// span's nodes: the common in-plane and out-of-plane motion, the bundle's
/// turn (the mean tangential translation r Θ), and the rest (the
/// subconductors against each other beyond a rigid section).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Motion {
    Plunge,
    Sway,
    Twist,
    Other,
}

fn motion(mesh: &Mesh, shape: faer::ColRef<'_, f64>, count: usize, orientation_deg: f64) -> Motion {
    let x = |node: usize, kind: DofKind| mesh.dofs.dof(node, kind).map_or(0.0, |d| shape[d]);
    let mut energy = [0.0; 4];
    for k in mesh.lines[0].nodes.clone() {
        let (mut plunge, mut sway, mut turn) = (0.0, 0.0, 0.0);
        let moves: Vec<(f64, f64, f64)> = (0..count)
            .map(|s| {
                let node = mesh.lines[s].nodes.start + k;
                let c = orientation_deg.to_radians() + 2.0 * PI * s as f64 / count as f64;
                let (v, w) = (x(node, DofKind::InPlane), x(node, DofKind::OutOfPlane));
                // (y, z) ≈ (w, v) on a level span; the turn's direction at c.
                (v, w, -c.sin() * w + c.cos() * v)
            })
            .collect();
        for &(v, w, t) in &moves {
            plunge += v / count as f64;
            sway += w / count as f64;
            turn += t / count as f64;
        }
        let rest: f64 = (0..count)
            .map(|s| {
                let c = orientation_deg.to_radians() + 2.0 * PI * s as f64 / count as f64;
                let (v, w, _) = moves[s];
                let dv = v - plunge - turn * c.cos();
                let dw = w - sway + turn * c.sin();
                dv * dv + dw * dw
            })
            .sum();
        let n = count as f64;
        for (e, add) in
            energy
                .iter_mut()
                .zip([n * plunge * plunge, n * sway * sway, n * turn * turn, rest])
        {
            *e += add;
        }
    }
    let largest = (0..4)
        .max_by(|&a, &b| energy[a].total_cmp(&energy[b]))
        .unwrap();
    [Motion::Plunge, Motion::Sway, Motion::Twist, Motion::Other][largest]
}

/// One subconductor alone (the case without its bundle): its lowest
/// out-of-plane and in-plane frequencies (rad/s), in order.
fn one_subconductor() -> (Vec<f64>, Vec<f64>) {
    let single = case(2, 0.0, "equivalent", "").replace(
        &format!(
            "bundle = {{ count = 2, spacing = {SPACING}, orientation_deg = 0, \
             model = \"equivalent\" }}\n"
        ),
        "",
    );
    let section = Section::from_toml(&single, "single").unwrap();
    assert!(section.bundle.is_none());
    let state = statics::solve(&section).unwrap();
    let modes = modal::solve(&LinearModel::new(&section, &state), &ModalOptions::new(12)).unwrap();
    let of = |family: Family| -> Vec<f64> {
        (modes.modes.iter())
            .filter(|m| m.family == family)
            .map(|m| m.omega)
            .collect()
    };
    (of(Family::OutOfPlane), of(Family::InPlane))
}

/// The estimate of the k-th bundle twist of the subconductor model: each
/// subconductor moves r Θ along its circle, cos² c_s of it in its sagging
/// span's plane, where its own stretch stiffens the symmetric modes
/// (Irvine): with p the mean cos² c_s,
///
///   ω_k² = [((1 − p) ω_w,k² + p ω_v,k²) m_s r² + GJ_s (kπ/L₀)²] / (m_s r² + I_s),
///
/// ω_w,k, ω_v,k one subconductor's k-th out-of-plane and in-plane
/// frequencies. At p = 0 (a vertical twin) it is the string equation of the
/// reference; the equivalent model has p = 0 whatever the orientation.
fn twist_estimate(k: usize, count: usize, orientation_deg: f64, l0: f64) -> f64 {
    let (sway, plunge) = one_subconductor();
    let r = radius(count);
    let p = (0..count)
        .map(|s| {
            (orientation_deg.to_radians() + 2.0 * PI * s as f64 / count as f64)
                .cos()
                .powi(2)
        })
        .sum::<f64>()
        / count as f64;
    let mr2 = MASS * r * r;
    let wave = (k + 1) as f64 * PI / l0;
    let translation = (1.0 - p) * sway[k].powi(2) + p * plunge[k].powi(2);
    ((translation * mr2 + GJ * wave * wave) / (mr2 + INERTIA)).sqrt()
}

/// A vertical twin (orientation 90°: a turn moves its subconductors across
/// the wind, out of their spans' planes), spacers every 50 m: the lowest 10
/// frequencies of the two formulations agree within 1 % (issue 24's
/// validation), mode for mode in ascending order (measured: the sway and
/// plunge modes within 3e-9, the twists 1.2e-3 to 3.5e-3 lower in the
/// subconductor model, whose subconductors twist on their own GJ_s between
/// spacers).
#[test]
fn a_vertical_twin_matches_the_equivalent_bundle() {
    let reference = equivalent(2, 90.0, 10);
    let (_, full, _) = subconductors(&case(2, 90.0, "subconductors", &spaced(50.0)), 10);
    for (k, (a, b)) in full.modes.iter().zip(&reference.modes).enumerate() {
        let gap = a.omega / b.omega - 1.0;
        eprintln!(
            "vertical twin: mode {} {} {} {gap:e}",
            k + 1,
            a.omega,
            b.omega
        );
        assert!(gap.abs() < 1e-2, "mode {}: {a:?} against {b:?}", k + 1);
    }
}

/// The bundle's twist in the subconductor model against [`twist_estimate`]
/// within 0.5 % for the vertical twin (the string equation n (GJ_s + T_s
/// r²) over n (I_s + m_s r²)), a horizontal twin (p = 1) and the quad at
/// 45° (p = ½), spacers every 25 m (measured: within 6.2e-4, the first
/// twists within 7e-5). The equivalent model misses the stretch: its first
/// (symmetric) twist is 12.0 % (horizontal twin) and 6.2 % (quad) below the
/// subconductor model's, 0.10 % above it for the vertical twin; its
/// antisymmetric twists agree within 1 % (measured: 0.11 % to 0.12 %).
#[test]
fn subconductor_twist_follows_tension_radius_and_stretch() {
    for (count, orientation) in [(2, 90.0), (2, 0.0), (4, 45.0)] {
        let (model, full, l0) = subconductors(
            &case(count, orientation, "subconductors", &spaced(25.0)),
            14,
        );
        let twists: Vec<f64> = (full.modes.iter().enumerate())
            .filter(|(k, _)| {
                motion(&model.mesh, full.shapes.col(*k), count, orientation) == Motion::Twist
            })
            .map(|(_, m)| m.omega)
            .take(3)
            .collect();
        assert_eq!(twists.len(), 3, "{count} at {orientation}: {twists:?}");
        let reference = equivalent(count, orientation, 14);
        let chain: Vec<f64> = (reference.modes.iter())
            .filter(|m| m.family == Family::Torsional)
            .map(|m| m.omega)
            .collect();
        for (k, omega) in twists.iter().enumerate() {
            let estimate = twist_estimate(k, count, orientation, l0);
            eprintln!(
                "{count} at {orientation}: twist {} full {omega} estimate {estimate} ({:e}) equivalent {} ({:e})",
                k + 1,
                omega / estimate - 1.0,
                chain[k],
                omega / chain[k] - 1.0
            );
            assert!(
                (omega / estimate - 1.0).abs() < 5e-3,
                "{count} at {orientation}: twist {}: {omega} against {estimate}",
                k + 1
            );
            if k % 2 == 1 {
                assert!(
                    (omega / chain[k] - 1.0).abs() < 1e-2,
                    "{omega} {}",
                    chain[k]
                );
            }
        }
    }
}

/// Sway and plunge move the subconductors alike, so the rigid frames carry
/// nothing: those modes are one subconductor's, to 1e-7 (measured: 4e-9
/// for the twin, 2.6e-8 for the quad: the eigensolver's round-off on the
/// frames' penalty, 10⁶ times the cable's T/l).
#[test]
fn the_bundle_sways_and_plunges_as_one_subconductor() {
    let (sway, plunge) = one_subconductor();
    for count in [2, 4] {
        let (model, full, _) = subconductors(
            &case(count, ORIENTATION_DEG, "subconductors", &spaced(50.0)),
            12,
        );
        let of = |want: Motion| -> Vec<f64> {
            (full.modes.iter().enumerate())
                .filter(|(k, _)| {
                    motion(&model.mesh, full.shapes.col(*k), count, ORIENTATION_DEG) == want
                })
                .map(|(_, m)| m.omega)
                .collect()
        };
        for (want, alone) in [(Motion::Sway, &sway), (Motion::Plunge, &plunge)] {
            let got = of(want);
            assert!(got.len() >= 2, "{count}: {want:?} {got:?}");
            for (a, b) in got.iter().zip(alone.iter()) {
                eprintln!("{count}: {want:?} {a} {b} {:e}", a / b - 1.0);
                assert!((a / b - 1.0).abs() < 1e-7, "{count}: {a} against {b}");
            }
        }
    }
}

fn key(text: &str) -> String {
    let found = match Line::from_toml(text, "bundle case") {
        Err(e) => e,
        Ok(_) => match Section::from_toml(text, "bundle case") {
            Err(e) => e,
            Ok(_) => panic!("accepted: {text}"),
        },
    };
    match found {
        CaseError::Invalid { key, .. } | CaseError::Parse { key: Some(key), .. } => key,
        other => panic!("expected a key error, got {other:?}"),
    }
}

#[test]
fn bad_subconductor_keys_are_named() {
    let sub = |extra: &str| case(2, ORIENTATION_DEG, "subconductors", extra);
    assert_eq!(key(&case(2, 0.0, "strands", "")), "conductor.bundle.model");
    assert_eq!(key(&sub("")), "spacers");
    assert_eq!(key(&sub(&spaced(-5.0))), "spacers.every");
    assert_eq!(
        key(&sub("[spacers]\nevery = 50.0\nmass = -1.0\n")),
        "spacers.mass"
    );
    let spacer = |body: &str| sub(&format!("[[spacer]]\n{body}\n"));
    assert_eq!(key(&spacer("span = 2\nposition = 0.5")), "spacer[1].span");
    assert_eq!(
        key(&spacer("span = 1\nposition = 1.0")),
        "spacer[1].position"
    );
    assert_eq!(
        key(&spacer("span = 1\nposition = 0.5\nmass = -2.0")),
        "spacer[1].mass"
    );
    let pendulum =
        "[[pendulum]]\nspan = 1\nposition = 0.5\nmass = 2.0\narm = 0.2\nangle_deg = -90.0\n";
    assert_eq!(key(&sub(&(spaced(50.0) + pendulum))), "pendulum");
    // Wind is read since the statics hold the subconductors by the
    // spacers (§ Statics in wind).
    let wind = "[wind]\nspeed = 10.0\n";
    assert!(Line::from_toml(&sub(&(spaced(50.0) + wind)), "bundle case").is_ok());
    // The single-section commands refuse the subconductor model.
    match Section::from_toml(&sub(&spaced(50.0)), "bundle case") {
        Err(CaseError::Invalid { key, .. }) => assert_eq!(key, "conductor.bundle.model"),
        other => panic!("{other:?}"),
    }
    // The equivalent model takes massless spacers, refuses their mass, and
    // spacers need a bundle.
    let eq = |extra: &str| case(2, ORIENTATION_DEG, "equivalent", extra);
    assert!(Section::from_toml(&eq(&spaced(50.0)), "eq").is_ok());
    assert_eq!(
        key(&eq("[spacers]\nevery = 50.0\nmass = 8.0\n")),
        "spacers.mass"
    );
    let single = level_case(&[SPAN], (0.0, 0.0), MASS, 3e7, TENSION, 20) + &spaced(50.0);
    assert_eq!(key(&single), "spacers");
    // A suspension tower is refused in the subconductor model.
    let towers = level_case(&[SPAN, SPAN], (2.0, 20.0), MASS, 3e7, TENSION, 20).replacen(
        "[tension]",
        &format!(
            "torsional_stiffness = {GJ}\nbundle = {{ count = 2, spacing = {SPACING}, \
             model = \"subconductors\" }}\n[tension]"
        ),
        1,
    ) + &spaced(50.0);
    assert_eq!(key(&towers), "support[2].kind");
}

/// `gallop modes --json` on a quad as subconductors: a wire per
/// subconductor with its share of each mode (a bundle's sway moves the
/// four alike: ¼ each, to 1e-6), the bundle's turn labelled torsional
/// (`mesh::bundle_turn`), `gallop stability` reads it, and the
/// single-section commands refuse the case naming the key, with exit 2.
#[test]
fn gallop_modes_reads_the_subconductor_model() {
    let dir = std::env::temp_dir().join(format!("gallop-bundle-full-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("quad.toml");
    let text = case(
        4,
        ORIENTATION_DEG,
        "subconductors",
        "[spacers]\nevery = 50.0\nmass = 8.0\n",
    )
    .replace("elements_per_span = 200", "elements_per_span = 60");
    std::fs::write(&path, text).unwrap();
    let gallop = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_gallop"))
            .args(args)
            .arg(&path)
            .output()
            .unwrap()
    };
    let out = gallop(&["modes", "--count", "4", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let modes = report["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 4);
    let first = modes[0]["participation"].as_array().unwrap();
    assert_eq!(first.len(), 4);
    for share in first {
        assert!((share.as_f64().unwrap() - 0.25).abs() < 1e-6, "{first:?}");
    }
    // The bundle's turn is labelled its twist (the subconductors' shares
    // alike there too): one of the lowest four, the second.
    let families: Vec<&str> = modes
        .iter()
        .map(|m| m["family"].as_str().unwrap())
        .collect();
    assert_eq!(
        families.iter().filter(|f| **f == "torsional").count(),
        1,
        "{families:?}"
    );
    assert_eq!(families[1], "torsional", "{families:?}");
    // `gallop stability` reads the model (here it asks for the missing
    // wind and tables); `ellipses` refuses it.
    let out = gallop(&["stability", "--wind", "1:2:1"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("a stability scan needs") && !stderr.contains("conductor.bundle.model"),
        "{stderr}"
    );
    let out = gallop(&["ellipses"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("conductor.bundle.model"), "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A vertical twin of the shipped quad's subconductor (LGJ-400/50: 27.6 mm,
/// 1.511 kg/m, GJ_s = 101 N·m², 25 kN) on one level 300 m span between
/// dead-ends, spacers every 50 m, in the `model` formulation, with the
/// `[aero]` keys `aero` and the wind `speed` (m/s).
fn twin_in_wind(model: &str, aero: &str, speed: f64, elements: usize) -> String {
    let spacers = if model == "subconductors" {
        "[spacers]\nevery = 50.0\n"
    } else {
        ""
    };
    format!(
        "title = \"vertical twin in wind\"\n[conductor]\ndiameter = 0.0276\n\
         mass_per_length = 1.511\nea = 3.16085e7\ntorsional_stiffness = 101.0\n\
         bundle = {{ count = 2, spacing = 0.45, orientation_deg = 90.0, model = \"{model}\" }}\n\
         [tension]\nhorizontal = 25000.0\n[mesh]\nelements_per_span = {elements}\n\
         [damping]\nratio = 0.005\n\
         [[support]]\nx = 0.0\nz = 30.0\nkind = \"dead-end\"\n\
         [[support]]\nx = 300.0\nz = 30.0\nkind = \"dead-end\"\n\
         [aero]\n{aero}\n[wind]\nspeed = {speed}\nair_density = 1.25\n{spacers}"
    )
}

/// The static state of a bundle as subconductors in wind.
fn bundle_statics(text: &str) -> (Line, gallop::load::bundle_statics::BundleStatics) {
    let line = Line::from_toml(text, "subconductors in wind").expect("valid case");
    let solved = gallop::load::bundle_statics::solve(&line).expect("statics");
    (line, solved)
}

/// Reference: the twin's subconductors each carry their own uniform moment
/// M = −½ρU²D² C_M (constant coefficients: equal drags and lifts, so the
/// spacers carry no force from them); the bundle's twist between dead-ends
/// obeys the torsional string k ϑ″ = −2M, k = 2 (GJ_s + T_s r²) (Nigol &
/// Buchan 1981), ϑ(L/2) = −2M L²/(8k) (as in tests/bundle_aero.rs for the
/// equivalent model). The subconductor model carries the moments through
/// its spacers: at the mid-span spacer its twist must match within the
/// share GJ_s / (GJ_s + T_s r²) = 7.4 % of the stiffness the spacers'
/// spacing can cost (the subconductors' own GJ_s acts fully only where the
/// spacers clamp it; measured below); its bundle swings and sags as the
/// equivalent model's, to round-off (the same mean load on each
/// subconductor as the equivalent chain's n-th).
#[test]
fn statics_in_wind_twist_the_twin_as_the_torsional_string() {
    let (cm, u, rho, d, gj, h, r) = (0.1, 8.0, 1.25, 0.0276, 101.0, 25000.0, 0.225);
    let aero = format!("cd = 1.0\ncl = 0.0\ncm = {cm}");
    let (line, solved) = bundle_statics(&twin_in_wind("subconductors", &aero, u, 120));
    let state = &solved.states[0];
    let length = state.spans[0].catenary.unstretched_length;
    let k = 2.0 * (gj + h * r * r);
    let reference = -0.5 * rho * u * u * d * d * 2.0 * cm * length * length / (8.0 * k);
    let mid = state.twist[60];
    assert_eq!(
        mid, solved.states[1].twist[60],
        "the spacer clamps both twists"
    );
    let bound = gj / (gj + h * r * r);
    eprintln!(
        "mid-span twist {mid:e} rad, string {reference:e} rad ({:+.3e}; bound {bound:.3e})",
        mid / reference - 1.0
    );
    assert!((mid / reference - 1.0).abs() < bound);

    let text = twin_in_wind("equivalent", &aero, u, 120);
    let section = Section::from_toml(&text, "equivalent").unwrap();
    let equivalent = statics::solve(&section).expect("statics");
    eprintln!(
        "equivalent model's mid-span twist {:e} rad ({:+.3e} against the subconductors')",
        equivalent.twist[60],
        equivalent.twist[60] / mid - 1.0
    );
    assert!((equivalent.twist[60] / mid - 1.0).abs() < bound);
    // The bundle's axis at mid-span: the mean of its subconductors, each at
    // its catenary plus the spacers' correction.
    let axis: Vec<f64> = (0..3)
        .map(|c| {
            let mean = (solved.states.iter())
                .map(|s| {
                    let p = s.spans[0].point(0.5 * length);
                    [p.x, p.y, p.z][c]
                })
                .sum::<f64>()
                / 2.0;
            mean + solved.axis_shift[60][c]
        })
        .collect();
    let p = equivalent.spans[0].point(0.5 * equivalent.spans[0].catenary.unstretched_length);
    let sag = equivalent.spans[0].sag();
    eprintln!(
        "axis at mid-span ({:.6}, {:.6}, {:.6}) m, equivalent ({:.6}, {:.6}, {:.6}) m",
        axis[0], axis[1], axis[2], p.x, p.y, p.z
    );
    for (a, e) in axis.iter().zip([p.x, p.y, p.z]) {
        assert!((a - e).abs() < 1e-9 * sag, "{a} against {e}");
    }
    assert_eq!(line.wires.len(), 2);
}

/// The spacer loads of the twin above: each spacer's link carries the
/// couple that moves the subconductors' own moments into the bundle's
/// turn. Reference (the same torsional string, its two parts): a fraction
/// T_s r² / (GJ_s + T_s r²) of the moments 2M per unit length is carried by
/// the subconductors' tension (their translation r Θ), the rest by their
/// own GJ_s; the couple the spacers pass on, Σ (out-of-plane force × 2r),
/// is what the tension part carries to the towers, less what the two end
/// subspans' own GJ_s takes there. Asserted: the couple lies between the
/// tension share of the moments on the four interior subspans and on the
/// whole span (measured below); without wind every link carries nothing.
#[test]
fn the_spacers_pass_the_subconductors_moments_to_the_bundles_turn() {
    let (cm, u, rho, d, gj, h, r) = (0.1, 8.0, 1.25, 0.0276, 101.0, 25000.0, 0.225);
    let aero = format!("cd = 1.0\ncl = 0.0\ncm = {cm}");
    let (_, solved) = bundle_statics(&twin_in_wind("subconductors", &aero, u, 120));
    assert_eq!(solved.spacers.len(), 5, "five spacers, one link each");
    let couple: f64 = solved
        .spacers
        .iter()
        .map(|s| s.out_of_plane * 2.0 * r)
        .sum();
    let moments = 2.0 * 0.5 * rho * u * u * d * d * cm;
    let share = h * r * r / (gj + h * r * r);
    let (inner, whole) = (share * moments * 200.0, share * moments * 300.0);
    eprintln!(
        "spacers' couple {couple:.6} N m, tension share of the moments {inner:.6} (inner \
         subspans) to {whole:.6} N m (whole span); links: {:?}",
        solved.spacers
    );
    assert!(couple.abs() > inner && couple.abs() < whole);
    let (_, still) = bundle_statics(
        &twin_in_wind("subconductors", &aero, u, 120)
            .replace(&format!("[wind]\nspeed = {u}\nair_density = 1.25\n"), ""),
    );
    assert!(still
        .spacers
        .iter()
        .all(|s| s.in_plane == 0.0 && s.out_of_plane == 0.0 && s.moment == 0.0));
}

/// The onset comparison of issue 24 on a twin: the vertical twin above with
/// the illustrative galloping table (docs/aerodynamics.md; C_M = 0, the
/// same table for both subconductors), 60 elements: the lowest onsets of
/// the two formulations within 3 % (measured: the same to 1e-3 and better,
/// printed). The twin's twists move its subconductors across their spans'
/// planes (p = 0 of [`twist_estimate`]): the formulations' modes agree, and
/// so do their onsets.
#[test]
fn a_twins_onsets_match_the_equivalent_bundle() {
    use gallop::stability::{Stability, StabilityOptions};
    let aero = "table = \"aero/illustrative-galloping.toml\"";
    let speeds: Vec<f64> = (0..=16).map(|k| 2.5 + 0.25 * k as f64).collect();
    let options = StabilityOptions {
        modes: 8,
        basis: 16,
        tolerance: 1e-4,
        ..StabilityOptions::default()
    };
    let label = concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/twin-test.toml");
    let onsets = |scan: &gallop::stability::Scan| -> Vec<f64> {
        let mut o: Vec<f64> = scan.branches.iter().filter_map(|b| b.onset_speed).collect();
        o.sort_by(f64::total_cmp);
        o
    };
    let section =
        Section::from_toml(&twin_in_wind("equivalent", aero, speeds[0], 60), label).unwrap();
    let equivalent = Stability::prepare(section, speeds[0], options)
        .and_then(|a| a.scan(&speeds))
        .expect("the equivalent scan");
    let line = Line::from_toml(&twin_in_wind("subconductors", aero, speeds[0], 60), label)
        .expect("valid case");
    let sections: Vec<Section> = line.wires.iter().map(|w| w.section.clone()).collect();
    let full = Stability::prepare_joined(&sections, &[], line.bundle.as_ref(), speeds[0], options)
        .and_then(|a| a.scan(&speeds))
        .expect("the subconductors' scan");
    let (e, s) = (onsets(&equivalent), onsets(&full));
    eprintln!("onsets (m/s): equivalent {e:?}, subconductors {s:?}");
    assert!(!e.is_empty() && !s.is_empty());
    assert!(
        (s[0] / e[0] - 1.0).abs() < 0.03,
        "{} against {}",
        s[0],
        e[0]
    );
}
