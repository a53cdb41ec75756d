//! Planetary presets (PLANETARY.md §10) as [`TopologySpec`] data; each is also shipped as
//! `examples/<name>.toml` (a test checks they are identical).

use super::*;
use crate::model::ModelError;

/// Names and one-line descriptions of the planetary presets.
pub const TOPOLOGY_PRESETS: &[(&str, &str)] = &[
    (
        "lin-parker-1999",
        "Lin & Parker (1999) lumped single-stage spur planetary, planar, N = 3, ring held by a torsional spring, one rigid-body mode",
    ),
    (
        "demo-30-30-90",
        "30/30/90-tooth spur planetary (m = 3 mm, 20°), sun torque 100 N·m in, ring held, carrier output shaft",
    ),
];

fn member(name: &str, kind: MemberKind, mass_kg: f64, mu: f64, support: f64) -> MemberSpec {
    MemberSpec {
        name: name.into(),
        kind,
        teeth: None,
        module_mm: None,
        pressure_angle_deg: None,
        helix_angle_deg: None,
        base_radius_mm: None,
        pin_radius_mm: None,
        mass_kg,
        torsional_mass_kg: mu,
        support: SupportSpec { radial_n_per_m: support, ..SupportSpec::default() },
        role: RoleSpec::Free,
        errors: GearErrorsSpec::default(),
    }
}

fn mesh(gear: &str, pressure_angle_deg: Option<f64>) -> MeshSpec {
    MeshSpec {
        gear: gear.into(),
        stiffness_n_per_m: 5e8,
        damping_ns_per_m: 0.0,
        pressure_angle_deg,
        base_helix_angle_deg: None,
        stiffness_model: StiffnessModel::Constant,
        face_width_mm: None,
        mesh_phase_offset: 0.0,
    }
}

/// §10.1: the published example's physical parameters (base diameters 77.4 / 275.0 / 100.3 mm,
/// carrier 2 × 88.4 mm), α = 24.6°, k = 5e8 N/m, bearings 1e8 N/m, ring torsion 1e9 N/m.
fn lin_parker() -> TopologySpec {
    let lumped = |mut m: MemberSpec, rb: f64| {
        m.base_radius_mm = Some(rb);
        m
    };
    let mut ring = lumped(member("ring", MemberKind::InternalGear, 2.35, 3.00, 1e8), 137.5);
    ring.role = RoleSpec::Held(HeldSpec { torsional_stiffness_u_n_per_m: Some(1e9), ..HeldSpec::default() });
    let mut carrier = member("carrier", MemberKind::Carrier, 5.43, 6.29, 1e8);
    carrier.pin_radius_mm = Some(88.4);
    TopologySpec {
        planar: true,
        operating: TopologyOperatingSpec::default(),
        member: vec![lumped(member("sun", MemberKind::ExternalGear, 0.4, 0.39, 1e8), 38.7), ring, carrier],
        planet_set: vec![PlanetSetSpec {
            carrier: "carrier".into(),
            count: Some(3),
            angles_deg: None,
            steps: vec![StepSpec {
                name: "p".into(),
                teeth: None,
                base_radius_mm: Some(50.15),
                mass_kg: 0.66,
                torsional_mass_kg: 0.61,
                hand: Hand::Right,
                meshes: vec![mesh("sun", Some(24.6)), mesh("ring", Some(24.6))],
            }],
            compound: None,
            bearing: BearingSpec { radial_n_per_m: 1e8, tangential_n_per_m: 1e8, ..BearingSpec::default() },
            pin_errors_um: Vec::new(),
            planet_errors: Vec::new(),
        }],
        simulation: crate::model::SimulationSpec::default(),
    }
}

/// §10.2: 30/30/90 teeth, m = 3 mm, 20°, spur, lin-parker masses and stiffnesses; sun torque
/// input 100 N·m at 1000 r/min, ring held by 1e9 N/m, carrier output shaft 1e9 N/m
/// (references = μ = 2).
fn demo() -> TopologySpec {
    let mut spec = lin_parker();
    let teeth = |m: &mut MemberSpec, z: u32| {
        m.base_radius_mm = None;
        m.teeth = Some(z);
        m.module_mm = Some(3.0);
        m.pressure_angle_deg = Some(20.0);
    };
    teeth(&mut spec.member[0], 30);
    teeth(&mut spec.member[1], 90);
    spec.member[0].role = RoleSpec::Input(EndSpec { torque_n_m: Some(100.0), ..EndSpec::default() });
    spec.member[2].pin_radius_mm = Some(90.0);
    spec.member[2].role =
        RoleSpec::Output(EndSpec { shaft_stiffness_u_n_per_m: Some(1e9), ..EndSpec::default() });
    spec.operating.input_speed_rpm = 1000.0;
    let step = &mut spec.planet_set[0].steps[0];
    step.base_radius_mm = None;
    step.teeth = Some(30);
    step.meshes = vec![mesh("sun", None), mesh("ring", None)];
    spec
}

/// The planetary preset `name`, if it is one.
pub fn topology_preset(name: &str) -> Option<Result<TopologySpec, ModelError>> {
    match name {
        "lin-parker-1999" => Some(Ok(lin_parker())),
        "demo-30-30-90" => Some(Ok(demo())),
        _ => None,
    }
}
