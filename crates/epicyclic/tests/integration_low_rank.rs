//! Low-rank (Woodbury) mesh updates in HHT-α (MODEL.md §8.3): solving each Newton iteration with
//! J₀ factorised once per step size plus a meshes × meshes system gives the same run as
//! refactorising J at every iteration (the path of main, iterated to the Newton tolerance), for
//! every mesh law and stiffness model, and it is what the nonlinear runs do (low-rank updates
//! counted, almost no factorisations).

use epicyclic::assembly::assemble;
use epicyclic::model::{preset, InitialState, MeshLawSpec, StiffnessModel, TrainSpec};
use epicyclic::solve::{simulate_with, Method, RunStats, SimConfig, TangentUpdate, Trajectory};

/// 0.02 s (200 steps of 1e-4 s, about 30 mesh periods of stage 1) from the frozen statics.
fn run(spec: &TrainSpec, tangent: TangentUpdate) -> (Trajectory, RunStats) {
    let system = assemble(&spec.validate().expect("valid")).expect("assembles");
    let config = SimConfig {
        method: Method::Hht { dt_s: 1e-4, alpha: -0.05 },
        t_end_s: 0.02,
        output_dt_s: 1e-4,
        initial: InitialState::FrozenStatic,
        min_step_s: 1e-12,
    };
    let mut trajectory = Trajectory::from_time(0.0);
    let outcome = simulate_with(&system, &config, tangent, &mut trajectory).expect("runs");
    (trajectory, outcome.stats)
}

fn spec(law: &MeshLawSpec, stiffness: StiffnessModel, torque_scale: f64) -> TrainSpec {
    let mut spec = preset("paper").expect("preset");
    for stage in [&mut spec.stage1, &mut spec.stage2] {
        stage.law = law.clone();
        stage.stiffness_model = stiffness;
    }
    spec.operating.input_torque_nm *= torque_scale;
    spec
}

fn laws() -> [MeshLawSpec; 4] {
    let impact = match preset("adams-paper").expect("preset").stage1.law {
        law @ MeshLawSpec::Impact { .. } => law,
        other => panic!("adams-paper uses the IMPACT law, not {other:?}"),
    };
    [MeshLawSpec::Linear, MeshLawSpec::ContactLoss, MeshLawSpec::Backlash { backlash_um: 10.0 }, impact]
}

/// Largest |F_lowrank − F_dense| over all samples and meshes, relative to the largest |F_dense|.
fn relative_difference(a: &Trajectory, b: &Trajectory) -> f64 {
    assert_eq!(a.times_s, b.times_s);
    let scale = b.mesh_forces_n.iter().flatten().fold(0.0_f64, |m, f| m.max(f.abs()));
    let diff = a.mesh_forces_n.iter().flatten().zip(b.mesh_forces_n.iter().flatten());
    diff.fold(0.0_f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

// Woodbury is an identity, so the two paths differ only by round-off in each solve (≈ 1e-15
// relative, amplified by the capacitance condition, which the solver keeps below 1e6 and which is
// ≈ 1 here). The refactorising path also iterates Newton to the 1e-12 m tolerance where the
// low-rank path stops piecewise-affine laws (contact loss, backlash) once a correction keeps
// every mesh on its affine piece (exact then), so the comparison covers that stop too; the
// remainder of a converged Newton iteration is quadratically small. 1e-10 relative on the mesh forces leaves room for that over 200 steps while any error in
// the update (a wrong weight, a stale column) shows at the 1e-3 level or more. At 2 % of the
// nominal torque the meshes separate, so the down-dates w < w_ref (contact loss, free flight) are
// exercised too; the test checks that they happen.
#[test]
fn woodbury_updates_equal_refactorising_for_every_law_and_stiffness_model() {
    let mut separated = 0;
    for law in &laws() {
        for stiffness in [StiffnessModel::Constant, StiffnessModel::Rectangular, StiffnessModel::ContactLine]
        {
            for torque_scale in [1.0, 0.02] {
                let s = spec(law, stiffness, torque_scale);
                let (low, low_stats) = run(&s, TangentUpdate::LowRank);
                let (dense, dense_stats) = run(&s, TangentUpdate::Refactorise);
                let d = relative_difference(&low, &dense);
                let what = format!("{law:?}, {stiffness:?}, torque × {torque_scale}");
                assert!(d <= 1e-10, "{what}: relative difference {d:e}");
                assert_eq!(low_stats.accepted_steps, dense_stats.accepted_steps, "{what}");
                let lti = *law == MeshLawSpec::Linear && stiffness == StiffnessModel::Constant;
                if !lti {
                    // every Newton iteration of the low-rank run is an update, bar fallbacks
                    assert!(low_stats.low_rank_updates > 0, "{what}: {low_stats:?}");
                    assert!(
                        low_stats.factorizations < dense_stats.factorizations / 10,
                        "{what}: {} vs {} factorisations",
                        low_stats.factorizations,
                        dense_stats.factorizations
                    );
                }
                if low.mesh_forces_n.iter().flatten().any(|&f| f == 0.0) {
                    separated += 1;
                }
            }
        }
    }
    assert!(separated >= 6, "only {separated} cases lost contact");
}
