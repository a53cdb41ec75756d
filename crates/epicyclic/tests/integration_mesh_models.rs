//! Mesh stiffness models (O18, MODEL.md §6), the STEP function and ramps (O19, §7.4, §1.2), and
//! the nonlinear mesh laws in time integration (§7): contact loss, backlash, IMPACT.

use epicyclic::assembly::Drive;
use epicyclic::mesh::{contact_line_length_m, step, step_derivative, StiffnessModel, StiffnessVariation};
use epicyclic::model::{preset, MeshLawSpec, TrainSpec};
use epicyclic::solve::{Method, NullObserver, Trajectory};
use epicyclic::{sim_config, SimulationRun};

/// Drive-flank (ε_α, p_bt, β_b) of stage k of the default train.
fn flank(k: usize) -> (f64, f64, f64) {
    let train = preset("paper").and_then(|s| s.validate()).expect("valid");
    let f = train.stages[k].mesh.drive;
    (f.transverse_contact_ratio, f.transverse_base_pitch_m, f.base_helix_angle_rad)
}

/// Breakpoints of the piecewise-linear L(τ): where a contact line's end crosses a corner of the
/// plane of action, i.e. (τ + j) p_bt ∈ {0, g_α, b tan β_b, g_α + b tan β_b}.
fn breakpoints(eps: f64, p: f64, b: f64, beta: f64) -> Vec<f64> {
    let g = eps * p;
    let mut v = vec![0.0, 1.0];
    for c in [0.0, g, b * beta.tan(), g + b * beta.tan()] {
        let x = c / p;
        v.push(x - x.floor());
    }
    v.sort_by(f64::total_cmp);
    v
}

// O18: ⟨L⟩ = L̄ = ε_α b / cos β_b exactly. L(τ) is piecewise linear between the breakpoints, so the
// trapezoidal rule on the breakpoints is exact; the only error is round-off (1e-12 relative).
#[test]
fn contact_line_length_averages_to_its_nominal_value_over_a_mesh_cycle() {
    let b = 0.08;
    for k in 0..2 {
        let (eps, p, beta) = flank(k);
        let pts = breakpoints(eps, p, b, beta);
        let l = |t: f64| contact_line_length_m(t, eps, p, b, beta);
        let mut integral = 0.0;
        for w in pts.windows(2) {
            // each segment is linear: evaluate just inside its ends to stay on the segment
            let (a, c) = (w[0], w[1]);
            if c - a < 1e-15 {
                continue;
            }
            let (la, lc) = (l(a + 1e-13 * (c - a)), l(c - 1e-13 * (c - a)));
            integral += 0.5 * (la + lc) * (c - a);
        }
        let mean = eps * b / beta.cos();
        assert!((integral / mean - 1.0).abs() < 1e-10, "stage {k}: {integral} vs {mean}");
    }
}

// O18: for the default drive flank and b = 80 mm, L/L̄ ranges over [0.94901, 1.03289] (stage 1)
// and [0.94458, 1.03067] (stage 2). The extremes of a piecewise-linear function sit at its
// breakpoints, so evaluating there is exact (±5e-6: half a unit of the printed digit).
#[test]
fn contact_line_stiffness_ranges_match_the_printed_bounds() {
    for (k, lo, hi) in [(0, 0.94901, 1.03289), (1, 0.94458, 1.03067)] {
        let (eps, p, beta) = flank(k);
        let mean = eps * 0.08 / beta.cos();
        let vals: Vec<f64> = breakpoints(eps, p, 0.08, beta)
            .iter()
            .flat_map(|&t| [t, (t - 1e-12).max(0.0), (t + 1e-12).min(1.0 - 1e-15)])
            .map(|t| contact_line_length_m(t, eps, p, 0.08, beta) / mean)
            .collect();
        let (min, max) =
            vals.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        assert!((min - lo).abs() < 5e-6 && (max - hi).abs() < 5e-6, "stage {k}: [{min}, {max}]");
    }
}

// O18: the rectangular wave alternates between n₋/ε and n₊/ε (exactly, to round-off) and its cycle
// mean is exactly 1. MODEL.md prints 0.7183/1.4367 (stage 1) and 0.7373/1.4746 (stage 2); those
// were formed from ε rounded to four decimals (2/1.3921 = 1.43668 while 2/1.392132 = 1.436645), so
// they are checked to 1e-4.
#[test]
fn rectangular_wave_alternates_between_the_printed_levels_and_averages_to_one() {
    for (k, lo, hi) in [(0, 0.7183, 1.4367), (1, 0.7373, 1.4746)] {
        let (eps, p, beta) = flank(k);
        let v = StiffnessVariation {
            model: StiffnessModel::Rectangular,
            rotor: 0,
            teeth_factor: 1.0,
            star_angle_rad: 0.0,
            phase_offset: 0.0,
            contact_ratio: eps,
            base_pitch_m: p,
            face_width_m: 0.08,
            base_helix_rad: beta,
        };
        let (top, bottom) = (v.factor(0.0), v.factor(0.99));
        assert!(
            (top - 2.0 / eps).abs() < 1e-15 && (bottom - 1.0 / eps).abs() < 1e-15,
            "stage {k}: {top}, {bottom}"
        );
        assert!(
            (top - hi).abs() < 1e-4 && (bottom - lo).abs() < 1e-4,
            "stage {k}: {top}, {bottom} (ε = {eps})"
        );
        // mean: n₊ (ε − n₋) + n₋ (1 − ε + n₋), divided by ε, is 1 exactly
        let frac = eps - eps.floor();
        let mean = v.factor(0.0) * frac + v.factor(0.999_999) * (1.0 - frac);
        assert!((mean - 1.0).abs() < 1e-14, "{mean}");
    }
}

// O18: with β = 0 the contact-line model reduces to the rectangular wave (every line spans the
// face), and a slice-by-slice spur count converges to L(τ) at O(1/slices).
#[test]
fn contact_line_model_reduces_to_the_rectangular_wave_and_to_the_slice_count() {
    let (eps, p, beta) = flank(0);
    let b = 0.08;
    for i in 0..200 {
        let tau = (i as f64 + 0.5) / 200.0;
        let spur = contact_line_length_m(tau, eps, p, b, 0.0) / b;
        let n = if tau < eps - eps.floor() { eps.floor() + 1.0 } else { eps.floor() };
        assert_eq!(spur, n, "τ = {tau}");
        let slices = 4000;
        let mut count = 0.0;
        for s in 0..slices {
            let zeta = (s as f64 + 0.5) * b / slices as f64;
            let phase = tau - zeta * beta.tan() / p;
            let x = phase - phase.floor();
            count += if x < eps - eps.floor() { eps.floor() + 1.0 } else { eps.floor() };
        }
        let sliced = count * b / slices as f64 / beta.cos();
        let exact = contact_line_length_m(tau, eps, p, b, beta);
        assert!((sliced - exact).abs() < 4.0 * b / slices as f64, "τ = {tau}: {sliced} vs {exact}");
    }
}

// O19: STEP(x₀) = h₀, STEP(x₁) = h₁, the midpoint is (h₀ + h₁)/2, zero slope at both ends, and
// the derivative matches a central difference (1e-6 relative for h = 1e-6 of the interval).
#[test]
fn step_function_meets_its_end_and_midpoint_conditions() {
    let (x0, h0, x1, h1) = (0.2, -1.5, 0.7, 4.0);
    assert_eq!(step(x0, x0, h0, x1, h1), h0);
    assert_eq!(step(x1, x0, h0, x1, h1), h1);
    assert!((step(0.45, x0, h0, x1, h1) - 1.25).abs() < 1e-15);
    assert_eq!(step_derivative(x0, x0, h0, x1, h1), 0.0);
    assert_eq!(step_derivative(x1, x0, h0, x1, h1), 0.0);
    for i in 1..50 {
        let x = x0 + (x1 - x0) * i as f64 / 50.0;
        let h = 1e-6 * (x1 - x0);
        let fd = (step(x + h, x0, h0, x1, h1) - step(x - h, x0, h0, x1, h1)) / (2.0 * h);
        let d = step_derivative(x, x0, h0, x1, h1);
        assert!((fd - d).abs() < 1e-6 * d.abs().max(1.0), "x = {x}: {fd} vs {d}");
    }
}

// O19: the closed-form nominal angle of the speed ramp: Θ_I(t_r) = Ω* t_r / 2, Θ̇ = Ω(t) (checked
// by central differences to 1e-7 relative) and Θ continues linearly after the ramp.
#[test]
fn ramped_nominal_angle_is_the_integral_of_the_ramped_speed() {
    let d = Drive { speed_rad_per_s: 1.780236, speed_ramp_s: Some(0.01), torque_ramp_s: Some(0.01) };
    assert!((d.input_angle_rad(0.01) - 1.780236 * 0.01 / 2.0).abs() < 1e-15);
    assert_eq!(d.input_angle_rad(0.0), 0.0);
    for i in 1..200 {
        let t = 0.02 * i as f64 / 200.0;
        let h = 1e-7;
        let fd = (d.input_angle_rad(t + h) - d.input_angle_rad(t - h)) / (2.0 * h);
        let w = d.input_speed_rad_per_s(t);
        assert!((fd - w).abs() < 1e-7 * 1.780236, "t = {t}: {fd} vs {w}");
    }
    assert_eq!(d.torque_factor(0.0), 0.0);
    assert_eq!(d.torque_factor(0.02), 1.0);
}

fn low_torque_with(law: MeshLawSpec) -> TrainSpec {
    let mut spec = preset("paper").expect("preset");
    // (Ω − 1) T_in ≈ 8e4 N·m (O13), so at 5e4 N·m the linear law would pull some meshes into
    // tension: min Ω ≈ 1 − 0.4 · 3e5/5e4 < 0
    spec.operating.input_torque_nm = 5e4;
    spec.stage1.law = law.clone();
    spec.stage2.law = law;
    spec.simulation.window_start_s = 0.0;
    spec.simulation.window_end_s = Some(1.2);
    spec
}

fn forces(spec: &TrainSpec) -> Trajectory {
    let train = spec.validate().expect("valid");
    let mut cfg = sim_config(&train);
    cfg.method = Method::Hht { dt_s: 1e-4, alpha: -0.05 };
    let run = SimulationRun::new(train, cfg, &mut NullObserver).expect("runs");
    run.trajectory
}

// With the torque lowered until meshes unload, the single-sided law gives intervals of exactly
// zero force (not small negative ones), and the linear law at the same torque gives tension,
// which proves the unloading is real.
#[test]
fn contact_loss_gives_intervals_of_exactly_zero_force() {
    let lin = forces(&low_torque_with(MeshLawSpec::Linear));
    assert!(lin.mesh_forces_n.iter().flatten().any(|&f| f < 0.0), "linear law should go into tension");
    let cl = forces(&low_torque_with(MeshLawSpec::ContactLoss));
    let zero = cl.mesh_forces_n.iter().flatten().filter(|&&f| f == 0.0).count();
    assert!(zero > 100, "{zero} samples of exactly zero force");
    assert!(cl.mesh_forces_n.iter().flatten().all(|&f| f >= 0.0));
    // a run of consecutive zero samples on one mesh: an interval, not isolated points
    let longest = (0..6)
        .map(|m| {
            let mut best = 0;
            let mut cur = 0;
            for row in &cl.mesh_forces_n {
                cur = if row[m] == 0.0 { cur + 1 } else { 0 };
                best = best.max(cur);
            }
            best
        })
        .max()
        .unwrap_or(0);
    assert!(longest >= 20, "longest zero interval {longest} samples");
}

// Backlash with b_n = 2 µm: the separated teeth cross the gap and touch on the coast side, where
// the force is negative (the coast flank pushes back), with zero force while in the gap.
#[test]
fn backlash_shows_coast_side_contact_and_free_flight() {
    let bl = forces(&low_torque_with(MeshLawSpec::Backlash { backlash_um: 2.0 }));
    let all: Vec<f64> = bl.mesh_forces_n.iter().flatten().copied().collect();
    assert!(all.iter().any(|&f| f < -1.0), "no coast-side contact");
    assert!(all.contains(&0.0), "no free flight in the backlash");
    assert!(all.iter().any(|&f| f > 1.0), "no drive-side contact");
}

// The adams-verification preset runs to the end: forces start from (nearly) zero, follow the
// 0.01 s ramp and settle around the mean of the rated load. At t = 0, q = 0 leaves only the
// constant tooth errors e(0) ≈ c·4·6 µm ≈ 24 µm as penetration: k_I e^1.5 ≈ 3.3 kN (stage 1, of
// F̄ ≈ 449 kN) and 3.6 kN (stage 2, of F̄ ≈ 225 kN), below 2 % of F̄; by 15 ms the
// forces are within 10 % of F̄; over [0.1, 0.5] s each mesh fluctuates within ±10 % of its mean
// (contact-line stiffness variation and eccentricities) and each stage's mean is F̄.
#[test]
fn adams_verification_forces_rise_from_zero_follow_the_ramp_and_settle() {
    let spec = preset("adams-verification").expect("preset");
    let train = spec.validate().expect("valid");
    let mut all = Trajectory::from_time(0.0);
    let run = SimulationRun::new(train.clone(), sim_config(&train), &mut all).expect("runs to the end");
    assert_eq!(run.outcome.stop, epicyclic::solve::StopReason::Completed);
    assert!((run.outcome.stats.t_final_s - 0.5).abs() < 1e-9);
    for (m, mesh) in run.system.meshes.iter().enumerate() {
        let nominal = run.system.stages[mesh.stage].nominal_force_n;
        let at = |t: f64| {
            let i = all.times_s.iter().position(|&x| x >= t - 1e-9).expect("sample");
            all.mesh_forces_n[i][m]
        };
        assert!(at(0.0) < 0.02 * nominal, "mesh {m}: F(0) = {}", at(0.0));
        assert!(at(0.005) > 0.1 * nominal && at(0.005) < 0.9 * nominal, "mesh {m}: F(5 ms) = {}", at(0.005));
        assert!((at(0.015) / nominal - 1.0).abs() < 0.1, "mesh {m}: F(15 ms) = {}", at(0.015));
        let window: Vec<f64> = all
            .times_s
            .iter()
            .zip(&all.mesh_forces_n)
            .filter(|(t, _)| **t >= 0.1)
            .map(|(_, f)| f[m])
            .collect();
        let mean = window.iter().sum::<f64>() / window.len() as f64;
        assert!(window.iter().all(|f| (f / mean - 1.0).abs() < 0.1), "mesh {m} does not settle");
    }
    // the stars share the rated load: each stage's mean force per mesh over the window is F̄ to
    // 0.5 % (the torque balance holds up to the small inertia terms of the eccentric motion)
    for stage in &run.system.stages {
        let rows = all.times_s.iter().zip(&all.mesh_forces_n).filter(|(t, _)| **t >= 0.1);
        let (sum, count) = rows.fold((0.0, 0usize), |(s, c), (_, f)| {
            (s + stage.meshes.iter().map(|&m| f[m]).sum::<f64>(), c + 1)
        });
        let mean = sum / (count * stage.meshes.len()) as f64;
        assert!(
            (mean / stage.nominal_force_n - 1.0).abs() < 5e-3,
            "{}: {mean} vs {}",
            stage.name,
            stage.nominal_force_n
        );
    }
}
