//! Assembly of the shipped three-span case (meshes/three-span-section.toml)
//! at increasing elements per span: building the sparsity pattern and scatter
//! map (once per mesh) against refilling the values (each new static state);
//! and the whole assembly (mesh, pattern, values) of sections of 1 to 1000
//! spans of 100 elements, statics outside the timing.
//! Run: `cargo bench --bench assemble`; numbers in benches/README.md.

mod common;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use gallop::assemble::{LinearModel, Pattern, Values};
use gallop::model::Section;
use gallop::statics;
use std::hint::black_box;

fn case(elements: usize) -> (Section, statics::StaticState) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/meshes/three-span-section.toml"
    );
    let text = std::fs::read_to_string(path).expect("shipped case");
    let text = text.replace(
        "elements_per_span = 100",
        &format!("elements_per_span = {elements}"),
    );
    let section = Section::from_toml(&text, path).expect("valid case");
    let state = statics::solve(&section).expect("statics");
    (section, state)
}

fn assembly(c: &mut Criterion) {
    let mut group = c.benchmark_group("assemble/three-span");
    group.sample_size(20);
    for elements in [100, 300, 1000] {
        let (section, state) = case(elements);
        let mut model = LinearModel::new(&section, &state);
        let n = model.dof_count();
        group.bench_with_input(BenchmarkId::new("pattern", n), &model.mesh, |b, mesh| {
            b.iter(|| Pattern::new(black_box(mesh)))
        });
        group.bench_function(BenchmarkId::new("fill", n), |b| {
            let LinearModel {
                mesh,
                pattern,
                mass,
                stiffness,
                element_damping,
                lowrank,
                ..
            } = &mut model;
            b.iter(|| {
                let values = Values {
                    mass: mass.val_mut(),
                    stiffness: stiffness.val_mut(),
                    damping: element_damping,
                };
                pattern.fill(black_box(mesh), values, lowrank)
            })
        });
        group.bench_function(BenchmarkId::new("refill-with-mesh", n), |b| {
            b.iter(|| model.refill(black_box(&section), black_box(&state)))
        });
    }
    group.finish();
}

fn assembly_by_spans(c: &mut Criterion) {
    let mut group = c.benchmark_group("assemble/spans");
    group.sample_size(10);
    for spans in common::SPAN_COUNTS {
        let section = common::line_section(spans);
        let state = statics::solve(&section).expect("statics");
        group.bench_function(BenchmarkId::from_parameter(spans), |b| {
            b.iter(|| LinearModel::new(black_box(&section), black_box(&state)))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = assembly, assembly_by_spans
}
criterion_main!(benches);
