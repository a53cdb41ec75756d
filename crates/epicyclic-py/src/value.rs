//! Python values as TOML value texts, the language of `--set PATH=VALUE` and of grid axes.
//!
//! A `str` at the top level is taken as the CLI takes it: TOML text, or a bare string when it is
//! not valid TOML (`"PaperCompat"`, `"[6, 0, 0]"`, `"26"`). Everything else is converted: `bool`,
//! `int`, `float` (the shortest text that reads back to the same bits, as the CLI's grid writes
//! it), sequences (lists, tuples, numpy arrays) as TOML arrays and dicts as inline tables; strings
//! inside them are quoted TOML strings.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};

/// The TOML text of a top-level value (a `str` passes through unchanged).
pub fn toml_text(value: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(s.to_cow()?.into_owned());
    }
    nested(value)
}

fn nested(value: &Bound<'_, PyAny>) -> PyResult<String> {
    if value.is_instance_of::<PyBool>() {
        return Ok(value.extract::<bool>()?.to_string());
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(value.extract::<i64>()?.to_string());
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(float_text(value.extract::<f64>()?));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_cow()?.into_owned()).to_string());
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let items = d
            .iter()
            .map(|(k, v)| Ok(format!("{} = {}", key_text(&k)?, nested(&v)?)))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(format!("{{{}}}", items.join(", ")));
    }
    // numpy scalars (int64, float32, bool_) and 0-d arrays: through their Python value
    if value.hasattr("item")? && !value.hasattr("__len__")? {
        return nested(&value.call_method0("item")?);
    }
    if value.hasattr("__len__")? && value.hasattr("__iter__")? {
        let items = value.try_iter()?.map(|v| nested(&v?)).collect::<PyResult<Vec<_>>>()?;
        return Ok(format!("[{}]", items.join(", ")));
    }
    Err(PyTypeError::new_err(format!(
        "cannot use a value of type {} as a model value; expected bool, int, float, str, a list or a dict",
        value.get_type().name()?
    )))
}

fn key_text(key: &Bound<'_, PyAny>) -> PyResult<String> {
    let key = key
        .cast::<PyString>()
        .map_err(|_| PyTypeError::new_err("model dict keys must be strings"))?
        .to_cow()?
        .into_owned();
    let bare = !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    Ok(if bare { key } else { toml::Value::String(key).to_string() })
}

/// A float as TOML: the shortest round-trip text (`26.0`, `1e-7`), `nan`, `inf`, `-inf`.
pub fn float_text(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.to_string()
    } else {
        format!("{v:?}")
    }
}
