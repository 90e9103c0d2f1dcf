//! The validity guards on the Drake ACSR four-span section of issue 19
//! (`tests/cases/drake-four-span.toml`, built from published Drake data, see
//! the case file): its 15 m/s run goes slack and lifts its strings, its
//! 20 m/s run rises above its chords at peak-to-peaks of several sags; at
//! 5 m/s it stays in range. Each flag is checked against the physics it
//! stands for (a negative tension pushes the dead-end, a compressed string
//! pushes its tower up, the ratio is the envelope's peak-to-peak over the
//! sag). The amplitudes come from the damping model of the case, so they are
//! not pinned; the flags and their physics are.

use gallop::model::Section;
use gallop::transient::{Discard, Outcome, Transient};
use gallop::validity::{Guard, MAX_PEAK_TO_PEAK_OVER_SAG};
use std::path::Path;

/// The Drake case at wind speed `speed` (m/s): its transient and outcome.
fn run(speed: f64) -> (Transient, Outcome) {
    let mut section = section();
    section.wind.as_mut().unwrap().speed = speed;
    let mut transient = Transient::prepare(section).unwrap();
    transient.bounded_monitors();
    let outcome = transient.run(&mut Discard, |_| {}).unwrap();
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    (transient, outcome)
}

/// The case as shipped (15 m/s).
fn section() -> Section {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/drake-four-span.toml");
    Section::from_file(&path).unwrap()
}

#[test]
fn the_static_state_is_the_trial_runs_about_50_kn() {
    let state = gallop::statics::solve(&section()).unwrap();
    for s in &state.spans {
        let t = s.max_tension().0;
        assert!((49e3..51e3).contains(&t), "static end tension {t} N");
    }
}

#[test]
fn fifteen_metres_per_second_goes_slack_and_lifts_the_strings() {
    let (transient, o) = run(15.0);
    let v = &o.validity;
    assert!(!v.valid);
    assert!(v.tripped.contains(&Guard::Slack) && v.tripped.contains(&Guard::Uplift));
    // Slack: the least total tension is negative where and when reported,
    // and the dead-end at the span's far end is pushed (a negative
    // longitudinal pull, Rx < 0 on support 1 whose pull is +x).
    let slack: Vec<_> = v.spans.iter().filter(|s| s.slack_from.is_some()).collect();
    assert!(!slack.is_empty());
    for s in &slack {
        assert!(s.min_tension.value < 0.0, "{s:?}");
        assert!(s.slack_from.unwrap() <= s.min_tension.time);
        let length = transient.state.spans[s.span - 1].length();
        assert!((0.0..=length).contains(&s.min_tension.at), "{s:?}");
    }
    assert!(o.reactions[0].run.min[0] < 0.0, "{:?}", o.reactions[0].run);
    assert!(o.reactions[4].run.max[0] > 0.0, "{:?}", o.reactions[4].run);
    // Uplift: a compressed string, and its tower pushed up (Rz > 0: the
    // strings hang nearly vertical, so compression along them is upward).
    let lifted: Vec<_> = (v.strings.iter())
        .filter(|s| s.compression_from.is_some())
        .collect();
    assert!(!lifted.is_empty());
    for s in lifted {
        assert!(s.static_axial > 0.0 && s.min_axial.value < 0.0, "{s:?}");
        let r = &o.reactions[s.support - 1];
        assert_eq!(r.kind, "suspension");
        assert!(r.run.max[2] > 0.0, "support {}: {:?}", s.support, r.run);
    }
    // One warning per tripped place, naming the span or support and a time.
    assert!(v.warnings.iter().any(|w| w.starts_with("span ")
        && w.contains(": slack from t = ")
        && w.contains("not yet available")));
    assert!(v
        .warnings
        .iter()
        .any(|w| w.starts_with("support ") && w.contains("in compression from t = ")));
}

#[test]
fn twenty_metres_per_second_rises_above_the_chord() {
    let (transient, o) = run(20.0);
    let v = &o.validity;
    assert!(v.tripped.contains(&Guard::Chord) && v.tripped.contains(&Guard::Amplitude));
    let envelopes = o.envelope.spans();
    for s in &v.spans {
        // The ratio is the span envelope's peak-to-peak over the static sag.
        let ptp = envelopes[s.span - 1].last.unwrap().vertical_peak_to_peak;
        let sag = transient.state.spans[s.span - 1].sag();
        let ratio = s.peak_to_peak_over_sag.unwrap();
        assert!((ratio - ptp / sag).abs() < 1e-12 * ratio);
        if let Some(t) = s.chord_from {
            assert!(
                s.above_chord.value > 0.0 && t <= s.above_chord.time,
                "{s:?}"
            );
            // Above the chord, the node rose by more than its depth below
            // it: well over a tenth of the sag.
            assert!(envelopes[s.span - 1].max_up > 0.1 * sag);
        }
    }
    assert!(v.spans.iter().any(|s| s.chord_from.is_some()));
    assert!(v.spans.iter().any(|s| s
        .peak_to_peak_over_sag
        .is_some_and(|r| r > MAX_PEAK_TO_PEAK_OVER_SAG)));
}

#[test]
fn five_metres_per_second_stays_in_range() {
    let (_, o) = run(5.0);
    let v = &o.validity;
    assert!(v.valid, "{:?}", v.warnings);
    for s in &v.spans {
        assert!(s.min_tension.value > 0.0 && s.slack_from.is_none());
        assert!(s.above_chord.value < 0.0 && s.chord_from.is_none());
        assert!(s.peak_to_peak_over_sag.unwrap() <= MAX_PEAK_TO_PEAK_OVER_SAG);
    }
    for s in &v.strings {
        assert!(s.min_axial.value > 0.0 && s.compression_from.is_none());
    }
}
