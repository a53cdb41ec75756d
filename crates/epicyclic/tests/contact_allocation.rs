//! "No allocation per step" for the tooth-contact model: doubling the simulated time of an HHT run
//! does not change the number of heap allocations (everything is allocated before the first step).

use epicyclic::contact::{contact_sim_config, simulate, ContactModel};
use epicyclic::model::preset;
use epicyclic::solve::NullObserver;
use std::alloc::{GlobalAlloc, Layout, System as Heap};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { Heap.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { Heap.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_of(model: &ContactModel, t_end: f64) -> usize {
    let mut config = contact_sim_config(model);
    config.t_end_s = t_end;
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    simulate(model, &config, 0.0, &mut NullObserver).expect("runs");
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

#[test]
fn contact_model_hht_allocates_nothing_per_step() {
    // the ADAMS start-up: contacts enter during the ramp, IMPACT law, stiff motion driver
    let model =
        ContactModel::new(&preset("adams-paper").and_then(|s| s.validate()).expect("valid")).expect("model");
    // A first run pays one-time lazy initialisations of the process (the counter is global, and
    // their count varies from run to run); they are not per step, so they are left out of the
    // comparison.
    allocations_of(&model, 0.004);
    let short = allocations_of(&model, 0.004);
    let long = allocations_of(&model, 0.008);
    assert_eq!(short, long, "{short} allocations for 4 ms, {long} for 8 ms");
}
