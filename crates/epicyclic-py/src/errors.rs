//! Library errors as the package's Python exceptions (defined in `epicyclic/_errors.py` so that
//! they carry `.field` and pickle like ordinary exceptions).

use epicyclic::model::ModelError;
use epicyclic::solve::IntegrationError;
use epicyclic::study::StudyError;
use epicyclic::Error;
use pyo3::prelude::*;

/// An `epicyclic.ModelError(message, field)`: bad input, `field` the dotted path when known.
pub fn model_error(message: String, field: Option<String>) -> PyErr {
    raise("ModelError", message, field)
}

/// An `epicyclic.SolveError(message)`: a valid model whose solve failed.
pub fn solve_error(message: String) -> PyErr {
    raise("SolveError", message, None)
}

fn raise(class: &str, message: String, field: Option<String>) -> PyErr {
    Python::attach(|py| {
        let made = py
            .import("epicyclic._errors")
            .and_then(|m| m.getattr(class))
            .and_then(|c| c.call1((message.clone(), field)));
        match made {
            Ok(instance) => PyErr::from_value(instance),
            // the pure-Python layer is missing (the bare module imported alone): still a clear error
            Err(_) => pyo3::exceptions::PyValueError::new_err(message),
        }
    })
}

/// The field a model error names, when it names one.
pub fn model_field(e: &ModelError) -> Option<String> {
    match e {
        ModelError::Invalid { path, .. } => Some(path.clone()),
        ModelError::Override { assignment, .. } => {
            Some(assignment.split_once('=').map_or(assignment.as_str(), |(p, _)| p).to_string())
        }
        ModelError::Parse(_) | ModelError::UnknownPreset { .. } => None,
    }
}

/// A model error as `ModelError`.
pub fn from_model(e: ModelError) -> PyErr {
    let field = model_field(&e);
    model_error(e.to_string(), field)
}

/// A study (grid) error as `ModelError` naming the axis.
pub fn from_study(e: StudyError) -> PyErr {
    let field = match &e {
        StudyError::BadAxis { text, .. } => text.split_once('=').map(|(p, _)| p.trim().to_string()),
        StudyError::DuplicatePath { path } | StudyError::Override { path, .. } => Some(path.clone()),
        StudyError::TooLarge
        | StudyError::IndexOutOfRange { .. }
        | StudyError::UnknownMethod { .. }
        | StudyError::NotStar => None,
    };
    model_error(e.to_string(), field)
}

/// A pipeline error: invalid models and inconsistent requests are `ModelError` (exit code 2 in the
/// CLI), every failure of a valid model is `SolveError` (exit code 1). `context` prefixes the
/// message as the CLI does (`exact periodic solution: …`).
pub fn from_pipeline(e: Error, context: &str) -> PyErr {
    match e {
        Error::Model(m) => from_model(m),
        Error::Integration(IntegrationError::BadConfig(m)) => {
            model_error(format!("{context}: invalid simulation request: {m}"), None)
        }
        other => solve_error(format!("{context}: {other}")),
    }
}
