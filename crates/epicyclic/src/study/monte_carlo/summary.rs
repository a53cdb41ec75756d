//! Distribution summaries per stage (§3.2): mean and standard deviation with standard errors,
//! Hyndman–Fan type-7 quantiles with distribution-free confidence intervals (binomial order
//! statistics), exceedance with a Clopper–Pearson interval, the K_γ-equivalent with its Wilks
//! upper tolerance bound, a fixed-edge histogram on [1, Ω_wc], the worst-case stack-up, per-star
//! maxima and the K_γ tables (§3.3).
//!
//! The records are aggregated in `aggregate.rs` (in memory or in two passes over the chunks):
//! every sum runs in sample order with Neumaier compensation, so a summary is bitwise the same
//! whatever the thread count.

use super::MonteCarlo;

/// Two-sided level of the quantile and exceedance intervals.
pub const INTERVAL_LEVEL: f64 = 0.95;
/// Histogram bins on [1, Ω_wc] (plus an overflow bin).
pub const HISTOGRAM_BINS: usize = 200;

/// One quantile with its distribution-free interval.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct QuantileSummary {
    /// Probability p.
    pub p: f64,
    /// Q_p, Hyndman–Fan type 7.
    pub value: f64,
    /// Lower end x_(r₁) of the 95 % interval.
    pub ci_low: f64,
    /// Upper end x_(r₂).
    pub ci_high: f64,
}

/// The K_γ-equivalent Q_p with its one-sided upper tolerance bound at confidence γ (Wilks).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct KGammaEquivalent {
    /// Coverage p.
    pub p: f64,
    /// Q_p.
    pub value: f64,
    /// x_(r), r the smallest rank with BinomCDF(r−1; n, p) ≥ γ.
    pub upper_bound: f64,
    /// The rank r (1-based).
    pub rank: u64,
    /// Confidence γ.
    pub confidence: f64,
}

/// Exceedance of the user threshold.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Exceedance {
    /// Threshold u.
    pub threshold: f64,
    /// Number of samples with Ω > u.
    pub count: u64,
    /// #{Ω > u}/n.
    pub probability: f64,
    /// Clopper–Pearson 95 % interval.
    pub ci_low: f64,
    /// Upper end.
    pub ci_high: f64,
}

/// Fixed-edge histogram.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Histogram {
    /// Lower edge (1).
    pub low: f64,
    /// Upper edge (Ω_wc).
    pub high: f64,
    /// Counts of the equal bins.
    pub counts: Vec<u64>,
    /// Values above `high`.
    pub overflow: u64,
    /// Values below `low`.
    pub underflow: u64,
}

/// Worst-case stack-up of one stage (§3.2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WorstCase {
    /// Ω_wc with the denominator at its least (the histogram's upper edge).
    pub ratio_form: f64,
    /// Numerator form max_i N(F̄_i + Σ|H|R)/ΣF̄: the exact supremum when S is constant.
    pub numerator_form: f64,
}

/// Summary of one stage.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StageSummary {
    /// Stage number from 1.
    pub stage: usize,
    /// Name.
    pub name: String,
    /// Number of samples.
    pub samples: u64,
    /// Mean LSC.
    pub mean: f64,
    /// Standard error of the mean.
    pub sem: f64,
    /// Sample standard deviation.
    pub std: f64,
    /// Approximate standard error of the standard deviation, std/√(2(n−1)).
    pub std_se: f64,
    /// Smallest sample.
    pub min: f64,
    /// Largest sample.
    pub max: f64,
    /// Median.
    pub p50: f64,
    /// P90.
    pub p90: f64,
    /// P95.
    pub p95: f64,
    /// P99.
    pub p99: f64,
    /// The requested quantiles with intervals.
    pub quantiles: Vec<QuantileSummary>,
    /// Exceedance of the threshold.
    pub exceedance: Exceedance,
    /// K_γ-equivalents at 0.95 and 0.99.
    pub k_gamma_eq: Vec<KGammaEquivalent>,
    /// Mean, median and least value of the stage's minimum LSC (unloading).
    pub lsc_min: [f64; 3],
    /// Mean of each star's maximum (symmetry check, MC6).
    pub star_means: Vec<f64>,
    /// Share of samples in which each star carries the stage maximum.
    pub star_shares: Vec<f64>,
    /// Worst-case stack-up.
    pub worst_case: WorstCase,
    /// Histogram on [1, Ω_wc].
    pub histogram: Histogram,
}

/// A design-factor table (§3.3) evaluated for the model's N.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct KGammaTable {
    /// Source of the table.
    pub source: &'static str,
    /// Verification status.
    pub status: &'static str,
    /// K_γ for the model's N.
    pub k_gamma: f64,
    /// P(Ω > K_γ) per stage.
    pub exceedance: Vec<f64>,
    /// One-line verdict per stage.
    pub verdict: Vec<String>,
}

/// The whole summary of a study.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Samples.
    pub samples: u64,
    /// Per stage.
    pub stages: Vec<StageSummary>,
    /// K_γ tables for N.
    pub k_gamma_tables: Vec<KGammaTable>,
    /// Fraction of samples flagged with possible contact loss.
    pub contact_loss_fraction: f64,
    /// Samples whose candidate count exceeded the limit (still refined).
    pub band_fallbacks: u64,
}

/// Neumaier-compensated sum in iteration order.
fn neumaier(values: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut c) = (0.0_f64, 0.0_f64);
    for v in values {
        let t = s + v;
        c += if s.abs() >= v.abs() { (s - t) + v } else { (v - t) + s };
        s = t;
    }
    s + c
}

/// Hyndman–Fan type 7 on sorted values.
pub fn quantile_sorted(x: &[f64], p: f64) -> f64 {
    quantile_with(x.len() as u64, p, &|r| x[r as usize])
}

/// Hyndman–Fan type 7 of `n` values whose 0-based order statistic `r` is `x(r)`.
pub fn quantile_with(n: u64, p: f64, x: &dyn Fn(u64) -> f64) -> f64 {
    let h = (n - 1) as f64 * p;
    let i = h.floor() as u64;
    if i + 1 >= n {
        return x(n - 1);
    }
    x(i) + (h - i as f64) * (x(i + 1) - x(i))
}

/// ln of the binomial pmf.
fn ln_pmf(k: u64, n: u64, p: f64) -> f64 {
    let (k, n) = (k as f64, n as f64);
    libm::lgamma(n + 1.0) - libm::lgamma(k + 1.0) - libm::lgamma(n - k + 1.0)
        + k * p.ln()
        + (n - k) * (1.0 - p).ln()
}

/// P(X ≤ k) for X ~ Bin(n, p), summed in log space over the range that carries the mass.
pub fn binom_cdf(k: i64, n: u64, p: f64) -> f64 {
    if k < 0 {
        return 0.0;
    }
    if k as u64 >= n || p <= 0.0 {
        return 1.0;
    }
    if p >= 1.0 {
        return 0.0;
    }
    let mean = n as f64 * p;
    let sd = (mean * (1.0 - p)).sqrt();
    let lo = (mean - 40.0 * sd - 10.0).max(0.0) as u64;
    if (k as u64) < lo {
        return 0.0;
    }
    neumaier((lo..=k as u64).map(|j| ln_pmf(j, n, p).exp())).min(1.0)
}

/// The binomial CDF of Bin(n, p) tabulated over the range that carries the mass (±40 σ). The
/// pmf starts from its mode in log space and follows the ratio recurrence outward both ways: a
/// start at the range's end would underflow (e^−800 at 40 σ) and zero the whole table.
struct CdfTable {
    lo: i64,
    cdf: Vec<f64>,
}

impl CdfTable {
    fn new(n: u64, p: f64) -> Self {
        let mean = n as f64 * p;
        let sd = (mean * (1.0 - p)).sqrt();
        let lo = (mean - 40.0 * sd - 10.0).max(0.0) as u64;
        let hi = ((mean + 40.0 * sd + 10.0) as u64).min(n);
        let mode = (((n + 1) as f64 * p).floor() as u64).clamp(lo, hi);
        let ratio = p / (1.0 - p);
        let mut pmf = vec![0.0_f64; (hi - lo + 1) as usize];
        pmf[(mode - lo) as usize] = ln_pmf(mode, n, p).exp();
        for k in mode..hi {
            let i = (k - lo) as usize;
            pmf[i + 1] = pmf[i] * (n - k) as f64 / (k + 1) as f64 * ratio;
        }
        for k in (lo + 1..=mode).rev() {
            let i = (k - lo) as usize;
            pmf[i - 1] = pmf[i] * k as f64 / (n - k + 1) as f64 / ratio;
        }
        let (mut s, mut c) = (0.0_f64, 0.0_f64);
        let cdf = pmf
            .iter()
            .map(|&t_k| {
                let t = s + t_k;
                c += if s.abs() >= t_k.abs() { (s - t) + t_k } else { (t_k - t) + s };
                s = t;
                (s + c).min(1.0)
            })
            .collect();
        Self { lo: lo as i64, cdf }
    }

    /// Smallest r ≥ 1 with P(X ≤ r − 1) ≥ level.
    fn first_rank_reaching(&self, level: f64, n: u64) -> u64 {
        let i = self.cdf.partition_point(|&v| v < level);
        ((self.lo + i as i64 + 1).max(1) as u64).min(n)
    }
}

/// Ranks (1-based) of the distribution-free interval [x_(r₁), x_(r₂)] for Q_p at two-sided
/// level `level`: r₁ the largest rank with P(X ≤ r₁ − 1) ≤ α/2, r₂ the smallest with
/// P(X ≤ r₂ − 1) ≥ 1 − α/2, X ~ Bin(n, p).
pub fn order_statistic_interval(n: u64, p: f64, level: f64) -> (u64, u64) {
    let a = (1.0 - level) / 2.0;
    let t = CdfTable::new(n, p);
    let above = t.cdf.partition_point(|&v| v <= a);
    let r1 = (t.lo + above as i64).max(1) as u64;
    (r1.min(n), t.first_rank_reaching(1.0 - a, n))
}

/// Smallest rank r with BinomCDF(r−1; n, p) ≥ γ (Wilks' non-parametric upper tolerance bound).
pub fn wilks_rank(n: u64, p: f64, gamma: f64) -> u64 {
    CdfTable::new(n, p).first_rank_reaching(gamma, n)
}

/// Clopper–Pearson interval of a binomial proportion x/n at two-sided `level`, by bisection on
/// the binomial tails.
pub fn clopper_pearson(x: u64, n: u64, level: f64) -> (f64, f64) {
    let a = (1.0 - level) / 2.0;
    let bisect = |f: &dyn Fn(f64) -> bool| {
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if f(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let low = if x == 0 { 0.0 } else { bisect(&|p| 1.0 - binom_cdf(x as i64 - 1, n, p) >= a) };
    let high = if x == n { 1.0 } else { bisect(&|p| binom_cdf(x as i64, n, p) <= a) };
    (low, high)
}

/// Worst-case stack-up of stage `k` (§3.2).
pub fn worst_case(mc: &MonteCarlo, k: usize) -> WorstCase {
    let map = &mc.map;
    let meshes = &map.stages[k].meshes;
    let n = meshes.len() as f64;
    let fsum: f64 = meshes.iter().map(|&m| map.mean_force_n[m]).sum();
    let mut s_spread = 0.0;
    let mut s_fixed = 0.0;
    let mut nums = Vec::new();
    for &m in meshes {
        let mut num = map.mean_force_n[m];
        for c in &map.columns {
            let (h, r) = (c.influence[m], c.source.bound_m);
            if !c.source.kind.is_vector() && c.source.dist == super::Distribution::Fixed {
                num += h.0 * r;
            } else {
                num += h.0.hypot(h.1) * r;
            }
        }
        nums.push(num);
    }
    for c in &map.columns {
        let (re, im) =
            meshes.iter().fold((0.0, 0.0), |a, &m| (a.0 + c.influence[m].0, a.1 + c.influence[m].1));
        if !c.source.kind.is_vector() && c.source.dist == super::Distribution::Fixed {
            s_fixed += re * c.source.bound_m;
        } else {
            s_spread += re.hypot(im) * c.source.bound_m;
        }
    }
    let top = nums.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    WorstCase { ratio_form: n * top / (fsum + s_fixed - s_spread), numerator_form: n * top / fsum }
}

/// K_γ by N: IEC 61400-4 as carried by open ISO 6336 codes, and FVA "acc. to ABS" (§3.3).
pub fn k_gamma_tables(n: usize) -> Vec<(&'static str, &'static str, f64)> {
    let iec = match n {
        0..=3 => 1.10,
        4 => 1.25,
        5 => 1.35,
        6 => 1.44,
        _ => 1.47,
    };
    let abs = match n {
        0..=3 => 1.0,
        4 => 1.2,
        5 => 1.3,
        _ => 1.4,
    };
    vec![
        (
            "IEC 61400-4 (as carried by open ISO 6336 codes)",
            "check: row unconfirmed against the standard's table",
            iec,
        ),
        ("FVA acc. to ABS", "firm (as carried)", abs),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// §3.2's worked example: n = 1e5, p = 0.95, γ = 0.9 gives the Wilks rank 95 089.
    #[test]
    fn wilks_rank_matches_the_spec_example() {
        assert_eq!(wilks_rank(100_000, 0.95, 0.9), 95_089);
    }

    /// The binomial CDF sums to one and matches a small exact case (Bin(4, 1/2): P(X ≤ 1) = 5/16).
    #[test]
    fn binomial_cdf_exact_small_case() {
        assert!((binom_cdf(1, 4, 0.5) - 5.0 / 16.0).abs() < 1e-14);
        assert!((binom_cdf(3, 4, 0.5) - 15.0 / 16.0).abs() < 1e-14);
    }

    /// The tabulated CDF equals the log-space sum at the median of a large sample, where a table
    /// started at −40 σ underflowed to all zeros (n = 2000, p = 0.5 gave the sample maximum as
    /// the median's interval). The interval must bracket rank n p within the normal
    /// approximation's ±1.96 σ to a couple of ranks. Tolerance: both sides carry lgamma's
    /// rounding, ≈ 1e-16 of lgamma(n + 1) ≈ 1e6 at n = 1e5, i.e. ~1e-10 relative on a pmf.
    #[test]
    fn median_interval_of_a_large_sample() {
        for n in [1500_u64, 2000, 100_000] {
            let t = CdfTable::new(n, 0.5);
            for k in [n / 2 - 30, n / 2, n / 2 + 30] {
                let table = t.cdf[(k as i64 - t.lo) as usize];
                let direct = binom_cdf(k as i64, n, 0.5);
                assert!((table - direct).abs() < 1e-9 * direct, "n {n} k {k}: {table} vs {direct}");
            }
            let (r1, r2) = order_statistic_interval(n, 0.5, 0.95);
            let half = 1.96 * (n as f64 * 0.25).sqrt();
            assert!((r1 as f64 - (n as f64 / 2.0 - half)).abs() < 3.0, "n {n} r1 {r1}");
            assert!((r2 as f64 - (n as f64 / 2.0 + half)).abs() < 3.0, "n {n} r2 {r2}");
        }
    }

    /// Clopper–Pearson with no successes has the closed form 1 − (α/2)^{1/n}.
    #[test]
    fn clopper_pearson_zero_successes() {
        let (lo, hi) = clopper_pearson(0, 1000, 0.95);
        assert_eq!(lo, 0.0);
        assert!((hi - (1.0 - 0.025_f64.powf(1e-3))).abs() < 1e-12);
    }

    /// Type 7 interpolates linearly between order statistics: on 0..=10, Q_0.25 = 2.5.
    #[test]
    fn type7_quantile() {
        let x: Vec<f64> = (0..=10).map(f64::from).collect();
        assert!((quantile_sorted(&x, 0.25) - 2.5).abs() < 1e-15);
        assert_eq!(quantile_sorted(&x, 1.0), 10.0);
    }
}
