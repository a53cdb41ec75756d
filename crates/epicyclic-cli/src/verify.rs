//! `epicyclic verify` (being written).

use anyhow::Result;
use clap::Args;

/// Arguments of `epicyclic verify`.
#[derive(Args, Debug)]
pub struct VerifyArgs {
    #[command(flatten)]
    model: crate::input::ModelArgs,
}

/// Runs `epicyclic verify`.
pub fn run(args: &VerifyArgs) -> Result<()> {
    let _ = args.model.load()?;
    anyhow::bail!("the tooth-contact verification model is not available yet")
}
