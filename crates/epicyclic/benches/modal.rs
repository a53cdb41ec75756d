//! Benchmarks of the modal analysis of the default (paper) model: the undamped symmetric
//! eigenproblem alone, and the full analysis (undamped modes, groups, classes, energy shares,
//! 2n state-space eigenvalues and their matching), plus the resonance map built on it.

use criterion::{criterion_group, criterion_main, Criterion};
use epicyclic::assembly::assemble;
use epicyclic::modal::{train_excitations, undamped_modes, ModalAnalysis, ResonanceMap};
use epicyclic::model::preset;
use std::hint::black_box;

fn modal(c: &mut Criterion) {
    let spec = preset("paper").unwrap_or_else(|e| panic!("paper preset: {e}"));
    let train = spec.validate().unwrap_or_else(|e| panic!("{e}"));
    let system = assemble(&train).unwrap_or_else(|e| panic!("{e}"));
    c.bench_function("undamped_modes_paper", |b| b.iter(|| undamped_modes(black_box(&system))));
    c.bench_function("modal_analysis_paper", |b| b.iter(|| ModalAnalysis::new(black_box(&system))));
    let analysis = ModalAnalysis::new(&system).unwrap_or_else(|e| panic!("{e}"));
    c.bench_function("resonance_map_paper", |b| {
        b.iter(|| {
            let excitations = train_excitations(black_box(&train), &system, 3, 3);
            ResonanceMap::new(&analysis, excitations, train.input_speed_rad_per_s, 50.0)
        })
    });
}

criterion_group!(benches, modal);
criterion_main!(benches);
