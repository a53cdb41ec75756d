//! The topology model file (PLANETARY.md §1.2), human units at the edge (mm, µm, deg, r/min).
//! Every table rejects unknown keys; every field can be reached by `--set`, array entries
//! included (`planet_set[0].count=4`, `member[2].support.radial_n_per_m=0`).

use super::MemberKind;
use crate::mesh::StiffnessModel;
use serde::{Deserialize, Serialize};

/// A general epicyclic train: central members and planet sets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TopologySpec {
    /// Planar model: DOFs (u, x, y) per body. Otherwise (u, x, y, z).
    #[serde(default)]
    pub planar: bool,
    /// Speed and global switches.
    #[serde(default)]
    pub operating: TopologyOperatingSpec,
    /// Central members (suns, rings, carriers), in body order.
    pub member: Vec<MemberSpec>,
    /// Planet sets.
    pub planet_set: Vec<PlanetSetSpec>,
    /// Time-integration settings (`simulate`, time-integration sweeps), as in the star form; the
    /// window counts common periods of the train's rotating frames.
    #[serde(default)]
    pub simulation: crate::model::SimulationSpec,
}

/// Speed and global switches of a topology model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TopologyOperatingSpec {
    /// Speed of the input member, or of the carrier when no member is an input [r/min].
    pub input_speed_rpm: f64,
    /// Sign σ of the projected (vector) errors: +1 (interference positive) or −1.
    pub error_sign: i32,
    /// Constant centrifugal load m Ω_c² a on every planet (§4.1).
    pub centrifugal: bool,
}

impl Default for TopologyOperatingSpec {
    fn default() -> Self {
        Self { input_speed_rpm: 0.0, error_sign: 1, centrifugal: true }
    }
}

/// Isotropic support of a central member to the housing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SupportSpec {
    /// Radial stiffness on x and y [N/m] (0 = floating).
    pub radial_n_per_m: f64,
    /// Axial stiffness on z [N/m].
    pub axial_n_per_m: f64,
    /// Radial damping [N·s/m].
    pub radial_ns_per_m: f64,
    /// Axial damping [N·s/m].
    pub axial_ns_per_m: f64,
}

/// Torsional end condition of an input or output member.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct EndSpec {
    /// Applied torque, CCW positive [N·m].
    pub torque_n_m: Option<f64>,
    /// Shaft to a drive or load at nominal speed [N/m in u-units].
    pub shaft_stiffness_u_n_per_m: Option<f64>,
    /// Shaft damping [N·s/m in u-units].
    pub shaft_damping_u_ns_per_m: f64,
}

/// How a member is held.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct HeldSpec {
    /// Torsional spring to the housing [N/m in u-units]; omitted means held rigidly (u
    /// eliminated).
    pub torsional_stiffness_u_n_per_m: Option<f64>,
    /// Torsional damping [N·s/m in u-units].
    pub torsional_damping_u_ns_per_m: f64,
    /// Hold every DOF (a fixed carrier: the member has no DOFs).
    pub all_dofs: bool,
}

/// Role of a central member (§5.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum RoleSpec {
    /// No torsional boundary condition.
    #[default]
    Free,
    /// Held to the housing.
    Held(HeldSpec),
    /// Input: a torque or a shaft to a drive.
    Input(EndSpec),
    /// Output: a shaft to a load or a torque.
    Output(EndSpec),
}

/// Geometric errors of a gear body (§6.2), attached to the body.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct GearErrorsSpec {
    /// Eccentricity [µm].
    pub eccentricity_um: f64,
    /// Eccentricity phase [deg] in the carrier frame at t = 0.
    pub eccentricity_phase_deg: f64,
    /// Bearing runout [µm].
    pub runout_um: f64,
    /// Runout phase [deg].
    pub runout_phase_deg: f64,
    /// Seat (installation) error, fixed to the housing [µm].
    pub installation_um: f64,
    /// Installation phase [deg].
    pub installation_phase_deg: f64,
    /// Constant base pitch error [µm], positive = interference.
    pub base_pitch_um: f64,
    /// Constant profile error [µm], positive = interference.
    pub profile_um: f64,
}

/// One central member.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MemberSpec {
    /// Unique name.
    pub name: String,
    /// `external_gear`, `internal_gear` or `carrier`.
    pub kind: MemberKind,
    /// Tooth count (gears with tooth data).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub teeth: Option<u32>,
    /// Normal module [mm] (gears with tooth data).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub module_mm: Option<f64>,
    /// Normal pressure angle of the rack [deg] (gears with tooth data).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_angle_deg: Option<f64>,
    /// Helix angle [deg] (gears with tooth data; 0 = spur).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub helix_angle_deg: Option<f64>,
    /// Base radius [mm] of a lumped gear (no tooth data).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_radius_mm: Option<f64>,
    /// Pin-circle radius of a carrier [mm].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pin_radius_mm: Option<f64>,
    /// Mass [kg].
    pub mass_kg: f64,
    /// Torsional mass J / r_ref² [kg].
    pub torsional_mass_kg: f64,
    /// Support to the housing.
    #[serde(default)]
    pub support: SupportSpec,
    /// Role.
    #[serde(default)]
    pub role: RoleSpec,
    /// Errors of the tooth set.
    #[serde(default)]
    pub errors: GearErrorsSpec,
}

/// One mesh of a planet step with a central gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    /// Name of the central gear.
    pub gear: String,
    /// Mean mesh stiffness [N/m].
    pub stiffness_n_per_m: f64,
    /// Mesh damping [N·s/m].
    #[serde(default)]
    pub damping_ns_per_m: f64,
    /// Operating transverse pressure angle [deg] of a lumped mesh (computed from tooth data
    /// otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_angle_deg: Option<f64>,
    /// Base helix angle β_b [deg] of a lumped mesh (0 = spur; computed from tooth data
    /// otherwise). The hand of the step gives the axial sign.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_helix_angle_deg: Option<f64>,
    /// Shape of the mesh stiffness k(τ)/k̄ (MODEL.md §6.3–§6.4): `Constant` (the default),
    /// `Rectangular` or `ContactLine`; a time-varying shape needs tooth data. Omitted while
    /// constant.
    #[serde(default, skip_serializing_if = "is_constant")]
    pub stiffness_model: StiffnessModel,
    /// Face width b [mm] (the `ContactLine` model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face_width_mm: Option<f64>,
    /// Mesh phase offset τ_h0 of the group [cycles] (PLANETARY.md §9.1). The ring mesh of a
    /// simple planet with tooth data takes its phase from the geometry (§9.3) and keeps 0 here.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub mesh_phase_offset: f64,
}

fn is_constant(m: &StiffnessModel) -> bool {
    *m == StiffnessModel::Constant
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// Planet bearing (planet step ↔ pin), in the carrier frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct BearingSpec {
    /// Radial stiffness [N/m].
    pub radial_n_per_m: f64,
    /// Tangential stiffness [N/m].
    pub tangential_n_per_m: f64,
    /// Axial stiffness [N/m].
    pub axial_n_per_m: f64,
    /// Radial damping [N·s/m].
    pub radial_ns_per_m: f64,
    /// Tangential damping [N·s/m].
    pub tangential_ns_per_m: f64,
    /// Axial damping [N·s/m].
    pub axial_ns_per_m: f64,
}

/// Hand of a helical planet step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Hand {
    /// Right hand (h = +1).
    #[default]
    Right,
    /// Left hand (h = −1).
    Left,
}

/// One step of the planets of a set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// Step name; bodies are `{name}_{n}`.
    pub name: String,
    /// Tooth count (tooth data from the meshed central gears).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub teeth: Option<u32>,
    /// Base radius [mm] of a lumped step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_radius_mm: Option<f64>,
    /// Mass [kg].
    pub mass_kg: f64,
    /// Torsional mass J / r_b² [kg].
    pub torsional_mass_kg: f64,
    /// Helix hand.
    #[serde(default)]
    pub hand: Hand,
    /// Meshes with central gears.
    pub meshes: Vec<MeshSpec>,
}

/// A pin-hole position error of one planet (carrier-attached, §6.2 item 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinErrorSpec {
    /// Planet number n (1-based).
    pub planet: u32,
    /// Tangential component, CCW positive [µm].
    #[serde(default)]
    pub tangential: f64,
    /// Radial component, outward positive [µm].
    #[serde(default)]
    pub radial: f64,
}

/// Errors of one planet's tooth sets.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanetErrorSpec {
    /// Planet number n (1-based).
    pub planet: u32,
    /// Tooth thickness error Δs [µm], + = thicker (B8): a constant interference ½Δs cos α on
    /// both meshes of every step.
    #[serde(default)]
    pub tooth_thickness_um: f64,
    /// Eccentricity of every step [µm] (attached to the planet body).
    #[serde(default)]
    pub eccentricity_um: f64,
    /// Eccentricity phase [deg] in the carrier frame at t = 0.
    #[serde(default)]
    pub eccentricity_phase_deg: f64,
}

/// Joint of a two-step (compound) planet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum CompoundSpec {
    /// Two bodies joined by a torsional coupling.
    Coupling {
        /// Stiffness in u-units of the reference step [N/m].
        stiffness_u_n_per_m: f64,
        /// Damping [N·s/m].
        #[serde(default)]
        damping_u_ns_per_m: f64,
        /// Name of the reference step (its base radius is r_K).
        reference: String,
    },
}

/// A set of identical planets on one carrier.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanetSetSpec {
    /// Name of the carrier member.
    pub carrier: String,
    /// Number of equally spaced planets (or give `angles_deg`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<u32>,
    /// Planet angles ψ_n [deg], CCW from the carrier frame's +x axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angles_deg: Option<Vec<f64>>,
    /// Steps: one (simple planet) or two (compound).
    pub steps: Vec<StepSpec>,
    /// Joint of a compound planet.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compound: Option<CompoundSpec>,
    /// Bearing of every planet step to its pin.
    #[serde(default)]
    pub bearing: BearingSpec,
    /// Pin-hole position errors.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pin_errors_um: Vec<PinErrorSpec>,
    /// Per-planet tooth errors.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub planet_errors: Vec<PlanetErrorSpec>,
}

impl TopologySpec {
    /// Parses a topology model file; unknown keys are errors.
    pub fn from_toml_str(text: &str) -> Result<Self, crate::model::ModelError> {
        toml::from_str(text).map_err(|e| {
            // a member given two roles: say so plainly instead of serde's "wanted exactly 1 element"
            toml::from_str::<toml::Table>(text)
                .ok()
                .and_then(|t| role_conflict(&t))
                .unwrap_or_else(|| crate::model::ModelError::Parse(e.to_string()))
        })
    }

    /// Writes the model as TOML.
    pub fn to_toml_string(&self) -> Result<String, crate::model::ModelError> {
        toml::to_string(self).map_err(|e| crate::model::ModelError::Parse(e.to_string()))
    }

    /// Returns a copy with the field at dotted `path` set to `value` (TOML syntax), re-read by
    /// the strict parser.
    pub fn with_override(&self, path: &str, value: &str) -> Result<Self, crate::model::ModelError> {
        crate::model::overrides::override_serde_checked(self, path, value, role_conflict)
    }

    /// Applies `PATH=VALUE` assignments in order.
    pub fn with_assignments<S: AsRef<str>>(
        &self,
        assignments: &[S],
    ) -> Result<Self, crate::model::ModelError> {
        assignments.iter().try_fold(self.clone(), |spec, a| {
            let (path, value) = crate::model::overrides::split_assignment(a.as_ref())?;
            spec.with_override(path, value)
        })
    }
}

/// The first `[[member]]` of a model tree whose `role` names more than one role (`held` and
/// `input`, say): a member is free, held, input or output, one of them. The error names the field
/// `member[i].role`, the roles given and the member.
fn role_conflict(root: &toml::Table) -> Option<crate::model::ModelError> {
    let members = root.get("member")?.as_array()?;
    members.iter().enumerate().find_map(|(i, m)| {
        let roles = m.get("role")?.as_table()?;
        if roles.len() < 2 {
            return None;
        }
        let given: Vec<&str> = roles.keys().map(String::as_str).collect();
        let name = m.get("name").and_then(toml::Value::as_str).unwrap_or("?");
        Some(crate::model::ModelError::Invalid {
            path: format!("member[{i}].role"),
            value: given.join(" and "),
            expected: format!(
                "member `{name}` is given {} roles: a member is held or input (or output, or free), not both",
                given.len()
            ),
        })
    })
}
