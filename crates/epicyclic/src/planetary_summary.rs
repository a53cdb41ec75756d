//! The machine-readable summary of a run of a model in the topology form (PLANETARY.md): what
//! `epicyclic run` / `simulate --format json` print for a planetary model and the Python package's
//! `Result.summary` holds. Load sharing per mesh group (`sharing.stages[]`, one entry per group),
//! the members' nominal speeds and ideal torques. The field order is the order of the JSON keys;
//! units at this edge are r/min for speeds and N·m for torques (the keys say so).

use crate::analysis::{LoadSharing, PinLoadSharing};
use crate::model::Topology;
use crate::planetary::{PlanetaryPeriodic, PlanetaryRun, PlanetarySimulationRun};
use crate::run_tv::PlanetaryTimeVaryingRun;
use crate::solve::RunOutcome;
use crate::validity::tension_warnings;
use serde::Serialize;
use std::f64::consts::TAU;

/// The method named in the summary of a [`PlanetaryRun`].
pub const EXACT_METHOD: &str = "exact periodic steady state";

/// Nominal speed of one member or planet set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MemberSpeed {
    /// Member name, or `planets {s}` for planet set s (1-based).
    pub member: String,
    /// Nominal speed in the fixed frame [r/min].
    pub speed_rpm: f64,
}

/// Machine-readable summary of one run of a topology model.
#[derive(Debug, Clone, Serialize)]
pub struct PlanetarySummary<'a> {
    /// Model file or preset name.
    pub model: String,
    /// How the response was computed.
    pub method: String,
    /// Degrees of freedom of the assembled system.
    pub dofs: usize,
    /// Carrier speed of the first planet set [r/min].
    pub carrier_speed_rpm: f64,
    /// Nominal speeds of the members and planet sets.
    pub speeds: Vec<MemberSpeed>,
    /// Ideal (lossless, rigid) torque of every member [N·m], CCW positive.
    pub ideal_torques_n_m: Vec<(String, f64)>,
    /// Load sharing per mesh group (absent when undefined).
    pub sharing: Option<&'a LoadSharing>,
    /// Pin-load sharing per planet set (exact periodic runs only, PLANETARY §7.1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pin_loads: Option<&'a [PinLoadSharing]>,
    /// Why the load sharing is undefined, when it is (time integration only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sharing_error: Option<String>,
    /// Analysis window [s] (time integration only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub window_s: Option<(f64, f64)>,
    /// Samples in the window (time integration only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
    /// Time-integration statistics (time integration only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solver: Option<RunOutcome>,
    /// Validation warnings, then validity warnings on the results (time integration only: a
    /// linear mesh in tension).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

fn rpm(w: f64) -> f64 {
    w * 60.0 / TAU
}

fn speeds(topo: &Topology) -> Vec<MemberSpeed> {
    let w = topo.input_speed_rad_per_s;
    let mut out: Vec<MemberSpeed> = topo
        .members
        .iter()
        .zip(&topo.kinematics.member_ratio)
        .map(|(m, r)| MemberSpeed { member: m.name.clone(), speed_rpm: rpm(r * w) })
        .collect();
    for (s, r) in topo.kinematics.planet_ratio.iter().enumerate() {
        out.push(MemberSpeed { member: format!("planets {}", s + 1), speed_rpm: rpm(r * w) });
    }
    out
}

impl<'a> PlanetarySummary<'a> {
    /// The summary of `topology` labelled `model`, computed by `method` on `dofs` DOFs, with its
    /// load sharing.
    pub fn new(
        model: String,
        method: &str,
        topology: &Topology,
        dofs: usize,
        sharing: Result<&'a LoadSharing, String>,
    ) -> Self {
        let (sharing, sharing_error) = match sharing {
            Ok(s) => (Some(s), None),
            Err(e) => (None, Some(e)),
        };
        Self {
            model,
            method: method.to_string(),
            dofs,
            carrier_speed_rpm: rpm(topology
                .planet_sets
                .first()
                .map_or(0.0, |_| topology.carrier_speed_rad_per_s(0))),
            speeds: speeds(topology),
            ideal_torques_n_m: topology
                .members
                .iter()
                .map(|m| m.name.clone())
                .zip(topology.kinematics.ideal_torque_nm.iter().copied())
                .collect(),
            sharing,
            pin_loads: None,
            sharing_error,
            window_s: None,
            samples: None,
            solver: None,
            warnings: Vec::new(),
        }
    }

    /// The summary of an exact periodic run (`epicyclic run`).
    pub fn periodic(model: String, run: &'a PlanetaryRun) -> Self {
        let summary =
            Self::new(model, EXACT_METHOD, &run.topology, run.system.dof_count(), Ok(&run.steady.sharing));
        summary.with_pin_loads(&run.pin_loads)
    }

    /// The summary of a periodic run with time-varying mesh stiffness (`epicyclic run`), named
    /// as the star's ([`crate::summary::TIME_VARYING_METHOD`]).
    pub fn time_varying(model: String, run: &'a PlanetaryTimeVaryingRun) -> Self {
        let method = crate::summary::TIME_VARYING_METHOD;
        let summary = Self::new(model, method, &run.topology, run.system.dof_count(), Ok(&run.sharing));
        summary.with_pin_loads(&run.pin_loads)
    }

    /// The summary of whichever periodic run `epicyclic run` made.
    pub fn of_periodic(model: String, run: &'a PlanetaryPeriodic) -> Self {
        match run {
            PlanetaryPeriodic::Exact(r) => Self::periodic(model, r),
            PlanetaryPeriodic::TimeVarying(r) => Self::time_varying(model, r),
        }
    }

    fn with_pin_loads(
        mut self,
        pins: &'a Result<Vec<PinLoadSharing>, crate::analysis::AnalysisError>,
    ) -> Self {
        match pins {
            Ok(p) if !p.is_empty() => self.pin_loads = Some(p),
            Ok(_) => {}
            Err(e) => self.warnings.push(format!("pin-load sharing undefined: {e}")),
        }
        self
    }

    /// The summary of a time integration with its solver statistics (`epicyclic simulate`): the
    /// window is the load sharing's, or the requested one when the load sharing is undefined; the
    /// samples are those before the window's end.
    pub fn simulation(model: String, run: &'a PlanetarySimulationRun) -> Self {
        let method = format!("time integration, {}", crate::method_label(&run.config.method));
        let sharing = run.sharing.as_ref().map_err(|e| e.to_string());
        let mut summary = Self::new(model, &method, &run.topology, run.system.dof_count(), sharing);
        let window = run.settings.window_s;
        summary.window_s = Some(run.sharing.as_ref().map_or(window, |s| s.window_s));
        summary.samples = Some(run.trajectory.times_s.iter().filter(|&&t| t < window.1).count());
        summary.solver = Some(run.outcome);
        summary.warnings = run.topology.warnings.clone();
        if let Ok(sharing) = &run.sharing {
            summary.warnings.extend(tension_warnings(&run.system, sharing));
        }
        summary
    }
}
