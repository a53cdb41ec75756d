//! `epicyclic mc-design`: the loosest ISO 1328-1:2013 class per gear kind meeting a target
//! quantile of the LSC (MONTECARLO.md §4), with common random numbers.

use crate::input::InputError;
use crate::mc::{parse_count, Format, StudyArgs};
use anyhow::Result;
use clap::Args;
use epicyclic::study::monte_carlo::{allocate, Allocation, AllocationRequest, Criterion};
use std::fmt::Write;

/// Arguments of `epicyclic mc-design`.
#[derive(Args, Debug)]
pub struct DesignArgs {
    #[command(flatten)]
    pub study: StudyArgs,
    /// Target of the quantile, e.g. 1.10.
    #[arg(long)]
    pub target: f64,
    /// Probability of the quantile.
    #[arg(long, default_value_t = 0.95)]
    pub quantile: f64,
    /// Common-random-number samples per trial design.
    #[arg(long, default_value = "2e4")]
    pub samples: String,
    /// Samples of the validation run on an independent stream.
    #[arg(long, default_value = "1e5")]
    pub validation_samples: String,
    /// Cost per class step: ring=1,sun=1,small_star=N,large_star=N (default: part counts).
    #[arg(long)]
    pub cost: Option<String>,
    /// What to print on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// What must meet the target: the quantile Q_p, or CVaR_p (the mean of the worst 1 − p,
    /// provably nondecreasing in every tolerance).
    #[arg(long, value_enum, default_value_t = CriterionArg::Quantile)]
    pub criterion: CriterionArg,
    /// After the greedy loosening, try "loosen one gear, tighten another" pairs that lower the
    /// cost and stay feasible (then loosen greedily again), until none does.
    #[arg(long)]
    pub exchange: bool,
}

/// `--criterion`.
#[derive(Clone, Copy, Debug, clap::ValueEnum, PartialEq, Eq)]
pub enum CriterionArg {
    /// The quantile Q_p (--quantile p).
    Quantile,
    /// CVaR_p, the mean of the worst 1 − p.
    Cvar,
}

fn costs(text: Option<&str>, n: usize) -> Result<[f64; 4]> {
    let mut c = [1.0, 1.0, n as f64, n as f64];
    let Some(text) = text else { return Ok(c) };
    for item in text.split(',') {
        let (k, v) = item
            .split_once('=')
            .ok_or_else(|| InputError(format!("--cost {item}: expected KIND=WEIGHT, e.g. ring=1")))?;
        let i = ["ring", "sun", "small_star", "large_star"]
            .iter()
            .position(|x| *x == k.trim())
            .ok_or_else(|| InputError(format!("--cost {k}: expected ring, sun, small_star or large_star")))?;
        c[i] = v
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|w| w.is_finite() && *w > 0.0)
            .ok_or_else(|| InputError(format!("--cost {k}={v}: expected a positive weight")))?;
    }
    Ok(c)
}

/// Runs `epicyclic mc-design`.
pub fn run(args: &DesignArgs) -> Result<()> {
    if !(args.quantile > 0.0 && args.quantile < 1.0) {
        return Err(
            InputError(format!("--quantile {}: expected a probability in (0, 1)", args.quantile)).into()
        );
    }
    if !(args.target.is_finite() && args.target >= 1.0) {
        return Err(InputError(format!("--target {}: expected an LSC of at least 1", args.target)).into());
    }
    let loaded = args.study.load()?;
    crate::mc::study(&loaded)?;
    crate::input::print_warnings(&epicyclic::validity::stiffness_warnings(&loaded.train));
    let request = AllocationRequest {
        target: args.target,
        quantile: args.quantile,
        samples: parse_count("--samples", &args.samples)?,
        validation_samples: parse_count("--validation-samples", &args.validation_samples)?,
        costs: costs(args.cost.as_deref(), loaded.train.star_count())?,
        criterion: match args.criterion {
            CriterionArg::Quantile => Criterion::Quantile,
            CriterionArg::Cvar => Criterion::Cvar,
        },
        exchange: args.exchange,
    };
    let pool = args.study.pool()?;
    let result = pool
        .install(|| allocate(&loaded.train, &loaded.tolerances, &request))
        .map_err(|e| InputError(e.to_string()))?;
    let text = match args.format {
        Format::Json => serde_json::to_string_pretty(&result)? + "\n",
        Format::Table => table(&result, &request),
    };
    crate::output::print_stdout(&text)
}

fn criterion_name(r: &AllocationRequest) -> String {
    match r.criterion {
        Criterion::Quantile => format!("Q_{}", r.quantile),
        Criterion::Cvar => format!("CVaR_{}", r.quantile),
    }
}

/// The stdout table of `mc-design`.
fn table(result: &Allocation, request: &AllocationRequest) -> String {
    let mut t = String::new();
    let c = criterion_name(request);
    let _ = writeln!(t, "inverse design (ISO 1328-1:2013 classes of ring, sun, small star, large star)");
    let _ = writeln!(t, "target {c} <= {}, {} CRN samples per trial", request.target, request.samples);
    let _ = writeln!(
        t,
        "floor (class 1): {c} = {:.4}: the non-gear sources alone use {:.0} % of the budget",
        result.floor.value,
        100.0 * result.floor_budget_share
    );
    let shares: Vec<String> = result
        .non_gear_shares_floor
        .groups
        .iter()
        .take(4)
        .map(|g| format!("{} {:.3}", g.group, g.share))
        .collect();
    let _ = writeln!(
        t,
        "  Level-0 shares of mesh (1,1) at the floor, non-gear sources {:.3}: {}",
        result.non_gear_shares_floor.total,
        shares.join(", ")
    );
    for tr in &result.common_table {
        let _ =
            writeln!(t, "  common class {:>2}: {c} = {:.4} ± {:.4}", tr.classes[0], tr.value, tr.half_width);
    }
    match (&result.design, result.validation) {
        (Some(d), Some(v)) => {
            if let Some(g) = result.greedy.as_ref().filter(|g| g.classes != d.classes) {
                let _ = writeln!(t, "greedy {:?}: {c} = {:.4} (CRN)", g.classes, g.value);
                let _ = writeln!(t, "exchange pass: {} step(s)", result.exchanges.len());
            }
            let _ = writeln!(t, "design {:?}: {c} = {:.4} (CRN)", d.classes, d.value);
            if let Some([before, after]) = result.cost {
                let _ = writeln!(t, "cost sum c_g (11 - A_g): greedy {before}, design {after}");
            }
            let _ = writeln!(
                t,
                "validation ({} samples, stream 2): Q = {:.4} [{:.4}, {:.4}], P(LSC > target) = {:.4}",
                request.validation_samples, v[0], v[1], v[2], v[3]
            );
            if let Some([cv, h]) = result.validation_cvar {
                let _ = writeln!(t, "validation CVaR_{} = {cv:.4} ± {h:.4}", request.quantile);
            }
            let m: Vec<String> =
                result.marginal.iter().map(|x| x.map_or("-".into(), |x| format!("{x:+.4}"))).collect();
            let _ = writeln!(
                t,
                "marginal {c} per extra class (ring, sun, small star, large star): {}",
                m.join(", ")
            );
        }
        _ => {
            let _ = writeln!(
                t,
                "infeasible by gear classes: even class 1 gives {c} = {:.4}; the bearings and seat positions limit the design",
                result.floor.value
            );
        }
    }
    let mono = &result.monotonicity;
    let _ = writeln!(
        t,
        "monotonicity over {} ordered pairs of visited designs: {} decreases (largest {:.5}), {} beyond the 95 % interval",
        mono.pairs,
        mono.decreases,
        mono.largest_decrease,
        mono.violations.len()
    );
    for v in &mono.violations {
        let _ = writeln!(
            t,
            "  violation: {:?} -> {:?}: {:.4} -> {:.4} (half-width {:.4})",
            v.tighter, v.looser, v.tighter_value, v.looser_value, v.half_width
        );
    }
    t
}
