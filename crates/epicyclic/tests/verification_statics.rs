//! MODEL.md §11, static oracles: O2 (error-free static solution, mean forces and the closed-form
//! displacements of §4.8), O10 (equal constant errors are absorbed), O11 (floating members absorb
//! their own errors) and O15 (`SunAnchored` and `RingAnchored` give the same mesh forces).

mod common;
use common::*;
use epicyclic::assembly::{assemble, System};
use epicyclic::math::Lu;
use epicyclic::model::{preset, AnchorMode, PerStar, TrainSpec};
use epicyclic::solve::StaticSolution;
use epicyclic::PeriodicRun;
use std::f64::consts::TAU;

const N: usize = 3;

fn system_of(spec: &TrainSpec) -> System {
    let train = spec.validate().expect("valid model");
    assemble(&train).expect("assembles")
}

fn statics(spec: &TrainSpec) -> (System, StaticSolution) {
    let system = system_of(spec);
    let sol = StaticSolution::solve(&system).expect("static solve");
    (system, sol)
}

/// Drive-flank geometry of the default train from the basic data of §2.1–§2.2, computed here
/// independently of the library: (c_k, s_k, α_k) per stage and the base radii.
struct Geometry {
    c: [f64; 2],
    s: [f64; 2],
    alpha: [f64; 2],
    rb_ring: f64,
    rb_p1: f64,
    rb_p2: f64,
    rb_sun: f64,
}

fn default_geometry() -> Geometry {
    let mn = 3e-3;
    let beta = 12.18_f64.to_radians();
    let alpha_n = 30_f64.to_radians();
    let mt = mn / beta.cos();
    let alpha_t = (alpha_n.tan() / beta.cos()).atan();
    let sin_bb = beta.sin() * alpha_n.cos();
    let cos_bb = (1.0 - sin_bb * sin_bb).sqrt();
    let rb = |z: f64| z * mt / 2.0 * alpha_t.cos();
    Geometry {
        c: [cos_bb; 2],
        s: [sin_bb; 2],
        alpha: [alpha_t; 2],
        rb_ring: rb(160.0),
        rb_p1: rb(40.0),
        rb_p2: rb(80.0),
        rb_sun: rb(40.0),
    }
}

fn dof(body: usize, local: usize) -> usize {
    4 * body + local
}
const RING: usize = 0;
const SUN: usize = 1;
fn p1(i: usize) -> usize {
    2 + i
}
fn p2(i: usize) -> usize {
    2 + N + i
}

// O2: with no errors every mesh of a stage carries F̄ (§4.8): F̄₁ = T_in/(N r_bI c₁) =
// 481 125.224 N and F̄₂ = 240 562.612 N, printed to the mN, so ±0.5 mN; the closed forms are
// checked against the geometry recomputed here to 1e-10 relative (the static solve has round-off
// of cond(K)·ε ≈ 1e-12).
#[test]
fn error_free_mesh_forces_equal_the_analytic_mean_force() {
    let (system, sol) = statics(&error_free());
    let g = default_geometry();
    let f1 = 3e5 / (N as f64 * g.rb_ring * g.c[0]);
    let f2 = f1 * g.rb_p1 * g.c[0] / (g.rb_p2 * g.c[1]);
    assert_printed(f1, "481125.224", "closed-form F̄₁");
    assert_printed(f2, "240562.612", "closed-form F̄₂");
    for i in 0..N {
        assert_printed(sol.mesh_forces_n[i], "481125.224", "F_1,i");
        assert_printed(sol.mesh_forces_n[N + i], "240562.612", "F_2,i");
        assert!((sol.mesh_forces_n[i] / f1 - 1.0).abs() < 1e-10, "F_1,{} = {}", i + 1, sol.mesh_forces_n[i]);
        assert!(
            (sol.mesh_forces_n[N + i] / f2 - 1.0).abs() < 1e-10,
            "F_2,{} = {}",
            i + 1,
            sol.mesh_forces_n[N + i]
        );
    }
    assert!((system.stages[0].nominal_force_n / f1 - 1.0).abs() < 1e-12);
    assert!((system.stages[1].nominal_force_n / f2 - 1.0).abs() < 1e-12);
    // mean deflections F̄/k equal in both stages, 24.06 µm (§4.8)
    assert_printed(f1 / 2e10 * 1e6, "24.06", "δ̄₁ [µm]");
    assert_printed(f2 / 1e10 * 1e6, "24.06", "δ̄₂ [µm]");
}

// O2: error-free LSC is 1 on every star of both stages to 1e-12 (equal forces up to the
// round-off of the solve).
#[test]
fn error_free_load_sharing_is_perfect() {
    let (system, sol) = statics(&error_free());
    for k in 0..2 {
        for (i, o) in lsc_of(&system, k, &sol.mesh_forces_n).into_iter().enumerate() {
            assert!((o - 1.0).abs() < 1e-12, "stage {} star {}: Ω = {o}", k + 1, i + 1);
        }
    }
    // the periodic run of an error-free train is static: stage LSC 1 and min 1
    let run = PeriodicRun::new(&error_free()).expect("run");
    for s in &run.sharing.stages {
        assert!((s.lsc - 1.0).abs() < 1e-12, "{}: {}", s.name, s.lsc);
        for &m in &s.star_min {
            assert!((m - 1.0).abs() < 1e-12, "{}: min {m}", s.name);
        }
    }
}

// O2: the output torque is T_in z_p1 z_S/(z_I z_p2) = 37 500 N·m, both as the torque the meshes
// deliver to the sun and as the output-shaft reaction −r_bS K_So u_S (§4.5); printed as
// 37 500.000, so ±0.5 mN·m.
#[test]
fn error_free_output_torque_is_an_eighth_of_the_input_torque() {
    let (system, sol) = statics(&error_free());
    let g = default_geometry();
    assert_printed(system.output_torque_nm(&sol.mesh_forces_n), "37500.000", "Σ F₂ c₂ r_bS");
    let shaft = -g.rb_sun * 1e10 * sol.displacements[dof(SUN, 0)];
    assert_printed(shaft, "37500.000", "−r_bS K_So u_S");
}

/// The closed-form static displacements of §4.8 for the error-free train with support
/// stiffnesses `kr` (radial, = axial) for ring, sun, small star, large star and axial signs χ.
fn closed_form_displacements(g: &Geometry, kr: [f64; 4], chi: [f64; 2]) -> Vec<f64> {
    let nf = N as f64;
    let (k1, k2, k_so, k_c) = (2e10, 1e10, 1e10, 1e10);
    let [k_ring, k_sun, k_p1, k_p2] = kr;
    let f1 = 3e5 / (nf * g.rb_ring * g.c[0]);
    let f2 = f1 * g.rb_p1 * g.c[0] / (g.rb_p2 * g.c[1]);
    let (c1, s1, c2, s2) = (g.c[0], g.s[0], g.c[1], g.s[1]);
    let mut q = vec![0.0; 8 + 8 * N];
    q[dof(RING, 3)] = -nf * chi[0] * s1 * f1 / k_ring;
    q[dof(SUN, 3)] = nf * chi[1] * s2 * f2 / k_sun;
    let u_s = -nf * f2 * c2 / k_so;
    q[dof(SUN, 0)] = u_s;
    let u_p2 = (f2 / k2 - c2 * u_s + c2 * c2 * f2 / k_p2 + s2 * s2 * f2 * (1.0 / k_p2 + nf / k_sun)) / c2;
    let k_ct = k_c * g.rb_p1 * g.rb_p1;
    let theta_p1 = u_p2 / g.rb_p2 + f2 * c2 * g.rb_p2 / k_ct;
    let u_p1 = g.rb_p1 * theta_p1;
    let u_i = (f1 / k1 + c1 * u_p1 + c1 * c1 * f1 / k_p1 + s1 * s1 * f1 * (nf / k_ring + 1.0 / k_p1)) / c1;
    q[dof(RING, 0)] = u_i;
    for i in 0..N {
        let phi = TAU * i as f64 / nf;
        let d1 = [-(phi + g.alpha[0]).sin(), (phi + g.alpha[0]).cos()];
        let d2 = [(phi - g.alpha[1]).sin(), -(phi - g.alpha[1]).cos()];
        q[dof(p1(i), 0)] = u_p1;
        q[dof(p1(i), 1)] = f1 * c1 * d1[0] / k_p1;
        q[dof(p1(i), 2)] = f1 * c1 * d1[1] / k_p1;
        q[dof(p1(i), 3)] = chi[0] * s1 * f1 / k_p1;
        q[dof(p2(i), 0)] = u_p2;
        q[dof(p2(i), 1)] = -f2 * c2 * d2[0] / k_p2;
        q[dof(p2(i), 2)] = -f2 * c2 * d2[1] / k_p2;
        q[dof(p2(i), 3)] = -chi[1] * s2 * f2 / k_p2;
    }
    q
}

/// Compares a static solution with the closed form: each DOF to `rel` relative to the largest
/// closed-form value of its kind (torsion u, or translation x, y, z), so that the exact zeros
/// x_I = y_I = x_S = y_S = 0 are checked on the scale of the translations.
fn assert_matches_closed_form(system: &System, q: &[f64], expected: &[f64], rel: f64, what: &str) {
    let scale_of = |torsion: bool| {
        (0..q.len()).filter(|i| (i % 4 == 0) == torsion).map(|i| expected[i].abs()).fold(0.0, f64::max)
    };
    let (su, st) = (scale_of(true), scale_of(false));
    for i in 0..q.len() {
        let scale = if i % 4 == 0 { su } else { st };
        assert!(
            (q[i] - expected[i]).abs() <= rel * scale,
            "{what}: {} = {:e}, closed form {:e} (off by {:e} on a scale {scale:e})",
            system.dof_name(i),
            q[i],
            expected[i],
            q[i] - expected[i]
        );
    }
}

// O2 / §4.8: the error-free static displacements equal the closed forms, to 1e-10 relative to
// the scale of each kind of DOF (the solve's round-off is cond(K)·ε ≈ 1e-12 of the solution
// norm). The closed forms hold for any supports and χ = ±1, so they are also checked with soft,
// unequal supports and flipped axial signs, where every term of the formulas matters.
#[test]
fn error_free_static_displacements_match_the_closed_forms() {
    let g = default_geometry();
    let (system, sol) = statics(&error_free());
    let expected = closed_form_displacements(&g, [1e13, 2e13, 1e13, 2e13], [1.0, 1.0]);
    assert_matches_closed_form(&system, &sol.displacements, &expected, 1e-10, "default");

    let mut spec = error_free();
    spec.supports.ring.radial_n_per_m = 3e9;
    spec.supports.sun.radial_n_per_m = 5e9;
    spec.supports.small_star.radial_n_per_m = 7e9;
    spec.supports.large_star.radial_n_per_m = 2e10;
    spec.stage1.axial_sign = -1;
    spec.stage2.axial_sign = -1;
    let (system, sol) = statics(&spec);
    let expected = closed_form_displacements(&g, [3e9, 5e9, 7e9, 2e10], [-1.0, -1.0]);
    assert_matches_closed_form(&system, &sol.displacements, &expected, 1e-10, "soft supports, χ = −1");
}

// O2 / §4.8: the default numbers table (SunAnchored, χ = +1), printed with 7 significant digits,
// so each value is checked to half a unit of its last digit (≈ 5e-7 relative).
#[test]
fn error_free_static_displacements_match_the_printed_table() {
    let (_, sol) = statics(&error_free());
    let q = &sol.displacements;
    assert_printed(q[dof(RING, 0)], "1.195423e-4", "u_I");
    assert_printed(q[dof(SUN, 0)], "-7.095386e-5", "u_S");
    assert_printed(q[dof(RING, 3)], "-2.637295e-8", "z_I");
    assert_printed(q[dof(SUN, 3)], "6.593238e-9", "z_S");
    for i in 0..N {
        assert_printed(q[dof(p1(i), 0)], "9.502032e-5", "u_p1");
        assert_printed(q[dof(p2(i), 0)], "9.543549e-5", "u_p2");
    }
    assert_printed(q[dof(p1(0), 1)], "-2.405626e-8", "x_p1,1");
    assert_printed(q[dof(p1(0), 2)], "4.072873e-8", "y_p1,1");
    assert_printed(q[dof(p1(0), 3)], "8.790983e-9", "z_p1,1");
    assert_printed(q[dof(p2(0), 1)], "6.014065e-9", "x_p2,1");
    assert_printed(q[dof(p2(0), 2)], "1.018218e-8", "y_p2,1");
    assert_printed(q[dof(p2(0), 3)], "-2.197746e-9", "z_p2,1");
}

// §4.8: the stars have no torsional spring, so F_{1,i} c₁ r_bp1 = F_{2,i} c₂ r_bp2 and the ring
// balance Σ F_{1,i} c₁ r_bI = T_in hold whatever the errors. Checked in statics with the default
// errors plus unequal direct offsets, to 1e-12 relative (round-off of the solve).
#[test]
fn static_torque_balances_hold_with_errors() {
    let mut spec = preset("paper").expect("preset");
    spec.stage1.extra_error_um = PerStar::Each(vec![10.0, -4.0, 0.0]);
    spec.errors.large_star.eccentricity_um = PerStar::Each(vec![6.0, 0.0, 3.0]);
    let (_, sol) = statics(&spec);
    let g = default_geometry();
    let f = &sol.mesh_forces_n;
    let ring: f64 = (0..N).map(|i| f[i] * g.c[0] * g.rb_ring).sum();
    assert!((ring / 3e5 - 1.0).abs() < 1e-12, "ring torque {ring}");
    for i in 0..N {
        let t1 = f[i] * g.c[0] * g.rb_p1;
        let t2 = f[N + i] * g.c[1] * g.rb_p2;
        assert!((t1 / t2 - 1.0).abs() < 1e-12, "star {}: {t1} vs {t2}", i + 1);
    }
    assert!(f[..N].iter().any(|&x| (x / f[0] - 1.0).abs() > 1e-3), "the errors do unbalance the stars");
}

/// Largest |a_m − b_m| over the meshes, relative to the stage mean force F̄ of each mesh.
fn max_force_difference(system: &System, a: &[f64], b: &[f64]) -> f64 {
    system
        .stages
        .iter()
        .flat_map(|s| s.meshes.iter().map(move |&m| (a[m] - b[m]).abs() / s.nominal_force_n))
        .fold(0.0, f64::max)
}

// O10: a constant error that is equal on all N meshes of a stage is absorbed by a rigid rotation
// of the chain (§5.3) in SunAnchored and RingAnchored: no force changes, to 1e-12 of F̄ (round-off
// of the static solve), and with no other errors the LSC stays 1.
#[test]
fn equal_constant_error_on_every_mesh_of_a_stage_is_absorbed() {
    for anchor in [AnchorMode::SunAnchored, AnchorMode::RingAnchored] {
        let mut base = error_free();
        base.anchor = anchor;
        let (system, reference) = statics(&base);
        for (e1, e2) in [(10.0, 0.0), (0.0, 10.0), (-7.0, 25.0)] {
            let mut spec = base.clone();
            spec.stage1.extra_error_um = PerStar::All(e1);
            spec.stage2.extra_error_um = PerStar::All(e2);
            let (_, sol) = statics(&spec);
            let diff = max_force_difference(&system, &sol.mesh_forces_n, &reference.mesh_forces_n);
            assert!(diff < 1e-12, "{anchor:?}, offsets {e1}/{e2} µm: forces moved by {diff:e} F̄");
            for k in 0..2 {
                for o in lsc_of(&system, k, &sol.mesh_forces_n) {
                    assert!((o - 1.0).abs() < 1e-12, "{anchor:?}: Ω = {o}");
                }
            }
        }
    }
}

// O10 discriminates: the same offset on one star only is not absorbed (it is the O9 case), so the
// absorption above is a property of equal offsets, not a missing error path.
#[test]
fn constant_error_on_a_single_mesh_is_not_absorbed() {
    let mut spec = error_free();
    spec.stage1.extra_error_um = PerStar::Each(vec![10.0, 0.0, 0.0]);
    let (system, sol) = statics(&spec);
    let (_, reference) = statics(&error_free());
    assert!(max_force_difference(&system, &sol.mesh_forces_n, &reference.mesh_forces_n) > 1e-2);
}

// O10 with the Table 2 errors: the default pitch and profile constants (6 µm on every body, equal
// on every mesh of a stage) do nothing in SunAnchored and RingAnchored (§5.3). The whole periodic
// force history is unchanged when they are removed, to 1e-12 of F̄.
#[test]
fn default_pitch_and_profile_constants_have_no_effect() {
    for anchor in [AnchorMode::SunAnchored, AnchorMode::RingAnchored] {
        let mut with = preset("paper").expect("preset");
        with.anchor = anchor;
        let mut without = with.clone();
        without.errors.ring.base_pitch_um = 0.0;
        without.errors.ring.profile_um = 0.0;
        without.errors.sun.base_pitch_um = 0.0;
        without.errors.sun.profile_um = 0.0;
        for e in [&mut without.errors.small_star, &mut without.errors.large_star] {
            e.base_pitch_um = PerStar::All(0.0);
            e.profile_um = PerStar::All(0.0);
        }
        let a = PeriodicRun::new(&with).expect("run");
        let b = PeriodicRun::new(&without).expect("run");
        let (mut fa, mut fb) = (vec![0.0; 2 * N], vec![0.0; 2 * N]);
        for s in 0..64 {
            let t = a.solution.period_s * s as f64 / 64.0;
            a.solution.mesh_forces_into(t, &mut fa);
            b.solution.mesh_forces_into(t, &mut fb);
            let diff = max_force_difference(&a.system, &fa, &fb);
            assert!(diff < 1e-12, "{anchor:?} t = {t}: {diff:e} F̄");
        }
        for k in 0..2 {
            assert!((a.sharing.stages[k].lsc - b.sharing.stages[k].lsc).abs() < 1e-12);
        }
    }
}

/// Frozen-time static solution K q = F0 − Σ k_m e_m(t) g_m (§8.1, §8.3) with the full error at t.
fn frozen_time_forces(system: &System, t: f64) -> Vec<f64> {
    let lu = Lu::new(&system.stiffness).expect("regular K");
    let mut q = system.load_vector();
    for (m, mesh) in system.meshes.iter().enumerate() {
        mesh.g.axpy(-mesh.stiffness_n_per_m * system.mesh_error(m, t).0, &mut q);
    }
    lu.solve_in_place(&mut q);
    (0..system.meshes.len())
        .map(|m| {
            system.meshes[m].stiffness_n_per_m * (system.meshes[m].g.dot(&q) + system.mesh_error(m, t).0)
        })
        .collect()
}

fn floating_ring_with_only_ring_errors() -> TrainSpec {
    let mut spec = error_free();
    spec.supports.ring.radial_n_per_m = 0.0;
    spec.supports.ring.axial_n_per_m = Some(1e13);
    spec.errors.ring.eccentricity_um = 6.0;
    spec.errors.ring.eccentricity_phase_rad = 0.5;
    spec.errors.ring.runout_um = 4.0;
    spec.errors.ring.runout_phase_rad = Some(-1.1);
    spec.errors.ring.installation_um = 6.0;
    spec.errors.ring.installation_phase_rad = 2.0;
    spec
}

fn floating_sun_with_only_sun_errors() -> TrainSpec {
    let mut spec = error_free();
    spec.supports.sun.radial_n_per_m = 0.0;
    spec.supports.sun.axial_n_per_m = Some(2e13);
    spec.errors.sun.eccentricity_um = 12.0;
    spec.errors.sun.eccentricity_phase_rad = 0.5;
    spec.errors.sun.runout_um = 3.0;
    spec.errors.sun.runout_phase_rad = Some(2.5);
    spec.errors.sun.installation_um = 6.0;
    spec.errors.sun.installation_phase_rad = -0.3;
    spec
}

// O11: a central member with zero radial support stiffness absorbs its own eccentricity, runout
// and installation errors completely (§5.3). In statics, at any frozen time, every mesh of a stage
// carries F̄ to 1e-12 relative (round-off of the solve): LSC = 1 "exact in statics".
#[test]
fn floating_member_absorbs_its_own_errors_in_statics() {
    for (name, spec) in
        [("ring", floating_ring_with_only_ring_errors()), ("sun", floating_sun_with_only_sun_errors())]
    {
        let system = system_of(&spec);
        for s in 0..12 {
            let t = 60.0 / 17.0 * s as f64 / 12.0;
            let f = frozen_time_forces(&system, t);
            for k in 0..2 {
                for (i, o) in lsc_of(&system, k, &f).into_iter().enumerate() {
                    assert!((o - 1.0).abs() < 1e-12, "floating {name}, t = {t}: Ω_{},{} = {o}", k + 1, i + 1);
                }
            }
        }
    }
}

// O11 dynamically, floating ring: the exact periodic steady state keeps the LSC within 1e-8 of 1
// (the only departure is the ring's own inertia: m_I Ω_I² E ≈ 1e-3 N against F̄₁ ≈ 5e5 N).
#[test]
fn floating_ring_absorbs_its_own_errors_dynamically() {
    let run = PeriodicRun::new(&floating_ring_with_only_ring_errors()).expect("run");
    for s in &run.sharing.stages {
        assert!((s.lsc - 1.0).abs() < 1e-8, "floating ring, {}: LSC {}", s.name, s.lsc);
        for &m in &s.star_min {
            assert!((m - 1.0).abs() < 1e-8, "floating ring, {}: min {m}", s.name);
        }
    }
}

// O11 dynamically, floating sun. MODEL.md states "within 1e-8" for the sun too, but its own
// physics does not allow that: the floating sun follows its rotating error vector E_eff at
// Ω_S = −8 Ω_I, and the inertia force m_S Ω_S² |E_eff| (≈ 0.014 N) must be supplied by the three
// meshes. With Σ ΔF = 0 (torque balance) and Σ d dᵀ = (N/2) I this gives star force deviations of
// amplitude (2/N) m_S Ω_S² |E_eff| / c₂, i.e. LSC − 1 = 2 m_S Ω_S² |E_eff| / (N c₂ F̄₂) ≈ 4e-8
// (4.3e-8 for the Table 2 amplitudes). The test checks that the deviation is exactly this
// inertia effect (the errors themselves being absorbed, as in statics): to 1e-4 relative, since
// the neglected elastic and damping corrections are O((Ω_S/ω₁)²) and O((Ω_S c/k)²), both ≈ 2e-6
// (ω₁ = 2π·1594 rad/s the lowest mode, c/k = 1e-4 s for the meshes).
#[test]
fn floating_sun_absorbs_its_own_errors_up_to_its_own_inertia() {
    let spec = floating_sun_with_only_sun_errors();
    let run = PeriodicRun::new(&spec).expect("run");
    let system = &run.system;
    let e = &spec.errors.sun;
    let gamma_b = e.runout_phase_rad.expect("set");
    let (ex, ey) = (
        e.eccentricity_um * e.eccentricity_phase_rad.cos() + e.runout_um * gamma_b.cos(),
        e.eccentricity_um * e.eccentricity_phase_rad.sin() + e.runout_um * gamma_b.sin(),
    );
    let e_eff = 1e-6 * ex.hypot(ey);
    let sun = &system.bodies[SUN];
    // Ω_S = −(z_I z_p2)/(z_p1 z_S) Ω_I = −8 × 17 r/min (§1.1)
    let omega_s = -8.0 * 17.0 * TAU / 60.0;
    let c2 = default_geometry().c[1];
    let predicted =
        2.0 * sun.mass_kg * omega_s * omega_s * e_eff / (N as f64 * c2 * system.stages[1].nominal_force_n);
    for s in &run.sharing.stages {
        assert!(
            ((s.lsc - 1.0) / predicted - 1.0).abs() < 1e-4,
            "floating sun, {}: LSC − 1 = {:e}, inertia prediction {predicted:e}",
            s.name,
            s.lsc - 1.0
        );
        for &m in &s.star_min {
            assert!(
                ((1.0 - m) / predicted - 1.0).abs() < 1e-4,
                "floating sun, {}: 1 − min = {:e}",
                s.name,
                1.0 - m
            );
        }
    }
}

// O11 discriminates: the same errors on a supported member (Table 2 supports) do unbalance the
// stars, so the property above comes from the floating support.
#[test]
fn supported_member_does_not_absorb_its_own_errors() {
    for mut spec in [floating_ring_with_only_ring_errors(), floating_sun_with_only_sun_errors()] {
        spec.supports = preset("paper").expect("preset").supports;
        let run = PeriodicRun::new(&spec).expect("run");
        assert!(run.sharing.stages[0].lsc > 1.01, "LSC {}", run.sharing.stages[0].lsc);
    }
}

// O15: SunAnchored and RingAnchored with T_L = T_in/8 differ only by a rigid rotation of the chain
// in statics, so the mesh forces are identical (1e-9 of F̄). Checked for the static solution and
// for the whole periodic history with the Table 2 errors plus unequal offsets.
#[test]
fn sun_and_ring_anchoring_give_identical_mesh_forces() {
    let mut sun = preset("paper").expect("preset");
    sun.stage1.extra_error_um = PerStar::Each(vec![10.0, 0.0, -3.0]);
    let mut ring = sun.clone();
    ring.anchor = AnchorMode::RingAnchored;
    ring.operating.load_torque_nm = Some(3e5 / 8.0);
    let (system, a) = statics(&sun);
    let (_, b) = statics(&ring);
    let diff = max_force_difference(&system, &a.mesh_forces_n, &b.mesh_forces_n);
    assert!(diff < 1e-9, "static forces differ by {diff:e} F̄");

    let ra = PeriodicRun::new(&sun).expect("run");
    let rb = PeriodicRun::new(&ring).expect("run");
    let (mut fa, mut fb) = (vec![0.0; 2 * N], vec![0.0; 2 * N]);
    for s in 0..240 {
        let t = ra.solution.period_s * s as f64 / 240.0;
        ra.solution.mesh_forces_into(t, &mut fa);
        rb.solution.mesh_forces_into(t, &mut fb);
        let diff = max_force_difference(&ra.system, &fa, &fb);
        assert!(diff < 1e-9, "t = {t}: forces differ by {diff:e} F̄");
    }
    for k in 0..2 {
        assert!((ra.sharing.stages[k].lsc - rb.sharing.stages[k].lsc).abs() < 1e-9);
    }
    // the default load torque of RingAnchored is the ideal output torque T_in/8
    let mut default_load = ring.clone();
    default_load.operating.load_torque_nm = None;
    let (_, c) = statics(&default_load);
    assert!(max_force_difference(&system, &b.mesh_forces_n, &c.mesh_forces_n) < 1e-12);
}
