//! HHT-α (Hilber–Hughes–Taylor) in second-order form, fixed step (MODEL.md §8.3).
//!
//! β = (1 − α)²/4, γ = ½ − α, α ∈ [−1/3, 0]. Predictor q̃ = qₙ + Δt vₙ + Δt²(½ − β) aₙ,
//! ṽ = vₙ + Δt (1 − γ) aₙ; corrector q = q̃ + β Δt² a, v = ṽ + γ Δt a. Balance:
//! M a + (1 + α) f(q, v, tₙ₊₁) − α f(qₙ, vₙ, tₙ) = (1 + α) F0(tₙ₊₁) − α F0(tₙ), solved by Newton on a
//! with the Jacobian J = M + (1 + α)(γ Δt C_T + β Δt² K_T). A linear constant-stiffness system
//! has a constant J: it is factorised once and each step is one solve. Nonlinear laws refactorise
//! J at every iteration until β Δt² ‖Δa‖∞ < 10⁻¹² m. α = 0 is Newmark's average acceleration,
//! which conserves energy for linear undamped systems; α < 0 damps unresolved stiff modes.
//!
//! The integrator is generic over a [`SecondOrder`] model, so the lumped model and the
//! tooth-contact model (CONTACT.md §6.4) share it. A model may ask for a shorter step while a
//! short event lasts ([`SecondOrder::step_limit_s`]); the step Δt is then cut into 2ᵏ equal
//! sub-steps, as after a Newton failure.

use super::integrate::{IntegrationError, RunStats, SecondOrder, Stepper};
use crate::math::{LuWorkspace, Matrix};

const NEWTON_TOL_M: f64 = 1e-12;
const NEWTON_MAX: u32 = 40;
const MAX_PIECES: u32 = 256;

pub(crate) struct Hht<M: SecondOrder> {
    ev: M,
    dt: f64,
    alpha: f64,
    beta: f64,
    gamma: f64,
    linear: bool,
    /// f affine in the state (linear law, time-varying stiffness): one iteration per step.
    affine: bool,
    t_start: f64,
    n_steps: u64,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    q_prev: Vec<f64>,
    v_prev: Vec<f64>,
    a_prev: Vec<f64>,
    f_prev: Vec<f64>,
    load_prev: Vec<f64>,
    /// Internal force f and loads F0 at the current time.
    f_n: Vec<f64>,
    load_n: Vec<f64>,
    base: Matrix,
    jac: Matrix,
    lu: LuWorkspace,
    q_tilde: Vec<f64>,
    v_tilde: Vec<f64>,
    f1: Vec<f64>,
    load1: Vec<f64>,
    r: Vec<f64>,
}

impl<M: SecondOrder> Hht<M> {
    /// HHT-α on `model` with step `dt` from (q₀, v₀) at time `t_start`.
    pub(crate) fn new(
        mut ev: M,
        dt: f64,
        alpha: f64,
        t_start: f64,
        q0: &[f64],
        v0: &[f64],
        stats: &mut RunStats,
    ) -> Result<Self, IntegrationError> {
        let n = ev.dof_count();
        let beta = (1.0 - alpha).powi(2) / 4.0;
        let gamma = 0.5 - alpha;
        // base = M + (1+α)(γΔt C_s + βΔt² K_s); for a linear system the meshes go in once
        let mut base = Matrix::zeros(n, n);
        let (kc, cc) = ((1.0 + alpha) * beta * dt * dt, (1.0 + alpha) * gamma * dt);
        let linear = ev.linear_matrices().is_some();
        let affine = ev.affine_in_state();
        let (ks, cs) = ev.linear_matrices().unwrap_or_else(|| ev.structural_matrices());
        let mass = ev.mass();
        for j in 0..n {
            for (i, &mi) in mass.iter().enumerate() {
                let m = if i == j { mi } else { 0.0 };
                base.set(i, j, m + kc * ks.get(i, j) + cc * cs.get(i, j));
            }
        }
        let mut lu = LuWorkspace::new(n);
        if linear {
            stats.factorizations += 1;
            if !lu.factor(&base) {
                return Err(IntegrationError::Singular { what: "HHT iteration".into(), t_s: t_start });
            }
        }
        // a₀ = M⁻¹ (F0(t₀) − f(q₀, v₀, t₀))
        let mut f_n = vec![0.0; n];
        let mut load_n = vec![0.0; n];
        ev.set_time(t_start);
        ev.internal_force(q0, v0, &mut f_n);
        stats.rhs_evaluations += 1;
        ev.loads(&mut load_n);
        let mass = ev.mass();
        let a: Vec<f64> = (0..n).map(|i| (load_n[i] - f_n[i]) / mass[i]).collect();
        Ok(Self {
            ev,
            dt,
            alpha,
            beta,
            gamma,
            linear,
            affine,
            t_start,
            n_steps: 0,
            q: q0.to_vec(),
            v: v0.to_vec(),
            a: a.clone(),
            q_prev: q0.to_vec(),
            v_prev: v0.to_vec(),
            a_prev: a,
            f_prev: f_n.clone(),
            load_prev: load_n.clone(),
            f_n,
            load_n,
            jac: base.clone(),
            base,
            lu,
            q_tilde: vec![0.0; n],
            v_tilde: vec![0.0; n],
            f1: vec![0.0; n],
            load1: vec![0.0; n],
            r: vec![0.0; n],
        })
    }

    /// Advances the current state by h to time t1 (Newton on the acceleration).
    fn advance(&mut self, t1: f64, h: f64, stats: &mut RunStats) -> Result<(), IntegrationError> {
        let (beta, gamma) = (self.beta, self.gamma);
        for i in 0..self.q.len() {
            self.q_tilde[i] = self.q[i] + h * self.v[i] + h * h * (0.5 - beta) * self.a[i];
            self.v_tilde[i] = self.v[i] + h * (1.0 - gamma) * self.a[i];
        }
        self.ev.set_time(t1);
        self.ev.loads(&mut self.load1);
        let mut a1 = std::mem::take(&mut self.a);
        let mut iterations = 0;
        let outcome = loop {
            self.residual(&a1, h, stats);
            iterations += 1;
            stats.newton_iterations += 1;
            if !self.linear {
                self.jac.copy_from(&self.base);
                self.add_scaled_mass_and_structure(h);
                let (kc, cc) = ((1.0 + self.alpha) * beta * h * h, (1.0 + self.alpha) * gamma * h);
                self.ev.add_state_tangent(kc, cc, &mut self.jac);
                stats.factorizations += 1;
                if !self.lu.factor(&self.jac) {
                    break Err(IntegrationError::Singular { what: "HHT iteration".into(), t_s: t1 });
                }
            }
            self.r.iter_mut().for_each(|x| *x = -*x);
            self.lu.solve_in_place(&mut self.r);
            for (ai, di) in a1.iter_mut().zip(&self.r) {
                *ai += di;
            }
            let correction = self.ev.correction_m(&self.r) * beta * h * h;
            if self.linear || self.affine || correction < NEWTON_TOL_M {
                break Ok(());
            }
            if iterations >= NEWTON_MAX || !correction.is_finite() {
                break Err(IntegrationError::NewtonDiverged {
                    t_s: t1,
                    iterations,
                    correction_m: correction,
                });
            }
        };
        if outcome.is_ok() {
            // final state and its internal force
            self.residual(&a1, h, stats);
            std::mem::swap(&mut self.f_n, &mut self.f1);
            std::mem::swap(&mut self.load_n, &mut self.load1);
        }
        self.a = a1;
        outcome
    }

    /// For a nonlinear system `base` holds M only when sub-stepping changes h; adds the
    /// structural part (1+α)(γ h C_s + β h² K_s) for the step h.
    fn add_scaled_mass_and_structure(&mut self, h: f64) {
        if h == self.dt {
            return;
        }
        let (ks_m, cs_m) = self.ev.structural_matrices();
        let n = self.q.len();
        let al = 1.0 + self.alpha;
        let (kc, cc) = (al * self.beta * h * h, al * self.gamma * h);
        let (kd, cd) = (al * self.beta * self.dt * self.dt, al * self.gamma * self.dt);
        for j in 0..n {
            for i in 0..n {
                let ks = ks_m.get(i, j);
                let cs = cs_m.get(i, j);
                self.jac.add(i, j, (kc - kd) * ks + (cc - cd) * cs);
            }
        }
    }

    /// r = M a + (1+α) f(q(a), v(a), t₁) − α fₙ − (1+α) F0(t₁) + α F0ₙ, with q, v from the corrector.
    fn residual(&mut self, a1: &[f64], h: f64, stats: &mut RunStats) {
        let (b2, g1) = (self.beta * h * h, self.gamma * h);
        for (i, &ai) in a1.iter().enumerate() {
            self.q[i] = self.q_tilde[i] + b2 * ai;
            self.v[i] = self.v_tilde[i] + g1 * ai;
        }
        self.ev.internal_force(&self.q, &self.v, &mut self.f1);
        stats.rhs_evaluations += 1;
        let al = self.alpha;
        let mass = self.ev.mass();
        for (i, (r, &ai)) in self.r.iter_mut().zip(a1).enumerate() {
            *r = mass[i] * ai + (1.0 + al) * (self.f1[i] - self.load1[i])
                - al * (self.f_n[i] - self.load_n[i]);
        }
    }
}

impl<M: SecondOrder> Stepper for Hht<M> {
    fn time(&self) -> f64 {
        self.t_start + self.n_steps as f64 * self.dt
    }

    fn state(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.v)
    }

    /// One step of Δt. When Newton's method fails on a non-smooth law (contact onset or loss inside
    /// the step), the step is retried as 2, 4, … up to 256 equal sub-steps from the same start.
    fn step(&mut self, _t_limit: f64, stats: &mut RunStats) -> Result<(), IntegrationError> {
        let t0 = self.time();
        self.q_prev.copy_from_slice(&self.q);
        self.v_prev.copy_from_slice(&self.v);
        self.a_prev.copy_from_slice(&self.a);
        self.f_prev.copy_from_slice(&self.f_n);
        self.load_prev.copy_from_slice(&self.load_n);
        let mut pieces: u32 = match self.ev.step_limit_s() {
            Some(limit) if limit < self.dt => {
                ((self.dt / limit).ceil() as u32).next_power_of_two().min(MAX_PIECES)
            }
            _ => 1,
        };
        loop {
            let h = self.dt / f64::from(pieces);
            let mut result = Ok(());
            for k in 0..pieces {
                result = self.advance(t0 + f64::from(k + 1) * h, h, stats);
                if result.is_err() {
                    break;
                }
            }
            match result {
                Ok(()) => break,
                Err(e) if self.linear || pieces >= MAX_PIECES => return Err(e),
                Err(_) => {
                    self.q.copy_from_slice(&self.q_prev);
                    self.v.copy_from_slice(&self.v_prev);
                    self.a.copy_from_slice(&self.a_prev);
                    self.f_n.copy_from_slice(&self.f_prev);
                    self.load_n.copy_from_slice(&self.load_prev);
                    pieces *= 2;
                    stats.rejected_steps += 1;
                }
            }
        }
        self.n_steps += 1;
        stats.accepted_steps += 1;
        Ok(())
    }

    /// Cubic Hermite interpolation of q (from q, v at both ends) and of v (from v, a).
    fn dense(&self, t: f64, q: &mut [f64], v: &mut [f64]) {
        let t1 = self.time();
        let t0 = t1 - self.dt;
        let h = self.dt;
        let s = ((t - t0) / h).clamp(0.0, 1.0);
        let (h00, h10, h01, h11) = (
            2.0 * s.powi(3) - 3.0 * s * s + 1.0,
            s.powi(3) - 2.0 * s * s + s,
            -2.0 * s.powi(3) + 3.0 * s * s,
            s.powi(3) - s * s,
        );
        for i in 0..q.len() {
            q[i] = h00 * self.q_prev[i] + h10 * h * self.v_prev[i] + h01 * self.q[i] + h11 * h * self.v[i];
            v[i] = h00 * self.v_prev[i] + h10 * h * self.a_prev[i] + h01 * self.v[i] + h11 * h * self.a[i];
        }
    }
}
