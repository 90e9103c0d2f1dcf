//! Several starts of one run (`gallop run --starts K`, `gallop sweep
//! --starts K`): the starts in parallel give the bits of the starts run one
//! by one, the comparison flags starts that disagree and passes starts that
//! agree, and a bad K is refused.

use gallop::model::Section;
use gallop::transient::{Start, StartSummary, StartsReport, Transient};

mod cli_common;
use cli_common::{gallop, three_span_case};

/// The shipped three-span case shortened to `duration` s.
fn shipped(duration: f64) -> Transient {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/meshes/three-span-section.toml"
    );
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("duration = 300.0", &format!("duration = {duration:.1}"));
    let section = Section::from_toml(&text, path).unwrap();
    let mut t = Transient::prepare(section).unwrap();
    t.bounded_monitors();
    t
}

#[test]
fn the_starts_are_the_half_sine_then_the_lowest_modes_of_each_family() {
    let t = shipped(10.0);
    let starts = t.starts();
    assert_eq!(starts.len(), 1 + t.modes.modes.len());
    assert_eq!(starts[0], Start::HalfSine);
    let family = |s: Start| match s {
        Start::Mode(i) => t.modes.modes[i].family,
        Start::HalfSine => unreachable!(),
    };
    let lowest = |f| t.modes.modes.iter().position(|m| m.family == f).unwrap();
    use gallop::mesh::Family;
    assert_eq!(starts[1], Start::Mode(lowest(Family::InPlane)));
    assert_eq!(starts[2], Start::Mode(lowest(Family::OutOfPlane)));
    assert_eq!(family(starts[1]), Family::InPlane);
    // Every mode once.
    let mut modes: Vec<usize> = (starts[1..].iter())
        .map(|s| match s {
            Start::Mode(i) => *i,
            Start::HalfSine => unreachable!(),
        })
        .collect();
    modes.sort_unstable();
    assert_eq!(modes, (0..t.modes.modes.len()).collect::<Vec<_>>());
}

#[test]
fn starts_in_parallel_give_the_bits_of_starts_one_by_one() {
    faer::set_global_parallelism(faer::Par::Seq);
    let t = shipped(40.0);
    let starts = &t.starts()[..4];
    let parallel = t.run_starts(starts, true, || {}).unwrap();
    let serial = t.run_starts(starts, false, || {}).unwrap();
    // And each as a plain run of the case with that initial shape.
    let plain: Vec<_> = (starts.iter())
        .map(|&s| {
            t.from_start(s)
                .run(&mut gallop::transient::Discard, |_| {})
                .unwrap()
        })
        .collect();
    for ((p, s), q) in parallel.iter().zip(&serial).zip(&plain) {
        for other in [s, q] {
            assert_eq!(p.steps, other.steps);
            assert_eq!(p.max_tension, other.max_tension);
            assert_eq!(p.envelope.spans(), other.envelope.spans());
            for (a, b) in p.monitors.iter().zip(&other.monitors) {
                assert_eq!(a.vertical, b.vertical);
                assert_eq!(a.horizontal, b.horizontal);
            }
        }
    }
    // The starts differ from one another (else the test proves nothing).
    assert_ne!(
        parallel[0].monitors[1].vertical,
        parallel[1].monitors[1].vertical
    );
}

/// A start's summary with only what the comparison reads.
fn summary(index: usize, peak_to_peak: f64, loops: usize, failed: bool) -> StartSummary {
    StartSummary {
        index,
        shape: format!("start {index}"),
        mode: None,
        failure: failed.then(|| "diverged".to_string()),
        span: Some(2),
        vertical_peak_to_peak: Some(peak_to_peak),
        loops: Some(loops),
        orbit: None,
        max_tension: 0.0,
    }
}

#[test]
fn the_sensitive_flag_trips_on_disagreeing_starts_only() {
    // Within 20 %: 10.0 and 8.1 m are 19 % apart, in the same loops.
    let robust = StartsReport::new(vec![summary(1, 8.1, 2, false), summary(2, 10.0, 2, false)]);
    assert!(!robust.sensitive, "{:?}", robust.sensitivity);
    assert_eq!(robust.worst_start, 2);
    // 21 % apart.
    let apart = StartsReport::new(vec![summary(1, 10.0, 2, false), summary(2, 7.9, 2, false)]);
    assert!(apart.sensitive);
    assert_eq!(apart.worst_start, 1);
    // The same amplitude in other loops.
    let loops = StartsReport::new(vec![summary(1, 10.0, 2, false), summary(2, 10.0, 3, false)]);
    assert!(loops.sensitive);
    // One start diverged, the other did not: the worst is the one that ran.
    let failed = StartsReport::new(vec![summary(1, 99.0, 1, true), summary(2, 5.0, 1, false)]);
    assert!(failed.sensitive);
    assert_eq!(failed.worst_start, 2);
    // Nothing gallops (below a millimetre everywhere): no disagreement.
    let still = StartsReport::new(vec![summary(1, 1e-5, 0, false), summary(2, 4e-4, 1, false)]);
    assert!(!still.sensitive);
}

/// The shipped case at 300 s lands on different orbits from different
/// starts (measured: 7.10 m in 3 loops from the half sine, 0.07 to 2.3 m
/// from the lowest modes, which have not grown as far): sensitive, and the
/// summary is the worst start's.
#[test]
fn gallop_run_starts_reports_every_start_and_the_worst() {
    let (_, case) = three_span_case("transient_starts", "run", |t| t);
    let (code, stdout, stderr) =
        gallop(&["run", case.to_str().unwrap(), "--starts", "3", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let starts = v["starts"].as_array().unwrap();
    assert_eq!(starts.len(), 3);
    assert_eq!(starts[0]["shape"], "half sine");
    let amplitude = |s: &serde_json::Value| s["vertical_peak_to_peak"].as_f64().unwrap();
    let worst = v["worst_start"].as_u64().unwrap() as usize;
    let largest = starts.iter().map(amplitude).fold(0.0, f64::max);
    assert_eq!(amplitude(&starts[worst - 1]), largest);
    // The summary's span envelopes are the worst start's.
    let spans = v["spans"].as_array().unwrap();
    let widest = spans
        .iter()
        .map(|e| e["vertical_peak_to_peak"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert_eq!(widest, largest);
    let least = starts.iter().map(amplitude).fold(f64::INFINITY, f64::min);
    assert!((largest - least) / largest > 0.2);
    assert_eq!(v["sensitive"], true);
    assert!(v["sensitivity"].as_str().unwrap().contains("apart"));
}

#[test]
fn a_bad_number_of_starts_exits_2() {
    let (_, case) = three_span_case("transient_starts", "bad", |t| t);
    let case = case.to_str().unwrap();
    for k in ["0", "22", "two"] {
        let (code, _, stderr) = gallop(&["run", case, "--starts", k]);
        assert_eq!(code, 2, "--starts {k}: {stderr}");
        assert!(stderr.contains("--starts"), "{stderr}");
    }
    // A model with fewer modes than asked: named by the option, exit 2.
    let (_, small) = three_span_case("transient_starts", "small", |t| {
        t.replace("elements_per_span = 100", "elements_per_span = 2")
    });
    let (code, _, stderr) = gallop(&["run", small.to_str().unwrap(), "--starts", "21"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--starts 21"), "{stderr}");
}

/// `gallop sweep --starts 2`: every row is the worse of its two starts, with
/// the columns that say so; without --starts those columns are empty.
#[test]
fn a_sweep_takes_starts_and_reports_the_worst_per_row() {
    let (dir, case) = three_span_case("transient_starts", "sweep", |t| {
        t.replace("duration = 300.0", "duration = 40.0")
    });
    let out = dir.join("sweep.csv");
    let args = [
        "sweep",
        case.to_str().unwrap(),
        "--wind",
        "10:14:4",
        "--quiet",
    ];
    let (code, _, stderr) = gallop(
        &[
            &args[..],
            &["--starts", "2", "--out", out.to_str().unwrap()],
        ]
        .concat(),
    );
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 2);
    for row in &rows {
        assert_eq!(row[col("status")], "ok");
        let number = |name: &str| row[col(name)].parse::<f64>().unwrap();
        assert_eq!(number("starts"), 2.0);
        assert!([1.0, 2.0].contains(&number("worst_start")));
        assert!(["true", "false"].contains(&row[col("sensitive")].as_str()));
    }
    // The row of the first wind speed is the worse of that case's two runs.
    let peak = |row: &Vec<String>| {
        row[col("envelope_vertical_peak_to_peak_m")]
            .parse::<f64>()
            .unwrap()
    };
    let one = dir.join("one.csv");
    let (code, _, stderr) = gallop(&[&args[..], &["--out", one.to_str().unwrap()]].concat());
    assert_eq!(code, 0, "{stderr}");
    let single = std::fs::read_to_string(&one).unwrap();
    let first: Vec<String> = (single.lines().filter(|l| !l.starts_with('#')))
        .nth(1)
        .unwrap()
        .split(',')
        .map(String::from)
        .collect();
    assert!(peak(&rows[0]) >= peak(&first));
    assert_eq!(first[col("starts")], "");
    assert_eq!(first[col("sensitive")], "");
    // Too many starts: exit 2.
    let (code, _, stderr) = gallop(
        &[
            &args[..],
            &["--starts", "30", "--out", out.to_str().unwrap()],
        ]
        .concat(),
    );
    assert_eq!(code, 2, "{stderr}");
}
