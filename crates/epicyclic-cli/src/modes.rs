//! `epicyclic modes` (being written).

use anyhow::Result;
use clap::Args;

/// Arguments of `epicyclic modes`.
#[derive(Args, Debug)]
pub struct ModesArgs {
    #[command(flatten)]
    model: crate::input::ModelArgs,
}

/// Runs `epicyclic modes`.
pub fn run(args: &ModesArgs) -> Result<()> {
    let _ = args.model.load()?;
    anyhow::bail!("modal analysis is not available yet")
}
