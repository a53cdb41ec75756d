//! Oracles P2–P4, P6, P8–P19, P23 and P24 of PLANETARY.md §11 on the planetary presets.
//! Prototype numbers are regression targets printed to 6 decimals, so their tolerance is 1e-6
//! (half a unit of the last printed digit is 5e-7); structural properties are round-off.

use epicyclic::assembly::{assemble_topology, System};
use epicyclic::math::symmetric_eigen;
use epicyclic::modal::{train_modes, TrainModeClass};
use epicyclic::model::topology::*;
use epicyclic::model::{topology_preset, ModelError, Topology, TopologySpec};
use epicyclic::{PlanetaryRun, RunOptions};

fn preset(name: &str) -> TopologySpec {
    topology_preset(name).expect("known").expect("builds")
}

/// `lin-parker-1999` as §7.4 sets it up: carrier output shaft 1e9 N/m (references = μ = 2), sun
/// torque 100 N·m, N planets, optional pin-hole error on planet 1.
fn load_sharing_case(n: u32, sun_support: f64, tangential_um: f64) -> TopologySpec {
    let mut s = preset("lin-parker-1999");
    s.member[0].role = RoleSpec::Input(EndSpec { torque_n_m: Some(100.0), ..EndSpec::default() });
    s.member[0].support.radial_n_per_m = sun_support;
    s.member[2].role =
        RoleSpec::Output(EndSpec { shaft_stiffness_u_n_per_m: Some(1e9), ..EndSpec::default() });
    s.planet_set[0].count = Some(n);
    if tangential_um != 0.0 {
        s.planet_set[0].pin_errors_um =
            vec![PinErrorSpec { planet: 1, tangential: tangential_um, radial: 0.0 }];
    }
    s
}

fn run(spec: &TopologySpec) -> PlanetaryRun {
    PlanetaryRun::new(spec, RunOptions::default()).expect("runs")
}

fn lsc(spec: &TopologySpec) -> Vec<Vec<f64>> {
    run(spec).steady.sharing.stages.iter().map(|s| s.star_max.clone()).collect()
}

fn system(spec: &TopologySpec) -> System {
    assemble_topology(&spec.validate().expect("valid"))
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// P2: M diagonal positive; K, C exactly symmetric and K positive semi-definite; the frame terms
/// G skew and K_Ω diagonal non-negative (seen as C_eff − C and K − K_eff at Ω_c ≠ 0).
#[test]
fn p2_matrix_properties() {
    let mut turning = preset("demo-30-30-90");
    turning.operating.input_speed_rpm = 3000.0;
    for spec in [preset("lin-parker-1999"), preset("demo-30-30-90"), turning] {
        let s = system(&spec);
        assert!(s.mass.iter().all(|&m| m > 0.0));
        let k0 = s.stiffness_at_rest();
        assert_eq!(k0.asymmetry(), 0.0);
        assert_eq!(s.stiffness_eff().asymmetry(), 0.0);
        let (ev, _) = symmetric_eigen(&k0).expect("eigen");
        assert!(ev.iter().all(|&v| v >= -1e-6 * ev[ev.len() - 1]), "K positive semi-definite");
        // the frame terms: C_eff(Ω) − C_eff(0) = Ω G exactly skew; K(0) − K_eff(Ω) = Ω² K_Ω diagonal ≥ 0
        let rest = assemble_topology(&spec.validate().expect("valid").at_speed(0.0));
        let n = s.dof_count();
        for i in 0..n {
            for j in 0..n {
                let g = s.damping_eff().get(i, j) - rest.damping_eff().get(i, j);
                let gt = s.damping_eff().get(j, i) - rest.damping_eff().get(j, i);
                assert_eq!(g, -gt, "G skew");
                let d = rest.stiffness_eff().get(i, j) - s.stiffness_eff().get(i, j);
                assert!(if i == j { d >= 0.0 } else { d == 0.0 }, "K_Ω diagonal, non-negative");
            }
        }
    }
}

/// P3: zero eigenvalues of K for lin-parker-1999, N = 3, 4: 2 with no member held, 1 as the
/// preset, 0 with a carrier shaft; K₀ r₁ = K₀ r₂ = 0 to round-off for the §5.2 vectors.
#[test]
fn p3_rigid_body_count_and_mechanism_vectors() {
    for n in [3, 4] {
        let mut preset_n = preset("lin-parker-1999");
        preset_n.planet_set[0].count = Some(n);
        let mut free = preset_n.clone();
        free.member[1].role = RoleSpec::Free;
        let mut anchored = preset_n.clone();
        anchored.member[2].role =
            RoleSpec::Output(EndSpec { shaft_stiffness_u_n_per_m: Some(1e9), ..EndSpec::default() });
        for (spec, expected) in [(&free, 2), (&preset_n, 1), (&anchored, 0)] {
            let m = train_modes(&system(spec)).expect("modes");
            assert_eq!(m.rigid_body, expected, "N = {n}");
        }
        let s = system(&free);
        let k0 = s.stiffness_at_rest();
        let alpha = 24.6_f64.to_radians();
        let dof =
            |b: &str, l: usize| s.bodies.iter().find(|x| x.name == b).and_then(|x| x.dofs[l]).expect("dof");
        let mut r1 = vec![0.0; s.dof_count()];
        let mut r2 = vec![0.0; s.dof_count()];
        r1[dof("sun", 0)] = 1.0;
        r1[dof("ring", 0)] = -1.0;
        r2[dof("carrier", 0)] = 1.0;
        r2[dof("sun", 0)] = alpha.cos();
        r2[dof("ring", 0)] = alpha.cos();
        for i in 0..n as usize {
            let p = format!("p_{}", i + 1);
            r1[dof(&p, 0)] = -1.0;
            let psi = std::f64::consts::TAU * i as f64 / f64::from(n);
            r2[dof(&p, 1)] = -psi.sin();
            r2[dof(&p, 2)] = psi.cos();
        }
        for r in [&r1, &r2] {
            let mut kr = vec![0.0; r.len()];
            k0.mul_vec_into(r, &mut kr);
            let worst = kr.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            assert!(worst <= 1e-15 * k0.max_abs() * 10.0, "K₀ r = {worst:e}");
        }
    }
}

fn class_counts(spec: &TopologySpec) -> (usize, usize, usize, usize, Vec<f64>) {
    let m = train_modes(&system(spec)).expect("modes");
    let count = |c: TrainModeClass| m.modes.iter().filter(|x| x.class == c).count();
    let pairs =
        m.modes.iter().filter(|x| x.class == TrainModeClass::Translational && x.multiplicity == 2).count()
            / 2;
    let planet: Vec<f64> =
        m.modes.iter().filter(|x| x.class == TrainModeClass::Planet).map(|x| x.frequency_rad_per_s).collect();
    (
        count(TrainModeClass::RigidBody) + count(TrainModeClass::Rotational),
        pairs,
        planet.len(),
        m.modes.len(),
        planet,
    )
}

/// P4 and P6: planar classes for N = 3..7: 6 simple rotational (one of them the rigid mode), 6
/// translational pairs, 3 planet frequencies × (N − 3), total 3(N + 3); the planet frequencies do
/// not depend on N (1e-12 relative).
#[test]
fn p4_p6_modal_classes_and_n_independent_planet_modes() {
    let mut reference: Option<Vec<f64>> = None;
    for n in 3..=7u32 {
        let mut spec = preset("lin-parker-1999");
        spec.planet_set[0].count = Some(n);
        let (rot, pairs, planet, total, freqs) = class_counts(&spec);
        assert_eq!(
            (rot, pairs, planet, total),
            (6, 6, 3 * (n as usize - 3), 3 * (n as usize + 3)),
            "N = {n}"
        );
        let mut distinct: Vec<f64> = Vec::new();
        for f in freqs {
            if !distinct.iter().any(|d| (d - f).abs() <= 1e-8 * f) {
                distinct.push(f);
            }
        }
        if n >= 4 {
            match &reference {
                None => reference = Some(distinct),
                Some(r) => assert!(
                    r.iter().zip(&distinct).all(|(a, b)| (a - b).abs() <= 1e-12 * a),
                    "N = {n}: {distinct:?} vs {r:?}"
                ),
            }
        }
    }
}

/// P8: anchored lin-parker (carrier shaft 1e9 N/m) at Ω_c = 1 … 1000 rad/s: imaginary spectrum
/// (|Re λ|/|λ| ≤ 1e-12), translational pairs split ∝ Ω_c (doubling Ω_c doubles the split, to
/// 1 %), planet modes keep multiplicity N − 3.
#[test]
fn p8_rotating_carrier_splits_translational_pairs_linearly() {
    let mut spec = load_sharing_case(4, 1e8, 0.0);
    spec.member[0].role = RoleSpec::Free;
    spec.member[2].role =
        RoleSpec::Input(EndSpec { shaft_stiffness_u_n_per_m: Some(1e9), ..EndSpec::default() });
    let topo = spec.validate().expect("valid");
    let split = |w: f64| {
        let m = train_modes(&assemble_topology(&topo.at_speed(w))).expect("modes");
        assert!(m.max_real_part_ratio <= 1e-12, "Ω = {w}: {}", m.max_real_part_ratio);
        let t: Vec<f64> = m
            .modes
            .iter()
            .filter(|x| x.class == TrainModeClass::Translational)
            .map(|x| x.frequency_rad_per_s)
            .collect();
        let p = m.modes.iter().filter(|x| x.class == TrainModeClass::Planet).count();
        assert_eq!(p, 3, "Ω = {w}: planet modes keep multiplicity 1 for N = 4");
        t[1] - t[0]
    };
    for w in [1.0, 10.0, 100.0, 1000.0] {
        let _ = split(w);
    }
    let (s1, s2, s4) = (split(1.0), split(2.0), split(4.0));
    assert!((s2 / s1 - 2.0).abs() < 0.01 && (s4 / s2 - 2.0).abs() < 0.01, "{s1} {s2} {s4}");
}

/// P9: the unanchored preset at Ω_c ≠ 0 after the §5.3 reduction has no real eigenvalue pair.
#[test]
fn p9_unanchored_train_after_reduction_is_purely_oscillatory() {
    for n in [3, 5] {
        let mut spec = preset("lin-parker-1999");
        spec.planet_set[0].count = Some(n);
        spec.operating.input_speed_rpm = 1000.0;
        let m = train_modes(&system(&spec)).expect("modes");
        assert_eq!(m.rigid_body, 1);
        assert!(m.max_real_part_ratio <= 1e-12, "N = {n}: {}", m.max_real_part_ratio);
        assert_eq!(m.modes.len(), 3 * (n as usize + 3));
    }
}

/// P10: demo-30-30-90, T_s = 100 N·m: reactions T_r = 300, T_c = −400 N·m, Σ T = 0, also with a
/// 10 µm pin-hole error (geometrically consistent radii make the balance exact, 1e-12 relative).
#[test]
fn p10_torque_balance_of_the_demo_train() {
    for e in [0.0, 10.0] {
        let mut spec = preset("demo-30-30-90");
        spec.operating.input_speed_rpm = 0.0; // static balance: no centripetal term
        spec.planet_set[0].pin_errors_um = vec![PinErrorSpec { planet: 1, tangential: e, radial: 0.0 }];
        let r = run(&spec);
        let q = &r.steady.solution.mean.displacements;
        let s = &r.system;
        let t = &r.topology;
        let reaction = |name: &str| {
            let j = t.members.iter().position(|m| m.name == name).expect("member");
            let m = &t.members[j];
            let b = s.bodies.iter().find(|b| b.name == name).expect("body");
            let k = m.reference.expect("reference").stiffness_n_per_m;
            -m.r_ref_m * k * q[b.dofs[0].expect("u")]
        };
        let (tr, tc) = (reaction("ring"), reaction("carrier"));
        assert!((tr - 300.0).abs() < 1e-10 && (tc + 400.0).abs() < 1e-10, "{tr} {tc}");
        assert!((100.0 + tr + tc).abs() < 1e-12 * 400.0);
    }
}

/// P11: static mesh forces do not depend on the carrier-shaft stiffness (1e7, 1e9, 1e11 N/m).
#[test]
fn p11_reference_stiffness_independence() {
    let forces = |k: f64| {
        let mut spec = load_sharing_case(4, 1e8, 10.0);
        spec.member[2].role =
            RoleSpec::Output(EndSpec { shaft_stiffness_u_n_per_m: Some(k), ..EndSpec::default() });
        run(&spec).steady.solution.mean.mesh_forces_n
    };
    let base = forces(1e9);
    let fbar = 645.9948;
    for k in [1e7, 1e11] {
        assert!(close(&forces(k), &base, 1e-12 * fbar * 1e2), "k = {k}");
    }
}

/// P12, P13, P16: the §7.4 table (sun group = ring group), and the floating-member results:
/// N = 3 shares equally, N = 4 follows the closed form 1 ∓ κe/(4F̄).
#[test]
fn p12_p13_p16_pin_hole_load_sharing_table() {
    let table: [(u32, f64, &[f64]); 7] = [
        (3, 1e8, &[0.879362, 1.060319, 1.060319]),
        (3, 1e7, &[0.944074, 1.027963, 1.027963]),
        (3, 1e6, &[0.991212, 1.004394, 1.004394]),
        (3, 0.0, &[1.0, 1.0, 1.0]),
        (4, 1e8, &[0.711863, 1.189851, 0.908434, 1.189851]),
        (4, 0.0, &[0.810149, 1.189851, 0.810149, 1.189851]),
        (5, 1e8, &[0.537376, 1.281562, 0.949750, 0.949750, 1.281562]),
    ];
    for (n, ks, expected) in table {
        let groups = lsc(&load_sharing_case(n, ks, 10.0));
        for g in &groups {
            assert!(close(g, expected, 1e-6), "N = {n}, k_s = {ks}: {g:?}");
        }
        assert!(close(&groups[0], &groups[1], 1e-12), "P16: sun group = ring group");
    }
    // closed form (§7.2), floating sun, N = 4: κ = k c k_pt / (k_pt + 2 k c²)
    let c = 24.6_f64.to_radians().cos();
    let kappa = 5e8 * c * 1e8 / (1e8 + 2.0 * 5e8 * c * c);
    assert!((kappa - 4.905719e7).abs() < 50.0, "{kappa}");
    let fbar = 100.0 / (4.0 * 0.0387);
    let x = kappa * 10e-6 / (4.0 * fbar);
    let g = &lsc(&load_sharing_case(4, 0.0, 10.0))[0];
    assert!(close(g, &[1.0 - x, 1.0 + x, 1.0 - x, 1.0 + x], 1e-12), "{g:?}");
    // N = 3 with a floating sun is statically determinate: exactly equal shares
    assert!(close(&lsc(&load_sharing_case(3, 0.0, 10.0))[0], &[1.0; 3], 1e-12));
}

/// P14: a radial pin-hole error with α_s = α_r changes no mesh force (1e-12), any N, any support.
#[test]
fn p14_radial_pin_errors_are_absorbed() {
    for (n, ks) in [(3, 1e8), (4, 1e8), (4, 0.0)] {
        let mut spec = load_sharing_case(n, ks, 0.0);
        spec.planet_set[0].pin_errors_um = vec![PinErrorSpec { planet: 1, tangential: 0.0, radial: 10.0 }];
        for g in lsc(&spec) {
            assert!(g.iter().all(|v| (v - 1.0).abs() <= 1e-12), "N = {n}: {g:?}");
        }
    }
}

/// P15: equal tangential errors on all pins change nothing (1e-12 F̄); a +10 µm tooth thickness
/// error on planet 1 equals a −5 µm tangential pin error (1e-12) and gives §7.4's numbers.
#[test]
fn p15_absorbed_patterns_and_tooth_thickness() {
    let base = run(&load_sharing_case(4, 1e8, 0.0)).steady.solution.mean.mesh_forces_n;
    let mut all = load_sharing_case(4, 1e8, 0.0);
    all.planet_set[0].pin_errors_um =
        (1..=4).map(|p| PinErrorSpec { planet: p, tangential: 10.0, radial: 0.0 }).collect();
    let shifted = run(&all).steady.solution.mean.mesh_forces_n;
    assert!(close(&base, &shifted, 1e-12 * 645.9948));
    let mut thick = load_sharing_case(4, 1e8, 0.0);
    thick.planet_set[0].planet_errors = vec![PlanetErrorSpec {
        planet: 1,
        tooth_thickness_um: 10.0,
        eccentricity_um: 0.0,
        eccentricity_phase_deg: 0.0,
    }];
    let a = lsc(&thick);
    let b = lsc(&load_sharing_case(4, 1e8, -5.0));
    assert!(close(&a[0], &b[0], 1e-12), "{:?} vs {:?}", a[0], b[0]);
    assert!(close(&a[0], &[1.14406834, 0.90507433, 1.045783, 0.90507433], 1e-6), "{:?}", a[0]);
}

/// P17: unequal spacing without errors (lin-parker stiffnesses, T_s = 100 N·m).
#[test]
fn p17_unequal_spacing() {
    let cases: [(&[f64], f64, &[f64]); 4] = [
        (&[0.0, 117.0, 240.0], 1e8, &[0.979197, 1.000359, 1.020444]),
        (&[0.0, 117.0, 240.0], 0.0, &[0.969299, 1.000914, 1.029787]),
        (&[0.0, 93.0, 180.0, 270.0], 1e8, &[1.019651, 1.000122, 0.980857, 0.999370]),
        (&[0.0, 93.0, 180.0, 270.0], 0.0, &[1.026520, 1.000342, 0.974166, 0.998972]),
    ];
    for (angles, ks, expected) in cases {
        let mut spec = load_sharing_case(3, ks, 0.0);
        spec.planet_set[0].count = None;
        spec.planet_set[0].angles_deg = Some(angles.to_vec());
        let g = &lsc(&spec)[0];
        assert!(close(g, expected, 1e-6), "{angles:?}, k_s = {ks}: {g:?}");
    }
}

/// P18: moving the error to planet 2 permutes the LSC cyclically; listing the members in another
/// order changes nothing but the DOF order.
#[test]
fn p18_relabelling_and_reordering() {
    let mut spec = load_sharing_case(4, 1e8, 0.0);
    spec.planet_set[0].pin_errors_um = vec![PinErrorSpec { planet: 2, tangential: 10.0, radial: 0.0 }];
    assert!(close(&lsc(&spec)[0], &[1.189851, 0.711863, 1.189851, 0.908434], 1e-6));
    let base = load_sharing_case(4, 1e8, 10.0);
    let mut reordered = base.clone();
    reordered.member.reverse();
    assert!(close(&lsc(&base)[0], &lsc(&reordered)[0], 1e-12));
}

/// P19: helical simple planets (20°, static, with z): the axial mesh forces on each planet cancel,
/// planet z = 0 (1e-15 m), and the mean mesh force is F̄ = T_s / (N r_bs c_b).
#[test]
fn p19_helical_simple_planets_carry_no_net_axial_force() {
    let mut spec = preset("demo-30-30-90");
    spec.planar = false;
    for m in &mut spec.member {
        m.helix_angle_deg = m.teeth.map(|_| 20.0);
        m.support.axial_n_per_m = 1e8;
    }
    spec.planet_set[0].bearing.axial_n_per_m = 1e8;
    spec.member[2].pin_radius_mm = Some(90.0 / 20.0_f64.to_radians().cos());
    let r = run(&spec);
    let q = &r.steady.solution.mean.displacements;
    for b in r.system.bodies.iter().filter(|b| b.name.starts_with("p_")) {
        assert!(q[b.dofs[3].expect("z")].abs() <= 1e-15, "{}: z = {:e}", b.name, q[b.dofs[3].expect("z")]);
    }
    for (g, st) in r.steady.sharing.stages.iter().zip(&r.system.stages) {
        assert!(g.mean_force_n.iter().all(|f| (f - st.nominal_force_n).abs() <= 1e-9 * f), "{}", g.name);
    }
}

/// P23: carrier speed, static in the carrier frame (centripetal softening): max LSC 1.060293 /
/// 1.057683 (N = 3) and 1.189840 / 1.188733 (N = 4) at Ω_c = 100 / 1000 rad/s; the centrifugal
/// load does not change them.
#[test]
fn p23_carrier_speed_effect_on_static_load_sharing() {
    for (n, expected) in [(3, [1.060293, 1.057683]), (4, [1.189840, 1.188733])] {
        for (w, lsc_expected) in [100.0, 1000.0].into_iter().zip(expected) {
            for centrifugal in [true, false] {
                let mut spec = load_sharing_case(n, 1e8, 10.0);
                spec.operating.centrifugal = centrifugal;
                let topo = spec.validate().expect("valid");
                let ratio = topo.kinematics.member_ratio[2];
                let r = PlanetaryRun::of(topo.at_speed(w / ratio), RunOptions::default()).expect("runs");
                let got = r.steady.sharing.stages[0].lsc;
                assert!((got - lsc_expected).abs() < 1e-6, "N = {n}, Ω_c = {w}: {got}");
            }
        }
    }
}

fn rejected(spec: &TopologySpec) -> (String, String) {
    match spec.validate() {
        Err(ModelError::Invalid { path, expected, .. }) => (path, expected),
        other => panic!("expected a validation error, got {other:?}"),
    }
}

/// P24: 30/30/90 accepts N = 3, 4, 5; rejects N = 6 (overlap, 90.0 < 96.0 mm) and N = 7
/// (assembly); a planet at 118° is rejected; the MODEL.md star passes the compound rule.
#[test]
fn p24_assembly_and_overlap_validation() {
    for n in [3, 4, 5] {
        let mut s = preset("demo-30-30-90");
        s.planet_set[0].count = Some(n);
        s.validate().expect("accepted");
    }
    let mut s = preset("demo-30-30-90");
    s.planet_set[0].count = Some(6);
    let (path, expected) = rejected(&s);
    assert_eq!(path, "planet_set[0].count");
    assert!(expected.contains("90.0 mm") && expected.contains("96.0 mm"), "{expected}");
    s.planet_set[0].count = Some(7);
    let (path, expected) = rejected(&s);
    assert!(path == "planet_set[0].count" && expected.contains("assembly condition"), "{expected}");
    s.planet_set[0].count = None;
    s.planet_set[0].angles_deg = Some(vec![0.0, 118.0, 240.0]);
    assert_eq!(rejected(&s).0, "planet_set[0].angles_deg[1]");
    // MODEL.md star (z_I = 160? see the preset): (z_p2 λ_I z_I − z_p1 λ_S z_S) ψ / 2π ∈ gcd Z
    let train = epicyclic::model::preset("paper").expect("preset").validate().expect("valid");
    let z = |b: &epicyclic::model::BodyModel| i64::from(b.gear.teeth);
    let (zi, zs, z1, z2) =
        (z(&train.ring), z(&train.sun), z(&train.small_stars[0]), z(&train.large_stars[0]));
    for &psi in &train.star_angles_rad {
        assert!(assembly_residual((z1, -zi), (z2, zs), psi) < 1e-9, "star at {psi} rad");
    }
}

/// Checks the validated topology keeps what the file says (used by the tests above).
#[test]
fn presets_validate_with_the_documented_kinematics() {
    let t: Topology = preset("demo-30-30-90").validate().expect("valid");
    let w = t.input_speed_rad_per_s;
    assert!((t.carrier_speed_rad_per_s(0) - w / 4.0).abs() < 1e-12 * w);
    let t = preset("lin-parker-1999").validate().expect("valid");
    assert_eq!(t.kinematics.mobility, 2);
}

/// The planetary presets are shipped as `examples/<name>.toml` and parse to the identical model.
#[test]
fn example_files_equal_their_presets() {
    for (name, _) in epicyclic::model::TOPOLOGY_PRESETS {
        let path = format!("{}/../../examples/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).expect("example file");
        assert_eq!(TopologySpec::from_toml_str(&text).expect("parses"), preset(name), "{path}");
    }
}

/// §7.1 group equality for pins: torsionally free simple planets with α_s = α_r (lin-parker's
/// 24.6° on both meshes) carry a tangential pin force proportional to their mesh force in the
/// static state, so the pin-load LSC of every planet equals its mesh-group LSC (round-off, 1e-12)
/// under a tangential pin error, for N = 3, 4, 5 and a supported or floating sun.
#[test]
fn pin_load_sharing_equals_group_sharing_for_simple_planets() {
    for (n, ks) in [(3, 1e8), (4, 1e8), (4, 0.0), (5, 1e8)] {
        let r = run(&load_sharing_case(n, ks, 10.0));
        let pins = r.pin_loads.as_ref().expect("defined");
        assert_eq!(pins.len(), 1);
        let group = &r.steady.sharing.stages[0].star_max;
        assert!(close(&pins[0].planet_max, group, 1e-12), "N = {n}: {:?} vs {group:?}", pins[0].planet_max);
        assert!(pins[0].mean_force_n.iter().all(|&f| f > 0.0));
    }
}

/// Pin forces balance the carrier (moment equilibrium): with the demo train's geometrically
/// consistent radii, Σ_n F^t_n · a equals the carrier's ideal torque 400 N·m for T_s = 100 N·m,
/// with and without a pin error (1e-10 relative: a static solve of a well-conditioned K).
#[test]
fn pin_forces_carry_the_carrier_torque() {
    for e in [0.0, 10.0] {
        let mut spec = preset("demo-30-30-90");
        spec.operating.input_speed_rpm = 0.0;
        spec.planet_set[0].pin_errors_um = vec![PinErrorSpec { planet: 1, tangential: e, radial: 0.0 }];
        let r = run(&spec);
        let pins = r.pin_loads.as_ref().expect("defined");
        let a = r.topology.planet_sets[0].pin_radius_m[0];
        let torque: f64 = pins[0].mean_force_n.iter().sum::<f64>() * a;
        assert!((torque - 400.0).abs() < 1e-10 * 400.0, "e = {e} µm: {torque}");
    }
}
