//! `epicyclic sweep`: a parameter study over a grid of model fields, solved in parallel, one row
//! per point, resumable.
//!
//! ```text
//! epicyclic sweep [MODEL] [--preset P] [--set PATH=VALUE ...]
//!     --param PATH=START:STOP:COUNT | PATH=V1,V2,...  [--param ...]
//!     --out DIR [--method exact|hht|dopri5] [--threads N] [--max-runs K] [--progress auto|always|never]
//! ```
//!
//! The grid syntax and order are those of [`epicyclic::study`]: the first `--param` varies
//! slowest; START:STOP:COUNT gives COUNT floats including both ends; list items are split at
//! commas outside brackets, braces and quotes (`errors.small_star.eccentricity_um=[6,0,0],[12,0,0]`).
//!
//! The output directory holds
//! - `sweep.json`: the definition (base model as TOML, axes and their values, method, columns);
//! - `sweep.csv`: one row per point (columns in [`epicyclic::study::RowLayout`]; the last,
//!   `warnings`, holds the point's warnings joined by ` | `, empty when none). While the sweep
//!   runs it is the journal, rows appended in completion order; at the end of every run it is
//!   rewritten sorted by grid index, so the finished file is the same on any number of threads;
//! - `sweep.parquet` (feature `parquet`, on by default): the same table, rewritten atomically from
//!   the rows at the end of every run and every 30 s during a long one. It is a snapshot; the CSV is
//!   authoritative.
//!
//! Re-running the same command on the same directory resumes: rows already in `sweep.csv` are
//! kept and not computed again (see [`store`] for what survives a kill). A directory made by a
//! different sweep is refused with exit code 2.

#[path = "sweep_store.rs"]
mod store;

#[cfg(feature = "parquet")]
#[path = "sweep_parquet.rs"]
mod parquet_out;

use crate::input::{InputError, ModelArgs};
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use epicyclic::model::ModelForm;
use epicyclic::study::{Axis, Grid, Sweep, SweepMethod, STATUS_FAILED};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle, TermLike};
use std::io::Write;
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::time::{Duration, Instant};
use store::{Definition, Store, CSV_FILE, DEFINITION_FILE};

/// Name of the Parquet table.
const PARQUET_FILE: &str = "sweep.parquet";
/// Interval between Parquet snapshots during a run.
const SNAPSHOT_INTERVAL: Duration = Duration::from_secs(30);
/// Tables longer than this are shown as their head and tail.
const TABLE_ROWS: usize = 60;

/// Solver choice on the command line.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// Exact periodic steady state (linear time-invariant models; the default for them).
    Exact,
    /// HHT-α time integration with the model's `[simulation]` step (the default otherwise).
    Hht,
    /// Dormand–Prince 5(4) time integration with the model's tolerances.
    Dopri5,
}

impl From<MethodArg> for SweepMethod {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Exact => SweepMethod::Exact,
            MethodArg::Hht => SweepMethod::Hht,
            MethodArg::Dopri5 => SweepMethod::DormandPrince,
        }
    }
}

/// When to draw the progress bar on stderr.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum ProgressArg {
    /// When stderr is a terminal.
    Auto,
    /// Always (escape codes even when stderr is a file).
    Always,
    /// Never.
    Never,
}

/// Arguments of `epicyclic sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Grid axis: PATH=START:STOP:COUNT (COUNT floats, both ends included) or PATH=V1,V2,...
    /// (TOML values; commas inside [..], {..} or quotes do not split, so
    /// errors.small_star.eccentricity_um=[6,0,0],[12,0,0] is two values). Repeat for a Cartesian
    /// grid; the first --param varies slowest.
    #[arg(long = "param", value_name = "PATH=VALUES", required = true)]
    pub params: Vec<String>,
    /// Output directory: sweep.json, sweep.csv, sweep.parquet. The same command on the same
    /// directory resumes an interrupted sweep.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Solver of every point (default: exact for linear time-invariant models, hht otherwise).
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Stop after K (≥ 1) rows computed by this run (resume later with the same command).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(1..))]
    pub max_runs: Option<u64>,
    /// Progress bar on stderr.
    #[arg(long, value_enum, default_value_t = ProgressArg::Auto)]
    pub progress: ProgressArg,
    /// Also plot the stage LSC against the first parameter (DIR/sweep_lsc.png and .svg).
    #[arg(long)]
    pub plot: bool,
    /// With --plot, also plot each star's largest LSC.
    #[arg(long, requires = "plot")]
    pub per_star: bool,
}

/// An input error (exit code 2).
pub(crate) fn input_error(message: String) -> anyhow::Error {
    InputError(message).into()
}

/// Runs `epicyclic sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let sweep = build_sweep(args)?;
    let layout = sweep.layout();
    let definition = Definition::new(args.model.label(), &args.model.set, &args.params, &sweep)?;
    let mut store = Store::open(&args.out, &definition, &sweep, &layout)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.map_or(0, usize::from))
        .build()
        .context("starting the worker threads")?;
    if store.resumed > 0 {
        eprintln!(
            "resuming {}: {} of {} points kept from an earlier run, {} to compute",
            args.out.display(),
            store.resumed,
            sweep.len(),
            sweep.len() - store.resumed
        );
    }
    let bar = progress_bar(args.progress, sweep.len(), store.len());
    let started = Instant::now();
    let mut last_snapshot = Instant::now();
    let mut computed = 0;
    let mut write_error = None;
    let report = sweep.run(&pool, &store.done(), |row| {
        if let Err(e) = store.append(row.index, layout.record(&row)) {
            write_error = Some(e);
            return ControlFlow::Break(());
        }
        computed += 1;
        bar.inc(1);
        if last_snapshot.elapsed() > SNAPSHOT_INTERVAL {
            last_snapshot = Instant::now();
            if let Err(e) = write_parquet(&store) {
                bar.suspend(|| eprintln!("warning: Parquet snapshot: {e:#}"));
            }
        }
        match args.max_runs {
            Some(k) if computed as u64 >= k => ControlFlow::Break(()),
            _ => ControlFlow::Continue(()),
        }
    });
    bar.finish_and_clear();
    if let Some(e) = write_error {
        return Err(e);
    }
    store.write_sorted_csv()?;
    let parquet_written = write_parquet(&store)?;
    let elapsed = started.elapsed();
    let summary =
        Summary { args, sweep: &sweep, store: &store, computed, failed_now: report.failed, elapsed };
    summary.print(&mut std::io::stdout().lock(), parquet_written)?;
    if args.plot {
        let rows: Vec<&[String]> = store.rows().values().map(Vec::as_slice).collect();
        let paths: Vec<String> = sweep.grid().axes().iter().map(|a| a.path.clone()).collect();
        let files = crate::sweep_plot::write(&args.out, store.columns(), &rows, &paths, args.per_star)?;
        if files.is_empty() {
            eprintln!("note: the first parameter is not numeric; no plot written");
        }
    }
    Ok(())
}

/// The sweep from the arguments; every problem with them is an input error.
fn build_sweep(args: &SweepArgs) -> Result<Sweep> {
    let base = args.model.document()?;
    if let Ok(valid) = base.validate() {
        crate::input::print_warnings(valid.warnings());
    }
    let axes = args
        .params
        .iter()
        .map(|p| Axis::parse(p).map_err(|e| input_error(e.to_string())))
        .collect::<Result<Vec<_>>>()?;
    let grid = Grid::new(axes).map_err(|e| input_error(e.to_string()))?;
    let sweep = Sweep::new(base, grid).map_err(|e| input_error(e.to_string()))?;
    Ok(match args.method {
        Some(m) => sweep.with_method(m.into()),
        None => sweep,
    })
}

/// Writes `sweep.parquet` from the rows so far; `false` when built without the feature.
#[cfg(feature = "parquet")]
fn write_parquet(store: &Store) -> Result<bool> {
    let rows: Vec<&[String]> = store.rows().values().map(Vec::as_slice).collect();
    parquet_out::write(&store.path(PARQUET_FILE), store.columns(), &rows, store.definition_json())?;
    Ok(true)
}

/// Writes `sweep.parquet` from the rows so far; `false` when built without the feature.
#[cfg(not(feature = "parquet"))]
fn write_parquet(_store: &Store) -> Result<bool> {
    Ok(false)
}

fn progress_bar(mode: ProgressArg, len: usize, done: usize) -> ProgressBar {
    let target = match mode {
        ProgressArg::Auto => ProgressDrawTarget::stderr(),
        ProgressArg::Always => ProgressDrawTarget::term_like_with_hz(Box::new(RawStderr), 10),
        ProgressArg::Never => ProgressDrawTarget::hidden(),
    };
    let bar = ProgressBar::with_draw_target(Some(len as u64), target);
    if let Ok(style) =
        ProgressStyle::with_template("sweep [{bar:40}] {pos}/{len} points, {elapsed} elapsed, eta {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_position(done as u64);
    // the rate and eta count only the points computed by this run
    bar.reset_eta();
    bar
}

/// stderr drawn with ANSI escapes whether or not it is a terminal (`--progress always`).
#[derive(Debug)]
struct RawStderr;

impl TermLike for RawStderr {
    fn width(&self) -> u16 {
        100
    }
    fn move_cursor_up(&self, n: usize) -> std::io::Result<()> {
        escape(n, 'A')
    }
    fn move_cursor_down(&self, n: usize) -> std::io::Result<()> {
        escape(n, 'B')
    }
    fn move_cursor_right(&self, n: usize) -> std::io::Result<()> {
        escape(n, 'C')
    }
    fn move_cursor_left(&self, n: usize) -> std::io::Result<()> {
        escape(n, 'D')
    }
    fn write_line(&self, s: &str) -> std::io::Result<()> {
        writeln!(std::io::stderr(), "{s}")
    }
    fn write_str(&self, s: &str) -> std::io::Result<()> {
        write!(std::io::stderr(), "{s}")
    }
    fn clear_line(&self) -> std::io::Result<()> {
        write!(std::io::stderr(), "\r\x1b[2K")
    }
    fn flush(&self) -> std::io::Result<()> {
        std::io::stderr().flush()
    }
}

/// `n thing` or `n things`.
fn plural(n: usize, thing: &str) -> String {
    if n == 1 {
        format!("1 {thing}")
    } else {
        format!("{n} {thing}s")
    }
}

fn escape(n: usize, code: char) -> std::io::Result<()> {
    if n > 0 {
        write!(std::io::stderr(), "\x1b[{n}{code}")?;
    }
    Ok(())
}

/// The human summary on stdout.
struct Summary<'a> {
    args: &'a SweepArgs,
    sweep: &'a Sweep,
    store: &'a Store,
    computed: usize,
    failed_now: usize,
    elapsed: Duration,
}

impl Summary<'_> {
    fn print(&self, out: &mut impl Write, parquet_written: bool) -> Result<()> {
        let (sweep, store) = (self.sweep, self.store);
        let paths: Vec<&str> = sweep.grid().axes().iter().map(|a| a.path.as_str()).collect();
        writeln!(
            out,
            "epicyclic sweep — {} — model `{}`, {} ({})",
            sweep.method().description(),
            self.args.model.label(),
            plural(sweep.len(), "point"),
            paths.join(" × ")
        )?;
        let failed = self.failed_rows().count();
        writeln!(
            out,
            "{} of {} points done: {} from an earlier run, {} computed now in {:.2} s, {} failed",
            store.len(),
            sweep.len(),
            store.resumed,
            self.computed,
            self.elapsed.as_secs_f64(),
            failed
        )?;
        writeln!(out)?;
        self.print_table(out, &paths)?;
        if let Some((index, cells)) = self.failed_rows().next() {
            let error = self.store.column("error");
            let message = error.and_then(|k| cells.get(k)).map_or("", String::as_str);
            writeln!(out, "\npoint {index} failed: {message}")?;
            if failed > 1 {
                writeln!(out, "({} more failed points; see the error column of {CSV_FILE})", failed - 1)?;
            }
        }
        self.print_warned(out)?;
        writeln!(out)?;
        if store.len() < sweep.len() {
            writeln!(
                out,
                "stopped with {} of {} points done; run the same command again to resume",
                store.len(),
                sweep.len()
            )?;
        }
        let dir = self.args.out.display();
        writeln!(out, "rows:       {dir}/{CSV_FILE} (sorted by grid index)")?;
        if parquet_written {
            writeln!(out, "table:      {dir}/{PARQUET_FILE}")?;
        } else {
            writeln!(out, "table:      no Parquet output (built without the `parquet` feature); CSV only")?;
        }
        writeln!(out, "definition: {dir}/{DEFINITION_FILE}")?;
        if self.failed_now > 0 {
            eprintln!("warning: {} point(s) failed in this run; see {dir}/{CSV_FILE}", self.failed_now);
        }
        Ok(())
    }

    /// The first point with warnings and how many have any (the `warnings` column), on stdout
    /// and, counted, on stderr: a sweep never hides them.
    fn print_warned(&self, out: &mut impl Write) -> Result<()> {
        let Some(column) = self.store.column("warnings") else { return Ok(()) };
        let mut warned = self
            .store
            .rows()
            .iter()
            .filter_map(|(i, c)| c.get(column).filter(|w| !w.is_empty()).map(|w| (i, w)));
        let Some((index, first)) = warned.next() else { return Ok(()) };
        let count = 1 + warned.count();
        writeln!(out, "\npoint {index} has warnings: {first}")?;
        if count > 1 {
            writeln!(
                out,
                "({} more points with warnings; see the warnings column of {CSV_FILE})",
                count - 1
            )?;
        }
        let dir = self.args.out.display();
        eprintln!(
            "warning: {} of {} points have warnings; see the warnings column of {dir}/{CSV_FILE}",
            count,
            self.store.len()
        );
        Ok(())
    }

    fn failed_rows(&self) -> impl Iterator<Item = (&usize, &Vec<String>)> {
        let status = 1 + self.sweep.grid().axes().len() + 1;
        self.store
            .rows()
            .iter()
            .filter(move |(_, c)| c.get(status).map(String::as_str) == Some(STATUS_FAILED))
    }

    /// Parameter values against the stage LSCs, one line per finished point.
    fn print_table(&self, out: &mut impl Write, paths: &[&str]) -> Result<()> {
        let axes = paths.len();
        let clip = |s: &str| {
            if s.chars().count() > 32 {
                format!("{}…", s.chars().take(31).collect::<String>())
            } else {
                s.to_string()
            }
        };
        let widths: Vec<usize> = (0..axes)
            .map(|k| {
                let values = self.store.rows().values().map(|c| clip(&c[k + 1]).chars().count());
                values.chain([paths[k].chars().count()]).max().unwrap_or(0)
            })
            .collect();
        let mut head = format!("{:>6}", "index");
        for (k, p) in paths.iter().enumerate() {
            head += &format!("  {:<w$}", p, w = widths[k]);
        }
        let stage = match self.sweep.base().form() {
            ModelForm::Star => "stage",
            ModelForm::Topology => "group",
        };
        writeln!(out, "{head}  {:>11}  {:>11}  status", format!("{stage} 1 LSC"), format!("{stage} 2 LSC"))?;
        let stages = self.sweep.layout().stages();
        let lsc = |cells: &[String], k: usize| -> String {
            if k >= stages {
                return "-".to_string();
            }
            let cell = &cells[axes + 3 + k];
            cell.parse::<f64>().map_or_else(|_| "-".to_string(), |v| format!("{v:.6}"))
        };
        let rows: Vec<_> = self.store.rows().iter().collect();
        let (head_rows, tail_rows) = if rows.len() > TABLE_ROWS { (40, 10) } else { (rows.len(), 0) };
        let line = |(index, cells): &(&usize, &Vec<String>)| -> String {
            let mut text = format!("{index:>6}");
            for k in 0..axes {
                text += &format!("  {:<w$}", clip(&cells[k + 1]), w = widths[k]);
            }
            format!("{text}  {:>11}  {:>11}  {}", lsc(cells, 0), lsc(cells, 1), cells[axes + 2])
        };
        for row in &rows[..head_rows] {
            writeln!(out, "{}", line(row))?;
        }
        if tail_rows > 0 {
            let hidden = rows.len() - head_rows - tail_rows;
            writeln!(out, "{:>6}  … {hidden} rows not shown (see {CSV_FILE}) …", "")?;
            for row in &rows[rows.len() - tail_rows..] {
                writeln!(out, "{}", line(row))?;
            }
        }
        Ok(())
    }
}
