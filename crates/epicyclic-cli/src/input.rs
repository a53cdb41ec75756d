//! Model input shared by every subcommand: a model file or a preset, then `--set` overrides.

use anyhow::{Context, Result};
use clap::Args;
use epicyclic::model::{Document, GearTrain, TopologySpec, TrainSpec, ValidModel};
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

    /// The model in either form (a star train, or topology data when the preset is a planetary
    /// one or the file has `[[member]]` / `[[planet_set]]` tables), with the overrides applied
    /// (no validation yet).
    pub fn document(&self) -> Result<Document> {
        let base = match &self.model {
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| InputError(format!("cannot read model file {}: {e}", path.display())))?;
                Document::from_toml_str(&text).map_err(|e| InputError(format!("{}: {e}", path.display())))?
            }
            None => Document::preset(self.preset.as_deref().unwrap_or("paper"))
                .map_err(|e| InputError(e.to_string()))?,
        };
        Ok(base.with_assignments(&self.set).map_err(|e| InputError(e.to_string()))?)
    }

    /// The model in the topology form (PLANETARY.md §1.2), with the overrides applied; `None` for
    /// a star model.
    pub fn topology(&self) -> Result<Option<TopologySpec>> {
        Ok(match self.document()? {
            Document::Topology(spec) => Some(spec),
            Document::Star(_) => None,
        })
    }

    /// The star-train spec with the overrides applied (no validation yet); a planetary model is
    /// an input error for the commands that take star trains only.
    pub fn spec(&self) -> Result<TrainSpec> {
        match self.document()? {
            Document::Star(spec) => Ok(spec),
            Document::Topology(_) => Err(InputError(format!(
                "model `{}` is a planetary (topology) model; this command takes star-train models only (run, simulate, modes, sweep, export-system and mc take both)",
                self.label()
            ))
            .into()),
        }
    }

    /// Loads, overrides and validates a star-train model.
    pub fn load(&self) -> Result<(TrainSpec, GearTrain)> {
        let spec = self.spec()?;
        let train = spec.validate().map_err(|e| InputError(e.to_string()))?;
        print_warnings(&train.warnings);
        Ok((spec, train))
    }
}

/// Validation warnings on stderr.
pub fn print_warnings(warnings: &[String]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

/// `epicyclic show-model`: the resolved model as TOML.
pub fn show_model(args: &ModelArgs) -> Result<()> {
    let doc = args.document()?;
    let valid = doc.validate().map_err(|e| InputError(e.to_string()))?;
    print_warnings(valid.warnings());
    let resolved = doc.resolved().map_err(|e| InputError(e.to_string()))?;
    let text = resolved.to_toml_string().context("writing the model as TOML")?;
    match &valid {
        ValidModel::Star(train) => crate::output::print_stdout(&annotate_stiffness(&text, train)),
        ValidModel::Topology(_) => crate::output::print_stdout(&text),
    }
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
