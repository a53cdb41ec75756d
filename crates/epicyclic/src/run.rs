//! The user-level entry point: spec → validated train → system → exact periodic steady state →
//! load sharing, in one call.

use crate::analysis::{AnalysisError, LoadSharing};
use crate::assembly::{assemble, AssemblyError, System};
use crate::model::IntegratorKind;
use crate::model::{GearTrain, ModelError, SimulationSettings, TrainSpec};
use crate::solve::{
    simulate, IntegrationError, Method, Observer, PeriodicSolution, RunOutcome, SimConfig, SolveError,
    Trajectory,
};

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
    /// Time integration failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// An output is not finite (the first one named).
    #[error("non-finite result: {0}")]
    NonFinite(String),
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
        let SteadyState { solution, times_s, mesh_forces_n, sharing } = SteadyState::of(&system, options)?;
        Ok(Self { train, system, solution, times_s, mesh_forces_n, sharing })
    }
}

/// The exact periodic steady state of an assembled system, sampled, with its load sharing (the
/// part of a run that does not depend on the train's topology).
#[derive(Debug, Clone)]
pub struct SteadyState {
    /// The periodic solution.
    pub solution: PeriodicSolution,
    /// Sample times over one common period [s].
    pub times_s: Vec<f64>,
    /// Mesh forces at the sample times [N].
    pub mesh_forces_n: Vec<Vec<f64>>,
    /// Load sharing, extrema refined on the continuous solution.
    pub sharing: LoadSharing,
}

impl SteadyState {
    /// Solves and samples `system` (the common period, `options` samples per fastest period).
    pub fn of(system: &System, options: RunOptions) -> Result<Self, Error> {
        Self::sampled(system, options, false)
    }

    /// As [`SteadyState::of`], but a response without harmonics (constant in the carrier frame)
    /// is one sample of the static state instead of a sampled common period.
    pub fn of_constant_if_static(system: &System, options: RunOptions) -> Result<Self, Error> {
        Self::sampled(system, options, true)
    }

    fn sampled(system: &System, options: RunOptions, collapse: bool) -> Result<Self, Error> {
        let solution = PeriodicSolution::solve(system)?;
        if solution.harmonics.is_empty() && (collapse || !solution.period_s.is_finite()) {
            // a train at rest (or turning without excitation): the static state is the answer
            let forces = vec![solution.mean.mesh_forces_n.clone()];
            let sharing = LoadSharing::from_samples(system, &[0.0], &forces)?;
            return Ok(Self { solution, times_s: vec![0.0], mesh_forces_n: forces, sharing });
        }
        let fastest = system.rotors.iter().map(|r| r.ratio().abs()).fold(0.0, f64::max);
        let period_ratio = solution.period_s * fastest * system.drive.speed_rad_per_s / std::f64::consts::TAU;
        let samples =
            ((period_ratio * options.samples_per_fastest_period.max(4) as f64).ceil() as usize).max(16);
        let (times_s, mesh_forces_n) = solution.sample_mesh_forces(1, samples);
        if let Some(what) = crate::validity::first_non_finite_force(system, &times_s, &mesh_forces_n) {
            return Err(Error::NonFinite(what));
        }
        let mut sharing = LoadSharing::from_samples(system, &times_s, &mesh_forces_n)?;
        let dt = solution.period_s / samples as f64;
        sharing.refine(system, dt, |t, out| solution.mesh_forces_into(t, out));
        Ok(Self { solution, times_s, mesh_forces_n, sharing })
    }
}

/// The time-integration request that the model's `[simulation]` settings describe: integrate
/// from 0 to the end of the load-sharing window with the chosen method.
pub fn sim_config(train: &GearTrain) -> SimConfig {
    sim_config_of(&train.simulation)
}

/// [`sim_config`] of validated `[simulation]` settings (either model form).
pub fn sim_config_of(s: &SimulationSettings) -> SimConfig {
    let method = match s.method {
        IntegratorKind::Hht => Method::Hht { dt_s: s.dt_s, alpha: s.hht_alpha },
        IntegratorKind::DormandPrince => {
            Method::DormandPrince { rtol: s.rtol, atol: s.atol, fixed_step_s: None, max_step_s: None }
        }
    };
    SimConfig {
        method,
        t_end_s: s.window_s.1,
        output_dt_s: s.output_dt_s,
        initial: s.initial,
        min_step_s: 1e-12,
    }
}

/// One time-integration run and its load sharing over the window.
#[derive(Debug, Clone)]
pub struct SimulationRun {
    /// The validated model.
    pub train: GearTrain,
    /// The assembled system.
    pub system: System,
    /// The request that was run.
    pub config: SimConfig,
    /// Stop reason and statistics.
    pub outcome: RunOutcome,
    /// Mesh forces from the window start on.
    pub trajectory: Trajectory,
    /// Load sharing over the window (samples with t₀ ≤ t < t₁), or why it is undefined.
    pub sharing: Result<LoadSharing, AnalysisError>,
}

impl SimulationRun {
    /// Integrates `train` with `config`, also feeding every sample to `observer`; the window is
    /// `train.simulation.window_s`.
    pub fn new(train: GearTrain, config: SimConfig, observer: &mut dyn Observer) -> Result<Self, Error> {
        let system = assemble(&train)?;
        let (outcome, trajectory, sharing) =
            integrate_window(&system, &config, train.simulation.window_s, observer)?;
        Ok(Self { train, system, config, outcome, trajectory, sharing })
    }
}

/// Integrates `system` with `config`, keeping the mesh forces from the window start `window_s.0`
/// on (every sample also goes to `observer`), and the load sharing over the window.
pub(crate) fn integrate_window(
    system: &System,
    config: &SimConfig,
    (t0, t1): (f64, f64),
    observer: &mut dyn Observer,
) -> Result<(RunOutcome, Trajectory, Result<LoadSharing, AnalysisError>), Error> {
    let mut trajectory = Trajectory::from_time(t0);
    let outcome = simulate(system, config, &mut (&mut trajectory, observer))?;
    let forces = (&trajectory.times_s, &trajectory.mesh_forces_n);
    if let Some(what) = crate::validity::first_non_finite_force(system, forces.0, forces.1) {
        return Err(Error::NonFinite(what));
    }
    let sharing = window_sharing(system, &trajectory, t1);
    Ok((outcome, trajectory, sharing))
}

/// Load sharing of the samples with t < t₁ (the window's end point is excluded so that means over
/// whole periods of uniform samples are exact).
fn window_sharing(system: &System, trajectory: &Trajectory, t1: f64) -> Result<LoadSharing, AnalysisError> {
    let end =
        trajectory.times_s.iter().position(|&t| t >= t1 * (1.0 - 1e-12)).unwrap_or(trajectory.times_s.len());
    LoadSharing::from_samples(system, &trajectory.times_s[..end], &trajectory.mesh_forces_n[..end])
}
