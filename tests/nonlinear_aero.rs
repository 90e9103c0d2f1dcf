//! The aerodynamic load of the nonlinear chain, in each bar's current frame
//! (`src/nonlinear/aero.rs`).
//!
//! - On one bar: the section force of the relative wind normal to the bar
//!   (the independence principle of yawed cylinders: only the normal
//!   component U cos ψ of the wind loads the section, so the drag scales as
//!   cos² ψ; checked here by hand-written geometry), turned with the bar, and
//!   for a bar along the line exactly the linear path's force.
//! - Issue 22, validation 1: at small amplitude (1 mm) the galloping growth
//!   rate and the frequency of the nonlinear run are the linear run's within
//!   0.3 %. Reference: the linear transient of the same case (the linear
//!   model is the nonlinear one's small-amplitude limit), both measured the
//!   same way; the stability scan's Re λ is printed beside them. HHT with
//!   α = 0 is the trapezoidal rule written as HHT's weighted balance, so it
//!   must step the wind as Newmark does (to round-off), and RK4, which takes
//!   the wind at every stage, must grow at the same rate.

mod stability_support;

use gallop::aero::span_aerodynamics;
use gallop::mesh::{DofKind, Family};
use gallop::modal::Symmetry;
use gallop::model::Section;
use gallop::nonlinear::aero::BarAero;
use gallop::nonlinear::newmark::{Newmark, Rule};
use gallop::nonlinear::rk4::Rk4;
use gallop::nonlinear::{equilibrium, Chain};
use gallop::stability::{Stability, StabilityOptions};
use gallop::transient::{Sink, Transient};
use stability_support::{level_span, sine_lift};

/// m/s: a galloping wind for the sine-lift table (dC_L/dα + C_D = −1: the
/// in-plane motion grows at ½ρDU/(2m) without structural damping).
const WIND: f64 = 10.0;
const ELEMENTS: usize = 60;
const DT: f64 = 0.01;
const DURATION: f64 = 40.0;

/// The stability tests' 300 m Drake span, galloping, undamped, with
/// `initial` as its `[initial]` keys.
fn section(initial: &str) -> Section {
    let text = level_span(&sine_lift(1.0, -2.0), ELEMENTS, 0.0, WIND, DURATION)
        + &format!("[initial]\n{initial}\n");
    Section::from_toml(&text, "galloping span").unwrap()
}

/// Goal: a bar along the line gets the linear path's section force times
/// its length; a bar yawed by ψ in the horizontal plane sees the wind's
/// normal part U cos ψ (drag ∝ cos² ψ, along the normal in the horizontal
/// plane); a bar pitched in the vertical plane of the line keeps the drag
/// along y and turns the lift normal to itself.
#[test]
fn the_bar_force_is_the_section_force_of_the_normal_wind() {
    let section = section("kind = \"perturbation\"");
    let wind = section.wind.unwrap();
    let global = span_aerodynamics(&section).unwrap()[0].global(&wind);
    let aero = BarAero::of_span(&section, 0).unwrap();
    let l = 5.0;
    let [fy, fz] = global.force(0.0, 0.0);
    let along = aero.bar_force([l, 0.0, 0.0], [0.0; 3]);
    for (got, want) in along.iter().zip([0.0, l * fy, l * fz]) {
        assert!((got - want).abs() <= 1e-12 * l * fy.abs(), "{along:?}");
    }
    // Yawed by ψ: the wind normal to the bar is U cos ψ along (−sin ψ,
    // cos ψ, 0); at rest α is still θ (the normal wind is horizontal).
    let psi = 0.3_f64;
    let (s, c) = psi.sin_cos();
    let yawed = aero.bar_force([l * c, l * s, 0.0], [0.0; 3]);
    let scale = c * c;
    let want = [-s * l * fy * scale, c * l * fy * scale, l * fz * scale];
    for (got, want) in yawed.iter().zip(want) {
        assert!(
            (got - want).abs() <= 1e-9 * l * fy.abs(),
            "{yawed:?} against {want:?}"
        );
    }
    // Pitched by χ in the (x, z) plane: the wind (along y) stays normal.
    let chi = 0.2_f64;
    let (s, c) = chi.sin_cos();
    let pitched = aero.bar_force([l * c, 0.0, l * s], [0.0; 3]);
    let want = [-s * l * fz, l * fy, c * l * fz];
    for (got, want) in pitched.iter().zip(want) {
        assert!(
            (got - want).abs() <= 1e-9 * l * fy.abs(),
            "{pitched:?} against {want:?}"
        );
    }
    // Moving down at w: the relative wind comes from below, as in the
    // linear path's force.
    let w = 0.7;
    let moving = aero.bar_force([l, 0.0, 0.0], [0.0, 0.0, -w]);
    let [gy, gz] = global.force(0.0, -w);
    assert!((moving[1] - l * gy).abs() <= 1e-12 * l * fy.abs());
    assert!((moving[2] - l * gz).abs() <= 1e-12 * l * fy.abs());
}

/// Mid-span in-plane displacement and velocity over time.
#[derive(Default)]
struct Record {
    t: Vec<f64>,
    w: Vec<f64>,
    rate: Vec<f64>,
}

impl Record {
    fn push(&mut self, t: f64, w: f64, rate: f64) {
        self.t.push(t);
        self.w.push(w);
        self.rate.push(rate);
    }

    /// 1/s, half the least-squares slope of ln(ẇ² + ω² w²) over the record.
    fn growth_rate(&self, omega: f64) -> f64 {
        let y: Vec<f64> = (self.w.iter().zip(&self.rate))
            .map(|(w, r)| (r * r + omega * omega * w * w).ln())
            .collect();
        let n = y.len() as f64;
        let (mx, my) = (self.t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
        let sxy: f64 = self
            .t
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - mx) * (b - my))
            .sum();
        let sxx: f64 = self.t.iter().map(|a| (a - mx).powi(2)).sum();
        0.5 * sxy / sxx
    }

    /// rad/s, from the upward zero crossings of w (first to last).
    fn frequency(&self) -> f64 {
        let mut crossings = Vec::new();
        for i in 1..self.w.len() {
            let (a, b) = (self.w[i - 1], self.w[i]);
            if a < 0.0 && b >= 0.0 {
                crossings.push(self.t[i] - (self.t[i] - self.t[i - 1]) * b / (b - a));
            }
        }
        let periods = (crossings.len() - 1) as f64;
        2.0 * std::f64::consts::PI * periods / (crossings[crossings.len() - 1] - crossings[0])
    }
}

/// The linear run's mid-span in-plane DOF.
struct MidSpan {
    dof: usize,
    record: Record,
}

impl Sink for MidSpan {
    fn sample(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        _: &[f64],
    ) -> Result<(), gallop::error::Error> {
        self.record.push(t, q[self.dof], v[self.dof]);
        Ok(())
    }
}

/// Goal (issue 22, validation 1): started at 1 mm of the first in-plane
/// mode's amplitude (as a velocity ω · 1 mm · sin(πx/l)), the nonlinear
/// chain in a galloping wind grows at the linear run's rate and vibrates at
/// its frequency, both within 0.3 %, under Newmark and under the
/// energy-momentum step.
#[test]
fn small_amplitude_galloping_grows_at_the_linear_rate() {
    let probe = Transient::prepare(section("kind = \"perturbation\"")).unwrap();
    let omega = (probe.modes.modes.iter())
        .find(|m| m.family == Family::InPlane && m.symmetry == Symmetry::Symmetric)
        .unwrap()
        .omega;
    let v0 = omega * 1e-3;
    let section = section(&format!("kind = \"velocity\"\namplitude = {v0}"));

    let mut linear = Transient::prepare(section.clone()).unwrap();
    let mesh = &linear.model.mesh;
    let node = mesh.spans[0].nodes.start + ELEMENTS / 2;
    let dof = mesh.dofs.dof(node, DofKind::InPlane).unwrap();
    let mut sink = MidSpan {
        dof,
        record: Record::default(),
    };
    let outcome = linear.run(&mut sink, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    let linear_record = sink.record;

    let span = &linear.state.spans[0];
    let chain = Chain::new(span, ELEMENTS, section.conductor.ea).with_aero(
        BarAero::of_span(&section, 0).unwrap(),
        section.weight_per_length(0, true),
    );
    let rest = equilibrium(&chain).unwrap();
    let v = chain.half_sine(v0, chain.up);
    let up = chain.up;
    // RK4 at a sixteenth of the implicit step, inside its axial limit.
    let substeps = 16;
    let mut explicit = Rk4::new(
        chain.clone(),
        DT / substeps as f64,
        (rest.clone(), v.clone()),
        &rest,
        (0.0, 0.0),
        "case",
    )
    .unwrap();
    let start = Newmark::new(chain, DT, (rest.clone(), v), &rest, (0.0, 0.0));
    let k = 3 * (ELEMENTS / 2 - 1);
    let along_up = |x: &[f64]| (0..3).map(|i| x[i] * up[i]).sum::<f64>();
    // Both rules: Newmark (the load at the step's end) and the
    // energy-momentum step (the load at its midpoint).
    let mut records = Vec::new();
    let mut most = 0;
    for rule in [
        Rule::Trapezoidal,
        Rule::EnergyMomentum,
        Rule::Hht { alpha: 0.0 },
    ] {
        let mut run = start.clone().with_rule(rule);
        let mut record = Record::default();
        for step in 0..=(DURATION / DT).round() as usize {
            if step > 0 {
                most = most.max(run.step().unwrap());
            }
            let w: Vec<f64> = (0..3).map(|i| run.u[k + i] - rest[k + i]).collect();
            record.push(run.time, along_up(&w), along_up(&run.v[k..k + 3]));
        }
        records.push(record);
    }
    let (record, energy, hht) = (&records[0], &records[1], &records[2]);
    let mut rk4 = Record::default();
    for step in 0..=(DURATION / DT).round() as usize {
        if step > 0 {
            (0..substeps).for_each(|_| explicit.step());
        }
        let w: Vec<f64> = (0..3).map(|i| explicit.u[k + i] - rest[k + i]).collect();
        rk4.push(explicit.time, along_up(&w), along_up(&explicit.v[k..k + 3]));
    }

    let analysis = Stability::prepare(section.clone(), WIND, StabilityOptions::default()).unwrap();
    let scan = analysis.scan(&[WIND]).unwrap();
    let predicted = (scan.branches.iter())
        .find(|b| b.mode.family == Family::InPlane)
        .unwrap()
        .growth_rate[0];
    let (sigma_linear, sigma) = (linear_record.growth_rate(omega), record.growth_rate(omega));
    let (omega_linear, omega_nl) = (linear_record.frequency(), record.frequency());
    let peak = record.w.iter().fold(0.0_f64, |m, w| m.max(w.abs()));
    let sigma_energy = energy.growth_rate(omega);
    eprintln!(
        "growth rate: nonlinear {sigma:.6e}, linear {sigma_linear:.6e} 1/s ({:.2e}); \
         scan Re λ {predicted:.6e}; frequency nonlinear {omega_nl:.6} linear {omega_linear:.6} \
         rad/s ({:.2e}); energy-momentum step {sigma_energy:.6e} 1/s ({:.2e}); \
         mid-span peak {peak:.4e} m; Newton ≤ {most}",
        sigma / sigma_linear - 1.0,
        omega_nl / omega_linear - 1.0,
        sigma_energy / sigma_linear - 1.0,
    );
    assert!(sigma_linear > 0.0 && peak < 0.05, "{sigma_linear} {peak}");
    assert!((sigma / sigma_linear - 1.0).abs() < 3e-3);
    assert!((omega_nl / omega_linear - 1.0).abs() < 3e-3);
    assert!((sigma_energy / sigma_linear - 1.0).abs() < 3e-3);
    assert!((energy.frequency() / omega_linear - 1.0).abs() < 3e-3);

    let hht_apart = (hht.w.iter().zip(&record.w)).fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    let sigma_rk4 = rk4.growth_rate(omega);
    eprintln!(
        "HHT α = 0 against Newmark: {hht_apart:.2e} m; RK4 {sigma_rk4:.6e} 1/s ({:.2e}), \
         frequency {:.6} rad/s",
        sigma_rk4 / sigma_linear - 1.0,
        rk4.frequency()
    );
    assert!(hht_apart < 1e-9 * peak, "{hht_apart} m against {peak} m");
    assert!((sigma_rk4 / sigma_linear - 1.0).abs() < 3e-3);
    assert!((rk4.frequency() / omega_linear - 1.0).abs() < 3e-3);
}

/// Goal: `gallop run` steps a galloping case in the nonlinear geometry (the
/// aerodynamic refusal is lifted), and at rest the dead-ends carry the
/// span's whole load: Σ reactions = the drag across, q D C_D per metre of
/// the stretched cable, its length S = l₀ (1 + T/EA) with T the mean of the
/// catenary's end tensions, and the weight w l₀ down (C_L(0) = 0 here); both
/// within 2e-3 of the drag. That is the size of what a straight section
/// model leaves out: in the swung plane (φ ≈ 7°) a bar of slope s is yawed
/// out of the wind by about s sin φ (up to 1.3e-2 rad at the ends), which
/// tilts its normal wind, and with it drag and lift, by e_y e_z, a few 1e-4
/// on average over the span.
#[test]
fn a_nonlinear_galloping_run_balances_its_wind_at_rest() {
    let text = level_span(&sine_lift(1.0, -2.0), ELEMENTS, 0.0, WIND, 2.0)
        .replace("[solver]\n", "[solver]\ngeometry = \"nonlinear\"\n")
        + "[initial]\nkind = \"velocity\"\namplitude = 0.01\n";
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("nonlinear_aero");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("galloping.toml");
    std::fs::write(&path, &text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gallop"))
        .args(["run", path.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["steps"], 200);

    let section = Section::from_toml(&text, "galloping").unwrap();
    let transient = Transient::prepare(section.clone()).unwrap();
    let outcome =
        gallop::nonlinear::run::run(&transient, &std::sync::atomic::AtomicBool::new(false))
            .unwrap();
    let total = |i: usize| -> f64 {
        (outcome.supports.iter())
            .map(|s| s.static_reaction[i])
            .sum()
    };
    let span = &transient.state.spans[0];
    let l0 = span.catenary.unstretched_length;
    let weight = section.weight_per_length(0, true) * l0;
    let wind = section.wind.unwrap();
    let global = span_aerodynamics(&section).unwrap()[0].global(&wind);
    let [drag, lift] = global.mean_force();
    assert!(lift.abs() < 1e-9, "C_L(0) = 0: {lift}");
    // Stretched length: the strain T/EA, T varying little along the span
    // (the mean of the end tensions).
    let c = &span.catenary;
    let strain = 0.5 * (c.tension(0.0) + c.tension(l0)) / section.conductor.ea;
    let stretched = l0 * (1.0 + strain);
    let (across, vertical) = (total(1), total(2));
    eprintln!(
        "Σ reactions across {across:.4} N (drag {:.4} N), vertical {vertical:.4} N (weight {weight:.4} N)",
        drag * stretched
    );
    assert!((across / (drag * stretched) - 1.0).abs() < 2e-3);
    assert!((vertical + weight).abs() < 2e-3 * drag * stretched);
    assert!(total(0).abs() < 1e-6 * weight);
}
