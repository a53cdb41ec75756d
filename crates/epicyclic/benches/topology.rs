//! `run` and `modes` through the topology path against the star path, side by side (issue 9):
//! the default star assembled by `star_train.rs` and lowered through `assemble_topology`, and
//! `lin-parker-1999` (anchored by a carrier shaft for `run`). Median wall time of repeated calls
//! in one process. Run: `cargo bench -p epicyclic --bench topology`.

mod common;
use epicyclic::assembly::{assemble, assemble_topology};
use epicyclic::modal::{train_modes, ModalAnalysis};
use epicyclic::model::topology::{EndSpec, RoleSpec};
use epicyclic::model::{lower_star, preset, topology_preset};
use epicyclic::{PlanetaryRun, RunOptions, SteadyState};

fn main() {
    let runs = 200;
    let train = preset("paper").expect("preset").validate().expect("valid");
    let star_run = common::time(runs, || {
        let s = assemble(&train).expect("assembles");
        std::hint::black_box(SteadyState::of(&s, RunOptions::default()).expect("solves"));
    });
    let lowered_run = common::time(runs, || {
        let s = assemble_topology(&lower_star(&train));
        std::hint::black_box(SteadyState::of(&s, RunOptions::default()).expect("solves"));
    });
    let star_modes = common::time(runs, || {
        let s = assemble(&train).expect("assembles");
        std::hint::black_box(ModalAnalysis::new(&s).expect("modes"));
    });
    let lowered_modes = common::time(runs, || {
        let s = assemble_topology(&lower_star(&train));
        std::hint::black_box(train_modes(&s).expect("modes"));
    });
    let mut lp = topology_preset("lin-parker-1999").expect("known").expect("builds");
    let modes_topo = lp.validate().expect("valid");
    lp.member[0].role = RoleSpec::Input(EndSpec { torque_n_m: Some(100.0), ..EndSpec::default() });
    lp.member[2].role =
        RoleSpec::Output(EndSpec { shaft_stiffness_u_n_per_m: Some(1e9), ..EndSpec::default() });
    let lp_run = common::time(runs, || {
        std::hint::black_box(PlanetaryRun::new(&lp, RunOptions::default()).expect("runs"));
    });
    let lp_modes = common::time(runs, || {
        std::hint::black_box(train_modes(&assemble_topology(&modes_topo)).expect("modes"));
    });
    println!("star run (star_train.rs)      {:>9.1} µs", star_run * 1e6);
    println!(
        "star run (lowered, topology)  {:>9.1} µs  ratio {:.3}",
        lowered_run * 1e6,
        lowered_run / star_run
    );
    println!("star modes (ModalAnalysis)    {:>9.1} µs", star_modes * 1e6);
    println!(
        "star modes (train_modes)      {:>9.1} µs  ratio {:.3}",
        lowered_modes * 1e6,
        lowered_modes / star_modes
    );
    println!("lin-parker-1999 run           {:>9.1} µs", lp_run * 1e6);
    println!("lin-parker-1999 modes         {:>9.1} µs", lp_modes * 1e6);
}
