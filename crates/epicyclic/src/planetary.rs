//! The user tier for general epicyclic trains: topology model → validated [`Topology`] →
//! [`System`] → exact periodic steady state → load sharing per mesh group (PLANETARY.md §4.3,
//! §7).

use crate::analysis::{pin_load_sharing, AnalysisError, LoadSharing, PinLoadSharing};
use crate::assembly::{assemble_topology, AssemblyError, System};
use crate::math::is_positive_definite;
use crate::model::{SimulationSettings, Topology, TopologySpec};
use crate::run::{integrate_window, Error, RunOptions, SteadyState};
use crate::run_tv::{has_time_varying_mesh, PlanetaryTimeVaryingRun, DEFAULT_STEPS_PER_MESH_PERIOD};
use crate::solve::{common_period_s, fastest_mesh_period_s, Observer, RunOutcome, SimConfig, Trajectory};
use crate::SimulationRequest;

/// One exact periodic steady-state run of a topology model.
#[derive(Debug, Clone)]
pub struct PlanetaryRun {
    /// The validated model.
    pub topology: Topology,
    /// The assembled system (carrier-frame terms included).
    pub system: System,
    /// Steady state, samples and load sharing (one stage per mesh group).
    pub steady: SteadyState,
    /// Pin-load sharing per planet set over the same samples (§7.1), or why it is undefined.
    pub pin_loads: Result<Vec<PinLoadSharing>, AnalysisError>,
}

impl PlanetaryRun {
    /// Validates and runs `spec`.
    pub fn new(spec: &TopologySpec, options: RunOptions) -> Result<Self, Error> {
        Self::of(spec.validate()?, options)
    }

    /// Runs a validated topology. Response analyses need an anchored train (§4.4): K_eff must be
    /// positive definite.
    pub fn of(topology: Topology, options: RunOptions) -> Result<Self, Error> {
        let system = assemble_topology(&topology);
        check_anchored(
            &system,
            topology.planet_sets.first().map_or(0.0, |_| topology.carrier_speed_rad_per_s(0)),
        )?;
        let steady = SteadyState::of_constant_if_static(&system, options)?;
        let pin_loads = pin_load_sharing(&system, &steady.solution, &steady.times_s);
        Ok(Self { topology, system, steady, pin_loads })
    }
}

/// One time integration of a topology model (HHT-α or Dormand–Prince on the System, whose
/// operators carry the carrier-frame terms) and its load sharing per mesh group over the window.
#[derive(Debug, Clone)]
pub struct PlanetarySimulationRun {
    /// The validated model.
    pub topology: Topology,
    /// The assembled system (carrier-frame terms included).
    pub system: System,
    /// The `[simulation]` settings as run (window after the request).
    pub settings: SimulationSettings,
    /// The integration that was run.
    pub config: SimConfig,
    /// Stop reason and statistics.
    pub outcome: RunOutcome,
    /// Mesh forces from the window start on.
    pub trajectory: Trajectory,
    /// Load sharing over the window (samples with t₀ ≤ t < t₁), or why it is undefined.
    pub sharing: Result<LoadSharing, AnalysisError>,
}

impl PlanetarySimulationRun {
    /// Validates `spec`, applies `request` to its `[simulation]` settings (the window counts
    /// common periods of the assembled system's rotating frames) and integrates, feeding every
    /// sample to `observer`.
    pub fn new(
        spec: &TopologySpec,
        request: &SimulationRequest,
        observer: &mut dyn Observer,
    ) -> Result<Self, Error> {
        let (topology, system, settings, config) = Self::prepare(spec, request)?;
        Self::of(topology, system, settings, config, observer)
    }

    /// The steps before the integration (for a caller that needs the system first, such as a
    /// writer of the time series): validation, assembly, the settings and the integration the
    /// request describes.
    pub fn prepare(
        spec: &TopologySpec,
        request: &SimulationRequest,
    ) -> Result<(Topology, System, SimulationSettings, SimConfig), Error> {
        let topology = spec.validate()?;
        let system = assemble_topology(&topology);
        let mut settings =
            spec.simulation.settings(common_period_s(&system), fastest_mesh_period_s(&system))?;
        let config = request.configure_settings(&mut settings)?;
        Ok((topology, system, settings, config))
    }

    /// Integrates an assembled topology model with `config` over `settings.window_s`. Like the
    /// exact run, it needs an anchored train (K_eff positive definite).
    pub fn of(
        topology: Topology,
        system: System,
        settings: SimulationSettings,
        config: SimConfig,
        observer: &mut dyn Observer,
    ) -> Result<Self, Error> {
        let carrier = topology.planet_sets.first().map_or(0.0, |_| topology.carrier_speed_rad_per_s(0));
        check_anchored(&system, carrier)?;
        let (outcome, trajectory, sharing) = integrate_window(&system, &config, settings.window_s, observer)?;
        Ok(Self { topology, system, settings, config, outcome, trajectory, sharing })
    }
}

pub(crate) fn check_anchored(system: &System, carrier_speed: f64) -> Result<(), AssemblyError> {
    // a mechanism or a near-singular at-rest K, in words naming members, planets and fields
    crate::diagnose::check_stiffness(system).map_err(|d| AssemblyError::Singular { hint: d.message })?;
    if !is_positive_definite(&system.stiffness) {
        let hint =
            format!("centripetal softening exceeds support stiffness at Ω_c = {carrier_speed:.4} rad/s");
        return Err(AssemblyError::Singular { hint });
    }
    Ok(())
}

/// Carrier speed of the first planet set [rad/s] (0 without a set).
pub(crate) fn carrier_speed(topology: &Topology) -> f64 {
    topology.planet_sets.first().map_or(0.0, |_| topology.carrier_speed_rad_per_s(0))
}

/// The periodic steady state of a topology model by the solver its meshes need (what
/// `epicyclic run` computes): the exact harmonic solution for constant mesh stiffness
/// ([`PlanetaryRun`]), monodromy shooting over the carrier-frame mesh period for a time-varying
/// one ([`PlanetaryTimeVaryingRun`], [`DEFAULT_STEPS_PER_MESH_PERIOD`] steps).
#[derive(Debug, Clone)]
pub enum PlanetaryPeriodic {
    /// Constant stiffness: exact harmonic solution.
    Exact(PlanetaryRun),
    /// Time-varying stiffness, linear laws: shooting.
    TimeVarying(PlanetaryTimeVaryingRun),
}

impl PlanetaryPeriodic {
    /// Validates and runs `spec`.
    pub fn new(spec: &TopologySpec, options: RunOptions) -> Result<Self, Error> {
        Self::of(spec.validate()?, options)
    }

    /// Runs a validated topology with the solver its meshes need; `options` samples the exact
    /// solution (the shooting one is sampled at every step).
    pub fn of(topology: Topology, options: RunOptions) -> Result<Self, Error> {
        if has_time_varying_mesh(&topology) {
            return Ok(Self::TimeVarying(PlanetaryTimeVaryingRun::of(
                topology,
                DEFAULT_STEPS_PER_MESH_PERIOD,
            )?));
        }
        Ok(Self::Exact(PlanetaryRun::of(topology, options)?))
    }

    /// The validated model.
    pub fn topology(&self) -> &Topology {
        match self {
            Self::Exact(r) => &r.topology,
            Self::TimeVarying(r) => &r.topology,
        }
    }

    /// The assembled system.
    pub fn system(&self) -> &System {
        match self {
            Self::Exact(r) => &r.system,
            Self::TimeVarying(r) => &r.system,
        }
    }

    /// Load sharing per mesh group.
    pub fn sharing(&self) -> &LoadSharing {
        match self {
            Self::Exact(r) => &r.steady.sharing,
            Self::TimeVarying(r) => &r.sharing,
        }
    }

    /// Sample times over one common period [s].
    pub fn times_s(&self) -> &[f64] {
        match self {
            Self::Exact(r) => &r.steady.times_s,
            Self::TimeVarying(r) => &r.times_s,
        }
    }

    /// Mesh forces at the sample times [N] (row per sample).
    pub fn mesh_forces_n(&self) -> &[Vec<f64>] {
        match self {
            Self::Exact(r) => &r.steady.mesh_forces_n,
            Self::TimeVarying(r) => &r.mesh_forces_n,
        }
    }

    /// Common period T_c [s].
    pub fn period_s(&self) -> f64 {
        match self {
            Self::Exact(r) => r.steady.solution.period_s,
            Self::TimeVarying(r) => r.solution.period_s,
        }
    }

    /// Pin-load sharing per planet set, or why it is undefined.
    pub fn pin_loads(&self) -> &Result<Vec<PinLoadSharing>, AnalysisError> {
        match self {
            Self::Exact(r) => &r.pin_loads,
            Self::TimeVarying(r) => &r.pin_loads,
        }
    }
}
