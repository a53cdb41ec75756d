//! Time integration of the contact model (CONTACT.md §6.4) and the user-level runs.
//!
//! The Newton–Euler equations M q̈ = F0(t) − f(q, q̇, t) (constant diagonal M, total angles) are
//! integrated by the same HHT-α code as the lumped model, Newton on the acceleration with the
//! analytic contact tangent (geometric stiffness left out). With `Linear` weighting every contact
//! force is continuous in time (weights ramp, the laws are continuous at δ_n = 0), so no event
//! location is needed; a Newton failure at a kink retries the step as 2, 4, … sub-steps, and while
//! a coast flank touches the step is cut to t_c/20 of that backlash impact. Samples carry the
//! drive-flank normal forces as `mesh_forces_n` (lumped mesh order), so the lumped observers
//! ([`Trajectory`](crate::solve::Trajectory), writers) work unchanged;
//! [`ContactRecorder`](super::ContactRecorder) adds the coast forces, contact counts and
//! transmission errors.
//!
//! Initial states (§1.6): [`InitialState::Zero`] is `Rest`, the rigid nominal motion at the start
//! time with no deflection (at t = 0 with ramps: every body at its assembly angle and at rest);
//! [`InitialState::FrozenStatic`] is `Steady`, the quasi-static solution at the start time with
//! the nominal rates.

use super::evaluate::ContactEvaluator;
use super::model::ContactModel;
use super::outputs::{load_sharing, ContactRecorder, ContactSample};
use super::statics::QuasiStatic;
use super::ContactError;
use crate::analysis::{AnalysisError, LoadSharing};
use crate::model::InitialState;
use crate::solve::{Flow, Method, Observer, RunOutcome, SimConfig, TangentUpdate};

/// Builds the samples the integrator hands to observers: drive-flank forces per mesh.
pub(crate) struct ContactSampler<'a> {
    ev: ContactEvaluator<'a>,
    forces: Vec<f64>,
    work: Vec<f64>,
}

impl<'a> ContactSampler<'a> {
    fn new(model: &'a ContactModel) -> Self {
        Self {
            ev: ContactEvaluator::new(model),
            forces: vec![0.0; model.flanks.len() / 2],
            work: vec![0.0; model.dof_count()],
        }
    }

    /// Evaluates at (t, q, q̇) and hands the sample to `observer`.
    pub(crate) fn emit(&mut self, t: f64, q: &[f64], v: &[f64], observer: &mut dyn Observer) -> Flow {
        self.ev.set_time(t);
        self.ev.internal_force(q, v, &mut self.work);
        for (f, s) in self.forces.iter_mut().zip(self.ev.flanks.chunks(2)) {
            *f = s[0].force_n;
        }
        self.emit_evaluated(t, q, v, observer)
    }

    /// Hands the sample with the drive-flank forces already in `forces` to `observer`.
    fn emit_evaluated(&mut self, t: f64, q: &[f64], v: &[f64], observer: &mut dyn Observer) -> Flow {
        observer.observe(&crate::solve::Sample { t_s: t, q, v, mesh_forces_n: &self.forces })
    }

    /// Name of coordinate i.
    pub(crate) fn dof_name(&self, i: usize) -> String {
        self.ev.model().dof_name(i)
    }
}

/// The initial (q, q̇) at `start_s` (module docs).
pub fn initial_state(
    model: &ContactModel,
    initial: InitialState,
    start_s: f64,
) -> Result<(Vec<f64>, Vec<f64>), ContactError> {
    match initial {
        InitialState::Zero => Ok(model.nominal_state(start_s)),
        InitialState::FrozenStatic => {
            let mut qs = QuasiStatic::new(model);
            qs.solve(start_s)?;
            let (q, v) = qs.state();
            Ok((q.to_vec(), v.to_vec()))
        }
    }
}

/// Integrates `model` with HHT-α (`config.method` must be [`Method::Hht`]) from `start_s` to
/// `config.t_end_s`, handing samples at start_s + k Δt_out to `observer`.
pub fn simulate(
    model: &ContactModel,
    config: &SimConfig,
    start_s: f64,
    observer: &mut dyn Observer,
) -> Result<RunOutcome, ContactError> {
    if !matches!(config.method, Method::Hht { .. }) {
        return Err(ContactError::Unsupported("the contact model integrates with HHT-α only".into()));
    }
    let (q0, v0) = initial_state(model, config.initial, start_s)?;
    simulate_from(model, config, start_s, &q0, &v0, observer)
}

/// As [`simulate`], from the given state (q₀, q̇₀) at `start_s` (`config.initial` is ignored).
pub fn simulate_from(
    model: &ContactModel,
    config: &SimConfig,
    start_s: f64,
    q0: &[f64],
    v0: &[f64],
    observer: &mut dyn Observer,
) -> Result<RunOutcome, ContactError> {
    // the flank gradients move with the state, so a Woodbury update re-solves J₀⁻¹ g for every
    // loaded flank at each iteration; measured (benches/contact.rs) that is slower than one dense
    // factorisation of the 32 × 32 matrix, so the contact model refactorises
    simulate_from_with(model, config, TangentUpdate::Refactorise, (start_s, q0, v0), observer)
}

/// As [`simulate_from`] from (t₀, q₀, q̇₀) = `start`, with the way HHT-α solves with its Newton
/// matrix chosen (the same results to round-off; [`simulate_from`] refactorises, which is faster
/// for this model).
pub fn simulate_from_with(
    model: &ContactModel,
    config: &SimConfig,
    tangent: TangentUpdate,
    start: (f64, &[f64], &[f64]),
    observer: &mut dyn Observer,
) -> Result<RunOutcome, ContactError> {
    let (start_s, q0, v0) = start;
    let n = model.dof_count();
    if q0.len() != n || v0.len() != n {
        return Err(ContactError::Unsupported(format!("the initial state needs {n} coordinates and rates")));
    }
    let mut sampler = ContactSampler::new(model);
    Ok(config.run_hht(ContactEvaluator::new(model), tangent, &mut sampler, start_s, q0, v0, observer)?)
}

/// The integration request of the contact model for `model`'s settings: HHT-α with the
/// `[contact]` step and the `[simulation]` α, end, output interval and initial state.
pub fn contact_sim_config(model: &ContactModel) -> SimConfig {
    let mut c = crate::sim_config(&model.train);
    c.method = Method::Hht { dt_s: model.train.contact.dt_s, alpha: model.train.simulation.hht_alpha };
    c
}

/// A run of the contact model: recorded outputs and the load sharing over a window.
#[derive(Debug, Clone)]
pub struct ContactRun {
    /// Samples (from the window start on for dynamic runs).
    pub samples: Vec<ContactSample>,
    /// Load sharing over the window (drive flanks), or why it is undefined.
    pub sharing: Result<LoadSharing, AnalysisError>,
    /// Solver statistics (dynamic runs).
    pub outcome: Option<RunOutcome>,
    /// Total Newton iterations (quasi-static runs).
    pub static_iterations: u64,
}

impl ContactRun {
    /// Quasi-static solutions at `times` (increasing) and their load sharing (all samples).
    pub fn quasi_static(model: &ContactModel, times: &[f64]) -> Result<Self, ContactError> {
        let mut qs = QuasiStatic::new(model);
        let mut samples = Vec::with_capacity(times.len());
        let mut iterations = 0;
        for &t in times {
            qs.solve(t)?;
            iterations += u64::from(qs.iterations);
            samples.push(model.sample(t, qs.state().0, qs.flanks()));
        }
        if let Some(what) = crate::guard::contact_samples(&samples) {
            return Err(ContactError::NonFinite(what));
        }
        let end = times.last().map_or(0.0, |t| t * (1.0 + 1e-9) + 1e-12);
        let sharing = load_sharing(model, &samples, end);
        Ok(Self { samples, sharing, outcome: None, static_iterations: iterations })
    }

    /// Time integration with `config` from `start_s`; samples and load sharing over `window`
    /// (t₀ ≤ t < t₁).
    pub fn dynamic(
        model: &ContactModel,
        config: &SimConfig,
        start_s: f64,
        window: (f64, f64),
    ) -> Result<Self, ContactError> {
        let mut recorder = ContactRecorder::new(model, window.0);
        let outcome = simulate(model, config, start_s, &mut recorder)?;
        if let Some(what) = crate::guard::contact_samples(&recorder.samples) {
            return Err(ContactError::NonFinite(what));
        }
        let sharing = load_sharing(model, &recorder.samples, window.1);
        Ok(Self { samples: recorder.samples, sharing, outcome: Some(outcome), static_iterations: 0 })
    }

    /// True when a coast flank carried force in any sample.
    pub fn coast_contact_seen(&self) -> bool {
        self.samples.iter().any(|s| s.meshes.iter().any(|m| m.coast_force_n > 0.0))
    }
}

// The tooth-contact model as a second-order system of the shared HHT-α integrator (the
// dependency runs one way: contact uses solve).
impl crate::solve::SecondOrder for ContactEvaluator<'_> {
    fn dof_count(&self) -> usize {
        self.model().dof_count()
    }
    fn mass(&self) -> &[f64] {
        &self.model().mass
    }
    fn set_time(&mut self, t: f64) {
        ContactEvaluator::set_time(self, t);
    }
    fn internal_force(&mut self, q: &[f64], v: &[f64], out: &mut [f64]) {
        ContactEvaluator::internal_force(self, q, v, out);
    }
    fn loads(&self, out: &mut [f64]) {
        ContactEvaluator::loads(self, out);
    }
    fn linear_matrices(&self) -> Option<(&crate::math::Matrix, &crate::math::Matrix)> {
        None
    }
    fn structural_matrices(&self) -> (&crate::math::Matrix, &crate::math::Matrix) {
        let m = self.model();
        (&m.stiffness_structural, &m.damping_structural)
    }
    fn state_tangent(&mut self, a: f64, b: f64) -> crate::solve::LowRank<'_> {
        let (columns, weights) = ContactEvaluator::state_tangent(self, a, b);
        crate::solve::LowRank { columns, weights }
    }
    fn tangent_rank(&self) -> usize {
        self.model().flanks.len()
    }
    fn output_forces(&self, out: &mut [f64]) {
        for (f, s) in out.iter_mut().zip(self.flanks.chunks(2)) {
            *f = s[0].force_n;
        }
    }
    fn correction_m(&self, dq: &[f64]) -> f64 {
        ContactEvaluator::correction_m(self, dq)
    }
    fn step_limit_s(&self) -> Option<f64> {
        ContactEvaluator::step_limit_s(self)
    }
}

impl crate::solve::SampleSource for ContactSampler<'_> {
    fn emit(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        observer: &mut dyn crate::solve::Observer,
    ) -> crate::solve::Flow {
        ContactSampler::emit(self, t, q, v, observer)
    }
    fn forces_mut(&mut self) -> &mut [f64] {
        &mut self.forces
    }
    fn emit_evaluated(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        observer: &mut dyn crate::solve::Observer,
    ) -> crate::solve::Flow {
        ContactSampler::emit_evaluated(self, t, q, v, observer)
    }
    fn dof_name(&self, i: usize) -> String {
        ContactSampler::dof_name(self, i)
    }
}
