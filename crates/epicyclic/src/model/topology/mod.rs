//! General epicyclic trains as data (PLANETARY.md §1): central members (suns, rings, carriers)
//! with roles, planet sets on a carrier with simple or compound planets, planet bearings, supports
//! and mesh groups.
//!
//! [`TopologySpec`] mirrors the model file (`[[member]]`, `[[planet_set]]`, human units); its
//! [`TopologySpec::validate`] gives the [`Topology`] in SI units, which the assembly turns into a
//! [`System`](crate::assembly::System). The two-stage star train of MODEL.md lowers into the same
//! [`Topology`] ([`lower_star`](crate::model::lower_star)): carrier held rigid in all DOFs,
//! compound planets on a coupling, bearings to the held carrier (§1.6, oracle P1).

mod phasing;
mod presets;
mod spec;
mod stiffness;
mod validate;

pub use presets::{topology_preset, TOPOLOGY_PRESETS};
pub use spec::*;
pub use validate::assembly_residual;
pub(crate) use validate::solve_kinematics;

use super::kinematics::Kinematics;
use super::{BodyErrors, SpringDamper, Support};
use crate::mesh::{MeshLaw, StiffnessModel};

/// What a central member is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MemberKind {
    /// External gear (a sun): ι = −1 in the Willis equation.
    ExternalGear,
    /// Internal gear (a ring): ι = +1.
    InternalGear,
    /// Planet carrier: holds the pins, has no teeth.
    Carrier,
}

/// Which DOFs of a held member are eliminated (PLANETARY §5.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Held {
    /// Not held: every DOF kept.
    No,
    /// Rotation u eliminated (rigidly held in torsion), translations kept.
    Rotation,
    /// Every DOF eliminated (a fixed carrier: the member has no DOFs).
    All,
}

/// Kinematic role of a central member (§5.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum RoleKind {
    /// Held to the housing (rigidly or by a torsional spring): Ω = 0.
    Held,
    /// Input member: its nominal speed is the input speed.
    Input,
    /// Output member.
    Output,
    /// No torsional boundary condition.
    Free,
}

/// One validated central member (SI).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Member {
    /// Name from the file (`sun`, `ring`, `carrier`).
    pub name: String,
    /// Kind.
    pub kind: MemberKind,
    /// Tooth count z (None for a carrier or a lumped member without teeth).
    pub teeth: Option<u32>,
    /// Reference radius r_ref [m] of u = r_ref θ: loaded-flank base radius, or pin radius for a
    /// carrier.
    pub r_ref_m: f64,
    /// Loaded-flank base radius r_b [m] (equal to r_ref for a gear; unused for a carrier).
    pub base_radius_m: f64,
    /// Translational mass m [kg].
    pub mass_kg: f64,
    /// Torsional mass m_u = J / r_ref² [kg].
    pub torsional_mass_kg: f64,
    /// Support to the housing.
    pub support: Support,
    /// Kinematic role.
    pub role: RoleKind,
    /// Eliminated DOFs.
    pub held: Held,
    /// External torque on the member T [N·m] (CCW positive), applied as T / r_ref on u.
    pub torque_nm: f64,
    /// Torsional reference spring on u to ground or a shaft at nominal speed (u-units).
    pub reference: Option<SpringDamper>,
    /// Geometric errors of the tooth set (phases in the carrier frame at t = 0).
    pub errors: BodyErrors,
}

/// A planet bearing between a planet step and its pin (§3.3): radial, tangential and axial
/// springs and dampers in the carrier frame.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Bearing {
    /// Radial k_pr [N/m] and c [N·s/m].
    pub radial: SpringDamper,
    /// Tangential k_pt [N/m] and c [N·s/m].
    pub tangential: SpringDamper,
    /// Axial k_pz [N/m] and c [N·s/m].
    pub axial: SpringDamper,
}

/// One planet body of one step (per planet, so that per-planet data may differ).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlanetBody {
    /// Translational mass m [kg].
    pub mass_kg: f64,
    /// Torsional mass m_u = J / r_ref² [kg].
    pub torsional_mass_kg: f64,
    /// Geometric errors of this planet's tooth set (attached to the planet body).
    pub errors: BodyErrors,
    /// Bearing to the pin.
    pub bearing: Bearing,
    /// Torsional spring to ground on u (non-physical; the star's `PaperCompat`) [N/m].
    pub reference_n_per_m: f64,
}

/// One mesh of a planet step with a central gear: one mesh group (stage).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StepMesh {
    /// Index of the central gear in [`Topology::members`].
    pub gear: usize,
    /// Mean mesh stiffness k [N/m].
    pub stiffness_n_per_m: f64,
    /// Mesh damping c [N·s/m].
    pub damping_ns_per_m: f64,
    /// Operating transverse pressure angle α of the loaded flank [rad].
    pub pressure_angle_rad: f64,
    /// cos β_b of the loaded flank.
    pub cos_base_helix: f64,
    /// sin β_b of the loaded flank.
    pub sin_base_helix: f64,
    /// Axial sign χ = ±1 of this mesh (B10).
    pub axial_sign: f64,
    /// Direct error offset of each planet's mesh along the normal [m].
    pub extra_error_m: Vec<f64>,
    /// Force law.
    pub law: MeshLaw,
    /// Stiffness model and the data it needs.
    pub stiffness_model: StiffnessModel,
    /// Loaded-flank transverse contact ratio ε_α (time-varying stiffness only).
    pub contact_ratio: f64,
    /// Transverse base pitch [m] (time-varying stiffness only).
    pub base_pitch_m: f64,
    /// Face width [m] (time-varying stiffness only).
    pub face_width_m: f64,
    /// Base helix angle [rad] (time-varying stiffness only).
    pub base_helix_rad: f64,
    /// Mesh phase offset τ₀ [cycles].
    pub phase_offset: f64,
}

/// One planet step (a tooth set of the planets of a set).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlanetStep {
    /// Step name (`p`, `p1`, `p2`); bodies are named `{name}_{n}`.
    pub name: String,
    /// Tooth count (None for a lumped step).
    pub teeth: Option<u32>,
    /// Loaded-flank base radius r_b [m]; also r_ref of the step's body.
    pub base_radius_m: f64,
    /// Tip radius r_a [m] (for the overlap check; None for lumped data).
    pub tip_radius_m: Option<f64>,
    /// One body per planet n = 1..N.
    pub planets: Vec<PlanetBody>,
    /// Meshes of this step, one mesh group each.
    pub meshes: Vec<StepMesh>,
}

/// How the steps of a compound planet are joined.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Joint {
    /// One step: a simple planet.
    Simple,
    /// Two steps on two bodies joined by a torsional coupling on θ_b − θ_a referred to the base
    /// radius of step `reference` (MODEL.md §4.4).
    Coupling {
        /// Stiffness and damping in u-units of the reference step.
        spring: SpringDamper,
        /// Index of the reference step.
        reference: usize,
    },
}

/// A validated planet set.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlanetSet {
    /// Index of its carrier in [`Topology::members`].
    pub carrier: usize,
    /// Planet angles ψ_n [rad], CCW from the carrier frame's +x axis.
    pub angles_rad: Vec<f64>,
    /// Pin radius a_n of each planet [m].
    pub pin_radius_m: Vec<f64>,
    /// Steps in file order.
    pub steps: Vec<PlanetStep>,
    /// Compound joint.
    pub joint: Joint,
    /// Pin-hole errors (radial outward, tangential CCW) of each planet [m] (carrier-attached).
    pub pin_errors_m: Vec<(f64, f64)>,
}

/// The validated general epicyclic train (SI).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Topology {
    /// Central members in file order (bodies 1..).
    pub members: Vec<Member>,
    /// Planet sets.
    pub planet_sets: Vec<PlanetSet>,
    /// Axial DOF z present on every body (false: planar (u, x, y)).
    pub axial: bool,
    /// Sign σ of the projected (vector) errors (MODEL.md §5.2).
    pub error_sign: f64,
    /// Include the constant centrifugal load on the planets (§4.1).
    pub centrifugal: bool,
    /// Speed of the reference member (the input, or the carrier when no member is an input)
    /// [rad/s].
    pub input_speed_rad_per_s: f64,
    /// STEP ramp of the input speed [s].
    pub speed_ramp_s: Option<f64>,
    /// STEP ramp of the torques [s].
    pub torque_ramp_s: Option<f64>,
    /// Willis speeds, ideal torques and load senses.
    pub kinematics: Kinematics,
    /// Non-fatal findings.
    pub warnings: Vec<String>,
}

impl Topology {
    /// The carrier speed Ω_c of planet set `s` [rad/s].
    pub fn carrier_speed_rad_per_s(&self, s: usize) -> f64 {
        self.kinematics.member_ratio[self.planet_sets[s].carrier] * self.input_speed_rad_per_s
    }

    /// Load sense ς of the mesh group of central gear `gear` (§3.2): the sign of its ideal
    /// torque, +1 when it carries none.
    pub fn load_sense(&self, gear: usize) -> f64 {
        if self.kinematics.ideal_torque_nm[gear] < 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// Spin s_h = sgn(Ω_h − Ω_c) of member `member` relative to the carrier of planet set `s`
    /// per unit reference speed (§9.1); +1 when it does not turn relative to the carrier.
    pub fn relative_spin(&self, member: usize, s: usize) -> f64 {
        let r = &self.kinematics.member_ratio;
        if r[member] - r[self.planet_sets[s].carrier] < 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// The same train with the reference member turning at `speed` [rad/s] (for speed maps).
    pub fn at_speed(&self, speed_rad_per_s: f64) -> Self {
        Self { input_speed_rad_per_s: speed_rad_per_s, ..self.clone() }
    }
}
