//! Issue 24's speed target: a quad-bundle span in the equivalent
//! formulation costs at most 2× a single conductor with torsion. The
//! shipped `meshes/quad-bundle-300m.toml` (one 300 m span, 120 elements,
//! four subconductor tables; its pendulum and torsional damper left out)
//! against the same case as one conductor with torsion (the `bundle` key
//! left out, the single-conductor YQY table of the same wind and ice), both
//! at 4 m/s
//! (above the quad's 2.73 m/s onset; the static twist stays on its stable
//! branch). Per case: the aerodynamic load alone, one RK4 step (dt 1 ms,
//! below its limit) and one Newmark average-acceleration step (dt 0.01 s,
//! the fixed-point load iteration), each stepping one state from the 5 cm
//! half-sine. Timed by the thread's CPU time, in one group, so that the
//! ratio is measured in one sitting on a shared machine.

#[path = "common/cpu_time.rs"]
mod cpu_time;

use cpu_time::ThreadCpuTime;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use gallop::assemble::LinearModel;
use gallop::integrate::newmark::{Newmark, NewmarkParams};
use gallop::integrate::rk4::Rk4;
use gallop::integrate::{Forcing, State};
use gallop::load::Loads;
use gallop::model::Section;
use gallop::transient::half_sine;
use std::hint::black_box;

const QUAD: &str = include_str!("../meshes/quad-bundle-300m.toml");
/// Resolves the case's `aero/…` tables.
const LABEL: &str = "meshes/quad-bundle-300m.toml";
const WIND: f64 = 4.0;

/// The quad bundle, and the same case as one conductor with torsion.
fn sections() -> [(&'static str, Section); 2] {
    let bundle_line = (QUAD.lines())
        .find(|l| l.starts_with("bundle ="))
        .expect("the shipped case is a bundle");
    let tables = QUAD.find("subconductor_tables").expect("its tables");
    let end = tables + QUAD[tables..].find(']').expect("the list's end") + 1;
    let single = QUAD.replacen(bundle_line, "", 1).replacen(
        &QUAD[tables..end],
        "table = \"aero/yqy-single-10ms-12mm.toml\"",
        1,
    );
    [
        ("single-3dof", single),
        ("quad-equivalent", QUAD.to_string()),
    ]
    .map(|(name, text)| {
        let mut section = Section::from_toml(&text, LABEL).expect("valid case");
        section.wind.as_mut().expect("[wind]").speed = WIND;
        // The chains alone: the case's 200 N m s/rad damper, sized for the
        // bundle's inertia, is beyond RK4's step on one conductor's.
        section.pendulums.clear();
        section.torsional_dampers.clear();
        (name, section)
    })
}

fn bench_bundle(c: &mut Criterion<ThreadCpuTime>) {
    let mut group = c.benchmark_group("bundle");
    group.sample_size(10);
    for (name, section) in sections() {
        let state = gallop::statics::solve(&section).expect("statics");
        let model = LinearModel::new(&section, &state);
        // As a run holds it: the aerodynamic part of the model's loads.
        let mut load = Loads::new(model.dof_count());
        load.push_boxed(gallop::load::aerodynamic(&section, &state, &model.mesh).expect("aero"));
        group.throughput(Throughput::Elements(model.mesh.nodes.len() as u64));
        let mut start = State::at_rest(model.dof_count());
        start.q = half_sine(&model.mesh, 0.05);
        let v: Vec<f64> = start.q.iter().map(|x| 3.0 * x).collect();
        let mut out = vec![0.0; model.dof_count()];
        group.bench_function(BenchmarkId::new("aero-load", name), |b| {
            b.iter(|| load.force(0.0, black_box(&start.q), &v, &mut out))
        });
        let mut rk4 = Rk4::new(model.structure(), 1e-3).expect("RK4 below its limit");
        let mut s = start.clone();
        group.bench_function(BenchmarkId::new("rk4", name), |b| {
            b.iter(|| rk4.step(black_box(&mut s), &mut load).expect("step"))
        });
        let params = NewmarkParams::AVERAGE_ACCELERATION;
        let mut newmark = Newmark::new(model.structure(), params, 0.01).expect("K_eff");
        let mut s = start.clone();
        group.bench_function(BenchmarkId::new("newmark", name), |b| {
            b.iter(|| newmark.step(black_box(&mut s), &mut load).expect("step"))
        });
    }
    group.finish();
}

criterion_group! {
    name = bundle;
    config = Criterion::default().without_plots().with_measurement(ThreadCpuTime);
    targets = bench_bundle
}
criterion_main!(bundle);
