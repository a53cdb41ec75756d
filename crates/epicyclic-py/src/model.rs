//! Model texts: presets, TOML and dict (JSON) input, `set`, the resolved model, validation.
//!
//! A model crosses the boundary as its canonical TOML text (`Document::to_toml_string`: the star
//! form exactly as `TrainSpec::to_toml_string`, or the topology form with `[[member]]` and
//! `[[planet_set]]`), so a Python `Model` is a plain, picklable string and every front end reads
//! it with the same strict parser (`model::Document`, which tells the two forms apart by their
//! tables): unknown keys are errors.

use crate::errors::{from_model, model_error};
use crate::value::toml_text;
use epicyclic::model::{all_presets, is_topology_text, Document, TopologySpec, TrainSpec};
use pyo3::prelude::*;
use serde::de::DeserializeOwned;

/// Reads a canonical star-train model text (as made by this module); a planetary (topology-form)
/// model is refused with a `ModelError` naming the call that does not take one yet.
pub fn spec(text: &str) -> PyResult<TrainSpec> {
    match document(text)? {
        Document::Star(s) => Ok(s),
        Document::Topology(_) => Err(model_error(
            "this call takes a two-stage star-train model; a planetary (topology-form) model \
             runs with epicyclic.run, simulate, modes, sweep and monte_carlo"
                .into(),
            None,
        )),
    }
}

/// Reads a canonical model text of either form.
pub fn document(text: &str) -> PyResult<Document> {
    Document::from_toml_str(text).map_err(from_model)
}

fn canonical(doc: &Document) -> PyResult<String> {
    doc.to_toml_string().map_err(from_model)
}

/// `[(name, description)]` of the built-in presets, star presets first, then the planetary ones.
#[pyfunction]
pub fn presets() -> Vec<(&'static str, &'static str)> {
    all_presets().collect()
}

/// The model text of preset `name` (star or planetary).
#[pyfunction]
pub fn preset_toml(name: &str) -> PyResult<String> {
    let doc = Document::preset(name).map_err(|e| model_error(e.to_string(), None))?;
    canonical(&doc)
}

/// `"star"` or `"topology"`: the file form of a canonical model text.
#[pyfunction]
pub fn form(text: &str) -> PyResult<&'static str> {
    Ok(document(text)?.form().name())
}

/// Reads a model file's text in either form (omitted keys of the star form take the `paper`
/// defaults).
#[pyfunction]
pub fn parse_toml(text: &str) -> PyResult<String> {
    match Document::from_toml_str(text) {
        Ok(doc) => canonical(&doc),
        Err(e) => {
            let topology = is_topology_text(text);
            let field = toml::from_str::<toml::Table>(text).ok().and_then(|t| {
                let tree = toml::Value::Table(t);
                if topology {
                    failing_path::<TopologySpec>(tree)
                } else {
                    failing_path::<TrainSpec>(tree)
                }
            });
            Err(model_error(e.to_string(), field))
        }
    }
}

/// Reads a model from the JSON text of a dict with the model file's keys: the topology form when
/// it has a `member` or `planet_set` key, the star form otherwise (as [`is_topology_text`]).
#[pyfunction]
pub fn parse_json(text: &str) -> PyResult<String> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| model_error(format!("model dict: {e}"), None))?;
    let topology =
        value.as_object().is_some_and(|o| o.contains_key("member") || o.contains_key("planet_set"));
    let doc = if topology {
        Document::Topology(from_dict::<TopologySpec>(value)?)
    } else {
        Document::Star(from_dict::<TrainSpec>(value)?)
    };
    canonical(&doc)
}

fn from_dict<T: DeserializeOwned>(value: serde_json::Value) -> PyResult<T> {
    serde_path_to_error::deserialize::<_, T>(value).map_err(|e| {
        let field = field_of(e.path());
        let message = match &field {
            Some(f) => format!("model dict: {f}: {}", e.inner()),
            None => format!("model dict: {}", e.inner()),
        };
        model_error(message, field)
    })
}

/// The path serde was at when deserialising a model tree of form `T` failed.
fn failing_path<T: DeserializeOwned>(value: toml::Value) -> Option<String> {
    serde_path_to_error::deserialize::<_, T>(value).err().and_then(|e| field_of(e.path()))
}

fn field_of(path: &serde_path_to_error::Path) -> Option<String> {
    let text = path.to_string();
    (text != ".").then_some(text)
}

/// The model as JSON (every key of the model file; omitted optional values are `null`).
#[pyfunction]
pub fn to_json(text: &str) -> PyResult<String> {
    let json = match document(text)? {
        Document::Star(s) => serde_json::to_string(&s),
        Document::Topology(s) => serde_json::to_string(&s),
    };
    json.map_err(|e| model_error(format!("model as JSON: {e}"), None))
}

/// The model with the field at `path` (same paths as `--set`) set to `value`.
#[pyfunction]
pub fn set_field(text: &str, path: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    let value = toml_text(value)?;
    let out = document(text)?.with_override(path, &value).map_err(from_model)?;
    canonical(&out)
}

/// The model with every derived default written out (`epicyclic show-model`; a topology model
/// is checked and returned as it is).
#[pyfunction]
pub fn resolved(text: &str) -> PyResult<String> {
    let out = document(text)?.resolved().map_err(from_model)?;
    canonical(&out)
}

/// Validates the model; returns its warnings.
#[pyfunction]
pub fn check(text: &str) -> PyResult<Vec<String>> {
    let model = document(text)?.validate().map_err(from_model)?;
    Ok(model.warnings().to_vec())
}
