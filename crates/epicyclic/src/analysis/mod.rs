//! Load sharing (MODEL.md §9): instantaneous load-sharing coefficients
//! `Ω_{k,i}(t) = N F_{k,i}(t) / Σ_j F_{k,j}(t)`, the stage LSC `Ω_k = max_i max_{t∈W} Ω_{k,i}(t)`,
//! per-star extremes, mean forces against the analytic mean of §4.8 and the output torque.
//!
//! Input is a sampled mesh-force history over a window of whole periods; when the history is
//! known in closed form (the exact periodic solution), [`LoadSharing::refine`] polishes every
//! sampled extremum by a golden-section search on the continuous function, so the stage LSC does
//! not depend on the sampling density.

use crate::assembly::System;

mod pin_load;
pub use pin_load::{pin_load_sharing, pin_load_sharing_from, tangential_bearing_elements, PinLoadSharing};

/// Errors of the analysis layer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// Σ_j F_{k,j} ≤ 0 at some sample: the LSC is undefined there.
    #[error("load sharing of {stage} is undefined at t = {} s: the total mesh force {} N is not positive (the tooth errors' forces outweigh the transmitted load, or no load is transmitted)", crate::model::human_number(*t_s), crate::model::human_number(*total_n))]
    UndefinedLsc {
        /// Stage name.
        stage: String,
        /// Time of the offending sample [s].
        t_s: f64,
        /// Total force there [N].
        total_n: f64,
    },
    /// Not enough samples.
    #[error("load sharing needs at least one sample with one force per mesh")]
    Empty,
}

/// Load sharing of one stage over the analysis window.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StageSharing {
    /// Stage name.
    pub name: String,
    /// Stage LSC Ω_k: the largest instantaneous LSC of any star in the window.
    pub lsc: f64,
    /// Largest instantaneous LSC of each star.
    pub star_max: Vec<f64>,
    /// Time of each star's largest LSC [s].
    pub star_max_time_s: Vec<f64>,
    /// Smallest instantaneous LSC of each star.
    pub star_min: Vec<f64>,
    /// Time of each star's smallest LSC [s].
    pub star_min_time_s: Vec<f64>,
    /// Window mean of each star's mesh force [N].
    pub mean_force_n: Vec<f64>,
    /// Largest mesh force of each star [N].
    pub max_force_n: Vec<f64>,
    /// Analytic mean force of the error-free train, F̄ [N].
    pub nominal_force_n: f64,
    /// Alternative definition N max F / Σ⟨F⟩ (labelled "peak" LSC).
    pub peak_lsc: f64,
}

/// Load sharing of every stage plus the output torque.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LoadSharing {
    /// One entry per stage.
    pub stages: Vec<StageSharing>,
    /// Window mean of the torque the meshes deliver to the output member [N·m].
    pub mean_output_torque_nm: f64,
    /// Analysis window [s].
    pub window_s: (f64, f64),
}

/// Instantaneous LSC of star `i` among `forces` of one stage.
fn lsc(forces: &[f64], i: usize) -> f64 {
    forces.len() as f64 * forces[i] / forces.iter().sum::<f64>()
}

impl LoadSharing {
    /// Load sharing from samples `forces[s][m]` at `times[s]` (a window of whole periods,
    /// uniformly sampled without the end point, so sample means are window means).
    pub fn from_samples(system: &System, times: &[f64], forces: &[Vec<f64>]) -> Result<Self, AnalysisError> {
        if times.is_empty() || forces.len() != times.len() {
            return Err(AnalysisError::Empty);
        }
        let stages = system
            .stages
            .iter()
            .map(|stage| stage_sharing(stage, times, forces))
            .collect::<Result<Vec<_>, _>>()?;
        let torque: f64 = forces.iter().map(|f| system.output_torque_nm(f)).sum::<f64>() / times.len() as f64;
        let dt = if times.len() > 1 { times[1] - times[0] } else { 0.0 };
        Ok(Self { stages, mean_output_torque_nm: torque, window_s: (times[0], times[times.len() - 1] + dt) })
    }

    /// Polishes each sampled extremum of the instantaneous LSC and of the mesh forces with a
    /// golden-section search on the continuous history `forces_at(t, out)`, within one sample
    /// spacing `dt` on either side of the sampled extremum.
    pub fn refine(&mut self, system: &System, dt: f64, forces_at: impl Fn(f64, &mut [f64])) {
        let mut buf = vec![0.0; system.meshes.len()];
        let mut eval = |t: f64, stage: usize, star: usize| -> (f64, f64) {
            forces_at(t, &mut buf);
            let idx = &system.stages[stage].meshes;
            let f: Vec<f64> = idx.iter().map(|&m| buf[m]).collect();
            (lsc(&f, star), f[star])
        };
        for (k, s) in self.stages.iter_mut().enumerate() {
            for i in 0..s.star_max.len() {
                let (t, v) = golden_max(s.star_max_time_s[i], dt, |t| eval(t, k, i).0);
                if v > s.star_max[i] {
                    s.star_max[i] = v;
                    s.star_max_time_s[i] = t;
                }
                let (t, v) = golden_max(s.star_min_time_s[i], dt, |t| -eval(t, k, i).0);
                if -v < s.star_min[i] {
                    s.star_min[i] = -v;
                    s.star_min_time_s[i] = t;
                }
            }
            s.lsc = s.star_max.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            for i in 0..s.max_force_n.len() {
                // the force maximum is near the LSC maximum in the quasi-static regime, but search
                // from the sampled force maximum to be safe
                let t0 = s.star_max_time_s[i];
                let (_, v) = golden_max(t0, dt, |t| eval(t, k, i).1);
                s.max_force_n[i] = s.max_force_n[i].max(v);
            }
            let total_mean: f64 = s.mean_force_n.iter().sum();
            let fmax = s.max_force_n.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            s.peak_lsc = s.mean_force_n.len() as f64 * fmax / total_mean;
        }
    }
}

fn stage_sharing(
    stage: &crate::assembly::Stage,
    times: &[f64],
    forces: &[Vec<f64>],
) -> Result<StageSharing, AnalysisError> {
    let n = stage.meshes.len();
    let mut star_max = vec![f64::NEG_INFINITY; n];
    let mut star_min = vec![f64::INFINITY; n];
    let mut tmax = vec![times[0]; n];
    let mut tmin = vec![times[0]; n];
    let mut sum = vec![0.0; n];
    let mut fmax = vec![f64::NEG_INFINITY; n];
    let mut f = vec![0.0; n];
    for (&t, row) in times.iter().zip(forces) {
        for (j, &m) in stage.meshes.iter().enumerate() {
            f[j] = row[m];
        }
        let total: f64 = f.iter().sum();
        if total.is_nan() || total <= 0.0 {
            return Err(AnalysisError::UndefinedLsc { stage: stage.name.clone(), t_s: t, total_n: total });
        }
        for i in 0..n {
            let o = lsc(&f, i);
            if o > star_max[i] {
                star_max[i] = o;
                tmax[i] = t;
            }
            if o < star_min[i] {
                star_min[i] = o;
                tmin[i] = t;
            }
            sum[i] += f[i];
            fmax[i] = fmax[i].max(f[i]);
        }
    }
    let mean_force_n: Vec<f64> = sum.iter().map(|s| s / times.len() as f64).collect();
    let total_mean: f64 = mean_force_n.iter().sum();
    let peak = fmax.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Ok(StageSharing {
        name: stage.name.clone(),
        lsc: star_max.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        star_max,
        star_max_time_s: tmax,
        star_min,
        star_min_time_s: tmin,
        mean_force_n,
        max_force_n: fmax,
        nominal_force_n: stage.nominal_force_n,
        peak_lsc: n as f64 * peak / total_mean,
    })
}

/// Maximum of `f` on [t0 − h, t0 + h] by golden-section search; returns (argmax, max).
fn golden_max(t0: f64, h: f64, f: impl FnMut(f64) -> f64) -> (f64, f64) {
    let mut f = f;
    let r = (5.0_f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (t0 - h, t0 + h);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..80 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d);
        }
        if (b - a).abs() <= 1e-13 * t0.abs().max(1.0) {
            break;
        }
    }
    let (f0, t) = if fc > fd { (fc, c) } else { (fd, d) };
    let v0 = f(t0);
    if v0 > f0 {
        (t0, v0)
    } else {
        (t, f0)
    }
}
