//! `monte_carlo`: the tolerance Monte Carlo of the library ([`epicyclic::study::monte_carlo`],
//! MONTECARLO.md) in one call, the GIL released while the samples are evaluated in parallel.
//!
//! The records are those `epicyclic mc --out DIR` writes to `DIR/chunks/` (one row per sample,
//! the library's record layout), the summary the parts of `epicyclic mc --format json` that
//! describe the study (`stages[]` with mean, std, p50, p90, p95, p99, quantiles with their
//! intervals, exceedance, K_γ-equivalents, histogram…): the same library calls on the same
//! values, so the numbers are bitwise the CLI's. `mc_summary` summarises records gathered
//! elsewhere (the chunk files of a distributed study) with the same call.

use crate::errors::{from_model, model_error, solve_error};
use crate::model::document;
use crate::results::SIGNAL_INTERVAL;
use epicyclic::study::monte_carlo::{
    linear_shares, stream, summarise, ColumnType, MonteCarlo, Records, ToleranceError, ToleranceSpec,
    TrainFacts, RNG_LAYOUT,
};
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Instant;

/// A tolerance error as `ModelError` with the CLI's message (`ORIGIN: FIELD: what`), naming
/// `field` (the error's own field when `None`).
fn from_tolerance(e: ToleranceError, origin: Option<&str>, field: Option<String>) -> PyErr {
    let message = match origin {
        Some(o) => format!("{o}: {e}"),
        None => e.to_string(),
    };
    model_error(message, Some(field.unwrap_or(e.field)))
}

/// Reads the tolerance spec: TOML text (`json = false`, as in a tolerance file; `origin` the
/// file's path for the message, as the CLI prefixes it) or the JSON text of a dict.
fn tolerances(text: &str, json: bool, origin: Option<&str>) -> PyResult<ToleranceSpec> {
    if !json {
        return ToleranceSpec::from_toml_str(text).map_err(|e| {
            // a parse error names the file; the path serde was at names the field
            let field = toml::from_str::<toml::Table>(text)
                .ok()
                .and_then(|t| {
                    serde_path_to_error::deserialize::<_, ToleranceSpec>(toml::Value::Table(t)).err()
                })
                .map(|e| e.path().to_string())
                .filter(|f| f != ".");
            from_tolerance(e, origin, field)
        });
    }
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| model_error(format!("tolerance dict: {e}"), None))?;
    serde_path_to_error::deserialize::<_, ToleranceSpec>(value).map_err(|e| {
        let field = e.path().to_string();
        model_error(format!("tolerance dict: {field}: {}", e.inner()), Some(field))
    })
}

/// The study's settings overridden from Python (`None` keeps the tolerance file's value).
#[derive(Clone, Copy)]
struct Overrides {
    samples: Option<u64>,
    seed: Option<u64>,
    chunk_size: Option<usize>,
}

/// Builds the study as `epicyclic mc` does: model (star train or planetary topology),
/// tolerances with overrides, influence map.
fn study(model: &str, tol: ToleranceSpec, o: Overrides) -> PyResult<(TrainFacts, MonteCarlo)> {
    let mut tol = tol;
    let s = &mut tol.monte_carlo;
    s.samples = o.samples.unwrap_or(s.samples);
    s.seed = o.seed.unwrap_or(s.seed);
    s.chunk_size = o.chunk_size.unwrap_or(s.chunk_size);
    let valid = document(model)?.validate().map_err(from_model)?;
    let error_model = tol.validate_model(&valid).map_err(|e| from_tolerance(e, None, None))?;
    let mc = MonteCarlo::from_model(&valid, error_model).map_err(|e| {
        let field = match &e {
            epicyclic::study::monte_carlo::MonteCarloError::Influence(
                epicyclic::study::monte_carlo::InfluenceError::NotLinear { field, .. },
            ) => Some(field.clone()),
            _ => None,
        };
        model_error(e.to_string(), field)
    })?;
    Ok((TrainFacts::of(&valid), mc))
}

/// The pieces of the study's sample range `range`: the library's fixed chunks (§5.2) cut to it.
fn pieces(mc: &MonteCarlo, range: &Range<u64>) -> Vec<Range<u64>> {
    let b = mc.model.settings.chunk_size as u64;
    let mut out = Vec::new();
    let mut start = range.start;
    while start < range.end {
        let stop = ((start / b + 1) * b).min(range.end);
        out.push(start..stop);
        start = stop;
    }
    out
}

/// Largest design-point index that fits the high 24 bits of the stream word.
const MAX_DESIGN_POINT: u32 = (1 << 24) - 1;

/// The stream word of the main sample: the common stream, or with a design point its index in
/// the high 24 bits above the library's 8-bit stream id (MONTECARLO.md §5.1, §6).
fn main_stream(design_point: Option<u32>) -> PyResult<u32> {
    match design_point {
        None => Ok(stream::MAIN),
        Some(p) if p <= MAX_DESIGN_POINT => Ok(p << 8 | stream::MAIN),
        Some(p) => Err(model_error(
            format!("design_point = {p}: expected at most {MAX_DESIGN_POINT} (24 bits of the stream word)"),
            Some("design_point".into()),
        )),
    }
}

/// Evaluates the samples `range` on `pool` (in parallel over the library's chunks) and returns
/// them in sample order. The calling thread (Python's main thread, where signal handlers run)
/// watches: every [`SIGNAL_INTERVAL`] it checks for Ctrl-C and reports progress; a
/// `KeyboardInterrupt` or a failing progress callback stops the workers and is returned.
fn evaluate(
    py: Python<'_>,
    mc: &MonteCarlo,
    range: Range<u64>,
    pool: &rayon::ThreadPool,
    progress: Option<&Py<PyAny>>,
    stream: u32,
) -> PyResult<Records> {
    let pieces = pieces(mc, &range);
    let total = range.end - range.start;
    let stop = AtomicBool::new(false);
    let (parts, error) = py.detach(|| {
        let (done_tx, done_rx) = mpsc::channel::<u64>();
        std::thread::scope(|scope| {
            let work = scope.spawn(|| {
                let tx = done_tx;
                pool.install(|| {
                    pieces
                        .par_iter()
                        .map(|r| {
                            if stop.load(Ordering::Relaxed) {
                                return None;
                            }
                            let records = mc.records(r.clone(), stream);
                            let _ = tx.send(records.rows() as u64);
                            Some(records)
                        })
                        .collect::<Option<Vec<Records>>>()
                })
            });
            let error = watch(&done_rx, total, progress);
            if error.is_some() {
                stop.store(true, Ordering::Relaxed);
            }
            (work.join(), error)
        })
    });
    if let Some(e) = error {
        return Err(e);
    }
    let parts =
        parts.ok().flatten().ok_or_else(|| solve_error("a Monte Carlo worker thread panicked".into()))?;
    let mut all = Records { start: range.start, width: mc.layout.width(), values: Vec::new() };
    for p in &parts {
        all.extend(p);
    }
    Ok(all)
}

/// Counts the finished rows until the workers hang up; checks signals and calls `progress`
/// (with the GIL) at most every [`SIGNAL_INTERVAL`]. Returns the first error.
fn watch(done: &mpsc::Receiver<u64>, total: u64, progress: Option<&Py<PyAny>>) -> Option<PyErr> {
    let mut rows = 0;
    let mut last = Instant::now();
    loop {
        let finished = match done.recv_timeout(SIGNAL_INTERVAL) {
            Ok(n) => {
                rows += n;
                false
            }
            Err(mpsc::RecvTimeoutError::Timeout) => false,
            Err(mpsc::RecvTimeoutError::Disconnected) => true,
        };
        if finished || last.elapsed() >= SIGNAL_INTERVAL {
            last = Instant::now();
            let checked = Python::attach(|py| {
                py.check_signals()?;
                match progress {
                    Some(f) if !finished || rows == total => f.call1(py, (rows, total)).map(|_| ()),
                    _ => Ok(()),
                }
            });
            if let Err(e) = checked {
                return Some(e);
            }
        }
        if finished {
            return None;
        }
    }
}

/// The summary of `records` (all samples of the study, in order) as the JSON text of the
/// study-describing keys of `epicyclic mc --format json`.
fn summary_json(train: &TrainFacts, mc: &MonteCarlo, records: &Records) -> PyResult<String> {
    let summary = summarise(mc, records);
    let s = &mc.model.settings;
    let sources: Vec<serde_json::Value> = mc
        .model
        .sources
        .iter()
        .map(|src| {
            serde_json::json!({
                "source": src.label(),
                "bound_um": src.bound_m * 1e6,
                "distribution": src.dist.name(),
                "origin": src.origin,
                "status": src.status,
            })
        })
        .collect();
    let value = serde_json::json!({
        "samples": summary.samples,
        "seed": s.seed,
        "chunk_size": s.chunk_size,
        "rng_layout": RNG_LAYOUT,
        "stars": train.stars,
        "mesh_stiffness_n_per_m": train.mesh_stiffness_n_per_m,
        "stages": summary.stages,
        "k_gamma_tables": summary.k_gamma_tables,
        "contact_loss_fraction": summary.contact_loss_fraction,
        "band_fallbacks": summary.band_fallbacks,
        "linear_shares_mesh_1_1": linear_shares(mc, 0),
        "sources": sources,
        "absorbed_sources": mc.map.absorbed.iter().map(|(l, _)| l.clone()).collect::<Vec<_>>(),
        "gear_tolerances": mc.model.gear_tables,
        "warnings": train.warnings,
    });
    serde_json::to_string(&value).map_err(|e| model_error(format!("summary as JSON: {e}"), None))
}

/// The records as typed columns `[(name, kind, array)]`: `sample` and integer columns int64,
/// flags bool, the rest float64.
fn columns<'py>(py: Python<'py>, mc: &MonteCarlo, records: &Records) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for (c, (name, kind)) in mc.layout.names.iter().zip(&mc.layout.types).enumerate() {
        let values = records.column(c);
        let (kind, array) = match kind {
            ColumnType::Index | ColumnType::Integer => {
                ("integer", values.iter().map(|&v| v as i64).collect::<Vec<_>>().into_pyarray(py).into_any())
            }
            ColumnType::Flag => {
                ("flag", values.iter().map(|&v| v != 0.0).collect::<Vec<_>>().into_pyarray(py).into_any())
            }
            ColumnType::Float => ("float", values.into_pyarray(py).into_any()),
        };
        out.append((name.as_str(), kind, array))?;
    }
    Ok(out)
}

fn pool(threads: Option<usize>) -> PyResult<rayon::ThreadPool> {
    if threads == Some(0) {
        return Err(model_error("threads = 0: expected at least 1".into(), Some("threads".into())));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| model_error(format!("threads = {threads:?}: {e}"), Some("threads".into())))
}

/// Runs the study of `model` (canonical TOML) with `tolerances` (TOML text, or the JSON text of a
/// dict when `tolerances_json`; `origin` names the file in messages) on `threads` threads (all
/// cores when `None`). `samples`, `seed`, `chunk_size` override `[monte_carlo]`. With `indices`
/// only the samples `start ≤ index < stop` are evaluated and no summary is made. Returns
/// `{"columns": [(name, kind, array)], "summary": JSON text or None, "samples": n, "seed": s,
/// "chunk_size": B}`. `progress(done, total)` is called at most every 0.1 s; Ctrl-C raises
/// `KeyboardInterrupt`. `design_point`: the index of a design point whose draws must be
/// independent of the other points' (MONTECARLO.md §6 `independent_streams`: the index in the
/// high 24 bits of the counter's stream word); `None` is the common stream of every point.
#[pyfunction]
#[pyo3(signature = (model, tolerances, tolerances_json=false, origin=None, samples=None, seed=None,
    chunk_size=None, threads=None, indices=None, records=true, progress=None, design_point=None))]
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo<'py>(
    py: Python<'py>,
    model: &str,
    tolerances: &str,
    tolerances_json: bool,
    origin: Option<&str>,
    samples: Option<u64>,
    seed: Option<u64>,
    chunk_size: Option<usize>,
    threads: Option<usize>,
    indices: Option<(u64, u64)>,
    records: bool,
    progress: Option<Py<PyAny>>,
    design_point: Option<u32>,
) -> PyResult<Bound<'py, PyDict>> {
    let stream = main_stream(design_point)?;
    let tol = self::tolerances(tolerances, tolerances_json, origin)?;
    let (train, mc) = py.detach(|| study(model, tol, Overrides { samples, seed, chunk_size }))?;
    let n = mc.model.settings.samples;
    let range = match indices {
        None => 0..n,
        Some((start, stop)) if start <= stop && stop <= n => start..stop,
        Some((start, stop)) => {
            return Err(model_error(
                format!(
                    "indices = ({start}, {stop}): expected 0 ≤ start ≤ stop ≤ {n} (the number of samples)"
                ),
                Some("indices".into()),
            ))
        }
    };
    let pool = pool(threads)?;
    let all = evaluate(py, &mc, range, &pool, progress.as_ref(), stream)?;
    let out = PyDict::new(py);
    let summary = match indices {
        None => Some(py.detach(|| summary_json(&train, &mc, &all))?),
        Some(_) => None,
    };
    out.set_item("summary", summary)?;
    out.set_item(
        "columns",
        if records { columns(py, &mc, &all)?.into_any() } else { py.None().into_bound(py) },
    )?;
    out.set_item("samples", n)?;
    out.set_item("seed", mc.model.settings.seed)?;
    out.set_item("chunk_size", mc.model.settings.chunk_size)?;
    out.set_item("names", mc.layout.names.clone())?;
    Ok(out)
}

/// The summary (JSON text, as `monte_carlo`'s) of the study's records gathered elsewhere:
/// `values` (samples × columns, the record layout, rows in sample order from 0). The records
/// must be the whole study (`samples` rows); the study is rebuilt from the same inputs.
#[pyfunction]
#[pyo3(signature = (model, tolerances, values, tolerances_json=false, samples=None, seed=None, chunk_size=None))]
#[allow(clippy::too_many_arguments)]
pub fn mc_summary(
    py: Python<'_>,
    model: &str,
    tolerances: &str,
    values: PyReadonlyArray2<'_, f64>,
    tolerances_json: bool,
    samples: Option<u64>,
    seed: Option<u64>,
    chunk_size: Option<usize>,
) -> PyResult<String> {
    let tol = self::tolerances(tolerances, tolerances_json, None)?;
    let (train, mc) = py.detach(|| study(model, tol, Overrides { samples, seed, chunk_size }))?;
    let view = values.as_array();
    let (rows, width) = view.dim();
    let n = mc.model.settings.samples;
    if width != mc.layout.width() || rows as u64 != n {
        return Err(model_error(
            format!(
                "records of {rows} × {width} values: expected {n} samples × {} columns (the study's record layout)",
                mc.layout.width()
            ),
            Some("records".into()),
        ));
    }
    let flat: Vec<f64> = view.iter().copied().collect();
    let records = Records { start: 0, width, values: flat };
    if let Some(r) = (0..rows).find(|&r| records.value(r, 0) != r as f64) {
        return Err(model_error(
            format!(
                "records: row {r} holds sample {}; expected the samples in order from 0",
                records.value(r, 0)
            ),
            Some("records".into()),
        ));
    }
    py.detach(|| summary_json(&train, &mc, &records))
}

/// The canonical JSON text of a tolerance spec (every setting explicit), read as `monte_carlo`
/// reads it: what a distributed study records and ships to its tasks.
#[pyfunction]
#[pyo3(signature = (tolerances, tolerances_json=false, origin=None))]
pub fn tolerances_canonical(
    tolerances: &str,
    tolerances_json: bool,
    origin: Option<&str>,
) -> PyResult<String> {
    let tol = self::tolerances(tolerances, tolerances_json, origin)?;
    serde_json::to_string(&tol).map_err(|e| model_error(format!("tolerances as JSON: {e}"), None))
}

/// One grid point: its overrides `[(path, value text)]` and the model text at the point.
type GridPoint = (Vec<(String, String)>, String);

/// The points of `grid` ({path: values}, first key slowest, as `sweep`) around `model`:
/// `[(overrides [(path, value text)], model text of the point)]` in grid-index order. Every axis
/// value is checked against the model first (`ModelError` naming the axis).
#[pyfunction]
pub fn grid_points<'py>(py: Python<'py>, model: &str, grid: &Bound<'py, PyDict>) -> PyResult<Vec<GridPoint>> {
    let sweep = crate::sweep::build(py, model, grid, None)?;
    (0..sweep.len())
        .map(|i| {
            let point = sweep.grid().point(i).unwrap_or_default();
            let overrides = point.into_iter().map(|(p, v)| (p.to_string(), v.to_string())).collect();
            let text =
                sweep.document(i).map_err(crate::errors::from_study)?.to_toml_string().map_err(from_model)?;
            Ok((overrides, text))
        })
        .collect()
}
