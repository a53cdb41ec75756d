//! `epicyclic mc missing DIR`: the ids of the absent chunks of a study directory, for
//! resubmission (MONTECARLO.md §6), as a Slurm `--array` list (`3,7-9,12`), text or JSON.
//!
//! Two layouts are recognised:
//! * an `epicyclic mc --out DIR` directory: `manifest.json` gives the sample count n and the
//!   chunk size B; chunk c (id c) is `chunks/chunk-00000c.{parquet,csv}`, complete when it holds
//!   min((c+1)B, n) − cB rows (a chunk left from a shorter run is incomplete);
//! * a Dask grid of the Python package (`epicyclic.distributed`): `study.json` gives the points P,
//!   the samples n and the chunk size B (`kind = "monte_carlo_grid"`, C = ⌈n/B⌉ chunks per
//!   point, file `point=p/chunk=0000c.parquet`, id p·C + c, so (p, c) = divmod(id, C)), or the
//!   grid points and chunk size of a sweep (`kind = "sweep"`, `point=all/chunk=0000c.parquet`,
//!   id c). Those files are written whole through a rename, so a file present is complete.

use crate::input::InputError;
use crate::mc_store::{chunk_file, Manifest, RecordFormat};
use anyhow::{Context, Result};
use clap::{Subcommand, ValueEnum};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Subcommands of `epicyclic mc`.
#[derive(Subcommand, Debug)]
pub enum McAction {
    /// List the absent chunks of a study directory (an `mc --out` directory or a Dask grid of
    /// `epicyclic.distributed`), e.g. `sbatch --array=$(epicyclic mc missing DIR --format
    /// slurm-array) job.sh`.
    Missing {
        /// The study directory.
        dir: PathBuf,
        /// Output: a sentence, JSON, or the bare Slurm `--array` list (`3,7-9,12`).
        #[arg(long, value_enum, default_value_t = MissingFormat::Text)]
        format: MissingFormat,
    },
}

/// Output of `mc missing`.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MissingFormat {
    /// A sentence for people.
    Text,
    /// JSON: `{directory, layout, chunks, missing: [ids], array}`.
    Json,
    /// The ids in Slurm `--array` syntax (ranges joined by commas); an empty line when none.
    SlurmArray,
}

/// What was found.
#[derive(Debug, Serialize)]
struct Missing {
    directory: String,
    layout: &'static str,
    /// Chunks (array ids) the study has in all.
    chunks: u64,
    /// Ids of absent or incomplete chunks, ascending.
    missing: Vec<u64>,
    /// `missing` in Slurm `--array` syntax.
    array: String,
}

/// Runs an `mc` subcommand.
pub fn run(action: &McAction) -> Result<()> {
    let McAction::Missing { dir, format } = action;
    let found = scan(dir)?;
    let text = match format {
        MissingFormat::SlurmArray => format!("{}\n", found.array),
        MissingFormat::Json => serde_json::to_string_pretty(&found)? + "\n",
        MissingFormat::Text if found.missing.is_empty() => {
            format!("{}: all {} chunks present ({})\n", found.directory, found.chunks, found.layout)
        }
        MissingFormat::Text => format!(
            "{}: {} of {} chunks absent ({}): {}\n",
            found.directory,
            found.missing.len(),
            found.chunks,
            found.layout,
            found.array
        ),
    };
    crate::output::print_stdout(&text)
}

/// Sorted ids as Slurm `--array` ranges: `[3, 7, 8, 9, 12]` → `3,7-9,12`.
pub fn slurm_array(ids: &[u64]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < ids.len() {
        let mut j = i;
        while j + 1 < ids.len() && ids[j + 1] == ids[j] + 1 {
            j += 1;
        }
        parts.push(if j == i { ids[i].to_string() } else { format!("{}-{}", ids[i], ids[j]) });
        i = j + 1;
    }
    parts.join(",")
}

fn scan(dir: &Path) -> Result<Missing> {
    if !dir.is_dir() {
        return Err(InputError(format!("{}: no such directory", dir.display())).into());
    }
    let (layout, (chunks, missing)) = if dir.join("manifest.json").is_file() {
        ("epicyclic mc --out", mc_out(dir)?)
    } else if dir.join("study.json").is_file() {
        grid(dir)?
    } else {
        return Err(InputError(format!(
            "{}: not a study directory: neither manifest.json (epicyclic mc --out) nor study.json (epicyclic.distributed) is there",
            dir.display()
        ))
        .into());
    };
    Ok(Missing {
        directory: dir.display().to_string(),
        layout,
        chunks,
        array: slurm_array(&missing),
        missing,
    })
}

fn read_json(path: &Path) -> Result<serde_json::Value> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text)
        .map_err(|e| InputError(format!("{}: not valid JSON ({e})", path.display())).into())
}

/// Chunks of an `mc --out` directory: (count, absent or incomplete ids).
fn mc_out(dir: &Path) -> Result<(u64, Vec<u64>)> {
    let path = dir.join("manifest.json");
    let value = read_json(&path)?;
    let manifest: Manifest = serde_json::from_value(value)
        .map_err(|e| InputError(format!("{}: not a Monte Carlo manifest ({e})", path.display())))?;
    let (n, b) = (manifest.samples, manifest.chunk_size as u64);
    if b == 0 {
        return Err(InputError(format!("{}: chunk_size = 0, expected at least 1", path.display())).into());
    }
    let count = n.div_ceil(b);
    let mut missing = Vec::new();
    for c in 0..count {
        let expected = ((c + 1) * b).min(n) - c * b;
        let file = chunk_file(dir, c as usize, manifest.records);
        if !file.is_file() || rows(&file, manifest.records)? != expected {
            missing.push(c);
        }
    }
    Ok((count, missing))
}

/// Rows of a chunk file (the Parquet footer, or the CSV lines after the header).
fn rows(path: &Path, format: RecordFormat) -> Result<u64> {
    match format {
        RecordFormat::Csv => {
            let text = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
            Ok(text.iter().filter(|&&b| b == b'\n').count().saturating_sub(1) as u64)
        }
        RecordFormat::Parquet => parquet_rows(path),
    }
}

#[cfg(feature = "parquet")]
fn parquet_rows(path: &Path) -> Result<u64> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let file = std::fs::File::open(path).with_context(|| format!("reading {}", path.display()))?;
    // an unreadable file (truncated by hand, say) counts as absent
    Ok(SerializedFileReader::new(file).map_or(0, |r| r.metadata().file_metadata().num_rows().max(0) as u64))
}

#[cfg(not(feature = "parquet"))]
fn parquet_rows(_: &Path) -> Result<u64> {
    Err(InputError("this build has no Parquet support: cannot read the chunks' row counts".into()).into())
}

/// A whole number ≥ 1 of `study.json`, or bad input naming the field.
fn count_field(v: &serde_json::Value, field: &str, path: &Path) -> Result<u64> {
    v[field].as_u64().filter(|&n| n >= 1).ok_or_else(|| {
        InputError(format!("{}: field `{field}` = {}: expected a whole number ≥ 1", path.display(), v[field]))
            .into()
    })
}

/// Chunks of a Dask grid directory: (layout, (count, absent ids)).
fn grid(dir: &Path) -> Result<(&'static str, (u64, Vec<u64>))> {
    let path = dir.join("study.json");
    let v = read_json(&path)?;
    let chunk = count_field(&v, "chunk", &path)?;
    let name = |c: u64| format!("chunk={c:05}.parquet");
    match v["kind"].as_str() {
        Some("monte_carlo_grid") => {
            let samples = count_field(&v, "samples", &path)?;
            let points = v["points"].as_array().map(|p| p.len() as u64).ok_or_else(|| {
                InputError(format!("{}: field `points`: expected the list of grid points", path.display()))
            })?;
            let per_point = samples.div_ceil(chunk);
            let missing = (0..points * per_point)
                .filter(|id| {
                    let (p, c) = (id / per_point, id % per_point);
                    !dir.join(format!("point={p}")).join(name(c)).is_file()
                })
                .collect();
            Ok(("epicyclic.distributed.monte_carlo_grid", (points * per_point, missing)))
        }
        Some("sweep") => {
            let count = count_field(&v, "points", &path)?.div_ceil(chunk);
            let missing = (0..count).filter(|&c| !dir.join("point=all").join(name(c)).is_file()).collect();
            Ok(("epicyclic.distributed.sweep", (count, missing)))
        }
        other => Err(InputError(format!(
            "{}: field `kind` = {}: expected \"monte_carlo_grid\" or \"sweep\"",
            path.display(),
            other.map_or("absent".to_string(), |k| format!("{k:?}"))
        ))
        .into()),
    }
}

#[cfg(test)]
mod tests {
    use super::slurm_array;

    /// Consecutive ids collapse to ranges, isolated ones stay single, order is kept.
    #[test]
    fn slurm_ranges() {
        assert_eq!(slurm_array(&[3, 7, 8, 9, 12]), "3,7-9,12");
        assert_eq!(slurm_array(&[0, 1]), "0-1");
        assert_eq!(slurm_array(&[5]), "5");
        assert_eq!(slurm_array(&[]), "");
    }
}
