//! A simulation that goes unstable stops with an error naming the time and the degree of freedom,
//! never NaN output; observers can stop a run; bad requests are refused.

use epicyclic::assembly::assemble;
use epicyclic::model::{preset, InitialState};
use epicyclic::solve::{
    simulate, Flow, IntegrationError, Method, NullObserver, Observer, Sample, SimConfig, StopReason,
};

fn config(method: Method, t_end: f64) -> SimConfig {
    SimConfig {
        method,
        t_end_s: t_end,
        output_dt_s: 1e-4,
        initial: InitialState::FrozenStatic,
        min_step_s: 1e-12,
    }
}

/// Records whether any sample ever carried a non-finite value.
struct NanWatch(bool);

impl Observer for NanWatch {
    fn observe(&mut self, s: &Sample<'_>) -> Flow {
        self.0 |= s.q.iter().chain(s.v).chain(s.mesh_forces_n).any(|x| !x.is_finite());
        Flow::Continue
    }
}

// Explicit Dormand–Prince with adaptivity off at Δt = 1e-4 s, fifty times above its stability
// limit (≈ 2e-6 s for the 285 kHz support modes): the state grows without bound and must be
// caught as soon as it stops being finite, with the time and the DOF named.
#[test]
fn explicit_method_far_above_its_stability_limit_stops_with_a_named_dof() {
    let system = assemble(&preset("paper").and_then(|s| s.validate()).expect("valid")).expect("assembles");
    let method = Method::DormandPrince { rtol: 1e-3, atol: 1e-6, fixed_step_s: Some(1e-4), max_step_s: None };
    let mut watch = NanWatch(false);
    let err = simulate(&system, &config(method, 0.5), &mut watch).expect_err("must blow up");
    match &err {
        IntegrationError::NonFinite { t_s, dof } => {
            assert!(*t_s > 0.0 && *t_s < 0.5, "{t_s}");
            assert!(!dof.is_empty());
        }
        other => panic!("unexpected error {other}"),
    }
    assert!(err.to_string().contains("unstable"), "{err}");
    assert!(!watch.0, "a non-finite sample reached the observer");
}

// A negative mass forced past validation (validation rejects it) makes the system unstable: the
// sun's x motion grows as e^{λt} with λ = √(K/|m|) ≈ 1.8e6 1/s, overflowing within a millisecond.
// The adaptive explicit method follows that growth faithfully and must stop with an error, never
// emit NaN. (A strongly implicit method at λΔt ≫ 1 damps the growing mode numerically instead;
// that is a property of the scheme, not a silent failure.)
#[test]
fn negative_mass_forced_past_validation_is_reported_not_emitted_as_nan() {
    let mut system =
        assemble(&preset("paper").and_then(|s| s.validate()).expect("valid")).expect("assembles");
    system.mass[5] = -system.mass[5];
    let mut watch = NanWatch(false);
    let method = Method::DormandPrince { rtol: 1e-3, atol: 1e-6, fixed_step_s: None, max_step_s: None };
    let result = simulate(&system, &config(method, 0.01), &mut watch);
    assert!(result.is_err(), "a negative mass must not integrate quietly: {result:?}");
    assert!(!watch.0, "a non-finite sample reached the observer");
}

struct StopAt(f64);

impl Observer for StopAt {
    fn observe(&mut self, s: &Sample<'_>) -> Flow {
        if s.t_s >= self.0 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    }
}

#[test]
fn an_observer_can_stop_the_run() {
    let system = assemble(&preset("paper").and_then(|s| s.validate()).expect("valid")).expect("assembles");
    let out = simulate(&system, &config(Method::Hht { dt_s: 1e-4, alpha: -0.05 }, 1.0), &mut StopAt(0.01))
        .expect("runs");
    assert_eq!(out.stop, StopReason::ObserverStopped);
    assert!((out.stats.t_final_s - 0.01).abs() < 1e-9, "{}", out.stats.t_final_s);
}

#[test]
fn nonsensical_requests_are_refused() {
    let system = assemble(&preset("paper").and_then(|s| s.validate()).expect("valid")).expect("assembles");
    for method in [Method::Hht { dt_s: -1e-4, alpha: -0.05 }, Method::Hht { dt_s: 1e-4, alpha: 0.5 }] {
        let e = simulate(&system, &config(method, 0.1), &mut NullObserver).expect_err("refused");
        assert!(matches!(e, IntegrationError::BadConfig(_)), "{e}");
    }
    let e = simulate(&system, &config(Method::Hht { dt_s: 1e-4, alpha: 0.0 }, f64::NAN), &mut NullObserver)
        .expect_err("refused");
    assert!(matches!(e, IntegrationError::BadConfig(_)), "{e}");
}
