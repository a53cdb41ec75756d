//! `epicyclic run`: the exact periodic steady state of a linear model and its load sharing.

use crate::input::ModelArgs;
use crate::output::{ensure_dir, finish, print_result_warnings, write_time_series, History, Summary};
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

/// What a periodic run produced, whichever solver.
struct Outcome<'a> {
    method: &'a str,
    plot_suffix: &'a str,
    train: &'a epicyclic::model::GearTrain,
    system: &'a epicyclic::assembly::System,
    sharing: &'a epicyclic::analysis::LoadSharing,
    times_s: &'a [f64],
    forces_n: &'a [Vec<f64>],
}

/// Runs `epicyclic run`: the exact harmonic solution for constant stiffness, monodromy shooting
/// over the mesh period (`TimeVaryingRun`) for linear meshes with time-varying stiffness.
pub fn run(args: &RunArgs) -> Result<()> {
    if let Some(spec) = args.model.topology()? {
        return crate::planetary_cmd::run(args, &spec);
    }
    let (spec, train) = args.model.load()?;
    if train.is_linear_time_periodic() {
        let run = epicyclic::TimeVaryingRun::new(&spec, epicyclic::DEFAULT_STEPS_PER_MESH_PERIOD)
            .context("periodic solution with time-varying stiffness")?;
        return report(
            args,
            &Outcome {
                method: epicyclic::summary::TIME_VARYING_METHOD,
                plot_suffix: "periodic, time-varying stiffness",
                train: &run.train,
                system: &run.system,
                sharing: &run.sharing,
                times_s: &run.times_s,
                forces_n: &run.mesh_forces_n,
            },
        );
    }
    let options = RunOptions { samples_per_fastest_period: args.samples_per_fastest_period };
    let run = PeriodicRun::with_options(&spec, options).context("exact periodic solution")?;
    report(
        args,
        &Outcome {
            method: "exact periodic steady state",
            plot_suffix: "exact periodic",
            train: &run.train,
            system: &run.system,
            sharing: &run.sharing,
            times_s: &run.times_s,
            forces_n: &run.mesh_forces_n,
        },
    )
}

fn report(args: &RunArgs, o: &Outcome) -> Result<()> {
    let summary =
        Summary::steady(args.model.label(), o.method, o.train, o.system, o.sharing, o.times_s.len());
    print_result_warnings(&summary);
    if let Some(dir) = &args.out {
        ensure_dir(dir)?;
        write_time_series(&dir.join("timeseries.csv"), o.system, o.times_s, o.forces_n)?;
    }
    let plot = args.plot.then(|| History {
        system: o.system,
        label: format!("{} ({})", args.model.label(), o.plot_suffix),
        times_s: o.times_s,
        forces_n: o.forces_n,
    });
    finish(&summary, args.out.as_deref(), plot, args.format == Format::Json)
}
