//! Suspension strings in the nonlinear geometry (issue 22): the spans
//! between two dead-ends form one chain through their clamps, each clamp
//! hung from its hinge by a stiff tension-only bar (src/nonlinear/strings.rs).
//!
//! - Statics: the chain's equilibrium is the elastic catenary with string
//!   swing that `gallop static` solves (`statics::solve`: each span an exact
//!   elastic catenary, Irvine, *Cable Structures*, MIT Press 1981, §2.2,
//!   each string a rigid pendulum in moment balance), by another path, up
//!   to the chain's discretisation error, which falls as h².
//! - Small amplitude: the chain's linearisation about that state is the
//!   linear model's (Irvine & Caughey 1974 for the spans; the linear model's
//!   string is the rigid pendulum of `element::pendulum`), so a mode start of
//!   1 cm vibrates at the linear mode's frequency (validation 1 of issue 22
//!   with strings, asserted to its 0.3 %), in-plane up to the shallow-cable
//!   approximation of the linear model, of order (sag/span)².
//! - Energy: without wind and damping the energy-momentum step keeps the
//!   chain's energy, strings included, to round-off (Gonzalez 1996).

use gallop::mesh::Family;
use gallop::model::Section;
use gallop::nonlinear::newmark::{Newmark, Rule};
use gallop::nonlinear::run::{run_into, Sample, SampleSink};
use gallop::nonlinear::{self, strings};
use gallop::statics;
use gallop::transient::Transient;
use std::f64::consts::PI;
use std::sync::atomic::AtomicBool;

/// The shipped three-span section (two suspension strings, unequal spans
/// and heights, ice on span 2 only, so the strings swing along the line)
/// without its wind, at `elements` elements per span.
fn windless_three_spans(elements: usize) -> Section {
    let text = include_str!("../meshes/three-span-section.toml");
    let (head, tail) = text.split_at(text.find("[aero]").unwrap());
    let text = format!("{head}{}", &tail[tail.find("[solver]").unwrap()..]).replace(
        "elements_per_span = 100",
        &format!("elements_per_span = {elements}"),
    );
    Section::from_toml(&text, "three spans").unwrap()
}

/// The largest errors of the chain's equilibrium against `gallop static`'s
/// state at `elements` elements per span: (clamp position m, mid-span
/// height m, span horizontal tension N).
fn static_errors(elements: usize) -> (f64, f64, f64) {
    let section = windless_three_spans(elements);
    let state = statics::solve(&section).unwrap();
    let chains = strings::section_chains(&section, &state);
    assert_eq!(chains.len(), 1, "one chain through both clamps");
    let chain = &chains[0];
    assert_eq!(chain.strings.len(), 2);
    let u = nonlinear::equilibrium(chain).unwrap();
    let distance = |a: [f64; 3], b: [f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let clamp = (chain.strings.iter())
        .map(|s| distance(chain.position(&u, s.node), state.supports[s.support].clamp))
        .fold(0.0, f64::max);
    let (mut height, mut horizontal) = (0.0_f64, 0.0_f64);
    for part in &chain.parts {
        let span = &state.spans[part.span];
        let mid = chain.position(&u, part.elements.start + elements / 2);
        let exact = span.point(0.5 * span.catenary.unstretched_length);
        height = height.max((mid[2] - exact.z).abs());
        let first = part.elements.start;
        let (a, b) = (chain.position(&u, first), chain.position(&u, first + 1));
        let (t, _) = chain.tension(&u, first);
        let h = t * (b[0] - a[0]) / distance(a, b);
        horizontal = horizontal.max((h - span.catenary.horizontal).abs());
    }
    (clamp, height, horizontal)
}

/// Goal: with two suspension strings the chain's equilibrium reproduces
/// `gallop static`'s clamps (the strings' swing), mid-span heights and
/// horizontal tensions, within a discretisation error that falls by 4 (h²)
/// from 100 to 200 elements per span.
#[test]
fn statics_with_strings_match_gallop_static_as_h_squared() {
    let coarse = static_errors(100);
    let fine = static_errors(200);
    eprintln!(
        "100 elements: clamp {:.3e} m, mid-span {:.3e} m, H {:.3e} N",
        coarse.0, coarse.1, coarse.2
    );
    eprintln!(
        "200 elements: clamp {:.3e} m, mid-span {:.3e} m, H {:.3e} N",
        fine.0, fine.1, fine.2
    );
    assert!(coarse.1 < 1e-3 && coarse.2 < 1e-4 * 25000.0, "{coarse:?}");
    for (c, f) in [(coarse.0, fine.0), (coarse.1, fine.1), (coarse.2, fine.2)] {
        let order = (c / f).log2();
        assert!(
            (order - 2.0).abs() < 0.15,
            "order {order} ({c:.3e} → {f:.3e})"
        );
    }
}

/// A two-span section with one suspension string (spans 280 and 350 m,
/// unequal so that no two modes are degenerate), windless, stepped by
/// Newmark in the nonlinear geometry with the `[initial]` keys `initial`;
/// undamped, or with `damped` the Rayleigh damping of [`AXIAL_DAMPING`].
/// `shallower` = a scales H by a and EA by a³: Irvine's λ² (and so the
/// linear model's mode shapes and ω/ω₀) stay, sag/span falls as 1/a.
fn two_spans(initial: &str, duration: f64, damped: bool, shallower: f64) -> String {
    let damping = if damped { AXIAL_DAMPING } else { "ratio = 0.0" };
    let (ea, horizontal) = (1.0e8 * shallower.powi(3), 25000.0 * shallower);
    format!(
        "title = \"two spans and a string\"\n\
         [conductor]\ndiameter = 0.03556\nmass_per_length = 2.375\nea = {ea}\n\
         [[support]]\nx = 0.0\nz = 30.0\nkind = \"dead-end\"\n\
         [[support]]\nx = 280.0\nz = 36.0\nkind = \"suspension\"\ninsulator_length = 3.0\n\
         insulator_mass = 80.0\n\
         [[support]]\nx = 630.0\nz = 32.0\nkind = \"dead-end\"\n\
         [tension]\nhorizontal = {horizontal}\n[mesh]\nelements_per_span = 100\n\
         [damping]\n{damping}\n\
         [solver]\nscheme = \"newmark\"\ngeometry = \"nonlinear\"\ndt = 0.01\nduration = {duration}\n\
         [initial]\n{initial}\n"
    )
}

/// Rayleigh damping of ratio 0.3 at 1e-4 Hz and 100 Hz: α = 3.8e-4 1/s,
/// β = 9.5e-4 s, so ζ = 7e-4 at the lowest modes (their frequency moves by
/// ζ²/2 = 2.5e-7) while the chain's axial waves (68 rad/s and up) die out in
/// a few seconds. A mode start of the linear model has no motion of the
/// interior nodes along the span (the linear model condenses the stretch),
/// so in the chain it stretches the bars unevenly at first order: undamped,
/// those axial waves keep the mean tension off and the in-plane frequency
/// 0.6 % high, with or without a string (measured: 5.96e-3 with the string,
/// 5.68e-3 with a dead-end in its place).
const AXIAL_DAMPING: &str = "ratio = 0.3\nmodel = \"rayleigh\"\nanchors_hz = [1e-4, 100.0]";

/// Keeps every sample's displacement of every node along one axis.
struct History {
    axis: usize,
    t: Vec<f64>,
    displacement: Vec<Vec<f64>>,
}

impl SampleSink for History {
    fn sample(&mut self, s: &Sample) -> Result<(), gallop::error::Error> {
        self.t.push(s.t);
        self.displacement
            .push(s.displacement.iter().map(|d| d[self.axis]).collect());
        Ok(())
    }
}

/// rad/s, the frequency of the nonlinear run started along the linear
/// model's first mode of `family` (1 cm), from ten periods of upward zero
/// crossings at the node the mode moves most; and the linear frequency.
fn frequencies(family: Family, shallower: f64) -> (f64, f64) {
    let probe = Transient::prepare(
        Section::from_toml(&two_spans("", 1.0, false, shallower), "two").unwrap(),
    )
    .unwrap();
    let (index, mode) = (probe.modes.modes.iter().enumerate())
        .find(|(_, m)| m.family == family)
        .unwrap();
    let omega = mode.omega;
    let periods = 10.5;
    let initial = format!("kind = \"mode\"\nmode = {}\namplitude = 0.01", index + 1);
    let duration = (periods * 2.0 * PI / omega * 100.0).ceil() / 100.0;
    let case = two_spans(&initial, duration, true, shallower);
    let transient = Transient::prepare(Section::from_toml(&case, "two").unwrap()).unwrap();
    let axis = if family == Family::InPlane { 2 } else { 1 };
    let mut history = History {
        axis,
        t: Vec::new(),
        displacement: Vec::new(),
    };
    run_into(&transient, &AtomicBool::new(false), &mut history).unwrap();
    let start = &history.displacement[0];
    let node = (0..start.len())
        .max_by(|&a, &b| start[a].abs().total_cmp(&start[b].abs()))
        .unwrap();
    let sign = start[node].signum();
    let x = |k: usize| sign * history.displacement[k][node];
    let mut crossings = Vec::new();
    for k in 1..history.t.len() {
        let (a, b) = (x(k - 1), x(k));
        if a < 0.0 && b >= 0.0 {
            crossings.push(history.t[k] - (history.t[k] - history.t[k - 1]) * b / (b - a));
        }
    }
    assert!(crossings.len() >= 10, "{} crossings", crossings.len());
    let period = (crossings[9] - crossings[0]) / 9.0;
    (2.0 * PI / period, omega)
}

/// Goal: a 1 cm start along the linear model's first out-of-plane mode of
/// a two-span section with a string vibrates at that mode's frequency
/// within 0.3 % in the nonlinear geometry (with the axial waves of the
/// start damped: [`AXIAL_DAMPING`]). Measured: 6.5e-5.
#[test]
fn small_amplitude_out_of_plane_frequency_with_a_string_is_the_linear_models() {
    let (nonlinear, linear) = frequencies(Family::OutOfPlane, 1.0);
    let difference = nonlinear / linear - 1.0;
    eprintln!("linear {linear:.6} rad/s, nonlinear {nonlinear:.6} rad/s: {difference:.3e}");
    assert!(difference.abs() < 3e-3, "{difference}");
}

/// Goal: the same for the first in-plane mode, on a span shallow enough.
/// The linear model is Irvine's shallow cable: in-plane it drops terms of
/// relative order (sag/span)² that the chain keeps (the interior nodes'
/// chord-wise motion and its inertia, the geometric stiffness of a bar
/// turning at fixed length; `tests/nonlinear_small_amplitude.rs` matches
/// that gap on a single span with an independent estimate). So the gap must
/// fall by 4 when sag/span halves at the same λ² (order 2 within 0.3), and
/// be within the 0.3 % at half the shipped sag/span (H 50 kN,
/// EA 8e8 N: sag/span 0.020 on the 350 m span). Measured: 6.02e-3
/// (1.104660 against 1.098051 rad/s) at H 25 kN, where the 0.3 % is not
/// met; 1.62e-3 (1.499231 against 1.496811 rad/s) at H 50 kN; order 1.90.
#[test]
fn small_amplitude_in_plane_frequency_with_a_string_is_the_linear_models() {
    let mut gaps = Vec::new();
    for shallower in [1.0, 2.0] {
        let (nonlinear, linear) = frequencies(Family::InPlane, shallower);
        let difference = nonlinear / linear - 1.0;
        eprintln!(
            "H × {shallower}: linear {linear:.6} rad/s, nonlinear {nonlinear:.6} rad/s: {difference:.3e}"
        );
        gaps.push(difference);
    }
    let order = (gaps[0] / gaps[1]).log2();
    assert!((order - 2.0).abs() < 0.3, "order {order} ({gaps:?})");
    assert!(gaps[1].abs() < 3e-3, "{}", gaps[1]);
}

/// Goal: without wind or damping, the energy-momentum step keeps the
/// energy of the two-span chain with its string (kinetic + strain of bars
/// and string − the dead load's work, the string's half weight included)
/// to 1e-9 of the oscillation's energy over 60 s of a 1 m/s start, and the
/// string stays taut.
#[test]
fn the_energy_step_keeps_the_energy_with_a_string() {
    let section = Section::from_toml(&two_spans("", 1.0, false, 1.0), "two").unwrap();
    let state = statics::solve(&section).unwrap();
    let chain = strings::section_chains(&section, &state).remove(0);
    let rest = nonlinear::equilibrium(&chain).unwrap();
    // 1 m/s up, a half sine over each span's nodes (the clamp at rest).
    let per_span = section.elements_per_span;
    let mut v = vec![0.0; chain.dofs()];
    for k in 1..chain.elements() {
        let s = (PI * (k % per_span) as f64 / per_span as f64).sin();
        for i in 0..3 {
            v[3 * (k - 1) + i] = s * chain.up[i];
        }
    }
    let mut run = Newmark::new(chain, 0.01, (rest.clone(), v), &rest, (0.0, 0.0))
        .with_rule(Rule::EnergyMomentum);
    let at_rest = {
        let c = &run.chain;
        c.strain_energy(&rest) - c.load_work(&rest)
    };
    let e0 = run.energy();
    let mut worst = 0.0_f64;
    let mut least_string = f64::INFINITY;
    for _ in 0..6000 {
        run.step().unwrap();
        worst = worst.max((run.energy() - e0).abs());
        least_string = least_string.min(run.chain.string_state(&run.u, 0).0);
    }
    let oscillation = e0 - at_rest;
    eprintln!(
        "energy error {worst:.3e} J of {oscillation:.3e} J ({:.3e}); least string tension {least_string:.1} N",
        worst / oscillation
    );
    assert!(worst < 1e-9 * oscillation, "{worst} of {oscillation}");
    assert!(least_string > 0.0);
}
