//! The stability scan of a line of several wires (issue 23): the onsets of
//! the whole line's modes, against the scan of one wire alone.
//!
//! Reference (derived here): the wires of a line are coupled only through
//! their interphase spacers, and every load is a wire's own. So
//! - a line of one phase is the section: its scan must be the section's,
//!   bit for bit (the same mesh, numbering, load and arithmetic);
//! - a line of two identical wires without spacers has every mode of the
//!   wire twice, and a basis of twice the wire's modes spans the same shapes
//!   on each wire: at every speed its eigenvalues are the wire's, each
//!   twice (the branches that follow them are not compared: the tracking
//!   by MAC cannot tell the two copies of a degenerate pair apart);
//! - a rod between two identical wires, along the line joining them, is not
//!   stretched when they move in phase (w_A = w_B) and their loads are equal:
//!   the in-phase modes keep the wire's frequencies and onsets whatever the
//!   rod's stiffness (a massless rod). So a rigid rod between two phases
//!   hung one above the other cannot suppress the galloping of the lowest
//!   in-phase mode: the line's lowest onset stays the wire's. It moves only
//!   the out-of-phase modes, which it pins at the rod.
//!
//! The wire: the 300 m level Drake span of `tests/stability_support` with a
//! table whose dC_L/dα + C_D = −2 at α = 0 (it gallops), 40 elements.

mod cli_common;
mod stability_support;

use gallop::mesh::Family;
use gallop::model::line::Line;
use gallop::model::Section;
use gallop::stability::{stability_map, stability_map_line, Scan, Stability, StabilityOptions};
use stability_support::{level_span, sine_lift};

const ELEMENTS: usize = 40;
/// m/s, the scanned speeds.
const SPEEDS: [f64; 6] = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0];

/// The wire's case text, a single conductor.
fn wire_text() -> String {
    level_span(&sine_lift(1.0, -3.0), ELEMENTS, 0.005, 0.0, 1.0)
}

/// The same wire as a line whose `[[phase]]` tables put it at each (y, z)
/// of `at` (m, the same at both towers), with `extra` appended.
fn line_text(at: &[(f64, f64)], extra: &str) -> String {
    let text = wire_text().replace("z = 30.0\n", "");
    let phases: String = (at.iter().enumerate())
        .map(|(k, (y, z))| {
            format!(
                "[[phase]]\nname = \"{}\"\nattachment = [[{y}, {z}], [{y}, {z}]]\n",
                (b'A' + k as u8) as char
            )
        })
        .collect();
    format!("{text}{phases}{extra}")
}

fn options(modes: usize, basis: usize) -> StabilityOptions {
    StabilityOptions {
        modes,
        basis,
        ..StabilityOptions::default()
    }
}

fn line_scan(text: &str, modes: usize, basis: usize) -> Scan {
    let line = Line::from_toml(text, "test line").expect("a valid line");
    let sections: Vec<Section> = line.wires.iter().map(|w| w.section.clone()).collect();
    Stability::prepare_line(&sections, &line.spacers, SPEEDS[0], options(modes, basis))
        .expect("prepared")
        .scan(&SPEEDS)
        .expect("scanned")
}

fn wire_scan(modes: usize, basis: usize) -> Scan {
    let section = Section::from_toml(&wire_text(), "test wire").expect("a valid case");
    Stability::prepare(section, SPEEDS[0], options(modes, basis))
        .expect("prepared")
        .scan(&SPEEDS)
        .expect("scanned")
}

/// The lowest onset (m/s) of the scan's in-plane modes.
fn lowest_in_plane_onset(scan: &Scan) -> f64 {
    (scan.branches.iter())
        .filter(|b| b.mode.family == Family::InPlane)
        .filter_map(|b| b.onset_speed)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_line_of_one_phase_scans_as_its_section_bit_for_bit() {
    let (single, line) = (
        wire_scan(10, 30),
        line_scan(&line_text(&[(0.0, 30.0)], ""), 10, 30),
    );
    assert_eq!(single.branches.len(), line.branches.len());
    for (a, b) in single.branches.iter().zip(&line.branches) {
        assert_eq!(a.mode.omega.to_bits(), b.mode.omega.to_bits());
        assert_eq!(a.damping_ratio, b.damping_ratio, "mode {}", a.mode.index);
        assert_eq!(a.damped_omega, b.damped_omega, "mode {}", a.mode.index);
        assert_eq!(a.onset_speed, b.onset_speed, "mode {}", a.mode.index);
        assert_eq!(a.closed_form_onset, b.closed_form_onset);
    }
    assert!(
        lowest_in_plane_onset(&single).is_finite(),
        "the wire gallops in the scanned range"
    );
}

/// The eigenvalues λ (1/s) of the projected system at every scanned speed,
/// the lowest `count` by damped frequency.
fn spectra(analysis: &Stability, count: usize) -> Vec<Vec<faer::c64>> {
    (SPEEDS.iter())
        .map(|&u| {
            let mut lambda = analysis.spectrum(u).expect("a spectrum").eigenvalues;
            lambda.sort_by(|a, b| a.im.total_cmp(&b.im));
            lambda.truncate(count);
            lambda
        })
        .collect()
}

#[test]
fn two_uncoupled_identical_wires_have_every_eigenvalue_of_the_wire_twice() {
    let section = Section::from_toml(&wire_text(), "test wire").expect("a valid case");
    let wire = Stability::prepare(section, SPEEDS[0], options(8, 30)).expect("prepared");
    let line = Line::from_toml(&line_text(&[(0.0, 30.0), (3.0, 30.0)], ""), "line").unwrap();
    let sections: Vec<Section> = line.wires.iter().map(|w| w.section.clone()).collect();
    let both = Stability::prepare_line(&sections, &[], SPEEDS[0], options(16, 60)).unwrap();
    // A basis of twice the wire's modes: the wire's 30 lowest on each wire.
    let (alone, twice) = (spectra(&wire, 16), spectra(&both, 32));
    for ((u, a), b) in SPEEDS.iter().zip(&alone).zip(&twice) {
        for (k, lambda) in a.iter().enumerate() {
            for copy in &b[2 * k..2 * k + 2] {
                // The Lanczos modes' own accuracy, far above round-off.
                assert!(
                    (copy - lambda).norm() < 1e-8 * lambda.norm(),
                    "{u} m/s, eigenvalue {}: {copy} against {lambda}",
                    k + 1
                );
            }
        }
    }
}

#[test]
fn a_rigid_rod_between_stacked_phases_keeps_the_in_phase_onset_and_moves_the_others() {
    let at = [(0.0, 30.0), (0.0, 34.0)];
    let rod = "[[interphase_spacer]]\nphases = [\"A\", \"B\"]\nspan = 1\nposition = 0.5\n\
               stiffness = \"rigid\"\nmass = 0.0\n";
    let free = line_scan(&line_text(&at, ""), 12, 60);
    let joined = line_scan(&line_text(&at, rod), 12, 60);
    let wire = wire_scan(6, 30);
    // The lowest onset is an in-phase mode's: the rod does not move it.
    let (u_wire, u_joined) = (lowest_in_plane_onset(&wire), lowest_in_plane_onset(&joined));
    assert!(
        (u_joined - u_wire).abs() < 0.01,
        "lowest onset {u_joined} m/s with the rod, {u_wire} m/s for the wire alone"
    );
    // Without the rod the lowest symmetric in-plane mode comes twice; with it
    // the out-of-phase copy is pinned at mid-span and leaves that frequency.
    let first = (wire.branches.iter())
        .find(|b| b.mode.family == Family::InPlane)
        .expect("an in-plane mode");
    let at_first = |s: &Scan| {
        (s.branches.iter())
            .filter(|b| (b.mode.omega - first.mode.omega).abs() < 1e-6 * first.mode.omega)
            .count()
    };
    assert_eq!(at_first(&free), 2);
    assert_eq!(at_first(&joined), 1);
}

#[test]
fn stability_on_the_shipped_line_reports_every_phase() {
    let case = "meshes/lines/three-phase-vertical.toml";
    let (code, stdout, stderr) = cli_common::gallop(&[
        "stability",
        case,
        "--wind",
        "0:16:4",
        "--modes",
        "6",
        "--basis",
        "30",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    let phases = v["phases"].as_array().expect("phases");
    assert_eq!(phases.len(), 4);
    let modes = v["modes"].as_array().expect("modes");
    assert_eq!(modes.len(), 6);
    for m in modes {
        let shares: Vec<f64> = (m["participation"].as_array().expect("shares").iter())
            .map(|s| s.as_f64().expect("a share"))
            .collect();
        assert_eq!(shares.len(), 4);
        assert!(
            (shares.iter().sum::<f64>() - 1.0).abs() < 1e-12,
            "{shares:?}"
        );
        assert!(phases.contains(&m["phase"]));
    }
    assert_eq!(v["validity"].as_array().expect("per wire").len(), 4);
    assert!(v.get("map").is_none());
    let (code, stdout, stderr) = cli_common::gallop(&[
        "stability",
        case,
        "--wind",
        "0:16:4",
        "--modes",
        "6",
        "--basis",
        "30",
        "--theta",
        "0:20:10",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    let map = v["map"].as_array().expect("a map");
    let thetas: Vec<f64> = (map.iter())
        .map(|p| p["theta_deg"].as_f64().unwrap())
        .collect();
    assert_eq!(thetas, [0.0, 10.0, 20.0]);
    assert!(map
        .iter()
        .all(|p| p["modes"].as_array().unwrap().len() == 6));
    for option in [["--out", "x.h5"], ["--plot", "plots-x"]] {
        let (code, _, stderr) =
            cli_common::gallop(&["stability", case, "--wind", "0:16:4", option[0], option[1]]);
        assert_eq!(code, 2, "{stderr}");
        assert!(
            stderr.contains(option[0]) && stderr.contains("not yet"),
            "{stderr}"
        );
    }
}

#[test]
fn a_line_built_of_a_wire_with_an_attachment_is_refused_naming_the_key() {
    use gallop::mesh::Mesh;
    let marked = wire_text() + "[[point_mass]]\nspan = 1\nposition = 0.5\nmass = 12.0\n";
    let sections = [wire_text(), marked].map(|t| Section::from_toml(&t, "wire").expect("valid"));
    let states = sections
        .each_ref()
        .map(|s| gallop::statics::solve(s).expect("statics"));
    let wires: Vec<_> = sections.iter().zip(&states).collect();
    match Mesh::of_line(&wires, &[]) {
        Err(gallop::error::CaseError::Invalid { key, reason, .. }) => {
            assert_eq!(key, "phase");
            assert!(
                reason.contains("wire 2") && reason.contains("not yet"),
                "{reason}"
            );
        }
        other => panic!(
            "expected the key `phase`, got {:?}",
            other.map(|m| m.dof_count())
        ),
    }
}

#[test]
fn the_map_of_a_line_of_one_phase_is_its_sections_bit_for_bit() {
    let angles = [0.0, 0.2];
    let section = Section::from_toml(&wire_text(), "test wire").expect("a valid case");
    let single = stability_map(&section, &SPEEDS, &angles, options(6, 30)).expect("map");
    let line = Line::from_toml(&line_text(&[(0.0, 30.0)], ""), "test line").expect("line");
    let wires: Vec<Section> = line.wires.iter().map(|w| w.section.clone()).collect();
    let joined = stability_map_line(&wires, &[], &SPEEDS, &angles, options(6, 30)).expect("map");
    assert_eq!(single.len(), joined.len());
    for (a, b) in single.iter().zip(&joined) {
        assert_eq!(a.ice_angle, b.ice_angle);
        for (x, y) in a.branches.iter().zip(&b.branches) {
            assert_eq!(x.damping_ratio, y.damping_ratio);
            assert_eq!(x.onset_speed, y.onset_speed);
        }
    }
    // The angle reaches the scan: dC_L/dα + C_D = 1 − 3 cos α moves.
    let onsets = |s: &Scan| lowest_in_plane_onset(s);
    assert_ne!(onsets(&joined[0]), onsets(&joined[1]));
}
