//! `epicyclic mc-design`: the loosest ISO 1328-1:2013 class per gear kind meeting a target
//! quantile of the LSC (MONTECARLO.md §4), with common random numbers.

use crate::input::InputError;
use crate::mc::{parse_count, Format, StudyArgs};
use anyhow::Result;
use clap::Args;
use epicyclic::study::monte_carlo::{allocate, AllocationRequest};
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
    let request = AllocationRequest {
        target: args.target,
        quantile: args.quantile,
        samples: parse_count("--samples", &args.samples)?,
        validation_samples: parse_count("--validation-samples", &args.validation_samples)?,
        costs: costs(args.cost.as_deref(), loaded.train.star_count())?,
    };
    let pool = args.study.pool()?;
    let result = pool
        .install(|| allocate(&loaded.train, &loaded.tolerances, &request))
        .map_err(|e| InputError(e.to_string()))?;
    let text = match args.format {
        Format::Json => serde_json::to_string_pretty(&result)? + "\n",
        Format::Table => {
            let mut t = String::new();
            let p = args.quantile;
            let _ =
                writeln!(t, "inverse design (ISO 1328-1:2013 classes of ring, sun, small star, large star)");
            let _ = writeln!(t, "target Q_{p} <= {}, {} CRN samples per trial", args.target, request.samples);
            let _ = writeln!(t, "floor (class 1): Q = {:.4}", result.floor.quantile);
            for c in &result.common_table {
                let _ = writeln!(t, "  common class {:>2}: Q = {:.4}", c.classes[0], c.quantile);
            }
            match (&result.design, result.validation) {
                (Some(d), Some(v)) => {
                    let _ = writeln!(t, "design {:?}: Q = {:.4} (CRN)", d.classes, d.quantile);
                    let _ = writeln!(
                        t,
                        "validation ({} samples, stream 2): Q = {:.4} [{:.4}, {:.4}], P(LSC > target) = {:.4}",
                        request.validation_samples, v[0], v[1], v[2], v[3]
                    );
                    let m: Vec<String> = result
                        .marginal
                        .iter()
                        .map(|x| x.map_or("-".into(), |x| format!("{x:+.4}")))
                        .collect();
                    let _ = writeln!(
                        t,
                        "marginal Q per extra class (ring, sun, small star, large star): {}",
                        m.join(", ")
                    );
                }
                _ => {
                    let _ = writeln!(
                        t,
                        "infeasible by gear classes: even class 1 gives Q = {:.4}",
                        result.floor.quantile
                    );
                }
            }
            t
        }
    };
    crate::output::print_stdout(&text)
}
