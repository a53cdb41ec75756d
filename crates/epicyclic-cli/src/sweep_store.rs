//! The output directory of a sweep: the definition (`sweep.json`), the CSV journal
//! (`sweep.csv`) and the final files.
//!
//! Durability: `sweep.csv` is the journal. Every finished row is appended as one complete line
//! with one `write` call straight to the file (no user-space buffer), so a killed process loses
//! at most the rows still being computed. On resume, a last line without its newline (a kill in
//! the middle of a write) is cut off, lines that do not belong to this sweep are dropped with a
//! warning, and the rows kept are not computed again. At the end of every run the journal is
//! rewritten sorted by grid index (written to `sweep.csv.tmp`, synced, renamed over `sweep.csv`),
//! so a finished sweep's files do not depend on the completion order. Every other file is written
//! the same way (temporary file + rename), so a kill never leaves a half-written one.

use super::input_error;
use anyhow::{Context, Result};
use epicyclic::study::{Column, RowLayout, Sweep};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Version tag of the directory layout. Version 2 added the `warnings` column (the last).
const FORMAT: &str = "epicyclic sweep 2";
/// What each earlier version lacks, for the message that refuses to resume it.
const EARLIER_FORMATS: [(&str, &str); 1] = [("epicyclic sweep 1", "its rows have no `warnings` column")];
/// Name of the definition file.
pub const DEFINITION_FILE: &str = "sweep.json";
/// Name of the CSV journal and table.
pub const CSV_FILE: &str = "sweep.csv";

/// One axis as recorded in `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamRecord {
    /// Field path.
    pub path: String,
    /// The `--param` text as given.
    pub given: String,
    /// The expanded values (TOML texts) in grid order.
    pub values: Vec<String>,
}

/// What `sweep.json` records. A directory is resumed only when `format`, `method`, the axes
/// (paths and values) and the base model are the same; `model`, `set` and `given` are there for
/// people.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Definition {
    /// Layout version.
    pub format: String,
    /// Model file or preset the sweep was started with.
    pub model: String,
    /// `--set` overrides it was started with.
    pub set: Vec<String>,
    /// Method name.
    pub method: String,
    /// The axes; the first varies slowest.
    pub params: Vec<ParamRecord>,
    /// Number of grid points.
    pub points: usize,
    /// Column names of `sweep.csv`.
    pub columns: Vec<String>,
    /// The base model (after `--set`, before the grid) as TOML.
    pub base_model_toml: String,
}

impl Definition {
    /// The definition of `sweep`, started from `model` with the overrides `set`.
    pub fn new(model: String, set: &[String], given: &[String], sweep: &Sweep) -> Result<Self> {
        let params = sweep
            .grid()
            .axes()
            .iter()
            .zip(given)
            .map(|(a, g)| ParamRecord { path: a.path.clone(), given: g.clone(), values: a.values.clone() })
            .collect();
        Ok(Self {
            format: FORMAT.to_string(),
            model,
            set: set.to_vec(),
            method: sweep.method().name().to_string(),
            params,
            points: sweep.len(),
            columns: sweep.layout().header(),
            base_model_toml: sweep.base().to_toml_string().context("writing the base model as TOML")?,
        })
    }

    /// What differs between `self` and a `recorded` definition, or `None` when the same sweep.
    fn difference(&self, recorded: &Definition) -> Option<String> {
        let mut what = Vec::new();
        if self.format != recorded.format {
            what.push(format!(
                "directory format `{}` (this version writes `{}`)",
                recorded.format, self.format
            ));
        }
        let paths = |d: &Definition| d.params.iter().map(|p| p.path.clone()).collect::<Vec<_>>();
        if paths(self) != paths(recorded) {
            what.push(format!(
                "parameters: recorded {}, now {}",
                paths(recorded).join(" × "),
                paths(self).join(" × ")
            ));
        } else {
            for (now, was) in self.params.iter().zip(&recorded.params) {
                if now.values != was.values {
                    what.push(format!(
                        "values of {}: recorded `{}` ({} values), now `{}` ({} values)",
                        now.path,
                        was.given,
                        was.values.len(),
                        now.given,
                        now.values.len()
                    ));
                }
            }
        }
        if self.method != recorded.method {
            what.push(format!("method: recorded {}, now {}", recorded.method, self.method));
        }
        if self.base_model_toml != recorded.base_model_toml {
            what.push(format!(
                "base model: recorded `{}` with --set {:?}, now `{}` with --set {:?} (the resolved models differ)",
                recorded.model, recorded.set, self.model, self.set
            ));
        }
        if what.is_empty() && self.columns != recorded.columns {
            what.push("columns".to_string());
        }
        (!what.is_empty()).then(|| what.join("; "))
    }
}

/// The open output directory: the journal and every row finished so far.
pub struct Store {
    dir: PathBuf,
    #[cfg_attr(not(feature = "parquet"), allow(dead_code))]
    columns: Vec<Column>,
    header: Vec<String>,
    journal: Option<File>,
    rows: BTreeMap<usize, Vec<String>>,
    /// The definition text as recorded on disk.
    #[cfg_attr(not(feature = "parquet"), allow(dead_code))]
    definition_json: String,
    /// Rows found in the journal when it was opened.
    pub resumed: usize,
}

impl Store {
    /// Opens `dir` for `definition`: a new sweep writes `sweep.json` and a journal with its
    /// header; the same sweep again resumes from the journal; a different sweep is refused (input
    /// error, exit code 2).
    pub fn open(dir: &Path, definition: &Definition, sweep: &Sweep, layout: &RowLayout) -> Result<Self> {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("creating output directory {}", dir.display()))?;
        let def_path = dir.join(DEFINITION_FILE);
        let csv_path = dir.join(CSV_FILE);
        let definition_json = if def_path.exists() {
            let text = std::fs::read_to_string(&def_path)
                .with_context(|| format!("reading {}", def_path.display()))?;
            let recorded: Definition = serde_json::from_str(&text).map_err(|e| {
                input_error(format!(
                    "{} is not a sweep definition this version can read: {e}",
                    def_path.display()
                ))
            })?;
            if let Some((_, lacks)) = EARLIER_FORMATS.iter().find(|(f, _)| *f == recorded.format) {
                return Err(input_error(format!(
                    "{} was written by an earlier version of epicyclic (`{}`: {lacks}), which this version (`{FORMAT}`) does not resume; use another --out directory, or delete it to compute the sweep again",
                    dir.display(),
                    recorded.format
                )));
            }
            if let Some(diff) = definition.difference(&recorded) {
                return Err(input_error(format!(
                    "{} holds a different sweep ({diff}); use another --out directory, or delete it to start over",
                    dir.display()
                )));
            }
            text
        } else {
            if csv_path.exists() {
                return Err(input_error(format!(
                    "{} exists but {} does not: not a directory made by `epicyclic sweep`; use another --out directory",
                    csv_path.display(),
                    def_path.display()
                )));
            }
            let text =
                serde_json::to_string_pretty(definition).context("serialising the sweep definition")? + "\n";
            write_atomically(&def_path, text.as_bytes())?;
            text
        };
        let columns = layout.columns();
        let header = layout.header();
        let mut store = Self {
            dir: dir.to_path_buf(),
            columns,
            header,
            journal: None,
            rows: BTreeMap::new(),
            definition_json,
            resumed: 0,
        };
        store.open_journal(&csv_path, sweep)?;
        Ok(store)
    }

    /// Reads the journal (cutting off a partial last line) or creates it, and opens it to append.
    fn open_journal(&mut self, path: &Path, sweep: &Sweep) -> Result<()> {
        let header_line = csv_line(&self.header)?;
        let bytes = if path.exists() {
            std::fs::read(path).with_context(|| format!("reading {}", path.display()))?
        } else {
            Vec::new()
        };
        // everything up to the last newline is whole lines; the rest is a write cut short by a kill
        let whole = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .with_context(|| format!("opening {}", path.display()))?;
        if whole < bytes.len() {
            eprintln!("warning: {}: dropping a partial last line (an interrupted write)", path.display());
            file.set_len(whole as u64).with_context(|| format!("truncating {}", path.display()))?;
        }
        if whole == 0 {
            file.write_all(&header_line).with_context(|| format!("writing {}", path.display()))?;
        } else {
            let text = String::from_utf8_lossy(&bytes[..whole]);
            let mut lines = text.split_terminator('\n');
            let first = lines.next().unwrap_or_default();
            if first.as_bytes() != header_line.strip_suffix(b"\n").unwrap_or(&header_line) {
                return Err(input_error(format!(
                    "{} has other columns than this sweep; use another --out directory",
                    path.display()
                )));
            }
            let mut dropped = 0;
            for line in lines {
                match self.parse_row(line, sweep) {
                    Some((index, cells)) if !self.rows.contains_key(&index) => {
                        self.rows.insert(index, cells);
                    }
                    _ => dropped += 1,
                }
            }
            if dropped > 0 {
                eprintln!(
                    "warning: {}: ignoring {dropped} line(s) that are not rows of this sweep (they are recomputed)",
                    path.display()
                );
            }
        }
        self.resumed = self.rows.len();
        self.journal = Some(file);
        Ok(())
    }

    /// A journal line as (index, cells) when it is a well-formed row of `sweep`.
    fn parse_row(&self, line: &str, sweep: &Sweep) -> Option<(usize, Vec<String>)> {
        let mut reader = csv::ReaderBuilder::new().has_headers(false).from_reader(line.as_bytes());
        let record = reader.records().next()?.ok()?;
        if record.len() != self.header.len() {
            return None;
        }
        let index: usize = record.get(0)?.parse().ok()?;
        let point = sweep.grid().point(index)?;
        let values_match = point.iter().enumerate().all(|(k, (_, v))| record.get(k + 1) == Some(*v));
        values_match.then(|| (index, record.iter().map(str::to_string).collect()))
    }

    /// Indices of the rows finished so far.
    pub fn done(&self) -> BTreeSet<usize> {
        self.rows.keys().copied().collect()
    }

    /// Number of rows finished so far.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// The rows finished so far, by index.
    pub fn rows(&self) -> &BTreeMap<usize, Vec<String>> {
        &self.rows
    }

    /// Appends a finished row to the journal (one complete line, one write).
    pub fn append(&mut self, index: usize, cells: Vec<String>) -> Result<()> {
        let line = csv_line(&cells)?;
        if let Some(file) = self.journal.as_mut() {
            file.write_all(&line).context("appending a row to sweep.csv")?;
            file.flush().context("appending a row to sweep.csv")?;
        }
        self.rows.insert(index, cells);
        Ok(())
    }

    /// Path of a file in the directory.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// The columns.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// Position of the column named `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The definition as recorded in `sweep.json`.
    #[cfg_attr(not(feature = "parquet"), allow(dead_code))]
    pub fn definition_json(&self) -> &str {
        &self.definition_json
    }

    /// Rewrites `sweep.csv` sorted by index (atomically) and closes the journal.
    pub fn write_sorted_csv(&mut self) -> Result<()> {
        let mut out = csv_line(&self.header)?;
        for cells in self.rows.values() {
            out.extend(csv_line(cells)?);
        }
        if let Some(file) = self.journal.take() {
            file.sync_all().context("syncing sweep.csv")?;
        }
        write_atomically(&self.path(CSV_FILE), &out)
    }
}

/// One CSV record with its `\n` terminator.
fn csv_line(cells: &[String]) -> Result<Vec<u8>> {
    let mut w = csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(Vec::new());
    w.write_record(cells).context("formatting a CSV row")?;
    w.into_inner().map_err(|e| anyhow::anyhow!("formatting a CSV row: {}", e.error()))
}

/// Writes `bytes` to `path` through `path.tmp` + sync + rename, so `path` is always either the
/// old file or the complete new one.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temporary_path(path);
    let mut file = File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    file.write_all(bytes).with_context(|| format!("writing {}", tmp.display()))?;
    file.sync_all().with_context(|| format!("syncing {}", tmp.display()))?;
    drop(file);
    std::fs::rename(&tmp, path).with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))
}

/// `path` with `.tmp` appended to its file name.
pub fn temporary_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}
