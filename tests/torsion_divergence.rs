//! Static torsional divergence (issue 21, docs/torsion.md "Which
//! equilibrium"): the static twist follows its stable branch from zero
//! load; where that branch ends, the state is flagged (and warned about),
//! and where no equilibrium is left at all a stability scan ends there and
//! says so instead of failing. The shipped quad bundle iced at θ = 15°,
//! whose rough equivalent C_M (docs/bundles.md) makes the mean moment
//! twist it past its stable branch within the design wind range.

use gallop::error::{Error, SolveError};
use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};
use gallop::statics;
use gallop::validity::plausibility;

/// The shipped quad bundle with its ice at `theta_deg` and the wind at
/// `speed` (m/s), its tables resolved as in `meshes/`.
fn quad(theta_deg: f64, speed: f64) -> Section {
    let text = std::fs::read_to_string("meshes/quad-bundle-300m.toml").expect("shipped case");
    let ice = "angle_deg = 52.0 ";
    assert!(text.contains(ice), "the shipped quad's ice angle moved");
    let mut section = Section::from_toml(
        &text.replace(ice, &format!("angle_deg = {theta_deg} ")),
        "meshes/quad-bundle-300m.toml",
    )
    .expect("valid case");
    section.wind.as_mut().expect("a wind").speed = speed;
    section
}

fn static_state(section: &Section) -> Result<statics::StaticState, Error> {
    statics::solve_at(section, &statics::reference_lengths(section)?)
}

fn no_static_twist(result: &Result<statics::StaticState, Error>) -> bool {
    matches!(result, Err(Error::Solve(e)) if e.is_twist_divergence())
}

/// The scan ends at the first asked speed whose static twist has no
/// equilibrium: the statics solved on their own fail there with
/// [`SolveError::TwistDivergence`] and succeed at every speed before it,
/// and the scan's speeds and branches stop before it.
#[test]
fn a_scan_ends_where_the_static_twist_is_lost() {
    let speeds: Vec<f64> = (1..=25).map(f64::from).collect();
    let analysis =
        Stability::prepare(quad(15.0, 1.0), speeds[0], StabilityOptions::default()).unwrap();
    let scan = analysis
        .scan(&speeds)
        .expect("the scan ends instead of failing");
    let end = scan
        .twist_divergence_speed
        .expect("a divergence in 1..25 m/s");
    let scanned = speeds.iter().take_while(|&&u| u < end).count();
    assert_eq!(scan.speeds, speeds[..scanned]);
    assert!(scanned > 1 && scanned < speeds.len(), "{end}");
    for b in &scan.branches {
        assert_eq!(b.damping_ratio.len(), scanned);
    }
    for &u in &speeds[..scanned] {
        assert!(static_state(&quad(15.0, u)).is_ok(), "no state at {u} m/s");
    }
    let lost = static_state(&quad(15.0, end));
    assert!(no_static_twist(&lost), "{end} m/s: {:?}", lost.err());
    match lost {
        Err(Error::Solve(SolveError::TwistDivergence { reached, .. })) => {
            assert!(reached > 0.0 && reached < 1.0, "{reached}")
        }
        other => panic!("{:?}", other.err()),
    }
}

/// Where the stable branch ends before the full load but Newton from the
/// untwisted state still finds an equilibrium, the state says so and the
/// plausibility check warns, naming the wind; a stable static twist gets
/// no such warning.
#[test]
fn a_state_past_the_stable_branch_is_flagged() {
    let divergence_warning = |state: &statics::StaticState, section: &Section| {
        plausibility::check_statics(section, state)
            .iter()
            .any(|f| f.key == "wind.speed" && f.text.contains("torsional divergence"))
    };
    let (mut stable, mut past) = (0, 0);
    for theta in [0.0, 15.0, 30.0, 45.0] {
        for speed in (2..=24).step_by(2).map(f64::from) {
            let section = quad(theta, speed);
            let Ok(state) = static_state(&section) else {
                continue;
            };
            match state.twist_branch_end {
                None => stable += 1,
                Some(reached) => {
                    assert!(reached > 0.0 && reached < 1.0, "{reached}");
                    past += 1;
                }
            }
            assert_eq!(
                divergence_warning(&state, &section),
                state.twist_branch_end.is_some(),
                "θ = {theta}°, {speed} m/s"
            );
        }
    }
    assert!(stable > 0 && past > 0, "stable {stable}, past {past}");
}
