use super::*;
use crate::assembly::assemble;
use crate::model::preset;

fn paper_system() -> System {
    let spec = preset("paper").expect("preset");
    assemble(&spec.validate().expect("valid")).expect("assembles")
}

#[test]
fn grouping_joins_frequencies_within_the_relative_tolerance_only() {
    // 1 and 1 + 5e-10 are within 1e-9; 1 + 2e-9 is not (compared with the group's first member,
    // so a chain of small steps cannot drift into one group).
    let omega = [1.0, 1.0 + 5e-10, 1.0 + 2e-9, 2.0, 2.0, 2.0];
    let groups = group_by_frequency(&omega, 1e-9);
    assert_eq!(groups, vec![0..2, 2..3, 3..6]);
    assert!(group_by_frequency(&[], 1e-9).is_empty());
}

#[test]
fn classification_is_invariant_under_rotation_inside_a_degenerate_pair() {
    // Rotate every degenerate pair of the paper model by an arbitrary angle (still an
    // M-orthonormal eigenbasis of the same eigenspace): the group shares are sums of squares over
    // the group, so they must agree to round-off (1e-12 of shares that are O(1)).
    let system = paper_system();
    let modes = undamped_modes(&system).expect("modes");
    let groups = group_by_frequency(&modes.natural_frequencies_rad_per_s, 1e-9);
    let mut rotated = modes.clone();
    let (s, c) = 0.7_f64.sin_cos();
    for g in groups.iter().filter(|g| g.len() == 2) {
        let (a, b) = (g.start, g.start + 1);
        for i in 0..modes.shapes.rows() {
            let (pa, pb) = (modes.entry(i, a), modes.entry(i, b));
            rotated.shapes.set(i, a, c * pa - s * pb);
            rotated.shapes.set(i, b, s * pa + c * pb);
        }
    }
    let tol = 1e-9;
    for g in &groups {
        let (m0, m1) = (
            classify::motion_shares(&system, &modes, g.clone()),
            classify::motion_shares(&system, &rotated, g.clone()),
        );
        let (e0, e1) = (
            classify::energy_shares(&system, &modes, g.clone()),
            classify::energy_shares(&system, &rotated, g.clone()),
        );
        assert_eq!(classify(&m0, &e0, tol), classify(&m1, &e1, tol));
        assert!((m0.central_translational - m1.central_translational).abs() < 1e-12);
        assert!((m0.central_rotational_axial - m1.central_rotational_axial).abs() < 1e-12);
        assert!((e0.meshes - e1.meshes).abs() < 1e-12 && (e0.supports - e1.supports).abs() < 1e-12);
    }
}

#[test]
fn energy_and_motion_shares_sum_to_one() {
    // Strain shares are normalised by the computed total, so they sum to one by construction and
    // the per-stage split must add up to the mesh share; the kinetic shares sum to φᵀMφ = 1 only
    // through the M-orthonormality of the shapes. 1e-12 covers the round-off of sums over 32 DOFs.
    let analysis = ModalAnalysis::new(&paper_system()).expect("modal");
    for m in &analysis.modes {
        let e = &m.energy;
        let stages: f64 = e.mesh_by_stage.iter().sum();
        assert!((e.meshes + e.supports + e.couplings + e.shafts - 1.0).abs() < 1e-12, "mode {}", m.index);
        assert!((stages - e.meshes).abs() < 1e-12);
        let mo = &m.motion;
        assert!((mo.central_rotational_axial + mo.central_translational + mo.stars - 1.0).abs() < 1e-12);
    }
}

#[test]
fn stiffness_proportional_damping_gives_zeta_equal_to_beta_omega_over_two() {
    // C = β K is diagonal in the modal basis: each mode is an independent oscillator with
    // 2 ζ ω = β ω², so ζ_r = β ω_r / 2 and every damped eigenvector lies in one mode (overlap 1).
    // β is small enough that every mode stays under-damped. 1e-9 relative covers the accuracy of
    // the non-symmetric eigen-solver (≈ ε ω_max / (ζ ω) for the slowest decay rate).
    let mut system = paper_system();
    let beta = 1e-7;
    let n = system.dof_count();
    for j in 0..n {
        for i in 0..n {
            system.damping.set(i, j, beta * system.stiffness.get(i, j));
        }
    }
    let analysis = ModalAnalysis::new(&system).expect("modal");
    for m in &analysis.modes {
        let d = m.damping.expect("every mode is matched");
        let expected = beta * m.natural_frequency_rad_per_s / 2.0;
        assert!(
            (d.damping_ratio - expected).abs() <= 1e-9 * expected,
            "mode {}: {} vs {expected}",
            m.index,
            d.damping_ratio
        );
        assert!((d.natural_frequency_rad_per_s / m.natural_frequency_rad_per_s - 1.0).abs() < 1e-9);
        assert!(d.overlap > 1.0 - 1e-9);
    }
}

#[test]
fn every_state_space_eigenvalue_is_matched_to_one_mode() {
    // Each mode holds one oscillating eigenvalue or two real ones; the paper model has heavily
    // damped mesh modes (ζ up to ≈ 4) and all of them must still find a mode.
    let analysis = ModalAnalysis::new(&paper_system()).expect("modal");
    assert!(analysis.damped.iter().all(|d| d.mode.is_some()));
    assert!(analysis.modes.iter().all(|m| m.damping.is_some()));
    for g in analysis.groups.iter().filter(|g| g.multiplicity > 1) {
        let first = analysis.modes[g.first_mode].damping.expect("matched");
        for m in &analysis.modes[g.first_mode..g.first_mode + g.multiplicity] {
            let d = m.damping.expect("matched");
            assert!((d.damping_ratio - first.damping_ratio).abs() < 1e-6, "group at mode {}", g.first_mode);
        }
    }
}

#[test]
fn non_positive_mass_is_refused() {
    let mut system = paper_system();
    system.mass[5] = 0.0;
    match undamped_modes(&system) {
        Err(ModalError::NonPositiveMass { dof, .. }) => assert_eq!(dof, "x_sun"),
        other => panic!("expected NonPositiveMass, got {other:?}"),
    }
}

#[test]
fn bad_tolerances_and_speed_ranges_are_refused() {
    let system = paper_system();
    let options = ModalOptions { group_tolerance: -1.0, ..ModalOptions::default() };
    assert!(matches!(ModalAnalysis::with_options(&system, options), Err(ModalError::BadRequest(_))));
    let analysis = ModalAnalysis::new(&system).expect("modal");
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(ResonanceMap::new(&analysis, Vec::new(), 1.0, bad), Err(ModalError::BadRequest(_))));
    }
}
