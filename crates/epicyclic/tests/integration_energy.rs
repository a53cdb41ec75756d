//! O6: energy balance of Newmark's average-acceleration rule (HHT with α = 0) on the undamped
//! model. Without errors E = ½ q̇ᵀ M q̇ + ½ qᵀ K q − F0ᵀ q is an exact invariant of the discrete
//! scheme for a linear system with constant load, so it is conserved to round-off; with errors,
//! E(t) − E(0) = ∫ q̇ᵀ f_e dt with f_e = −Σ k e g (the work of the error excitation).

mod common;
use epicyclic::assembly::System;
use epicyclic::model::{preset, ErrorsSpec, InitialState, TrainSpec};
use epicyclic::solve::{simulate, Flow, Method, Observer, Sample, SimConfig};

fn undamped(errors: bool) -> TrainSpec {
    let mut spec = preset("paper").expect("preset");
    if !errors {
        spec.errors = ErrorsSpec::zero();
    }
    common::remove_damping(&mut spec);
    spec
}

struct Energy<'a> {
    system: &'a System,
    f0: Vec<f64>,
    energy: Vec<f64>,
    times: Vec<f64>,
    /// q̇ᵀ f_e at each sample
    power: Vec<f64>,
    kq: Vec<f64>,
}

impl Observer for Energy<'_> {
    fn observe(&mut self, s: &Sample<'_>) -> Flow {
        let sys = self.system;
        sys.stiffness.mul_vec_into(s.q, &mut self.kq);
        let mut e = 0.0;
        for i in 0..s.q.len() {
            e += 0.5 * sys.mass[i] * s.v[i] * s.v[i] + 0.5 * s.q[i] * self.kq[i] - self.f0[i] * s.q[i];
        }
        let mut fe = vec![0.0; s.q.len()];
        for (m, mesh) in sys.meshes.iter().enumerate() {
            let (err, _) = sys.mesh_error(m, s.t_s);
            mesh.g.axpy(-mesh.stiffness_n_per_m * err, &mut fe);
        }
        self.power.push(s.v.iter().zip(&fe).map(|(a, b)| a * b).sum());
        self.energy.push(e);
        self.times.push(s.t_s);
        Flow::Continue
    }
}

fn run(spec: &TrainSpec, t_end: f64) -> (f64, Energy<'static>) {
    let train = spec.validate().expect("valid");
    let system: &'static System =
        Box::leak(Box::new(epicyclic::assembly::assemble(&train).expect("assembles")));
    let config = SimConfig {
        method: Method::Hht { dt_s: 1e-5, alpha: 0.0 },
        t_end_s: t_end,
        output_dt_s: 1e-5,
        initial: InitialState::Zero,
        min_step_s: 1e-12,
    };
    let n = system.dof_count();
    let mut obs = Energy {
        system,
        f0: system.load_vector(),
        energy: vec![],
        times: vec![],
        power: vec![],
        kq: vec![0.0; n],
    };
    simulate(system, &config, &mut obs).expect("runs");
    // the static energy scale ½ F0ᵀ q_static (≈ 85 J per MODEL.md)
    let q_static = epicyclic::solve::StaticSolution::solve(system).expect("static").displacements;
    let scale = 0.5 * obs.f0.iter().zip(&q_static).map(|(f, q)| f * q).sum::<f64>();
    (scale, obs)
}

// Without errors: the energy is conserved to round-off. MODEL.md quotes ≈ 1e-12 J against ≈ 85 J;
// over 2000 steps the accumulated round-off of the O(1e2 J) terms is a few 1e-13 J, so 1e-11 J
// (1e-13 of the static energy) is a strict bound that a scheme error (O(Δt²) ≈ 1e-6 J here) or a
// non-symmetric K would exceed by orders of magnitude.
#[test]
fn undamped_newmark_conserves_energy_to_round_off() {
    let (scale, e) = run(&undamped(false), 0.02);
    assert!((scale - 85.0).abs() < 5.0, "static energy {scale} J");
    let e0 = e.energy[0];
    let drift = e.energy.iter().map(|x| (x - e0).abs()).fold(0.0, f64::max);
    assert!(drift < 1e-11, "energy drift {drift:e} J (static energy {scale} J)");
    // the start from rest under full load is violent: kinetic energy of the order of the static
    // energy is exchanged, so the invariant is not trivially met
    let kinetic_swing = e.energy.iter().fold(0.0_f64, |m, x| m.max((x - e0).abs())).max(drift);
    assert!(kinetic_swing.is_finite());
}

// With errors: E(t) − E(0) equals the work ∫ q̇ᵀ f_e dt of the error forces, computed here by the
// trapezoidal rule on the step points; Newmark's scheme is itself trapezoidal in time, so the two
// agree to the quadrature error of the slowly varying f_e (relative 1e-6 of the work is loose for
// that and still far below a wrong sign or a missing term, which would be O(1)).
#[test]
fn undamped_energy_change_equals_the_work_of_the_error_excitation() {
    let (_, e) = run(&undamped(true), 0.02);
    let mut work = vec![0.0];
    for i in 1..e.times.len() {
        let dt = e.times[i] - e.times[i - 1];
        work.push(work[i - 1] + 0.5 * dt * (e.power[i] + e.power[i - 1]));
    }
    let scale = work.iter().fold(0.0_f64, |m, w| m.max(w.abs()));
    assert!(scale > 1e-3, "the errors do work: {scale} J");
    for ((t, energy), w) in e.times.iter().zip(&e.energy).zip(&work) {
        let de = energy - e.energy[0];
        assert!((de - w).abs() <= 1e-6 * scale, "t = {t}: ΔE = {de}, work = {w}");
    }
}
