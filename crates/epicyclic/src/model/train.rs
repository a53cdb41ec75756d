//! The validated model: checked physics in SI units (m, kg, s, N, rad).

use super::AnchorMode;
use crate::gear::{Gear, MassProperties, MeshGeometry};

/// Geometric errors of one body in SI units (§5.1). Vector errors are equivalent translations of
/// the tooth set in the transverse plane; angles are measured CCW from +x in the fixed frame.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BodyErrors {
    /// Manufacturing eccentricity E [m], rotating with the body.
    pub eccentricity_m: f64,
    /// Eccentricity phase γ at t = 0 [rad].
    pub eccentricity_phase_rad: f64,
    /// Bearing runout E_b [m], rotating with the body.
    pub runout_m: f64,
    /// Runout phase γ_b [rad].
    pub runout_phase_rad: f64,
    /// Installation error A [m], fixed in space.
    pub installation_m: f64,
    /// Installation phase η [rad].
    pub installation_phase_rad: f64,
    /// Constant base pitch error e_p [m], positive = interference.
    pub base_pitch_m: f64,
    /// Constant profile error ξ [m], positive = interference.
    pub profile_m: f64,
}

impl BodyErrors {
    /// No geometric error at all (the error-free train whose system gives F̄).
    pub const NONE: Self = Self {
        eccentricity_m: 0.0,
        eccentricity_phase_rad: 0.0,
        runout_m: 0.0,
        runout_phase_rad: 0.0,
        installation_m: 0.0,
        installation_phase_rad: 0.0,
        base_pitch_m: 0.0,
        profile_m: 0.0,
    };
}

/// Bearing support of one body: radial springs on x and y, axial on z, with viscous dampers.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Support {
    /// Radial stiffness K_r [N/m] (0 = floating member).
    pub radial_n_per_m: f64,
    /// Axial stiffness K_z [N/m].
    pub axial_n_per_m: f64,
    /// Radial damping C_r [N·s/m].
    pub radial_ns_per_m: f64,
    /// Axial damping C_z [N·s/m].
    pub axial_ns_per_m: f64,
}

/// A spring–damper pair acting on one generalised coordinate or coordinate combination.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpringDamper {
    /// Stiffness [N/m in u-units].
    pub stiffness_n_per_m: f64,
    /// Damping [N·s/m in u-units].
    pub damping_ns_per_m: f64,
}

/// One rigid gear body of the train.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BodyModel {
    /// Tooth set of the body.
    pub gear: Gear,
    /// Mass and polar moment.
    pub mass: MassProperties,
    /// Drive-flank base radius r_b [m], the length that turns the rotation θ into u = r_b θ.
    pub base_radius_m: f64,
    /// Bearing support.
    pub support: Support,
    /// Geometric errors.
    pub errors: BodyErrors,
}

impl BodyModel {
    /// Torsional equivalent mass m_u = J / r_b² [kg].
    pub fn torsional_mass_kg(&self) -> f64 {
        self.mass.inertia_kg_m2 / self.base_radius_m.powi(2)
    }
}

/// One stage of meshes (stage 1: ring with small stars; stage 2: large stars with the sun).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StageModel {
    /// Geometry of the mesh pair (the same for every star).
    pub mesh: MeshGeometry,
    /// Mean mesh stiffness k [N/m] (the value given, or computed from the geometry).
    pub stiffness_n_per_m: f64,
    /// Where the mean stiffness came from.
    pub stiffness_mean: super::StiffnessMean,
    /// The gear pair as the stiffness models see it (material, bores, rack tip radius).
    pub pair: crate::mesh::potential_energy::GearPair,
    /// Nominal line load F_t/b at the reference circle from the input torque [N/mm] (ISO's load
    /// correction).
    pub line_load_n_per_mm: f64,
    /// ISO reading of the ring's virtual tooth number.
    pub iso_internal_reading: super::InternalReading,
    /// Mesh damping c [N·s/m].
    pub damping_ns_per_m: f64,
    /// Axial sign χ = ±1.
    pub axial_sign: f64,
    /// Direct error offset e^add of each star's mesh along the normal [m].
    pub extra_error_m: Vec<f64>,
    /// Mesh force law (SI parameters).
    pub law: crate::mesh::MeshLaw,
    /// Stiffness model.
    pub stiffness_model: crate::mesh::StiffnessModel,
    /// Mesh phase offset τ₀ [cycles].
    pub phase_offset: f64,
}

/// Validated time-integration settings (SI).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SimulationSettings {
    /// Integrator.
    pub method: super::IntegratorKind,
    /// Analysis window [s].
    pub window_s: (f64, f64),
    /// Whether the window length was given as whole periods.
    pub window_periods: Option<u32>,
    /// Time step [s].
    pub dt_s: f64,
    /// Output interval [s].
    pub output_dt_s: f64,
    /// HHT α.
    pub hht_alpha: f64,
    /// Dormand–Prince relative tolerance.
    pub rtol: f64,
    /// Dormand–Prince absolute tolerance.
    pub atol: f64,
    /// Initial state.
    pub initial: super::InitialState,
}

/// Validated settings of the tooth-contact model (CONTACT.md §10), SI units.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ContactSettings {
    /// Transverse slices n_s per face width.
    pub slices: usize,
    /// Reference-circle arc thinning Δs of every tooth [m].
    pub thinning_m: f64,
    /// Slice weighting.
    pub weighting: super::SliceWeighting,
    /// Whether the coast flanks can come into contact.
    pub coast_contact: bool,
    /// Helix twist signs h of ring, small star, large star and sun (±1).
    pub helix_signs: [f64; 4],
    /// Assembly clocking θ_I⁰ of the ring [rad].
    pub ring_clocking_rad: f64,
    /// Assembly clocking θ_S⁰ of the sun [rad].
    pub sun_clocking_rad: f64,
    /// HHT-α time step [s].
    pub dt_s: f64,
}

/// Torsional shafts and springs to the nominally rotating ground (§4.5).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Shafts {
    /// Sun output shaft (on u_S).
    pub output: SpringDamper,
    /// Ring input shaft (on u_I).
    pub input: SpringDamper,
    /// Star springs to ground (`PaperCompat` only) [N/m].
    pub star_stiffness_n_per_m: f64,
}

/// The validated two-stage star train in SI units.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GearTrain {
    /// Star angles φ_i [rad], CCW from +x.
    pub star_angles_rad: Vec<f64>,
    /// Torsional boundary mode.
    pub anchor: AnchorMode,
    /// Error sign σ = ±1.
    pub error_sign: f64,
    /// Stage 1 (internal) and stage 2 (external).
    pub stages: [StageModel; 2],
    /// Ring (input).
    pub ring: BodyModel,
    /// Sun (output).
    pub sun: BodyModel,
    /// Small stars, in star order.
    pub small_stars: Vec<BodyModel>,
    /// Large stars, in star order.
    pub large_stars: Vec<BodyModel>,
    /// Coupling of each small star to its large star, referred to u_p1.
    pub coupling: SpringDamper,
    /// Shafts and anchors.
    pub shafts: Shafts,
    /// Input torque on the ring T_in [N·m].
    pub input_torque_nm: f64,
    /// Load torque on the sun in `RingAnchored` mode, and T_o in `PaperCompat` [N·m].
    pub load_torque_nm: f64,
    /// Input speed Ω_I [rad/s], CCW.
    pub input_speed_rad_per_s: f64,
    /// STEP ramp of the input speed from zero [s] (None = constant speed).
    pub speed_ramp_s: Option<f64>,
    /// STEP ramp of the applied torques from zero [s] (None = constant).
    pub torque_ramp_s: Option<f64>,
    /// Time-integration settings.
    pub simulation: SimulationSettings,
    /// Settings of the tooth-contact verification model (SI).
    pub contact: ContactSettings,
    /// Non-fatal findings of validation (for example thin tooth tips).
    pub warnings: Vec<String>,
}

impl GearTrain {
    /// Number of stars N.
    pub fn star_count(&self) -> usize {
        self.star_angles_rad.len()
    }

    /// Speed ratio Ω_p / Ω_I of the stars as a fraction (z_I, z_p1).
    pub fn star_speed_ratio(&self) -> (i64, i64) {
        (i64::from(self.ring.gear.teeth), i64::from(self.small_stars[0].gear.teeth))
    }

    /// Speed ratio Ω_S / Ω_I of the sun as a fraction: −z_I z_p2 / (z_p1 z_S).
    pub fn sun_speed_ratio(&self) -> (i64, i64) {
        let z = |b: &BodyModel| i64::from(b.gear.teeth);
        (-z(&self.ring) * z(&self.large_stars[0]), z(&self.small_stars[0]) * z(&self.sun))
    }

    /// True when the model is linear with constant stiffness at constant speed and load, so the
    /// exact periodic solution applies.
    pub fn is_linear_time_invariant(&self) -> bool {
        self.stages
            .iter()
            .all(|s| s.law.is_linear() && s.stiffness_model == crate::mesh::StiffnessModel::Constant)
            && self.speed_ramp_s.is_none()
            && self.torque_ramp_s.is_none()
    }

    /// True when the model is linear with a time-varying (mesh-periodic) stiffness at constant
    /// speed and load: its periodic steady state exists and `TimeVaryingRun` finds it by shooting.
    pub fn is_linear_time_periodic(&self) -> bool {
        !self.is_linear_time_invariant()
            && self.stages.iter().all(|s| s.law.is_linear())
            && self.speed_ramp_s.is_none()
            && self.torque_ramp_s.is_none()
    }

    /// Ideal output torque T_in z_p1 z_S / (z_I z_p2) [N·m].
    pub fn ideal_output_torque_nm(&self) -> f64 {
        let (n, d) = self.sun_speed_ratio();
        self.input_torque_nm * (d as f64) / (n.abs() as f64)
    }
}
