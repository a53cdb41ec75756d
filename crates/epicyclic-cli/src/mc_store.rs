//! `epicyclic mc --out DIR`: the output directory of a Monte Carlo study (MONTECARLO.md §5.3).
//!
//! `manifest.json` holds the canonical resolved model and tolerance spec, their hash, seed, chunk
//! size, sample count, RNG layout and record layout. `chunks/chunk-000123.{parquet,csv}` hold one
//! row per sample; each is written to a temporary file, fsynced and renamed, so a chunk file
//! exists only when complete. Re-running the same command resumes: the manifest must match
//! (otherwise exit 2 naming the field), complete chunks are kept and only missing ones computed.
//! A larger `--samples` reuses every complete chunk (prefix property).

use crate::input::InputError;
use anyhow::{Context, Result};
use epicyclic::study::monte_carlo::{ColumnType, MonteCarlo, RecordLayout, Records};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Record file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum RecordFormat {
    /// Apache Parquet (needs the `parquet` feature).
    Parquet,
    /// CSV with a header row.
    Csv,
}

impl RecordFormat {
    fn extension(self) -> &'static str {
        match self {
            Self::Parquet => "parquet",
            Self::Csv => "csv",
        }
    }
}

/// The manifest: everything that determines the records.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Always `epicyclic-mc`.
    pub format: String,
    /// Code version that wrote it.
    pub code_version: String,
    /// RNG layout version.
    pub rng_layout: u32,
    /// Canonical resolved model (TOML).
    pub model: String,
    /// Canonical tolerance spec (TOML, `samples` excluded).
    pub tolerances: String,
    /// FNV-1a 64 of model, tolerances, seed, chunk size and record layout (hex).
    pub hash: String,
    /// Seed.
    pub seed: u64,
    /// Samples per chunk B.
    pub chunk_size: usize,
    /// Samples of the last run (may grow on resume).
    pub samples: u64,
    /// Record file format.
    pub records: RecordFormat,
    /// Record column names.
    pub columns: Vec<String>,
    /// Quantile definition.
    pub quantile_definition: String,
}

/// FNV-1a 64.
pub fn fnv1a(bytes: impl IntoIterator<Item = u8>) -> u64 {
    bytes.into_iter().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

impl Manifest {
    /// The manifest of a study.
    pub fn new(
        model: String,
        tolerances: String,
        mc: &MonteCarlo,
        samples: u64,
        records: RecordFormat,
    ) -> Self {
        let s = &mc.model.settings;
        let columns = mc.layout.names.clone();
        let key = format!("{model}\n{tolerances}\n{}\n{}\n{}", s.seed, s.chunk_size, columns.join(","));
        Self {
            format: "epicyclic-mc".into(),
            code_version: env!("CARGO_PKG_VERSION").into(),
            rng_layout: epicyclic::study::monte_carlo::RNG_LAYOUT,
            model,
            tolerances,
            hash: format!("{:016x}", fnv1a(key.bytes())),
            seed: s.seed,
            chunk_size: s.chunk_size,
            samples,
            records,
            columns,
            quantile_definition: "Hyndman-Fan type 7; distribution-free order-statistic intervals".into(),
        }
    }

    /// The first field (other than `samples`) in which `other` differs.
    fn differing_field(&self, other: &Manifest) -> Option<&'static str> {
        let checks: [(&str, bool); 9] = [
            ("format", self.format == other.format),
            ("rng_layout", self.rng_layout == other.rng_layout),
            ("model", self.model == other.model),
            ("tolerances", self.tolerances == other.tolerances),
            ("seed", self.seed == other.seed),
            ("chunk_size", self.chunk_size == other.chunk_size),
            ("records", self.records == other.records),
            ("columns", self.columns == other.columns),
            ("hash", self.hash == other.hash),
        ];
        checks.into_iter().find(|(_, same)| !same).map(|(f, _)| f)
    }
}

/// Path of chunk `c` in the output directory `dir` (`chunks/chunk-000123.parquet`).
pub fn chunk_file(dir: &Path, c: usize, records: RecordFormat) -> PathBuf {
    dir.join("chunks").join(format!("chunk-{c:06}.{}", records.extension()))
}

/// An open output directory.
pub struct Store {
    dir: PathBuf,
    manifest: Manifest,
}

fn temporary(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Writes `bytes` to `path` through a synced temporary file and a rename.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let tmp = temporary(path);
    let mut f = std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    f.write_all(bytes)?;
    f.sync_all()?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming {}", tmp.display()))
}

impl Store {
    /// Opens (or creates) `dir` for `manifest`; an existing manifest must match.
    pub fn open(dir: &Path, manifest: Manifest) -> Result<Self> {
        crate::output::ensure_dir(&dir.join("chunks"))?;
        let path = dir.join("manifest.json");
        if path.exists() {
            let text =
                std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
            let old: Manifest = serde_json::from_str(&text)
                .map_err(|e| InputError(format!("{}: not a Monte Carlo manifest ({e})", path.display())))?;
            if let Some(field) = manifest.differing_field(&old) {
                return Err(InputError(format!(
                    "{}: field `{field}` differs from this run; use another --out directory or the same settings",
                    path.display()
                ))
                .into());
            }
        }
        write_atomically(&path, serde_json::to_string_pretty(&manifest)?.as_bytes())?;
        Ok(Self { dir: dir.to_path_buf(), manifest })
    }

    /// Path of chunk `c`.
    pub fn chunk_path(&self, c: usize) -> PathBuf {
        chunk_file(&self.dir, c, self.manifest.records)
    }

    /// Reads chunk `c` if it exists complete with `rows` rows.
    pub fn read_chunk(&self, c: usize, rows: usize, layout: &RecordLayout) -> Result<Option<Records>> {
        let path = self.chunk_path(c);
        if !path.exists() {
            return Ok(None);
        }
        let records = match self.manifest.records {
            RecordFormat::Csv => read_csv(&path, layout)?,
            RecordFormat::Parquet => read_parquet(&path, layout)?,
        };
        let start = (c * self.manifest.chunk_size) as u64;
        let ok = records.rows() == rows && (rows == 0 || records.value(0, 0) as u64 == start);
        Ok(ok.then_some(Records { start, ..records }))
    }

    /// Writes chunk `c` atomically.
    pub fn write_chunk(&self, c: usize, records: &Records, layout: &RecordLayout) -> Result<()> {
        let path = self.chunk_path(c);
        match self.manifest.records {
            RecordFormat::Csv => write_atomically(&path, csv_bytes(records, layout)?.as_slice()),
            RecordFormat::Parquet => write_parquet(&path, records, layout),
        }
    }
}

fn cell(v: f64, t: ColumnType) -> String {
    match t {
        ColumnType::Float => format!("{v}"),
        _ => format!("{}", v as i64),
    }
}

fn csv_bytes(records: &Records, layout: &RecordLayout) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&layout.names)?;
    for r in 0..records.rows() {
        w.write_record((0..records.width).map(|c| cell(records.value(r, c), layout.types[c])))?;
    }
    Ok(w.into_inner()?)
}

fn read_csv(path: &Path, layout: &RecordLayout) -> Result<Records> {
    let mut r = csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
    let mut values = Vec::new();
    for row in r.records() {
        let row = row?;
        for c in row.iter() {
            values.push(c.parse::<f64>().with_context(|| format!("{}: bad cell {c}", path.display()))?);
        }
    }
    Ok(Records { start: 0, width: layout.width(), values })
}

/// Checksum of a chunk's values (FNV-1a of the f64 bits, row-major).
pub fn checksum(records: &Records) -> u64 {
    fnv1a(records.values.iter().flat_map(|v| v.to_bits().to_le_bytes()))
}

#[cfg(feature = "parquet")]
fn write_parquet(path: &Path, records: &Records, layout: &RecordLayout) -> Result<()> {
    let tmp = temporary(path);
    crate::mc_parquet::write(&tmp, records, layout, checksum(records))
        .with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming {}", tmp.display()))
}

#[cfg(feature = "parquet")]
fn read_parquet(path: &Path, layout: &RecordLayout) -> Result<Records> {
    crate::mc_parquet::read(path, layout).with_context(|| format!("reading {}", path.display()))
}

#[cfg(not(feature = "parquet"))]
fn write_parquet(_: &Path, _: &Records, _: &RecordLayout) -> Result<()> {
    Err(InputError("this build has no Parquet support; use --records csv".into()).into())
}

#[cfg(not(feature = "parquet"))]
fn read_parquet(_: &Path, _: &RecordLayout) -> Result<Records> {
    Err(InputError("this build has no Parquet support; use --records csv".into()).into())
}
