//! Sensitivity ranking (§3.4): exact linear variance shares of the instantaneous mesh force
//! (Level 0) and pick-freeze Sobol indices of the stage LSC (Level 1).

use super::sample::{draw_inputs, SampleEvaluator};
use super::sources::{Distribution, GearKind, SourceType};
use super::summary::quantile_sorted;
use super::uniforms;
use super::{stream, MonteCarlo};
use rayon::prelude::*;

/// Variance share of one (gear kind, error type) group.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GroupShare {
    /// Group label, e.g. `ring eccentricity`.
    pub group: String,
    /// Gear kind.
    pub kind: GearKind,
    /// Error type.
    pub source_type: SourceType,
    /// Share s_{m,g} of the variance of F_m(t).
    pub share: f64,
}

fn group_label(kind: GearKind, ty: SourceType) -> String {
    format!("{} {}", kind.name().replace('_', " "), ty.long())
}

/// Groups (gear kind, type) of the map's columns in first-seen order.
fn groups(mc: &MonteCarlo) -> Vec<(GearKind, SourceType)> {
    let mut g: Vec<(GearKind, SourceType)> = Vec::new();
    for c in &mc.map.columns {
        let key = c.source.group();
        if !g.contains(&key) {
            g.push(key);
        }
    }
    g.sort();
    g
}

/// Exact first-order (= total) Sobol indices of the instantaneous force of mesh `mesh`:
/// V_g = Σ_{j∈g} ½ E|w_j|² |H_mj|² (vector, uniform phase) or Var(x_j) H_mj² (scalar), shares
/// V_g / Σ V. Exact for independent sources; sorted by share, largest first.
pub fn linear_shares(mc: &MonteCarlo, mesh: usize) -> Vec<GroupShare> {
    let mut out: Vec<GroupShare> = groups(mc)
        .into_iter()
        .map(|(kind, ty)| {
            let v: f64 = mc
                .map
                .columns
                .iter()
                .filter(|c| c.source.group() == (kind, ty))
                .map(|c| {
                    let (h, s) = (c.influence[mesh], &c.source);
                    let m2 = s.bound_m * s.bound_m * s.dist.second_moment_factor();
                    if ty.is_vector() {
                        0.5 * m2 * (h.0 * h.0 + h.1 * h.1)
                    } else if s.dist == Distribution::Fixed {
                        0.0
                    } else {
                        m2 * h.0 * h.0
                    }
                })
                .sum();
            GroupShare { group: group_label(kind, ty), kind, source_type: ty, share: v }
        })
        .collect();
    let total: f64 = out.iter().map(|g| g.share).sum();
    for g in &mut out {
        g.share = if total > 0.0 { g.share / total } else { 0.0 };
    }
    out.sort_by(|a, b| b.share.total_cmp(&a.share));
    out
}

/// Sobol indices of one group, with their bootstrap uncertainty.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SobolIndex {
    /// Group label.
    pub group: String,
    /// First order, Janon et al. (2014).
    pub first_order: f64,
    /// Total, Jansen (1999).
    pub total: f64,
    /// Bootstrap standard error of `first_order` ([`BOOTSTRAP_REPLICATES`] resamples).
    pub first_order_se: f64,
    /// Bootstrap standard error of `total`.
    pub total_se: f64,
    /// 95 % bootstrap percentile interval of `first_order`.
    pub first_order_ci: [f64; 2],
    /// 95 % bootstrap percentile interval of `total`.
    pub total_ci: [f64; 2],
}

/// Bootstrap resamples behind the standard errors of the Sobol indices: 200 gives a standard
/// error to about ±5 % (its own relative error is 1/√(2·199)).
pub const BOOTSTRAP_REPLICATES: u32 = 200;

/// What a Sobol study looks at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SobolOutput {
    /// The LSC of stage k (0-based).
    Lsc(usize),
    /// F_m(θ)/F̄_m of one mesh at one angle θ = Ω₀ t [rad] (a linear output, MC13).
    MeshForce {
        /// Mesh index.
        mesh: usize,
        /// Angle θ [rad].
        theta: f64,
    },
}

fn output(
    ev: &mut SampleEvaluator,
    mc: &MonteCarlo,
    inputs: &[(f64, f64)],
    out: SobolOutput,
    row: &mut [f64],
) -> f64 {
    match out {
        SobolOutput::Lsc(k) => {
            ev.evaluate(inputs, row);
            row[mc.layout.lsc_column(k)]
        }
        SobolOutput::MeshForce { mesh, theta } => {
            let nc = mc.map.coefficient_count();
            let mut c = vec![0.0; mc.map.mesh_count() * nc];
            mc.map.coefficients_into(inputs, &mut c);
            let c = &c[mesh * nc..(mesh + 1) * nc];
            let f = mc.map.harmonics.iter().enumerate().fold(c[0], |acc, (h, &n)| {
                let (s, co) = (f64::from(n) * theta).sin_cos();
                acc + c[1 + 2 * h] * co - c[2 + 2 * h] * s
            });
            f / mc.map.mean_force_n[mesh]
        }
    }
}

/// Pick-freeze Sobol indices of `out` over the (gear kind, type) groups with `samples` base
/// samples: A = stream 0, B = stream 1, AB_g takes group g from stream 1 (§3.4). Cost
/// samples × (groups + 2) evaluations, parallel over samples, deterministic. Each index carries
/// a bootstrap standard error and 95 % percentile interval over [`BOOTSTRAP_REPLICATES`]
/// resamples of the rows (stream 3), which accounts for the shared base samples.
pub fn sobol(mc: &MonteCarlo, samples: u64, out: SobolOutput) -> Vec<SobolIndex> {
    let groups = groups(mc);
    let d = groups.len();
    let seed = mc.seed();
    let col_group: Vec<usize> = mc
        .map
        .columns
        .iter()
        .map(|c| groups.iter().position(|g| *g == c.source.group()).unwrap_or(0))
        .collect();
    // per sample: [y_A, y_B, y_AB_1 .. y_AB_d]
    let ys: Vec<Vec<f64>> = (0..samples)
        .into_par_iter()
        .map_init(
            || {
                (
                    SampleEvaluator::new(&mc.map),
                    vec![(0.0, 0.0); mc.map.columns.len()],
                    vec![0.0; mc.layout.width()],
                )
            },
            |(ev, inputs, row), s| {
                let mut y = Vec::with_capacity(d + 2);
                draw_inputs(&mc.map, seed, s, |_| stream::MAIN, inputs);
                y.push(output(ev, mc, inputs, out, row));
                draw_inputs(&mc.map, seed, s, |_| stream::PICK_FREEZE_B, inputs);
                y.push(output(ev, mc, inputs, out, row));
                for g in 0..d {
                    let pick =
                        |j: usize| if col_group[j] == g { stream::PICK_FREEZE_B } else { stream::MAIN };
                    draw_inputs(&mc.map, seed, s, pick, inputs);
                    y.push(output(ev, mc, inputs, out, row));
                }
                y
            },
        )
        .collect();
    let n = samples as f64;
    let mean = |f: &dyn Fn(&Vec<f64>) -> f64| ys.iter().map(f).sum::<f64>() / n;
    let ma = mean(&|y| y[0]);
    let var = mean(&|y| (y[0] - ma).powi(2));
    let boot = bootstrap(&ys, d, seed);
    groups
        .iter()
        .enumerate()
        .map(|(g, &(kind, ty))| {
            let i = g + 2;
            let m = mean(&|y| 0.5 * (y[1] + y[i]));
            let num = mean(&|y| y[1] * y[i]) - m * m;
            let den = mean(&|y| 0.5 * (y[1] * y[1] + y[i] * y[i])) - m * m;
            let total = mean(&|y| (y[0] - y[i]).powi(2)) / (2.0 * var);
            let (first_order_se, first_order_ci) = spread(boot.iter().map(|r| r[g].0).collect());
            let (total_se, total_ci) = spread(boot.iter().map(|r| r[g].1).collect());
            SobolIndex {
                group: group_label(kind, ty),
                first_order: num / den,
                total,
                first_order_se,
                total_se,
                first_order_ci,
                total_ci,
            }
        })
        .collect()
}

/// Standard deviation and 95 % percentile interval (type 7) of bootstrap replicates.
fn spread(mut v: Vec<f64>) -> (f64, [f64; 2]) {
    let b = v.len() as f64;
    let m = v.iter().sum::<f64>() / b;
    let sd = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (b - 1.0).max(1.0)).sqrt();
    v.sort_by(f64::total_cmp);
    (sd, [quantile_sorted(&v, 0.025), quantile_sorted(&v, 0.975)])
}

/// (first order, total) of every group in each of [`BOOTSTRAP_REPLICATES`] resamples of the
/// sample rows. Row i of replicate b is row ⌊u n⌋ with u the first uniform at Philox address
/// (seed, i, b, stream 3), so the resamples are fixed by the seed and independent of threads.
fn bootstrap(ys: &[Vec<f64>], d: usize, seed: u64) -> Vec<Vec<(f64, f64)>> {
    let n = ys.len();
    (0..BOOTSTRAP_REPLICATES)
        .into_par_iter()
        .map(|b| {
            // sums of y_A, y_A², y_B, y_B² and per group y_AB, y_AB², y_B y_AB, (y_A − y_AB)²
            let mut base = [0.0_f64; 4];
            let mut per = vec![[0.0_f64; 4]; d];
            for i in 0..n {
                let j = ((uniforms(seed, i as u64, b, stream::BOOTSTRAP).u1 * n as f64) as usize).min(n - 1);
                let y = &ys[j];
                base[0] += y[0];
                base[1] += y[0] * y[0];
                base[2] += y[1];
                base[3] += y[1] * y[1];
                for (g, acc) in per.iter_mut().enumerate() {
                    let yi = y[g + 2];
                    acc[0] += yi;
                    acc[1] += yi * yi;
                    acc[2] += y[1] * yi;
                    acc[3] += (y[0] - yi).powi(2);
                }
            }
            let nf = n as f64;
            let var = base[1] / nf - (base[0] / nf).powi(2);
            per.iter()
                .map(|acc| {
                    let m = 0.5 * (base[2] + acc[0]) / nf;
                    let num = acc[2] / nf - m * m;
                    let den = 0.5 * (base[3] + acc[1]) / nf - m * m;
                    (num / den, acc[3] / nf / (2.0 * var))
                })
                .collect()
        })
        .collect()
}
