//! The user-level entry point: spec → validated train → system → exact periodic steady state →
//! load sharing, in one call.

use crate::analysis::{AnalysisError, LoadSharing};
use crate::assembly::{assemble, AssemblyError, System};
use crate::model::{GearTrain, ModelError, TrainSpec};
use crate::solve::{PeriodicSolution, SolveError};

/// Any error of the pipeline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// Invalid model.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Assembly failed.
    #[error(transparent)]
    Assembly(#[from] AssemblyError),
    /// A solve failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// Load sharing undefined.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

/// Sampling of the steady state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RunOptions {
    /// Samples per period of the fastest excitation (§9 asks for ≥ 200).
    pub samples_per_fastest_period: usize,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self { samples_per_fastest_period: 200 }
    }
}

/// One exact periodic steady-state run and its load sharing.
#[derive(Debug, Clone)]
pub struct PeriodicRun {
    /// The validated model.
    pub train: GearTrain,
    /// The assembled system.
    pub system: System,
    /// The periodic solution.
    pub solution: PeriodicSolution,
    /// Sample times over one common period [s].
    pub times_s: Vec<f64>,
    /// Mesh forces at the sample times [N] (row per sample, column per mesh).
    pub mesh_forces_n: Vec<Vec<f64>>,
    /// Load sharing over one common period, extrema refined on the continuous solution.
    pub sharing: LoadSharing,
}

impl PeriodicRun {
    /// Runs `spec` with default sampling.
    pub fn new(spec: &TrainSpec) -> Result<Self, Error> {
        Self::with_options(spec, RunOptions::default())
    }

    /// Runs `spec` with the given sampling.
    pub fn with_options(spec: &TrainSpec, options: RunOptions) -> Result<Self, Error> {
        let train = spec.validate()?;
        let system = assemble(&train)?;
        let solution = PeriodicSolution::solve(&system)?;
        let fastest = system.rotors.iter().map(|r| r.ratio().abs()).fold(0.0, f64::max);
        let period_ratio = solution.period_s * fastest * system.input_speed_rad_per_s / std::f64::consts::TAU;
        let samples =
            ((period_ratio * options.samples_per_fastest_period.max(4) as f64).ceil() as usize).max(16);
        let (times_s, mesh_forces_n) = solution.sample_mesh_forces(1, samples);
        let mut sharing = LoadSharing::from_samples(&system, &times_s, &mesh_forces_n)?;
        let dt = solution.period_s / samples as f64;
        sharing.refine(&system, dt, |t, out| solution.mesh_forces_into(t, out));
        Ok(Self { train, system, solution, times_s, mesh_forces_n, sharing })
    }
}
