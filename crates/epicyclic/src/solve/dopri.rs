//! Dormand–Prince 5(4), the method of MATLAB's ode45 and scipy's RK45, on the first-order form
//! y = (q, q̇), ẏ = (q̇, M⁻¹ (F0(t) − f(q, q̇, t))).
//!
//! Error control as in scipy: the local error estimate h Σ Eᵢ kᵢ is measured in the RMS norm
//! scaled by atol + rtol · max(|yₙ|, |yₙ₊₁|); a step is accepted when that norm is ≤ 1 and the next
//! step is h · clamp(0.9 · err^(−1/5), 0.2, 10). The first step follows Hairer's / scipy's
//! heuristic. Dense output uses Shampine's fourth-order continuous extension (FSAL: seven stages
//! per step, six new right-hand sides). Explicit: on the stiff default model (supports up to
//! 2e13 N/m, modes up to ≈ 285 kHz) the step is limited by stability to a few µs.

use super::integrate::{IntegrationError, RunStats, Stepper};
use crate::assembly::{Evaluator, System};

const C: [f64; 6] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0];
const A: [[f64; 5]; 6] = [
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0],
];
const B: [f64; 6] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0];
const E: [f64; 7] =
    [-71.0 / 57600.0, 0.0, 71.0 / 16695.0, -71.0 / 1920.0, 17253.0 / 339200.0, -22.0 / 525.0, 1.0 / 40.0];
const P: [[f64; 4]; 7] = [
    [1.0, -8048581381.0 / 2820520608.0, 8663915743.0 / 2820520608.0, -12715105075.0 / 11282082432.0],
    [0.0, 0.0, 0.0, 0.0],
    [0.0, 131558114200.0 / 32700410799.0, -68118460800.0 / 10900136933.0, 87487479700.0 / 32700410799.0],
    [0.0, -1754552775.0 / 470086768.0, 14199869525.0 / 1410260304.0, -10690763975.0 / 1880347072.0],
    [0.0, 127303824393.0 / 49829197408.0, -318862633887.0 / 49829197408.0, 701980252875.0 / 199316789632.0],
    [0.0, -282668133.0 / 205662961.0, 2019193451.0 / 616988883.0, -1453857185.0 / 822651844.0],
    [0.0, 40617522.0 / 29380423.0, -110615467.0 / 29380423.0, 69997945.0 / 29380423.0],
];
const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

/// Tolerances and step limits.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Params {
    pub rtol: f64,
    pub atol: f64,
    pub fixed_step_s: Option<f64>,
    pub max_step_s: Option<f64>,
    pub min_step_s: f64,
}

pub(crate) struct DormandPrince<'a> {
    ev: Evaluator<'a>,
    p: Params,
    n: usize,
    t: f64,
    t_prev: f64,
    h: f64,
    y: Vec<f64>,
    y_prev: Vec<f64>,
    y_new: Vec<f64>,
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    force: Vec<f64>,
    load: Vec<f64>,
    initialised: bool,
    next_factor: f64,
}

impl<'a> DormandPrince<'a> {
    pub(crate) fn new(system: &'a System, p: Params, q0: &[f64], v0: &[f64], stats: &mut RunStats) -> Self {
        let n = system.dof_count();
        let mut y = q0.to_vec();
        y.extend_from_slice(v0);
        let k = std::array::from_fn(|_| vec![0.0; 2 * n]);
        let mut s = Self {
            ev: Evaluator::new(system),
            p,
            n,
            t: 0.0,
            t_prev: 0.0,
            h: 0.0,
            y_prev: y.clone(),
            y_new: y.clone(),
            y,
            k,
            stage: vec![0.0; 2 * n],
            force: vec![0.0; n],
            load: vec![0.0; n],
            initialised: false,
            next_factor: 1.0,
        };
        let mut k0 = std::mem::take(&mut s.k[0]);
        s.rhs(0.0, &s.y.clone(), &mut k0, stats);
        s.k[0] = k0;
        s
    }

    /// out = ẏ(t, y).
    fn rhs(&mut self, t: f64, y: &[f64], out: &mut [f64], stats: &mut RunStats) {
        let n = self.n;
        let (q, v) = y.split_at(n);
        self.ev.set_time(t);
        self.ev.internal_force(q, v, &mut self.force);
        self.ev.loads(&mut self.load);
        stats.rhs_evaluations += 1;
        let mass = &self.ev.system().mass;
        out[..n].copy_from_slice(v);
        for i in 0..n {
            out[n + i] = (self.load[i] - self.force[i]) / mass[i];
        }
    }

    fn scale(&self, a: f64, b: f64) -> f64 {
        self.p.atol + self.p.rtol * a.abs().max(b.abs())
    }

    fn rms(&self, v: impl Iterator<Item = f64>) -> f64 {
        let (sum, count) = v.fold((0.0, 0usize), |(s, c), x| (s + x * x, c + 1));
        (sum / count.max(1) as f64).sqrt()
    }

    /// Initial step of Hairer et al. (II.4), as in scipy's `select_initial_step`.
    fn initial_step(&mut self, t_limit: f64, stats: &mut RunStats) -> f64 {
        let y = self.y.clone();
        let f0 = self.k[0].clone();
        let scale: Vec<f64> = y.iter().map(|&yi| self.scale(yi, yi)).collect();
        let d0 = self.rms(y.iter().zip(&scale).map(|(a, s)| a / s));
        let d1 = self.rms(f0.iter().zip(&scale).map(|(a, s)| a / s));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }.min(t_limit - self.t);
        let y1: Vec<f64> = y.iter().zip(&f0).map(|(a, f)| a + h0 * f).collect();
        let mut f1 = vec![0.0; y.len()];
        self.rhs(self.t + h0, &y1, &mut f1, stats);
        let d2 = self.rms(f1.iter().zip(&f0).zip(&scale).map(|((a, b), s)| (a - b) / s)) / h0;
        let h1 =
            if d1 <= 1e-15 && d2 <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(0.2) };
        (100.0 * h0).min(h1)
    }

    /// One trial step of size h from (t, y): stages into k[1..7], solution into y_new; returns the
    /// scaled error norm.
    fn trial(&mut self, h: f64, stats: &mut RunStats) -> f64 {
        let m = 2 * self.n;
        for s in 1..6 {
            for i in 0..m {
                let mut acc = self.y[i];
                for (j, a) in A[s].iter().enumerate().take(s) {
                    acc += h * a * self.k[j][i];
                }
                self.stage[i] = acc;
            }
            let (t, stage) = (self.t + C[s] * h, std::mem::take(&mut self.stage));
            let mut ks = std::mem::take(&mut self.k[s]);
            self.rhs(t, &stage, &mut ks, stats);
            self.k[s] = ks;
            self.stage = stage;
        }
        for i in 0..m {
            let mut acc = self.y[i];
            for (j, b) in B.iter().enumerate() {
                acc += h * b * self.k[j][i];
            }
            self.y_new[i] = acc;
        }
        let (t1, y_new) = (self.t + h, std::mem::take(&mut self.y_new));
        let mut k6 = std::mem::take(&mut self.k[6]);
        self.rhs(t1, &y_new, &mut k6, stats);
        self.k[6] = k6;
        self.y_new = y_new;
        let errs = (0..m).map(|i| {
            let e: f64 = (0..7).map(|j| E[j] * self.k[j][i]).sum::<f64>() * h;
            e / self.scale(self.y[i], self.y_new[i])
        });
        self.rms(errs)
    }

    fn accept(&mut self, h: f64) {
        self.t_prev = self.t;
        self.t += h;
        self.h = h;
        std::mem::swap(&mut self.y_prev, &mut self.y);
        self.y.copy_from_slice(&self.y_new);
        // the stages stay in k for dense output; the next step moves k7 to k1 (FSAL)
    }
}

impl Stepper for DormandPrince<'_> {
    fn time(&self) -> f64 {
        self.t
    }

    fn state(&self) -> (&[f64], &[f64]) {
        self.y.split_at(self.n)
    }

    fn step(&mut self, t_limit: f64, stats: &mut RunStats) -> Result<(), IntegrationError> {
        if self.initialised {
            // FSAL: the last stage of the previous step is the first of this one
            let last = std::mem::take(&mut self.k[6]);
            self.k[6] = std::mem::replace(&mut self.k[0], last);
        }
        let remaining = t_limit - self.t;
        if let Some(h) = self.p.fixed_step_s {
            let h = h.min(remaining);
            self.trial(h, stats);
            self.accept(h);
            self.initialised = true;
            stats.accepted_steps += 1;
            return Ok(());
        }
        let mut h =
            if self.initialised { self.h * self.next_factor } else { self.initial_step(t_limit, stats) };
        self.initialised = true;
        loop {
            if let Some(hmax) = self.p.max_step_s {
                h = h.min(hmax);
            }
            h = h.min(remaining);
            let floor = self.p.min_step_s.max(10.0 * f64::EPSILON * self.t.abs());
            if h < floor && h < remaining {
                return Err(IntegrationError::StepTooSmall { t_s: self.t, h_s: h, min_s: floor });
            }
            let err = self.trial(h, stats);
            if err <= 1.0 && err.is_finite() {
                let factor = if err == 0.0 { MAX_FACTOR } else { (SAFETY * err.powf(-0.2)).min(MAX_FACTOR) };
                self.accept(h);
                self.next_factor = factor;
                stats.accepted_steps += 1;
                return Ok(());
            }
            stats.rejected_steps += 1;
            let factor = if err.is_finite() { (SAFETY * err.powf(-0.2)).max(MIN_FACTOR) } else { MIN_FACTOR };
            h *= factor;
        }
    }

    fn dense(&self, t: f64, q: &mut [f64], v: &mut [f64]) {
        let h = self.h;
        let x = if h > 0.0 { (t - self.t_prev) / h } else { 1.0 };
        let pw = [x, x * x, x * x * x, x * x * x * x];
        let coef: [f64; 7] = std::array::from_fn(|j| (0..4).map(|c| P[j][c] * pw[c]).sum::<f64>() * h);
        let n = self.n;
        for i in 0..2 * n {
            let mut acc = self.y_prev[i];
            for (j, c) in coef.iter().enumerate() {
                acc += c * self.k[j][i];
            }
            if i < n {
                q[i] = acc;
            } else {
                v[i - n] = acc;
            }
        }
    }
}
