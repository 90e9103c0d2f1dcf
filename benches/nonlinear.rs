//! One step of the nonlinear geometry's Newmark (average acceleration,
//! Newton per step, `src/nonlinear/newmark.rs`): the 300 m reference span of
//! issue 22 (tests/reference/span-300m.toml) at 100 elements and dt 0.01 s,
//! started with 0.5 m/s in-plane; and the chains of the benches' 1- and
//! 10-span sections (benches/common, 100 elements a span, each span's chain
//! between fixed ends, as between dead-ends), every chain stepped once per
//! iteration, at the same step and start. The figure of merit is
//! node-steps per second: flat over the span counts 1, 10 and 100 if a
//! step's cost is linear in the DOFs (the 100-span section reaches some
//! 30 km from the origin; the chain keeps positions relative to each span's
//! left support, so it steps there as at the origin).

mod common;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use gallop::model::Section;
use gallop::nonlinear::{equilibrium, newmark::Newmark, Chain};
use gallop::statics::{self, SpanState};
use std::hint::black_box;

/// The chain of `span` at its equilibrium, moving with 0.5 m/s · sin(πx/l)
/// along its in-plane normal, undamped, dt 0.01 s.
fn started(span: &SpanState, elements: usize, ea: f64) -> Newmark {
    let chain = Chain::new(span, elements, ea);
    let rest = equilibrium(&chain).expect("nonlinear statics");
    let v = chain.half_sine(0.5, chain.up);
    Newmark::new(chain, 0.01, (rest.clone(), v), &rest, (0.0, 0.0))
}

fn bench_nonlinear_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("nonlinear-step");
    group.sample_size(10);
    let reference = Section::from_toml(
        &include_str!("../tests/reference/span-300m.toml")
            .replace("elements_per_span = 200", "elements_per_span = 100"),
        "tests/reference/span-300m.toml",
    )
    .expect("reference case");
    let state = statics::solve(&reference).expect("statics");
    let mut run = started(&state.spans[0], 100, reference.conductor.ea);
    group.throughput(Throughput::Elements(101));
    group.bench_function("reference-span", |b| {
        b.iter(|| black_box(&mut run).step().expect("step"))
    });
    for spans in [1, 10, 100] {
        let section = common::bare_line_section(spans, 100);
        let state = statics::solve(&section).expect("statics");
        let mut runs: Vec<Newmark> = (state.spans.iter())
            .map(|s| started(s, 100, section.conductor.ea))
            .collect();
        group.throughput(Throughput::Elements(101 * spans as u64));
        group.bench_function(BenchmarkId::new("spans", spans), |b| {
            b.iter(|| {
                for run in runs.iter_mut() {
                    black_box(run).step().expect("step");
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_nonlinear_step);
criterion_main!(benches);
