//! The stability scan of the shipped three-span section
//! (`meshes/three-span-section.toml`, 100 elements per span, 598 DOFs):
//! 60 wind speeds 0–29.5 m/s, 20 modes followed on a basis of 60, onsets
//! refined to 0.01 m/s; basis and statics included in the timing. Serial
//! (one core: the speeds in turn, faer's own parallelism off) against the
//! speeds on rayon's pool, and one wind speed alone; and the serial scan of
//! the same case with the twist DOF (issue 21: under 3 s on one core).
//! And a line (issue 23: a three-phase line at most 3.3× one phase): the
//! serial scan of phases A, B and C of `meshes/lines/three-phase-vertical.toml`
//! (the shield wire left out) against phase A alone, 21 speeds 0–20 m/s.
//! Run: `cargo bench --bench stability`; numbers in benches/README.md.

use criterion::{criterion_group, criterion_main, Criterion};
use gallop::model::line::Line;
use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};
use std::hint::black_box;

const CASE: &str = "meshes/three-span-section.toml";

fn section() -> Section {
    Section::from_file(std::path::Path::new(CASE)).expect("case")
}

/// The same case with the twist DOF (issue 21's speed target): GJ =
/// 350 N·m²/rad, the ice's mass centre 1 cm off the axis below +y.
fn torsion_section() -> Section {
    let text = std::fs::read_to_string(CASE).expect("case file");
    let text = text
        .replacen(
            "[conductor]\n",
            "[conductor]\ntorsional_stiffness = 350.0\n",
            1,
        )
        .replacen(
            "[ice]\n",
            "[ice]\neccentricity = 0.01\neccentricity_angle_deg = -30.0\n",
            1,
        );
    Section::from_toml(&text, CASE).expect("torsion case")
}

fn scan(c: &mut Criterion) {
    let speeds: Vec<f64> = (0..60).map(|i| 0.5 * i as f64).collect();
    let mut group = c.benchmark_group("stability/three-span-100/60-speeds");
    group.sample_size(10);
    let runs = [
        ("serial", false, section()),
        ("rayon", true, section()),
        ("torsion-serial", false, torsion_section()),
    ];
    for (name, parallel, section) in runs {
        let options = StabilityOptions {
            parallel,
            ..StabilityOptions::default()
        };
        faer::set_global_parallelism(if parallel {
            faer::Par::rayon(0)
        } else {
            faer::Par::Seq
        });
        let run = || {
            let analysis =
                Stability::prepare(section.clone(), speeds[0], options).expect("prepare");
            analysis.scan(&speeds).expect("scan")
        };
        let result = run();
        let onsets: Vec<_> = result
            .branches
            .iter()
            .filter_map(|b| b.onset_speed.map(|u| (b.mode.index, u)))
            .collect();
        eprintln!("{name}: onsets (mode, m/s) {onsets:?}");
        group.bench_function(name, |b| b.iter(|| black_box(run())));
    }
    group.finish();
    faer::set_global_parallelism(faer::Par::Seq);
    let analysis =
        Stability::prepare(section(), 0.0, StabilityOptions::default()).expect("prepare");
    c.bench_function("stability/three-span-100/one-speed", |b| {
        b.iter(|| black_box(analysis.spectrum(black_box(12.0)).expect("spectrum")))
    });
}

const LINE: &str = "meshes/lines/three-phase-vertical.toml";

/// The wires of the shipped vertical line named in `phases`, in order.
fn line_wires(phases: &[&str]) -> Vec<Section> {
    let line = Line::from_file(std::path::Path::new(LINE)).expect("line");
    (line.wires.into_iter())
        .filter(|w| phases.contains(&w.name.as_str()))
        .map(|w| w.section)
        .collect()
}

fn line(c: &mut Criterion) {
    let speeds: Vec<f64> = (0..21).map(|i| i as f64).collect();
    let options = StabilityOptions {
        parallel: false,
        ..StabilityOptions::default()
    };
    faer::set_global_parallelism(faer::Par::Seq);
    let mut group = c.benchmark_group("stability/line-21-speeds");
    group.sample_size(10);
    for (name, phases) in [
        ("one-phase", &["A"][..]),
        ("three-phases", &["A", "B", "C"]),
    ] {
        let wires = line_wires(phases);
        let run = || {
            let analysis =
                Stability::prepare_line(&wires, &[], speeds[0], options).expect("prepare");
            analysis.scan(&speeds).expect("scan")
        };
        group.bench_function(name, |b| b.iter(|| black_box(run())));
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = scan, line
}
criterion_main!(benches);
