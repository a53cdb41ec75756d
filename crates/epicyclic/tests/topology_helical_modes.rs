//! P5 (PLANETARY.md §8.1, §11): modal classes with the axial DOF z, helical lumped meshes
//! (β_b = 20°) and distinct axial stiffnesses (sun 2e8, ring 3e8, carrier 4e8, planet bearings
//! 1.5e8 N/m, so that no accidental degeneracy joins classes), N = 3..7: 10 simple
//! rotational–axial modes (the rigid-body mode among them), 7 translational pairs, 4 planet
//! frequencies × (N − 3); total 4(N + 3).

use epicyclic::assembly::assemble_topology;
use epicyclic::modal::{train_modes, TrainModeClass};
use epicyclic::model::topology_preset;

/// Counts are exact; the classes come from shares that are either O(1) or round-off (the 1e-7
/// rule of §8.1) and frequency groups within 1e-8 relative.
#[test]
fn p5_helical_classes_with_the_axial_dof() {
    for n in 3..=7u32 {
        let mut spec = topology_preset("lin-parker-1999").expect("preset").expect("spec");
        spec.planar = false;
        for (m, k) in spec.member.iter_mut().zip([2e8, 3e8, 4e8]) {
            m.support.axial_n_per_m = k;
        }
        let set = &mut spec.planet_set[0];
        set.count = Some(n);
        set.bearing.axial_n_per_m = 1.5e8;
        for mesh in &mut set.steps[0].meshes {
            mesh.base_helix_angle_deg = Some(20.0);
        }
        let system = assemble_topology(&spec.validate().expect("valid"));
        assert_eq!(system.dof_count(), 4 * (n as usize + 3), "N = {n}: DOFs");
        let m = train_modes(&system).expect("modes");
        let count = |c: TrainModeClass| m.modes.iter().filter(|x| x.class == c).count();
        let simple =
            |c: TrainModeClass| m.modes.iter().filter(|x| x.class == c && x.multiplicity == 1).count();
        let rotational = simple(TrainModeClass::RigidBody) + simple(TrainModeClass::Rotational);
        let pairs = m
            .modes
            .iter()
            .filter(|x| x.class == TrainModeClass::Translational && x.multiplicity == 2)
            .count()
            / 2;
        let planet: Vec<&_> = m.modes.iter().filter(|x| x.class == TrainModeClass::Planet).collect();
        assert_eq!(rotational, 10, "N = {n}: rotational–axial");
        assert_eq!(
            count(TrainModeClass::Rotational) + count(TrainModeClass::RigidBody),
            10,
            "N = {n}: all simple"
        );
        assert_eq!(pairs, 7, "N = {n}: translational pairs");
        assert_eq!(count(TrainModeClass::Translational), 14, "N = {n}: every translational mode paired");
        assert_eq!(planet.len(), 4 * (n as usize - 3), "N = {n}: planet modes");
        assert!(planet.iter().all(|x| x.multiplicity == n as usize - 3), "N = {n}: multiplicity N − 3");
        assert_eq!(count(TrainModeClass::Mixed), 0, "N = {n}: no mixed modes");
        assert_eq!(m.modes.len(), 4 * (n as usize + 3), "N = {n}: total");
    }
}

/// Control for P5: the 20° lumped meshes do reach the mesh vectors, with axial entries
/// ±χ sin β_b on the central gear and the planet (|g_z| sums to 2 sin 20°, to round-off), and
/// an angle of 90° is rejected.
#[test]
fn helical_lumped_meshes_have_axial_entries() {
    let mut spec = topology_preset("lin-parker-1999").expect("preset").expect("spec");
    spec.planar = false;
    for mesh in &mut spec.planet_set[0].steps[0].meshes {
        mesh.base_helix_angle_deg = Some(20.0);
    }
    let system = assemble_topology(&spec.validate().expect("valid"));
    let z_dofs: Vec<usize> = system.bodies.iter().filter_map(|b| b.dofs[3]).collect();
    for mesh in &system.meshes {
        let z: f64 = mesh.g.entries.iter().filter(|(i, _)| z_dofs.contains(i)).map(|e| e.1.abs()).sum();
        assert!((z - 2.0 * 20_f64.to_radians().sin()).abs() < 1e-15, "{}: Σ|g_z| = {z}", mesh.name);
    }
    spec.planet_set[0].steps[0].meshes[0].base_helix_angle_deg = Some(90.0);
    assert!(spec.validate().is_err(), "90° is rejected");
}
