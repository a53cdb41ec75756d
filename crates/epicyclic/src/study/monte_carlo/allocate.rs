//! Inverse design (§4): the loosest ISO 1328-1:2013 class per gear kind whose quantile of the
//! LSC meets a target, with common random numbers and exact recombination: the unit-bound draws
//! of every sample are fixed once, and a trial design only rescales the gear sources' bounds
//! (every law is a scale family) before the maximum search.

use super::sample::{draw_inputs, SampleEvaluator};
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
}

/// One evaluated design.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Trial {
    /// Classes of ring, sun, small star, large star.
    pub classes: [u8; 4],
    /// The quantile of max over stages of the LSC.
    pub quantile: f64,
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
        let t = Trial { classes, quantile: quantile_sorted(&y, self.p) };
        self.trials.push(t.clone());
        Ok(t)
    }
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

/// Finds the loosest classes (§4.2): floor, bisection on the common class, greedy loosening by
/// cost saved per unit of quantile spent, validation on an independent stream.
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
        trials: vec![],
    };
    let floor = d.evaluate([1; 4])?;
    let common_table = (1..=11).map(|a| d.evaluate([a; 4])).collect::<Result<Vec<_>, _>>()?;
    let feasible = floor.quantile <= request.target;
    let mut out = Allocation {
        request: request.clone(),
        floor,
        feasible,
        common_table: common_table.clone(),
        common: None,
        design: None,
        marginal: [None; 4],
        validation: None,
        trials: vec![],
    };
    if feasible {
        let common = common_table.iter().rev().find(|t| t.quantile <= request.target).cloned();
        let mut cur = common.clone().unwrap_or_else(|| out.floor.clone());
        loop {
            let mut best: Option<(f64, Trial)> = None;
            for g in 0..4 {
                if cur.classes[g] >= 11 {
                    continue;
                }
                let mut c = cur.classes;
                c[g] += 1;
                let t = d.evaluate(c)?;
                if t.quantile <= request.target {
                    let dq = t.quantile - cur.quantile;
                    let score = if dq > 0.0 { request.costs[g] / dq } else { f64::INFINITY };
                    if best.as_ref().is_none_or(|(s, _)| score > *s) {
                        best = Some((score, t));
                    }
                }
            }
            match best {
                Some((_, t)) => cur = t,
                None => break,
            }
        }
        for g in 0..4 {
            if cur.classes[g] < 11 {
                let mut c = cur.classes;
                c[g] += 1;
                out.marginal[g] = Some(d.evaluate(c)?.quantile - cur.quantile);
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
        out.common = common;
        out.design = Some(cur);
    }
    out.trials = d.trials;
    Ok(out)
}
