//! Kinematic oracles of the tooth-contact model (CONTACT.md §8): conjugate action (CO3), the
//! transmission error under load (CO3b), contact counts (CO4, CO4b), the stiffness function from
//! the slice weights (CO5) and the mesh phases (CO6).

use epicyclic::contact::{ContactEvaluator, ContactModel, ContactRun, FlankState};
use epicyclic::gear::Flank;
use epicyclic::mesh::contact_line_length_m;
use epicyclic::model::{preset, ErrorsSpec, SliceWeighting, TrainSpec};
use std::f64::consts::TAU;

fn perfect() -> TrainSpec {
    let mut spec = preset("paper").expect("preset");
    spec.errors = ErrorsSpec::zero();
    spec
}

fn model_of(spec: &TrainSpec) -> ContactModel {
    ContactModel::new(&spec.validate().expect("valid")).expect("contact model")
}

/// Stage-1 mesh period 2π/(z_I Ω_I) [s].
fn mesh_period(model: &ContactModel) -> f64 {
    TAU / (f64::from(model.bodies[0].teeth.teeth) * model.train.input_speed_rad_per_s)
}

/// Flank states of the rigid, unloaded nominal motion at time t.
fn rigid_flanks(model: &ContactModel, ev: &mut ContactEvaluator<'_>, t: f64) -> Vec<FlankState> {
    let (q, v) = model.nominal_state(t);
    let mut f = vec![0.0; model.dof_count()];
    ev.set_time(t);
    ev.internal_force(&q, &v, &mut f);
    ev.flanks.clone()
}

// CO3: rigid, unloaded, perfect geometry turned by the exact ratios through a mesh cycle: every
// in-zone drive gap is 0 and every coast gap −j_t cos α_t^c (backlash 0.2 mm); the gap rates
// vanish (velocity ratio −8 is conjugate); TE ≡ 0. Round-off of angles of a few radians times
// 0.2 m bounds the gaps at 1e-15 m and the rates at 1e-15 m/s.
#[test]
fn perfect_gears_in_rigid_nominal_motion_keep_zero_drive_gap_and_full_backlash() {
    let model = model_of(&perfect());
    let mut ev = ContactEvaluator::new(&model);
    let period = mesh_period(&model);
    let coast = -0.2e-3 * model.train.stages[0].mesh.coast.working_pressure_angle_rad.cos();
    for j in 0..50 {
        let t = period * j as f64 / 50.0;
        let (q, _) = model.nominal_state(t);
        for (k, f) in rigid_flanks(&model, &mut ev, t).iter().enumerate() {
            let (lo, hi) = f.gap_range_t_m;
            assert!(f.pairs_in_zone >= 3, "flank {k}: {} pairs in the zone", f.pairs_in_zone);
            if k % 2 == 0 {
                assert!(lo.abs() < 1e-15 && hi.abs() < 1e-15, "t {t}: drive gaps [{lo:e}, {hi:e}]");
            } else {
                assert!(
                    (lo - coast).abs() < 1e-12 && (hi - coast).abs() < 1e-12,
                    "t {t}: coast [{lo:e}, {hi:e}]"
                );
            }
            // a drive gap of +1e-16 m carries k_s δ ≈ 1e-7 N: zero force to round-off
            assert!(
                f.rate_m_per_s.abs() < 1e-15 && f.force_n.abs() < 1e-3,
                "flank {k}: rate {:e}, F {:e}",
                f.rate_m_per_s,
                f.force_n
            );
        }
        for m in 0..6 {
            assert!(model.transmission_error_m(&q, m, t).abs() < 1e-15);
        }
        assert!(model.system_transmission_error_m(&q).abs() < 1e-15);
    }
}

/// Mean and peak-to-peak of a series.
fn mean_pp(x: &[f64]) -> (f64, f64) {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    (mean, hi - lo)
}

/// TE_1,1, TE_2,1 and the system TE over one stage-1 mesh cycle, quasi-static.
fn te_cycle(spec: &TrainSpec) -> [Vec<f64>; 3] {
    let model = model_of(spec);
    let period = mesh_period(&model);
    let times: Vec<f64> = (0..400).map(|j| period * j as f64 / 400.0).collect();
    let run = ContactRun::quasi_static(&model, &times).expect("quasi-static");
    let pick = |f: &dyn Fn(&epicyclic::contact::ContactSample) -> f64| run.samples.iter().map(f).collect();
    [
        pick(&|s| s.meshes[0].transmission_error_m),
        pick(&|s| s.meshes[3].transmission_error_m),
        pick(&|s| s.system_te_m),
    ]
}

// CO3b: under the Table 2 load without errors TE_1 has mean 24.54 µm and p-p 1.83 µm, TE_2 24.50 µm
// and 2.50 µm, the system TE p-p 0.41 µm (printed to 0.01 µm; 400 samples per cycle resolve the
// p-p to better than 0.01 µm). At T_in = 0.3 N·m the TE is T/T_full = 1e-6 times the full-load
// value: TE → 0 as T/k → 0. CONTACT.md prints 0.995e-6; here the mean TE scales with the torque
// to 1e-5 (the shift of the contact points by δ/2 moves every slice weight alike and leaves the
// cycle mean of the stiffness unchanged), so the ratio is checked to ±0.006e-6, which admits
// both.
#[test]
fn transmission_error_under_load_scales_with_torque_over_stiffness() {
    let full = te_cycle(&perfect());
    for (series, mean, pp) in [(&full[0], 24.54e-6, 1.83e-6), (&full[1], 24.50e-6, 2.50e-6)] {
        let (m, p) = mean_pp(series);
        assert!((m - mean).abs() < 0.01e-6 && (p - pp).abs() < 0.01e-6, "TE mean {m:e}, p-p {p:e}");
    }
    assert!((mean_pp(&full[2]).1 - 0.41e-6).abs() < 0.01e-6, "system TE p-p {:e}", mean_pp(&full[2]).1);
    let mut light = perfect();
    light.operating.input_torque_nm = 0.3;
    let small = te_cycle(&light);
    for k in 0..2 {
        let ratio = mean_pp(&small[k]).0 / mean_pp(&full[k]).0;
        assert!((ratio - 1e-6).abs() < 0.006e-6, "TE ratio {ratio:e}");
    }
}

/// Teeth whose contact point lies in the zone at the spur section ζ = 0 (sharp membership).
fn spur_count(model: &ContactModel, ev: &mut ContactEvaluator<'_>, flank: usize, t: f64) -> usize {
    let (q, _) = model.nominal_state(t);
    ev.set_time(t);
    let poses = ev.poses(&q).to_vec();
    let p = &model.flanks[flank].pair;
    let (pa, pb) = (&poses[p.body_a], &poses[p.body_b]);
    let line = p.line(pa.centre_m, pb.centre_m).expect("line");
    let sg = p.slice_gap(&line, [pa.theta_rad, pb.theta_rad], [0.0, 0.0]);
    let mut count = 0;
    let zone = p.zone_m(line.length_m);
    let s_c = p.contact_roll_m(sg.roll_a_m, sg.gap_t_m);
    p.for_each_candidate(zone, s_c, sg.tooth_a, 0.0, SliceWeighting::Sharp, |c| {
        count += usize::from(c.weight > 0.0)
    });
    count
}

// CO4: in the spur section the pairs alternate 1 ↔ 2 and the fraction of time with 2 pairs is
// frac(ε_α): 0.3921, 0.8278, 0.3563, 0.7108 (drive/coast, stage 1/2). 4000 samples per cycle
// resolve the fraction to 2.5e-4; checked to 1e-3.
#[test]
fn spur_section_pairs_alternate_with_the_transverse_contact_ratio() {
    let model = model_of(&perfect());
    let mut ev = ContactEvaluator::new(&model);
    let period = mesh_period(&model);
    for (flank, expected) in [(0, 0.3921), (1, 0.8278), (6, 0.3563), (7, 0.7108)] {
        // stage 2 cycles twice as fast: one stage-1 period holds two of its cycles
        let counts: Vec<usize> =
            (0..4000).map(|j| spur_count(&model, &mut ev, flank, period * j as f64 / 4000.0)).collect();
        assert!(counts.iter().all(|&c| c == 1 || c == 2), "flank {flank}: counts {:?}", counts.iter().max());
        let two = counts.iter().filter(|&&c| c == 2).count() as f64 / counts.len() as f64;
        assert!((two - expected).abs() < 1e-3, "flank {flank}: {two} vs {expected}");
    }
}

// CO4b: over the helical face the distinct tooth pairs in contact alternate 3 ↔ 4 with the
// fraction frac(ε_γ) = frac(ε_α + ε_β) with 4: 0.1830, 0.6187, 0.1472, 0.5017 (to the 1e-3
// sampling resolution, as in the prototype).
#[test]
fn helical_face_pairs_alternate_with_the_total_contact_ratio() {
    let model = model_of(&perfect());
    let mut ev = ContactEvaluator::new(&model);
    let period = mesh_period(&model);
    let states: Vec<Vec<FlankState>> =
        (0..2000).map(|j| rigid_flanks(&model, &mut ev, period * j as f64 / 2000.0)).collect();
    for (flank, expected) in [(0, 0.1830), (1, 0.6187), (6, 0.1472), (7, 0.5017)] {
        let counts: Vec<u32> = states.iter().map(|s| s[flank].pairs_in_zone).collect();
        assert!(counts.iter().all(|&c| c == 3 || c == 4), "flank {flank}");
        let four = counts.iter().filter(|&&c| c == 4).count() as f64 / counts.len() as f64;
        assert!((four - expected).abs() < 1.5e-3, "flank {flank}: {four} vs {expected}");
    }
}

/// The lumped mesh cycle variable τ of mesh m at time t with this model's phases (§3.6, §6.2).
fn tau(model: &ContactModel, m: usize, t: f64) -> f64 {
    let v = model.layout.meshes[m].variation;
    let offsets = model.lumped_phase_offsets();
    let v = epicyclic::mesh::StiffnessVariation { phase_offset: offsets[model.layout.meshes[m].stage], ..v };
    v.tau(model.layout.rotor_angle_rad(v.rotor, t))
}

// CO5 + CO6: with Linear weights Σw/(n_s ε_α) equals MODEL §6.4's L(τ)/L̄ at the mesh phase of
// §6.2 with the offsets of §3.6, for every star of both stages (the per-star offsets 0, 2/3, 1/3
// and 0, 1/3, 2/3 follow), so its cycle mean is 1 and it ranges over [0.94901, 1.03289] and
// [0.94458, 1.03067]. The prototype's fitted phases agreed with the formula to 5e-4 cycles; the
// slope of L/L̄ is at most 1.5 per cycle, so the pointwise agreement is checked to 1e-3.
#[test]
fn slice_weights_reproduce_the_contact_line_stiffness_at_the_lumped_mesh_phases() {
    let model = model_of(&perfect());
    let mut ev = ContactEvaluator::new(&model);
    let period = mesh_period(&model);
    let mut worst: f64 = 0.0;
    let mut sums = [0.0; 6];
    let samples = 1000;
    for j in 0..samples {
        let t = period * j as f64 / samples as f64;
        let flanks = rigid_flanks(&model, &mut ev, t);
        for m in 0..6 {
            let f = &model.flanks[2 * m];
            let factor = flanks[2 * m].weight_sum / (f.slice_planes_m.len() as f64 * f.contact_ratio);
            let fm = model.train.stages[f.pair.stage].mesh.drive;
            let b = f.face_width_m;
            let l = contact_line_length_m(
                tau(&model, m, t),
                fm.transverse_contact_ratio,
                fm.transverse_base_pitch_m,
                b,
                fm.base_helix_angle_rad,
            );
            let lumped = l * fm.base_helix_angle_rad.cos() / (fm.transverse_contact_ratio * b);
            worst = worst.max((factor - lumped).abs());
            sums[m] += factor / samples as f64;
        }
    }
    assert!(worst < 1e-3, "largest |Σw/(n_s ε) − L/L̄| = {worst:e}");
    for s in sums {
        // a whole number of cycles of both stages: the sample mean is the cycle mean to O(1e-6)
        assert!((s - 1.0).abs() < 1e-5, "cycle mean {s}");
    }
}

/// Range of Σw/(n_s ε_α) of flank k over a stage-1 mesh cycle with `weighting`.
fn weight_range(weighting: SliceWeighting, flank: usize) -> (f64, f64) {
    let mut spec = perfect();
    spec.contact.weighting = weighting;
    let model = model_of(&spec);
    let mut ev = ContactEvaluator::new(&model);
    let period = mesh_period(&model);
    let f = &model.flanks[flank];
    let n = f.slice_planes_m.len() as f64 * f.contact_ratio;
    (0..8000)
        .map(|j| rigid_flanks(&model, &mut ev, period * j as f64 / 8000.0)[flank].weight_sum / n)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
}

// CO5: coast-flank ranges [0.98900, 1.04161] (stage 1) and [0.98026, 1.04851] (stage 2), and the
// Sharp count with n_s = 20 ranges over [0.934, 1.077] and [0.885, 1.032]; 8000 samples per cycle
// resolve the piecewise-linear extremes to 2e-4.
#[test]
fn coast_and_sharp_weight_ranges_match_the_printed_values() {
    for (w, flank, lo, hi, tol) in [
        (SliceWeighting::Linear, 1, 0.98900, 1.04161, 3e-4),
        (SliceWeighting::Linear, 7, 0.98026, 1.04851, 3e-4),
        (SliceWeighting::Sharp, 0, 0.934, 1.077, 1.5e-3),
        (SliceWeighting::Sharp, 6, 0.885, 1.032, 1.5e-3),
    ] {
        let (a, b) = weight_range(w, flank);
        assert!((a - lo).abs() < tol && (b - hi).abs() < tol, "{w:?} flank {flank}: [{a}, {b}]");
    }
    let _ = Flank::Drive;
}
