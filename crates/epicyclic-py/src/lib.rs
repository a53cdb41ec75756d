//! `epicyclic._native`: the compiled core of the `epicyclic` Python package (PyO3, abi3).
//!
//! Thin by design: every function takes a model as its canonical TOML text (what
//! `epicyclic.Model` holds), calls the library exactly as the CLI does, and returns plain Python
//! values and numpy arrays that the pure-Python layer (`python/epicyclic`) wraps in result
//! classes. Long calls (`run`, `simulate`, `modes`, `sweep`) release the GIL. Errors become
//! `epicyclic.ModelError` (bad input, with `.field`) or `epicyclic.SolveError` (a failed solve)
//! carrying the library's message, the same text the CLI prints.

mod errors;
mod model;
mod monte_carlo;
mod planetary;
mod results;
mod sweep;
mod value;

use pyo3::prelude::*;

/// The module `epicyclic._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(model::presets, m)?)?;
    m.add_function(wrap_pyfunction!(model::preset_toml, m)?)?;
    m.add_function(wrap_pyfunction!(model::form, m)?)?;
    m.add_function(wrap_pyfunction!(model::parse_toml, m)?)?;
    m.add_function(wrap_pyfunction!(model::parse_json, m)?)?;
    m.add_function(wrap_pyfunction!(model::to_json, m)?)?;
    m.add_function(wrap_pyfunction!(model::set_field, m)?)?;
    m.add_function(wrap_pyfunction!(model::resolved, m)?)?;
    m.add_function(wrap_pyfunction!(model::check, m)?)?;
    m.add_function(wrap_pyfunction!(results::run, m)?)?;
    m.add_function(wrap_pyfunction!(results::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(results::modes, m)?)?;
    m.add_function(wrap_pyfunction!(planetary::campbell, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(monte_carlo::monte_carlo, m)?)?;
    m.add_function(wrap_pyfunction!(monte_carlo::mc_summary, m)?)?;
    m.add_function(wrap_pyfunction!(monte_carlo::tolerances_canonical, m)?)?;
    m.add_function(wrap_pyfunction!(monte_carlo::grid_points, m)?)?;
    Ok(())
}
