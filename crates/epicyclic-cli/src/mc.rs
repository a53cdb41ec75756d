//! `epicyclic mc`: tolerance Monte Carlo of the load-sharing coefficient (MONTECARLO.md).
//!
//! The model comes as for `run` (file, `--preset`, `--set`); the tolerance file gives the error
//! distributions and the `[monte_carlo]` settings, which `--samples`, `--seed` and `--chunk-size`
//! override. Without `--out` the study runs in memory; with it, records stream to
//! `DIR/chunks/` and an interrupted run resumes.

use crate::input::{InputError, ModelArgs};
use crate::mc_store::{Manifest, RecordFormat, Store};
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use epicyclic::study::monte_carlo::{
    linear_shares, sobol, summarise, MonteCarlo, Records, SobolIndex, SobolOutput, ToleranceSpec,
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
    #[arg(long)]
    pub tolerances: PathBuf,
    /// Seed of the counter-based generator (overrides [monte_carlo].seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores); results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Arguments of `epicyclic mc`.
#[derive(Args, Debug)]
pub struct McArgs {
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
    /// Resolved model spec.
    pub spec: epicyclic::model::TrainSpec,
    /// Validated train.
    pub train: epicyclic::model::GearTrain,
    /// Tolerances with CLI overrides.
    pub tolerances: ToleranceSpec,
}

impl StudyArgs {
    /// Loads the model and the tolerance file, applies `--seed`.
    pub fn load(&self) -> Result<Loaded> {
        let (spec, train) = self.model.load()?;
        let path = &self.tolerances;
        let text = std::fs::read_to_string(path)
            .map_err(|e| InputError(format!("cannot read tolerance file {}: {e}", path.display())))?;
        let mut tolerances = ToleranceSpec::from_toml_str(&text)
            .map_err(|e| InputError(format!("{}: {e}", path.display())))?;
        if let Some(seed) = self.seed {
            tolerances.monte_carlo.seed = seed;
        }
        Ok(Loaded { spec, train, tolerances })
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

/// Runs `epicyclic mc`.
pub fn run(args: &McArgs) -> Result<()> {
    let mut loaded = args.study.load()?;
    let settings = &mut loaded.tolerances.monte_carlo;
    if let Some(s) = &args.samples {
        settings.samples = parse_count("--samples", s)?;
    }
    if let Some(b) = args.chunk_size {
        settings.chunk_size = b;
    }
    let mc = study(&loaded)?;
    if let Some(path) = &args.export_map {
        crate::mc_store::write_atomically(path, serde_json::to_string(&mc.map)?.as_bytes())?;
    }
    let samples = mc.model.settings.samples;
    let pool = args.study.pool()?;
    let records = match &args.out {
        Some(dir) => {
            let mut canonical = loaded.tolerances.clone();
            // samples may grow on resume; seed and chunk size are manifest fields of their own
            canonical.monte_carlo.samples = 0;
            canonical.monte_carlo.seed = 0;
            canonical.monte_carlo.chunk_size = 0;
            let model_text = loaded.spec.resolved()?.to_toml_string()?;
            let tol_text = canonical.to_toml_string().map_err(|e| InputError(e.to_string()))?;
            let manifest = Manifest::new(model_text, tol_text, &mc, samples, args.records);
            let store = Store::open(dir, manifest)?;
            pool.install(|| stream_to(&store, &mc, samples))?
        }
        None => pool.install(|| {
            let bar = progress(samples);
            let r = in_memory(&mc, samples, &bar);
            bar.finish_and_clear();
            r
        }),
    };
    let summary = summarise(&mc, &records);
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
        tolerances: args.study.tolerances.display().to_string(),
        train: &loaded.train,
        mc: &mc,
        summary: &summary,
        linear_shares: &shares,
        sobol: sobol_indices.as_deref(),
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
/// it completes) and returns all records in sample order.
fn stream_to(store: &Store, mc: &MonteCarlo, samples: u64) -> Result<Records> {
    let b = mc.model.settings.chunk_size as u64;
    let count = mc.chunk_count(samples);
    let mut parts: Vec<Option<Records>> = Vec::with_capacity(count);
    for c in 0..count {
        let rows = ((c as u64 + 1) * b).min(samples) - c as u64 * b;
        parts.push(store.read_chunk(c, rows as usize, &mc.layout)?);
    }
    let missing: Vec<usize> = (0..count).filter(|&c| parts[c].is_none()).collect();
    let done: u64 = parts.iter().flatten().map(|r| r.rows() as u64).sum();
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
        parts.lock().map_err(|_| anyhow::anyhow!("a worker panicked"))?[c] = Some(r);
        Ok(())
    })?;
    bar.finish_and_clear();
    let parts = parts.into_inner().map_err(|_| anyhow::anyhow!("a worker panicked"))?;
    Ok(concat(mc, parts))
}
