//! Quasi-static solution of the contact model (CONTACT.md §6.5), the oracle path.
//!
//! At a frozen time t the bodies turn with the nominal rates (θ̇_b = ρ_b Ω_I(t), no translation
//! rates), so the drivers' and couplings' dampers carry nothing and the contact dampers see only
//! the gap rate of the eccentricities at nominal speed (MODEL.md's c ė). Newton's method solves
//! F0(t) − f(q, q̇_nominal, t) = 0 with the matrix K_s + Σ k̃ g gᵀ, where k̃ is the flank's
//! contact tangent with a floor (the linear slice stiffness, or the IMPACT tangent at d_max) for
//! contacts that touch or are within 50 µm of touching, so that a chain that just touches is not
//! singular. Each update is limited to 20 µm in any r_b θ or translation (0.2 mm with IMPACT), so
//! that changes of the contact set cannot make Newton cycle. A solve starts from the previous
//! solution advanced by the nominal rotation; the first from the rigid nominal state, turned back
//! across the coast backlash (plus 30 µm) when the torque is reversed.

use super::evaluate::{ContactEvaluator, FlankState};
use super::model::ContactModel;
use super::ContactError;
use crate::math::{LuWorkspace, Matrix};
use crate::model::AnchorMode;

const MAX_ITERATIONS: u32 = 200;
/// Converged when an update is below this [m] (a few ulps of r_b θ at tens of radians).
const TOLERANCE_M: f64 = 2e-15;

/// Reusable quasi-static solver of one model.
pub struct QuasiStatic<'a> {
    ev: ContactEvaluator<'a>,
    q: Vec<f64>,
    v: Vec<f64>,
    f: Vec<f64>,
    r: Vec<f64>,
    tangent: Matrix,
    lu: LuWorkspace,
    last_time_s: Option<f64>,
    step_limit_m: f64,
    /// Newton iterations of the last solve.
    pub iterations: u32,
}

impl<'a> QuasiStatic<'a> {
    /// A solver for `model`, starting from its rigid nominal state.
    pub fn new(model: &'a ContactModel) -> Self {
        let n = model.dof_count();
        let impact = model.flanks.iter().any(|f| f.law.is_impact());
        Self {
            ev: ContactEvaluator::new(model),
            q: vec![0.0; n],
            v: vec![0.0; n],
            f: vec![0.0; n],
            r: vec![0.0; n],
            tangent: Matrix::zeros(n, n),
            lu: LuWorkspace::new(n),
            last_time_s: None,
            step_limit_m: if impact { 2e-4 } else { 2e-5 },
            iterations: 0,
        }
    }

    /// Solves at time t [s]; returns the coordinates q.
    pub fn solve(&mut self, t: f64) -> Result<&[f64], ContactError> {
        self.start(t);
        self.ev.set_time(t);
        let mut previous = f64::INFINITY;
        for iteration in 1..=MAX_ITERATIONS {
            self.iterations = iteration;
            let size = self.newton_step(t)?;
            let stalled = size < 1e-12 && size >= 0.5 * previous;
            if size < TOLERANCE_M || stalled {
                self.refresh();
                return Ok(&self.q);
            }
            previous = size;
        }
        Err(self.divergence(t, previous))
    }

    /// Why the iteration stopped: an update far beyond the distance all iterations can travel
    /// means an equilibrium the contact model cannot reach (the model's cause, named); anything
    /// else is a true non-convergence.
    fn divergence(&self, t: f64, step_m: f64) -> ContactError {
        let travel_m = f64::from(MAX_ITERATIONS) * self.step_limit_m;
        if step_m > 10.0 * travel_m {
            let model = self.ev.model();
            let torque_nm = model.loads.iter().map(|l| l.1.abs()).fold(0.0, f64::max);
            let softest = crate::diagnose::softest_spring(&model.layout);
            return ContactError::FarEquilibrium { t_s: t, distance_m: step_m, travel_m, softest, torque_nm };
        }
        ContactError::StaticDiverged { t_s: t, iterations: MAX_ITERATIONS, step_m }
    }

    /// Initial guess at t: the previous solution turned on by the nominal rotation, or the rigid
    /// nominal state (with the reverse-torque pre-turn).
    fn start(&mut self, t: f64) {
        let model = self.ev.model();
        let (qn, vn) = model.nominal_state(t);
        self.v.copy_from_slice(&vn);
        match self.last_time_s {
            Some(t0) => {
                let turn = model.drive.input_angle_rad(t) - model.drive.input_angle_rad(t0);
                for (b, body) in model.bodies.iter().enumerate() {
                    self.q[4 * b] += body.speed_ratio * turn;
                }
            }
            None => {
                self.q.copy_from_slice(&qn);
                if torque_reversed(model) {
                    pre_turn(model, &mut self.q);
                }
            }
        }
        self.last_time_s = Some(t);
    }

    /// One limited Newton update; returns its size [m].
    fn newton_step(&mut self, t: f64) -> Result<f64, ContactError> {
        let model = self.ev.model();
        self.ev.internal_force(&self.q, &self.v, &mut self.f);
        self.ev.loads(&mut self.r);
        for (r, f) in self.r.iter_mut().zip(&self.f) {
            *r -= f;
        }
        self.tangent.copy_from(&model.stiffness_structural);
        self.ev.add_static_tangent(&mut self.tangent);
        if !self.lu.factor(&self.tangent) {
            return Err(ContactError::StaticSingular { t_s: t });
        }
        self.lu.solve_in_place(&mut self.r);
        let size = self.ev.correction_m(&self.r);
        let scale = if size > self.step_limit_m { self.step_limit_m / size } else { 1.0 };
        for (q, d) in self.q.iter_mut().zip(&self.r) {
            *q += scale * d;
        }
        Ok(size)
    }

    /// Re-evaluates the flank states at the converged state.
    fn refresh(&mut self) {
        self.ev.internal_force(&self.q, &self.v, &mut self.f);
    }

    /// The solution (q, q̇) of the last solve.
    pub fn state(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.v)
    }

    /// Mesh-flank states at the last solution.
    pub fn flanks(&self) -> &[FlankState] {
        &self.ev.flanks
    }

    /// Restarts the next solve from the rigid nominal state.
    pub fn reset(&mut self) {
        self.last_time_s = None;
    }
}

/// True when the applied torque drives the coast flanks (negative input torque, or a negative
/// load torque in `RingAnchored`).
fn torque_reversed(model: &ContactModel) -> bool {
    let t = &model.train;
    match t.anchor {
        AnchorMode::RingAnchored => t.load_torque_nm < 0.0,
        _ => t.input_torque_nm < 0.0,
    }
}

/// §6.5: turn the ring by −(j_bt^c + 30 µm)/r_bI^c and the sun by −(j_bt^c + 30 µm)/r_bS^c.
fn pre_turn(model: &ContactModel, q: &mut [f64]) {
    for (stage, body) in [(0, 0), (1, 1)] {
        let flank =
            model.flanks.iter().find(|f| f.pair.stage == stage && f.pair.flank == crate::gear::Flank::Coast);
        if let Some(f) = flank {
            let p = &f.pair;
            let j = (p.teeth_a.thinning_m + p.teeth_b.thinning_m)
                * p.teeth_a.sides[p.side_a].pressure_angle_rad.cos();
            let rb = model.bodies[body].teeth.sides
                [model.bodies[body].teeth.side_of(crate::gear::Flank::Coast)]
            .base_radius_m;
            q[4 * body] -= (j + 3e-5) / rb;
        }
    }
}
