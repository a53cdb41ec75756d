//! Inverse design (§4): the loosest ISO 1328-1:2013 class per gear kind whose quantile of the
//! LSC meets a target, with common random numbers and exact recombination: the unit-bound draws
//! of every sample are fixed once, and a trial design only rescales the gear sources' bounds
//! (every law is a scale family) before the maximum search.
//!
//! The criterion is the requested quantile Q_p or CVaR_p (the mean of the worst 1 − p, which is
//! provably nondecreasing in every tolerance, §4.1); the search checks monotonicity over the
//! designs it visits and reports every decrease larger than the criterion's confidence interval.

use super::sample::{draw_inputs, SampleEvaluator};
use super::sensitivity::{linear_shares, GroupShare};
use super::sources::{GearKind, SourceType};
use super::spec::{GearStandard, ToleranceSpec};
use super::summary::{order_statistic_interval, quantile_sorted, INTERVAL_LEVEL};
use super::validate::{flank_tolerances, gear_bounds};
use super::{stream, MonteCarlo, MonteCarloError};
use crate::model::GearTrain;
use rayon::prelude::*;

/// What to design for.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AllocationRequest {
    /// Target of the quantile.
    pub target: f64,
    /// Probability of the quantile (e.g. 0.95).
    pub quantile: f64,
    /// Common-random-number samples per trial.
    pub samples: u64,
    /// Samples of the validation on stream 2.
    pub validation_samples: u64,
    /// Cost weight per class step of ring, sun, small star, large star.
    pub costs: [f64; 4],
    /// What must meet the target.
    pub criterion: Criterion,
    /// Run the exchange pass (§4.2 step 4) after the greedy loosening.
    pub exchange: bool,
}

/// The statistic of max over stages of the LSC that must meet the target (§4.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Criterion {
    /// Q_p (Hyndman–Fan type 7): monotone in the tolerances in practice, not provably.
    #[default]
    Quantile,
    /// CVaR_p = min_c c + E(Ω − c)₊/(1 − p), the mean of the worst 1 − p: E over the symmetric
    /// scale-family laws of a convex function, hence provably nondecreasing in every tolerance.
    Cvar,
}

/// One evaluated design.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Trial {
    /// Classes of ring, sun, small star, large star.
    pub classes: [u8; 4],
    /// The quantile of max over stages of the LSC.
    pub quantile: f64,
    /// CVaR_p of max over stages of the LSC (mean of the worst 1 − p).
    pub cvar: f64,
    /// The criterion's value (`quantile` or `cvar`), compared with the target.
    pub value: f64,
    /// Half-width of the criterion's 95 % interval: the distribution-free order-statistic
    /// interval of Q_p, or 1.96 × the asymptotic standard error of CVaR_p,
    /// √(Var((Ω − Q_p)₊)/n)/(1 − p).
    pub half_width: f64,
}

/// A decrease of the criterion from a design to a looser one (loosening never helps in theory).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MonotonicityViolation {
    /// The tighter design's classes.
    pub tighter: [u8; 4],
    /// The looser design's classes (every class ≥ the tighter one's).
    pub looser: [u8; 4],
    /// Criterion at the tighter design.
    pub tighter_value: f64,
    /// Criterion at the looser design (smaller: the violation).
    pub looser_value: f64,
    /// The larger of the two designs' interval half-widths.
    pub half_width: f64,
}

/// Monotonicity over the visited designs: every ordered pair (tighter ≤ looser class by class).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MonotonicityCheck {
    /// Ordered pairs compared.
    pub pairs: usize,
    /// Pairs whose criterion decreased at all.
    pub decreases: usize,
    /// Largest decrease seen (0 when none).
    pub largest_decrease: f64,
    /// Decreases larger than the criterion's interval half-width.
    pub violations: Vec<MonotonicityViolation>,
}

/// Level-0 variance shares of the force of mesh (1,1) of the sources that no gear class scales
/// (bearing runout, seat and pin positions, explicit bounds), at one design (§4.3).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NonGearShares {
    /// Classes of the design.
    pub classes: [u8; 4],
    /// Sum of the non-gear shares.
    pub total: f64,
    /// Per group, largest first.
    pub groups: Vec<GroupShare>,
}

/// Result of [`allocate`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Allocation {
    /// The request.
    pub request: AllocationRequest,
    /// All classes at 1.
    pub floor: Trial,
    /// False when even class 1 misses the target.
    pub feasible: bool,
    /// Q_p against the common class 1..=11.
    pub common_table: Vec<Trial>,
    /// Loosest common class that meets the target.
    pub common: Option<Trial>,
    /// The greedy result (maximal: no single gear can be loosened further).
    pub design: Option<Trial>,
    /// Quantile increase when one gear of the design is loosened by one class (ring, sun, small
    /// star, large star; None at class 11).
    pub marginal: [Option<f64>; 4],
    /// Validation on stream 2: (quantile, 95 % interval low, high, P(Ω > target)).
    pub validation: Option<[f64; 4]>,
    /// Every trial in evaluation order.
    pub trials: Vec<Trial>,
    /// The greedy result before the exchange pass (equal to `design` without it).
    pub greedy: Option<Trial>,
    /// Designs after each accepted exchange (loosen one gear, tighten another, lower cost).
    pub exchanges: Vec<Trial>,
    /// Cost Σ c_g (11 − A_g) of the greedy result and of the design (lower is cheaper).
    pub cost: Option<[f64; 2]>,
    /// (floor − 1)/(target − 1): the part of the budget that the non-gear sources alone use.
    pub floor_budget_share: f64,
    /// Level-0 shares of the non-gear sources at the floor (all gears class 1).
    pub non_gear_shares_floor: NonGearShares,
    /// The same at the design, when there is one.
    pub non_gear_shares_design: Option<NonGearShares>,
    /// Monotonicity of the criterion over the visited designs.
    pub monotonicity: MonotonicityCheck,
    /// Validation CVaR_p on stream 2 with its 95 % half-width.
    pub validation_cvar: Option<[f64; 2]>,
}

struct Designer<'a> {
    mc: MonteCarlo,
    train: &'a GearTrain,
    /// Per column: the gear kind whose class scales it, if any.
    scaled: Vec<Option<GearKind>>,
    /// Unit-bound draws, sample-major.
    unit: Vec<(f64, f64)>,
    samples: usize,
    p: f64,
    criterion: Criterion,
    trials: Vec<Trial>,
}

impl Designer<'_> {
    fn bounds(&self, classes: [u8; 4]) -> Result<Vec<f64>, MonteCarloError> {
        let mut per_kind = Vec::new();
        for (k, kind) in GearKind::ALL.into_iter().enumerate() {
            let table = flank_tolerances(self.train, kind, GearStandard::Iso2013, classes[k])?;
            per_kind.push(gear_bounds(self.train, kind, &table));
        }
        Ok(self
            .mc
            .map
            .columns
            .iter()
            .zip(&self.scaled)
            .map(|(c, s)| match s {
                Some(kind) => per_kind[*kind as usize]
                    .iter()
                    .find(|(t, _)| *t == c.source.kind)
                    .map_or(c.source.bound_m, |(_, b)| b.bound_m),
                None => c.source.bound_m,
            })
            .collect())
    }

    fn values(&self, unit: &[(f64, f64)], samples: usize, bounds: &[f64]) -> Vec<f64> {
        let w = bounds.len();
        let stages = self.mc.map.stages.len();
        let mut y: Vec<f64> = (0..samples)
            .into_par_iter()
            .map_init(
                || {
                    (
                        SampleEvaluator::new(&self.mc.map),
                        vec![(0.0, 0.0); w],
                        vec![0.0; self.mc.layout.width()],
                    )
                },
                |(ev, inputs, row), s| {
                    for (j, inp) in inputs.iter_mut().enumerate() {
                        let (x, y) = unit[s * w + j];
                        *inp = (bounds[j] * x, bounds[j] * y);
                    }
                    ev.evaluate(inputs, row);
                    (0..stages).map(|k| row[self.mc.layout.lsc_column(k)]).fold(f64::NEG_INFINITY, f64::max)
                },
            )
            .collect();
        y.sort_by(f64::total_cmp);
        y
    }

    fn evaluate(&mut self, classes: [u8; 4]) -> Result<Trial, MonteCarloError> {
        if let Some(t) = self.trials.iter().find(|t| t.classes == classes) {
            return Ok(t.clone());
        }
        let b = self.bounds(classes)?;
        let y = self.values(&self.unit, self.samples, &b);
        let t = trial(classes, &y, self.p, self.criterion);
        self.trials.push(t.clone());
        Ok(t)
    }

    /// Level-0 shares of the unscaled (non-gear) groups at `classes`.
    fn non_gear(&self, classes: [u8; 4]) -> Result<NonGearShares, MonteCarloError> {
        let mut mc = self.mc.clone();
        for (c, b) in mc.map.columns.iter_mut().zip(self.bounds(classes)?) {
            c.source.bound_m = b;
        }
        let scaled: Vec<(GearKind, SourceType)> = self
            .mc
            .map
            .columns
            .iter()
            .zip(&self.scaled)
            .filter(|(_, s)| s.is_some())
            .map(|(c, _)| c.source.group())
            .collect();
        let groups: Vec<GroupShare> = linear_shares(&mc, 0)
            .into_iter()
            .filter(|g| !scaled.contains(&(g.kind, g.source_type)))
            .collect();
        Ok(NonGearShares { classes, total: groups.iter().map(|g| g.share).sum(), groups })
    }

    /// Greedy loosening from `cur` (§4.2 step 3): among the feasible single-class moves take the
    /// largest cost saved per unit of the criterion spent, until none is feasible.
    fn greedy(&mut self, mut cur: Trial, target: f64, costs: &[f64; 4]) -> Result<Trial, MonteCarloError> {
        loop {
            let mut best: Option<(f64, Trial)> = None;
            for g in 0..4 {
                if cur.classes[g] >= 11 {
                    continue;
                }
                let mut c = cur.classes;
                c[g] += 1;
                let t = self.evaluate(c)?;
                if t.value <= target {
                    let dq = t.value - cur.value;
                    let score = if dq > 0.0 { costs[g] / dq } else { f64::INFINITY };
                    if best.as_ref().is_none_or(|(s, _)| score > *s) {
                        best = Some((score, t));
                    }
                }
            }
            match best {
                Some((_, t)) => cur = t,
                None => return Ok(cur),
            }
        }
    }

    /// The best feasible exchange from `cur` (§4.2 step 4): loosen g by one class and tighten h by
    /// one where c_g > c_h (the cost falls by c_g − c_h); the largest saving, then the smallest
    /// criterion value.
    fn exchange(
        &mut self,
        cur: &Trial,
        target: f64,
        costs: &[f64; 4],
    ) -> Result<Option<Trial>, MonteCarloError> {
        let mut best: Option<(f64, Trial)> = None;
        for g in 0..4 {
            for h in 0..4 {
                if g == h || cur.classes[g] >= 11 || cur.classes[h] <= 1 || costs[g] <= costs[h] {
                    continue;
                }
                let mut c = cur.classes;
                c[g] += 1;
                c[h] -= 1;
                let t = self.evaluate(c)?;
                let saving = costs[g] - costs[h];
                let better =
                    best.as_ref().is_none_or(|(s, b)| saving > *s || (saving == *s && t.value < b.value));
                if t.value <= target && better {
                    best = Some((saving, t));
                }
            }
        }
        Ok(best.map(|(_, t)| t))
    }
}

/// Cost Σ c_g (11 − A_g) of a design: every class step tighter than 11 costs its weight.
pub fn design_cost(classes: [u8; 4], costs: &[f64; 4]) -> f64 {
    classes.iter().zip(costs).map(|(&a, c)| c * f64::from(11 - a.min(11))).sum()
}

/// CVaR_p of sorted values: the Rockafellar–Uryasev minimum c + Σ(y − c)₊/(n(1 − p)), attained
/// at c = y_(⌈np⌉), with the asymptotic 95 % half-width 1.96 √(Var((y − c)₊)/n)/(1 − p).
pub fn cvar_sorted(y: &[f64], p: f64) -> (f64, f64) {
    let n = y.len();
    let k = ((n as f64 * p).ceil() as usize).clamp(1, n);
    let c = y[k - 1];
    let tail: Vec<f64> = y[k - 1..].iter().map(|v| v - c).collect();
    let nf = n as f64;
    let mean = tail.iter().sum::<f64>() / nf;
    let second = tail.iter().map(|t| t * t).sum::<f64>() / nf;
    let var = (second - mean * mean).max(0.0);
    (c + mean / (1.0 - p), 1.96 * (var / nf).sqrt() / (1.0 - p))
}

/// The trial of `classes` from the sorted values `y`.
fn trial(classes: [u8; 4], y: &[f64], p: f64, criterion: Criterion) -> Trial {
    let quantile = quantile_sorted(y, p);
    let (cvar, cvar_half) = cvar_sorted(y, p);
    let n = y.len() as u64;
    let (r1, r2) = order_statistic_interval(n, p, INTERVAL_LEVEL);
    let q_half = 0.5 * (y[((r2 - 1) as usize).min(y.len() - 1)] - y[(r1 - 1) as usize]);
    let (value, half_width) = match criterion {
        Criterion::Quantile => (quantile, q_half),
        Criterion::Cvar => (cvar, cvar_half),
    };
    Trial { classes, quantile, cvar, value, half_width }
}

/// Every ordered pair of visited designs (tighter ≤ looser class by class): decreases of the
/// criterion, and those larger than the interval half-width.
pub fn monotonicity(trials: &[Trial]) -> MonotonicityCheck {
    let mut out = MonotonicityCheck { pairs: 0, decreases: 0, largest_decrease: 0.0, violations: vec![] };
    for a in trials {
        for b in trials {
            let ordered = a.classes != b.classes && a.classes.iter().zip(&b.classes).all(|(x, y)| x <= y);
            if !ordered {
                continue;
            }
            out.pairs += 1;
            let drop = a.value - b.value;
            if drop > 0.0 {
                out.decreases += 1;
                out.largest_decrease = out.largest_decrease.max(drop);
                let half_width = a.half_width.max(b.half_width);
                if drop > half_width {
                    out.violations.push(MonotonicityViolation {
                        tighter: a.classes,
                        looser: b.classes,
                        tighter_value: a.value,
                        looser_value: b.value,
                        half_width,
                    });
                }
            }
        }
    }
    out
}

fn unit_draws(mc: &MonteCarlo, samples: u64, stream: u32) -> Vec<(f64, f64)> {
    let w = mc.map.columns.len();
    let mut unit = vec![(0.0, 0.0); samples as usize * w];
    let unit_map = {
        let mut m = mc.map.clone();
        m.columns.iter_mut().for_each(|c| c.source.bound_m = 1.0);
        m
    };
    unit.par_chunks_mut(w.max(1)).enumerate().for_each(|(s, out)| {
        draw_inputs(&unit_map, mc.seed(), s as u64, |_| stream, out);
    });
    unit
}

/// Finds the loosest classes (§4.2): floor, the common class (its whole table 1..=11), greedy
/// loosening by cost saved per unit of the criterion spent, the optional exchange pass (then
/// greedy again, until no exchange lowers the cost), validation on an independent stream; with
/// the marginal criterion increase per gear, the non-gear sources' shares and the monotonicity
/// check over every visited design (§4.3).
pub fn allocate(
    train: &GearTrain,
    tolerances: &ToleranceSpec,
    request: &AllocationRequest,
) -> Result<Allocation, MonteCarloError> {
    let mut spec = tolerances.clone();
    spec.tolerances.gears.standard = GearStandard::Iso2013;
    for c in [
        &mut spec.tolerances.gears.ring,
        &mut spec.tolerances.gears.sun,
        &mut spec.tolerances.gears.small_star,
        &mut spec.tolerances.gears.large_star,
    ] {
        *c = Some(5);
    }
    let model = spec.validate(train)?;
    let mc = MonteCarlo::new(train, model)?;
    let scaled = mc
        .map
        .columns
        .iter()
        .map(|c| {
            let gear_type = matches!(
                c.source.kind,
                SourceType::Eccentricity | SourceType::BasePitch | SourceType::Profile
            );
            (gear_type && c.source.origin.starts_with("ISO 1328")).then_some(c.source.body.kind)
        })
        .collect();
    let unit = unit_draws(&mc, request.samples, stream::MAIN);
    let mut d = Designer {
        mc,
        train,
        scaled,
        unit,
        samples: request.samples as usize,
        p: request.quantile,
        criterion: request.criterion,
        trials: vec![],
    };
    let floor = d.evaluate([1; 4])?;
    let common_table = (1..=11).map(|a| d.evaluate([a; 4])).collect::<Result<Vec<_>, _>>()?;
    let feasible = floor.value <= request.target;
    let mut out = Allocation {
        request: request.clone(),
        floor_budget_share: (floor.value - 1.0) / (request.target - 1.0),
        floor,
        feasible,
        common_table: common_table.clone(),
        common: None,
        design: None,
        marginal: [None; 4],
        validation: None,
        trials: vec![],
        greedy: None,
        exchanges: vec![],
        cost: None,
        non_gear_shares_floor: d.non_gear([1; 4])?,
        non_gear_shares_design: None,
        monotonicity: monotonicity(&[]),
        validation_cvar: None,
    };
    if feasible {
        let common = common_table.iter().rev().find(|t| t.value <= request.target).cloned();
        let start = common.clone().unwrap_or_else(|| out.floor.clone());
        let greedy = d.greedy(start, request.target, &request.costs)?;
        let mut cur = greedy.clone();
        if request.exchange {
            while let Some(t) = d.exchange(&cur, request.target, &request.costs)? {
                out.exchanges.push(t.clone());
                cur = d.greedy(t, request.target, &request.costs)?;
                if cur.classes != out.exchanges[out.exchanges.len() - 1].classes {
                    out.exchanges.push(cur.clone());
                }
            }
        }
        for g in 0..4 {
            if cur.classes[g] < 11 {
                let mut c = cur.classes;
                c[g] += 1;
                out.marginal[g] = Some(d.evaluate(c)?.value - cur.value);
            }
        }
        let b = d.bounds(cur.classes)?;
        let vunit = unit_draws(&d.mc, request.validation_samples, stream::VALIDATION);
        let y = d.values(&vunit, request.validation_samples as usize, &b);
        let n = y.len() as u64;
        let (r1, r2) = order_statistic_interval(n, request.quantile, INTERVAL_LEVEL);
        let exceed = y.iter().filter(|&&v| v > request.target).count() as f64 / n as f64;
        out.validation = Some([
            quantile_sorted(&y, request.quantile),
            y[(r1 - 1) as usize],
            y[((r2 - 1) as usize).min(y.len() - 1)],
            exceed,
        ]);
        let (cv, cv_half) = cvar_sorted(&y, request.quantile);
        out.validation_cvar = Some([cv, cv_half]);
        out.cost =
            Some([design_cost(greedy.classes, &request.costs), design_cost(cur.classes, &request.costs)]);
        out.non_gear_shares_design = Some(d.non_gear(cur.classes)?);
        out.common = common;
        out.greedy = Some(greedy);
        out.design = Some(cur);
    }
    out.monotonicity = monotonicity(&d.trials);
    out.trials = d.trials;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With n p whole, the Rockafellar–Uryasev minimum is exactly the mean of the n(1 − p)
    /// largest values (here 1..=100, p = 0.95: the mean of 96..=100 is 98).
    #[test]
    fn cvar_is_the_mean_of_the_worst_tail() {
        let y: Vec<f64> = (1..=100).map(f64::from).collect();
        let (cvar, half) = cvar_sorted(&y, 0.95);
        assert!((cvar - 98.0).abs() < 1e-12, "{cvar}");
        assert!(half > 0.0);
    }

    fn t(classes: [u8; 4], value: f64, half_width: f64) -> Trial {
        Trial { classes, quantile: value, cvar: value, value, half_width }
    }

    /// A looser design with a lower criterion is a decrease; beyond the larger half-width it is a
    /// violation. Unordered pairs (one class up, another down) are not compared.
    #[test]
    fn monotonicity_reports_decreases_beyond_the_interval() {
        let trials = [
            t([5, 5, 5, 5], 1.20, 0.01),
            t([6, 5, 5, 5], 1.195, 0.01),
            t([6, 6, 5, 5], 1.15, 0.01),
            t([4, 7, 5, 5], 1.0, 0.01),
        ];
        let m = monotonicity(&trials);
        assert_eq!(m.pairs, 3);
        assert_eq!(m.decreases, 3);
        assert_eq!(m.violations.len(), 2);
        assert!((m.largest_decrease - 0.05).abs() < 1e-12);
        assert_eq!((m.violations[0].tighter, m.violations[0].looser), ([5, 5, 5, 5], [6, 6, 5, 5]));
    }
}
