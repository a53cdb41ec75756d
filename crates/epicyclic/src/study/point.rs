//! Solving one point: the method, the load-sharing result, the row.

use super::StudyError;
use crate::analysis::LoadSharing;
use crate::model::{Document, GearTrain, SimulationSettings, TrainSpec};
use crate::solve::{Method, NullObserver, SimConfig};
use crate::{
    sim_config, sim_config_of, Error, PeriodicRun, PlanetaryPeriodic, PlanetarySimulationRun, RunOptions,
    SimulationRun,
};
use serde::Serialize;

/// How every point of a study is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum SweepMethod {
    /// Exact periodic steady state ([`PeriodicRun`]); linear time-invariant models only.
    #[serde(rename = "exact")]
    Exact,
    /// HHT-α time integration with the model's step and α ([`SimulationRun`]).
    #[serde(rename = "hht")]
    Hht,
    /// Dormand–Prince 5(4) with the model's tolerances ([`SimulationRun`]).
    #[serde(rename = "dopri5")]
    DormandPrince,
}

impl SweepMethod {
    /// Every method.
    pub const ALL: [SweepMethod; 3] = [SweepMethod::Exact, SweepMethod::Hht, SweepMethod::DormandPrince];

    /// The name used on the command line and in tables: `exact`, `hht`, `dopri5`.
    pub fn name(self) -> &'static str {
        match self {
            SweepMethod::Exact => "exact",
            SweepMethod::Hht => "hht",
            SweepMethod::DormandPrince => "dopri5",
        }
    }

    /// A description for reports.
    pub fn description(self) -> &'static str {
        match self {
            SweepMethod::Exact => "exact periodic steady state",
            SweepMethod::Hht => "HHT-α time integration",
            SweepMethod::DormandPrince => "Dormand–Prince 5(4) time integration",
        }
    }
}

impl std::fmt::Display for SweepMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for SweepMethod {
    type Err = StudyError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| StudyError::UnknownMethod { name: s.to_string() })
    }
}

/// The result of one grid point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRow {
    /// Grid index of the point (see the [module docs](super) for the order).
    pub index: usize,
    /// The value of every axis at this point (TOML texts, in axis order).
    pub values: Vec<String>,
    /// How the point was solved.
    pub method: SweepMethod,
    /// Load sharing over the analysis window, or why the point failed (an invalid model, a failed
    /// solve, an undefined LSC).
    pub result: Result<LoadSharing, String>,
}

impl SweepRow {
    /// True when the point was solved.
    pub fn is_ok(&self) -> bool {
        self.result.is_ok()
    }

    /// The error message of a failed point.
    pub fn error(&self) -> Option<&str> {
        self.result.as_ref().err().map(String::as_str)
    }

    /// The stage LSCs Ω_k of a solved point, in stage order.
    pub fn stage_lsc(&self) -> Option<Vec<f64>> {
        self.result.as_ref().ok().map(|s| s.stages.iter().map(|st| st.lsc).collect())
    }
}

/// The time-integration request for `method`: [`sim_config`] of the model with the integrator
/// replaced (HHT-α with the model's Δt and α, or Dormand–Prince with its tolerances). `None` for
/// [`SweepMethod::Exact`].
pub fn simulation_config(train: &GearTrain, method: SweepMethod) -> Option<SimConfig> {
    simulation_config_of(&train.simulation, method)
}

/// [`simulation_config`] of validated `[simulation]` settings (either model form).
pub fn simulation_config_of(s: &SimulationSettings, method: SweepMethod) -> Option<SimConfig> {
    let integrator = match method {
        SweepMethod::Exact => return None,
        SweepMethod::Hht => Method::Hht { dt_s: s.dt_s, alpha: s.hht_alpha },
        SweepMethod::DormandPrince => {
            Method::DormandPrince { rtol: s.rtol, atol: s.atol, fixed_step_s: None, max_step_s: None }
        }
    };
    Some(SimConfig { method: integrator, ..sim_config_of(s) })
}

/// Validates a model in either form and computes its load sharing with `method`: a topology
/// model by [`PlanetaryPeriodic`] (exact, or shooting for a time-varying mesh stiffness) or [`PlanetarySimulationRun`] (time integration with its
/// `[simulation]` settings), a star train by [`evaluate`].
pub fn evaluate_document(doc: &Document, method: SweepMethod) -> Result<LoadSharing, Error> {
    let sharing = match doc {
        Document::Star(spec) => evaluate(spec, method)?,
        Document::Topology(spec) => evaluate_topology(spec, method)?,
    };
    // the row's boundary: every number of it finite, or the first that is not named
    match crate::guard::load_sharing(&sharing) {
        Some(what) => Err(Error::NonFinite(what)),
        None => Ok(sharing),
    }
}

fn evaluate_topology(spec: &crate::model::TopologySpec, method: SweepMethod) -> Result<LoadSharing, Error> {
    if method == SweepMethod::Exact {
        return match PlanetaryPeriodic::new(spec, RunOptions::default())? {
            PlanetaryPeriodic::Exact(r) => Ok(r.steady.sharing),
            PlanetaryPeriodic::TimeVarying(r) => Ok(r.sharing),
        };
    }
    let (topology, system, settings, _) = PlanetarySimulationRun::prepare(spec, &Default::default())?;
    let config = simulation_config_of(&settings, method).unwrap_or_else(|| sim_config_of(&settings));
    Ok(PlanetarySimulationRun::of(topology, system, settings, config, &mut NullObserver)?.sharing?)
}

/// Validates `spec` and computes its load sharing with `method`.
pub fn evaluate(spec: &TrainSpec, method: SweepMethod) -> Result<LoadSharing, Error> {
    if method == SweepMethod::Exact {
        return Ok(PeriodicRun::new(spec)?.sharing);
    }
    let train = spec.validate()?;
    let config = simulation_config(&train, method).unwrap_or_else(|| sim_config(&train));
    let run = SimulationRun::new(train, config, &mut NullObserver)?;
    Ok(run.sharing?)
}
