//! The linear model's least tension and its slack count (`min_tension`,
//! `slack_per_span`), on the issue-22 reference span released from the
//! velocity 3 m/s · sin(πx/l): the start at which OpenSees's corotational
//! truss goes into compression (tests/reference/opensees_span.json) and
//! the linear model does too.
//!
//! Reference: in the linear model the horizontal component of every
//! element's tension is the same, H + h (the span's static H plus its added
//! chord tension h), so every element's tension is T_e (1 + h/H) and all of
//! them reach zero together when h ≤ −H. The slack count is then the number
//! of elements times the samples with h ≤ −H, and the least tension is the
//! largest static tension (the support's, H cosh(w l / 2H) on the elastic
//! catenary of a level span, Irvine 1981 §1.4) times 1 + h_min/H.

mod cli_common;

use gallop::model::Section;
use gallop::transient::{Sink, Transient};

const ELEMENTS: usize = 100;
const H: f64 = 25_000.0;

fn case(v0: f64) -> String {
    include_str!("reference/span-300m.toml")
        .replace("elements_per_span = 200", "elements_per_span = 100")
        + "[solver]\nscheme = \"newmark\"\ndt = 0.01\nduration = 20.0\n"
        + &format!("[initial]\nkind = \"velocity\"\namplitude = {v0}\n")
}

/// The span's added tension h (N) at every sample.
#[derive(Default)]
struct Added(Vec<f64>);

impl Sink for Added {
    fn sample(
        &mut self,
        _: f64,
        _: &[f64],
        _: &[f64],
        h: &[f64],
    ) -> Result<(), gallop::error::Error> {
        self.0.push(h[0]);
        Ok(())
    }
}

fn run(v0: f64) -> (gallop::transient::Outcome, Vec<f64>) {
    let mut run = Transient::prepare(Section::from_toml(&case(v0), "slack").unwrap()).unwrap();
    let mut added = Added::default();
    let outcome = run.run(&mut added, |_| {}).unwrap();
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    (outcome, added.0)
}

/// N, the static support tension of the reference span: H cosh(w l / 2H)
/// (the inextensible catenary; EA = 1e8 N stretches it by 2.5e-4, far below
/// the 1e-3 the test allows).
fn support_tension() -> f64 {
    let w = 2.375 * 9.80665;
    H * (w * 300.0 / (2.0 * H)).cosh()
}

/// Goal: V₀ = 3 m/s takes the linear span into compression; min_tension and
/// the slack element-steps follow from h alone as the module says.
#[test]
fn large_release_goes_slack_and_is_counted() {
    let (outcome, h) = run(3.0);
    let slack_samples = h.iter().filter(|&&h| h <= -H).count();
    assert!(
        slack_samples > 0,
        "h never reached -H: least {}",
        h.iter().cloned().fold(f64::INFINITY, f64::min)
    );
    assert_eq!(outcome.slack_per_span(), vec![ELEMENTS * slack_samples]);
    let h_min = h.iter().cloned().fold(f64::INFINITY, f64::min);
    let expected = support_tension() * (1.0 + h_min / H);
    let min = outcome.min_tension();
    assert!(min < 0.0);
    assert!(
        (min - expected).abs() < 1e-3 * support_tension(),
        "min tension {min} N against {expected} N"
    );
    assert_eq!(outcome.min_tension_per_span(), vec![min]);
}

/// Goal: at V₀ = 0.05 m/s nothing goes slack and the least tension is the
/// mid-span's H (1 + h_min/H) > 0.
#[test]
fn small_release_stays_taut() {
    let (outcome, h) = run(0.05);
    assert_eq!(outcome.slack_per_span(), vec![0]);
    let h_min = h.iter().cloned().fold(f64::INFINITY, f64::min);
    let min = outcome.min_tension();
    assert!(
        (min - H * (1.0 + h_min / H)).abs() < 1e-3 * H,
        "min tension {min} N against {} N",
        H * (1.0 + h_min / H)
    );
}

/// Goal: `gallop run` shows both in its table and in `--json`.
#[test]
fn run_reports_min_tension_and_slack() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("transient_slack");
    let path = cli_common::write_case(&dir, &case(3.0));
    let path = path.to_str().unwrap();
    let (code, out, err) = cli_common::gallop(&["run", path, "--json", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let slack = json["slack_per_span"][0].as_u64().unwrap();
    assert!(
        slack > 0 && slack.is_multiple_of(ELEMENTS as u64),
        "{slack}"
    );
    let min = json["min_tension"].as_f64().unwrap();
    assert!(min < 0.0);
    assert_eq!(json["min_tension_per_span"][0].as_f64(), Some(min));
    let (code, out, err) = cli_common::gallop(&["run", path, "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let line = out.lines().find(|l| l.starts_with("min tension")).unwrap();
    assert!(
        line.contains(&format!(
            "slack element-steps (tension <= 0) {slack} (span 1: {slack})"
        )),
        "{line}"
    );
}
