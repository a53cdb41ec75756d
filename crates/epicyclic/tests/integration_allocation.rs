//! "No allocation per step": a counting global allocator shows that doubling the number of time
//! steps of a run does not change the number of heap allocations, for HHT (linear and nonlinear
//! laws) and for Dormand–Prince. Everything a run allocates (workspaces, the initial state, the
//! output buffers) is allocated once, before the first step.

use epicyclic::assembly::{assemble, System};
use epicyclic::model::{preset, InitialState, MeshLawSpec, StiffnessModel};
use epicyclic::solve::{simulate, Method, NullObserver, SimConfig};
use std::alloc::{GlobalAlloc, Layout, System as Heap};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocations made by this thread (the test harness's other threads do not count).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { Heap.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { Heap.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_of(system: &System, method: Method, t_end: f64) -> usize {
    let config = SimConfig {
        method,
        t_end_s: t_end,
        output_dt_s: 1e-3,
        initial: InitialState::FrozenStatic,
        min_step_s: 1e-12,
    };
    let before = count();
    simulate(system, &config, &mut NullObserver).expect("runs");
    count() - before
}

fn check(system: &System, method: Method, t_end: f64) {
    // a first run pays the process's one-time lazy initialisations
    allocations_of(system, method, t_end);
    let short = allocations_of(system, method, t_end);
    let long = allocations_of(system, method, 2.0 * t_end);
    assert_eq!(short, long, "{method:?}: {short} allocations for {t_end} s, {long} for twice as long");
}

fn paper_system() -> System {
    assemble(&preset("paper").and_then(|s| s.validate()).expect("valid")).expect("assembles")
}

#[test]
fn hht_on_the_linear_model_allocates_nothing_per_step() {
    check(&paper_system(), Method::Hht { dt_s: 1e-4, alpha: -0.05 }, 0.02);
}

#[test]
fn hht_with_nonlinear_laws_and_time_varying_stiffness_allocates_nothing_per_step() {
    let mut spec = preset("paper").expect("preset");
    spec.stage1.law = MeshLawSpec::ContactLoss;
    spec.stage2.law = MeshLawSpec::Backlash { backlash_um: 10.0 };
    spec.stage1.stiffness_model = StiffnessModel::ContactLine;
    spec.stage2.stiffness_model = StiffnessModel::Rectangular;
    let system = assemble(&spec.validate().expect("valid")).expect("assembles");
    check(&system, Method::Hht { dt_s: 1e-4, alpha: -0.05 }, 0.02);
}

#[test]
fn dormand_prince_allocates_nothing_per_step() {
    let method = Method::DormandPrince { rtol: 1e-3, atol: 1e-6, fixed_step_s: None, max_step_s: None };
    check(&paper_system(), method, 0.002);
}
