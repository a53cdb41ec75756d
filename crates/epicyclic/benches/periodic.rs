//! Benchmarks of the spine: validation + assembly, the exact periodic solve, and the whole
//! default LSC computation (spec → stage LSC with refined extrema).

use criterion::{criterion_group, criterion_main, Criterion};
use epicyclic::assembly::assemble;
use epicyclic::model::preset;
use epicyclic::solve::PeriodicSolution;
use epicyclic::PeriodicRun;
use std::hint::black_box;

fn spine(c: &mut Criterion) {
    let spec = match preset("paper") {
        Ok(s) => s,
        Err(e) => panic!("paper preset: {e}"),
    };
    let train = spec.validate().unwrap_or_else(|e| panic!("{e}"));
    let system = assemble(&train).unwrap_or_else(|e| panic!("{e}"));
    c.bench_function("validate_and_assemble_paper", |b| {
        b.iter(|| assemble(&black_box(&spec).validate().unwrap_or_else(|e| panic!("{e}"))))
    });
    c.bench_function("periodic_solve_paper", |b| b.iter(|| PeriodicSolution::solve(black_box(&system))));
    c.bench_function("default_lsc_exact_periodic", |b| b.iter(|| PeriodicRun::new(black_box(&spec))));
}

criterion_group!(benches, spine);
criterion_main!(benches);
