//! Solving one point: the method, the load-sharing result, the row.

use super::StudyError;
use crate::analysis::LoadSharing;
use crate::model::{Document, GearTrain, SimulationSettings, TrainSpec};
use crate::planetary_summary::PlanetarySummary;
use crate::solve::{Method, NullObserver, SimConfig};
use crate::summary::RunSummary;
use crate::validity::tension_warnings;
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
    /// The warnings on a solved point, as `epicyclic run` (method `exact`) or `simulate` (`hht`,
    /// `dopri5`) gives them for the point's model: validation warnings first, then the validity
    /// warnings on the results ([`crate::validity`]: tension in a linear mesh, an excitation near
    /// a natural frequency, a time step too coarse), each once; a topology model solved exactly
    /// also lists its validation warnings and a linear mesh in tension, as a star train does.
    /// Empty for a failed point.
    pub warnings: Vec<String>,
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
/// model by [`PlanetaryPeriodic`] (exact, or shooting for a time-varying mesh stiffness) or
/// [`PlanetarySimulationRun`] (time integration with its `[simulation]` settings), a star train
/// by [`evaluate`].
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

/// [`evaluate_document`] with the point's warnings (see [`SweepRow::warnings`]): the same load
/// sharing, and the `warnings` of the run summary (`RunSummary`, `PlanetarySummary`) that
/// `epicyclic run` or `simulate` prints for the model (for a topology model solved exactly, also
/// its validation warnings and the tension warnings of a linear mesh, as for a star train).
/// Costs a modal analysis more than [`evaluate_document`] (the resonance check): about twice the
/// time of an exact point of the `paper` model.
pub fn assess_document(doc: &Document, method: SweepMethod) -> Result<(LoadSharing, Vec<String>), Error> {
    let (sharing, warnings) = match doc {
        Document::Star(spec) => assess(spec, method)?,
        Document::Topology(spec) if method == SweepMethod::Exact => {
            let run = PlanetaryPeriodic::new(spec, RunOptions::default())?;
            let mut warnings = run.topology().warnings.clone();
            warnings.extend(PlanetarySummary::of_periodic(String::new(), &run).warnings);
            // as the star train's exact run (`RunSummary::steady`): a linear mesh in tension
            warnings.extend(tension_warnings(run.system(), run.sharing()));
            let sharing = match run {
                PlanetaryPeriodic::Exact(r) => r.steady.sharing,
                PlanetaryPeriodic::TimeVarying(r) => r.sharing,
            };
            (sharing, warnings)
        }
        Document::Topology(spec) => {
            let (topology, system, settings, _) = PlanetarySimulationRun::prepare(spec, &Default::default())?;
            let config = simulation_config_of(&settings, method).unwrap_or_else(|| sim_config_of(&settings));
            let run = PlanetarySimulationRun::of(topology, system, settings, config, &mut NullObserver)?;
            let warnings = PlanetarySummary::simulation(String::new(), &run).warnings;
            (run.sharing?, warnings)
        }
    };
    Ok((sharing, once_each(warnings)))
}

/// A star train's load sharing and warnings ([`assess_document`]).
fn assess(spec: &TrainSpec, method: SweepMethod) -> Result<(LoadSharing, Vec<String>), Error> {
    if method == SweepMethod::Exact {
        let run = PeriodicRun::new(spec)?;
        let warnings = RunSummary::periodic(String::new(), &run).warnings;
        return Ok((run.sharing, warnings));
    }
    let train = spec.validate()?;
    let config = simulation_config(&train, method).unwrap_or_else(|| sim_config(&train));
    let run = SimulationRun::new(train, config, &mut NullObserver)?;
    let warnings = RunSummary::simulation(String::new(), &run).warnings;
    Ok((run.sharing?, warnings))
}

/// `warnings` in their order with repeats removed.
fn once_each(warnings: Vec<String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::with_capacity(warnings.len());
    for w in warnings {
        if !out.contains(&w) {
            out.push(w);
        }
    }
    out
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
