//! Dynamic oracles of the tooth-contact model (CONTACT.md §8, §9): dynamics against quasi-statics
//! (CO9c), the balances (CO11) and the ADAMS start-up of §9.3.

mod common;
use epicyclic::contact::{contact_sim_config, ContactEvaluator, ContactModel, ContactRun, QuasiStatic};
use epicyclic::model::{preset, ErrorsSpec, InitialState, TrainSpec};
use epicyclic::solve::{Flow, Method, Observer, Sample, SimConfig};

fn model_of(spec: &TrainSpec) -> ContactModel {
    ContactModel::new(&spec.validate().expect("valid")).expect("contact model")
}

/// Stage LSCs (max over stars and samples) of drive-force rows.
fn stage_lsc(rows: &[Vec<f64>]) -> [f64; 2] {
    let mut out = [0.0_f64; 2];
    for f in rows {
        for (k, o) in out.iter_mut().enumerate() {
            let s: f64 = f[3 * k..3 * k + 3].iter().sum();
            for x in &f[3 * k..3 * k + 3] {
                *o = o.max(3.0 * x / s);
            }
        }
    }
    out
}

// CO9c: at 17 r/min the dynamic response equals the quasi-static one: HHT (Δt = 2e-5 s) from the
// Steady state 20 ms before the LSC maximum, over a 40 ms window around it, changes the stage LSC
// by less than 4e-4 (prototype: 1.28234 / 1.28272 against the quasi-static 1.28237).
#[test]
fn dynamic_response_at_the_paper_speed_equals_the_quasi_static_one() {
    let model = model_of(&preset("paper").expect("preset"));
    let period = 60.0 / 17.0;
    let coarse: Vec<f64> = (0..600).map(|k| period * k as f64 / 600.0).collect();
    let scan = ContactRun::quasi_static(&model, &coarse).expect("quasi-static");
    let t_max = scan.sharing.expect("defined").stages[0].star_max_time_s[0];
    let (start, window) = ((t_max - 0.02).max(0.0), (t_max - 0.01, t_max + 0.03));
    let mut config = contact_sim_config(&model);
    config.initial = InitialState::FrozenStatic;
    config.t_end_s = window.1;
    config.output_dt_s = 1e-4;
    let dynamic = ContactRun::dynamic(&model, &config, start, window).expect("integrates");
    let times: Vec<f64> = dynamic.samples.iter().map(|s| s.t_s).collect();
    let statics = ContactRun::quasi_static(&model, &times).expect("quasi-static");
    let rows = |r: &ContactRun| -> Vec<Vec<f64>> {
        r.samples.iter().map(|s| s.meshes.iter().map(|m| m.drive_force_n).collect()).collect()
    };
    let (d, s) = (stage_lsc(&rows(&dynamic)), stage_lsc(&rows(&statics)));
    for k in 0..2 {
        assert!((d[k] - s[k]).abs() < 4e-4, "stage {k}: dynamic {} quasi-static {}", d[k], s[k]);
        assert!(s[k] > 1.28, "the window holds the maximum: {}", s[k]);
    }
    let stats = dynamic.outcome.expect("outcome").stats;
    assert!(stats.newton_iterations as f64 / stats.accepted_steps as f64 <= 3.0, "{stats:?}");
}

fn cross(r: [f64; 2], f: [f64; 2]) -> f64 {
    r[0] * f[1] - r[1] * f[0]
}

// CO11 (i), (ii): the Newton–Euler forces of every mesh flank (in-plane ±F c_f d at the contact
// point, torques about the rotation axes including the eccentric arm, axial F s_f h κ/r_b) equal
// the virtual-work form −F ∇δ_n (prototype: 6e-17 relative; 1e-12 here), and their power on both
// bodies is −F δ̇_n (action–reaction plus the involute property).
#[test]
fn newton_euler_contact_forces_equal_the_virtual_work_form() {
    let model = model_of(&preset("paper").expect("preset"));
    let mut qs = QuasiStatic::new(&model);
    qs.solve(0.37).expect("converges");
    let (q, _) = qs.state();
    let q = q.to_vec();
    let v: Vec<f64> = (0..q.len()).map(|i| 1e-3 * ((i * 7919) % 13) as f64 - 6e-3).collect();
    let mut ev = ContactEvaluator::new(&model);
    let mut f = vec![0.0; q.len()];
    ev.set_time(0.37);
    ev.internal_force(&q, &v, &mut f);
    let poses = ev.poses(&q).to_vec();
    for (k, st) in ev.flanks.iter().enumerate().filter(|(_, s)| s.force_n > 0.0) {
        let p = &model.flanks[k].pair;
        let (fa, fb) = (st.force_n, st.force_n * p.cos_base_helix);
        let d = st.line.direction;
        let on_b = [fb * d[0], fb * d[1]];
        let arm = |b: usize| {
            [st.contact_point_m[0] - poses[b].axis_m[0], st.contact_point_m[1] - poses[b].axis_m[1]]
        };
        let axial = |kappa: f64, teeth: &epicyclic::contact::ToothSet, rb: f64| {
            fa * p.sin_base_helix * teeth.helix_sign * kappa / rb
        };
        let ne = [
            -cross(arm(p.body_a), on_b),
            -on_b[0],
            -on_b[1],
            axial(st.line.kappa_a_m, &p.teeth_a, p.base_radius_a_m()),
            cross(arm(p.body_b), on_b),
            on_b[0],
            on_b[1],
            axial(st.line.kappa_b_m, &p.teeth_b, p.base_radius_b_m()),
        ];
        let mut power = 0.0;
        for j in 0..8 {
            let vw = -fa * st.gradient[j];
            let scale = fa * 0.3;
            assert!((ne[j] - vw).abs() < 1e-12 * scale, "flank {k} entry {j}: NE {} VW {vw}", ne[j]);
            power += ne[j] * v[st.dofs[j]];
        }
        assert!(
            (power + fa * st.rate_m_per_s).abs() < 1e-12 * fa * 0.1,
            "power {power} vs {}",
            -fa * st.rate_m_per_s
        );
    }
}

/// (t, q, q̇, Q = F0 − f) of one sample.
type Row = (f64, Vec<f64>, Vec<f64>, Vec<f64>);

/// Records a [`Row`] at every sample.
struct Energetic<'a> {
    ev: ContactEvaluator<'a>,
    rows: Vec<Row>,
}

impl Observer for Energetic<'_> {
    fn observe(&mut self, s: &Sample<'_>) -> Flow {
        let n = s.q.len();
        let (mut f, mut load) = (vec![0.0; n], vec![0.0; n]);
        self.ev.set_time(s.t_s);
        self.ev.internal_force(s.q, s.v, &mut f);
        self.ev.loads(&mut load);
        let generalised: Vec<f64> = load.iter().zip(&f).map(|(l, f)| l - f).collect();
        self.rows.push((s.t_s, s.q.to_vec(), s.v.to_vec(), generalised));
        Flow::Continue
    }
}

fn run_energetic(model: &ContactModel, config: &SimConfig) -> Vec<Row> {
    let mut obs = Energetic { ev: ContactEvaluator::new(model), rows: Vec::new() };
    let outcome = epicyclic::contact::simulate(model, config, 0.0, &mut obs).expect("integrates");
    assert_eq!(outcome.stats.rejected_steps, 0, "no sub-steps");
    obs.rows
}

// CO11 (iii): HHT with α = 0 (Newmark average acceleration) satisfies
// Δ(½ q̇ᵀM q̇) = ½ (Q_n + Q_{n+1})·(q_{n+1} − q_n) in every step, an exact identity of the method
// up to the Newton tolerance (1e-12 m: 1e-6 of the largest term here), on the ADAMS start-up.
#[test]
fn newmark_steps_balance_kinetic_energy_against_the_work_of_the_forces() {
    let model = model_of(&preset("adams-paper").expect("preset"));
    let mut config = contact_sim_config(&model);
    config.method = Method::Hht { dt_s: 2e-5, alpha: 0.0 };
    config.t_end_s = 0.004;
    config.output_dt_s = 2e-5;
    let rows = run_energetic(&model, &config);
    let ev = ContactEvaluator::new(&model);
    for w in rows.windows(2) {
        let ((_, q0, v0, g0), (_, q1, v1, g1)) = (&w[0], &w[1]);
        let dk = ev.kinetic_energy_j(v1) - ev.kinetic_energy_j(v0);
        let terms: Vec<f64> = (0..q0.len()).map(|i| 0.5 * (g0[i] + g1[i]) * (q1[i] - q0[i])).collect();
        let work: f64 = terms.iter().sum();
        let scale: f64 = terms.iter().map(|x| x.abs()).sum::<f64>().max(1e-9);
        assert!((dk - work).abs() < 1e-6 * scale, "ΔT {dk:e} vs work {work:e} (scale {scale:e})");
    }
}

// CO11 (iv): without damping and with frozen weights, E = T + V_struct + V_contact − W_ext is
// conserved by Newmark (α = 0) to O(Δt²). Frozen weights: `Sharp` weights (0 or 1) at input
// speed 0, released from the static equilibrium with random rates of about 1 mm/s, so the contact
// points move by a fraction of a µm and no slice contact crosses a zone edge (checked: the weight
// sums stay constant). E stays within 1e-3 of the vibration energy. (With live `Linear` weights E
// changes by the parametric work ∫ Σ k_s δ² ẇ/2 dt, which is of the order of the vibration energy
// here.)
#[test]
fn undamped_vibration_conserves_energy_when_the_weights_do_not_move() {
    let mut spec = preset("paper").expect("preset");
    spec.errors = ErrorsSpec::zero();
    spec.contact.weighting = epicyclic::model::SliceWeighting::Sharp;
    common::remove_damping(&mut spec);
    let mut train = spec.validate().expect("valid");
    train.input_speed_rad_per_s = 0.0;
    let model = ContactModel::new(&train).expect("model");
    let mut qs = QuasiStatic::new(&model);
    qs.solve(0.0).expect("static");
    let q0 = qs.state().0.to_vec();
    let v0: Vec<f64> =
        (0..q0.len()).map(|i| 1e-3 * (((i * 7919) % 17) as f64 / 8.5 - 1.0) / model.scales[i]).collect();
    let mut config = contact_sim_config(&model);
    config.method = Method::Hht { dt_s: 2e-6, alpha: 0.0 };
    config.t_end_s = 0.002;
    config.output_dt_s = 2e-5;
    let mut obs = Energetic { ev: ContactEvaluator::new(&model), rows: Vec::new() };
    epicyclic::contact::simulate_from(&model, &config, 0.0, &q0, &v0, &mut obs).expect("integrates");
    let mut ev = ContactEvaluator::new(&model);
    let torque = model.loads[0].1;
    let (mut energies, mut weights) = (Vec::new(), Vec::new());
    for (t, q, v, _) in &obs.rows {
        let mut f = vec![0.0; q.len()];
        ev.set_time(*t);
        ev.internal_force(q, v, &mut f);
        let contact: f64 = ev.flanks.iter().map(|s| s.energy_j).sum();
        energies.push(ev.kinetic_energy_j(v) + ev.structural_energy_j(q) + contact - torque * (q[0] - q0[0]));
        weights.push(ev.flanks.iter().map(|s| s.weight_sum).collect::<Vec<_>>());
    }
    assert!(weights.iter().all(|w| *w == weights[0]), "a slice contact entered or left the zone");
    let vibration = ev.kinetic_energy_j(&v0);
    for e in &energies {
        assert!(
            (e - energies[0]).abs() < 1e-3 * vibration,
            "E drift {:e} J of {vibration:e} J",
            e - energies[0]
        );
    }
}

/// Stage totals of drive forces at each sample of a run.
fn totals(run: &ContactRun, stage: usize) -> Vec<(f64, f64)> {
    run.samples
        .iter()
        .map(|s| (s.t_s, s.meshes[3 * stage..3 * stage + 3].iter().map(|m| m.drive_force_n).sum()))
        .collect()
}

// §9.3: the ADAMS case (perfect geometry, IMPACT law, ramps over 0.01 s, from rest) follows the
// STEP ramp without overshoot: zero force at t = 0, about half load at 5 ms (prototype 236 / 239 /
// 222 kN; ±15 kN here, the printed values are single dynamic samples), ≥ 95 % of the mean on every
// mesh by 10 ms (prototype 8.9–9.6 ms), the stage totals rising monotonically to 10 ms, and no
// sample of the first 20 ms above the steady envelope of 20–50 ms (+0.5 %); the coast flanks never
// touch. The mean is the analytic T/(N r_b cos β_b) = 449.05 kN / 224.53 kN.
#[test]
fn adams_start_up_rises_from_zero_to_the_mean_within_the_ramp_without_overshoot() {
    let model = model_of(&preset("adams-paper").expect("preset"));
    let mut config = contact_sim_config(&model);
    config.t_end_s = 0.05;
    let run = ContactRun::dynamic(&model, &config, 0.0, (0.0, 0.05)).expect("integrates");
    let at = |t: f64| run.samples.iter().find(|s| (s.t_s - t).abs() < 1e-9).expect("sample");
    // zero to round-off: a gap of 1e-16 m carries 1e-7 N
    assert!(at(0.0).meshes.iter().all(|m| m.drive_force_n.abs() < 1.0));
    for (m, want) in at(0.005).meshes[..3].iter().zip([236e3, 239e3, 222e3]) {
        assert!((m.drive_force_n - want).abs() < 15e3, "5 ms: {}", m.drive_force_n);
    }
    let means = [model.layout.stages[0].nominal_force_n, model.layout.stages[1].nominal_force_n];
    assert!((means[0] - 449.05e3).abs() < 10.0 && (means[1] - 224.53e3).abs() < 10.0, "{means:?}");
    for (k, m) in at(0.010).meshes.iter().enumerate() {
        assert!(m.drive_force_n >= 0.95 * means[k / 3], "10 ms mesh {k}: {}", m.drive_force_n);
    }
    for stage in 0..2 {
        let tot = totals(&run, stage);
        assert!(
            tot.windows(2).filter(|w| w[1].0 <= 0.0101).all(|w| w[1].1 >= w[0].1),
            "stage {stage} not monotonic"
        );
        let steady = run
            .samples
            .iter()
            .filter(|s| s.t_s >= 0.02)
            .flat_map(|s| s.meshes[3 * stage..3 * stage + 3].iter().map(|m| m.drive_force_n))
            .fold(0.0, f64::max);
        let early = run
            .samples
            .iter()
            .filter(|s| s.t_s < 0.02)
            .flat_map(|s| s.meshes[3 * stage..3 * stage + 3].iter().map(|m| m.drive_force_n))
            .fold(0.0, f64::max);
        assert!(early <= 1.005 * steady, "stage {stage}: overshoot {early} over the steady maximum {steady}");
    }
    assert!(!run.coast_contact_seen());
}
