//! The `min_force_ratio` record column (MONTECARLO.md §2.7) is the grid minimum of F_m/F̄_m
//! over all meshes; this states and tests its bound against a dense evaluation of the same
//! trigonometric polynomials: min_θ ≤ record ≤ min_θ + h²/8 · 𝒜₂(F_m)/F̄_m (the minimiser lies
//! within h/2 of a grid point where F' = 0, and |F''| ≤ 𝒜₂ = Σ n²|C_n|).

use epicyclic::model::preset;
use epicyclic::study::monte_carlo::*;

const CLASS5: &str = include_str!("../../../examples/tolerances-class5.toml");
const FIXED: &str = include_str!("../../../examples/tolerances-fixed-6um.toml");

/// F(θ) = A₀ + Σ Re(C_n e^{inθ}) from [A₀, Re C₁, Im C₁, …].
fn force(c: &[f64], harmonics: &[u32], theta: f64) -> f64 {
    let mut f = c[0];
    for (h, &n) in harmonics.iter().enumerate() {
        let (s, co) = (f64::from(n) * theta).sin_cos();
        f += c[1 + 2 * h] * co - c[2 + 2 * h] * s;
    }
    f
}

/// For 300 samples of each tolerance file: the dense minimum over 64 points per grid cell lies
/// within the stated band below the record, and not above it but for the round-off of the two
/// evaluations (1e-12 relative: a few hundred ulp of sums of ~10 terms of size ≤ F̄).
#[test]
fn min_force_ratio_is_the_grid_minimum_within_its_stated_bound() {
    let train = preset("paper").expect("preset").validate().expect("valid");
    for tol in [FIXED, CLASS5] {
        let spec = ToleranceSpec::from_toml_str(tol).expect("parses");
        let mc = MonteCarlo::new(&train, spec.validate(&train).expect("valid")).expect("linear");
        let map = &mc.map;
        let (nt, nc) = (map.grid_points(), map.coefficient_count());
        let h = std::f64::consts::TAU / nt as f64;
        let col = mc.layout.column("min_force_ratio").expect("column");
        let mut ev = SampleEvaluator::new(map);
        let mut row = vec![0.0; mc.layout.width()];
        let mut widest: f64 = 0.0;
        for i in 0..300 {
            ev.sample(mc.seed(), i, stream::MAIN, &mut row);
            let c = ev.coefficients();
            let (mut dense, mut band): (f64, f64) = (f64::INFINITY, 0.0);
            for (m, &fbar) in map.mean_force_n.iter().enumerate() {
                let cm = &c[m * nc..(m + 1) * nc];
                for j in 0..64 * nt {
                    dense = dense.min(force(cm, &map.harmonics, j as f64 * h / 64.0) / fbar);
                }
                let a2: f64 = map
                    .harmonics
                    .iter()
                    .enumerate()
                    .map(|(k, &n)| f64::from(n).powi(2) * cm[1 + 2 * k].hypot(cm[2 + 2 * k]))
                    .sum();
                band = band.max(h * h / 8.0 * a2 / fbar);
            }
            let record = row[col];
            assert!(dense <= record + 1e-12, "sample {i}: dense {dense} above the record {record}");
            assert!(record - band <= dense, "sample {i}: record {record} − bound {band} above dense {dense}");
            widest = widest.max(record - dense);
        }
        // the bound is not vacuous here: the grid minimum does sit above the dense one
        assert!(widest > 0.0);
    }
}
