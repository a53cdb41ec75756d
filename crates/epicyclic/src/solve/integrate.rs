//! One interface for the time integrators (MODEL.md §8.3): configuration, statistics, stop
//! reasons, errors, initial conditions and the output loop that feeds observers.

use super::dopri::DormandPrince;
use super::hht::Hht;
use super::observer::{Flow, Observer, Sample};
use crate::assembly::{Evaluator, System};
use crate::math::{LuWorkspace, Matrix};
use crate::model::InitialState;
use std::time::Instant;

/// Integrator and its parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Method {
    /// HHT-α, fixed step, implicit; α = 0 is Newmark average acceleration.
    Hht {
        /// Time step Δt [s].
        dt_s: f64,
        /// α ∈ [−1/3, 0].
        alpha: f64,
    },
    /// Dormand–Prince 5(4), explicit, adaptive (error control on the state y = (q, q̇)) unless a
    /// fixed step is given.
    DormandPrince {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance [m, m/s].
        atol: f64,
        /// Fixed step [s] (adaptivity off) when given.
        fixed_step_s: Option<f64>,
        /// Largest step [s] when given.
        max_step_s: Option<f64>,
    },
}

/// A time-integration request.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SimConfig {
    /// Integrator.
    pub method: Method,
    /// End time [s] (the run starts at 0).
    pub t_end_s: f64,
    /// Output interval [s]: observers see t = 0, Δt_out, 2Δt_out, … ≤ t_end.
    pub output_dt_s: f64,
    /// Initial state.
    pub initial: InitialState,
    /// Step-size floor [s]: an adaptive step below it stops the run.
    pub min_step_s: f64,
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum StopReason {
    /// Reached t_end.
    Completed,
    /// An observer asked to stop.
    ObserverStopped,
}

/// Statistics of a run.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct RunStats {
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps (adaptive methods).
    pub rejected_steps: u64,
    /// Evaluations of the internal force f(q, q̇, t) (the right-hand side).
    pub rhs_evaluations: u64,
    /// Matrix factorisations.
    pub factorizations: u64,
    /// Newton iterations (implicit methods).
    pub newton_iterations: u64,
    /// Samples handed to the observer.
    pub samples: u64,
    /// Wall-clock time [s].
    pub wall_time_s: f64,
    /// Final time reached [s].
    pub t_final_s: f64,
}

/// Outcome of a completed run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RunOutcome {
    /// Why it stopped.
    pub stop: StopReason,
    /// Statistics.
    pub stats: RunStats,
}

/// Failures of a time integration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The state became NaN or infinite: the simulation went unstable.
    #[error("the simulation went unstable at t = {t_s:.6e} s: degree of freedom {dof} is not finite")]
    NonFinite {
        /// Time [s].
        t_s: f64,
        /// Name of the first non-finite DOF.
        dof: String,
    },
    /// The adaptive step fell below its floor.
    #[error("step size {h_s:.3e} s fell below the floor {min_s:.3e} s at t = {t_s:.6e} s (the problem is too stiff for this method or tolerance)")]
    StepTooSmall {
        /// Time [s].
        t_s: f64,
        /// Step [s].
        h_s: f64,
        /// Floor [s].
        min_s: f64,
    },
    /// Newton's method did not converge.
    #[error("Newton iterations did not converge at t = {t_s:.6e} s after {iterations} iterations (last correction {correction_m:.3e} m); reduce the time step")]
    NewtonDiverged {
        /// Time [s].
        t_s: f64,
        /// Iterations done.
        iterations: u32,
        /// Last displacement correction β Δt² ‖Δa‖ [m].
        correction_m: f64,
    },
    /// A matrix could not be factorised.
    #[error("the {what} matrix is singular at t = {t_s:.6e} s")]
    Singular {
        /// Which matrix.
        what: String,
        /// Time [s].
        t_s: f64,
    },
    /// The request is inconsistent.
    #[error("invalid simulation request: {0}")]
    BadConfig(String),
}

/// A single-step method that can be driven by [`simulate`].
pub(crate) trait Stepper {
    /// Current time.
    fn time(&self) -> f64;
    /// Advances one accepted step, not past `t_limit`.
    fn step(&mut self, t_limit: f64, stats: &mut RunStats) -> Result<(), IntegrationError>;
    /// State at `t` within the last step (dense output) into `q`, `v`.
    fn dense(&self, t: f64, q: &mut [f64], v: &mut [f64]);
    /// Current state.
    fn state(&self) -> (&[f64], &[f64]);
}

/// Integrates `system` from t = 0 to `config.t_end_s`, handing each output sample to `observer`.
pub fn simulate(
    system: &System,
    config: &SimConfig,
    observer: &mut dyn Observer,
) -> Result<RunOutcome, IntegrationError> {
    check(config)?;
    let start = Instant::now();
    let mut stats = RunStats::default();
    let (q0, v0) = initial_state(system, config.initial, &mut stats)?;
    let outcome = match config.method {
        Method::Hht { dt_s, alpha } => {
            let mut s = Hht::new(system, dt_s, alpha, &q0, &v0, &mut stats)?;
            drive(&mut s, system, config, observer, &mut stats)
        }
        Method::DormandPrince { rtol, atol, fixed_step_s, max_step_s } => {
            let params =
                super::dopri::Params { rtol, atol, fixed_step_s, max_step_s, min_step_s: config.min_step_s };
            let mut s = DormandPrince::new(system, params, &q0, &v0, &mut stats);
            drive(&mut s, system, config, observer, &mut stats)
        }
    };
    stats.wall_time_s = start.elapsed().as_secs_f64();
    outcome.map(|stop| RunOutcome { stop, stats })
}

fn check(c: &SimConfig) -> Result<(), IntegrationError> {
    let bad = |m: String| Err(IntegrationError::BadConfig(m));
    if !(c.t_end_s.is_finite() && c.t_end_s > 0.0) {
        return bad(format!("t_end = {} s must be > 0", c.t_end_s));
    }
    if !(c.output_dt_s.is_finite() && c.output_dt_s > 0.0) {
        return bad(format!("output interval = {} s must be > 0", c.output_dt_s));
    }
    match c.method {
        Method::Hht { dt_s, alpha } => {
            if !(dt_s.is_finite() && dt_s > 0.0) {
                return bad(format!("time step = {dt_s} s must be > 0"));
            }
            if !(-1.0 / 3.0..=0.0).contains(&alpha) {
                return bad(format!("HHT α = {alpha} must lie in [-1/3, 0]"));
            }
        }
        Method::DormandPrince { rtol, atol, fixed_step_s, .. } => {
            if !(rtol > 0.0 && atol > 0.0) {
                return bad(format!("tolerances rtol = {rtol}, atol = {atol} must be > 0"));
            }
            if let Some(h) = fixed_step_s {
                if !(h.is_finite() && h > 0.0) {
                    return bad(format!("fixed step = {h} s must be > 0"));
                }
            }
        }
    }
    Ok(())
}

fn drive(
    stepper: &mut dyn Stepper,
    system: &System,
    config: &SimConfig,
    observer: &mut dyn Observer,
    stats: &mut RunStats,
) -> Result<StopReason, IntegrationError> {
    let n = system.dof_count();
    let mut out = Output {
        ev: Evaluator::new(system),
        q: vec![0.0; n],
        v: vec![0.0; n],
        f: vec![0.0; system.meshes.len()],
        work: vec![0.0; n],
    };
    let mut k: u64 = 0;
    let t_end = config.t_end_s;
    let next = |k: u64| k as f64 * config.output_dt_s;
    loop {
        while next(k) <= stepper.time() * (1.0 + 1e-14) && next(k) <= t_end * (1.0 + 1e-14) {
            let t = next(k);
            if (t - stepper.time()).abs() <= 1e-14 * t.abs().max(1.0) {
                let (q, v) = stepper.state();
                out.q.copy_from_slice(q);
                out.v.copy_from_slice(v);
            } else {
                stepper.dense(t, &mut out.q, &mut out.v);
            }
            stats.samples += 1;
            if out.emit(t, observer) == Flow::Stop {
                stats.t_final_s = stepper.time();
                return Ok(StopReason::ObserverStopped);
            }
            k += 1;
        }
        if stepper.time() >= t_end * (1.0 - 1e-14) {
            stats.t_final_s = stepper.time();
            return Ok(StopReason::Completed);
        }
        stepper.step(t_end, stats)?;
        let (q, v) = stepper.state();
        check_finite(system, stepper.time(), q, v)?;
    }
}

struct Output<'a> {
    ev: Evaluator<'a>,
    q: Vec<f64>,
    v: Vec<f64>,
    f: Vec<f64>,
    work: Vec<f64>,
}

impl Output<'_> {
    fn emit(&mut self, t: f64, observer: &mut dyn Observer) -> Flow {
        self.ev.set_time(t);
        // fills the per-mesh forces; the generalised force vector itself is not needed here
        self.ev.internal_force(&self.q, &self.v, &mut self.work);
        for (f, mf) in self.f.iter_mut().zip(&self.ev.forces) {
            *f = mf.force_n;
        }
        observer.observe(&Sample { t_s: t, q: &self.q, v: &self.v, mesh_forces_n: &self.f })
    }
}

/// Error if any entry of (q, v) is not finite.
pub(crate) fn check_finite(system: &System, t: f64, q: &[f64], v: &[f64]) -> Result<(), IntegrationError> {
    if let Some(i) = q.iter().position(|x| !x.is_finite()) {
        return Err(IntegrationError::NonFinite { t_s: t, dof: system.dof_name(i) });
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(IntegrationError::NonFinite {
            t_s: t,
            dof: format!("{} (velocity)", system.dof_name(i)),
        });
    }
    Ok(())
}

/// Initial (q, q̇) of §8.3: the frozen-time static solution K q = F0(0) − Σ k_m(0) e_m(0) g_m,
/// K q̇ = −Σ k_m(0) ė_m(0) g_m (refined by Newton for nonlinear laws), or zero.
fn initial_state(
    system: &System,
    initial: InitialState,
    stats: &mut RunStats,
) -> Result<(Vec<f64>, Vec<f64>), IntegrationError> {
    let n = system.dof_count();
    if initial == InitialState::Zero {
        return Ok((vec![0.0; n], vec![0.0; n]));
    }
    let mut ev = Evaluator::new(system);
    ev.set_time(0.0);
    let mut k0 = system.stiffness_structural.clone();
    let mut q = vec![0.0; n];
    let mut v = vec![0.0; n];
    ev.loads(&mut q);
    for (m, mesh) in system.meshes.iter().enumerate() {
        let k = mesh.stiffness_n_per_m * ev.stiffness_factor(m);
        let (e, de) = ev.mesh_error(m);
        mesh.g.add_outer(k, &mut k0);
        mesh.g.axpy(-k * e, &mut q);
        mesh.g.axpy(-k * de, &mut v);
    }
    let mut lu = LuWorkspace::new(n);
    stats.factorizations += 1;
    if !lu.factor(&k0) {
        return Err(IntegrationError::Singular { what: "static stiffness".into(), t_s: 0.0 });
    }
    lu.solve_in_place(&mut q);
    lu.solve_in_place(&mut v);
    if system.meshes.iter().all(|m| m.law.is_linear()) {
        return Ok((q, v));
    }
    newton_static(&mut ev, &mut lu, &mut q, &v, stats)?;
    Ok((q, v))
}

/// Newton on F0(0) − f(q, q̇₀, 0) = 0 with the tangent stiffness.
fn newton_static(
    ev: &mut Evaluator<'_>,
    lu: &mut LuWorkspace,
    q: &mut [f64],
    v: &[f64],
    stats: &mut RunStats,
) -> Result<(), IntegrationError> {
    let system = ev.system();
    let n = system.dof_count();
    let mut r = vec![0.0; n];
    let mut f = vec![0.0; n];
    let mut kt = Matrix::zeros(n, n);
    for iteration in 0..50 {
        ev.internal_force(q, v, &mut f);
        stats.rhs_evaluations += 1;
        ev.loads(&mut r);
        for (ri, fi) in r.iter_mut().zip(&f) {
            *ri -= fi;
        }
        kt.clone_from(&system.stiffness_structural);
        ev.add_mesh_tangent(1.0, 0.0, &mut kt);
        stats.factorizations += 1;
        if !lu.factor(&kt) {
            return Err(IntegrationError::Singular {
                what: "tangent stiffness (meshes out of contact)".into(),
                t_s: 0.0,
            });
        }
        lu.solve_in_place(&mut r);
        let step = r.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        for (qi, di) in q.iter_mut().zip(&r) {
            *qi += di;
        }
        if step < 1e-13 {
            return Ok(());
        }
        if iteration == 49 {
            return Err(IntegrationError::NewtonDiverged { t_s: 0.0, iterations: 50, correction_m: step });
        }
    }
    Ok(())
}
