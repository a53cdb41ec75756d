//! O17: the geometry numbers of MODEL.md §2.2–§2.5 and §2.7. The tables print 6–7 significant
//! digits, so each comparison allows half a unit of the last printed digit.

use super::*;

fn form(drive_deg: f64) -> ToothForm {
    ToothForm {
        normal_module_m: 3e-3,
        helix_angle_rad: 12.18_f64.to_radians(),
        drive_pressure_angle_rad: drive_deg.to_radians(),
        coast_pressure_angle_rad: 20_f64.to_radians(),
        addendum_coeff: 1.0,
        dedendum_coeff: 1.25,
    }
}

fn gear(teeth: u32, internal: bool, drive_deg: f64) -> Gear {
    Gear { teeth, internal, form: form(drive_deg) }
}

fn close(actual: f64, expected: f64, half_unit: f64) {
    assert!((actual - expected).abs() <= half_unit, "{actual} vs {expected} (±{half_unit})");
}

#[test]
fn flank_quantities_match_the_printed_table() {
    let f = form(30.0);
    close(f.transverse_pressure_angle_rad(Flank::Drive).to_degrees(), 30.568050, 5e-7);
    close(f.transverse_pressure_angle_rad(Flank::Coast).to_degrees(), 20.422917, 5e-7);
    close(f.base_helix_angle_rad(Flank::Drive).to_degrees(), 10.528067, 5e-7);
    close(f.base_helix_angle_rad(Flank::Coast).to_degrees(), 11.435211, 5e-7);
    close(f.base_helix_angle_rad(Flank::Drive).cos(), 0.98316552, 5e-9);
    close(f.base_helix_angle_rad(Flank::Coast).sin(), 0.19825973, 5e-9);
    close(f.transverse_base_pitch_m(Flank::Drive) * 1e3, 8.301855, 5e-7);
    close(f.transverse_base_pitch_m(Flank::Coast) * 1e3, 9.035758, 5e-7);
    close(f.transverse_module_m() * 1e3, 3.069086, 5e-7);
}

#[test]
fn base_helix_angle_satisfies_the_normal_section_identity() {
    // sin β_b = sin β cos α_n holds for each flank independently.
    let f = form(30.0);
    for flank in [Flank::Drive, Flank::Coast] {
        let lhs = f.base_helix_angle_rad(flank).sin();
        let rhs = f.helix_angle_rad.sin() * f.normal_pressure_angle_rad(flank).cos();
        close(lhs, rhs, 1e-15);
    }
}

#[test]
fn radii_match_the_printed_table() {
    let ring = gear(160, true, 30.0);
    let p1 = gear(40, false, 30.0);
    let p2 = gear(80, false, 30.0);
    close(ring.pitch_radius_m() * 1e3, 245.526909, 5e-7);
    close(p1.pitch_radius_m() * 1e3, 61.381727, 5e-7);
    close(p2.pitch_radius_m() * 1e3, 122.763454, 5e-7);
    close(ring.base_radius_m(Flank::Drive) * 1e3, 211.404990, 5e-7);
    close(ring.base_radius_m(Flank::Coast) * 1e3, 230.093700, 5e-7);
    close(p1.base_radius_m(Flank::Drive) * 1e3, 52.851247, 5e-7);
    close(p1.base_radius_m(Flank::Coast) * 1e3, 57.523425, 5e-7);
    close(p2.base_radius_m(Flank::Drive) * 1e3, 105.702495, 5e-7);
    close(p2.base_radius_m(Flank::Coast) * 1e3, 115.046850, 5e-7);
    close(ring.tip_radius_m() * 1e3, 242.526909, 5e-7);
    close(ring.root_radius_m() * 1e3, 249.276909, 5e-7);
    close(p1.tip_radius_m() * 1e3, 64.381727, 5e-7);
    close(p2.tip_radius_m() * 1e3, 125.763454, 5e-7);
}

#[test]
fn tip_thicknesses_match_the_printed_values() {
    // §2.4 prints them to the micrometre.
    close(gear(40, false, 30.0).tip_thickness_m().unwrap_or(f64::NAN) * 1e3, 1.728, 5e-4);
    close(gear(80, false, 30.0).tip_thickness_m().unwrap_or(f64::NAN) * 1e3, 1.825, 5e-4);
    close(gear(160, true, 30.0).tip_thickness_m().unwrap_or(f64::NAN) * 1e3, 1.991, 5e-4);
}

fn stage_meshes(drive_deg: f64) -> (MeshGeometry, MeshGeometry) {
    let (ring, p1) = (gear(160, true, drive_deg), gear(40, false, drive_deg));
    let (p2, sun) = (gear(80, false, drive_deg), gear(40, false, drive_deg));
    let a = MeshGeometry::standard_centre_distance_m(MeshKind::Internal, &ring, &p1);
    let m1 = MeshGeometry::new(MeshKind::Internal, ring, p1, a, 0.08);
    let m2 = MeshGeometry::new(MeshKind::External, p2, sun, a, 0.08);
    (m1.expect("internal mesh"), m2.expect("external mesh"))
}

#[test]
fn standard_centre_distances_are_coaxial_for_the_default_teeth() {
    let (ring, p1) = (gear(160, true, 30.0), gear(40, false, 30.0));
    let (p2, sun) = (gear(80, false, 30.0), gear(40, false, 30.0));
    let a1 = MeshGeometry::standard_centre_distance_m(MeshKind::Internal, &ring, &p1);
    let a2 = MeshGeometry::standard_centre_distance_m(MeshKind::External, &p2, &sun);
    close(a1 * 1e3, 184.145182, 5e-7);
    close(a1, a2, 1e-12);
}

#[test]
fn working_pressure_angle_equals_transverse_angle_at_standard_centre_distance() {
    let (m1, m2) = stage_meshes(30.0);
    let f = form(30.0);
    for flank in [Flank::Drive, Flank::Coast] {
        let at = f.transverse_pressure_angle_rad(flank);
        close(m1.flank(flank).working_pressure_angle_rad, at, 1e-12);
        close(m2.flank(flank).working_pressure_angle_rad, at, 1e-12);
    }
}

#[test]
fn contact_ratios_match_the_printed_table() {
    let (m1, m2) = stage_meshes(30.0);
    close(m1.drive.transverse_contact_ratio, 1.392132, 5e-7);
    close(m2.drive.transverse_contact_ratio, 1.356296, 5e-7);
    close(m1.coast.transverse_contact_ratio, 1.827773, 5e-7);
    close(m2.coast.transverse_contact_ratio, 1.710773, 5e-7);
    close(m1.overlap_ratio(), 1.790884, 5e-7);
    close(m1.total_contact_ratio(Flank::Drive), 1.392132 + 1.790884, 1e-6);
}

#[test]
fn drive_contact_ratio_sweep_matches_the_printed_table() {
    let table = [
        (20.0, 1.8278, 1.7108),
        (22.0, 1.7015, 1.6128),
        (24.0, 1.5994, 1.5306),
        (26.0, 1.5162, 1.4617),
        (28.0, 1.4480, 1.4041),
        (30.0, 1.3921, 1.3563),
        (32.0, 1.3467, 1.3171),
        (34.0, 1.3103, 1.2856),
    ];
    for (deg, e1, e2) in table {
        let (m1, m2) = stage_meshes(deg);
        close(m1.drive.transverse_contact_ratio, e1, 5e-5);
        close(m2.drive.transverse_contact_ratio, e2, 5e-5);
    }
}

#[test]
fn annulus_masses_match_the_printed_table() {
    let ring = gear(160, true, 30.0);
    let p1 = gear(40, false, 30.0);
    let p2 = gear(80, false, 30.0);
    let rho = 7850.0;
    let ring_outer = ring.root_radius_m() + 5.0 * 3e-3;
    close(ring_outer * 1e3, 264.276909, 5e-7);
    let mi = annulus_mass_properties(rho, ring_outer, ring.pitch_radius_m(), 0.08);
    let m1 = annulus_mass_properties(rho, p1.pitch_radius_m(), 0.4 * p1.pitch_radius_m(), 0.08);
    let m2 = annulus_mass_properties(rho, p2.pitch_radius_m(), 0.4 * p2.pitch_radius_m(), 0.08);
    close(mi.mass_kg, 18.8588, 5e-5);
    close(mi.inertia_kg_m2, 1.227007, 5e-7);
    close(m1.mass_kg, 6.2441, 5e-5);
    close(m1.inertia_kg_m2, 0.013645, 5e-7);
    close(m2.mass_kg, 24.9762, 5e-5);
    close(m2.inertia_kg_m2, 0.218320, 5e-7);
    let rb = |g: &Gear| g.base_radius_m(Flank::Drive);
    close(mi.inertia_kg_m2 / rb(&ring).powi(2), 27.4547, 5e-5);
    close(m1.inertia_kg_m2 / rb(&p1).powi(2), 4.8850, 5e-5);
    close(m2.inertia_kg_m2 / rb(&p2).powi(2), 19.5399, 5e-5);
}
