//! The periodic steady state of a planetary train with time-varying mesh stiffness (the exact
//! shooting solver of `run_tv.rs` on a System with a turning carrier), the step of
//! `[simulation] steps_per_mesh_period` from the System's fastest mesh, and the plain messages of
//! the topology form (a member with two roles, mesh phases that are exact fractions).

use epicyclic::analysis::LoadSharing;
use epicyclic::assembly::{assemble, assemble_topology};
use epicyclic::mesh::StiffnessModel;
use epicyclic::modal::{mesh_harmonic_selection, snap_cycle, REPORTED_MESH_HARMONICS};
use epicyclic::model::topology::*;
use epicyclic::model::{preset, topology_preset, InitialState, ModelError, TopologySpec, PRESETS};
use epicyclic::solve::{fastest_mesh_period_s, simulate, Method, SimConfig, Trajectory};
use epicyclic::{PlanetaryPeriodic, PlanetarySimulationRun, PlanetaryTimeVaryingRun, RunOptions};

fn demo(input_rpm: f64) -> TopologySpec {
    let mut s = topology_preset("demo-30-30-90").expect("known").expect("builds");
    s.operating.input_speed_rpm = input_rpm;
    s
}

/// Every mesh rectangular, every mesh, bearing and support damped (a decaying transient, positive
/// group totals), the sun meshes offset by half a Newmark step of `steps` per mesh period so that
/// no step falls on a jump of the rectangular wave (where round-off of τ could put identical planets
/// on different sides of it).
fn time_varying(mut spec: TopologySpec, steps: usize) -> TopologySpec {
    for m in &mut spec.planet_set[0].steps[0].meshes {
        m.stiffness_model = StiffnessModel::Rectangular;
        m.damping_ns_per_m = 1e4;
    }
    spec.planet_set[0].steps[0].meshes[0].mesh_phase_offset = 0.5 / steps as f64;
    spec.planet_set[0].bearing.radial_ns_per_m = 1e3;
    spec.planet_set[0].bearing.tangential_ns_per_m = 1e3;
    for m in &mut spec.member {
        m.support.radial_ns_per_m = 1e3;
    }
    spec
}

/// The shooting solution is the exact periodic solution of the Newmark (average-acceleration)
/// discretisation, which is HHT-α at α = 0. So a long HHT run at α = 0 with the same step Δt = T_m/N,
/// on the same System (carrier at 250 r/min: Coriolis, centripetal and centrifugal terms), must
/// settle on it: both carry the same O(Δt²) integrator error, and what is left is the decayed
/// start-up transient and the linear solves' round-off. The case has a pin-hole error (constant in
/// the carrier frame) and a sun eccentricity (a rotating frame: the Floquet part of the shooting).
/// After 0.2 s (the slowest mode's decay time is a few ms) the mesh forces over one common period
/// agree to 1e-8 F̄ and the group LSCs to 1e-8, as the star's O7 test and P22 (measured: 8.9e-12 F̄,
/// LSC to 7e-13, 23040 samples).
#[test]
fn planetary_time_varying_run_is_where_a_long_hht_run_settles() {
    let steps = 256;
    let mut spec = time_varying(demo(1000.0), steps);
    spec.planet_set[0].pin_errors_um = vec![PinErrorSpec { planet: 1, tangential: 10.0, radial: 0.0 }];
    spec.member[0].errors.eccentricity_um = 10.0;
    spec.member[0].errors.eccentricity_phase_deg = 30.0;
    let run = PlanetaryTimeVaryingRun::new(&spec, steps).expect("shooting");
    let system = &run.system;
    assert!(!system.is_symmetric(), "the carrier turns");
    let dt = run.solution.step_s();
    let (t0, t1) = (0.2, 0.2 + run.solution.period_s);
    let config = SimConfig {
        method: Method::Hht { dt_s: dt, alpha: 0.0 },
        t_end_s: t1,
        output_dt_s: dt,
        initial: InitialState::FrozenStatic,
        min_step_s: 1e-12,
    };
    let mut traj = Trajectory::from_time(t0);
    simulate(system, &config, &mut traj).expect("integrates");
    let end = traj.times_s.iter().position(|&t| t >= t1 * (1.0 - 1e-12)).unwrap_or(traj.times_s.len());
    let (times, forces) = (&traj.times_s[..end], &traj.mesh_forces_n[..end]);
    let mut shot = Vec::with_capacity(times.len());
    for &t in times {
        let step = (t / dt).round() as usize;
        assert!((step as f64 * dt - t).abs() < 1e-6 * dt, "samples on the step grid");
        let mut f = vec![0.0; system.meshes.len()];
        run.solution.mesh_forces_at_step(system, step, &mut f);
        shot.push(f);
    }
    let fbar = system.stages[0].nominal_force_n;
    let worst = forces
        .iter()
        .zip(&shot)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max);
    let a = LoadSharing::from_samples(system, times, forces).expect("lsc");
    let b = LoadSharing::from_samples(system, times, &shot).expect("lsc");
    for (x, y) in a.stages.iter().zip(&b.stages) {
        eprintln!(
            "{}: HHT {:.10} shooting {:.10} (Δ {:e}); worst force error {:e} F̄ over {} samples",
            x.name,
            x.lsc,
            y.lsc,
            (x.lsc - y.lsc).abs(),
            worst / fbar,
            times.len()
        );
        assert!((x.lsc - y.lsc).abs() < 1e-8, "{}: {} vs {}", x.name, x.lsc, y.lsc);
        assert!(y.lsc > 1.05, "the errors change the sharing: {}", y.lsc);
    }
    assert!(worst < 1e-8 * fbar, "forces: {:e} F̄", worst / fbar);
    // the run samples the same steady state over its own common period
    assert_eq!(run.times_s.len(), run.solution.steps_per_period());
    assert!((run.sharing.stages[0].lsc - b.stages[0].lsc).abs() < 1e-9);
    // the pin loads come from the same shooting (recorded bearing deflections)
    let pins = run.pin_loads.as_ref().expect("pin loads");
    assert!(pins[0].lsc > 1.05, "the pin error loads its neighbours' pins: {}", pins[0].lsc);
}

/// With in-phase meshing (30 sun teeth, N = 5), identical planets and no errors the train keeps
/// its cyclic symmetry at every instant, also with the carrier turning (the frame terms are the
/// same for every planet), so the periodic steady state shares the load exactly: LSC = 1 in both
/// groups and on the pins, to the shooting's round-off on forces of order F̄ (1e-9). This goes
/// through `PlanetaryPeriodic`, the router `epicyclic run` uses, at its default step count.
#[test]
fn in_phase_meshing_with_a_turning_carrier_shares_the_load_equally() {
    let mut spec = time_varying(demo(1000.0), epicyclic::DEFAULT_STEPS_PER_MESH_PERIOD);
    spec.planet_set[0].count = Some(5);
    let run = PlanetaryPeriodic::new(&spec, RunOptions::default()).expect("runs");
    let PlanetaryPeriodic::TimeVarying(tv) = &run else { panic!("a time-varying model is shot") };
    assert!(tv.topology.carrier_speed_rad_per_s(0).abs() > 1.0, "the carrier turns");
    for g in &run.sharing().stages {
        assert!((g.lsc - 1.0).abs() < 1e-9, "{}: LSC {}", g.name, g.lsc);
    }
    for p in run.pin_loads().as_ref().expect("pins") {
        assert!((p.lsc - 1.0).abs() < 1e-9, "pins of set {}: {}", p.set, p.lsc);
    }
    // and the stiffness did vary: the sun-mesh force is not constant over the period
    let f: Vec<f64> = run.mesh_forces_n().iter().map(|row| row[0]).collect();
    let (lo, hi) = f.iter().fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(hi - lo > 1e-3 * hi.abs(), "force range {lo}..{hi}");
    // a constant-stiffness model keeps the exact harmonic path
    let exact = PlanetaryPeriodic::new(&demo(1000.0), RunOptions::default()).expect("runs");
    assert!(matches!(exact, PlanetaryPeriodic::Exact(_)));
}

/// `steps_per_mesh_period` = n on a topology model: Δt = min(dt_s, T_mesh,fast / n), with the
/// demo's mesh frequency written from its tooth numbers: the carrier turns at z_s/(z_s + z_r) =
/// 1/4 of the sun, so the sun mesh runs at z_s (1 − 1/4) = 22.5 and the ring mesh at
/// z_r · 1/4 = 22.5 × the sun's revolutions: T = 60 / (rpm · 22.5) s. Tolerance: one rounding.
#[test]
fn steps_per_mesh_period_gives_the_demo_step_from_its_fastest_mesh() {
    for rpm in [100.0, 3000.0] {
        let mut spec = demo(rpm);
        spec.simulation.steps_per_mesh_period = Some(32);
        spec.simulation.dt_s = 1.0;
        let (_, system, settings, _) =
            PlanetarySimulationRun::prepare(&spec, &Default::default()).expect("prepares");
        let expected = 60.0 / (rpm * 22.5 * 32.0);
        assert!((settings.dt_s - expected).abs() <= 1e-15 * expected, "{rpm} r/min: {} s", settings.dt_s);
        let period = fastest_mesh_period_s(&system).expect("toothed");
        assert!((period - 60.0 / (rpm * 22.5)).abs() <= 1e-15 * period);
    }
    // dt_s still caps it
    let mut spec = demo(100.0);
    spec.simulation.steps_per_mesh_period = Some(2);
    let (_, _, settings, _) = PlanetarySimulationRun::prepare(&spec, &Default::default()).expect("prepares");
    assert_eq!(settings.dt_s, spec.simulation.dt_s);
    // lumped meshes have no mesh cycle: the field is refused, named
    let mut lp = topology_preset("lin-parker-1999").expect("known").expect("builds");
    lp.simulation.steps_per_mesh_period = Some(32);
    let e = PlanetarySimulationRun::prepare(&lp, &Default::default()).expect_err("refused").to_string();
    assert!(e.contains("simulation.steps_per_mesh_period") && e.contains("teeth"), "{e}");
}

/// The star form keeps its validation-time formula T = 2π / (Ω z_ring max(1, z_large/z_small)), so
/// its step stays bitwise what it was; the System's `fastest_mesh_period_s` gives bitwise the same
/// period for every star preset (its ratio is one exact rounding of the same fraction, which the
/// presets' tooth numbers make exact). Read back with n = 1 and a dt_s cap far above it.
#[test]
fn the_star_presets_step_is_bitwise_the_systems_fastest_mesh_period() {
    for (name, _) in PRESETS {
        let mut spec = preset(name).expect("preset");
        spec.simulation.steps_per_mesh_period = Some(1);
        spec.simulation.dt_s = 1e6;
        let train = spec.validate().expect("valid");
        let system = assemble(&train).expect("assembles");
        let period = fastest_mesh_period_s(&system).expect("toothed");
        assert_eq!(train.simulation.dt_s.to_bits(), period.to_bits(), "{name}");
    }
}

fn invalid_path(e: &ModelError) -> &str {
    match e {
        ModelError::Invalid { path, .. } => path,
        _ => "",
    }
}

/// A member given two roles is refused in words that say what is wrong, naming the field, the
/// roles and the member, both from a file and from `--set`.
#[test]
fn a_member_both_held_and_input_is_refused_plainly() {
    let example =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/demo-30-30-90.toml"))
            .expect("example");
    let text = example.replacen("[member.role.input]", "[member.role.held]\n[member.role.input]", 1);
    let e = TopologySpec::from_toml_str(&text).expect_err("two roles");
    let m = e.to_string();
    assert_eq!(invalid_path(&e), "member[0].role", "{m}");
    assert!(m.contains("held and input") && m.contains("`sun`") && m.contains("not both"), "{m}");
    let e = demo(1000.0).with_override("member[1].role.input", "{torque_n_m = 1.0}").expect_err("two roles");
    let m = e.to_string();
    assert_eq!(invalid_path(&e), "member[1].role", "{m}");
    assert!(m.contains("held and input") && m.contains("`ring`"), "{m}");
    // other parse errors keep their own message
    let e =
        TopologySpec::from_toml_str(&example.replacen("mass_kg", "mass_kgg", 1)).expect_err("unknown key");
    assert!(matches!(e, ModelError::Parse(_)), "{e}");
}

/// The mesh phases of identical, equally spaced planets are exact fractions z k / N (cycles):
/// N = 3 gives 0, 0, 0 and N = 4 gives 0, 1/2, 0, 1/2 for the 30-tooth sun, reported exactly,
/// not at 1e-15 from them; the ring's γ_rs-shifted phase is not a simple fraction and stays.
#[test]
fn exact_mesh_phases_are_reported_exactly() {
    for (count, expected) in [(3, vec![0.0, 0.0, 0.0]), (4, vec![0.0, 0.5, 0.0, 0.5])] {
        let mut spec = demo(1000.0);
        spec.planet_set[0].count = Some(count);
        let system = assemble_topology(&spec.validate().expect("valid"));
        let groups = mesh_harmonic_selection(&system, REPORTED_MESH_HARMONICS);
        assert_eq!(groups[0].phases, expected, "sun group, N = {count}");
        assert_eq!(groups[0].harmonics.len(), 5);
        let ring = groups[1].phases[0];
        assert!(ring > 0.01 && ring < 0.99 && snap_cycle(ring) == ring, "ring phase {ring}");
    }
    assert_eq!(snap_cycle(1.8e-15), 0.0);
    assert_eq!(snap_cycle(1.0 - 2e-15), 0.0);
    assert_eq!(snap_cycle(1.0 / 3.0 + 3e-16), 1.0 / 3.0);
    assert_eq!(snap_cycle(0.767474), 0.767474);
    assert_eq!(snap_cycle(1e-9), 1e-9, "farther than 1e-12 from a fraction: kept");
}
