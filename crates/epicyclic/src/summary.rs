//! The machine-readable summary of one run (exact periodic or time integration): what
//! `epicyclic run --format json` and `simulate --format json` print and the Python package's
//! `Result.summary` holds. The library only builds it; serialising it (JSON) is the front end's
//! job, so the field order here is the order of the JSON keys.

use crate::analysis::LoadSharing;
use crate::assembly::System;
use crate::modal::ModalAnalysis;
use crate::model::GearTrain;
use crate::solve::Method;
use crate::solve::RunOutcome;
use crate::validity::{resonance_warnings, stiffness_warnings, tension_warnings, time_step_warning};
use crate::{method_label, PeriodicRun, SimulationRun, TimeVaryingRun};
use serde::Serialize;

/// The method named in the summary of a [`TimeVaryingRun`].
pub const TIME_VARYING_METHOD: &str = "periodic steady state, time-varying stiffness (monodromy shooting)";

/// Machine-readable summary of one run.
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary<'a> {
    /// Model file or preset name.
    pub model: String,
    /// How the response was computed.
    pub method: String,
    /// Number of stars.
    pub stars: usize,
    /// Anchor mode.
    pub anchor: String,
    /// Window [s].
    pub window_s: (f64, f64),
    /// Samples in the window.
    pub samples: usize,
    /// Load sharing (absent when undefined: a stage's total force was not positive).
    pub sharing: Option<&'a LoadSharing>,
    /// Why the load sharing is undefined, when it is.
    pub sharing_error: Option<String>,
    /// Time-integration statistics (simulate only).
    pub solver: Option<RunOutcome>,
    /// Ideal output torque T_in z_p1 z_S / (z_I z_p2) [N·m].
    pub ideal_output_torque_nm: f64,
    /// Validation warnings, then validity warnings on the results (e.g. tension in a linear mesh).
    pub warnings: Vec<String>,
    /// How many of `warnings` come from validation.
    #[serde(skip)]
    validation_warnings: usize,
}

impl<'a> RunSummary<'a> {
    /// Builds the summary of a run of `train` labelled `model`, computed by `method`, with its load
    /// sharing (or why it is undefined) over `window_s` [s] from `samples` samples.
    pub fn new(
        model: String,
        method: &str,
        train: &'a GearTrain,
        sharing: Result<&'a LoadSharing, String>,
        window_s: (f64, f64),
        samples: usize,
    ) -> Self {
        let (sharing, sharing_error) = match sharing {
            Ok(s) => (Some(s), None),
            Err(e) => (None, Some(e)),
        };
        Self {
            model,
            method: method.to_string(),
            stars: train.star_count(),
            anchor: format!("{:?}", train.anchor),
            window_s,
            samples,
            sharing,
            sharing_error,
            solver: None,
            ideal_output_torque_nm: train.ideal_output_torque_nm(),
            warnings: train.warnings.clone(),
            validation_warnings: train.warnings.len(),
        }
    }

    /// Adds the validity warnings on the results of `system` (`validity::tension_warnings`).
    pub fn check_validity(&mut self, system: &System, sharing: &LoadSharing) {
        self.warnings.extend(tension_warnings(system, sharing));
    }

    /// Adds a warning per stage whose mesh stiffness exceeds twice its ISO 6336 c_γα·b estimate
    /// (`validity::stiffness_warnings`).
    pub fn check_stiffness(&mut self, train: &GearTrain) {
        self.warnings.extend(stiffness_warnings(train));
    }

    /// Adds the validity warnings on the dynamics of `system`: excitations near a natural
    /// frequency (`validity::resonance_warnings`) and, for a fixed time step `dt_s`, a step that
    /// does not resolve the fastest motion to follow (`validity::time_step_warning`). Nothing is
    /// added when the modal analysis cannot be made (its own command reports why).
    pub fn check_dynamics(&mut self, train: &GearTrain, system: &System, dt_s: Option<f64>) {
        let Ok(modes) = ModalAnalysis::new(system) else { return };
        self.warnings.extend(resonance_warnings(train, system, &modes));
        if let Some(dt) = dt_s {
            self.warnings.extend(time_step_warning(train, system, &modes, dt));
        }
    }

    /// The warnings on the results (those after validation's), for a front end to show.
    pub fn result_warnings(&self) -> &[String] {
        &self.warnings[self.validation_warnings..]
    }

    /// The summary of an exact periodic run (`epicyclic run`).
    pub fn periodic(model: String, run: &'a PeriodicRun) -> Self {
        let method = "exact periodic steady state";
        Self::steady(model, method, &run.train, &run.system, &run.sharing, run.times_s.len())
    }

    /// The summary of a periodic run with time-varying stiffness (`epicyclic run` on a linear
    /// model whose mesh stiffness varies with the mesh cycle).
    pub fn time_varying(model: String, run: &'a TimeVaryingRun) -> Self {
        let method = TIME_VARYING_METHOD;
        Self::steady(model, method, &run.train, &run.system, &run.sharing, run.times_s.len())
    }

    /// The summary of a steady state over one window of `samples` samples, with the validity
    /// warnings on its results.
    pub fn steady(
        model: String,
        method: &str,
        train: &'a GearTrain,
        system: &System,
        sharing: &'a LoadSharing,
        samples: usize,
    ) -> Self {
        let mut summary = Self::new(model, method, train, Ok(sharing), sharing.window_s, samples);
        summary.check_validity(system, sharing);
        summary.check_stiffness(train);
        summary.check_dynamics(train, system, None);
        summary
    }

    /// The summary of a time integration with its solver statistics (`epicyclic simulate`): the
    /// window is the load sharing's, or the requested one when the load sharing is undefined; the
    /// samples are those before the window's end.
    pub fn simulation(model: String, run: &'a SimulationRun) -> Self {
        let window = run.train.simulation.window_s;
        let samples = run.sharing.as_ref().map(|s| s.window_s).ok();
        let count = run.trajectory.times_s.iter().filter(|&&t| t < window.1).count();
        let mut summary = Self::new(
            model,
            &format!("time integration, {}", method_label(&run.config.method)),
            &run.train,
            run.sharing.as_ref().map_err(|e| e.to_string()),
            samples.unwrap_or(window),
            count,
        );
        summary.solver = Some(run.outcome);
        if let Ok(sharing) = &run.sharing {
            summary.check_validity(&run.system, sharing);
        }
        summary.check_stiffness(&run.train);
        let dt = match run.config.method {
            Method::Hht { dt_s, .. } => Some(dt_s),
            Method::DormandPrince { fixed_step_s, .. } => fixed_step_s,
        };
        summary.check_dynamics(&run.train, &run.system, dt);
        summary
    }
}
