//! `epicyclic mc`: tolerance Monte Carlo of the load-sharing coefficient (MONTECARLO.md).
//!
//! The model comes as for `run` (file, `--preset`, `--set`); the tolerance file gives the error
//! distributions and the `[monte_carlo]` settings, which `--samples`, `--seed` and `--chunk-size`
//! override. Without `--out` the study runs in memory; with it, records stream to
//! `DIR/chunks/` and an interrupted run resumes. When the records would exceed
//! `--memory-budget-mb`, they are not held: the summary is made in two passes over the chunks
//! (read back from `--out`, or recomputed without it), bitwise the same as in memory.
//! `epicyclic mc missing DIR` lists the absent chunks of a study directory (`mc_missing.rs`).

use crate::input::{InputError, ModelArgs};
use crate::mc_store::{Manifest, RecordFormat, Store};
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use epicyclic::model::{Document, ValidModel};
use epicyclic::study::monte_carlo::{
    linear_shares, sobol, summarise, MonteCarlo, Records, SobolIndex, SobolOutput, ToleranceSpec, TrainFacts,
};
use std::path::PathBuf;
use std::sync::Mutex;

/// Output format on stdout.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    /// Aligned table for people.
    Table,
    /// JSON summary.
    Json,
}

/// Tolerance file and study settings shared by `mc` and `mc-design`.
#[derive(Args, Debug)]
pub struct StudyArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Tolerance file (TOML), e.g. examples/tolerances-class5.toml.
    #[arg(long, required = true)]
    pub tolerances: Option<PathBuf>,
    /// Seed of the counter-based generator (overrides [monte_carlo].seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores); results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Arguments of `epicyclic mc`.
#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct McArgs {
    /// `mc missing DIR`: the absent chunks of a study directory.
    #[command(subcommand)]
    pub action: Option<crate::mc_missing::McAction>,
    #[command(flatten)]
    pub study: StudyArgs,
    /// Number of samples, e.g. 100000 or 1e5 (overrides [monte_carlo].samples).
    #[arg(long)]
    pub samples: Option<String>,
    /// Samples per chunk (overrides [monte_carlo].chunk_size).
    #[arg(long)]
    pub chunk_size: Option<usize>,
    /// Directory for manifest.json, chunks/, summary.json and report.md (resumable).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Record file format in --out.
    #[arg(long, value_enum, default_value_t = default_records())]
    pub records: RecordFormat,
    /// What to print on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Also write the histogram and ranking plots (PNG and SVG) into --out.
    #[arg(long, requires = "out")]
    pub plot: bool,
    /// Also estimate Sobol indices of the stage-1 LSC with this many base samples
    /// (cost: samples × (groups + 2) evaluations).
    #[arg(long)]
    pub sobol: Option<String>,
    /// Also write the influence map (mean forces, H per source and mesh) as JSON, for
    /// cross-checks such as bench/mc_numpy_baseline.py.
    #[arg(long)]
    pub export_map: Option<PathBuf>,
    /// Largest record size [MiB] held in memory; beyond it the summary is made in two passes
    /// over the chunks (read from --out, or recomputed without it), with the same result.
    #[arg(long, default_value_t = crate::mc_summary_pass::DEFAULT_BUDGET_MB)]
    pub memory_budget_mb: f64,
}

fn default_records() -> RecordFormat {
    if cfg!(feature = "parquet") {
        RecordFormat::Parquet
    } else {
        RecordFormat::Csv
    }
}

/// Parses a count written `100000`, `100_000` or `1e5`.
pub fn parse_count(flag: &str, text: &str) -> Result<u64> {
    let clean = text.replace('_', "");
    if let Ok(n) = clean.parse::<u64>() {
        return Ok(n);
    }
    match clean.parse::<f64>() {
        Ok(v) if v >= 1.0 && v.fract() == 0.0 && v <= 1e15 => Ok(v as u64),
        _ => {
            Err(InputError(format!("{flag} {text}: expected a whole number of samples, e.g. 100000 or 1e5"))
                .into())
        }
    }
}

/// The loaded study: train, tolerance spec (with CLI overrides) and the ready map.
pub struct Loaded {
    /// Validated train.
    pub train: epicyclic::model::GearTrain,
    /// Tolerances with CLI overrides.
    pub tolerances: ToleranceSpec,
}

/// A loaded study of a model in either form (`epicyclic mc`).
pub struct LoadedModel {
    /// The model with the overrides applied.
    pub document: Document,
    /// Validated.
    pub model: ValidModel,
    /// Tolerances with CLI overrides.
    pub tolerances: ToleranceSpec,
}

impl StudyArgs {
    /// The tolerance file (clap requires it unless a subcommand is given).
    pub fn tolerance_path(&self) -> Result<&std::path::Path> {
        self.tolerances.as_deref().ok_or_else(|| InputError("--tolerances FILE is required".into()).into())
    }

    /// Loads the model (either form) and the tolerance file, applies `--seed`.
    pub fn load_any(&self) -> Result<LoadedModel> {
        let path = self.tolerance_path()?;
        let document = self.model.document()?;
        let model = document.validate().map_err(|e| InputError(e.to_string()))?;
        crate::input::print_warnings(model.warnings());
        let text = std::fs::read_to_string(path)
            .map_err(|e| InputError(format!("cannot read tolerance file {}: {e}", path.display())))?;
        let mut tolerances = ToleranceSpec::from_toml_str(&text)
            .map_err(|e| InputError(format!("{}: {e}", path.display())))?;
        if let Some(seed) = self.seed {
            tolerances.monte_carlo.seed = seed;
        }
        Ok(LoadedModel { document, model, tolerances })
    }

    /// Loads a star-train model and the tolerance file (`mc-design`, whose ISO 1328 classes are
    /// those of the star train's four gear kinds); a planetary model is an input error.
    pub fn load(&self) -> Result<Loaded> {
        let LoadedModel { document, model, tolerances } = self.load_any()?;
        match (document, model) {
            (Document::Star(_), ValidModel::Star(train)) => Ok(Loaded { train, tolerances }),
            _ => Err(InputError(format!(
                "model `{}` is a planetary (topology) model: mc-design allocates ISO 1328 classes to the star \
                 train's ring, sun, small star and large star, and ISO classes are not mapped for planetary \
                 models yet; run `epicyclic mc` with explicit bounds (e.g. examples/tolerances-demo-30-30-90.toml)",
                self.model.label()
            ))
            .into()),
        }
    }

    /// A rayon pool of `--threads` workers.
    pub fn pool(&self) -> Result<rayon::ThreadPool> {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(n) = self.threads {
            if n == 0 {
                return Err(InputError("--threads 0: expected at least 1".into()).into());
            }
            b = b.num_threads(n);
        }
        b.build().context("starting worker threads")
    }
}

/// Builds the study or reports bad input (exit 2).
pub fn study(loaded: &Loaded) -> Result<MonteCarlo> {
    let model = loaded.tolerances.validate(&loaded.train).map_err(|e| InputError(format!("{}", e)))?;
    MonteCarlo::new(&loaded.train, model).map_err(|e| InputError(e.to_string()).into())
}

/// Builds the study of a model in either form or reports bad input (exit 2).
pub fn study_any(loaded: &LoadedModel) -> Result<MonteCarlo> {
    let model = loaded.tolerances.validate_model(&loaded.model).map_err(|e| InputError(format!("{}", e)))?;
    MonteCarlo::from_model(&loaded.model, model).map_err(|e| InputError(e.to_string()).into())
}

/// Runs `epicyclic mc`.
pub fn run(args: &McArgs) -> Result<()> {
    if let Some(action) = &args.action {
        return crate::mc_missing::run(action);
    }
    let budget = crate::mc_summary_pass::budget_bytes(args.memory_budget_mb)?;
    let mut loaded = args.study.load_any()?;
    let settings = &mut loaded.tolerances.monte_carlo;
    if let Some(s) = &args.samples {
        settings.samples = parse_count("--samples", s)?;
    }
    if let Some(b) = args.chunk_size {
        settings.chunk_size = b;
    }
    let mc = study_any(&loaded)?;
    if let Some(path) = &args.export_map {
        crate::mc_store::write_atomically(path, serde_json::to_string(&mc.map)?.as_bytes())?;
    }
    let samples = mc.model.settings.samples;
    let pool = args.study.pool()?;
    let in_memory_ok = crate::mc_summary_pass::fits(&mc, samples, budget);
    let facts = TrainFacts::of(&loaded.model);
    crate::input::print_warnings(&facts.warnings);
    let mut store_kept = None;
    let records = match &args.out {
        Some(dir) => {
            let mut canonical = loaded.tolerances.clone();
            // samples may grow on resume; seed and chunk size are manifest fields of their own
            canonical.monte_carlo.samples = 0;
            canonical.monte_carlo.seed = 0;
            canonical.monte_carlo.chunk_size = 0;
            let model_text = loaded.document.resolved()?.to_toml_string()?;
            let tol_text = canonical.to_toml_string().map_err(|e| InputError(e.to_string()))?;
            let manifest = Manifest::new(model_text, tol_text, &mc, samples, args.records);
            let store = Store::open(dir, manifest)?;
            let r = pool.install(|| stream_to(&store, &mc, samples, in_memory_ok))?;
            store_kept = Some(store);
            r
        }
        None if in_memory_ok => pool.install(|| {
            let bar = progress(samples);
            let r = in_memory(&mc, samples, &bar);
            bar.finish_and_clear();
            Some(r)
        }),
        None => None,
    };
    let summary = match &records {
        Some(records) => summarise(&mc, records),
        None => pool.install(|| crate::mc_summary_pass::summarise(&mc, samples, store_kept.as_ref()))?,
    };
    let shares = linear_shares(&mc, 0);
    let sobol_indices: Option<Vec<SobolIndex>> = match &args.sobol {
        Some(n) => {
            let n = parse_count("--sobol", n)?;
            Some(pool.install(|| sobol(&mc, n, SobolOutput::Lsc(0))))
        }
        None => None,
    };
    let report = crate::mc_report::Report {
        model: args.study.model.label(),
        tolerances: args.study.tolerance_path()?.display().to_string(),
        train: &facts,
        mc: &mc,
        summary: &summary,
        linear_shares: &shares,
        sobol: sobol_indices.as_deref(),
        warnings: &facts.warnings,
    };
    if let Some(dir) = &args.out {
        crate::mc_store::write_atomically(&dir.join("summary.json"), report.to_json()?.as_bytes())?;
        crate::mc_store::write_atomically(&dir.join("report.md"), report.markdown().as_bytes())?;
        if args.plot {
            crate::mc_plot::write(dir, &report)?;
        }
    }
    let text = match args.format {
        Format::Json => report.to_json()? + "\n",
        Format::Table => report.table(),
    };
    crate::output::print_stdout(&text)
}

fn progress(samples: u64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(samples);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("mc [{bar:40}] {pos}/{len} samples, {elapsed}, eta {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

fn in_memory(mc: &MonteCarlo, samples: u64, bar: &indicatif::ProgressBar) -> Records {
    let chunks: Vec<usize> = (0..mc.chunk_count(samples)).collect();
    let parts = Mutex::new(vec![None; chunks.len()]);
    let _ = mc.run::<()>(&chunks, samples, &|c, r| {
        bar.inc(r.rows() as u64);
        if let Ok(mut p) = parts.lock() {
            p[c] = Some(r);
        }
        Ok(())
    });
    concat(mc, parts.into_inner().unwrap_or_default())
}

fn concat(mc: &MonteCarlo, parts: Vec<Option<Records>>) -> Records {
    let mut all = Records { start: 0, width: mc.layout.width(), values: Vec::new() };
    for p in parts.iter().flatten() {
        all.extend(p);
    }
    all
}

/// Keeps the complete chunks in `store`, computes the missing ones (writing each atomically as
/// it completes) and returns all records in sample order, or `None` (records not held: `keep`
/// false, the study is larger than the memory budget).
fn stream_to(store: &Store, mc: &MonteCarlo, samples: u64, keep: bool) -> Result<Option<Records>> {
    let b = mc.model.settings.chunk_size as u64;
    let count = mc.chunk_count(samples);
    let mut parts: Vec<Option<Records>> = Vec::with_capacity(count);
    let mut done = 0;
    let mut missing = Vec::new();
    for c in 0..count {
        let rows = ((c as u64 + 1) * b).min(samples) - c as u64 * b;
        let part = store.read_chunk(c, rows as usize, &mc.layout)?;
        match &part {
            Some(r) => done += r.rows() as u64,
            None => missing.push(c),
        }
        parts.push(if keep { part } else { None });
    }
    if done > 0 {
        eprintln!(
            "resuming: {} of {count} chunks ({done} of {samples} samples) kept from an earlier run, {} to compute",
            count - missing.len(),
            missing.len()
        );
    }
    let bar = progress(samples);
    bar.set_position(done);
    bar.reset_eta();
    let parts = Mutex::new(parts);
    mc.run::<anyhow::Error>(&missing, samples, &|c, r| {
        store.write_chunk(c, &r, &mc.layout)?;
        bar.inc(r.rows() as u64);
        if keep {
            parts.lock().map_err(|_| anyhow::anyhow!("a worker panicked"))?[c] = Some(r);
        }
        Ok(())
    })?;
    bar.finish_and_clear();
    let parts = parts.into_inner().map_err(|_| anyhow::anyhow!("a worker panicked"))?;
    Ok(keep.then(|| concat(mc, parts)))
}
