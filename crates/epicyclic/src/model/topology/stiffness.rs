//! Time-varying mesh stiffness of a topology mesh (MODEL.md §6.3–§6.4, PLANETARY.md §9.1): the
//! shape requested in the file and the loaded-flank data it needs (transverse contact ratio,
//! base pitch, face width), from the tooth data through `gear::MeshGeometry`, the same geometry
//! the star form uses.

use super::validate::Rack;
use super::MeshSpec;
use crate::gear::{Flank, Gear, MeshGeometry, MeshKind, ToothForm};
use crate::mesh::StiffnessModel;
use crate::model::{human_number, ModelError};

/// The stiffness shape of one mesh and the data it reads (zeros for the constant model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Shape {
    pub model: StiffnessModel,
    pub contact_ratio: f64,
    pub base_pitch_m: f64,
    pub face_width_m: f64,
    pub phase_offset: f64,
}

/// Tooth data of one mesh: the rack and the tooth counts of the central gear and the planet
/// step, at centre distance `centre_distance_m` (the pin radius).
pub(super) struct ToothMesh {
    pub rack: Option<Rack>,
    pub gear_teeth: Option<u32>,
    pub planet_teeth: Option<u32>,
    pub internal: bool,
    pub centre_distance_m: f64,
}

fn invalid(path: String, value: String, expected: &str) -> ModelError {
    ModelError::Invalid { path, value, expected: expected.into() }
}

/// Resolves the shape of mesh `m` at field path `path` (`planet_set[0].steps[0].meshes[1]`).
pub(super) fn shape(path: &str, m: &MeshSpec, teeth: &ToothMesh) -> Result<Shape, ModelError> {
    let phase_offset = m.mesh_phase_offset;
    if !phase_offset.is_finite() {
        return Err(invalid(
            format!("{path}.mesh_phase_offset"),
            format!("{phase_offset} cycles"),
            "a finite fraction of a mesh cycle",
        ));
    }
    let constant = Shape {
        model: StiffnessModel::Constant,
        contact_ratio: 0.0,
        base_pitch_m: 0.0,
        face_width_m: 0.0,
        phase_offset,
    };
    let model = match m.stiffness_model {
        StiffnessModel::Constant => return Ok(constant),
        StiffnessModel::Rectangular | StiffnessModel::ContactLine => m.stiffness_model,
        _ => {
            return Err(invalid(
                format!("{path}.stiffness_model"),
                "PotentialEnergy".into(),
                "Constant, Rectangular or ContactLine (the potential-energy shape is built for the star form only)",
            ))
        }
    };
    let (Some(rack), Some(zg), Some(zq)) = (teeth.rack, teeth.gear_teeth, teeth.planet_teeth) else {
        return Err(invalid(
            format!("{path}.stiffness_model"),
            format!("{model:?}"),
            "tooth data on the gear and the planet step (a time-varying stiffness needs the contact ratio); lumped meshes take Constant",
        ));
    };
    let face_width_m = match (model, m.face_width_mm) {
        (_, Some(b)) if !(b.is_finite() && b > 0.0) => {
            return Err(invalid(
                format!("{path}.face_width_mm"),
                format!("{} mm", human_number(b)),
                "a finite face width > 0 mm",
            ))
        }
        (_, Some(b)) => b * 1e-3,
        (StiffnessModel::ContactLine, None) => {
            return Err(invalid(
                format!("{path}.face_width_mm"),
                "missing".into(),
                "the face width in mm (the ContactLine model needs it)",
            ))
        }
        _ => 0.0,
    };
    let geometry = mesh_geometry(&rack, (zg, zq), teeth, face_width_m).ok_or_else(|| {
        invalid(
            format!("{path}.gear"),
            format!("centre distance {:.4} mm", teeth.centre_distance_m * 1e3),
            "a centre distance the base circles allow (|cos α_w| ≤ 1)",
        )
    })?;
    let flank = geometry.flank(Flank::Drive);
    Ok(Shape {
        model,
        contact_ratio: flank.transverse_contact_ratio,
        base_pitch_m: flank.transverse_base_pitch_m,
        face_width_m,
        phase_offset,
    })
}

/// The mesh of standard full-depth teeth (h_a* = 1, h_f* = 1.25, symmetric, zero shift).
fn mesh_geometry(
    rack: &Rack,
    (zg, zq): (u32, u32),
    t: &ToothMesh,
    face_width_m: f64,
) -> Option<MeshGeometry> {
    let form = ToothForm {
        normal_module_m: rack.module_m,
        helix_angle_rad: rack.beta,
        drive_pressure_angle_rad: rack.alpha_n,
        coast_pressure_angle_rad: rack.alpha_n,
        addendum_coeff: 1.0,
        dedendum_coeff: 1.25,
    };
    let gear = Gear { teeth: zg, internal: t.internal, form };
    let planet = Gear { teeth: zq, internal: false, form };
    let kind = if t.internal { MeshKind::Internal } else { MeshKind::External };
    MeshGeometry::new(kind, gear, planet, t.centre_distance_m, face_width_m)
}
