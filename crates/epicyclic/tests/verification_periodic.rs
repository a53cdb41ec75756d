//! MODEL.md §11, oracles on the exact periodic steady state (§8.2): O4 (the period mean is the
//! static solution), O8 (relabelling the stars), O14 (equal instantaneous LSC in both stages) and
//! O20 (independence of masses, damping and speed in the quasi-static regime).

mod common;
use common::*;
use epicyclic::math::Lu;
use epicyclic::model::{AnchorMode, PerStar, TrainSpec};
use epicyclic::solve::StaticSolution;
use epicyclic::PeriodicRun;
use std::f64::consts::TAU;

const N: usize = 3;

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// The Table 2 model with additional, star-by-star different errors, so that no symmetry hides a
/// wrong phase or a wrong star index.
fn asymmetric_errors() -> TrainSpec {
    let mut spec = paper();
    let e = &mut spec.errors;
    e.ring.eccentricity_um = 8.0;
    e.ring.runout_phase_rad = Some(-0.9);
    e.ring.installation_phase_rad = 1.3;
    e.sun.eccentricity_phase_rad = 2.1;
    e.sun.runout_um = 3.0;
    e.sun.runout_phase_rad = Some(0.2);
    e.sun.installation_um = 9.0;
    e.small_star.eccentricity_um = PerStar::Each(vec![6.0, 2.0, 11.0]);
    e.small_star.eccentricity_phase_rad = PerStar::Each(vec![0.5, -1.4, 2.9]);
    e.small_star.runout_um = PerStar::Each(vec![1.0, 7.0, 3.0]);
    e.small_star.runout_phase_rad = Some(PerStar::Each(vec![0.1, 0.8, -2.5]));
    e.small_star.installation_um = PerStar::Each(vec![6.0, 0.0, 4.0]);
    e.small_star.installation_phase_rad = PerStar::Each(vec![0.5, 1.0, 3.0]);
    e.small_star.base_pitch_um = PerStar::Each(vec![6.0, 9.0, 2.0]);
    e.large_star.eccentricity_um = PerStar::Each(vec![3.0, 6.0, 1.0]);
    e.large_star.eccentricity_phase_rad = PerStar::Each(vec![-0.3, 0.5, 1.9]);
    e.large_star.runout_phase_rad = Some(PerStar::Each(vec![2.2, -0.6, 0.0]));
    e.large_star.installation_um = PerStar::Each(vec![2.0, 6.0, 8.0]);
    e.large_star.installation_phase_rad = PerStar::Each(vec![-1.0, 0.5, 2.4]);
    e.large_star.profile_um = PerStar::Each(vec![0.0, 6.0, 10.0]);
    spec.stage1.extra_error_um = PerStar::Each(vec![4.0, 0.0, -2.0]);
    spec.stage2.extra_error_um = PerStar::Each(vec![0.0, 5.0, 1.0]);
    spec
}

/// Average over one common period of uniform samples without the end point; exact for the trig
/// polynomials of the steady state (harmonics 1, 4 and 8 of the fundamental Ω_I: a harmonic
/// aliases onto the mean only when it is a multiple of the sample count).
const SAMPLES: usize = 64;

// O4: the time average over T_c of the steady dynamic solution equals the static solution with
// the constant part of the forcing (exact for the linear model). The mean of sampled q(t) is
// compared with (a) StaticSolution and (b) an independent solve K q̄ = ⟨F(t)⟩ of the sampled
// mean excitation. Displacements are compared per kind (torsion u, translations x, y, z) relative
// to the largest of that kind, forces relative to F̄. Tolerance 1e-11: the round-off of a solve
// with cond(K) ≈ 1.3e4 (≈ 1.5e-12 of the norm), a little cancellation in the sample sums.
#[test]
fn period_mean_of_the_steady_state_is_the_static_solution() {
    for spec in [paper(), asymmetric_errors()] {
        let r = run(&spec);
        let system = &r.system;
        let n = system.dof_count();
        let (mut q, mut v, mut f, mut forces) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; 2 * N]);
        let (mut q_mean, mut v_mean, mut f_mean, mut force_mean) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; 2 * N]);
        let (mut amplitude, mut speed) = (vec![0.0_f64; n], vec![0.0_f64; n]);
        for s in 0..SAMPLES {
            let t = r.solution.period_s * s as f64 / SAMPLES as f64;
            r.solution.state_into(t, &mut q, &mut v);
            r.solution.mesh_forces_into(t, &mut forces);
            system.excitation_into(t, &mut f);
            for i in 0..n {
                q_mean[i] += q[i] / SAMPLES as f64;
                v_mean[i] += v[i] / SAMPLES as f64;
                f_mean[i] += f[i] / SAMPLES as f64;
                amplitude[i] = amplitude[i].max(q[i].abs());
                speed[i] = speed[i].max(v[i].abs());
            }
            for m in 0..2 * N {
                force_mean[m] += forces[m] / SAMPLES as f64;
            }
        }
        let statics = StaticSolution::solve(system).expect("static");
        let lu = Lu::new(&system.stiffness).expect("regular K");
        let mut independent = f_mean.clone();
        lu.solve_in_place(&mut independent);
        let scale = |x: &[f64], torsion: bool| {
            (0..n).filter(|i| (i % 4 == 0) == torsion).map(|i| x[i]).fold(0.0, f64::max)
        };
        let (su, st) = (scale(&amplitude, true), scale(&amplitude, false));
        let (vu, vt) = (scale(&speed, true), scale(&speed, false));
        for i in 0..n {
            let tol = 1e-11 * if i % 4 == 0 { su } else { st };
            let name = system.dof_name(i);
            assert!(
                (q_mean[i] - statics.displacements[i]).abs() <= tol,
                "{name}: ⟨q⟩ {:e} vs static {:e}",
                q_mean[i],
                statics.displacements[i]
            );
            assert!(
                (q_mean[i] - independent[i]).abs() <= tol,
                "{name}: ⟨q⟩ {:e} vs K⁻¹⟨F⟩ {:e}",
                q_mean[i],
                independent[i]
            );
            // a periodic displacement has zero mean velocity
            assert!(
                v_mean[i].abs() <= 1e-11 * if i % 4 == 0 { vu } else { vt },
                "{name}: ⟨q̇⟩ = {:e}",
                v_mean[i]
            );
        }
        for (k, stage) in system.stages.iter().enumerate() {
            for &m in &stage.meshes {
                let d = (force_mean[m] - statics.mesh_forces_n[m]).abs();
                assert!(
                    d <= 1e-11 * stage.nominal_force_n,
                    "stage {} mesh {m}: ⟨F⟩ {} vs static {}",
                    k + 1,
                    force_mean[m],
                    statics.mesh_forces_n[m]
                );
            }
        }
    }
}

// §8.2 (what makes O4 meaningful): the periodic solution really is the steady state of
// M q̈ = R(q, q̇, t). q̈ follows from the harmonic phasors (q̈ = −ω² q per harmonic). R is a sum
// of terms of the size of K q (≈ 1e6 N), so the balance is checked to 1e-12 of that, ≈ 1e-6 N;
// the inertia forces themselves are ≈ 1e-2 N, so a quasi-static stand-in would fail.
#[test]
fn periodic_steady_state_satisfies_the_equations_of_motion() {
    let r = run(&asymmetric_errors());
    let system = &r.system;
    let n = system.dof_count();
    let (mut q, mut v, mut res, mut scratch, mut kq) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut largest_inertia, mut largest_tolerance) = (0.0_f64, 0.0_f64);
    for s in 0..50 {
        let t = r.solution.period_s * s as f64 / 50.0 + 0.0123;
        r.solution.state_into(t, &mut q, &mut v);
        let mut accel = vec![0.0; n];
        for h in &r.solution.harmonics {
            let w = h.omega_rad_per_s;
            let (sn, cs) = (w * t).sin_cos();
            for ((a, re), im) in accel.iter_mut().zip(&h.displacement_re).zip(&h.displacement_im) {
                *a -= w * w * (re * sn + im * cs);
            }
        }
        system.residual_into(&q, &v, t, &mut res, &mut scratch);
        system.stiffness.mul_vec_into(&q, &mut kq);
        let scale = max_abs(&kq);
        largest_tolerance = largest_tolerance.max(1e-12 * scale);
        for i in 0..n {
            let inertia = system.mass[i] * accel[i];
            largest_inertia = largest_inertia.max(inertia.abs());
            assert!(
                (inertia - res[i]).abs() <= 1e-12 * scale,
                "t = {t}, {}: M q̈ = {inertia:e}, R = {:e}",
                system.dof_name(i),
                res[i]
            );
        }
    }
    assert!(
        largest_inertia > 1e3 * largest_tolerance,
        "the inertia forces ({largest_inertia:e} N) are resolved by the tolerance ({largest_tolerance:e} N)"
    );
}

/// The relabelled model of O8: star i's parameters moved to star i + 1 (mod N) and 2π/N added to
/// every fixed-frame error angle (eccentricity, runout and installation phases of every body).
fn relabelled(spec: &TrainSpec) -> TrainSpec {
    let shift = TAU / N as f64;
    let rotate = |p: &PerStar| match p {
        PerStar::All(v) => PerStar::All(*v),
        PerStar::Each(v) => PerStar::Each((0..N).map(|j| v[(j + N - 1) % N]).collect()),
    };
    let rotate_angle = |p: &PerStar| match rotate(p) {
        PerStar::All(v) => PerStar::All(v + shift),
        PerStar::Each(v) => PerStar::Each(v.into_iter().map(|a| a + shift).collect()),
    };
    let mut out = spec.clone();
    for central in [&mut out.errors.ring, &mut out.errors.sun] {
        let runout = central.runout_phase_rad.unwrap_or(central.eccentricity_phase_rad);
        central.runout_phase_rad = Some(runout + shift);
        central.eccentricity_phase_rad += shift;
        central.installation_phase_rad += shift;
    }
    for (new, old) in [
        (&mut out.errors.small_star, &spec.errors.small_star),
        (&mut out.errors.large_star, &spec.errors.large_star),
    ] {
        new.eccentricity_um = rotate(&old.eccentricity_um);
        new.eccentricity_phase_rad = rotate_angle(&old.eccentricity_phase_rad);
        new.runout_um = rotate(&old.runout_um);
        new.runout_phase_rad =
            Some(rotate_angle(old.runout_phase_rad.as_ref().unwrap_or(&old.eccentricity_phase_rad)));
        new.installation_um = rotate(&old.installation_um);
        new.installation_phase_rad = rotate_angle(&old.installation_phase_rad);
        new.base_pitch_um = rotate(&old.base_pitch_um);
        new.profile_um = rotate(&old.profile_um);
    }
    out.stage1.extra_error_um = rotate(&spec.stage1.extra_error_um);
    out.stage2.extra_error_um = rotate(&spec.stage2.extra_error_um);
    out
}

// O8: relabelling is a rotation of the whole train by 2π/N about its axis, so the relabelled
// model's star i + 1 carries exactly what star i carried: F'_{k,i+1}(t) = F_{k,i}(t) to 1e-9 of F̄
// (exact in the model; 1e-9 leaves room for the round-off of the harmonic solves), and the
// stage LSC and the per-star extremes are unchanged. Checked in all three anchor modes with
// star-by-star different errors.
#[test]
fn relabelling_the_stars_rotates_the_mesh_forces() {
    for anchor in [AnchorMode::SunAnchored, AnchorMode::RingAnchored, AnchorMode::PaperCompat] {
        let mut spec = asymmetric_errors();
        spec.anchor = anchor;
        let (a, b) = (run(&spec), run(&relabelled(&spec)));
        let (mut fa, mut fb) = (vec![0.0; 2 * N], vec![0.0; 2 * N]);
        for s in 0..200 {
            let t = a.solution.period_s * s as f64 / 200.0;
            a.solution.mesh_forces_into(t, &mut fa);
            b.solution.mesh_forces_into(t, &mut fb);
            for (k, stage) in a.system.stages.iter().enumerate() {
                for i in 0..N {
                    let (x, y) = (fa[stage.meshes[i]], fb[stage.meshes[(i + 1) % N]]);
                    assert!(
                        (x - y).abs() <= 1e-9 * stage.nominal_force_n,
                        "{anchor:?} t = {t}, stage {} star {}: {x} vs {y}",
                        k + 1,
                        i + 1
                    );
                }
            }
        }
        for (sa, sb) in a.sharing.stages.iter().zip(&b.sharing.stages) {
            assert!((sa.lsc - sb.lsc).abs() < 1e-9, "{anchor:?} {}: {} vs {}", sa.name, sa.lsc, sb.lsc);
            for i in 0..N {
                assert!((sa.star_max[i] - sb.star_max[(i + 1) % N]).abs() < 1e-9);
                assert!((sa.star_min[i] - sb.star_min[(i + 1) % N]).abs() < 1e-9);
            }
        }
        // the errors do break the star symmetry, so the check above is not trivial
        let s = &a.sharing.stages[0];
        assert!((s.star_max[0] - s.star_max[1]).abs() > 1e-3 && (s.star_max[1] - s.star_max[2]).abs() > 1e-3);
    }
}

// O8 discriminates: moving the star parameters without turning the fixed-frame angles is not a
// symmetry (the star sees its errors from a different direction), so the forces do change.
#[test]
fn relabelling_without_turning_the_error_angles_changes_the_forces() {
    let spec = asymmetric_errors();
    let mut moved = relabelled(&spec);
    let back = |p: &mut PerStar| {
        if let PerStar::Each(v) = p {
            v.iter_mut().for_each(|a| *a -= TAU / N as f64);
        }
    };
    for e in [&mut moved.errors.small_star, &mut moved.errors.large_star] {
        back(&mut e.eccentricity_phase_rad);
        back(e.runout_phase_rad.as_mut().expect("set"));
        back(&mut e.installation_phase_rad);
    }
    moved.errors.ring = spec.errors.ring.clone();
    moved.errors.sun = spec.errors.sun.clone();
    let (a, b) = (run(&spec), run(&moved));
    let (mut fa, mut fb) = (vec![0.0; 2 * N], vec![0.0; 2 * N]);
    a.solution.mesh_forces_into(0.3, &mut fa);
    b.solution.mesh_forces_into(0.3, &mut fb);
    let worst = (0..N).map(|i| (fa[i] - fb[(i + 1) % N]).abs()).fold(0.0, f64::max);
    assert!(worst > 1e-3 * a.system.stages[0].nominal_force_n, "{worst}");
}

/// Largest |Ω_{1,i}(t) − Ω_{2,i}(t)| over `samples` uniform samples of one period.
fn max_stage_difference(r: &PeriodicRun, samples: usize) -> f64 {
    let mut f = vec![0.0; 2 * N];
    let mut worst = 0.0_f64;
    for s in 0..samples {
        let t = r.solution.period_s * s as f64 / samples as f64;
        r.solution.mesh_forces_into(t, &mut f);
        let (o1, o2) = (lsc_of(&r.system, 0, &f), lsc_of(&r.system, 1, &f));
        for i in 0..N {
            worst = worst.max((o1[i] - o2[i]).abs());
        }
    }
    worst
}

// O14: the stars turn freely on their pins, so each compound star's torque balance forces
// F_{2,i} ∝ F_{1,i} up to inertia terms and the instantaneous LSC of both stages coincide:
// max_t |Ω_{1,i}(t) − Ω_{2,i}(t)| < 1e-5, reference 2.1e-7 (checked to its two printed digits,
// [2.05e-7, 2.15e-7]). 20 000 samples over T_c put 2 500 samples in every sun revolution, so the
// sampled maximum is within ~1e-6 relative of the true one.
#[test]
fn stage_lsc_are_equal_at_every_instant_with_free_stars() {
    let r = run(&paper());
    let worst = max_stage_difference(&r, 20_000);
    assert!(worst < 1e-5, "max |Ω₁ − Ω₂| = {worst:e}");
    assert_printed(worst, "2.1e-7", "max |Ω₁ − Ω₂|");
}

// O14 discriminates: with the paper's torsional springs on the stars (PaperCompat) the torque
// balance of the compound star is lost and the stage LSC split (1.5149 vs 1.5657, O16c).
#[test]
fn stage_lsc_differ_when_the_stars_are_torsionally_anchored() {
    let mut spec = paper();
    spec.anchor = AnchorMode::PaperCompat;
    let worst = max_stage_difference(&run(&spec), 2_000);
    assert!(worst > 1e-2, "max |Ω₁ − Ω₂| = {worst:e}");
}

// O20: the excitation (≤ 2.3 Hz) lies far below the lowest natural frequency (≈ 1.6 kHz), so the
// response is quasi-static and the LSC does not depend on the masses: doubling or halving the
// density leaves the stage LSC unchanged to 1e-7.
#[test]
fn lsc_does_not_depend_on_the_masses() {
    let reference = run(&paper());
    for factor in [2.0, 0.5] {
        let mut spec = paper();
        spec.material.density_kg_per_m3 *= factor;
        let r = run(&spec);
        assert!((r.system.mass[0] / reference.system.mass[0] - factor).abs() < 1e-12, "the masses do scale");
        for (a, b) in reference.sharing.stages.iter().zip(&r.sharing.stages) {
            assert!((a.lsc - b.lsc).abs() < 1e-7, "ρ × {factor}, {}: {} vs {}", a.name, b.lsc, a.lsc);
        }
    }
}

// O20: mesh damping 0.5e6 → 2.5e6 N·s/m (both stages) changes the stage LSC by less than 1e-6
// (the damping forces c ė are ω c / k ≈ 1e-3 of the stiffness forces and in quadrature with them).
#[test]
fn lsc_does_not_depend_on_mesh_damping() {
    let with_damping = |c: f64| {
        let mut spec = paper();
        spec.stage1.mesh_damping_ns_per_m = c;
        spec.stage2.mesh_damping_ns_per_m = c;
        run(&spec)
    };
    let (low, high) = (with_damping(0.5e6), with_damping(2.5e6));
    for (a, b) in low.sharing.stages.iter().zip(&high.sharing.stages) {
        assert!((a.lsc - b.lsc).abs() < 1e-6, "{}: {} vs {}", a.name, a.lsc, b.lsc);
    }
}

// O20: input speed 17 → 170 r/min changes the stage LSC by ≈ 1.5e-6, from 1.2649239 to 1.2649254
// (printed to 7 decimals, ±5e-8 each, so the change lies in [1.4e-6, 1.6e-6]): the first sign of
// the dynamics, growing with the square of the speed, still tiny. The printed pair is the stage-1
// LSC, as in O16 (at 170 r/min the inertia terms that separate the stages, O14, are 100× larger
// and stage 2 moves differently); the stage-2 change is only required to stay within the same
// 1.6e-6.
#[test]
fn lsc_changes_only_slightly_with_input_speed() {
    let mut fast = paper();
    fast.operating.input_speed_rpm = 170.0;
    let (slow, fast) = (run(&paper()), run(&fast));
    let (a, b) = (&slow.sharing.stages[0], &fast.sharing.stages[0]);
    assert_printed(a.lsc, "1.2649239", "17 r/min, stage 1");
    assert_printed(b.lsc, "1.2649254", "170 r/min, stage 1");
    let change = b.lsc - a.lsc;
    assert!((1.4e-6..=1.6e-6).contains(&change), "stage 1: change {change:e}");
    let (a, b) = (&slow.sharing.stages[1], &fast.sharing.stages[1]);
    assert_printed(a.lsc, "1.2649239", "17 r/min, stage 2");
    assert!((b.lsc - a.lsc).abs() <= 1.6e-6, "stage 2: change {:e}", b.lsc - a.lsc);
}
