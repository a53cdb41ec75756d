//! Properties over random valid models (proptest): the paper's train with random stiffnesses,
//! supports, damping, errors, star count (3 or 4; five collide) and helix hand.
//!
//! * K and C are exactly symmetric: both are sums of k g gᵀ (MODEL.md §4), so A_ij − A_ji is 0.0
//!   bit for bit, not merely small;
//! * K is positive definite, and without its torsional anchor it has exactly one rigid-body
//!   motion (the whole chain turning, which deforms no mesh; §4.5): one eigenvalue below 1e-9 of
//!   the largest, where round-off gives ≈ n ε ≈ 1e-14 and a real mode is ≥ 1e-6 of it here;
//! * torque balance: the mean output torque from the sun meshes equals T_in z_p1 z_S/(z_I z_p2)
//!   (the mean of the periodic solution is the static one, and statics balances torque exactly;
//!   1e-9 relative covers the round-off of the 200-samples-per-period mean);
//! * relabelling invariance (O8): renaming the stars (angles and per-star errors moved together by
//!   one index) permutes the star results and leaves each stage LSC unchanged (1e-9: the same
//!   physics summed in another order);
//! * the stage LSC is ≥ 1 (a maximum of N F_i / Σ F over stars is at least their mean, 1).

use epicyclic::assembly::{assemble, ElementKind};
use epicyclic::math::symmetric_eigen;
use epicyclic::model::{preset, PerStar, TrainSpec};
use epicyclic::PeriodicRun;
use proptest::prelude::*;

prop_compose! {
    fn random_model()(
        stars in 3u32..=4,
        k1 in 5e9f64..5e10, k2 in 5e9f64..5e10,
        c1 in 0.0f64..2e4,
        support_exp in 8.0f64..13.5,
        e_small in proptest::collection::vec(0.0f64..20.0, 5),
        phase in proptest::collection::vec(-3.2f64..3.2, 5),
        ring_e in 0.0f64..30.0,
        left_hand in any::<bool>(),
        angle in 24.0f64..32.0,
    ) -> TrainSpec {
        let mut s = preset("paper").expect("preset");
        s.stars = stars;
        let n = stars as usize;
        s.stage1.mesh_stiffness_n_per_m = k1;
        s.stage2.mesh_stiffness_n_per_m = k2;
        s.stage1.mesh_damping_ns_per_m = c1;
        s.stage1.drive_pressure_angle_deg = angle;
        s.supports.large_star.radial_n_per_m = 10f64.powf(support_exp);
        s.errors.small_star.eccentricity_um = PerStar::Each(e_small[..n].to_vec());
        s.errors.small_star.eccentricity_phase_rad = PerStar::Each(phase[..n].to_vec());
        s.errors.ring.eccentricity_um = ring_e;
        if left_hand {
            s.tooth.helix_angle_deg = -s.tooth.helix_angle_deg;
        }
        s
    }
}

/// The same train with the stars renamed: star i is the old star i + 1.
fn relabelled(spec: &TrainSpec) -> TrainSpec {
    let n = spec.stars as usize;
    let mut s = spec.clone();
    let angles: Vec<f64> = (0..n).map(|i| 360.0 * ((i + 1) % n) as f64 / n as f64).collect();
    s.star_angles_deg = Some(angles);
    let shift = |v: &PerStar| match v {
        PerStar::Each(list) => PerStar::Each((0..n).map(|i| list[(i + 1) % n]).collect()),
        all => all.clone(),
    };
    s.errors.small_star.eccentricity_um = shift(&spec.errors.small_star.eccentricity_um);
    s.errors.small_star.eccentricity_phase_rad = shift(&spec.errors.small_star.eccentricity_phase_rad);
    s
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn random_valid_models_keep_the_structural_properties(spec in random_model()) {
        let train = spec.validate().expect("valid");
        let mut system = assemble(&train).expect("assembles");
        prop_assert_eq!(system.stiffness.asymmetry(), 0.0);
        prop_assert_eq!(system.damping.asymmetry(), 0.0);
        let (values, _) = symmetric_eigen(&system.stiffness).expect("eigen");
        prop_assert!(values[0] > 0.0, "K not positive definite: {}", values[0]);
        system.elements.retain(|e| e.kind != ElementKind::Shaft);
        system.rebuild_matrices();
        let (values, _) = symmetric_eigen(&system.stiffness).expect("eigen");
        let top = values[values.len() - 1];
        let rigid = values.iter().filter(|&&v| v.abs() <= 1e-9 * top).count();
        prop_assert_eq!(rigid, 1, "rigid-body motions without the anchor: {:?}", &values[..3]);

        let run = PeriodicRun::new(&spec).expect("runs");
        let ideal = run.train.ideal_output_torque_nm();
        let torque = run.sharing.mean_output_torque_nm;
        prop_assert!(((torque - ideal) / ideal).abs() < 1e-9, "torque {} vs {}", torque, ideal);
        for s in &run.sharing.stages {
            prop_assert!(s.lsc >= 1.0, "{}: LSC {}", s.name, s.lsc);
        }
        let other = PeriodicRun::new(&relabelled(&spec)).expect("runs");
        let n = spec.stars as usize;
        for (a, b) in run.sharing.stages.iter().zip(&other.sharing.stages) {
            prop_assert!((a.lsc - b.lsc).abs() < 1e-9, "{}: {} vs {}", a.name, a.lsc, b.lsc);
            for i in 0..n {
                let j = (i + n - 1) % n;
                prop_assert!((a.mean_force_n[i] - b.mean_force_n[j]).abs() < 1e-9 * a.mean_force_n[i]);
            }
        }
    }
}
