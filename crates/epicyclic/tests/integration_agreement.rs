//! Time integration against the exact periodic steady state (MODEL.md §8.2–§8.3): oracle O5 for
//! HHT-α, the three-way agreement HHT / Dormand–Prince / exact on the default stage LSC, and O3
//! (error-free start from rest with a torque ramp settles on the static solution).

use epicyclic::model::{preset, ErrorsSpec, GearTrain, InitialState, MeshLawSpec, StiffnessModel, TrainSpec};
use epicyclic::solve::{Method, NullObserver, SimConfig, Trajectory};
use epicyclic::{sim_config, PeriodicRun, SimulationRun};

fn paper() -> TrainSpec {
    preset("paper").expect("preset")
}

fn hht(train: &GearTrain, dt_s: f64, alpha: f64) -> SimConfig {
    let mut c = sim_config(train);
    c.method = Method::Hht { dt_s, alpha };
    c.output_dt_s = dt_s;
    c
}

/// Largest |F_hht(t) − F_exact(t)| over the window samples, relative to the stage's mean force F̄.
fn worst_force_error(run: &SimulationRun, exact: &PeriodicRun) -> f64 {
    let mut f = vec![0.0; run.system.meshes.len()];
    let mut worst: f64 = 0.0;
    for (t, row) in run.trajectory.times_s.iter().zip(&run.trajectory.mesh_forces_n) {
        exact.solution.mesh_forces_into(*t, &mut f);
        for (m, mesh) in run.system.meshes.iter().enumerate() {
            let nominal = run.system.stages[mesh.stage].nominal_force_n;
            worst = worst.max((row[m] - f[m]).abs() / nominal);
        }
    }
    worst
}

// O5: HHT as written in §8.3 from the frozen-time static initial condition, window
// [0.2, 0.2 + T_c] s, against the exact steady state. Expected: stage LSC to 1e-8 and forces to
// 1e-8 of F̄ (MODEL.md quotes ≈ 1e-11 for the reference implementation). The response is
// quasi-static (excitation ≤ 2.3 Hz, modes ≥ 1.6 kHz), so the integration error is tiny; the
// window samples fall on the step points, so the sampled maximum differs from the refined exact
// one by at most the sampling error (≈ 6e-8 × (Δt/1e-4 s)² of the LSC amplitude, below 1e-8 here
// because the step points hit the maxima closely enough — checked by the tolerance).
#[test]
fn hht_reproduces_the_exact_steady_state_for_both_parameter_sets() {
    let spec = paper();
    let exact = PeriodicRun::new(&spec).expect("exact");
    let train = spec.validate().expect("valid");
    for (dt, alpha) in [(1e-4, -0.05), (2e-4, -0.1)] {
        let run = SimulationRun::new(train.clone(), hht(&train, dt, alpha), &mut NullObserver).expect("hht");
        let sharing = run.sharing.as_ref().expect("lsc defined");
        for (a, b) in sharing.stages.iter().zip(&exact.sharing.stages) {
            assert!((a.lsc - b.lsc).abs() < 1e-8, "Δt = {dt}: {} vs exact {}", a.lsc, b.lsc);
        }
        let err = worst_force_error(&run, &exact);
        assert!(err < 1e-8, "Δt = {dt}, α = {alpha}: force error {err:e} of F̄");
    }
}

// Acceptance of the time-integration issue: HHT, Dormand–Prince and the exact periodic solution
// agree on the default stage LSC to 1e-6. Dormand–Prince is explicit, so on this stiff model
// (support modes near 285 kHz) its step is bounded by stability, not accuracy; with rtol 1e-6 and
// atol 1e-10 its force error is ~1e-3 N (measured), far inside the 1e-6 LSC requirement, while
// ode45's default 1e-3/1e-6 leaves ~16 N (3e-5 relative), which would not meet it. Output every
// 1e-4 s through the dense output, as HHT.
#[test]
fn hht_dormand_prince_and_exact_agree_on_the_default_stage_lsc() {
    let spec = paper();
    let exact = PeriodicRun::new(&spec).expect("exact");
    let train = spec.validate().expect("valid");
    let h = SimulationRun::new(train.clone(), hht(&train, 1e-4, -0.05), &mut NullObserver).expect("hht");
    let mut c = sim_config(&train);
    c.method = Method::DormandPrince { rtol: 1e-6, atol: 1e-10, fixed_step_s: None, max_step_s: None };
    c.output_dt_s = 1e-4;
    let d = SimulationRun::new(train, c, &mut NullObserver).expect("dopri5");
    for k in 0..2 {
        let e = exact.sharing.stages[k].lsc;
        let lh = h.sharing.as_ref().expect("hht lsc").stages[k].lsc;
        let ld = d.sharing.as_ref().expect("dopri lsc").stages[k].lsc;
        assert!((lh - e).abs() < 1e-6 && (ld - e).abs() < 1e-6, "stage {k}: exact {e}, hht {lh}, dopri {ld}");
    }
    assert!(d.outcome.stats.rejected_steps > 0 && d.outcome.stats.accepted_steps > 100_000);
}

// O3: no errors, start from q = q̇ = 0 with a 0.01 s torque ramp. After the transient (slowest
// decay time 1.16 ms, so e^{-80} by 0.1 s) the forces are constant and equal to the static O2
// values F̄₁ = 481 125.224 N, F̄₂ = 240 562.612 N to 1e-9 relative, and LSC = 1.
#[test]
fn error_free_start_from_rest_settles_on_the_static_forces() {
    let mut spec = paper();
    spec.errors = ErrorsSpec::zero();
    spec.operating.torque_ramp_s = Some(0.01);
    spec.simulation.window_start_s = 0.1;
    spec.simulation.window_end_s = Some(0.15);
    spec.simulation.initial = InitialState::Zero;
    let train = spec.validate().expect("valid");
    let run = SimulationRun::new(train.clone(), sim_config(&train), &mut NullObserver).expect("runs");
    for row in &run.trajectory.mesh_forces_n {
        for (m, f) in row.iter().enumerate() {
            let expected = if m < 3 { 481_125.224_324_688 } else { 240_562.612_162_344 };
            assert!((f / expected - 1.0).abs() < 1e-9, "mesh {m}: {f}");
        }
    }
    let sharing = run.sharing.expect("defined");
    for s in &sharing.stages {
        assert!((s.lsc - 1.0).abs() < 1e-9, "{}", s.lsc);
    }
    // and it did start from rest: with no errors and q = 0 every mesh force is exactly zero at t = 0
    let mut from_zero = Trajectory::from_time(0.0);
    SimulationRun::new(train.clone(), sim_config(&train), &mut from_zero).expect("runs");
    assert_eq!(from_zero.times_s[0], 0.0);
    assert!(from_zero.mesh_forces_n[0].iter().all(|&f| f == 0.0), "{:?}", from_zero.mesh_forces_n[0]);
}

// Cross-path check of the HHT shortcut for a linear law with time-varying stiffness (one Newton
// iteration per step, exact because the force is affine in the state): at the default torque every
// mesh stays in contact (min Ω ≈ 0.59), where `ContactLoss` is the same force law but takes the
// general path (Newton iterated to β Δt² ‖Δa‖ < 1e-12 m). The two runs must agree to the Newton
// tolerance: 1e-12 m of deflection is 2e-2 N on a 2e10 N/m mesh, 5e-8 of F̄. The two paths start
// from slightly different frozen-time states (the nonlinear one also balances the damping forces at
// t = 0), so the comparison starts after 20 decay times (τ_max = 1.16 ms).
#[test]
fn one_iteration_hht_for_affine_forces_matches_converged_newton() {
    let mut spec = paper();
    spec.stage1.stiffness_model = StiffnessModel::ContactLine;
    spec.stage2.stiffness_model = StiffnessModel::ContactLine;
    spec.simulation.window_start_s = 0.025;
    spec.simulation.window_end_s = Some(0.06);
    let run = |spec: &TrainSpec| {
        let train = spec.validate().expect("valid");
        SimulationRun::new(train.clone(), sim_config(&train), &mut NullObserver).expect("runs")
    };
    let affine = run(&spec);
    spec.stage1.law = MeshLawSpec::ContactLoss;
    spec.stage2.law = MeshLawSpec::ContactLoss;
    let newton = run(&spec);
    assert!(newton.outcome.stats.newton_iterations > affine.outcome.stats.newton_iterations);
    for (a, b) in affine.trajectory.mesh_forces_n.iter().zip(&newton.trajectory.mesh_forces_n) {
        for (m, (fa, fb)) in a.iter().zip(b).enumerate() {
            let nominal = affine.system.stages[affine.system.meshes[m].stage].nominal_force_n;
            assert!((fa - fb).abs() < 5e-8 * nominal, "mesh {m}: {fa} vs {fb}");
        }
    }
}
