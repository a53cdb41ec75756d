//! `epicyclic sweep` (being written).

use anyhow::Result;
use clap::Args;

/// Arguments of `epicyclic sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    model: crate::input::ModelArgs,
}

/// Runs `epicyclic sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let _ = args.model.load()?;
    anyhow::bail!("sweeps are not available yet")
}
