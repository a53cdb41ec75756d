//! P20 (PLANETARY.md §9, §11) through the assembled systems: the mesh-cycle variables of §9.1
//! give MODEL.md §6.2's star offsets with Θ_c = 0, the sun–ring phase γ_rs of §9.3 holds for every
//! planet at every time, in-phase and sequential meshing (§9.2) show in the stiffness factors,
//! and the §9.4 selection table follows from the assembled mesh vectors.

use epicyclic::assembly::{assemble, assemble_topology, System};
use epicyclic::gear::phasing::{mesh_offset, selection_rule, ExcitedClass};
use epicyclic::mesh::StiffnessModel;
use epicyclic::modal::mesh_harmonic_selection;
use epicyclic::model::{lower_star, preset, topology_preset, ModelError, TopologySpec};
use epicyclic::solve::TimeVaryingPeriodic;
use std::f64::consts::TAU;

fn demo(teeth: [u32; 3], planets: u32) -> TopologySpec {
    let mut spec = topology_preset("demo-30-30-90").expect("preset").expect("spec");
    spec.member[0].teeth = Some(teeth[0]);
    spec.member[1].teeth = Some(teeth[2]);
    spec.planet_set[0].steps[0].teeth = Some(teeth[1]);
    spec.planet_set[0].count = Some(planets);
    spec
}

fn system(spec: &TopologySpec) -> System {
    assemble_topology(&spec.validate().expect("valid"))
}

/// Distance on the circle of cycles.
fn cyclic(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(1.0);
    d.min(1.0 - d)
}

/// τ of mesh m at time t, as the solvers evaluate it.
fn tau(s: &System, m: usize, t: f64) -> f64 {
    let v = &s.meshes[m].variation;
    v.tau(s.rotor_angle_rad(v.rotor, t))
}

/// MODEL.md §6.2 prints the default star's offsets as exact thirds: stage 1 (ring) 0, 2/3, 1/3,
/// stage 2 (sun) 0, 1/3, 2/3. Both assemblies (star and lowered topology, Θ_c = 0) and §9.1's
/// formula give them to round-off of z φ / 2π (1e-12 cycles).
#[test]
fn p20_section_9_1_with_a_held_carrier_gives_the_star_offsets() {
    let train = preset("paper").expect("preset").validate().expect("valid");
    let star = assemble(&train).expect("assembles");
    let topo = assemble_topology(&lower_star(&train));
    let printed = [[0.0, 2.0 / 3.0, 1.0 / 3.0], [0.0, 1.0 / 3.0, 2.0 / 3.0]];
    for (k, stage) in star.stages.iter().enumerate() {
        for (i, &m) in stage.meshes.iter().enumerate() {
            let v = &star.meshes[m].variation;
            let (spin, teeth) = (v.teeth_factor.signum(), v.teeth_factor.abs() as u32);
            let formula = mesh_offset(spin, teeth, v.star_angle_rad, 0.0);
            assert!(cyclic(tau(&star, m, 0.0), printed[k][i]) < 1e-12, "star stage {k} star {i}");
            assert!(cyclic(tau(&topo, m, 0.0), printed[k][i]) < 1e-12, "topology stage {k} star {i}");
            assert!(cyclic(formula, printed[k][i]) < 1e-12, "§9.1 stage {k} star {i}");
        }
    }
}

/// τ_rn − τ_sn = γ_rs for every planet and at every time (§9.2: the assembly condition makes it
/// one constant), with γ_rs the §9.3 prototype values: 0.767474 (30/30/90) and 0.262422
/// (29/31/91) for the sun turning CCW relative to the carrier with ς = +1, 0.5000 and 0.0074 with
/// the opposite drive (sun torque reversed: ς = −1). Six (four) printed decimals: half a unit.
#[test]
fn p20_sun_ring_phase_holds_for_every_planet_and_time() {
    let cases = [([30, 30, 90], 1.0, 0.767474, 5e-7), ([29, 31, 91], 1.0, 0.262422, 5e-7)];
    let reversed = [([30, 30, 90], -1.0, 0.5, 5e-5), ([29, 31, 91], -1.0, 0.0074, 5e-5)];
    for (teeth, torque_sign, gamma, tol) in cases.into_iter().chain(reversed) {
        for planets in [3, 4, 5] {
            let mut spec = demo(teeth, planets);
            if torque_sign < 0.0 {
                spec = spec.with_override("member[0].role.input.torque_n_m", "-100.0").expect("set");
            }
            spec.planet_set[0].steps[0].meshes[0].mesh_phase_offset = 0.3;
            let s = system(&spec);
            let (sun, ring) = (&s.stages[0].meshes, &s.stages[1].meshes);
            let period = TAU / s.rotor_speed_rad_per_s(s.meshes[sun[0]].variation.rotor, 0.0).abs() / 30.0;
            for t in [0.0, 0.37 * period, 5.3 * period] {
                for (&ms, &mr) in sun.iter().zip(ring) {
                    let d = (tau(&s, mr, t) - tau(&s, ms, t)).rem_euclid(1.0);
                    assert!(cyclic(d, gamma) < tol, "{teeth:?} N = {planets}: γ = {d}, expected {gamma}");
                }
            }
            assert!(cyclic(tau(&s, sun[0], 0.0), 0.3) < 1e-12, "the sun offset τ_s0 is kept");
        }
    }
}

/// Planets away from ψ = 0 (three planets at 30°, 150°, 270°, allowed by 120 ψ/360° ∈ ℤ): γ_rs
/// is a property of the geometry, not of where planet 1 sits (same tolerance as above).
#[test]
fn p20_sun_ring_phase_does_not_depend_on_where_planet_one_sits() {
    let mut spec = demo([30, 30, 90], 3);
    spec.planet_set[0].count = None;
    spec.planet_set[0].angles_deg = Some(vec![30.0, 150.0, 270.0]);
    let s = system(&spec);
    for (&ms, &mr) in s.stages[0].meshes.iter().zip(&s.stages[1].meshes) {
        assert!(cyclic(tau(&s, mr, 0.0) - tau(&s, ms, 0.0), 0.767474) < 5e-7);
    }
}

fn rectangular(mut spec: TopologySpec) -> TopologySpec {
    for m in &mut spec.planet_set[0].steps[0].meshes {
        m.stiffness_model = StiffnessModel::Rectangular;
    }
    spec
}

/// §9.2 in the stiffness the solvers read: 30 sun teeth with N = 5 mesh in phase (all sun-mesh
/// factors equal at every time); with N = 4 sequentially, by frac(30/4) = 1/2 cycle, so planets 1
/// and 3 (2 and 4) are equal and planet 2 is planet 1 half a mesh period later. Factors are
/// exact step values (n/ε), compared exactly away from the switching instants.
#[test]
fn p20_in_phase_and_sequential_meshing_in_the_stiffness_factors() {
    let s5 = system(&rectangular(demo([30, 30, 90], 5)));
    let s4 = system(&rectangular(demo([30, 30, 90], 4)));
    let rotor = s4.meshes[0].variation.rotor;
    let tm = TAU / (30.0 * s4.rotor_speed_rad_per_s(rotor, 0.0).abs());
    let mut varied = false;
    for j in 0..40 {
        let t = (j as f64 + 0.123) * tm / 40.0;
        let f5: Vec<f64> = s5.stages[0].meshes.iter().map(|&m| s5.stiffness_factor(m, t)).collect();
        assert!(f5.iter().all(|&f| f == f5[0]), "N = 5 in phase at t = {t}: {f5:?}");
        let f4: Vec<f64> = s4.stages[0].meshes.iter().map(|&m| s4.stiffness_factor(m, t)).collect();
        assert_eq!((f4[0], f4[1]), (f4[2], f4[3]), "N = 4 at t = {t}");
        assert_eq!(f4[1], s4.stiffness_factor(s4.stages[0].meshes[0], t + tm / 2.0));
        varied |= f4[0] != f4[1];
    }
    assert!(varied, "the sequential meshes differ somewhere in the cycle");
}

/// With in-phase meshing, identical planets and no errors the train keeps its cyclic symmetry at
/// every instant, so the periodic steady state with time-varying stiffness shares the load
/// exactly: LSC = 1 in both groups. The tolerance (1e-9) is the Newmark shooting's round-off on
/// forces of order F̄ (the time discretisation is the same for every planet).
#[test]
fn in_phase_meshing_with_time_varying_stiffness_shares_the_load_equally() {
    let mut spec = rectangular(demo([30, 30, 90], 5));
    for m in &mut spec.planet_set[0].steps[0].meshes {
        m.damping_ns_per_m = 2000.0;
    }
    // ζ of a few % on the mesh and bearing modes: a bounded response, positive group totals
    spec.planet_set[0].bearing.radial_ns_per_m = 2000.0;
    spec.planet_set[0].bearing.tangential_ns_per_m = 2000.0;
    for m in &mut spec.member {
        m.support.radial_ns_per_m = 2000.0;
    }
    // half a Newmark step: no step falls on a switch of the rectangular wave, where round-off
    // of τ would put identical planets on different sides of the jump
    spec.planet_set[0].steps[0].meshes[0].mesh_phase_offset = 0.5 / 256.0;
    let s = system(&spec);
    let sol = TimeVaryingPeriodic::solve(&s, 256).expect("solves");
    let (times, forces) = sol.sample_mesh_forces(&s, 1);
    let sharing = epicyclic::analysis::LoadSharing::from_samples(&s, &times, &forces).expect("sharing");
    for g in &sharing.stages {
        assert!((g.lsc - 1.0).abs() < 1e-9, "{}: LSC {}", g.name, g.lsc);
    }
    // and the stiffness did vary: the sun-mesh force is not constant over the period
    let f: Vec<f64> = forces.iter().map(|row| row[0]).collect();
    let (lo, hi) = f.iter().fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(hi - lo > 1e-3 * hi.abs(), "force range {lo}..{hi}");
}

/// §9.4's table (prototype) from the central-member content of Σ_n e^{2πilτ_n} g_n of the
/// assembled sun and ring groups, l = 1..5, equal to the closed-form rule k ≡ −l s_s z_s (mod N).
/// The classes come from contents that are either of order 1 or round-off (1e-9 threshold).
#[test]
fn p20_selection_table_from_the_assembled_mesh_vectors() {
    use ExcitedClass::*;
    let table = [
        ([30, 30, 90], 4, [Planet, Rotational, Planet, Rotational, Planet]),
        ([29, 31, 91], 4, [Translational, Planet, Translational, Rotational, Translational]),
        ([29, 31, 91], 5, [Translational, Planet, Planet, Translational, Rotational]),
        ([30, 30, 90], 5, [Rotational; 5]),
    ];
    for (teeth, n, row) in table {
        let s = system(&demo(teeth, n));
        let groups = mesh_harmonic_selection(&s, 5);
        assert_eq!(groups.len(), 2, "sun and ring groups");
        for g in &groups {
            for (h, expected) in g.harmonics.iter().zip(row) {
                assert_eq!(h.class, expected, "{teeth:?} N = {n} {} l = {}", g.group, h.harmonic);
                assert_eq!(h.class, selection_rule(h.harmonic, teeth[0], n));
                let present = h.rotational_share.max(h.translational_share);
                assert!(expected == Planet || present > 0.1, "{present}");
            }
        }
    }
    // lumped meshes have no mesh cycle: no report
    let lumped = topology_preset("lin-parker-1999").expect("preset").expect("spec");
    assert!(mesh_harmonic_selection(&system(&lumped), 5).is_empty());
}

fn field(e: ModelError) -> String {
    match e {
        ModelError::Invalid { path, .. } => path,
        other => format!("{other}"),
    }
}

/// Bad stiffness requests name their field.
#[test]
fn time_varying_stiffness_needs_tooth_data_and_a_free_ring_phase() {
    let mut lumped = topology_preset("lin-parker-1999").expect("preset").expect("spec");
    lumped.planet_set[0].steps[0].meshes[0].stiffness_model = StiffnessModel::Rectangular;
    assert_eq!(
        field(lumped.validate().expect_err("rejected")),
        "planet_set[0].steps[0].meshes[0].stiffness_model"
    );
    let mut line = demo([30, 30, 90], 3);
    line.planet_set[0].steps[0].meshes[1].stiffness_model = StiffnessModel::ContactLine;
    assert_eq!(
        field(line.validate().expect_err("rejected")),
        "planet_set[0].steps[0].meshes[1].face_width_mm"
    );
    line.planet_set[0].steps[0].meshes[1].face_width_mm = Some(40.0);
    assert!(line.validate().is_ok());
    let mut ring = demo([30, 30, 90], 3);
    ring.planet_set[0].steps[0].meshes[1].mesh_phase_offset = 0.25;
    assert_eq!(
        field(ring.validate().expect_err("rejected")),
        "planet_set[0].steps[0].meshes[1].mesh_phase_offset"
    );
}
