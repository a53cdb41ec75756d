//! Exit codes of the `epicyclic` binary:
//!
//! | code | meaning |
//! |---|---|
//! | 0 | success (also when stdout is closed early, `epicyclic run \| head`) |
//! | 2 | the input or the model is unusable, with the field or the cause named: a bad field (its value, unit and what was expected), an unreadable file, a malformed `--set`, a request the command cannot serve (`run` on a nonlinear model), or a model whose problem cannot be solved because of its values: a mechanism or a near-singular stiffness (the bodies and the fields that would hold them), masses and stiffnesses beyond double precision (a non-finite or round-off result, the quantity named), an undamped resonance, a load that carries the bodies off their meshes or far beyond the tooth geometry, load sharing undefined (the total mesh force not positive) |
//! | 1 | an internal or numerical failure while solving a sane model: an eigen-solver or Newton iteration that does not converge, a time integration that goes unstable or whose step collapses (the message says what was being solved) |

use epicyclic::analysis::AnalysisError;
use epicyclic::assembly::AssemblyError;
use epicyclic::contact::ContactError;
use epicyclic::modal::ModalError;
use epicyclic::model::ModelError;
use epicyclic::solve::{IntegrationError, SolveError};

/// The table above, for `--help`.
pub const HELP: &str = "Exit codes: 0 success; 2 the input or the model is unusable, with the field or the cause named (a bad field or file, a malformed --set, a request the command cannot serve, a mechanism or near-singular stiffness, values beyond double precision, an undamped resonance, load sharing undefined); 1 an internal or numerical failure while solving a sane model (an eigen-solver or iteration that does not converge, an unstable integration; the message says what was being solved).";

/// The exit code for an error (the table in the module docs).
pub fn code(err: &anyhow::Error) -> i32 {
    if err.chain().any(unusable) {
        2
    } else {
        1
    }
}

/// True when `c` says the input or the model is unusable (exit 2).
fn unusable(c: &(dyn std::error::Error + 'static)) -> bool {
    c.is::<crate::input::InputError>()
        || c.is::<ModelError>()
        || c.is::<AssemblyError>()
        || c.is::<SolveError>()
        || c.is::<AnalysisError>()
        || c.downcast_ref::<ModalError>().is_some_and(modal_unusable)
        || c.downcast_ref::<ContactError>().is_some_and(contact_unusable)
        || c.downcast_ref::<IntegrationError>().is_some_and(integration_unusable)
        || c.downcast_ref::<epicyclic::Error>().is_some_and(run_unusable)
}

/// A modal error is the model's unless an eigen-solver failed on a matrix it could scale.
fn modal_unusable(e: &ModalError) -> bool {
    !matches!(e, ModalError::EigenFailed { .. })
}

/// The contact model's: everything but a Newton iteration that did not converge nearby.
fn contact_unusable(e: &ContactError) -> bool {
    match e {
        ContactError::StaticDiverged { .. } => false,
        ContactError::Integration(i) => integration_unusable(i),
        _ => true,
    }
}

/// Only an inconsistent request; instability and step collapse are numerical failures.
fn integration_unusable(e: &IntegrationError) -> bool {
    matches!(e, IntegrationError::BadConfig(_))
}

/// The pipeline's error, by its layer.
fn run_unusable(e: &epicyclic::Error) -> bool {
    match e {
        epicyclic::Error::Integration(i) => integration_unusable(i),
        // finite, validated inputs whose result overflows: the model's scales, the quantity named
        _ => true,
    }
}
