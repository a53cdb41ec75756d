//! P21 and P22 of PLANETARY.md §11 (not run in the prototype): time integration of a train with a
//! turning carrier, whose Coriolis and centripetal terms live in the System's operators.

use epicyclic::analysis::LoadSharing;
use epicyclic::assembly::{assemble_topology, System};
use epicyclic::model::topology::*;
use epicyclic::model::{topology_preset, InitialState, TopologySpec};
use epicyclic::solve::{simulate, Flow, Method, Observer, Sample, SimConfig, Trajectory};
use epicyclic::{PlanetaryRun, RunOptions};

fn demo(input_rpm: f64) -> TopologySpec {
    let mut s = topology_preset("demo-30-30-90").expect("known").expect("builds");
    s.operating.input_speed_rpm = input_rpm;
    s
}

struct Energy<'a> {
    system: &'a System,
    f: Vec<f64>,
    kq: Vec<f64>,
    h: Vec<f64>,
    kinetic_max: f64,
}

impl Observer for Energy<'_> {
    fn observe(&mut self, s: &Sample<'_>) -> Flow {
        let sys = self.system;
        sys.stiffness_eff().mul_vec_into(s.q, &mut self.kq);
        let (mut t, mut v) = (0.0, 0.0);
        for i in 0..s.q.len() {
            t += 0.5 * sys.mass[i] * s.v[i] * s.v[i];
            v += 0.5 * s.q[i] * self.kq[i] - self.f[i] * s.q[i];
        }
        self.kinetic_max = self.kinetic_max.max(t);
        self.h.push(t + v);
        Flow::Continue
    }
}

/// P21: with C = 0, constant stiffness and no errors, H = ½q̇ᵀMq̇ + ½qᵀK_eff q − (F0 + F_cf)ᵀq is
/// conserved because q̇ᵀGq̇ ≡ 0; Newmark's average-acceleration rule (HHT α = 0) is the implicit
/// midpoint rule for a linear system, which keeps quadratic invariants exactly, so H drifts only
/// by round-off (measured 2.8e-14 of the largest kinetic energy; 1e-12 leaves room for the
/// summation order). Demo train at Ω_c = 100 rad/s (sun 400 rad/s), started from rest under load.
#[test]
fn p21_energy_is_conserved_with_gyroscopic_terms() {
    let rpm = 400.0 * 60.0 / std::f64::consts::TAU;
    let topo = demo(rpm).validate().expect("valid");
    assert!((topo.carrier_speed_rad_per_s(0) - 100.0).abs() < 1e-9);
    let system = assemble_topology(&topo);
    assert!(!system.is_symmetric(), "the carrier turns");
    let config = SimConfig {
        method: Method::Hht { dt_s: 1e-5, alpha: 0.0 },
        t_end_s: 0.01,
        output_dt_s: 1e-5,
        initial: InitialState::Zero,
        min_step_s: 1e-12,
    };
    let n = system.dof_count();
    let mut obs = Energy {
        system: &system,
        f: system.load_vector(),
        kq: vec![0.0; n],
        h: Vec::new(),
        kinetic_max: 0.0,
    };
    simulate(&system, &config, &mut obs).expect("integrates");
    let drift = obs.h.iter().map(|h| (h - obs.h[0]).abs()).fold(0.0, f64::max);
    eprintln!("P21: max |H − H0| / max T = {:e} over {} samples", drift / obs.kinetic_max, obs.h.len());
    assert!(drift <= 1e-12 * obs.kinetic_max, "drift {drift:e} J of {:e} J", obs.kinetic_max);
}

/// P22: rotating carrier (sun 1000 r/min, Ω_c = 26.2 rad/s) with a sun eccentricity, a planet
/// eccentricity and a pin-hole error, damped so that the start-up transient decays: HHT from the
/// frozen-time static state, window [0.2 s, 0.2 s + T_c], gives the LSC of the exact periodic
/// solution sampled at the same instants to 1e-8, as MODEL.md O5.
#[test]
fn p22_time_integration_agrees_with_the_exact_periodic_solution() {
    let mut spec = demo(1000.0);
    spec.member[0].errors.eccentricity_um = 10.0;
    spec.member[0].errors.eccentricity_phase_deg = 30.0;
    spec.planet_set[0].planet_errors = vec![PlanetErrorSpec {
        planet: 2,
        tooth_thickness_um: 0.0,
        eccentricity_um: 5.0,
        eccentricity_phase_deg: 0.0,
    }];
    spec.planet_set[0].pin_errors_um = vec![PinErrorSpec { planet: 1, tangential: 10.0, radial: 0.0 }];
    for step in &mut spec.planet_set[0].steps {
        for m in &mut step.meshes {
            m.damping_ns_per_m = 1e4;
        }
    }
    spec.planet_set[0].bearing.radial_ns_per_m = 1e3;
    spec.planet_set[0].bearing.tangential_ns_per_m = 1e3;
    for m in &mut spec.member {
        m.support.radial_ns_per_m = 1e3;
    }
    let exact = PlanetaryRun::new(&spec, RunOptions::default()).expect("exact");
    let system = &exact.system;
    let period = exact.steady.solution.period_s;
    let (t0, t1) = (0.2, 0.2 + period);
    let config = SimConfig {
        method: Method::Hht { dt_s: 1e-4, alpha: 0.0 },
        t_end_s: t1,
        output_dt_s: 1e-4,
        initial: InitialState::FrozenStatic,
        min_step_s: 1e-12,
    };
    let mut traj = Trajectory::from_time(t0);
    simulate(system, &config, &mut traj).expect("integrates");
    let end = traj.times_s.iter().position(|&t| t >= t1 * (1.0 - 1e-12)).unwrap_or(traj.times_s.len());
    let (times, forces) = (&traj.times_s[..end], &traj.mesh_forces_n[..end]);
    let exact_forces: Vec<Vec<f64>> = times
        .iter()
        .map(|&t| {
            let mut f = vec![0.0; system.meshes.len()];
            exact.steady.solution.mesh_forces_into(t, &mut f);
            f
        })
        .collect();
    let a = LoadSharing::from_samples(system, times, forces).expect("lsc");
    let b = LoadSharing::from_samples(system, times, &exact_forces).expect("lsc");
    let fbar = system.stages[0].nominal_force_n;
    let worst = forces
        .iter()
        .zip(&exact_forces)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max);
    for (x, y) in a.stages.iter().zip(&b.stages) {
        eprintln!(
            "P22 {}: HHT {:.10} exact {:.10} (Δ {:e}); worst force error {:e} F̄",
            x.name,
            x.lsc,
            y.lsc,
            (x.lsc - y.lsc).abs(),
            worst / fbar
        );
        assert!((x.lsc - y.lsc).abs() < 1e-8, "{}: {} vs {}", x.name, x.lsc, y.lsc);
        assert!(y.lsc > 1.05, "the errors do change the sharing: {}", y.lsc);
    }
}
