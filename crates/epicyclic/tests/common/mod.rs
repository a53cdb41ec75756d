//! Helpers shared by the verification tests (each test file uses a subset).
#![allow(dead_code)]

use epicyclic::assembly::System;
use epicyclic::model::{preset, ErrorsSpec, TrainSpec};
use epicyclic::PeriodicRun;

/// The `paper` preset.
pub fn paper() -> TrainSpec {
    preset("paper").expect("preset")
}

/// The `paper` preset with every error zero.
pub fn error_free() -> TrainSpec {
    let mut spec = paper();
    spec.errors = ErrorsSpec::zero();
    spec
}

/// The exact periodic run of a spec.
pub fn run(spec: &TrainSpec) -> PeriodicRun {
    PeriodicRun::new(spec).expect("run")
}

/// Asserts `actual` equals a value printed in MODEL.md to within half a unit of its last printed
/// digit (the printed string fixes the tolerance).
pub fn assert_printed(actual: f64, printed: &str, what: &str) {
    let expected: f64 = printed.parse().expect("number");
    let (mantissa, exponent) = match printed.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().expect("exponent")),
        None => (printed, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let half_unit = 0.5 * 10f64.powi(exponent - decimals);
    assert!(
        (actual - expected).abs() <= half_unit,
        "{what}: {actual:e} vs printed {printed} (±{half_unit:e}, off by {:e})",
        actual - expected
    );
}

/// Instantaneous LSC of every star of stage `k` (§9) from one row of mesh forces.
pub fn lsc_of(system: &System, k: usize, forces: &[f64]) -> Vec<f64> {
    let idx = &system.stages[k].meshes;
    let total: f64 = idx.iter().map(|&m| forces[m]).sum();
    idx.iter().map(|&m| idx.len() as f64 * forces[m] / total).collect()
}

/// Sets every damper of the model to zero: mesh damping, support, coupling and shaft damping ratios.
pub fn remove_damping(spec: &mut TrainSpec) {
    spec.stage1.mesh_damping_ns_per_m = 0.0;
    spec.stage2.mesh_damping_ns_per_m = 0.0;
    for s in [
        &mut spec.supports.ring,
        &mut spec.supports.sun,
        &mut spec.supports.small_star,
        &mut spec.supports.large_star,
    ] {
        s.damping_ratio = 0.0;
    }
    spec.coupling.damping_ratio = 0.0;
    spec.shafts.damping_ratio = 0.0;
}
