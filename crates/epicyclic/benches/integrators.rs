//! One common period (T_c = 3.53 s, window [0.2, 0.2 + T_c]) of the default model with HHT-α
//! (Δt = 1e-4 s) and with Dormand–Prince at ode45's tolerances (rtol 1e-3, atol 1e-6), side by
//! side with the exact periodic solution as the baseline. A plain timing harness (criterion would
//! need ten or more samples of a 15 s Dormand–Prince run): `cargo bench --bench integrators`.
//! Set EPICYCLIC_BENCH_RUNS to change the repetitions (the median is reported).

mod common;
use common::time;
use epicyclic::model::preset;
use epicyclic::solve::{Method, NullObserver};
use epicyclic::{sim_config, PeriodicRun, SimulationRun};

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
    let mut stats_h = None;
    let hht = time(runs, || {
        let r = SimulationRun::new(train.clone(), sim_config(&train), &mut NullObserver)
            .unwrap_or_else(|e| panic!("{e}"));
        stats_h = Some(r.outcome.stats);
    });
    let mut cfg = sim_config(&train);
    cfg.method = Method::DormandPrince { rtol: 1e-3, atol: 1e-6, fixed_step_s: None, max_step_s: None };
    let mut stats_d = None;
    let dopri = time(runs.min(3), || {
        let r = SimulationRun::new(train.clone(), cfg, &mut NullObserver).unwrap_or_else(|e| panic!("{e}"));
        stats_d = Some(r.outcome.stats);
    });
    println!("one common period of the default model ({runs} runs, median wall time):");
    println!("  exact periodic (baseline)    {:>10.3} ms   1.0", exact * 1e3);
    if let Some(s) = stats_h {
        println!(
            "  HHT-α Δt = 1e-4 s            {:>10.3} ms   {:.0}×   ({} steps, {:.2} µs/step)",
            hht * 1e3,
            hht / exact,
            s.accepted_steps,
            hht / s.accepted_steps as f64 * 1e6
        );
    }
    if let Some(s) = stats_d {
        println!(
            "  Dormand–Prince 1e-3/1e-6     {:>10.3} ms   {:.0}×   ({} steps, {} rejected, {} RHS, {:.2} µs/RHS)",
            dopri * 1e3,
            dopri / exact,
            s.accepted_steps,
            s.rejected_steps,
            s.rhs_evaluations,
            dopri / s.rhs_evaluations as f64 * 1e6
        );
        println!("  Dormand–Prince / HHT: {:.0}×", dopri / hht);
    }
}
