//! Model input shared by every subcommand: a model file or a preset, then `--set` overrides.

use anyhow::{Context, Result};
use clap::Args;
use epicyclic::model::{preset, topology_preset, GearTrain, TopologySpec, TrainSpec};
use std::path::PathBuf;

/// Bad user input: reported with exit code 2.
#[derive(Debug)]
pub struct InputError(pub String);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// Which model to use.
#[derive(Args, Debug, Clone)]
pub struct ModelArgs {
    /// Model file (TOML). Without it, the preset given by --preset (default `paper`).
    pub model: Option<PathBuf>,
    /// Built-in preset (see `epicyclic presets`).
    #[arg(long, conflicts_with = "model")]
    pub preset: Option<String>,
    /// Override any model field: PATH=VALUE (TOML value), e.g. stage1.drive_pressure_angle_deg=26.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
}

impl ModelArgs {
    /// A label for reports: the file name or the preset name.
    pub fn label(&self) -> String {
        match (&self.model, &self.preset) {
            (Some(p), _) => p.display().to_string(),
            (None, Some(p)) => p.clone(),
            (None, None) => "paper".to_string(),
        }
    }

    /// The model in the topology form (PLANETARY.md §1.2), with the overrides applied, when the
    /// preset is a planetary one or the file has `[[member]]` tables; `None` for a star model.
    pub fn topology(&self) -> Result<Option<TopologySpec>> {
        let base = match (&self.model, self.preset.as_deref()) {
            (Some(path), _) => {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| InputError(format!("cannot read model file {}: {e}", path.display())))?;
                let is_topology = text.parse::<toml::Table>().is_ok_and(|t| t.contains_key("member"));
                if !is_topology {
                    return Ok(None);
                }
                TopologySpec::from_toml_str(&text)
                    .map_err(|e| InputError(format!("{}: {e}", path.display())))?
            }
            (None, Some(name)) => match topology_preset(name) {
                Some(spec) => spec.map_err(|e| InputError(e.to_string()))?,
                None => return Ok(None),
            },
            (None, None) => return Ok(None),
        };
        Ok(Some(base.with_assignments(&self.set).map_err(|e| InputError(e.to_string()))?))
    }

    /// Loads the spec and applies the overrides (no validation yet).
    pub fn spec(&self) -> Result<TrainSpec> {
        let base = match &self.model {
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| InputError(format!("cannot read model file {}: {e}", path.display())))?;
                TrainSpec::from_toml_str(&text).map_err(|e| InputError(format!("{}: {e}", path.display())))?
            }
            None => {
                preset(self.preset.as_deref().unwrap_or("paper")).map_err(|e| InputError(e.to_string()))?
            }
        };
        Ok(base.with_assignments(&self.set).map_err(|e| InputError(e.to_string()))?)
    }

    /// Loads, overrides and validates.
    pub fn load(&self) -> Result<(TrainSpec, GearTrain)> {
        let spec = self.spec()?;
        let train = spec.validate().map_err(|e| InputError(e.to_string()))?;
        for w in &train.warnings {
            eprintln!("warning: {w}");
        }
        Ok((spec, train))
    }
}

/// `epicyclic show-model`: the resolved model as TOML.
pub fn show_model(args: &ModelArgs) -> Result<()> {
    if let Some(spec) = args.topology()? {
        spec.validate().map_err(|e| InputError(e.to_string()))?;
        let text = spec.to_toml_string().context("writing the model as TOML")?;
        return crate::output::print_stdout(&text);
    }
    let (spec, train) = args.load()?;
    let resolved = spec.resolved().map_err(|e| InputError(e.to_string()))?;
    let text = resolved.to_toml_string().context("writing the model as TOML")?;
    crate::output::print_stdout(&annotate_stiffness(&text, &train))?;
    Ok(())
}

/// Appends the computed mean stiffness as a comment to each stage's `stiffness_mean` line (the
/// line exists only when the mean is computed from the geometry).
fn annotate_stiffness(text: &str, train: &GearTrain) -> String {
    let mut stage = None;
    let mut out = String::with_capacity(text.len() + 200);
    for line in text.lines() {
        if line.starts_with('[') {
            stage = match line {
                "[stage1]" => Some(0),
                "[stage2]" => Some(1),
                _ => None,
            };
        }
        out.push_str(line);
        if let (Some(k), true) = (stage, line.starts_with("stiffness_mean =")) {
            let what = if line.contains("Iso6336") { "ISO 6336-1 Method B" } else { "potential energy" };
            out.push_str(&format!(
                " # computed: {:.4e} N/m ({what}, drive flank)",
                train.stages[k].stiffness_n_per_m
            ));
        }
        out.push('\n');
    }
    out
}
