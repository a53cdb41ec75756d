//! `sweep`: the library's parallel parameter study ([`epicyclic::study::Sweep`]) in one call, the
//! GIL released while the points are solved. The result is the table `epicyclic sweep` writes to
//! `sweep.csv` (same columns, same rows sorted by grid index, same values: floats read back from
//! the table's shortest round-trip text are bitwise the library's), as typed columns.

use crate::errors::{from_study, model_error};
use crate::model::document;
use crate::results::{Interrupt, SIGNAL_INTERVAL};
use crate::value::toml_text;
use epicyclic::study::{Axis, ColumnKind, Grid, Sweep, SweepMethod, SweepRow};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::collections::BTreeSet;
use std::ops::ControlFlow;
use std::time::Instant;

/// One axis from Python: a `str` in the CLI's `--param` syntax after `PATH=`
/// (`"20:34:8"`, `"SunAnchored,PaperCompat"`), or a sequence of values.
fn axis(path: &str, values: &Bound<'_, PyAny>) -> PyResult<Axis> {
    let made = if let Ok(text) = values.cast::<PyString>() {
        Axis::parse(&format!("{path}={}", text.to_cow()?))
    } else {
        let texts = values.try_iter()?.map(|v| toml_text(&v?)).collect::<PyResult<Vec<_>>>()?;
        Axis::list(path, &texts)
    };
    made.map_err(from_study)
}

/// The study of `grid` ({path: values}, first key slowest) around `model`. Checking every axis
/// value against the model (one override each) is real work for long axes: done without the GIL.
pub(crate) fn build(
    py: Python<'_>,
    model: &str,
    grid: &Bound<'_, PyDict>,
    method: Option<&str>,
) -> PyResult<Sweep> {
    let axes = grid
        .iter()
        .map(|(path, values)| axis(&path.cast::<PyString>()?.to_cow()?, &values))
        .collect::<PyResult<Vec<_>>>()?;
    let method = method.map(|name| name.parse::<SweepMethod>().map_err(from_study)).transpose()?;
    let base = document(model)?;
    let sweep = py.detach(|| Sweep::new(base, Grid::new(axes)?)).map_err(from_study)?;
    Ok(match method {
        Some(m) => sweep.with_method(m),
        None => sweep,
    })
}

/// The grid indices outside `[start, stop)`.
fn outside(len: usize, range: Option<(usize, usize)>) -> PyResult<BTreeSet<usize>> {
    let Some((start, stop)) = range else { return Ok(BTreeSet::new()) };
    if start > stop || stop > len {
        return Err(model_error(
            format!("indices = ({start}, {stop}): expected 0 ≤ start ≤ stop ≤ {len} (the grid's size)"),
            Some("indices".into()),
        ));
    }
    Ok((0..start).chain(stop..len).collect())
}

/// Solves the points (all, or grid indices `start..stop`) on `threads` threads (all cores when
/// `None`) and returns `{"columns": [(name, kind, values)], "method": name, "points": n}`.
/// `progress(done, total)` is called (with the GIL) at most every 0.1 s. Ctrl-C stops the study
/// and raises `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (model, grid, method=None, threads=None, indices=None, progress=None))]
pub fn sweep<'py>(
    py: Python<'py>,
    model: &str,
    grid: &Bound<'py, PyDict>,
    method: Option<&str>,
    threads: Option<usize>,
    indices: Option<(usize, usize)>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let sweep = build(py, model, grid, method)?;
    let skip = outside(sweep.len(), indices)?;
    let total = sweep.len() - skip.len();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| model_error(format!("threads = {threads:?}: {e}"), Some("threads".into())))?;
    let mut rows: Vec<SweepRow> = Vec::with_capacity(total);
    let mut interrupt = Interrupt::new();
    let mut callback_error = None;
    let mut last_report = Instant::now();
    py.detach(|| {
        sweep.run(&pool, &skip, |row| {
            rows.push(row);
            if interrupt.pending() {
                return ControlFlow::Break(());
            }
            let due = last_report.elapsed() >= SIGNAL_INTERVAL || rows.len() == total;
            if let (Some(f), true) = (&progress, due) {
                last_report = Instant::now();
                if let Err(e) = Python::attach(|py| f.call1(py, (rows.len(), total))) {
                    callback_error = Some(e);
                    return ControlFlow::Break(());
                }
            }
            ControlFlow::Continue(())
        })
    });
    if let Some(e) = interrupt.error.or(callback_error) {
        return Err(e);
    }
    rows.sort_by_key(|r| r.index);
    table(py, &sweep, &rows)
}

/// The rows as typed columns: `Index`/`Integer` int64 arrays, `Float` float64 arrays (empty cells
/// NaN), `Text` lists of `str` (empty cells `None`).
fn table<'py>(py: Python<'py>, sweep: &Sweep, rows: &[SweepRow]) -> PyResult<Bound<'py, PyDict>> {
    let layout = sweep.layout();
    let records: Vec<Vec<String>> = rows.iter().map(|r| layout.record(r)).collect();
    let columns = PyList::empty(py);
    for (c, column) in layout.columns().iter().enumerate() {
        let cells = records.iter().map(|r| r[c].as_str());
        let values: Bound<'py, PyAny> = match column.kind {
            ColumnKind::Index | ColumnKind::Integer => cells
                .map(|s| s.parse::<i64>().unwrap_or(i64::MIN))
                .collect::<Vec<_>>()
                .into_pyarray(py)
                .into_any(),
            ColumnKind::Float => cells
                .map(|s| s.parse::<f64>().unwrap_or(f64::NAN))
                .collect::<Vec<_>>()
                .into_pyarray(py)
                .into_any(),
            ColumnKind::Text => PyList::new(py, cells.map(|s| (!s.is_empty()).then_some(s)))?.into_any(),
        };
        let kind = match column.kind {
            ColumnKind::Index => "index",
            ColumnKind::Integer => "integer",
            ColumnKind::Float => "float",
            ColumnKind::Text => "text",
        };
        columns.append((column.name.as_str(), kind, values))?;
    }
    let out = PyDict::new(py);
    out.set_item("columns", columns)?;
    out.set_item("method", sweep.method().name())?;
    out.set_item("points", sweep.len())?;
    Ok(out)
}
