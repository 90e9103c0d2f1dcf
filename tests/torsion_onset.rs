//! Issue 21, validation 3: the twist-driven onset. A Den Hartog-stable span
//! (C_D + C_L' = 0.7 > 0) with C_M' > 0 gallops through its twist: the FE
//! stability scan (`Stability::scan`, with the twist DOF, its aerodynamic
//! moment, the R·ϑ̇ wind and the aerodynamic stiffness K_a) finds the onset
//! of the independent per-half-wave 3-DOF section model
//! (`tests/torsion_support/section.rs`, derived in docs/torsion.md § Section
//! model and checked against closed forms in `tests/torsion_section.rs`)
//! within 1 %, and the same span without the twist finds none.
//!
//! Also: the twist path's linearisation is that of its force (central
//! differences of `AeroLoad::force` against the velocity and displacement
//! Jacobians, on a two-span section with a continuous clamp, eccentric ice
//! and a static twist), and `aero.rotation_radius` is validated.

#[path = "torsion_support/linearisation.rs"]
mod linearisation;
mod torsion_support;

use gallop::assemble::LinearModel;
use gallop::error::{CaseError, Error};
use gallop::load::AeroLoad;
use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};
use torsion_support::section::onset_speed;
use torsion_support::span::{case, section_model};

fn section(text: &str) -> Section {
    Section::from_toml(text, "torsion onset case").expect("valid case")
}

fn options() -> StabilityOptions {
    StabilityOptions {
        tolerance: 1e-4,
        ..StabilityOptions::default()
    }
}

/// The lowest onset (m/s) over the followed modes of the scan of `speeds`.
fn fe_onset(text: &str, speeds: &[f64]) -> Option<f64> {
    let analysis = Stability::prepare(section(text), speeds[0], options()).expect("prepared");
    let scan = analysis.scan(speeds).expect("scanned");
    scan.branches
        .iter()
        .filter_map(|b| b.onset_speed)
        .min_by(f64::total_cmp)
}

/// m/s, the section model's onset: the lowest over half-waves 1…4, at the
/// FE static tension at `speed`.
fn section_onset(speed: f64) -> f64 {
    let state = gallop::statics::solve(&section(&case(speed, true, 0.01, 1.0))).expect("statics");
    let tension = state.spans[0].catenary.horizontal;
    (1..=4)
        .filter_map(|n| {
            let (s, a) = section_model(tension, n);
            onset_speed(&s, &a, 50.0, 500)
        })
        .min_by(f64::total_cmp)
        .expect("the section model gallops")
}

#[test]
fn twist_driven_onset_matches_the_section_model() {
    let speeds: Vec<f64> = (2..=16).map(|i| 0.5 * i as f64).collect();
    let fe = fe_onset(&case(speeds[0], true, 0.01, 1.0), &speeds).expect("the FE model gallops");
    let reference = section_onset(fe);
    eprintln!("FE onset {fe:.6} m/s, section model {reference:.6} m/s");
    assert!(
        (fe / reference - 1.0).abs() < 0.01,
        "FE onset {fe} m/s against the section model's {reference} m/s"
    );
}

#[test]
fn without_the_twist_the_same_span_does_not_gallop() {
    let speeds: Vec<f64> = (2..=16).map(|i| 0.5 * i as f64).collect();
    assert_eq!(fe_onset(&case(speeds[0], false, 0.01, 1.0), &speeds), None);
}

/// A two-span section with a suspension clamp (continuous twist), eccentric
/// ice hanging off the axis (a static twist), a smooth table with C_M ≠ 0
/// and an inclined wind: every term of the twist path is exercised.
fn two_spans() -> String {
    let angles: Vec<f64> = (0..36).map(|k| 10.0 * k as f64).collect();
    let list = |f: &dyn Fn(f64) -> f64| {
        (angles.iter())
            .map(|a| format!("{:.12}", f(a.to_radians())))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "title = \"two spans with twist\"\n\
         [conductor]\ndiameter = 0.03\nmass_per_length = 1.6\nea = 3.0e7\n\
         torsional_stiffness = 150.0\npolar_inertia = 2.0e-4\n\
         [ice]\nmass_per_length = 0.6\ndiameter = 0.05\nangle_deg = 20.0\n\
         eccentricity = 0.01\neccentricity_angle_deg = 30.0\n\
         [[support]]\nx = 0.0\nz = 30.0\nkind = \"dead-end\"\n\
         [[support]]\nx = 200.0\nz = 32.0\nkind = \"suspension\"\ninsulator_length = 2.0\ninsulator_mass = 40.0\n\
         [[support]]\nx = 380.0\nz = 28.0\nkind = \"dead-end\"\n\
         [tension]\nhorizontal = 20000.0\n[mesh]\nelements_per_span = 12\n\
         [aero]\nangle_deg = [{}]\ncd = [{}]\ncl = [{}]\ncm = [{}]\nrotation_radius = 0.04\n\
         [wind]\nspeed = 12.0\nincidence_deg = 5.0\n",
        list(&|a| a.to_degrees()),
        list(&|a| 1.1 + 0.2 * a.cos()),
        list(&|a| 0.4 * a.sin() - 0.2 * (2.0 * a).sin()),
        list(&|a| 0.05 * a.sin() + 0.02 * (2.0 * a).cos()),
    )
}

/// Reference: the central difference (f(x + εd) − f(x − εd)) / 2ε of the
/// load along a smooth direction d, against J d from the Jacobians. The
/// load reads C_D, C_L and C_M from the resampled direction table, the
/// Jacobians the exact curves: on the translation rows they differ by the
/// table's resampling error (1e-3, as in `tests/stability_checks.rs`); on
/// the twist rows, whose moment curve here is smooth and small, the
/// difference stays within 1e-6 of the largest term.
#[test]
fn twist_linearisation_is_that_of_the_load() {
    let s = section(&two_spans());
    let state = gallop::statics::solve(&s).expect("statics");
    assert!(state.twist.iter().any(|t| t.abs() > 1e-3), "a static twist");
    let model = LinearModel::new(&s, &state);
    let mut load = AeroLoad::new(&s, &state, &model.mesh).expect("wind");
    for (name, worst) in linearisation::errors(&model, &mut load) {
        for ((error, scale), tolerance) in worst.into_iter().zip([1e-3, 1e-6]) {
            assert!(scale > 0.0, "{name}");
            assert!(
                error < tolerance * scale,
                "{name}: {error:e} against {scale:e}"
            );
        }
    }
    // At rest the moment is zero: its mean is subtracted from the same C_M
    // table the load reads (the force keeps the table's resampling error at
    // rest, as in the 2-DOF load).
    assert!(linearisation::zero_twist_load_at_rest(&model, &mut load));
}

fn case_error(text: &str) -> CaseError {
    match Section::from_toml(text, "bad") {
        Err(e) => e,
        Ok(_) => panic!("accepted"),
    }
}

#[test]
fn rotation_radius_is_validated() {
    let good = two_spans();
    let negative = good.replace("rotation_radius = 0.04", "rotation_radius = -0.01");
    assert!(case_error(&negative)
        .to_string()
        .contains("aero.rotation_radius"));
    let off = good
        .replace("torsional_stiffness = 150.0\npolar_inertia = 2.0e-4\n", "")
        .replace("eccentricity = 0.01\neccentricity_angle_deg = 30.0\n", "");
    let message = case_error(&off).to_string();
    assert!(
        message.contains("aero.rotation_radius") && message.contains("torsional_stiffness"),
        "{message}"
    );
    let _: Error = case_error(&negative).into();
}
