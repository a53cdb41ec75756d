//! Cost of the tooth-contact model (CONTACT.md §6.6): one right-hand-side evaluation and 0.5 s of
//! simulated time of the ADAMS case (`adams-paper`: ramps from rest, IMPACT law, HHT Δt = 2e-5 s),
//! side by side with the lumped model of the same case (HHT at the preset's Δt = 1e-5 s and at the
//! contact model's 2e-5 s). The contact run is timed twice, refactorising the Newton matrix at every
//! iteration and with Woodbury updates of the structural matrix (the flank gradients move with
//! the state, so each iteration recomputes J₀⁻¹ g for the loaded flanks). A plain timing harness: `cargo bench --bench contact`. Set
//! EPICYCLIC_BENCH_RUNS to change the repetitions (the median is reported).

mod common;
use common::time;
use epicyclic::assembly::{assemble, Evaluator};
use epicyclic::contact::{
    contact_sim_config, initial_state, simulate_from_with, ContactEvaluator, ContactModel, QuasiStatic,
};
use epicyclic::model::preset;
use epicyclic::sim_config;
use epicyclic::solve::{Method, NullObserver, RunStats, TangentUpdate};
use std::hint::black_box;

fn rhs_costs(runs: usize) -> (f64, f64) {
    let train = preset("adams-paper").and_then(|s| s.validate()).unwrap_or_else(|e| panic!("{e}"));
    let model = ContactModel::new(&train).unwrap_or_else(|e| panic!("{e}"));
    let mut qs = QuasiStatic::new(&model);
    qs.solve(0.2).unwrap_or_else(|e| panic!("{e}"));
    let (q, v) = (qs.state().0.to_vec(), qs.state().1.to_vec());
    let mut ev = ContactEvaluator::new(&model);
    let mut out = vec![0.0; q.len()];
    ev.set_time(0.2);
    let reps = 2000;
    let contact = time(runs, || {
        for _ in 0..reps {
            ev.internal_force(black_box(&q), black_box(&v), &mut out);
        }
    }) / reps as f64;
    let system = assemble(&train).unwrap_or_else(|e| panic!("{e}"));
    let mut lumped_ev = Evaluator::new(&system);
    lumped_ev.set_time(0.2);
    let zeros = vec![0.0; system.dof_count()];
    let lumped = time(runs, || {
        for _ in 0..reps * 10 {
            lumped_ev.internal_force(black_box(&zeros), black_box(&zeros), &mut out);
        }
    }) / (reps * 10) as f64;
    (contact, lumped)
}

fn print_run(label: &str, wall: f64, s: &RunStats, baseline: f64) {
    println!(
        "  {label:<36} {:>9.1} ms  {:>6.1}×  ({} steps, {:.2} Newton/step, {} RHS, {:.1} µs/step)",
        wall * 1e3,
        wall / baseline,
        s.accepted_steps,
        s.newton_iterations as f64 / s.accepted_steps as f64,
        s.rhs_evaluations,
        wall / s.accepted_steps as f64 * 1e6
    );
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        println!("contact: bench");
        return;
    }
    let runs: usize = std::env::var("EPICYCLIC_BENCH_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(3);
    let (contact_rhs, lumped_rhs) = rhs_costs(runs);
    println!("one right-hand-side evaluation (adams-paper, loaded state; median of {runs}):");
    println!("  contact model (6 meshes × 2 flanks × 20 slices) {:>8.2} µs", contact_rhs * 1e6);
    println!(
        "  lumped model                                   {:>8.3} µs   ratio {:.0}×",
        lumped_rhs * 1e6,
        contact_rhs / lumped_rhs
    );
    let train = preset("adams-paper").and_then(|s| s.validate()).unwrap_or_else(|e| panic!("{e}"));
    let model = ContactModel::new(&train).unwrap_or_else(|e| panic!("{e}"));
    let cfg = contact_sim_config(&model);
    let (q0, v0) = initial_state(&model, cfg.initial, 0.0).unwrap_or_else(|e| panic!("{e}"));
    let contact_run = |tangent| {
        let mut stats = RunStats::default();
        let wall = time(runs, || {
            stats = simulate_from_with(&model, &cfg, tangent, (0.0, &q0, &v0), &mut NullObserver)
                .unwrap_or_else(|e| panic!("{e}"))
                .stats;
        });
        (wall, stats)
    };
    let (contact_dense, stats_cd) = contact_run(TangentUpdate::Refactorise);
    let (contact, stats_c) = contact_run(TangentUpdate::LowRank);
    let system = assemble(&train).unwrap_or_else(|e| panic!("{e}"));
    let lumped_cfg = sim_config(&train);
    let mut stats_l = RunStats::default();
    let lumped = time(runs, || {
        stats_l = epicyclic::solve::simulate(&system, &lumped_cfg, &mut NullObserver)
            .unwrap_or_else(|e| panic!("{e}"))
            .stats;
    });
    let mut coarse = lumped_cfg;
    coarse.method = Method::Hht { dt_s: 2e-5, alpha: -0.05 };
    let mut stats_l2 = RunStats::default();
    let lumped2 = time(runs, || {
        stats_l2 = epicyclic::solve::simulate(&system, &coarse, &mut NullObserver)
            .unwrap_or_else(|e| panic!("{e}"))
            .stats;
    });
    println!("0.5 s of simulated time, adams-paper from rest (median wall time of {runs}):");
    print_run("lumped HHT Δt = 1e-5 s (preset)", lumped, &stats_l, lumped);
    print_run("lumped HHT Δt = 2e-5 s", lumped2, &stats_l2, lumped);
    print_run("contact HHT 2e-5 s, refactorising", contact_dense, &stats_cd, lumped);
    print_run("contact HHT 2e-5 s, Woodbury", contact, &stats_c, lumped);
    println!(
        "  contact Woodbury / refactorising: {:.2} ({} vs {} factorisations, {} low-rank updates)",
        contact / contact_dense,
        stats_c.factorizations,
        stats_cd.factorizations,
        stats_c.low_rank_updates
    );
    println!("  contact / lumped at the same Δt: {:.1}×", contact / lumped2);
}
