//! One interface for the time integrators (MODEL.md §8.3): configuration, statistics, stop
//! reasons, errors, initial conditions and the output loop that feeds observers.

use super::dopri::DormandPrince;
use super::hht::Hht;
use super::model::SecondOrder;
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
    /// Newton iterations solved by a low-rank (Woodbury) update of a factorised matrix instead of
    /// a factorisation.
    pub low_rank_updates: u64,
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

/// How an implicit integrator solves with the Newton matrix of a nonlinear model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum TangentUpdate {
    /// Factorise the matrix with reference mesh stiffnesses once per step size and solve each
    /// iteration by the Woodbury identity (exact to round-off); refactorise only when the small
    /// meshes × meshes system is ill-conditioned; piecewise-affine laws stop as soon as a
    /// correction keeps every mesh on its affine piece (the correction is then exact), and after
    /// an exact correction the internal force at the end of the step follows from the balance
    /// equation instead of a second evaluation. Linear models solve with J⁻¹ formed once.
    #[default]
    LowRank,
    /// The reference path (main @05be893): refactorise the full matrix at every Newton iteration
    /// and iterate until the correction is below 10⁻¹² m, also for piecewise-affine laws.
    Refactorise,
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

impl SimConfig {
    /// HHT-α (the configured Δt and α) on another second-order model, from (q₀, v₀) at
    /// `t_start` to `t_end_s`, with samples built by `source` at t_start + k Δt_out. The entry of
    /// the tooth-contact model into the shared integrator.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn run_hht<M: SecondOrder>(
        &self,
        model: M,
        tangent: TangentUpdate,
        source: &mut dyn SampleSource,
        t_start: f64,
        q0: &[f64],
        v0: &[f64],
        observer: &mut dyn Observer,
    ) -> Result<RunOutcome, IntegrationError> {
        check(self)?;
        let Method::Hht { dt_s, alpha } = self.method else {
            return Err(IntegrationError::BadConfig("this model integrates with HHT-α only".into()));
        };
        if self.t_end_s.is_nan() || self.t_end_s <= t_start {
            return Err(IntegrationError::BadConfig(format!(
                "t_end = {} s must exceed the start time {t_start} s",
                self.t_end_s
            )));
        }
        let start = Instant::now();
        let mut stats = RunStats::default();
        let mut stepper = Hht::new(model, (dt_s, alpha), tangent, t_start, q0, v0, &mut stats)?;
        let stop = drive(&mut stepper, source, self, t_start, observer, &mut stats);
        stats.wall_time_s = start.elapsed().as_secs_f64();
        stop.map(|stop| RunOutcome { stop, stats })
    }
}

/// What the output loop needs from a model: the sample handed to the observer, and DOF names.
pub(crate) trait SampleSource {
    /// Builds the sample at time t from (q, q̇) and hands it to `observer`.
    fn emit(&mut self, t: f64, q: &[f64], v: &[f64], observer: &mut dyn Observer) -> Flow;
    /// The buffer of per-mesh forces that [`SampleSource::emit_evaluated`] hands on.
    fn forces_mut(&mut self) -> &mut [f64];
    /// Hands the sample at t with the mesh forces already in [`SampleSource::forces_mut`] (the
    /// stepper's own evaluation at this state): nothing is evaluated again.
    fn emit_evaluated(&mut self, t: f64, q: &[f64], v: &[f64], observer: &mut dyn Observer) -> Flow;
    /// Name of coordinate i, for error messages.
    fn dof_name(&self, i: usize) -> String;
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
    /// Writes the per-mesh output forces of the stepper's own evaluation at the current state into
    /// `out` and returns true, or returns false when it holds none.
    fn evaluated_forces(&self, out: &mut [f64]) -> bool {
        let _ = out;
        false
    }
}

/// Integrates `system` from t = 0 to `config.t_end_s`, handing each output sample to `observer`.
pub fn simulate(
    system: &System,
    config: &SimConfig,
    observer: &mut dyn Observer,
) -> Result<RunOutcome, IntegrationError> {
    simulate_with(system, config, TangentUpdate::default(), observer)
}

/// As [`simulate`], with the way HHT-α solves with its Newton matrix chosen (both ways give the
/// same results to round-off; [`TangentUpdate::Refactorise`] is the reference path).
pub fn simulate_with(
    system: &System,
    config: &SimConfig,
    tangent: TangentUpdate,
    observer: &mut dyn Observer,
) -> Result<RunOutcome, IntegrationError> {
    check(config)?;
    let start = Instant::now();
    let mut stats = RunStats::default();
    let (q0, v0) = initial_state(system, config.initial, &mut stats)?;
    let mut source = LumpedOutput::new(system);
    let outcome = match config.method {
        Method::Hht { dt_s, alpha } => {
            let ev = Evaluator::new(system);
            let mut s = Hht::new(ev, (dt_s, alpha), tangent, 0.0, &q0, &v0, &mut stats)?;
            drive(&mut s, &mut source, config, 0.0, observer, &mut stats)
        }
        Method::DormandPrince { rtol, atol, fixed_step_s, max_step_s } => {
            let params =
                super::dopri::Params { rtol, atol, fixed_step_s, max_step_s, min_step_s: config.min_step_s };
            let mut s = DormandPrince::new(system, params, &q0, &v0, &mut stats);
            drive(&mut s, &mut source, config, 0.0, observer, &mut stats)
        }
    };
    stats.wall_time_s = start.elapsed().as_secs_f64();
    outcome.map(|stop| RunOutcome { stop, stats })
}

pub(crate) fn check(c: &SimConfig) -> Result<(), IntegrationError> {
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

/// The output loop: hands the samples at t_start, t_start + Δt_out, … ≤ t_end to `observer`
/// (interpolated within steps) and steps until t_end or until the observer stops the run.
pub(crate) fn drive(
    stepper: &mut dyn Stepper,
    source: &mut dyn SampleSource,
    config: &SimConfig,
    t_start: f64,
    observer: &mut dyn Observer,
    stats: &mut RunStats,
) -> Result<StopReason, IntegrationError> {
    let n = stepper.state().0.len();
    let (mut q, mut v) = (vec![0.0; n], vec![0.0; n]);
    let mut k: u64 = 0;
    let t_end = config.t_end_s;
    let next = |k: u64| t_start + k as f64 * config.output_dt_s;
    loop {
        while next(k) <= stepper.time() * (1.0 + 1e-14) && next(k) <= t_end * (1.0 + 1e-14) {
            let t = next(k);
            let flow = if (t - stepper.time()).abs() <= 1e-14 * t.abs().max(1.0) {
                let (qs, vs) = stepper.state();
                q.copy_from_slice(qs);
                v.copy_from_slice(vs);
                if stepper.evaluated_forces(source.forces_mut()) {
                    source.emit_evaluated(t, &q, &v, observer)
                } else {
                    source.emit(t, &q, &v, observer)
                }
            } else {
                stepper.dense(t, &mut q, &mut v);
                source.emit(t, &q, &v, observer)
            };
            stats.samples += 1;
            if flow == Flow::Stop {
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
        check_finite(|i| source.dof_name(i), stepper.time(), q, v)?;
    }
}

/// Samples of the lumped model: the mesh forces by their laws.
struct LumpedOutput<'a> {
    ev: Evaluator<'a>,
    f: Vec<f64>,
    work: Vec<f64>,
}

impl<'a> LumpedOutput<'a> {
    fn new(system: &'a System) -> Self {
        Self {
            ev: Evaluator::new(system),
            f: vec![0.0; system.meshes.len()],
            work: vec![0.0; system.dof_count()],
        }
    }
}

impl SampleSource for LumpedOutput<'_> {
    fn emit(&mut self, t: f64, q: &[f64], v: &[f64], observer: &mut dyn Observer) -> Flow {
        self.ev.set_time(t);
        // fills the per-mesh forces; the generalised force vector itself is not needed here
        self.ev.internal_force(q, v, &mut self.work);
        for (f, mf) in self.f.iter_mut().zip(&self.ev.forces) {
            *f = mf.force_n;
        }
        observer.observe(&Sample { t_s: t, q, v, mesh_forces_n: &self.f })
    }

    fn forces_mut(&mut self) -> &mut [f64] {
        &mut self.f
    }

    fn emit_evaluated(&mut self, t: f64, q: &[f64], v: &[f64], observer: &mut dyn Observer) -> Flow {
        observer.observe(&Sample { t_s: t, q, v, mesh_forces_n: &self.f })
    }

    fn dof_name(&self, i: usize) -> String {
        self.ev.system().dof_name(i)
    }
}

/// Error if any entry of (q, v) is not finite, naming the coordinate by `name`.
pub(crate) fn check_finite(
    name: impl Fn(usize) -> String,
    t: f64,
    q: &[f64],
    v: &[f64],
) -> Result<(), IntegrationError> {
    if let Some(i) = q.iter().position(|x| !x.is_finite()) {
        return Err(IntegrationError::NonFinite { t_s: t, dof: name(i) });
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(IntegrationError::NonFinite { t_s: t, dof: format!("{} (velocity)", name(i)) });
    }
    Ok(())
}

/// Initial (q, q̇) of §8.3: the frozen-time static solution K q = F0(0) − Σ k_m(0) e_m(0) g_m,
/// K q̇ = −Σ k_m(0) ė_m(0) g_m, or zero. For nonlinear laws q is then refined by Newton on
/// F0(0) = f(q, q̇₀, 0), which balances the full internal force including the damping forces at q̇₀;
/// the linear path follows §8.3 literally and leaves them out. The two differ only in the initial
/// transient, which decays within a few τ_max.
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
