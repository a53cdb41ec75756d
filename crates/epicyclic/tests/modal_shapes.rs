//! Mode shapes of the undamped problem K φ = ω² M φ (MODEL.md §8.4): M-orthonormality and
//! eigen-residuals, for the paper model and a soft-support five-star train.

use epicyclic::assembly::{assemble, System};
use epicyclic::math::Matrix;
use epicyclic::modal::undamped_modes;
use epicyclic::model::{preset, TrainSpec};

fn systems() -> Vec<(String, System)> {
    let paper = preset("paper").expect("preset");
    let mut five = paper.clone();
    five.stars = 5;
    five.teeth.large_star = 60;
    five.teeth.sun = 60;
    five.supports.ring.radial_n_per_m = 1e9;
    five.supports.sun.radial_n_per_m = 4e9;
    let build = |s: &TrainSpec| assemble(&s.validate().expect("valid")).expect("assembles");
    vec![("paper".into(), build(&paper)), ("five soft".into(), build(&five))]
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

#[test]
fn mode_shapes_are_mass_orthonormal() {
    // Φᵀ M Φ = Ψᵀ Ψ with Ψ the orthonormal eigenvectors of M^{-1/2} K M^{-1/2}: orthonormal to
    // a few n ε from a backward-stable symmetric eigen-solver; 10 n ε is the bound used.
    for (name, system) in systems() {
        let modes = undamped_modes(&system).expect("modes");
        let n = system.dof_count();
        let tol = 10.0 * n as f64 * f64::EPSILON;
        let mut worst: f64 = 0.0;
        for r in 0..n {
            for s in 0..n {
                let p: f64 = (0..n).map(|i| modes.entry(i, r) * system.mass[i] * modes.entry(i, s)).sum();
                worst = worst.max((p - if r == s { 1.0 } else { 0.0 }).abs());
            }
        }
        assert!(worst <= tol, "{name}: |ΦᵀMΦ − I|max = {worst:e} > {tol:e}");
    }
}

#[test]
fn each_mode_satisfies_the_generalized_eigen_equation() {
    // ‖Kφ − ω²Mφ‖ = ‖M^{1/2}(K̃ψ − λψ)‖ ≤ c n ε ‖K̃‖ ‖M^{1/2}‖. With ‖K̃‖ ≤ ‖K‖/m_min and
    // ‖φ‖ ≥ 1/√m_max this is ≤ c n ε (m_max/m_min) ‖K‖ ‖φ‖: the residual is scaled to ‖K‖‖φ‖
    // times the mass spread, with c = 10.
    for (name, system) in systems() {
        let modes = undamped_modes(&system).expect("modes");
        let n = system.dof_count();
        let k_norm = frobenius(&system.stiffness);
        let (m_min, m_max) =
            system.mass.iter().fold((f64::INFINITY, 0.0_f64), |(a, b), &m| (a.min(m), b.max(m)));
        let tol = 10.0 * n as f64 * f64::EPSILON * (m_max / m_min);
        let mut k_phi = vec![0.0; n];
        for r in 0..n {
            let phi = modes.shape(r);
            let w2 = modes.natural_frequencies_rad_per_s[r].powi(2);
            system.stiffness.mul_vec_into(&phi, &mut k_phi);
            let residual: Vec<f64> = (0..n).map(|i| k_phi[i] - w2 * system.mass[i] * phi[i]).collect();
            let phi_norm = phi.iter().map(|v| v * v).sum::<f64>().sqrt();
            let relative = norm(&residual) / (k_norm * phi_norm);
            assert!(relative <= tol, "{name} mode {r}: residual {relative:e} > {tol:e}");
            assert!(max_abs(&phi) > 0.0);
        }
    }
}

#[test]
fn frequencies_are_ascending_and_positive() {
    for (name, system) in systems() {
        let modes = undamped_modes(&system).expect("modes");
        let w = &modes.natural_frequencies_rad_per_s;
        assert!(w[0] > 0.0, "{name}");
        assert!(w.windows(2).all(|p| p[0] <= p[1]), "{name}: not ascending");
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn frobenius(a: &Matrix) -> f64 {
    norm(a.as_slice())
}
