//! A time-integration request: the model's `[simulation]` settings with some of them replaced
//! (integrator, step, tolerances, end time, window, output interval, initial state). The CLI's
//! `simulate` flags and the Python package's `simulate(...)` keywords both become one
//! [`SimulationRequest`], so both front ends integrate exactly the same problem.

use crate::model::{GearTrain, InitialState, IntegratorKind, ModelError, SimulationSettings};
use crate::run::sim_config_of;
use crate::solve::{Method, SimConfig};

/// Replacements for the model's `[simulation]` settings; `None` keeps the model's value.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SimulationRequest {
    /// Integrator (default: the model's `simulation.method`).
    pub method: Option<IntegratorKind>,
    /// End time [s] (default: the end of the load-sharing window); the window is clipped to it.
    pub t_end_s: Option<f64>,
    /// HHT-α time step [s]. Without `output_dt_s`, the output interval becomes this step.
    pub dt_s: Option<f64>,
    /// Dormand–Prince relative tolerance.
    pub rtol: Option<f64>,
    /// Dormand–Prince absolute tolerance.
    pub atol: Option<f64>,
    /// Dormand–Prince with this fixed step [s] (adaptivity off).
    pub fixed_step_s: Option<f64>,
    /// Load-sharing window (t₀, t₁) [s].
    pub window_s: Option<(f64, f64)>,
    /// Output interval [s].
    pub output_dt_s: Option<f64>,
    /// Initial state.
    pub initial: Option<InitialState>,
}

impl SimulationRequest {
    /// Applies the request to `train` (its window) and returns the integration to run. The end
    /// time must be positive and finite and the window satisfy 0 ≤ t₀ < t₁; the solver checks the
    /// rest of the request when it starts.
    pub fn configure(&self, train: &mut GearTrain) -> Result<SimConfig, ModelError> {
        self.configure_settings(&mut train.simulation)
    }

    /// As [`SimulationRequest::configure`], on the validated `[simulation]` settings of a model in
    /// either form (the window is changed in place).
    pub fn configure_settings(&self, settings: &mut SimulationSettings) -> Result<SimConfig, ModelError> {
        if let Some((t0, t1)) = self.window_s {
            if !(t0 >= 0.0 && t1 > t0) {
                return Err(invalid("window_s", format!("({t0}, {t1}) s"), "0 ≤ t₀ < t₁"));
            }
            settings.window_s = (t0, t1);
        }
        let mut config = sim_config_of(settings);
        self.apply(&mut config);
        if let Some(t) = self.t_end_s {
            if !(t > 0.0 && t.is_finite()) {
                return Err(invalid("t_end_s", format!("{t} s"), "> 0 and finite"));
            }
            config.t_end_s = t;
            let (t0, t1) = settings.window_s;
            settings.window_s = (t0.min(t), t1.min(t));
        }
        Ok(config)
    }

    /// Replaces the integrator settings, output interval and initial state of `config`.
    fn apply(&self, config: &mut SimConfig) {
        if let Some(dt) = self.output_dt_s {
            config.output_dt_s = dt;
        }
        if let Some(initial) = self.initial {
            config.initial = initial;
        }
        let (dt0, alpha0, rtol0, atol0) = match config.method {
            Method::Hht { dt_s, alpha } => (dt_s, alpha, 1e-3, 1e-6),
            Method::DormandPrince { rtol, atol, .. } => (1e-4, -0.05, rtol, atol),
        };
        let method = self.method.unwrap_or(match config.method {
            Method::Hht { .. } => IntegratorKind::Hht,
            Method::DormandPrince { .. } => IntegratorKind::DormandPrince,
        });
        config.method = match method {
            IntegratorKind::Hht => Method::Hht { dt_s: self.dt_s.unwrap_or(dt0), alpha: alpha0 },
            IntegratorKind::DormandPrince => Method::DormandPrince {
                rtol: self.rtol.unwrap_or(rtol0),
                atol: self.atol.unwrap_or(atol0),
                fixed_step_s: self.fixed_step_s,
                max_step_s: None,
            },
        };
        if let (IntegratorKind::Hht, Some(dt), None) = (method, self.dt_s, self.output_dt_s) {
            // a new step without a new output interval: sample at the step points
            config.output_dt_s = dt;
        }
    }
}

fn invalid(path: &str, value: String, expected: &str) -> ModelError {
    ModelError::Invalid { path: path.to_string(), value, expected: expected.to_string() }
}

/// How a time integration is described in reports: `HHT-α (α = -0.05, Δt = 1e-4 s)`,
/// `Dormand–Prince 5(4) (rtol = 1e-3, atol = 1e-6)` or `Dormand–Prince 5(4), fixed step 1e-5 s`.
pub fn method_label(m: &Method) -> String {
    match m {
        Method::Hht { dt_s, alpha } => format!("HHT-α (α = {alpha}, Δt = {dt_s:e} s)"),
        Method::DormandPrince { rtol, atol, fixed_step_s: None, .. } => {
            format!("Dormand–Prince 5(4) (rtol = {rtol:e}, atol = {atol:e})")
        }
        Method::DormandPrince { fixed_step_s: Some(h), .. } => {
            format!("Dormand–Prince 5(4), fixed step {h:e} s")
        }
    }
}
