//! P20 (geometry part): the §9.3 prototype values, the lattice algorithm against the closed form,
//! the contact ratios against the mesh geometry of `gear::mesh`, and the §9.2/§9.4 rules.

use super::*;
use crate::gear::{Flank, Gear, MeshGeometry, MeshKind, ToothForm};

fn standard(teeth: [u32; 3]) -> SunRingGeometry {
    SunRingGeometry::standard(&StandardTeeth {
        teeth,
        transverse_module_m: 3e-3,
        pressure_angle_rad: 20_f64.to_radians(),
        addendum_m: 3e-3,
    })
}

/// Distance on the unit circle of cycles (0.999… and 0 are neighbours).
fn cyclic(a: f64, b: f64) -> f64 {
    let d = cycle_fraction(a - b);
    d.min(1.0 - d)
}

/// §9.3 prints six decimals (mm and cycles) for the first set, four for the opposite spin: each
/// comparison allows half a unit of the last printed digit.
#[test]
fn demo_30_30_90_matches_the_prototype_values() {
    let g = standard([30, 30, 90]);
    let mm = 1e3;
    assert!((g.sun.base_pitch_m(30) * mm - 8.856394).abs() < 5e-7);
    let (a_s, a_r) = g.approach_lengths_m(1.0);
    assert!((a_s * mm - 7.322085).abs() < 5e-7, "A_s = {}", a_s * mm);
    assert!((a_r * mm - 9.690943).abs() < 5e-7, "A_r = {}", a_r * mm);
    assert!((g.sun.contact_ratio(30) - 1.653514).abs() < 5e-7);
    assert!((g.ring.contact_ratio(30) - 1.920988).abs() < 5e-7);
    assert!((g.standard_phase(1.0) - 0.767474).abs() < 5e-7, "γ = {}", g.standard_phase(1.0));
    assert!((standard([29, 31, 91]).standard_phase(1.0) - 0.262422).abs() < 5e-7);
    assert!((g.standard_phase(-1.0) - 0.5000).abs() < 5e-5);
    assert!((standard([29, 31, 91]).standard_phase(-1.0) - 0.0074).abs() < 5e-5);
}

/// The lattice algorithm and the closed form are two derivations of the same phase for standard
/// teeth; they agree for every load sense and spin (drive d = −ς sgn θ̇_q) to round-off of
/// fractions of numbers of order z (1e-12 cycles).
#[test]
fn lattice_algorithm_equals_the_closed_form_for_standard_teeth() {
    let mut checked = 0;
    for zs in [12, 17, 24, 29, 30, 41] {
        for zq in [13, 18, 21, 30, 31, 40] {
            let g = standard([zs, zq, zs + 2 * zq]);
            for sense in [1.0, -1.0] {
                for spin in [1.0, -1.0] {
                    let lattice = g.lattice_phase(sense, spin);
                    let closed = g.standard_phase(-sense * spin);
                    assert!(cyclic(lattice, closed) < 1e-12, "{zs}/{zq}: {lattice} vs {closed}");
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 144);
    // the prototype value itself through the lattice (sun CCW relative to the carrier, ς = +1:
    // the planet turns CW)
    assert!((standard([30, 30, 90]).lattice_phase(1.0, -1.0) - 0.767474).abs() < 5e-7);
}

/// ε_α of both meshes equals that of `gear::MeshGeometry` (an independent implementation of
/// MODEL.md §2.5) to round-off (1e-12).
#[test]
fn contact_ratios_match_the_mesh_geometry() {
    let form = ToothForm {
        normal_module_m: 3e-3,
        helix_angle_rad: 0.0,
        drive_pressure_angle_rad: 20_f64.to_radians(),
        coast_pressure_angle_rad: 20_f64.to_radians(),
        addendum_coeff: 1.0,
        dedendum_coeff: 1.25,
    };
    for teeth in [[30, 30, 90], [29, 31, 91], [17, 23, 63]] {
        let g = standard(teeth);
        let gear = |z: u32, internal| Gear { teeth: z, internal, form };
        let (s, q, r) = (gear(teeth[0], false), gear(teeth[1], false), gear(teeth[2], true));
        let a = MeshGeometry::standard_centre_distance_m(MeshKind::External, &s, &q);
        let sun = MeshGeometry::new(MeshKind::External, s, q, a, 0.05).expect("mesh");
        let ring = MeshGeometry::new(MeshKind::Internal, r, q, a, 0.05).expect("mesh");
        let eps = |m: &MeshGeometry| m.flank(Flank::Drive).transverse_contact_ratio;
        assert!((g.sun.contact_ratio(teeth[1]) - eps(&sun)).abs() < 1e-12);
        assert!((g.ring.contact_ratio(teeth[1]) - eps(&ring)).abs() < 1e-12);
    }
}

/// §9.2: sun offsets frac(−s_s z_s (n−1)/N); in-phase iff z_s/N is an integer, sequential steps
/// frac(z_s/N). Exact rationals, compared to 1e-12.
#[test]
fn planet_offsets_and_meshing_kind() {
    assert_eq!(meshing(30, 5), Meshing::InPhase);
    assert_eq!(meshing(30, 4), Meshing::Sequential { step: 0.5 });
    assert_eq!(meshing(29, 4), Meshing::Sequential { step: 0.25 });
    for (z, n) in [(30u32, 4u32), (29, 4), (29, 5), (30, 5)] {
        for i in 0..n {
            let psi = TAU * f64::from(i) / f64::from(n);
            for spin in [1.0, -1.0] {
                let expected = cycle_fraction(-spin * f64::from(z * i) / f64::from(n));
                assert!(cyclic(mesh_offset(spin, z, psi, 0.0), expected) < 1e-12);
            }
        }
    }
}

/// The §9.4 table from the closed-form rule (the assembled-vector version is tested in
/// `tests/topology_phasing.rs`).
#[test]
fn selection_rule_table() {
    use ExcitedClass::*;
    let table = [
        (30, 4, [Planet, Rotational, Planet, Rotational, Planet]),
        (29, 4, [Translational, Planet, Translational, Rotational, Translational]),
        (29, 5, [Translational, Planet, Planet, Translational, Rotational]),
        (30, 5, [Rotational; 5]),
    ];
    for (z, n, row) in table {
        for (l, expected) in (1..=5).zip(row) {
            assert_eq!(selection_rule(l, z, n), expected, "z = {z}, N = {n}, l = {l}");
        }
    }
}
