//! Benchmarks of the stiffness from geometry (STIFFNESS.md §4): the potential-energy table build
//! per mesh flank (both stages, drive flank), the ISO chain, and `run --preset realistic-tv` end
//! to end (validation with the PE shape, assembly, monodromy shooting, sampling, load sharing)
//! beside `run --preset realistic` (constant stiffness, exact harmonic solution) as the baseline.

use criterion::{criterion_group, criterion_main, Criterion};
use epicyclic::gear::Flank;
use epicyclic::mesh::potential_energy::FlankStiffness;
use epicyclic::model::preset;
use epicyclic::{PeriodicRun, TimeVaryingRun, DEFAULT_STEPS_PER_MESH_PERIOD};
use std::hint::black_box;

fn stiffness(c: &mut Criterion) {
    let spec = preset("paper").unwrap_or_else(|e| panic!("{e}"));
    let train = spec.validate().unwrap_or_else(|e| panic!("{e}"));
    for (k, name) in [(0, "pe_table_build_stage1_internal"), (1, "pe_table_build_stage2_external")] {
        let pair = train.stages[k].pair;
        c.bench_function(name, |b| b.iter(|| FlankStiffness::new(black_box(&pair), Flank::Drive)));
    }
    c.bench_function("iso6336_both_stages_both_flanks", |b| {
        b.iter(|| {
            for s in &train.stages {
                black_box(s.iso(Flank::Drive));
                black_box(s.iso(Flank::Coast));
            }
        })
    });
    let realistic = preset("realistic").unwrap_or_else(|e| panic!("{e}"));
    let tv = preset("realistic-tv").unwrap_or_else(|e| panic!("{e}"));
    let mut group = c.benchmark_group("run_end_to_end");
    group.sample_size(10);
    group.bench_function("realistic_constant_exact", |b| b.iter(|| PeriodicRun::new(black_box(&realistic))));
    group.bench_function("realistic_tv_shooting", |b| {
        b.iter(|| TimeVaryingRun::new(black_box(&tv), DEFAULT_STEPS_PER_MESH_PERIOD))
    });
    group.finish();
}

criterion_group!(benches, stiffness);
criterion_main!(benches);
