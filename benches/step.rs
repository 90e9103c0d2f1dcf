//! One time step of the galloping transient (aerodynamic load included) on
//! sections of 1, 10, 100 and 1000 spans of 100 elements: RK4 (dt 1 ms,
//! below its limit; "rk4-lumped" with `mesh.mass = "lumped"`), Newmark average acceleration and HHT-α (α = 0.1), both
//! at dt 0.02 s with the fixed-point load iteration ("newmark", "hht") and
//! with the explicit load ("newmark-explicit", "hht-explicit": once per
//! step at the predicted state, as the C reference of issue 4 takes it). The figure of merit is
//! node-steps per second (nodes × steps / time). Each benchmark keeps
//! stepping one state, so it measures the galloping orbit the line settles
//! on. The model is built without its modes (fixed Rayleigh coefficients,
//! those of the shipped three-span case), so that 1000 spans fit in bench
//! time; up to 100 spans each scheme also runs with the default modal
//! damping on the lowest 20 modes ("<scheme>-modal"), whose dense rank-20
//! term W Wᵀ costs 4 · 20 · n flops per product and per Newmark solve.

mod common;

use common::cpu_time::ThreadCpuTime;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use gallop::assemble::{Damping, LinearModel, Rayleigh};
use gallop::integrate::newmark::{LoadCoupling, Newmark, NewmarkParams};
use gallop::integrate::rk4::Rk4;
use gallop::integrate::{Forcing, State};
use gallop::linalg::SpdSolver;
use gallop::load::AeroLoad;
use gallop::modal::{self, ModalOptions};
use gallop::model::damping::DampingModel;
use gallop::model::MassKind;
use gallop::statics;
use gallop::transient::half_sine;
use std::hint::black_box;

fn bench_steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    group.sample_size(10);
    for spans in common::SPAN_COUNTS {
        let section = common::line_section(spans);
        let state = statics::solve(&section).expect("statics");
        let mut model = LinearModel::new(&section, &state);
        // ζ = 0.005 at the three-span case's modes 1 and 20 (0.835, 4.27 rad/s).
        model.set_damping(Damping::rayleigh(Rayleigh::matched(0.005, 0.835, 4.27)));
        let mut load = AeroLoad::new(&section, &state, &model.mesh).expect("aero");
        let nodes = model.mesh.nodes.len() as u64;
        let mut start = State::at_rest(model.dof_count());
        // The default perturbation of `gallop run`, 5 cm.
        start.q = half_sine(&model.mesh, 0.05);
        group.throughput(Throughput::Elements(nodes));
        let mut rk4 = Rk4::new(model.structure(), 1e-3).expect("RK4 below its limit");
        let mut s = start.clone();
        group.bench_function(BenchmarkId::new("rk4", spans), |b| {
            b.iter(|| rk4.step(black_box(&mut s), &mut load).expect("step"))
        });
        // The same with `mesh.mass = "lumped"`: M block diagonal.
        let mut lumped_section = section.clone();
        lumped_section.mass = MassKind::Lumped;
        let mut lumped = LinearModel::new(&lumped_section, &state);
        lumped.set_damping(Damping::rayleigh(Rayleigh::matched(0.005, 0.835, 4.27)));
        let mut rk4 = Rk4::new(lumped.structure(), 1e-3).expect("RK4 below its limit");
        let mut s = start.clone();
        group.bench_function(BenchmarkId::new("rk4-lumped", spans), |b| {
            b.iter(|| rk4.step(black_box(&mut s), &mut load).expect("step"))
        });
        let implicit = LoadCoupling::default();
        let explicit = LoadCoupling::Explicit;
        let schemes = [
            ("newmark", NewmarkParams::AVERAGE_ACCELERATION, implicit),
            ("hht", NewmarkParams::hht(0.1), implicit),
            (
                "newmark-explicit",
                NewmarkParams::AVERAGE_ACCELERATION,
                explicit,
            ),
            ("hht-explicit", NewmarkParams::hht(0.1), explicit),
        ];
        for (name, params, coupling) in schemes {
            let mut scheme = Newmark::new(model.structure(), params, 0.02).expect("K_eff");
            scheme.load = coupling;
            let mut s = start.clone();
            group.bench_function(BenchmarkId::new(name, spans), |b| {
                b.iter(|| scheme.step(black_box(&mut s), &mut load).expect("step"))
            });
        }
        if spans > 100 {
            continue;
        }
        // The default modal damping: 0.005 on each of the lowest 20 modes.
        let modes = modal::solve(&model, &ModalOptions::new(20)).expect("modes");
        let count = modes.modes.len();
        let modal_model = DampingModel::default();
        model.set_damping(modal::damping_for(
            &model,
            &modes,
            0.005,
            &modal_model,
            count,
        ));
        let mut rk4 = Rk4::new(model.structure(), 1e-3).expect("RK4 below its limit");
        let mut s = start.clone();
        group.bench_function(BenchmarkId::new("rk4-modal", spans), |b| {
            b.iter(|| rk4.step(black_box(&mut s), &mut load).expect("step"))
        });
        for (name, params, coupling) in schemes {
            let mut scheme = Newmark::new(model.structure(), params, 0.02).expect("K_eff");
            scheme.load = coupling;
            let mut s = start.clone();
            group.bench_function(BenchmarkId::new(format!("{name}-modal"), spans), |b| {
                b.iter(|| scheme.step(black_box(&mut s), &mut load).expect("step"))
            });
        }
    }
    group.finish();
}

/// Issue 21's speed target: a node-step with the twist DOF (stride-3
/// chains, [`common::torsion_line_section`]; with the ice on the axis, and
/// 1 cm off it so that the twist couples with both translations) against the same section without it,
/// for each scheme at 10 and 100 spans, in one group so that the ratio is
/// measured in one sitting. Rayleigh damping as in [`bench_steps`]. Timed
/// by the thread's CPU time ([`ThreadCpuTime`]): the ratio is wanted on
/// shared machines too.
fn bench_torsion_steps(c: &mut Criterion<ThreadCpuTime>) {
    let mut group = c.benchmark_group("step-torsion");
    group.sample_size(10);
    for spans in [10, 100] {
        for (dofs, section) in [
            ("2dof", common::line_section(spans)),
            ("3dof", common::torsion_line_section(spans, 0.0)),
            ("3dof-eccentric", common::torsion_line_section(spans, 0.01)),
        ] {
            let state = statics::solve(&section).expect("statics");
            let mut model = LinearModel::new(&section, &state);
            model.set_damping(Damping::rayleigh(Rayleigh::matched(0.005, 0.835, 4.27)));
            let mut load = AeroLoad::new(&section, &state, &model.mesh).expect("aero");
            group.throughput(Throughput::Elements(model.mesh.nodes.len() as u64));
            let mut start = State::at_rest(model.dof_count());
            start.q = half_sine(&model.mesh, 0.05);
            let mut rk4 = Rk4::new(model.structure(), 1e-3).expect("RK4 below its limit");
            let mut s = start.clone();
            group.bench_function(BenchmarkId::new(format!("rk4-{dofs}"), spans), |b| {
                b.iter(|| rk4.step(black_box(&mut s), &mut load).expect("step"))
            });
            for (name, params) in [
                ("newmark", NewmarkParams::AVERAGE_ACCELERATION),
                ("hht", NewmarkParams::hht(0.1)),
            ] {
                let mut scheme = Newmark::new(model.structure(), params, 0.02).expect("K_eff");
                let mut s = start.clone();
                group.bench_function(BenchmarkId::new(format!("{name}-{dofs}"), spans), |b| {
                    b.iter(|| scheme.step(black_box(&mut s), &mut load).expect("step"))
                });
            }
        }
    }
    group.finish();
}

/// The parts of a step at 10 and 1000 spans, each once: the aerodynamic load, the
/// internal force C v + K q, the mass solve (RK4's, four per step) and the
/// solve with Newmark's effective matrix K + 4/dt² M + 2/dt C at dt 0.02 s
/// (once per step with the explicit load). Throughput in nodes, as above.
/// Each part runs as in a step, in AVX2 where the CPU has it
/// (`gallop::linalg::wide`).
fn bench_step_parts(c: &mut Criterion) {
    let mut group = c.benchmark_group("step-part");
    group.sample_size(10);
    for spans in [10, 1000] {
        step_parts(&mut group, "", spans, &common::line_section(spans));
    }
    group.finish();
}

/// The parts of [`bench_step_parts`] with the twist DOF against the same
/// section without it, at 10 and 100 spans, by thread CPU time as
/// [`bench_torsion_steps`]: where the 3-DOF step spends its time
/// (`benches/README.md`, issue 21).
fn bench_torsion_step_parts(c: &mut Criterion<ThreadCpuTime>) {
    let mut group = c.benchmark_group("step-part-torsion");
    group.sample_size(10);
    for spans in [10, 100] {
        for (dofs, section) in [
            ("2dof-", common::line_section(spans)),
            ("3dof-", common::torsion_line_section(spans, 0.0)),
            ("3dof-eccentric-", common::torsion_line_section(spans, 0.01)),
        ] {
            step_parts(&mut group, dofs, spans, &section);
        }
    }
    group.finish();
}

/// The parts of a step of `section` (`spans` spans), each benchmark's name
/// prefixed by `prefix`.
fn step_parts<M: criterion::measurement::Measurement>(
    group: &mut criterion::BenchmarkGroup<'_, M>,
    prefix: &str,
    spans: usize,
    section: &gallop::model::Section,
) {
    let state = statics::solve(section).expect("statics");
    let mut model = LinearModel::new(section, &state);
    model.set_damping(Damping::rayleigh(Rayleigh::matched(0.005, 0.835, 4.27)));
    let mut load = AeroLoad::new(section, &state, &model.mesh).expect("aero");
    group.throughput(Throughput::Elements(model.mesh.nodes.len() as u64));
    let structure = model.structure();
    let n = structure.len();
    let q = half_sine(&model.mesh, 0.05);
    let v: Vec<f64> = q.iter().map(|x| 3.0 * x).collect();
    let mut out = vec![0.0; n];
    group.bench_function(BenchmarkId::new(format!("{prefix}aero-load"), spans), |b| {
        b.iter(|| load.force(0.0, black_box(&q), &v, &mut out))
    });
    let mut scratch = vec![0.0; structure.scratch_len()];
    group.bench_function(
        BenchmarkId::new(format!("{prefix}internal-force"), spans),
        |b| b.iter(|| structure.internal_force(black_box(&q), &v, &mut scratch, &mut out)),
    );
    let mut mass = structure.mass_solver().expect("M");
    group.bench_function(
        BenchmarkId::new(format!("{prefix}mass-solve"), spans),
        |b| {
            b.iter(|| {
                out.copy_from_slice(&q);
                mass.solve_vec(black_box(&mut out))
            })
        },
    );
    let dt = 0.02;
    let effective: Vec<f64> = (structure.stiffness().iter())
        .zip(structure.mass())
        .zip(structure.damping())
        .map(|((k, m), c)| k + 4.0 / (dt * dt) * m + 2.0 / dt * c)
        .collect();
    let mut solver = SpdSolver::new(
        structure.symbolic(),
        &effective,
        structure.lowrank(),
        1,
        "K_eff",
    )
    .expect("K_eff");
    group.bench_function(
        BenchmarkId::new(format!("{prefix}effective-solve"), spans),
        |b| {
            b.iter(|| {
                out.copy_from_slice(&q);
                solver.solve_vec(black_box(&mut out))
            })
        },
    );
}

/// The machine's streaming bandwidth, the floor of a step that runs out of
/// cache: the triad a = b + s c over three vectors of the 1000-span step's
/// length (200,000 DOFs, 4.8 MB: in L3) and of 8,000,000 (192 MB: out of
/// every cache). Throughput in bytes moved (24 per entry: two read, one
/// written); `benches/README.md` sets a step's traffic against it.
fn bench_bandwidth(c: &mut Criterion) {
    let mut group = c.benchmark_group("step-bandwidth");
    group.sample_size(10);
    for n in [200_000, 8_000_000] {
        let (b, c_) = (vec![1.0; n], vec![2.0; n]);
        let mut a = vec![0.0; n];
        group.throughput(Throughput::Bytes(24 * n as u64));
        group.bench_function(BenchmarkId::new("triad", n), |bench| {
            bench.iter(|| {
                for ((a, b), c) in a.iter_mut().zip(&b).zip(&c_) {
                    *a = b + 0.5 * c;
                }
                black_box(&mut a);
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench_steps, bench_step_parts, bench_bandwidth
}
criterion_group! {
    name = torsion;
    config = Criterion::default().without_plots().with_measurement(ThreadCpuTime);
    targets = bench_torsion_steps, bench_torsion_step_parts
}
criterion_main!(benches, torsion);
