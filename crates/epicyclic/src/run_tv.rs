//! The user-level periodic run of a linear model with time-varying mesh stiffness (the
//! `realistic-tv` preset): spec → train → system → [`TimeVaryingPeriodic`] → load sharing over one
//! common period, sampled at every Newmark step.

use crate::analysis::{
    pin_load_sharing_from, tangential_bearing_elements, AnalysisError, LoadSharing, PinLoadSharing,
};
use crate::assembly::{assemble, assemble_topology, System};
use crate::mesh::StiffnessModel;
use crate::model::{GearTrain, Topology, TopologySpec, TrainSpec};
use crate::solve::TimeVaryingPeriodic;
use crate::Error;

/// Default Newmark steps per mesh period (Δt ≈ 1.1e-5 s for the default train). The forces
/// converge as O(Δt²); the stage LSC, a maximum sampled at the steps at a kink of k(τ), as O(Δt):
/// from 1024 to 2048 steps it moves by 8.8e-6 (stage 2 of `realistic-tv`).
pub const DEFAULT_STEPS_PER_MESH_PERIOD: usize = 2048;

/// One periodic steady-state run with time-varying stiffness and its load sharing.
#[derive(Debug, Clone)]
pub struct TimeVaryingRun {
    /// The validated model.
    pub train: GearTrain,
    /// The assembled system.
    pub system: System,
    /// The periodic solution.
    pub solution: TimeVaryingPeriodic,
    /// Sample times over one common period [s] (every step).
    pub times_s: Vec<f64>,
    /// Mesh forces at the sample times [N].
    pub mesh_forces_n: Vec<Vec<f64>>,
    /// Load sharing over one common period.
    pub sharing: LoadSharing,
}

impl TimeVaryingRun {
    /// Runs `spec` with `steps` Newmark steps per mesh period.
    pub fn new(spec: &TrainSpec, steps: usize) -> Result<Self, Error> {
        let train = spec.validate()?;
        let system = assemble(&train)?;
        let solution = TimeVaryingPeriodic::solve(&system, steps)?;
        let (times_s, mesh_forces_n) = solution.sample_mesh_forces(&system, 1);
        let sharing = LoadSharing::from_samples(&system, &times_s, &mesh_forces_n)?;
        Ok(Self { train, system, solution, times_s, mesh_forces_n, sharing })
    }
}

/// One periodic steady-state run of a topology model (PLANETARY.md) with time-varying mesh
/// stiffness and linear laws: the same monodromy shooting as [`TimeVaryingRun`] on the System,
/// whose operators carry the rotating carrier's frame terms (K − Ω²K_Ω, C + ΩG, the centrifugal
/// load) and whose rotors turn relative to the carrier, so the mesh period is the carrier-frame
/// one, T_m = 2π / (z_h |Ω_h − Ω_c|) (§6.3, §9.1). Load sharing per mesh group over one common
/// period, sampled at every Newmark step, and the pin loads of §7.1 from the recorded tangential
/// bearing deflections.
#[derive(Debug, Clone)]
pub struct PlanetaryTimeVaryingRun {
    /// The validated model.
    pub topology: Topology,
    /// The assembled system (carrier-frame terms included).
    pub system: System,
    /// The periodic solution (tangential planet bearings observed).
    pub solution: TimeVaryingPeriodic,
    /// Sample times over one common period [s] (every step).
    pub times_s: Vec<f64>,
    /// Mesh forces at the sample times [N].
    pub mesh_forces_n: Vec<Vec<f64>>,
    /// Load sharing per mesh group over one common period.
    pub sharing: LoadSharing,
    /// Pin-load sharing per planet set over the same samples (§7.1), or why it is undefined.
    pub pin_loads: Result<Vec<PinLoadSharing>, AnalysisError>,
}

impl PlanetaryTimeVaryingRun {
    /// Validates and runs `spec` with `steps` Newmark steps per mesh period.
    pub fn new(spec: &TopologySpec, steps: usize) -> Result<Self, Error> {
        Self::of(spec.validate()?, steps)
    }

    /// Runs a validated topology; like the exact run it needs an anchored train (K_eff positive
    /// definite, PLANETARY §4.4).
    pub fn of(topology: Topology, steps: usize) -> Result<Self, Error> {
        let system = assemble_topology(&topology);
        crate::planetary::check_anchored(&system, crate::planetary::carrier_speed(&topology))?;
        let bearings = tangential_bearing_elements(&system);
        let solution = TimeVaryingPeriodic::solve_observing(&system, steps, &bearings)?;
        let (times_s, mesh_forces_n) = solution.sample_mesh_forces(&system, 1);
        if let Some(what) = crate::validity::first_non_finite_force(&system, &times_s, &mesh_forces_n) {
            return Err(Error::NonFinite(what));
        }
        let sharing = LoadSharing::from_samples(&system, &times_s, &mesh_forces_n)?;
        let pin_loads = pin_load_sharing_from(&system, &times_s, |k, e| {
            solution.element_force_at_step(&system, k, e).unwrap_or(f64::NAN)
        });
        Ok(Self { topology, system, solution, times_s, mesh_forces_n, sharing, pin_loads })
    }
}

/// True when some mesh of `topology` has a time-varying stiffness shape: its periodic steady
/// state is [`PlanetaryTimeVaryingRun`]'s, not the exact harmonic one.
pub fn has_time_varying_mesh(topology: &Topology) -> bool {
    topology
        .planet_sets
        .iter()
        .flat_map(|s| &s.steps)
        .flat_map(|st| &st.meshes)
        .any(|m| m.stiffness_model != StiffnessModel::Constant)
}
