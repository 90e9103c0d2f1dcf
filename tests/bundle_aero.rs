//! Subconductor aerodynamics on the equivalent bundle (issue 24,
//! docs/bundles.md § Subconductor aerodynamics): the load's linearisation
//! against central differences of the load, the static twist against the
//! torsional string under a uniform moment, the limit of a vanishing
//! spacing against the single conductor, and the keys' validation.

#[path = "torsion_support/linearisation.rs"]
mod linearisation;
mod torsion_support;

use gallop::assemble::LinearModel;
use gallop::error::CaseError;
use gallop::load::aerodynamic;
use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};

/// Resolves the shipped tables (`aero/…`) as a case in `meshes/` does.
const LABEL: &str = "meshes/bundle-aero-test.toml";

fn section(text: &str) -> Section {
    Section::from_toml(text, LABEL).expect("valid case")
}

fn case_error(text: &str) -> CaseError {
    match Section::from_toml(text, LABEL) {
        Err(e) => e,
        Ok(_) => panic!("accepted"),
    }
}

fn key(text: &str) -> String {
    match case_error(text) {
        CaseError::Invalid { key, .. } => key,
        other => panic!("{other:?}"),
    }
}

/// The shipped YQY_BB quad tables in the bundle's numbering from
/// subconductor 1 upstream (orientation 180° − θ): P1 upstream, P4 below,
/// P3 downstream, P2 above.
const QUAD_TABLES: &str = "subconductor_tables = [\"aero/yqy-quad-10ms-12mm-p1.toml\", \
    \"aero/yqy-quad-10ms-12mm-p4.toml\", \"aero/yqy-quad-10ms-12mm-p3.toml\", \
    \"aero/yqy-quad-10ms-12mm-p2.toml\"]";

/// A quad bundle on two spans with a suspension clamp (a continuous twist
/// across it), iced at θ = 22° (orientation 158°), an inclined wind at
/// 6 m/s: every term of the bundle's load is exercised, and the mean
/// moment twists the bundle statically.
fn two_spans() -> String {
    format!(
        "title = \"quad bundle, two spans\"\n\
         [conductor]\ndiameter = 0.0276\nmass_per_length = 1.511\nea = 3.16e7\n\
         torsional_stiffness = 101.0\n\
         bundle = {{ count = 4, spacing = 0.45, orientation_deg = 158.0 }}\n\
         [ice]\nmass_per_length = 0.8\nangle_deg = 22.0\n\
         [[support]]\nx = 0.0\nz = 30.0\nkind = \"dead-end\"\n\
         [[support]]\nx = 200.0\nz = 32.0\nkind = \"suspension\"\ninsulator_length = 3.0\ninsulator_mass = 80.0\n\
         [[support]]\nx = 380.0\nz = 28.0\nkind = \"dead-end\"\n\
         [tension]\nhorizontal = 25000.0\n[mesh]\nelements_per_span = 16\n\
         [aero]\n{QUAD_TABLES}\nrotation_radius = 0.02\n\
         [wind]\nspeed = 6.0\nincidence_deg = 3.0\n"
    )
}

/// Reference: the central difference (f(x + εd) − f(x − εd)) / 2ε of the
/// bundle's load along a smooth direction d, against J d from its velocity
/// and displacement Jacobians. The Jacobians read each subconductor's exact
/// curves; the load reads C_D, C_L from the resampled direction table, as
/// the single conductor's (`tests/torsion_onset.rs`): they differ by the
/// table's resampling error, 1e-3 of the largest term, on the translation
/// rows and, through the arms r_s × F_s, on the twist rows.
#[test]
fn bundle_linearisation_is_that_of_the_load() {
    let s = section(&two_spans());
    let state = gallop::statics::solve(&s).expect("statics");
    let largest = state.twist.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    eprintln!("largest static twist {largest} rad");
    assert!(largest > 1e-2, "a static twist: {largest}");
    let model = LinearModel::new(&s, &state);
    let mut load = aerodynamic(&s, &state, &model.mesh).expect("wind");
    for (name, worst) in linearisation::errors(&model, &mut *load) {
        eprintln!("{name}: {worst:?}");
        for (error, scale) in worst {
            assert!(scale > 0.0, "{name}");
            assert!(error < 1e-3 * scale, "{name}: {error:e} against {scale:e}");
        }
    }
    // At rest the load is zero on the twist: its mean is subtracted.
    assert!(linearisation::zero_twist_load_at_rest(&model, &mut *load));
}

/// Reference: a twin bundle of identical subconductors under constant
/// coefficients feels, at rest, twice one subconductor's moment
/// M = −½ρU²D² C_M per unit length (the two drags and lifts are equal and
/// their arms opposite, so their moments cancel); its twist between
/// dead-ends obeys k ϑ″ = −2M with k = 2 GJ_s + T r² (T the bundle's
/// tension, r half the spacing; Nigol & Buchan 1981), so
/// ϑ(L/2) = 2M L²/(8k) = −½ρU²D² 2C_M L²/(8k), L the unstretched length.
/// The linear elements are nodally exact for a uniform load; the statics
/// take T as the horizontal tension (docs/bundles.md), which is what the
/// reference takes.
#[test]
fn static_twist_takes_the_subconductors_tension() {
    let (gj, h, spacing, d, cm, u, rho) = (101.0, 25000.0, 0.45, 0.0276, 0.1, 8.0, 1.25);
    let text = format!(
        "title = \"twin bundle, uniform moment\"\ngravity = 1.0\n\
         [conductor]\ndiameter = {d}\nmass_per_length = 1.5\nea = 1.0e10\n\
         torsional_stiffness = {gj}\n\
         bundle = {{ count = 2, spacing = {spacing}, orientation_deg = 90.0 }}\n\
         [[support]]\nx = 0.0\nz = 30.0\nkind = \"dead-end\"\n\
         [[support]]\nx = 300.0\nz = 30.0\nkind = \"dead-end\"\n\
         [tension]\nhorizontal = {h}\n[mesh]\nelements_per_span = 40\n\
         [aero]\ncd = 1.0\ncl = 0.0\ncm = {cm}\n\
         [wind]\nspeed = {u}\nair_density = {rho}\n"
    );
    let s = section(&text);
    let state = gallop::statics::solve(&s).expect("statics");
    let length = state.spans[0].catenary.unstretched_length;
    let r = spacing / 2.0;
    let k = 2.0 * gj + 2.0 * h * r * r;
    let reference = -0.5 * rho * u * u * d * d * 2.0 * cm * length * length / (8.0 * k);
    let mid = state.twist[20];
    eprintln!("mid-span twist {mid:e} rad, string {reference:e} rad");
    assert!(
        (mid / reference - 1.0).abs() < 1e-9,
        "{mid} against {reference}"
    );
}

/// The onset (m/s) of the lowest branch of the scan of `speeds`.
fn onset(text: &str, speeds: &[f64]) -> Option<f64> {
    let options = StabilityOptions {
        tolerance: 1e-4,
        ..StabilityOptions::default()
    };
    let analysis = Stability::prepare(section(text), speeds[0], options).expect("prepared");
    let scan = analysis.scan(speeds).expect("scanned");
    (scan.branches.iter())
        .filter_map(|b| b.onset_speed)
        .min_by(f64::total_cmp)
}

/// The twist-driven span of `tests/torsion_support/span.rs` with its
/// aerodynamic reference diameter moved onto a light ice (`[ice]
/// diameter`), so that a bundle's spacing may shrink below it (a spacing
/// must exceed the bare diameter, here 0.1 mm).
fn thin_span(speed: f64) -> String {
    let d = torsion_support::span::DIAMETER;
    torsion_support::span::case(speed, true, 0.01, 1.0)
        .replace(&format!("diameter = {d}\n"), "diameter = 1.0e-4\n")
        .replacen(
            "[[support]]",
            &format!("[ice]\nmass_per_length = 1.0e-6\ndiameter = {d}\n[[support]]"),
            1,
        )
}

/// Issue 24 item 2: a twin bundle whose subconductors share one table
/// tends, as the spacing vanishes, to the single conductor of the same
/// subconductor (twice the force on twice the mass, twice the stiffness and
/// inertia): the bundle's terms in r (inertia m r², stiffness T r², the
/// subconductors' relative winds ϑ̇ r) vanish with r². Reference: the FE
/// onset of the single conductor, itself within 1 % of the independent
/// section model (`tests/torsion_onset.rs`).
#[test]
fn vanishing_spacing_tends_to_the_single_conductor() {
    let speeds: Vec<f64> = (2..=16).map(|i| 0.5 * i as f64).collect();
    let single = onset(&thin_span(speeds[0]), &speeds).expect("the single conductor gallops");
    let mut errors = Vec::new();
    for spacing in [0.002, 0.001, 0.0005, 0.00025] {
        let twin = thin_span(speeds[0]).replacen(
            "torsional_stiffness",
            &format!("bundle = {{ count = 2, spacing = {spacing} }}\ntorsional_stiffness"),
            1,
        );
        let bundle = onset(&twin, &speeds).expect("the twin gallops");
        let error = bundle / single - 1.0;
        eprintln!(
            "spacing {spacing} m: onset {bundle:.6} m/s, single {single:.6} m/s, {error:+.3e}"
        );
        errors.push(error.abs());
    }
    // Halving the spacing divides the difference by about four.
    for pair in errors.windows(2) {
        assert!(pair[1] < 0.35 * pair[0], "{errors:?}");
    }
    assert!(errors[3] < 1e-3, "{errors:?}");
}

#[test]
fn bundle_aero_keys_are_validated() {
    let good = two_spans();
    section(&good);
    let three = good.replace(", \\\n    \"aero/yqy-quad-10ms-12mm-p2.toml\"", "");
    let three = three.replace(", \"aero/yqy-quad-10ms-12mm-p2.toml\"", "");
    assert_eq!(key(&three), "aero.subconductor_tables");
    let both = good.replace("[aero]\n", "[aero]\ncd = 1.0\ncl = 0.0\n");
    assert_eq!(key(&both), "aero.subconductor_tables");
    let missing = good.replace("p3.toml", "p9.toml");
    assert_eq!(key(&missing), "aero.subconductor_tables[3]");
    let single = good.replace(
        "bundle = { count = 4, spacing = 0.45, orientation_deg = 158.0 }\n",
        "",
    );
    assert_eq!(key(&single), "aero.subconductor_tables");
    let sag = good.replace("horizontal = 25000.0", "sag = 6.0");
    assert_eq!(key(&sag), "tension");
    let partly = good.replace("angle_deg = 22.0\n", "angle_deg = 22.0\nspans = [1]\n");
    assert_eq!(key(&partly), "ice.spans");
}

/// The shipped quad case, read as a case in `meshes/`.
fn shipped() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/quad-bundle-300m.toml");
    std::fs::read_to_string(path).expect("the shipped case")
}

/// The load at DOF velocities `v` of `s` at its static state.
fn load_at(s: &Section, v: impl Fn(usize) -> f64) -> Vec<f64> {
    let state = gallop::statics::solve(s).expect("statics");
    let model = LinearModel::new(s, &state);
    let mut load = aerodynamic(s, &state, &model.mesh).expect("wind");
    let n = model.dof_count();
    let (q, v): (Vec<f64>, Vec<f64>) = (vec![0.0; n], (0..n).map(v).collect());
    let mut f = vec![0.0; n];
    load.force(0.0, &q, &v, &mut f);
    f
}

/// An ice angle set as `gallop stability --theta` and `gallop sweep
/// --theta` set it turns the bundle with its ice: the shipped case (θ = 52°,
/// orientation 128°) at θ = 40° loads the chain as the case written at
/// θ = 40° with orientation 140° (the same bundle 12° further
/// counter-clockwise), to round-off.
#[test]
fn the_bundle_turns_with_the_ice_angle() {
    let mut turned = section(&shipped());
    turned.ice.as_mut().expect("iced").angle = 40f64.to_radians();
    let written = section(
        &shipped()
            .replace("orientation_deg = 128.0", "orientation_deg = 140.0")
            .replace("angle_deg = 52.0 ", "angle_deg = 40.0 "),
    );
    assert_eq!(written.ice.as_ref().unwrap().angle, 40f64.to_radians());
    let v = |i: usize| 0.05 * (0.37 * i as f64).sin();
    let (a, b) = (load_at(&turned, v), load_at(&written, v));
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let error = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(
        scale > 0.0 && error < 1e-9 * scale,
        "{error:e} against {scale:e}"
    );
}

/// `gallop sweep --pendulum-mass / --pendulum-position` set the first
/// pendulum; impossible values and a case without a pendulum name their
/// key, and the ice-thickness axis is refused on a bundle.
#[test]
fn the_pendulum_axes_set_the_first_pendulum() {
    use gallop::sweep::Axis;
    let mut s = section(&shipped());
    Axis::PendulumMass.apply(&mut s, 35.0).expect("a mass");
    Axis::PendulumPosition
        .apply(&mut s, 0.5)
        .expect("a position");
    assert_eq!((s.pendulums[0].mass, s.pendulums[0].position), (35.0, 0.5));
    let named = |r: Result<(), CaseError>| match r {
        Err(CaseError::Invalid { key, .. }) => key,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        named(Axis::PendulumMass.apply(&mut s, 0.0)),
        "pendulum[1].mass"
    );
    assert_eq!(
        named(Axis::PendulumPosition.apply(&mut s, 1.0)),
        "pendulum[1].position"
    );
    assert_eq!(
        named(Axis::IceThickness.apply(&mut s, 0.01)),
        "conductor.bundle"
    );
    s.pendulums.clear();
    assert_eq!(named(Axis::PendulumMass.apply(&mut s, 10.0)), "pendulum");
}
