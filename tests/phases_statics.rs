//! Lines of several wires on the same towers (`[[phase]]`, issue 23): the
//! static clearance between two phases against closed-form elastic
//! catenaries, the clearance checks' pass/fail, and the case format's
//! errors naming the phase's key.
//!
//! Reference: H. M. Irvine, *Cable Structures*, MIT Press 1981, §1.4: a
//! level elastic catenary between supports l apart, unstretched length L0,
//! weight w per unstretched length and horizontal tension H has
//! l = H L0/EA + (2H/w) asinh(w L0/(2H)) and mid-span sag
//! f = (H/w)(√(1 + (w L0/(2H))²) − 1) + w L0²/(8 EA).

use gallop::design::{self, line::Check};
use gallop::model::line::{Line, WireKind};
use gallop::statics;

const G: f64 = 9.80665;
const SPAN: f64 = 300.0;

/// A 300 m level span between dead-ends with two phases: A at
/// (y, z) = (0, 30) m, the shared conductor at H = 18 kN; B at (2.5, 22) m,
/// a lighter conductor of its own at H = 20 kN (less sag). `extra` is
/// appended.
fn two_phase(extra: &str) -> String {
    format!(
        r#"title = "two phases"
[conductor]
diameter = 0.02814
mass_per_length = 1.628
ea = 3.28e7
[tension]
horizontal = 18000.0
[[support]]
x = 0.0
kind = "dead-end"
[[support]]
x = {SPAN}
kind = "dead-end"
[[phase]]
name = "A"
attachment = [[0.0, 30.0], [0.0, 30.0]]
[[phase]]
name = "B"
attachment = [[2.5, 22.0], [2.5, 22.0]]
[phase.conductor]
diameter = 0.0181
mass_per_length = 0.7
ea = 1.5e7
[phase.tension]
horizontal = 20000.0
{extra}"#
    )
}

/// m, the unstretched length L0 of a level elastic catenary of horizontal
/// tension `h` and weight `w` (N/m), solved here from the span's length by
/// bisection (Irvine §1.4).
fn unstretched_length(w: f64, ea: f64, h: f64) -> f64 {
    let length = |l0: f64| h * l0 / ea + 2.0 * h / w * (w * l0 / (2.0 * h)).asinh();
    let (mut lo, mut hi) = (0.9 * SPAN, 1.1 * SPAN);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if length(mid) < SPAN {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// m, the mid-span sag of that catenary (Irvine §1.4).
fn closed_form_sag(mass: f64, ea: f64, h: f64) -> f64 {
    let w = mass * G;
    let l0 = unstretched_length(w, ea, h);
    let r = w * l0 / (2.0 * h);
    h / w * ((1.0 + r * r).sqrt() - 1.0) + w * l0 * l0 / (8.0 * ea)
}

/// m, (x, z − z_support) of that catenary, of unstretched length `l0`, at
/// unstretched coordinate `s` from its left end, with V = w L0/2 (Irvine
/// §1.4).
fn closed_form_point(mass: f64, ea: f64, h: f64, l0: f64, s: f64) -> [f64; 2] {
    let w = mass * G;
    let v = 0.5 * w * l0;
    let x = h * s / ea + h / w * ((v / h).asinh() - ((v - w * s) / h).asinh());
    let z = w * s / ea * (v / w - 0.5 * s)
        + h / w * ((1.0 + (v / h).powi(2)).sqrt() - (1.0 + ((v - w * s) / h).powi(2)).sqrt());
    [x, -z]
}

#[test]
fn two_phases_of_different_sag_are_nearest_at_mid_span_as_the_catenaries_say() {
    let line = Line::from_toml(&two_phase(""), "two").unwrap();
    assert!(line.multi);
    let states: Vec<_> = line
        .wires
        .iter()
        .map(|w| statics::solve(&w.section).unwrap())
        .collect();
    let phases = design::phases(&line, &states);
    let rows = design::line::static_clearances(&phases, None, &line.clearance);
    assert_eq!(rows.len(), 1, "one pair, one span, no ground");
    let c = &rows[0];
    assert_eq!(c.check, Check::PhaseToPhase);
    assert_eq!((c.from.as_str(), c.to.as_str()), ("A", "B"));

    // Both spans are symmetric about mid-span and A sags more: the least
    // distance joins the two mid-span points.
    let sag_a = closed_form_sag(1.628, 3.28e7, 18_000.0);
    let sag_b = closed_form_sag(0.7, 1.5e7, 20_000.0);
    assert!(sag_a - sag_b > 1.0, "sags {sag_a} and {sag_b} m differ");
    let dz = (30.0 - sag_a) - (22.0 - sag_b);
    let want = dz.hypot(2.5);
    assert!(
        (c.distance - want).abs() < 1e-3,
        "least distance {} m vs closed form {want} m",
        c.distance
    );
    assert!(
        (c.from_at[0] - 150.0).abs() < 0.5,
        "at x = {}",
        c.from_at[0]
    );
    assert!((c.to_at[0] - 150.0).abs() < 0.5, "at x = {}", c.to_at[0]);
    assert_eq!((c.required, c.pass), (None, None));
}

#[test]
fn the_checks_pass_and_fail_against_the_required_clearances() {
    let line = Line::from_toml(
        &two_phase(
            "[ground]\nheight = 0.0\n[clearance]\nphase_to_phase = 6.0\nphase_to_ground = 15.0\n",
        ),
        "two",
    )
    .unwrap();
    let states: Vec<_> = line
        .wires
        .iter()
        .map(|w| statics::solve(&w.section).unwrap())
        .collect();
    // The wires' own sections do not carry the ground: the line does.
    assert!(line.wires.iter().all(|w| w.section.ground.is_none()));
    let phases = design::phases(&line, &states);
    let rows = design::line::static_clearances(&phases, line.ground.as_ref(), &line.clearance);
    assert_eq!(rows.len(), 3, "A–B, A–ground, B–ground");
    let pair = &rows[0];
    assert_eq!(pair.required, Some(6.0));
    assert_eq!(pair.pass, Some(pair.distance >= 6.0));
    let sag_b = closed_form_sag(0.7, 1.5e7, 20_000.0);
    for (row, name, lowest) in [
        (
            &rows[1],
            "A",
            30.0 - closed_form_sag(1.628, 3.28e7, 18_000.0),
        ),
        (&rows[2], "B", 22.0 - sag_b),
    ] {
        assert_eq!(row.check, Check::PhaseToGround);
        assert_eq!((row.from.as_str(), row.to.as_str()), (name, "ground"));
        assert!(
            (row.distance - lowest).abs() < 1e-6,
            "{name}: {}",
            row.distance
        );
        assert_eq!(row.pass, Some(lowest >= 15.0));
    }
    // B's lowest point (≈ 18.1 m) passes 15 m; A–B at ≈ 3.1 m fails 6 m.
    assert_eq!(rows[2].pass, Some(true));
    assert_eq!(pair.pass, Some(false));
}

#[test]
fn a_shield_wire_is_checked_against_each_phase() {
    let shield = "[[phase]]\nname = \"OPGW\"\nkind = \"shield\"\n\
                  attachment = [[1.0, 36.0], [1.0, 36.0]]\n\
                  [clearance]\nphase_to_shield = 1.0\n";
    let line = Line::from_toml(&two_phase(shield), "two").unwrap();
    assert_eq!(line.wires[2].kind, WireKind::Shield);
    let states: Vec<_> = line
        .wires
        .iter()
        .map(|w| statics::solve(&w.section).unwrap())
        .collect();
    let phases = design::phases(&line, &states);
    let rows = design::line::static_clearances(&phases, None, &line.clearance);
    let checks: Vec<_> = rows
        .iter()
        .map(|r| (r.check, r.from.as_str(), r.to.as_str()))
        .collect();
    assert_eq!(
        checks,
        [
            (Check::PhaseToPhase, "A", "B"),
            (Check::PhaseToShield, "A", "OPGW"),
            (Check::PhaseToShield, "B", "OPGW"),
        ]
    );
    // The shield wire (the shared conductor at the shared tension) is A
    // moved 1 m across and 6 m up, but the least distance is not 6.08 m:
    // near a support the shield's profile slopes down toward A's clamp:
    // from A's end (0, 0, 30) to the shield (and by symmetry at the other
    // tower). A dense scan of the shield's closed-form profile, A's moved
    // by (0, 1, 6), against that end gives it.
    let l0 = unstretched_length(1.628 * G, 3.28e7, 18_000.0);
    let want = (0..=200_000)
        .map(|k| {
            let [x, z] = closed_form_point(1.628, 3.28e7, 18_000.0, l0, 20.0 * k as f64 / 2e5);
            (x * x + 1.0 + (6.0 + z).powi(2)).sqrt()
        })
        .fold(f64::INFINITY, f64::min);
    assert!(want < 6f64.hypot(1.0) - 0.04, "{want}");
    let a = &rows[1];
    assert!((a.distance - want).abs() < 1e-6, "{} vs {want}", a.distance);
    assert_eq!(a.pass, Some(true));
}

/// The key a bad two-phase case is refused with.
fn refused_key(extra: &str, edit: impl Fn(String) -> String) -> String {
    let err = Line::from_toml(&edit(two_phase(extra)), "bad").unwrap_err();
    err.key().unwrap_or_default().to_string()
}

#[test]
fn bad_phase_keys_are_named_with_their_phase() {
    let same = |t: String| t;
    assert_eq!(
        refused_key("", |t| t
            .replace("horizontal = 20000.0", "horizontal = -1.0")),
        "phase[2].tension.horizontal"
    );
    assert_eq!(
        refused_key("", |t| t.replace("ea = 1.5e7", "ea = 0.0")),
        "phase[2].conductor.ea"
    );
    assert_eq!(
        refused_key("", |t| t
            .replace("[[2.5, 22.0], [2.5, 22.0]]", "[[2.5, 24.0]]")),
        "phase[2].attachment"
    );
    assert_eq!(
        refused_key("", |t| t
            .replace("[[2.5, 22.0], [2.5, 22.0]]", "[[2.5, 24.0], [3.0, 24.0]]")),
        "phase[2].attachment[2]"
    );
    assert_eq!(
        refused_key("", |t| t.replace("name = \"B\"", "name = \"A\"")),
        "phase[2].name"
    );
    assert_eq!(
        refused_key("", |t| t.replace("x = 0.0\n", "x = 0.0\nz = 30.0\n")),
        "support[1].z"
    );
    assert_eq!(
        refused_key("", |t| t
            .replace("name = \"B\"", "name = \"B\"\ncolour = 1")),
        "phase[2].colour"
    );
    assert_eq!(
        refused_key("[clearance]\nphase_to_shield = 1.0\n", same),
        "clearance.phase_to_shield"
    );
    assert_eq!(
        refused_key(
            "[[point_mass]]\nspan = 1\nposition = 0.5\nmass = 10.0\n",
            same
        ),
        "point_mass"
    );
    // A single-conductor command refuses the multi-wire case by name.
    let err = gallop::model::Section::from_toml(&two_phase(""), "two").unwrap_err();
    assert_eq!(err.key(), Some("phase"));
}

#[test]
fn a_single_conductor_case_is_a_line_of_one_phase() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/single-span-300m.toml");
    let line = Line::from_file(std::path::Path::new(path)).unwrap();
    assert!(!line.multi);
    assert_eq!(line.wires.len(), 1);
    assert_eq!(line.wires[0].name, line.title);
    let text = std::fs::read_to_string(path).unwrap();
    let err = Line::from_toml(
        &format!("{text}\n[clearance]\nphase_to_phase = 3.0\n"),
        "one",
    )
    .unwrap_err();
    assert_eq!(err.key(), Some("clearance.phase_to_phase"));
}
