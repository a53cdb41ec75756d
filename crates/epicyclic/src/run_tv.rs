//! The user-level periodic run of a linear model with time-varying mesh stiffness (the
//! `realistic-tv` preset): spec → train → system → [`TimeVaryingPeriodic`] → load sharing over one
//! common period, sampled at every Newmark step.

use crate::analysis::LoadSharing;
use crate::assembly::{assemble, System};
use crate::model::{GearTrain, TrainSpec};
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
