//! Exit codes of the `epicyclic` binary:
//!
//! | code | meaning |
//! |---|---|
//! | 0 | success (also when stdout is closed early, `epicyclic run \| head`) |
//! | 2 | the input or the model is unusable: a bad field (named, with its value, unit and what was expected), an unreadable file, a malformed `--set`, or a model whose matrices cannot be solved (a mechanism, a near-singular stiffness, an undamped resonance) or that the command cannot treat (`run` on a nonlinear model), with the cause named |
//! | 1 | an internal or numerical failure while solving (the message says what was being solved) |

use epicyclic::assembly::AssemblyError;
use epicyclic::model::ModelError;
use epicyclic::solve::SolveError;

/// The table above, for `--help`.
pub const HELP: &str = "Exit codes: 0 success; 2 the input or the model is unusable (the field or the cause is named); 1 an internal or numerical failure (with what was being solved).";

/// The exit code for an error (the table in the module docs).
pub fn code(err: &anyhow::Error) -> i32 {
    let unusable = err.chain().any(|c| {
        c.is::<crate::input::InputError>()
            || c.is::<ModelError>()
            || c.is::<AssemblyError>()
            || c.is::<SolveError>()
            || matches!(
                c.downcast_ref::<epicyclic::Error>(),
                Some(epicyclic::Error::Model(_) | epicyclic::Error::Assembly(_) | epicyclic::Error::Solve(_))
            )
    });
    if unusable {
        2
    } else {
        1
    }
}
