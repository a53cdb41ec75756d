//! Model texts: presets, TOML and dict (JSON) input, `set`, the resolved model, validation.
//!
//! A model crosses the boundary as its canonical TOML text (`TrainSpec::to_toml_string`), so a
//! Python `Model` is a plain, picklable string and every front end reads it with the same strict
//! parser: unknown keys are errors.

use crate::errors::{from_model, model_error};
use crate::value::toml_text;
use epicyclic::model::{preset, TrainSpec, PRESETS};
use pyo3::prelude::*;

/// Reads a canonical model text (as made by this module).
pub fn spec(text: &str) -> PyResult<TrainSpec> {
    TrainSpec::from_toml_str(text).map_err(from_model)
}

fn canonical(spec: &TrainSpec) -> PyResult<String> {
    spec.to_toml_string().map_err(from_model)
}

/// `[(name, description)]` of the built-in presets.
#[pyfunction]
pub fn presets() -> Vec<(&'static str, &'static str)> {
    PRESETS.to_vec()
}

/// The model text of preset `name`.
#[pyfunction]
pub fn preset_toml(name: &str) -> PyResult<String> {
    let spec = preset(name).map_err(|e| model_error(e.to_string(), None))?;
    canonical(&spec)
}

/// Reads a model file's text (omitted keys take the `paper` defaults).
#[pyfunction]
pub fn parse_toml(text: &str) -> PyResult<String> {
    match TrainSpec::from_toml_str(text) {
        Ok(spec) => canonical(&spec),
        Err(e) => {
            let field =
                toml::from_str::<toml::Table>(text).ok().and_then(|t| failing_path(toml::Value::Table(t)));
            Err(model_error(e.to_string(), field))
        }
    }
}

/// Reads a model from the JSON text of a dict with the model file's keys.
#[pyfunction]
pub fn parse_json(text: &str) -> PyResult<String> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| model_error(format!("model dict: {e}"), None))?;
    match serde_path_to_error::deserialize::<_, TrainSpec>(value) {
        Ok(spec) => canonical(&spec),
        Err(e) => {
            let field = field_of(e.path());
            let message = match &field {
                Some(f) => format!("model dict: {f}: {}", e.inner()),
                None => format!("model dict: {}", e.inner()),
            };
            Err(model_error(message, field))
        }
    }
}

/// The path serde was at when deserialising a model tree failed.
fn failing_path(value: toml::Value) -> Option<String> {
    serde_path_to_error::deserialize::<_, TrainSpec>(value).err().and_then(|e| field_of(e.path()))
}

fn field_of(path: &serde_path_to_error::Path) -> Option<String> {
    let text = path.to_string();
    (text != ".").then_some(text)
}

/// The model as JSON (every key of the model file; omitted optional values are `null`).
#[pyfunction]
pub fn to_json(text: &str) -> PyResult<String> {
    serde_json::to_string(&spec(text)?).map_err(|e| model_error(format!("model as JSON: {e}"), None))
}

/// The model with the field at `path` (same paths as `--set`) set to `value`.
#[pyfunction]
pub fn set_field(text: &str, path: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    let value = toml_text(value)?;
    let out = spec(text)?.with_override(path, &value).map_err(from_model)?;
    canonical(&out)
}

/// The model with every derived default written out (`epicyclic show-model`).
#[pyfunction]
pub fn resolved(text: &str) -> PyResult<String> {
    let out = spec(text)?.resolved().map_err(from_model)?;
    canonical(&out)
}

/// Validates the model; returns its warnings.
#[pyfunction]
pub fn check(text: &str) -> PyResult<Vec<String>> {
    let train = spec(text)?.validate().map_err(from_model)?;
    Ok(train.warnings)
}
