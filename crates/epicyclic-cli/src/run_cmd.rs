//! `epicyclic run`: the exact periodic steady state of a linear model and its load sharing.

use crate::input::ModelArgs;
use crate::output::{ensure_dir, finish, write_time_series, History, Summary};
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use epicyclic::{PeriodicRun, RunOptions};
use std::path::PathBuf;

/// Output format on stdout.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    /// Aligned table for people.
    Table,
    /// JSON summary.
    Json,
}

/// Arguments of `epicyclic run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Directory for timeseries.csv and summary.json.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// What to print on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Also write time-history plots (PNG and SVG) into --out.
    #[arg(long, requires = "out")]
    pub plot: bool,
    /// Samples per period of the fastest excitation (≥ 4).
    #[arg(long, default_value_t = 200)]
    pub samples_per_fastest_period: usize,
}

/// Runs `epicyclic run`.
pub fn run(args: &RunArgs) -> Result<()> {
    if let Some(spec) = args.model.topology()? {
        return crate::planetary_cmd::run(args, &spec);
    }
    let (spec, _) = args.model.load()?;
    let options = RunOptions { samples_per_fastest_period: args.samples_per_fastest_period };
    let run = PeriodicRun::with_options(&spec, options).context("exact periodic solution")?;
    let summary = Summary::new(
        args.model.label(),
        "exact periodic steady state",
        &run.train,
        Ok(&run.sharing),
        run.sharing.window_s,
        run.times_s.len(),
    );
    if let Some(dir) = &args.out {
        ensure_dir(dir)?;
        write_time_series(&dir.join("timeseries.csv"), &run.system, &run.times_s, &run.mesh_forces_n)?;
    }
    let plot = args.plot.then(|| History {
        system: &run.system,
        label: format!("{} (exact periodic)", args.model.label()),
        times_s: &run.times_s,
        forces_n: &run.mesh_forces_n,
    });
    finish(&summary, args.out.as_deref(), plot, args.format == Format::Json)
}
