//! The periodic steady state with time-varying stiffness (STIFFNESS.md O7): monodromy shooting
//! over the mesh period, checked against the exact harmonic solution where the stiffness is
//! constant, against a long HHT-α run where it is not, and for convergence in the step.

use epicyclic::assembly::assemble;
use epicyclic::model::{preset, TrainSpec};
use epicyclic::solve::{mesh_period_s, Method, NullObserver, PeriodicSolution, TimeVaryingPeriodic};
use epicyclic::{sim_config, SimulationRun, TimeVaryingRun};

fn spec(name: &str) -> TrainSpec {
    preset(name).expect("preset")
}

// With constant stiffness (`realistic`) the shooting solution over T_m = T_c must be the exact
// harmonic solution: the excitation (≤ 2.3 Hz) is far below the modes (≥ 1 kHz), so the
// trapezoidal rule's error at Δt = T_c/4096 ≈ 8.6e-4 s is of order (ω Δt)² times the small
// dynamic part; forces are checked to 1e-7 of F̄ at every 8th step.
#[test]
fn shooting_reproduces_the_exact_solution_with_constant_stiffness() {
    let train = spec("realistic").validate().expect("valid");
    let system = assemble(&train).expect("assembly");
    let exact = PeriodicSolution::solve(&system).expect("exact");
    let tv = TimeVaryingPeriodic::solve(&system, 4096).expect("shooting");
    assert!((tv.mesh_period_s - exact.period_s).abs() < 1e-12, "no time-varying mesh: T_m = T_c");
    let (mut a, mut b) = (vec![0.0; system.meshes.len()], vec![0.0; system.meshes.len()]);
    let mut worst: f64 = 0.0;
    for step in (0..tv.steps_per_period()).step_by(8) {
        tv.mesh_forces_at_step(&system, step, &mut a);
        exact.mesh_forces_into(step as f64 * tv.step_s(), &mut b);
        for (m, mesh) in system.meshes.iter().enumerate() {
            worst = worst.max((a[m] - b[m]).abs() / system.stages[mesh.stage].nominal_force_n);
        }
    }
    assert!(worst < 1e-7, "force error {worst:e} of F̄");
}

// A long HHT-α run at α = 0 (the same Newmark rule) with the same step, started from the
// frozen-time static state, must settle on the shooting solution: after 0.2 s (nine mesh periods,
// many decay times of the slowest mode at ~1 kHz) the forces over the next two mesh periods agree
// to 1e-8 of F̄ (Newton's tolerance and the decayed transient).
#[test]
fn long_hht_run_settles_on_the_shooting_solution() {
    let mut s = spec("realistic-tv");
    let train = s.validate().expect("valid");
    let system = assemble(&train).expect("assembly");
    let steps = 512;
    let tm = mesh_period_s(&system);
    let dt = tm / steps as f64;
    s.simulation.hht_alpha = 0.0;
    s.simulation.dt_s = dt;
    s.simulation.window_start_s = 0.2;
    s.simulation.window_end_s = Some(0.2 + 2.0 * tm);
    let train = s.validate().expect("valid");
    let mut config = sim_config(&train);
    config.method = Method::Hht { dt_s: dt, alpha: 0.0 };
    config.output_dt_s = dt;
    let run = SimulationRun::new(train, config, &mut NullObserver).expect("hht");
    let tv = TimeVaryingPeriodic::solve(&run.system, steps).expect("shooting");
    let mut f = vec![0.0; run.system.meshes.len()];
    let mut worst: f64 = 0.0;
    for (t, row) in run.trajectory.times_s.iter().zip(&run.trajectory.mesh_forces_n) {
        let step = (t / dt).round() as usize;
        assert!((step as f64 * dt - t).abs() < 1e-9 * dt.max(1.0), "samples on the step grid");
        tv.mesh_forces_at_step(&run.system, step, &mut f);
        for (m, mesh) in run.system.meshes.iter().enumerate() {
            worst = worst.max((row[m] - f[m]).abs() / run.system.stages[mesh.stage].nominal_force_n);
        }
    }
    assert!(run.trajectory.times_s.len() >= 2 * steps, "two mesh periods sampled");
    assert!(worst < 1e-8, "HHT vs shooting: {worst:e} of F̄");
}

// The stage LSC of `realistic-tv` converges with the step: the forces converge as O(Δt²), but the
// LSC is a maximum sampled at the steps, and k(τ) of the PE shape has kinks (pairs entering and
// leaving the face ends) where the maximum sits, so the sampled maximum converges as O(Δt):
// measured 1024 → 2048 steps per mesh period, stage 1 moves by < 1e-6 and stage 2 by 8.8e-6;
// checked to 2e-5. It lies near the frozen-time estimate
// 1.080135 of ST13: the response is quasi-static (91 Hz mesh against a 1076 Hz mode), so the
// dynamic correction is of order (91/1076)² ≈ 0.7 % of the fluctuating part, i.e. below 1e-3.
#[test]
fn realistic_tv_lsc_converges_and_lies_near_the_frozen_time_estimate() {
    let s = spec("realistic-tv");
    let coarse = TimeVaryingRun::new(&s, 1024).expect("run");
    let fine = TimeVaryingRun::new(&s, 2048).expect("run");
    for (a, b) in coarse.sharing.stages.iter().zip(&fine.sharing.stages) {
        assert!((a.lsc - b.lsc).abs() < 2e-5, "{} vs {}", a.lsc, b.lsc);
        assert!((b.lsc - 1.080135).abs() < 1e-3, "{} vs frozen-time 1.080135", b.lsc);
    }
    eprintln!(
        "realistic-tv stage LSC (2048 steps per mesh period): {:.6} / {:.6}",
        fine.sharing.stages[0].lsc, fine.sharing.stages[1].lsc
    );
}

/// Stage LSCs of frozen-time static solves K(t) q = F₀ − Σ k_m(t) e_m(t) g_m at `samples` uniform
/// times over one common period (no inertia, no damping): the quasi-static estimate of ST13.
fn frozen_time_lsc(spec: &TrainSpec, samples: usize) -> [f64; 2] {
    use epicyclic::math::{Lu, Matrix};
    let system = assemble(&spec.validate().expect("valid")).expect("assembly");
    let n = system.dof_count();
    let period = epicyclic::solve::common_period_s(&system);
    let mut worst = [f64::NEG_INFINITY; 2];
    for i in 0..samples {
        let t = period * i as f64 / samples as f64;
        let mut k = Matrix::zeros(n, n);
        k.copy_from(&system.stiffness_structural);
        let mut f = system.load_vector();
        let mut stiff = Vec::new();
        for (m, mesh) in system.meshes.iter().enumerate() {
            let km = mesh.stiffness_n_per_m * system.stiffness_factor(m, t);
            mesh.g.add_outer(km, &mut k);
            let (e, _) = system.mesh_error(m, t);
            mesh.g.axpy(-km * e, &mut f);
            stiff.push((km, e));
        }
        Lu::new(&k).expect("K(t) regular").solve_in_place(&mut f);
        let forces: Vec<f64> =
            system.meshes.iter().zip(&stiff).map(|(mesh, (km, e))| km * (mesh.g.dot(&f) + e)).collect();
        for (s, stage) in system.stages.iter().enumerate() {
            let total: f64 = stage.meshes.iter().map(|&m| forces[m]).sum();
            for &m in &stage.meshes {
                worst[s] = worst[s].max(stage.meshes.len() as f64 * forces[m] / total);
            }
        }
    }
    worst
}

// ST13's frozen-time values (40 000 samples over one period, mesh phases of MODEL §6.2 with
// τ₀ = 0): ISO mean × PE shape 1.080135, ISO mean × contact-line shape 1.087505, and the constant
// check 1.058416; printed to six decimals, so ±5e-7 (and 1e-6 for the constant check, whose last
// digit the quasi-static sampling decides). This ties the PE shape, its phase convention and the
// clocking of every mesh to the specification's independent prototype.
#[test]
fn frozen_time_solves_reproduce_st13() {
    use epicyclic::model::StiffnessModel;
    let tv = spec("realistic-tv");
    let mut line = spec("realistic");
    line.stage1.stiffness_model = StiffnessModel::ContactLine;
    line.stage2.stiffness_model = StiffnessModel::ContactLine;
    for (what, s, expected, tol) in [
        ("PE shape", tv, 1.080135, 5e-7),
        ("contact-line shape", line, 1.087505, 5e-7),
        ("constant", spec("realistic"), 1.058416, 1e-6),
    ] {
        for (k, v) in frozen_time_lsc(&s, 40_000).into_iter().enumerate() {
            assert!((v - expected).abs() <= tol, "{what} stage {}: {v} vs {expected}", k + 1);
        }
    }
}
