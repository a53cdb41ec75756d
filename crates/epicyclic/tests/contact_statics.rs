//! Quasi-static oracles of the tooth-contact model (CONTACT.md §8): the error-free train (CO8),
//! the constant- and time-varying-stiffness agreement with the lumped model (CO9a, CO9b), single
//! errors (CO9d), mean forces (CO9e), reverse torque (CO10), relabelling (CO12) and the helix sign
//! (CO13).

use epicyclic::analysis::LoadSharing;
use epicyclic::assembly::assemble;
use epicyclic::contact::{refine_extremes, ContactModel, ContactRun, LumpedQuasiStatic, QuasiStatic};
use epicyclic::model::{preset, ErrorsSpec, PerStar, SliceWeighting, StiffnessModel, TrainSpec};
use epicyclic::PeriodicRun;
use std::cell::RefCell;
use std::f64::consts::TAU;

const PERIOD_S: f64 = 60.0 / 17.0;

fn model_of(spec: &TrainSpec) -> ContactModel {
    ContactModel::new(&spec.validate().expect("valid")).expect("contact model")
}

fn weighted(weighting: SliceWeighting) -> TrainSpec {
    let mut spec = preset("paper").expect("preset");
    spec.contact.weighting = weighting;
    spec
}

fn drive_forces(run: &ContactRun) -> Vec<Vec<f64>> {
    run.samples.iter().map(|s| s.meshes.iter().map(|m| m.drive_force_n).collect()).collect()
}

/// Quasi-static samples `times` and their load sharing, extremes refined on a 1e-4 s grid over
/// ± one sample spacing (CONTACT.md's CO9 sampling).
fn contact_sharing(model: &ContactModel, times: &[f64]) -> (ContactRun, LoadSharing) {
    let run = ContactRun::quasi_static(model, times).expect("quasi-static");
    let mut sharing = run.sharing.clone().expect("defined");
    let qs = RefCell::new(QuasiStatic::new(model));
    let spacing = times[1] - times[0];
    refine_extremes(&mut sharing, &model.layout, spacing, 1e-4, |t, out| {
        let mut q = qs.borrow_mut();
        q.solve(t)?;
        for (o, f) in out.iter_mut().zip(q.flanks().chunks(2)) {
            *o = f[0].force_n;
        }
        Ok(())
    })
    .expect("refined");
    (run, sharing)
}

fn period_times(samples: usize) -> Vec<f64> {
    (0..samples).map(|k| PERIOD_S * k as f64 / samples as f64).collect()
}

/// Largest pointwise |ΔΩ| and |ΔF|/F̄ between two force histories of the same layout.
fn pointwise(model: &ContactModel, a: &[Vec<f64>], b: &[Vec<f64>]) -> (f64, f64) {
    let (mut dl, mut df) = (0.0_f64, 0.0_f64);
    for (x, y) in a.iter().zip(b) {
        for stage in &model.layout.stages {
            let sx: f64 = stage.meshes.iter().map(|&m| x[m]).sum();
            let sy: f64 = stage.meshes.iter().map(|&m| y[m]).sum();
            let n = stage.meshes.len() as f64;
            for &m in &stage.meshes {
                dl = dl.max((n * x[m] / sx - n * y[m] / sy).abs());
                df = df.max((x[m] - y[m]).abs() / stage.nominal_force_n);
            }
        }
    }
    (dl, df)
}

// CO8: without errors and with Normalised weights every drive force equals F̄ (481 125.2243 N,
// 240 562.6122 N) and the LSC is 1, to 1.4e-12 in the prototype; the residual of the converged
// Newton iteration and the round-off of angles of a few radians allow 1e-11 here.
#[test]
fn error_free_train_with_constant_stiffness_shares_load_equally() {
    let mut spec = weighted(SliceWeighting::Normalised);
    spec.errors = ErrorsSpec::zero();
    let model = model_of(&spec);
    let run = ContactRun::quasi_static(&model, &[0.0, 0.0013, 0.0071]).expect("quasi-static");
    for s in &run.samples {
        for (m, out) in s.meshes.iter().enumerate() {
            let expected = if m < 3 { 481_125.224_3 } else { 240_562.612_2 };
            assert!((out.drive_force_n / expected - 1.0).abs() < 1e-9, "mesh {m}: {}", out.drive_force_n);
            assert_eq!(out.coast_force_n, 0.0);
        }
    }
    let sharing = run.sharing.expect("defined");
    for st in &sharing.stages {
        assert!(
            (st.lsc - 1.0).abs() < 1e-11 && st.star_min.iter().all(|m| (m - 1.0).abs() < 1e-11),
            "{st:?}"
        );
    }
}

/// One stage-1 mesh cycle of samples (it holds two stage-2 cycles).
fn mesh_cycle_times(model: &ContactModel, samples: usize) -> Vec<f64> {
    let period = TAU / (160.0 * model.train.input_speed_rad_per_s);
    (0..samples).map(|k| period * k as f64 / samples as f64).collect()
}

// CO8: with Linear weights and no errors the torque balances hold at every instant
// (Σ F₁ c₁ r_bI = 300 000 N·m, Σ F₂ c₂ r_bS = 37 500 N·m, 1e-12 in the prototype; 1e-10 here for
// the converged Newton residual), but the phase-shifted stiffness ripple of the three stars makes
// the stage LSC 1.014706 (lumped with §6.4 stiffness 1.014705) with minimum 0.97677 (lumped
// 0.97647); printed to 1e-6 and 1e-5, checked to 5e-5 (the refined sampling).
#[test]
fn error_free_train_with_contact_line_stiffness_balances_torque_but_shares_unequally() {
    let mut spec = weighted(SliceWeighting::Linear);
    spec.errors = ErrorsSpec::zero();
    let model = model_of(&spec);
    let times = mesh_cycle_times(&model, 200);
    let (run, sharing) = contact_sharing(&model, &times);
    let (c1, c2) = (model.flanks[0].pair.cos_base_helix, model.flanks[6].pair.cos_base_helix);
    let (rbi, rbs) = (model.bodies[0].drive_base_radius_m, model.bodies[1].drive_base_radius_m);
    for f in drive_forces(&run) {
        let t1: f64 = f[..3].iter().map(|x| x * c1 * rbi).sum();
        let t2: f64 = f[3..].iter().map(|x| x * c2 * rbs).sum();
        assert!((t1 / 3e5 - 1.0).abs() < 1e-10 && (t2 / 37_500.0 - 1.0).abs() < 1e-10, "{t1} {t2}");
    }
    for st in &sharing.stages {
        assert!((st.lsc - 1.014706).abs() < 5e-5, "LSC {}", st.lsc);
        let min = st.star_min.iter().copied().fold(f64::INFINITY, f64::min);
        assert!((min - 0.97677).abs() < 5e-5, "min {min}");
    }
}

// CO9a: constant stiffness (Normalised), Table 2 errors, SunAnchored, one period quasi-static:
// stage LSC 1.264695 / 1.264975 against MODEL's 1.264924, min 0.604144, max F₁ 608 472 N, and
// pointwise |ΔΩ| ≤ 5.1e-4, |ΔF| ≤ 5.1e-4 F̄ against the lumped model in the same (quasi-static)
// regime. The difference is the exact kinematics (eccentricities turning with the deflected angle,
// eccentric moment arms). The printed values depend on the sampling (1e-4); checked to 1e-4, the
// LSC to 4e-4 of the exact periodic lumped solution, the pointwise bound to the printed digits.
// (Against the exact periodic solution, which also has the damping of the response velocity,
// c g·q̇ ≈ 1e-4 F̄, the pointwise difference is 5.9e-4.)
#[test]
fn constant_stiffness_contact_model_agrees_with_the_exact_lumped_solution() {
    let model = model_of(&weighted(SliceWeighting::Normalised));
    let times = period_times(1200);
    let (run, sharing) = contact_sharing(&model, &times);
    for (st, printed) in sharing.stages.iter().zip([1.264695, 1.264975]) {
        assert!((st.lsc - printed).abs() < 1e-4 && (st.lsc - 1.264924).abs() < 4e-4, "LSC {}", st.lsc);
        let min = st.star_min.iter().copied().fold(f64::INFINITY, f64::min);
        assert!((min - 0.604144).abs() < 1e-4, "min {min}");
    }
    let fmax = sharing.stages[0].max_force_n.iter().copied().fold(0.0, f64::max);
    assert!((fmax / 608_472.0 - 1.0).abs() < 1e-4, "max F1 {fmax}");
    let system = assemble(&preset("paper").and_then(|s| s.validate()).expect("valid")).expect("assembles");
    let mut lq = LumpedQuasiStatic::new(&system).expect("linear");
    let exact: Vec<Vec<f64>> = times
        .iter()
        .map(|&t| {
            let mut f = vec![0.0; 6];
            lq.forces_into(t, &mut f).expect("solves");
            f
        })
        .collect();
    let periodic = PeriodicRun::new(&preset("paper").expect("preset")).expect("exact");
    for (st, lumped) in sharing.stages.iter().zip(&periodic.sharing.stages) {
        assert!((lumped.lsc - 1.264924).abs() < 1e-6);
        assert!((st.lsc - lumped.lsc).abs() < 4e-4);
    }
    let (dl, df) = pointwise(&model, &drive_forces(&run), &exact);
    assert!(dl < 5.15e-4 && df < 5.15e-4, "pointwise ΔΩ {dl:e}, ΔF/F̄ {df:e}");
}

/// The lumped model with §6.4 stiffness in phase with `model` (§3.6).
fn lumped_contact_line(model: &ContactModel) -> TrainSpec {
    let mut spec = preset("paper").expect("preset");
    let phases = model.lumped_phase_offsets();
    for (stage, phase) in [(&mut spec.stage1, phases[0]), (&mut spec.stage2, phases[1])] {
        stage.stiffness_model = StiffnessModel::ContactLine;
        stage.mesh_phase_offset = phase;
    }
    spec
}

// CO9b: time-varying stiffness from the geometry (Linear), same case: the lumped model with §6.4
// stiffness at the §3.6 phases gives 1.282791 (here quasi-static too); the contact model 1.28237 /
// 1.28265 in the prototype. Against the constant-stiffness 1.264924 that is +0.0175 (+1.4 %), the
// expected contact-vs-lumped-default difference. Pointwise |ΔΩ| ≈ 2e-3 (the contact positions follow
// the deflected angles). Checked: lumped to 2e-5 of the printed value; contact to 3e-4 of the
// lumped and of the printed values (the refined sampling finds the ripple peak 2e-4 higher than
// the prototype's); the effect to 1e-3; the pointwise difference below 3e-3.
#[test]
fn geometric_stiffness_variation_raises_the_lsc_as_the_lumped_contact_line_model_does() {
    let model = model_of(&weighted(SliceWeighting::Linear));
    let times = period_times(1200);
    let (run, sharing) = contact_sharing(&model, &times);
    let system = assemble(&lumped_contact_line(&model).validate().expect("valid")).expect("assembles");
    let mut lq = LumpedQuasiStatic::new(&system).expect("linear");
    let forces: Vec<Vec<f64>> = times
        .iter()
        .map(|&t| {
            let mut f = vec![0.0; 6];
            lq.forces_into(t, &mut f).expect("solves");
            f
        })
        .collect();
    let mut lumped = LoadSharing::from_samples(&system, &times, &forces).expect("defined");
    refine_extremes(&mut lumped, &system, times[1], 1e-4, |t, out| lq.forces_into(t, out)).expect("refined");
    for (k, printed) in [1.28237, 1.28265].into_iter().enumerate() {
        let (c, l) = (sharing.stages[k].lsc, lumped.stages[k].lsc);
        assert!((l - 1.282791).abs() < 2e-5, "lumped {l}");
        assert!((c - l).abs() < 3e-4 && (c - printed).abs() < 3e-4, "contact {c}, lumped {l}");
        assert!((c - 1.264924 - 0.0175).abs() < 1e-3, "effect {}", c - 1.264924);
    }
    let (dl, _) = pointwise(&model, &drive_forces(&run), &forces);
    assert!(dl > 1e-3 && dl < 3e-3, "pointwise ΔΩ {dl:e}");
}

/// Instantaneous LSCs of stage k at t = 0, quasi-static.
fn lsc_at_zero(spec: &TrainSpec) -> [[f64; 3]; 2] {
    let model = model_of(spec);
    let run = ContactRun::quasi_static(&model, &[0.0]).expect("quasi-static");
    let f: Vec<f64> = run.samples[0].meshes.iter().map(|m| m.drive_force_n).collect();
    let stage = |k: usize| {
        let s: f64 = f[3 * k..3 * k + 3].iter().sum();
        [3.0 * f[3 * k] / s, 3.0 * f[3 * k + 1] / s, 3.0 * f[3 * k + 2] / s]
    };
    [stage(0), stage(1)]
}

// CO9d: single errors with constant stiffness reproduce MODEL O9 and O16d: e^add_1,1 = 10 µm gives
// 1.080590 / 0.959705 in both stages, e^add_2,1 = 10 µm 1.040295 / 0.979853, a ring installation
// error A_I = 6 µm alone 0.997612, 0.939473, 1.062916 (the prototype: to 1e-6; here 5e-6, the
// exact kinematics of the deflected angles at one instant).
#[test]
fn single_errors_share_load_as_in_the_lumped_model() {
    let base = || {
        let mut s = weighted(SliceWeighting::Normalised);
        s.errors = ErrorsSpec::zero();
        s
    };
    let mut e11 = base();
    e11.stage1.extra_error_um = PerStar::Each(vec![10.0, 0.0, 0.0]);
    let mut e21 = base();
    e21.stage2.extra_error_um = PerStar::Each(vec![10.0, 0.0, 0.0]);
    let mut ai = base();
    ai.errors.ring.installation_um = 6.0;
    ai.errors.ring.installation_phase_rad = 0.5;
    for (spec, expected) in [
        (e11, [1.080590, 0.959705, 0.959705]),
        (e21, [1.040295, 0.979853, 0.979853]),
        (ai, [0.997612, 0.939473, 1.062916]),
    ] {
        for stage in lsc_at_zero(&spec) {
            for (got, want) in stage.iter().zip(expected) {
                assert!((got - want).abs() < 5e-6, "{got} vs {want}");
            }
        }
    }
}

// CO9e: the ring's torque balance makes Σ_i F₁,ᵢ c₁ r_bI = T_in at every instant to 7.5e-6 with
// the default errors (the eccentric arm of the ring: 7.7e-6 on a 6000-sample period here), and
// Σ F₂ c₂ r_bS = 37 500 N·m to 1.2e-5 in the prototype (2.9e-5 here: the sun's eccentric arms with
// the unequal star forces and the eccentricity ripple of the speed ratio; the printed value is
// not reproduced, see the verification report). Bounds 1e-5 and 3.5e-5; the period means are
// exact (1e-7: the arms average out).
#[test]
fn mesh_forces_carry_the_input_and_output_torques() {
    let model = model_of(&weighted(SliceWeighting::Linear));
    let run = ContactRun::quasi_static(&model, &period_times(300)).expect("quasi-static");
    let (c1, c2) = (model.flanks[0].pair.cos_base_helix, model.flanks[6].pair.cos_base_helix);
    let (rbi, rbs) = (model.bodies[0].drive_base_radius_m, model.bodies[1].drive_base_radius_m);
    let (mut m1, mut m2) = (0.0, 0.0);
    for f in drive_forces(&run) {
        let t1: f64 = f[..3].iter().map(|x| x * c1 * rbi).sum::<f64>() / 3e5;
        let t2: f64 = f[3..].iter().map(|x| x * c2 * rbs).sum::<f64>() / 37_500.0;
        assert!((t1 - 1.0).abs() < 1e-5 && (t2 - 1.0).abs() < 3.5e-5, "{t1} {t2}");
        m1 += t1 / 300.0;
        m2 += t2 / 300.0;
    }
    assert!((m1 - 1.0).abs() < 1e-7 && (m2 - 1.0).abs() < 1e-7, "{m1} {m2}");
}

/// The reverse-torque train (T_in = −3e5 N·m, no errors): validation accepts only positive
/// torques, so the validated train is edited.
fn reversed() -> ContactModel {
    let mut spec = preset("paper").expect("preset");
    spec.errors = ErrorsSpec::zero();
    let mut train = spec.validate().expect("valid");
    train.input_torque_nm = -3e5;
    ContactModel::new(&train).expect("contact model")
}

// CO10: with the torque reversed every drive force is 0 (drive gap −193.15 µm: the 172.21 µm
// drive-side backlash plus the deflection), the coast flanks carry the load with mean force
// |T_in|/(N r^c_bI cos β^c_b) = 443 407.4 N and 221 703.7 N (exact: 1e-12), unequally from the
// coast-flank stiffness ripple (441.6 / 441.6 / 447.1 kN at t = 0, printed to 0.1 kN), the axial
// displacements reverse with the same magnitude (z_I = +2.6373e-8 m) and the star bearing force is
// inclined at α_t^c = 20.4229° to the tangent (to 1e-3°: the bearing deflection is 4e-8 m).
#[test]
fn reversed_torque_loads_the_coast_flanks_across_the_backlash() {
    let model = reversed();
    let mut qs = QuasiStatic::new(&model);
    qs.solve(0.0).expect("converges");
    let flanks = qs.flanks().to_vec();
    let (q, _) = qs.state();
    for m in 0..6 {
        assert_eq!(flanks[2 * m].force_n, 0.0, "drive force of mesh {m}");
    }
    assert!(
        (flanks[0].gap_range_t_m.1 + 193.15e-6).abs() < 0.01e-6,
        "drive gap {:e}",
        flanks[0].gap_range_t_m.1
    );
    let coast: Vec<f64> = (0..6).map(|m| flanks[2 * m + 1].force_n).collect();
    let mean1 = coast[..3].iter().sum::<f64>() / 3.0;
    let mean2 = coast[3..].iter().sum::<f64>() / 3.0;
    assert!(
        (mean1 / 443_407.4 - 1.0).abs() < 2e-7 && (mean2 / 221_703.7 - 1.0).abs() < 2e-7,
        "{mean1} {mean2}"
    );
    let f = &model.flanks[1].pair;
    let exact = 3e5 / (3.0 * f.teeth_a.sides[f.side_a].base_radius_m * f.cos_base_helix);
    assert!((mean1 / exact - 1.0).abs() < 1e-12, "{mean1} vs {exact}");
    for (got, want) in coast[..3].iter().zip([441.6e3, 441.6e3, 447.1e3]) {
        assert!((got - want).abs() < 0.1e3, "coast {got}");
    }
    assert!((q[3] - 2.6373e-8).abs() < 1e-12, "z_I {:e}", q[3]);
    let (x, y) = (q[4 * 2 + 1], q[4 * 2 + 2]);
    let tangent = [0.0, 1.0];
    let angle = ((x * tangent[0] + y * tangent[1]).abs() / x.hypot(y)).acos().to_degrees();
    assert!((angle - 20.4229).abs() < 1e-3, "bearing force angle {angle}°");
}

/// The default train with per-star random errors, optionally rotated by 2π/N (CO12).
fn relabelled(rotate: bool) -> TrainSpec {
    let mut spec = weighted(SliceWeighting::Linear);
    let lists = [[6.0, 2.0, 9.0], [0.3, 2.1, 4.4], [5.0, 7.0, 1.0], [1.2, 0.7, 2.9]];
    let shift = if rotate { TAU / 3.0 } else { 0.0 };
    let roll = |v: [f64; 3], add: f64| {
        let v = if rotate { [v[2], v[0], v[1]] } else { v };
        PerStar::Each(v.iter().map(|x| x + add).collect())
    };
    spec.errors.small_star.eccentricity_um = roll(lists[0], 0.0);
    spec.errors.small_star.eccentricity_phase_rad = roll(lists[1], shift);
    spec.errors.large_star.installation_um = roll(lists[2], 0.0);
    spec.errors.large_star.installation_phase_rad = roll(lists[3], shift);
    spec.errors.small_star.installation_phase_rad = PerStar::All(0.5 + shift);
    spec.errors.large_star.eccentricity_phase_rad = PerStar::All(0.5 + shift);
    for e in [&mut spec.errors.ring, &mut spec.errors.sun] {
        e.eccentricity_phase_rad += shift;
        e.installation_phase_rad += shift;
    }
    spec.contact.ring_clocking_rad = shift;
    spec.contact.sun_clocking_rad = shift;
    spec
}

// CO12: turning the whole problem by 2π/N (ring and sun clocking, every error angle, star i's data
// to star i + 1) maps F_k,i(t) to F′_k,i+1(t), to 2e-12 in the prototype; 1e-9 relative here (the
// advice for CO1–CO8 and CO12), the stage LSC unchanged.
#[test]
fn turning_the_whole_problem_by_one_star_spacing_relabels_the_stars() {
    let times = [0.0, 0.0037, 0.05];
    let a = ContactRun::quasi_static(&model_of(&relabelled(false)), &times).expect("original");
    let b = ContactRun::quasi_static(&model_of(&relabelled(true)), &times).expect("rotated");
    for (sa, sb) in a.samples.iter().zip(&b.samples) {
        for stage in 0..2 {
            for i in 0..3 {
                let (fa, fb) = (
                    sa.meshes[3 * stage + i].drive_force_n,
                    sb.meshes[3 * stage + (i + 1) % 3].drive_force_n,
                );
                assert!((fa / fb - 1.0).abs() < 1e-9, "stage {stage} star {i}: {fa} vs {fb}");
            }
        }
    }
    let (la, lb) = (a.sharing.expect("a"), b.sharing.expect("b"));
    for (x, y) in la.stages.iter().zip(&lb.stages) {
        assert!((x.lsc - y.lsc).abs() < 1e-9);
    }
}

// CO13: flipping every helix sign of one stage flips the axial response of that stage's bodies
// only; forces and LSC are unchanged (the slice pattern is mirrored across the symmetric face).
// 1e-9 relative.
#[test]
fn flipping_the_helix_hand_of_one_stage_flips_only_its_axial_response() {
    let times = [0.0, 0.0041];
    let spec = weighted(SliceWeighting::Linear);
    let mut flipped = spec.clone();
    flipped.contact.helix_signs.ring = 1;
    flipped.contact.helix_signs.small_star = 1;
    let (ma, mb) = (model_of(&spec), model_of(&flipped));
    let (mut qa, mut qb) = (QuasiStatic::new(&ma), QuasiStatic::new(&mb));
    for &t in &times {
        qa.solve(t).expect("a");
        qb.solve(t).expect("b");
        for (fa, fb) in qa.flanks().iter().zip(qb.flanks()) {
            assert!(
                (fa.force_n - fb.force_n).abs() <= 1e-9 * fa.force_n.abs().max(1.0),
                "{} vs {}",
                fa.force_n,
                fb.force_n
            );
        }
        let (a, b) = (qa.state().0, qb.state().0);
        for (body, name) in ma.bodies.iter().enumerate().map(|(i, b)| (i, b.name.clone())) {
            let stage1 = body == 0 || (2..5).contains(&body);
            let (za, zb) = (a[4 * body + 3], b[4 * body + 3]);
            let expected = if stage1 { -za } else { za };
            assert!((zb - expected).abs() <= 1e-9 * za.abs(), "{name}: z {za:e} → {zb:e}");
        }
    }
}
