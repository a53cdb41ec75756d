//! HHT-α (Hilber–Hughes–Taylor) in second-order form, fixed step (MODEL.md §8.3).
//!
//! β = (1 − α)²/4, γ = ½ − α, α ∈ [−1/3, 0]. Predictor q̃ = qₙ + Δt vₙ + Δt²(½ − β) aₙ,
//! ṽ = vₙ + Δt (1 − γ) aₙ; corrector q = q̃ + β Δt² a, v = ṽ + γ Δt a. Balance:
//! M a + (1 + α) f(q, v, tₙ₊₁) − α f(qₙ, vₙ, tₙ) = (1 + α) F0(tₙ₊₁) − α F0(tₙ), solved by Newton on a
//! with the Jacobian J = M + (1 + α)(γ Δt C_T + β Δt² K_T). A linear constant-stiffness system
//! has a constant J: it is inverted once ([`DenseInverse`]) and each step is one product with
//! J⁻¹. Nonlinear laws iterate until β Δt² ‖Δa‖∞ < 10⁻¹² m. Their J = J₀ + G ΔW Gᵀ differs from a
//! matrix J₀ inverted once per step size (structure plus reference mesh weights) by one rank-one
//! term per mesh, so each iteration is solved by the Woodbury identity ([`Woodbury`]): one
//! product with J₀⁻¹ and a meshes × meshes system, exact to round-off. J is refactorised only when that small system is
//! ill-conditioned, or at every iteration on request ([`TangentUpdate::Refactorise`]). Models
//! whose columns g move with the state (tooth contact: the line of action turns) recompute
//! Z = J₀⁻¹ g for their active columns at each iteration. Piecewise-affine laws (contact loss,
//! backlash) stop as soon as a correction leaves every mesh on the affine piece whose tangent it
//! used: the force is then exactly that affine law and the correction exact. After an exact
//! correction (also the one iteration of an affine force) the model evaluates only its mesh laws
//! at the final state — the outputs and the pieces — and the internal force there follows from
//! the balance equation, (1+α)(f₁ − F0₁) = α (fₙ − F0ₙ) − M a₁: a step costs one internal-force
//! evaluation and one solve ([`TangentUpdate::Refactorise`] keeps main's path: LU solves, the
//! full iteration to the 10⁻¹² m tolerance and a second evaluation at the end of every step, as
//! the reference). α = 0 is Newmark's average acceleration,
//! which conserves energy for linear undamped systems; α < 0 damps unresolved stiff modes.
//!
//! The integrator is generic over a [`SecondOrder`] model, so the lumped model and the
//! tooth-contact model (CONTACT.md §6.4) share it. A model may ask for a shorter step while a
//! short event lasts ([`SecondOrder::step_limit_s`]); the step Δt is then cut into 2ᵏ equal
//! sub-steps, as after a Newton failure.

use super::integrate::{IntegrationError, RunStats, Stepper, TangentUpdate};
use super::model::SecondOrder;
use crate::math::{DenseInverse, LuWorkspace, Matrix, Woodbury};

const NEWTON_TOL_M: f64 = 1e-12;
const NEWTON_MAX: u32 = 40;
const MAX_PIECES: u32 = 256;
/// Sub-step levels: Δt / 2ᵏ for k = 0 … log₂ MAX_PIECES.
const LEVELS: usize = MAX_PIECES.trailing_zeros() as usize + 1;
/// Largest 1-norm condition number of the Woodbury capacitance matrix accepted: the identity may
/// lose that factor of accuracy, so 1e6 keeps ten significant digits; above it J is refactorised.
const MAX_CAPACITANCE_CONDITION: f64 = 1e6;

/// The Newton matrix of one step size h for a nonlinear model: J₀ = M + (1+α)(γ h C_s + β h² K_s)
/// + Σ w_ref g gᵀ factorised, and Z = J₀⁻¹ G for fixed columns.
struct Level {
    ready: bool,
    /// M + (1+α)(γ h C_s + β h² K_s).
    base: Matrix,
    /// Reference weights folded into J₀.
    w_ref: Vec<f64>,
    lu0: DenseInverse,
    woodbury: Woodbury,
}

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
    tangent: TangentUpdate,
    /// Nonlinear models: the Newton matrices per sub-step level (allocated up front, factorised
    /// on first use).
    levels: Vec<Level>,
    /// Weight changes ΔW = W − W_ref of the current iteration.
    dw: Vec<f64>,
    /// Affine pieces of the mesh laws at the tangent of the last correction.
    segments: Vec<u8>,
    /// The dense Newton matrix (refactorising path and fallback).
    jac: Matrix,
    /// LU of the constant J (linear model, reference path) or of `jac`.
    lu: LuWorkspace,
    /// The constant J of a linear model packed for its one solve per step (low-rank path).
    lu_linear: Option<DenseInverse>,
    q_tilde: Vec<f64>,
    v_tilde: Vec<f64>,
    f1: Vec<f64>,
    load1: Vec<f64>,
    r: Vec<f64>,
}

impl<M: SecondOrder> Hht<M> {
    /// HHT-α on `model` with (Δt, α) = `step` from (q₀, v₀) at time `t_start`.
    pub(crate) fn new(
        mut ev: M,
        step: (f64, f64),
        tangent: TangentUpdate,
        t_start: f64,
        q0: &[f64],
        v0: &[f64],
        stats: &mut RunStats,
    ) -> Result<Self, IntegrationError> {
        let (dt, alpha) = step;
        let n = ev.dof_count();
        let beta = (1.0 - alpha).powi(2) / 4.0;
        let gamma = 0.5 - alpha;
        let linear = ev.linear_matrices().is_some();
        let affine = ev.affine_in_state();
        let mut lu = LuWorkspace::new(n);
        let mut jac = Matrix::zeros(n, n);
        let mut levels = Vec::new();
        let mut lu_linear = None;
        if let Some((k, c)) = ev.linear_matrices() {
            // the meshes go in once: J = M + (1+α)(γΔt C + βΔt² K)
            iteration_base(
                ev.mass(),
                k,
                c,
                ((1.0 + alpha) * beta * dt * dt, (1.0 + alpha) * gamma * dt),
                &mut jac,
            );
            stats.factorizations += 1;
            let factored = if tangent == TangentUpdate::LowRank {
                let mut packed = DenseInverse::new(n);
                let ok = packed.factor(&jac);
                lu_linear = Some(packed);
                ok
            } else {
                lu.factor(&jac)
            };
            if !factored {
                return Err(IntegrationError::Singular { what: "HHT iteration".into(), t_s: t_start });
            }
        } else {
            let m = ev.tangent_rank();
            levels = (0..LEVELS)
                .map(|_| Level {
                    ready: false,
                    base: Matrix::zeros(n, n),
                    w_ref: vec![0.0; m],
                    lu0: DenseInverse::new(n),
                    woodbury: Woodbury::new(n, m),
                })
                .collect();
        }
        let dw = vec![0.0; ev.tangent_rank()];
        let segments = ev.affine_segments().map_or_else(Vec::new, <[u8]>::to_vec);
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
            tangent,
            levels,
            dw,
            segments,
            jac,
            lu,
            lu_linear,
            q_tilde: vec![0.0; n],
            v_tilde: vec![0.0; n],
            f1: vec![0.0; n],
            load1: vec![0.0; n],
            r: vec![0.0; n],
        })
    }

    /// (1+α) β h² and (1+α) γ h: the factors of K and C in the Newton matrix for step h.
    fn factors(&self, h: f64) -> (f64, f64) {
        ((1.0 + self.alpha) * self.beta * h * h, (1.0 + self.alpha) * self.gamma * h)
    }

    /// Builds and factorises J₀ of sub-step level `k` (h = Δt / 2ᵏ) on first use, with Z = J₀⁻¹ G
    /// when the columns are fixed.
    fn prepare_level(&mut self, k: usize, t: f64, stats: &mut RunStats) -> Result<(), IntegrationError> {
        if self.levels[k].ready {
            return Ok(());
        }
        let (kc, cc) = self.factors(self.dt / f64::from(1_u32 << k));
        let fixed = self.ev.fixed_columns();
        let level = &mut self.levels[k];
        let (ks, cs) = self.ev.structural_matrices();
        iteration_base(self.ev.mass(), ks, cs, (kc, cc), &mut level.base);
        if self.tangent == TangentUpdate::Refactorise {
            level.ready = true;
            return Ok(());
        }
        self.jac.copy_from(&level.base);
        if fixed {
            self.ev.reference_weights(kc, cc, &mut level.w_ref);
            let lr = self.ev.state_tangent(kc, cc);
            super::model::LowRank { columns: lr.columns, weights: &level.w_ref }.add_to(&mut self.jac);
        }
        stats.factorizations += 1;
        if !level.lu0.factor(&self.jac) {
            return Err(IntegrationError::Singular { what: "HHT iteration".into(), t_s: t });
        }
        if fixed {
            let lr = self.ev.state_tangent(kc, cc);
            for (j, g) in lr.columns.iter().enumerate() {
                level.woodbury.set_column(&level.lu0, j, &g.entries);
            }
            level.woodbury.set_products(lr.columns, |_| true);
        }
        level.ready = true;
        Ok(())
    }

    /// Solves J x = r in place (`self.r`) for the nonlinear Newton matrix of level `k` at the
    /// state of the last internal-force call: Woodbury on J₀, or refactorising J.
    fn solve_newton(&mut self, k: usize, t: f64, stats: &mut RunStats) -> Result<(), IntegrationError> {
        self.prepare_level(k, t, stats)?;
        let (kc, cc) = self.factors(self.dt / f64::from(1_u32 << k));
        let fixed = self.ev.fixed_columns();
        let level = &mut self.levels[k];
        let lr = self.ev.state_tangent(kc, cc);
        if self.tangent == TangentUpdate::LowRank {
            for ((d, &w), &w0) in self.dw.iter_mut().zip(lr.weights).zip(&level.w_ref) {
                *d = w - w0;
            }
            let wb = &mut level.woodbury;
            if !fixed {
                for (j, g) in lr.columns.iter().enumerate() {
                    if self.dw[j] != 0.0 {
                        wb.set_column(&level.lu0, j, &g.entries);
                    }
                }
                let dw = &self.dw;
                wb.set_products(lr.columns, |j| dw[j] != 0.0);
            }
            let solved =
                wb.solve(&mut level.lu0, lr.columns, &self.dw, MAX_CAPACITANCE_CONDITION, &mut self.r);
            if solved.is_some() {
                stats.low_rank_updates += 1;
                return Ok(());
            }
        }
        self.jac.copy_from(&level.base);
        lr.add_to(&mut self.jac);
        stats.factorizations += 1;
        if !self.lu.factor(&self.jac) {
            return Err(IntegrationError::Singular { what: "HHT iteration".into(), t_s: t });
        }
        self.lu.solve_in_place(&mut self.r);
        Ok(())
    }

    /// Advances the current state by h = Δt / 2ᵏ to time t1 (Newton on the acceleration).
    fn advance(&mut self, t1: f64, k: usize, stats: &mut RunStats) -> Result<(), IntegrationError> {
        let h = self.dt / f64::from(1_u32 << k);
        let (beta, gamma) = (self.beta, self.gamma);
        for i in 0..self.q.len() {
            self.q_tilde[i] = self.q[i] + h * self.v[i] + h * h * (0.5 - beta) * self.a[i];
            self.v_tilde[i] = self.v[i] + h * (1.0 - gamma) * self.a[i];
        }
        self.ev.set_time(t1);
        self.ev.loads(&mut self.load1);
        let mut a1 = std::mem::take(&mut self.a);
        let low_rank = self.tangent == TangentUpdate::LowRank;
        let mut iterations = 0;
        // the last correction was exact: f₁ follows from the balance equation
        let mut exact = false;
        let outcome = loop {
            self.residual(&a1, h, stats);
            iterations += 1;
            stats.newton_iterations += 1;
            if let Some(s) = self.ev.affine_segments() {
                self.segments.copy_from_slice(s);
            }
            self.r.iter_mut().for_each(|x| *x = -*x);
            if let (true, Some(lu)) = (low_rank, self.lu_linear.as_mut()) {
                lu.solve_in_place(&mut self.r);
            } else if self.linear {
                self.lu.solve_in_place(&mut self.r);
            } else if let Err(e) = self.solve_newton(k, t1, stats) {
                break Err(e);
            }
            for (ai, di) in a1.iter_mut().zip(&self.r) {
                *ai += di;
            }
            let correction = self.ev.correction_m(&self.r) * beta * h * h;
            if low_rank && (self.linear || self.affine) {
                exact = true;
                break Ok(());
            }
            if low_rank && self.pieces_kept(&a1, h, stats) {
                exact = true;
                break Ok(());
            }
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
            if exact {
                self.balanced_end(&a1, h);
            } else {
                // final state and its internal force
                self.residual(&a1, h, stats);
            }
            std::mem::swap(&mut self.f_n, &mut self.f1);
            std::mem::swap(&mut self.load_n, &mut self.load1);
        }
        self.a = a1;
        outcome
    }

    /// For a piecewise-affine force (contact loss, backlash): evaluates the mesh laws at the state
    /// of acceleration a₁ and tells whether every mesh stayed on the affine piece whose tangent
    /// the last correction used. The force is then exactly that affine law, so the correction was
    /// exact and Newton has converged. The check counts as a Newton iteration (the evaluation of
    /// the next residual, as on the reference path) but not as an internal-force evaluation.
    fn pieces_kept(&mut self, a1: &[f64], h: f64, stats: &mut RunStats) -> bool {
        if self.ev.affine_segments().is_none() {
            return false;
        }
        self.corrector(a1, h);
        self.ev.evaluate_outputs(&self.q, &self.v, &mut self.f1);
        stats.newton_iterations += 1;
        self.ev.affine_segments().is_some_and(|s| s == &self.segments[..])
    }

    /// The end of a step whose last correction was exact: the model evaluates its outputs at the
    /// final state (if [`Hht::pieces_kept`] has not), and the internal force follows from the
    /// balance equation, which the exact correction satisfies to round-off:
    /// (1+α)(f₁ − F0₁) = α (fₙ − F0ₙ) − M a₁. That saves the second internal-force evaluation.
    fn balanced_end(&mut self, a1: &[f64], h: f64) {
        if self.linear || self.affine {
            self.corrector(a1, h);
            self.ev.evaluate_outputs(&self.q, &self.v, &mut self.f1);
        }
        let al = self.alpha;
        let mass = self.ev.mass();
        for i in 0..a1.len() {
            self.f1[i] = self.load1[i] + (al * (self.f_n[i] - self.load_n[i]) - mass[i] * a1[i]) / (1.0 + al);
        }
    }

    /// q = q̃ + β h² a, q̇ = ṽ + γ h a: the corrector at acceleration a₁.
    fn corrector(&mut self, a1: &[f64], h: f64) {
        let (b2, g1) = (self.beta * h * h, self.gamma * h);
        for (i, &ai) in a1.iter().enumerate() {
            self.q[i] = self.q_tilde[i] + b2 * ai;
            self.v[i] = self.v_tilde[i] + g1 * ai;
        }
    }

    /// r = M a + (1+α) f(q(a), v(a), t₁) − α fₙ − (1+α) F0(t₁) + α F0ₙ, with q, v from the corrector.
    fn residual(&mut self, a1: &[f64], h: f64, stats: &mut RunStats) {
        self.corrector(a1, h);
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

    /// The last internal-force call of a step is at its final state (the residual that also
    /// gives f for the next step), so the model's mesh forces are those of the current state.
    fn evaluated_forces(&self, out: &mut [f64]) -> bool {
        self.ev.output_forces(out);
        true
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
            let level = pieces.trailing_zeros() as usize;
            let mut result = Ok(());
            for k in 0..pieces {
                result = self.advance(t0 + f64::from(k + 1) * h, level, stats);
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

/// out = M + kc K + cc C (M diagonal).
fn iteration_base(mass: &[f64], k: &Matrix, c: &Matrix, (kc, cc): (f64, f64), out: &mut Matrix) {
    for j in 0..mass.len() {
        for (i, &mi) in mass.iter().enumerate() {
            let m = if i == j { mi } else { 0.0 };
            out.set(i, j, m + kc * k.get(i, j) + cc * c.get(i, j));
        }
    }
}
