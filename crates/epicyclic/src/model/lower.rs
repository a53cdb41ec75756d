//! The MODEL.md star train as a general topology (PLANETARY.md §1.6): ring and sun are central
//! gears, the star axes a carrier held rigidly in every DOF (it has no DOFs), the compound stars
//! one planet set with two steps joined by the torsional coupling referred to r_b,p1, and the star
//! supports planet bearings with k_pr = k_pt = K_p,r to the held carrier.
//!
//! Sign facts of §1.6: the mesh normal here is the force on the planet, so the stage-2 normal is
//! −d₂, and the axial signs map as χ_(p2,S) = −χ₂, χ_(I,p1) = χ₁. The anchor modes become roles
//! (§5.1 table).

use super::kinematics;
use super::topology::*;
use super::{AnchorMode, BodyModel, GearTrain, SpringDamper, StageModel};
use crate::gear::Flank;

fn central(name: &str, kind: MemberKind, b: &BodyModel) -> Member {
    Member {
        name: name.into(),
        kind,
        teeth: Some(b.gear.teeth),
        r_ref_m: b.base_radius_m,
        base_radius_m: b.base_radius_m,
        mass_kg: b.mass.mass_kg,
        torsional_mass_kg: b.torsional_mass_kg(),
        support: b.support,
        role: RoleKind::Free,
        held: Held::No,
        torque_nm: 0.0,
        reference: None,
        errors: b.errors,
    }
}

fn step_mesh(gear: usize, stage: &StageModel, axial_sign: f64) -> StepMesh {
    let flank = stage.mesh.flank(Flank::Drive);
    let (s, c) = flank.base_helix_angle_rad.sin_cos();
    StepMesh {
        gear,
        stiffness_n_per_m: stage.stiffness_n_per_m,
        damping_ns_per_m: stage.damping_ns_per_m,
        pressure_angle_rad: flank.working_pressure_angle_rad,
        cos_base_helix: c,
        sin_base_helix: s,
        axial_sign,
        extra_error_m: stage.extra_error_m.clone(),
        law: stage.law,
        stiffness_model: stage.stiffness_model,
        contact_ratio: flank.transverse_contact_ratio,
        base_pitch_m: flank.transverse_base_pitch_m,
        face_width_m: stage.mesh.face_width_m,
        base_helix_rad: flank.base_helix_angle_rad,
        phase_offset: stage.phase_offset,
    }
}

fn planets(bodies: &[BodyModel], reference_n_per_m: f64) -> Vec<PlanetBody> {
    bodies
        .iter()
        .map(|b| {
            let s = &b.support;
            let radial =
                SpringDamper { stiffness_n_per_m: s.radial_n_per_m, damping_ns_per_m: s.radial_ns_per_m };
            PlanetBody {
                mass_kg: b.mass.mass_kg,
                torsional_mass_kg: b.torsional_mass_kg(),
                errors: b.errors,
                bearing: Bearing {
                    radial,
                    tangential: radial,
                    axial: SpringDamper {
                        stiffness_n_per_m: s.axial_n_per_m,
                        damping_ns_per_m: s.axial_ns_per_m,
                    },
                },
                reference_n_per_m,
            }
        })
        .collect()
}

/// Applies the anchor mode (§5.1 table) to ring (members[0]) and sun (members[1]).
fn roles(train: &GearTrain, members: &mut [Member]) {
    let s = &train.shafts;
    let (ring, rest) = members.split_at_mut(1);
    let (ring, sun) = (&mut ring[0], &mut rest[0]);
    ring.role = RoleKind::Input;
    sun.role = RoleKind::Output;
    match train.anchor {
        AnchorMode::SunAnchored => {
            ring.torque_nm = train.input_torque_nm;
            sun.reference = Some(s.output);
        }
        AnchorMode::RingAnchored => {
            ring.reference = Some(s.input);
            sun.torque_nm = train.load_torque_nm;
        }
        AnchorMode::PaperCompat => {
            ring.torque_nm = train.input_torque_nm;
            sun.torque_nm = train.load_torque_nm;
            ring.reference = Some(SpringDamper { damping_ns_per_m: 0.0, ..s.input });
            sun.reference = Some(SpringDamper { damping_ns_per_m: 0.0, ..s.output });
        }
    }
}

/// Lowers a validated star train into the general topology (identical system, oracle P1).
pub fn lower_star(train: &GearTrain) -> Topology {
    let mut members = vec![
        central("ring", MemberKind::InternalGear, &train.ring),
        central("sun", MemberKind::ExternalGear, &train.sun),
    ];
    roles(train, &mut members);
    let centre_distance = train.stages[0].mesh.centre_distance_m;
    let mut carrier = central("carrier", MemberKind::Carrier, &train.ring);
    (carrier.teeth, carrier.r_ref_m, carrier.role, carrier.held) =
        (None, centre_distance, RoleKind::Held, Held::All);
    (carrier.torque_nm, carrier.reference) = (0.0, None);
    members.push(carrier);
    let star_ref =
        if train.anchor == AnchorMode::PaperCompat { train.shafts.star_stiffness_n_per_m } else { 0.0 };
    let step = |name: &str, bodies: &[BodyModel], mesh: StepMesh| PlanetStep {
        name: name.into(),
        teeth: Some(bodies[0].gear.teeth),
        base_radius_m: bodies[0].base_radius_m,
        tip_radius_m: None,
        planets: planets(bodies, star_ref),
        meshes: vec![mesh],
    };
    let n = train.star_count();
    let set = PlanetSet {
        carrier: 2,
        angles_rad: train.star_angles_rad.clone(),
        pin_radius_m: vec![centre_distance; n],
        steps: vec![
            step("p1", &train.small_stars, step_mesh(0, &train.stages[0], train.stages[0].axial_sign)),
            step("p2", &train.large_stars, step_mesh(1, &train.stages[1], -train.stages[1].axial_sign)),
        ],
        joint: Joint::Coupling { spring: train.coupling, reference: 0 },
        pin_errors_m: vec![(0.0, 0.0); n],
    };
    let kinematics = star_kinematics(&members, &set);
    Topology {
        members,
        planet_sets: vec![set],
        axial: true,
        error_sign: train.error_sign,
        centrifugal: true,
        input_speed_rad_per_s: train.input_speed_rad_per_s,
        speed_ramp_s: train.speed_ramp_s,
        torque_ramp_s: train.torque_ramp_s,
        kinematics,
        warnings: Vec::new(),
    }
}

fn star_kinematics(members: &[Member], set: &PlanetSet) -> kinematics::Kinematics {
    // ring input, carrier held: a validated star train always has unique kinematics
    solve_kinematics(members, std::slice::from_ref(set), 1.0).unwrap_or_else(|_| kinematics::Kinematics {
        member_ratio: vec![0.0; members.len()],
        planet_ratio: vec![0.0],
        rational: None,
        ideal_torque_nm: vec![0.0; members.len()],
        mobility: 0,
    })
}
