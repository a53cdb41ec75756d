//! MODEL.md §8.4: natural frequencies, damping ratios and decay time of the default (paper)
//! model, and agreement of the balanced state-space form with the textbook state matrix.

use epicyclic::assembly::{assemble, System};
use epicyclic::math::{general_eigen, Matrix};
use epicyclic::modal::{ModalAnalysis, ModeClass};
use epicyclic::model::preset;
use std::f64::consts::TAU;

fn paper() -> (System, ModalAnalysis) {
    let spec = preset("paper").expect("preset");
    let system = assemble(&spec.validate().expect("valid")).expect("assembles");
    let analysis = ModalAnalysis::new(&system).expect("modal analysis");
    (system, analysis)
}

#[test]
fn lowest_natural_frequencies_match_the_published_list() {
    // §8.4 prints the values to 0.01 Hz: allow half a unit of the last printed digit.
    let expected = [1594.47, 3811.84, 3811.84, 4177.14, 12362.49, 12362.49, 13825.07, 14561.78];
    let (_, analysis) = paper();
    for (mode, f_ref) in analysis.modes.iter().zip(expected) {
        let f = mode.natural_frequency_rad_per_s / TAU;
        assert!((f - f_ref).abs() <= 0.005, "mode {}: {f:.4} Hz vs {f_ref} Hz", mode.index);
    }
}

#[test]
fn paired_frequencies_are_degenerate_translational_modes() {
    // The (×2) entries of §8.4 are the translational pairs of the three-star train.
    let (_, analysis) = paper();
    for index in [1, 4] {
        let m = &analysis.modes[index];
        assert_eq!((m.multiplicity, m.class), (2, ModeClass::Translational), "mode {index}");
    }
    for index in [0, 3, 6, 7] {
        let m = &analysis.modes[index];
        assert_eq!((m.multiplicity, m.class), (1, ModeClass::RotationalAxial), "mode {index}");
    }
}

#[test]
fn slowest_modal_decay_time_constant_is_1_16_ms() {
    // Printed to three significant digits: half a unit of the last digit is 5e-6 s.
    let (_, analysis) = paper();
    let tau = analysis.slowest_decay_time_constant_s().expect("eigenvalues");
    assert!((tau - 1.16e-3).abs() <= 5e-6, "τ_max = {tau:e} s");
}

#[test]
fn every_mode_has_a_damping_ratio_of_at_least_five_percent() {
    // The support-only (star-only) modes carry exactly the bearing ratio ζ_b = 0.05 (C = 2ζ√(Km)
    // on the one spring they strain), computed to round-off; every mode with mesh, coupling or
    // shaft participation has more. 1e-9 relative allows for that round-off only.
    let (_, analysis) = paper();
    let lowest = analysis.min_damping_ratio().expect("damping");
    assert!(lowest >= 0.05 * (1.0 - 1e-9), "min ζ = {lowest}");
    assert!(analysis.damped.iter().all(|d| d.damping_ratio() >= 0.05 * (1.0 - 1e-9)));
    assert!((lowest - 0.05).abs() < 1e-9, "the star-only modes should sit at ζ_b = 0.05");
}

#[test]
fn balanced_state_matrix_has_the_textbook_eigenvalues() {
    // The library uses the modal form [[0, Ω], [−Ω, −ΦᵀCΦ]]. Here the textbook matrix
    // [[0, I], [−M⁻¹K, −M⁻¹C]] is built in physical coordinates, without any eigenvector, and
    // only diagonally rescaled for accuracy (y = M^{1/2} q, velocity block divided by s = ω_max):
    // D A D⁻¹ = [[0, s I], [−K̃/s, −C̃]], K̃ = M^{-1/2} K M^{-1/2}, C̃ likewise. Same eigenvalues.
    // Unscaled, its entries reach ω_max² ≈ 3e12 s⁻² and the eigenvalues lose ~5 digits; scaled,
    // both forms are accurate to ~n ε ω_max, so 1e-10 ω_max is a safe bound.
    let (system, analysis) = paper();
    let n = system.dof_count();
    let omega_max = analysis.modes.last().expect("modes").natural_frequency_rad_per_s;
    let root: Vec<f64> = system.mass.iter().map(|m| m.sqrt()).collect();
    let mut a = Matrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a.set(i, n + i, omega_max);
        for j in 0..n {
            a.set(n + i, j, -system.stiffness.get(i, j) / (root[i] * root[j]) / omega_max);
            a.set(n + i, n + j, -system.damping.get(i, j) / (root[i] * root[j]));
        }
    }
    let textbook = general_eigen(&a).expect("textbook eigenvalues");
    for d in &analysis.damped {
        let nearest = textbook
            .values
            .iter()
            .map(|z| (z.re - d.value.re).hypot(z.im - d.value.im))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= 1e-10 * omega_max,
            "λ = {:?}: nearest textbook eigenvalue {nearest} away",
            d.value
        );
    }
    // Same count of eigenvalues with Im λ ≥ 0, once round-off imaginary parts of double real
    // eigenvalues (|Im λ| ≤ 1e-7 |λ|, as in the library) are treated as real.
    let upper = textbook.values.iter().filter(|z| z.im >= -1e-7 * z.re.hypot(z.im)).count();
    assert_eq!(upper, analysis.damped.len());
}
