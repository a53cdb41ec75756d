//! Aggregation of the per-sample records into a [`Summary`] (§5.2 rule 3), by one code path for
//! both routes:
//!
//! * in memory ([`summarise`]): every record at hand, the order statistics from sorted columns;
//! * in two passes over the chunks ([`summarise_in_passes`]), for studies larger than memory:
//!   pass 1 streams the sums, counts and a fine fixed-edge histogram of every column whose order
//!   statistics are needed; the histogram locates the bin of each needed rank; pass 2 streams the
//!   centred sums and collects only the values of those bins, which are then sorted.
//!
//! Sums run in sample order with Neumaier compensation carried across chunk boundaries, counts
//! are integers, and an order statistic is the same element of the same multiset either way, so
//! the two routes give bitwise the same summary (tested). The ranks a summary needs are found by
//! a dry run of the same assembly code, so the two-pass route can never miss one.

use super::summary::{
    clopper_pearson, k_gamma_tables, order_statistic_interval, quantile_with, wilks_rank, worst_case,
    Exceedance, Histogram, KGammaEquivalent, KGammaTable, QuantileSummary, StageSummary, Summary, WorstCase,
    HISTOGRAM_BINS, INTERVAL_LEVEL,
};
use super::{MonteCarlo, Records};
use std::cell::RefCell;
use std::collections::BTreeMap;

/// Default number of fine bins per column of the two-pass route: with 2¹⁶ bins on [1, Ω_wc] a
/// study of 10⁹ samples collects of the order of 10⁴–10⁵ values per needed rank.
pub const FINE_BINS: usize = 1 << 16;

/// Neumaier-compensated running sum (the state carries across chunks).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Neumaier {
    s: f64,
    c: f64,
}

impl Neumaier {
    pub(super) fn add(&mut self, v: f64) {
        let t = self.s + v;
        self.c += if self.s.abs() >= v.abs() { (self.s - t) + v } else { (v - t) + self.s };
        self.s = t;
    }

    pub(super) fn total(self) -> f64 {
        self.s + self.c
    }
}

/// Streaming sums and counts of one stage.
#[derive(Debug, Clone)]
struct StageAccumulator {
    lsc: usize,
    stars: usize,
    threshold: f64,
    k_gammas: Vec<f64>,
    low: f64,
    high: f64,
    sum: Neumaier,
    centred: Neumaier,
    min_sum: Neumaier,
    star_sums: Vec<Neumaier>,
    star_argmax: Vec<u64>,
    above_threshold: u64,
    above_k_gamma: Vec<u64>,
    histogram: Histogram,
}

impl StageAccumulator {
    fn new(mc: &MonteCarlo, k: usize, worst: WorstCase) -> Self {
        let stars = mc.layout.stars[k];
        let k_gammas: Vec<f64> = k_gamma_tables(mc.layout.stars.first().copied().unwrap_or(0))
            .into_iter()
            .map(|(_, _, kg)| kg)
            .collect();
        let (low, high) = (1.0, worst.ratio_form);
        Self {
            lsc: mc.layout.lsc_column(k),
            stars,
            threshold: mc.model.settings.threshold,
            above_k_gamma: vec![0; k_gammas.len()],
            k_gammas,
            low,
            high,
            sum: Neumaier::default(),
            centred: Neumaier::default(),
            min_sum: Neumaier::default(),
            star_sums: vec![Neumaier::default(); stars],
            star_argmax: vec![0; stars],
            above_threshold: 0,
            histogram: Histogram { low, high, counts: vec![0; HISTOGRAM_BINS], overflow: 0, underflow: 0 },
        }
    }

    fn first(&mut self, r: &Records, mc: &MonteCarlo, k: usize) {
        let width = (self.high - self.low) / HISTOGRAM_BINS as f64;
        for row in 0..r.rows() {
            let v = r.value(row, self.lsc);
            self.sum.add(v);
            self.min_sum.add(r.value(row, self.lsc + 1));
            if v > self.threshold {
                self.above_threshold += 1;
            }
            for (count, &kg) in self.above_k_gamma.iter_mut().zip(&self.k_gammas) {
                if v > kg {
                    *count += 1;
                }
            }
            let argmax = r.value(row, self.lsc + 2);
            for i in 0..self.stars {
                self.star_sums[i].add(r.value(row, mc.layout.star_max_column(k, i)));
                if argmax == (i + 1) as f64 {
                    self.star_argmax[i] += 1;
                }
            }
            let h = &mut self.histogram;
            if v < self.low {
                h.underflow += 1;
            } else if v > self.high {
                h.overflow += 1;
            } else {
                let b = (((v - self.low) / width) as usize).min(HISTOGRAM_BINS - 1);
                h.counts[b] += 1;
            }
        }
    }

    fn second(&mut self, r: &Records, mean: f64) {
        for row in 0..r.rows() {
            self.centred.add((r.value(row, self.lsc) - mean).powi(2));
        }
    }
}

/// Everything a summary needs apart from order statistics.
#[derive(Debug, Clone)]
struct Accumulators {
    n: u64,
    stages: Vec<StageAccumulator>,
    worst: Vec<WorstCase>,
    contact_loss: Option<usize>,
    band_fallback: Option<usize>,
    flags: [u64; 2],
}

impl Accumulators {
    fn new(mc: &MonteCarlo) -> Self {
        let worst: Vec<WorstCase> = (0..mc.map.stages.len()).map(|k| worst_case(mc, k)).collect();
        Self {
            n: 0,
            stages: worst.iter().enumerate().map(|(k, w)| StageAccumulator::new(mc, k, *w)).collect(),
            worst,
            contact_loss: mc.layout.column("contact_loss"),
            band_fallback: mc.layout.column("band_fallback"),
            flags: [0; 2],
        }
    }

    fn first(&mut self, mc: &MonteCarlo, r: &Records) {
        self.n += r.rows() as u64;
        for (k, st) in self.stages.iter_mut().enumerate() {
            st.first(r, mc, k);
        }
        for (count, col) in self.flags.iter_mut().zip([self.contact_loss, self.band_fallback]) {
            if let Some(c) = col {
                *count += (0..r.rows()).filter(|&row| r.value(row, c) != 0.0).count() as u64;
            }
        }
    }

    fn mean(&self, k: usize) -> f64 {
        self.stages[k].sum.total() / self.n as f64
    }

    fn second(&mut self, r: &Records) {
        let means: Vec<f64> = (0..self.stages.len()).map(|k| self.mean(k)).collect();
        for (st, mean) in self.stages.iter_mut().zip(means) {
            st.second(r, mean);
        }
    }
}

/// The order statistic `rank` (0-based) of record column `column`.
type OrderStatistic<'a> = &'a dyn Fn(usize, u64) -> f64;

fn stage_summary(mc: &MonteCarlo, acc: &Accumulators, k: usize, x: OrderStatistic) -> StageSummary {
    let s = &mc.model.settings;
    let a = &acc.stages[k];
    let col = a.lsc;
    let n = acc.n;
    let nf = n as f64;
    let mean = acc.mean(k);
    let var = if n > 1 { a.centred.total() / (nf - 1.0) } else { 0.0 };
    let std = var.sqrt();
    let q = |p: f64| quantile_with(n, p, &|r| x(col, r));
    let interval = |p: f64| {
        let (r1, r2) = order_statistic_interval(n, p, INTERVAL_LEVEL);
        (x(col, r1 - 1), x(col, (r2 - 1).min(n - 1)))
    };
    let quantiles = s
        .quantiles
        .iter()
        .map(|&p| {
            let (lo, hi) = interval(p);
            QuantileSummary { p, value: q(p), ci_low: lo, ci_high: hi }
        })
        .collect();
    let count = a.above_threshold;
    let (lo, hi) = clopper_pearson(count, n, INTERVAL_LEVEL);
    let k_gamma_eq = [0.95, 0.99]
        .iter()
        .map(|&p| {
            let rank = wilks_rank(n, p, s.confidence);
            KGammaEquivalent {
                p,
                value: q(p),
                upper_bound: x(col, (rank - 1).min(n - 1)),
                rank,
                confidence: s.confidence,
            }
        })
        .collect();
    StageSummary {
        stage: k + 1,
        name: mc.map.stages[k].name.clone(),
        samples: n,
        mean,
        sem: std / nf.sqrt(),
        std,
        std_se: std / (2.0 * (nf - 1.0).max(1.0)).sqrt(),
        min: x(col, 0),
        max: x(col, n - 1),
        p50: q(0.5),
        p90: q(0.9),
        p95: q(0.95),
        p99: q(0.99),
        quantiles,
        exceedance: Exceedance {
            threshold: s.threshold,
            count,
            probability: count as f64 / nf,
            ci_low: lo,
            ci_high: hi,
        },
        k_gamma_eq,
        lsc_min: [a.min_sum.total() / nf, quantile_with(n, 0.5, &|r| x(col + 1, r)), x(col + 1, 0)],
        star_means: a.star_sums.iter().map(|s| s.total() / nf).collect(),
        star_shares: a.star_argmax.iter().map(|&c| c as f64 / nf).collect(),
        worst_case: acc.worst[k],
        histogram: a.histogram.clone(),
    }
}

fn assemble(mc: &MonteCarlo, acc: &Accumulators, x: OrderStatistic) -> Summary {
    let stages: Vec<StageSummary> = (0..acc.stages.len()).map(|k| stage_summary(mc, acc, k, x)).collect();
    let n = acc.n;
    let nstars = mc.layout.stars.first().copied().unwrap_or(0);
    let k_gamma_tables = k_gamma_tables(nstars)
        .into_iter()
        .enumerate()
        .map(|(t, (source, status, kg))| {
            let exceedance: Vec<f64> =
                acc.stages.iter().map(|a| a.above_k_gamma[t] as f64 / n as f64).collect();
            let verdict = stages
                .iter()
                .map(|st| {
                    let b = st.k_gamma_eq[0].upper_bound;
                    if b <= kg {
                        format!(
                            "K_gamma,eq(0.95) upper bound {b:.4} <= {kg}: the table covers 95 % of builds"
                        )
                    } else {
                        format!("K_gamma,eq(0.95) upper bound {b:.4} > {kg}: the table is not conservative")
                    }
                })
                .collect();
            KGammaTable { source, status, k_gamma: kg, exceedance, verdict }
        })
        .collect();
    Summary {
        samples: n,
        stages,
        k_gamma_tables,
        contact_loss_fraction: acc.flags[0] as f64 / n as f64,
        band_fallbacks: acc.flags[1],
    }
}

/// Summarises `records` (all samples of a study, in sample order).
pub fn summarise(mc: &MonteCarlo, records: &Records) -> Summary {
    let mut acc = Accumulators::new(mc);
    acc.first(mc, records);
    acc.second(records);
    let sorted: RefCell<BTreeMap<usize, Vec<f64>>> = RefCell::new(BTreeMap::new());
    let x = |col: usize, rank: u64| {
        let mut s = sorted.borrow_mut();
        let v = s.entry(col).or_insert_with(|| {
            let mut v = records.column(col);
            v.sort_by(f64::total_cmp);
            v
        });
        v[rank as usize]
    };
    assemble(mc, &acc, &x)
}

/// Fixed-edge fine histogram of one column: bin 0 below `low`, 1..=bins on [low, high], bins + 1
/// above (and NaN). Bin indices are nondecreasing in the value's total order, so a bin holds a
/// contiguous run of the sorted column.
#[derive(Debug, Clone)]
struct FineHistogram {
    low: f64,
    high: f64,
    width: f64,
    counts: Vec<u64>,
}

impl FineHistogram {
    fn new(low: f64, high: f64, bins: usize) -> Self {
        let bins = bins.max(1);
        let width = (high - low) / bins as f64;
        Self { low, high, width, counts: vec![0; bins + 2] }
    }

    fn bin(&self, v: f64) -> usize {
        let last = self.counts.len() - 1;
        if !(self.width > 0.0 && self.width.is_finite()) {
            return last;
        }
        if v.is_nan() {
            return if v.is_sign_negative() { 0 } else { last };
        }
        if v < self.low {
            0
        } else if v > self.high {
            last
        } else {
            1 + (((v - self.low) / self.width) as usize).min(last - 2)
        }
    }

    /// The bin of 0-based `rank` and the number of values in the bins before it.
    fn locate(&self, rank: u64) -> (usize, u64) {
        let mut before = 0;
        for (b, &c) in self.counts.iter().enumerate() {
            if rank < before + c {
                return (b, before);
            }
            before += c;
        }
        (self.counts.len() - 1, before)
    }
}

/// The ranks (column, 0-based rank) that the summary of `n` samples asks for: a dry run of the
/// assembly with a recording order statistic.
fn needed_ranks(mc: &MonteCarlo, acc: &Accumulators) -> Vec<(usize, u64)> {
    let asked: RefCell<Vec<(usize, u64)>> = RefCell::new(Vec::new());
    let x = |col: usize, rank: u64| {
        asked.borrow_mut().push((col, rank));
        1.0
    };
    let _ = assemble(mc, acc, &x);
    let mut v = asked.into_inner();
    v.sort_unstable();
    v.dedup();
    v
}

/// Summarises a study of `chunks` chunks without holding its records: `read(c)` returns chunk `c`
/// (called for c = 0, 1, … twice, once per pass); `fine_bins` fine bins per sorted column
/// ([`FINE_BINS`] by default). Bitwise the same [`Summary`] as [`summarise`] on the concatenated
/// records. Memory: the fine histograms plus the values of the bins holding a needed rank.
pub fn summarise_in_passes<E>(
    mc: &MonteCarlo,
    chunks: usize,
    fine_bins: usize,
    read: &mut dyn FnMut(usize) -> Result<Records, E>,
) -> Result<Summary, E> {
    let mut acc = Accumulators::new(mc);
    let mut fine: BTreeMap<usize, FineHistogram> = BTreeMap::new();
    for (k, w) in acc.worst.iter().enumerate() {
        let col = mc.layout.lsc_column(k);
        fine.insert(col, FineHistogram::new(1.0, w.ratio_form, fine_bins));
        fine.insert(col + 1, FineHistogram::new(2.0 - w.ratio_form, 1.0, fine_bins));
    }
    for c in 0..chunks {
        let r = read(c)?;
        acc.first(mc, &r);
        for (&col, h) in fine.iter_mut() {
            for row in 0..r.rows() {
                let b = h.bin(r.value(row, col));
                h.counts[b] += 1;
            }
        }
    }
    // the bins to collect, per column, and which rank sits where
    let ranks = needed_ranks(mc, &acc);
    let mut located: BTreeMap<(usize, u64), (usize, u64)> = BTreeMap::new();
    let mut collect: BTreeMap<(usize, usize), Vec<f64>> = BTreeMap::new();
    for &(col, rank) in &ranks {
        let Some(h) = fine.get(&col) else { continue };
        let (bin, before) = h.locate(rank);
        located.insert((col, rank), (bin, before));
        collect.entry((col, bin)).or_default();
    }
    for c in 0..chunks {
        let r = read(c)?;
        acc.second(&r);
        for (&(col, bin), values) in collect.iter_mut() {
            let h = &fine[&col];
            values.extend((0..r.rows()).map(|row| r.value(row, col)).filter(|&v| h.bin(v) == bin));
        }
    }
    for values in collect.values_mut() {
        values.sort_by(f64::total_cmp);
    }
    let x = |col: usize, rank: u64| {
        let (bin, before) = located[&(col, rank)];
        collect[&(col, bin)][(rank - before) as usize]
    };
    Ok(assemble(mc, &acc, &x))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fine bins follow the total order of the values: a larger value never lands in an earlier
    /// bin, out-of-range values and NaN go to the end bins, and `locate` finds the bin of a rank.
    #[test]
    fn fine_bins_are_monotone_and_locate_ranks() {
        let h = FineHistogram::new(1.0, 2.0, 10);
        let values = [0.5, 1.0, 1.05, 1.5, 1.999, 2.0, 2.5, f64::NAN];
        let bins: Vec<usize> = values.iter().map(|&v| h.bin(v)).collect();
        assert!(bins.windows(2).all(|w| w[0] <= w[1]), "{bins:?}");
        assert_eq!((bins[0], bins[7]), (0, 11));
        let mut h = h;
        for &v in &values {
            let b = h.bin(v);
            h.counts[b] += 1;
        }
        assert_eq!(h.locate(0), (0, 0));
        assert_eq!(h.locate(7), (11, 6));
    }
}
