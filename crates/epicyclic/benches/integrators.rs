//! Time integration of the default model, side by side with the exact periodic solution and with
//! the reference path of the same code in the same run. A plain timing harness (criterion would
//! need ten or more samples of a 15 s Dormand–Prince run): `cargo bench --bench integrators`.
//! Set EPICYCLIC_BENCH_RUNS to change the repetitions (the medians of wall and process CPU time
//! are reported; on a shared machine the CPU time is the steadier figure).
//!
//! - One common period (T_c = 3.53 s, window [0.2, 0.2 + T_c]) with HHT-α (Δt = 1e-4 s): the
//!   linear model, and Backlash + ContactLine on both stages (the case of issue 15).
//! - "before" is the path of main @05be893 as it can still be called: every Newton iteration
//!   refactorises J and Newton iterates to 1e-12 m ([`TangentUpdate::Refactorise`]), and an
//!   observer evaluates the internal force again at every sample (what the output loop did).
//!   "after" is the default: J⁻¹ (linear) or J₀⁻¹ with Woodbury updates formed once per step
//!   size, the piecewise-affine stop, the step-end force from the balance equation and the
//!   stepper's own mesh forces in the samples.
//! - A nonlinear speed study: input speed 100…3000 r/min (8 points), Backlash + ContactLine, on
//!   both cores, each point from the frozen statics through a settling time of 0.05 s, then two
//!   common periods; Δt = T_mesh,2 / 32 (32 steps per stage-2 mesh period, capped at 1e-4 s). The
//!   steady state is judged by the stage LSCs of the two consecutive common periods: their largest
//!   difference over the points is printed (a periodic response gives equal LSCs).
//! - Dormand–Prince at ode45's tolerances (rtol 1e-3, atol 1e-6) on the linear model.

mod common;
use common::{time, time_wall_cpu};
use epicyclic::analysis::LoadSharing;
use epicyclic::assembly::{assemble, Evaluator, System};
use epicyclic::model::{preset, MeshLawSpec, StiffnessModel, TrainSpec};
use epicyclic::solve::{
    simulate_with, Flow, Method, NullObserver, Observer, RunStats, Sample, TangentUpdate, Trajectory,
};
use epicyclic::{sim_config, PeriodicRun, SimulationRun};

/// The output loop of main @05be893: the internal force evaluated again at every sample.
struct ReEvaluate<'a> {
    ev: Evaluator<'a>,
    work: Vec<f64>,
}

impl Observer for ReEvaluate<'_> {
    fn observe(&mut self, s: &Sample<'_>) -> Flow {
        self.ev.set_time(s.t_s);
        self.ev.internal_force(s.q, s.v, &mut self.work);
        Flow::Continue
    }
}

/// One integration of `spec` with its `[simulation]` settings: stats and the samples from the
/// window start on. `before` selects the path of main (module docs).
fn integrate(spec: &TrainSpec, before: bool) -> (RunStats, Trajectory, System) {
    let train = spec.validate().unwrap_or_else(|e| panic!("{e}"));
    let system = assemble(&train).unwrap_or_else(|e| panic!("{e}"));
    let config = sim_config(&train);
    let mut trajectory = Trajectory::from_time(train.simulation.window_s.0);
    let stats = if before {
        let mut again = ReEvaluate { ev: Evaluator::new(&system), work: vec![0.0; system.dof_count()] };
        let mut obs = (&mut trajectory, &mut again);
        simulate_with(&system, &config, TangentUpdate::Refactorise, &mut obs)
    } else {
        simulate_with(&system, &config, TangentUpdate::LowRank, &mut trajectory)
    }
    .unwrap_or_else(|e| panic!("{e}"))
    .stats;
    (stats, trajectory, system)
}

/// Stage LSCs of the samples with t₀ ≤ t < t₁.
fn lsc(system: &System, tr: &Trajectory, (t0, t1): (f64, f64)) -> Vec<f64> {
    let idx: Vec<usize> =
        (0..tr.times_s.len()).filter(|&i| tr.times_s[i] >= t0 && tr.times_s[i] < t1).collect();
    let times: Vec<f64> = idx.iter().map(|&i| tr.times_s[i]).collect();
    let forces: Vec<Vec<f64>> = idx.iter().map(|&i| tr.mesh_forces_n[i].clone()).collect();
    let sharing = LoadSharing::from_samples(system, &times, &forces).unwrap_or_else(|e| panic!("{e}"));
    sharing.stages.iter().map(|s| s.lsc).collect()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

fn nonlinear(mut spec: TrainSpec) -> TrainSpec {
    for stage in [&mut spec.stage1, &mut spec.stage2] {
        stage.law = MeshLawSpec::Backlash { backlash_um: 100.0 };
        stage.stiffness_model = StiffnessModel::ContactLine;
    }
    spec
}

/// Prints before / after of one common period of `spec` and checks that both give the same LSCs.
fn compare(label: &str, spec: &TrainSpec, runs: usize, exact: f64) {
    let mut out = [None, None];
    let walls = [true, false].map(|before| {
        time_wall_cpu(runs, || {
            out[usize::from(!before)] = Some(integrate(spec, before));
        })
    });
    let window = {
        let w = spec.validate().unwrap_or_else(|e| panic!("{e}")).simulation.window_s;
        (w.0, w.1 * (1.0 - 1e-12))
    };
    let [Some(b), Some(a)] = &out else { return };
    let d = max_diff(&lsc(&b.2, &b.1, window), &lsc(&a.2, &a.1, window));
    println!("  {label}:");
    for (name, (wall, cpu), s) in
        [("before (refactorise, re-evaluate)", walls[0], &b.0), ("after (Woodbury)", walls[1], &a.0)]
    {
        println!(
            "    {name:<34} {:>8.1} ms wall {:>7.1} ms CPU  {:>5.0}× exact  ({} steps, {:.2} µs CPU/step, {} factorisations, {} low-rank updates, {} Newton)",
            wall * 1e3,
            cpu * 1e3,
            wall / exact,
            s.accepted_steps,
            cpu / s.accepted_steps as f64 * 1e6,
            s.factorizations,
            s.low_rank_updates,
            s.newton_iterations
        );
    }
    println!(
        "    speed-up {:.1}× wall, {:.1}× CPU; largest stage-LSC difference {d:.1e}",
        walls[0].0 / walls[1].0,
        walls[0].1 / walls[1].1
    );
}

/// The speed-study points: (input speed [r/min], spec).
fn speed_points() -> Vec<(f64, TrainSpec)> {
    let base = nonlinear(preset("paper").unwrap_or_else(|e| panic!("{e}")));
    (0..8)
        .map(|i| {
            let rpm = 100.0 + 2900.0 * f64::from(i) / 7.0;
            let mut s = base.clone();
            s.operating.input_speed_rpm = rpm;
            // stage-2 mesh frequency z_S Ω_S / 2π with Ω_S = 8 Ω_I for the default teeth
            let f_mesh2 = 40.0 * 8.0 * rpm / 60.0;
            s.simulation.dt_s = (1.0 / (32.0 * f_mesh2)).min(1e-4);
            s.simulation.window_start_s = 0.05;
            s.simulation.window_periods = 2;
            (rpm, s)
        })
        .collect()
}

/// Stage LSCs of a point over its first and its second common period.
type PeriodLscs = (Vec<f64>, Vec<f64>);

/// The speed study on two threads (points interleaved); per point the LSCs of both periods.
fn speed_study(points: &[(f64, TrainSpec)], before: bool) -> (Vec<PeriodLscs>, u64) {
    let solve = |(_, spec): &(f64, TrainSpec)| {
        let (stats, tr, system) = integrate(spec, before);
        let (t0, t2) = spec.validate().unwrap_or_else(|e| panic!("{e}")).simulation.window_s;
        let t1 = 0.5 * (t0 + t2);
        ((lsc(&system, &tr, (t0, t1)), lsc(&system, &tr, (t1, t2 * (1.0 - 1e-12)))), stats.accepted_steps)
    };
    let mut results: Vec<Option<(PeriodLscs, u64)>> = vec![None; points.len()];
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..2)
            .map(|w| {
                scope.spawn(move || {
                    points
                        .iter()
                        .enumerate()
                        .skip(w)
                        .step_by(2)
                        .map(|(i, p)| (i, solve(p)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for h in handles {
            for (i, r) in h.join().unwrap_or_else(|_| panic!("a point panicked")) {
                results[i] = Some(r);
            }
        }
    });
    let steps = results.iter().flatten().map(|r| r.1).sum();
    (results.into_iter().flatten().map(|r| r.0).collect(), steps)
}

fn print_speed_study(runs: usize) {
    let points = speed_points();
    let mut out = [None, None];
    let walls = [true, false].map(|before| {
        time_wall_cpu(runs, || {
            out[usize::from(!before)] = Some(speed_study(&points, before));
        })
    });
    let [Some((b, steps)), Some((a, _))] = &out else { return };
    println!(
        "  speed study 100…3000 r/min, 8 points, Backlash + ContactLine, 2 threads ({steps} steps in all):"
    );
    for (name, (wall, cpu)) in
        [("before (refactorise, re-evaluate)", walls[0]), ("after (Woodbury)", walls[1])]
    {
        println!("    {name:<34} {:>9.1} ms wall {:>9.1} ms CPU", wall * 1e3, cpu * 1e3);
    }
    println!("    speed-up {:.1}× wall, {:.1}× CPU", walls[0].0 / walls[1].0, walls[0].1 / walls[1].1);
    let mut periodic = 0.0_f64;
    let mut paths = 0.0_f64;
    for (((rpm, _), (p1, p2)), (q1, _)) in points.iter().zip(a).zip(b) {
        periodic = periodic.max(max_diff(p1, p2));
        paths = paths.max(max_diff(p1, q1));
        println!(
            "    {rpm:>6.0} r/min  LSC {:.4} {:.4}  (next period {:+.1e} {:+.1e})",
            p1[0],
            p1[1],
            p2[0] - p1[0],
            p2[1] - p1[1]
        );
    }
    println!("    steady state: largest LSC change between consecutive periods {periodic:.1e}; before vs after {paths:.1e}");
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        println!("integrators: bench");
        return;
    }
    let runs: usize = std::env::var("EPICYCLIC_BENCH_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(3);
    let spec = preset("paper").unwrap_or_else(|e| panic!("{e}"));
    let train = spec.validate().unwrap_or_else(|e| panic!("{e}"));
    let exact = time(runs * 10, || {
        PeriodicRun::new(&spec).unwrap_or_else(|e| panic!("{e}"));
    });
    println!("one common period of the default model ({runs} runs, median wall time):");
    println!("  exact periodic (baseline)    {:>10.3} ms", exact * 1e3);
    compare("HHT-α Δt = 1e-4 s, linear", &spec, runs, exact);
    compare(
        "HHT-α Δt = 1e-4 s, Backlash + ContactLine on both stages",
        &nonlinear(spec.clone()),
        runs,
        exact,
    );
    print_speed_study(runs);
    let mut cfg = sim_config(&train);
    cfg.method = Method::DormandPrince { rtol: 1e-3, atol: 1e-6, fixed_step_s: None, max_step_s: None };
    let mut stats_d = None;
    let dopri = time(runs.min(3), || {
        let r = SimulationRun::new(train.clone(), cfg, &mut NullObserver).unwrap_or_else(|e| panic!("{e}"));
        stats_d = Some(r.outcome.stats);
    });
    if let Some(s) = stats_d {
        println!(
            "  Dormand–Prince 1e-3/1e-6     {:>10.3} ms   {:.0}× exact   ({} steps, {} rejected, {} RHS, {:.2} µs/RHS)",
            dopri * 1e3,
            dopri / exact,
            s.accepted_steps,
            s.rejected_steps,
            s.rhs_evaluations,
            dopri / s.rhs_evaluations as f64 * 1e6
        );
    }
}
