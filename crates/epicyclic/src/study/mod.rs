//! Parameter studies: a grid over any model fields, every point solved independently, in
//! parallel, one [`SweepRow`] of load-sharing results per point.
//!
//! # The grid
//!
//! An [`Axis`] is a model field, named by the same dotted path as a `PATH=VALUE` override
//! ([`TrainSpec::with_override`]), and the list of values it takes, as TOML value texts. The
//! grid is the Cartesian product of the axes in the order given: the **first axis varies
//! slowest, the last fastest**, like nested loops written in that order. A point's index is the
//! mixed-radix number of its positions on the axes,
//!
//! `index = Σ_k i_k Π_{j>k} n_j`,
//!
//! where `i_k` is the position on axis `k` and `n_j` the length of axis `j`. The spec of a point is
//! the base spec with every axis value applied as an override, in axis order.
//!
//! An axis is written `PATH=START:STOP:COUNT` (COUNT evenly spaced floats from START to STOP,
//! both ends included, see [`linspace`]) or `PATH=V1,V2,...` (a list). List items are split at
//! commas outside brackets, braces and quotes, so TOML arrays and inline tables need no escaping:
//! `errors.small_star.eccentricity_um=[6,0,0],[12,0,0]` is a list of two per-star lists, and
//! `stage1.law={kind="Backlash",backlash_um=50},{kind="Linear"}` a list of two mesh laws. Enum
//! names work unquoted (`anchor=SunAnchored,PaperCompat`). Integer fields take lists
//! (`teeth.sun=40,44`); START:STOP:COUNT always gives floats.
//!
//! # Methods and determinism
//!
//! A point is solved by the exact periodic steady state ([`crate::PeriodicRun`], linear
//! time-invariant models only) or by time integration ([`crate::SimulationRun`], HHT-α or
//! Dormand–Prince with the model's `[simulation]` settings), see [`SweepMethod`]. Every point
//! is computed from its own spec with sequential linear algebra; parallelism is only over points,
//! so a row is bitwise the same whatever the number of threads and whatever order the points
//! finish in.
//!
//! ```
//! use epicyclic::study::{Axis, Grid, Sweep};
//! use std::ops::ControlFlow;
//!
//! // MODEL.md §11 O21: the stage-1 drive pressure angle from 20° to 34° in 2° steps
//! let axis = Axis::parse("stage1.drive_pressure_angle_deg=20:34:8").unwrap();
//! let sweep = Sweep::new(epicyclic::model::preset("paper").unwrap(), Grid::new(vec![axis]).unwrap()).unwrap();
//! let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
//! let mut rows = Vec::new();
//! sweep.run(&pool, &Default::default(), |row| {
//!     rows.push(row);
//!     ControlFlow::Continue(())
//! });
//! rows.sort_by_key(|r| r.index);
//! let lsc: Vec<f64> = rows.iter().map(|r| r.stage_lsc().unwrap()[0]).collect();
//! assert!((lsc[0] - 1.3077).abs() < 5e-5 && (lsc[7] - 1.2586).abs() < 5e-5);
//! ```

mod axis;
mod grid;
pub mod monte_carlo;
mod point;
mod runner;
mod table;

pub use axis::{linspace, Axis, AxisSource, ValueKind};
pub use grid::{Grid, Sweep};
pub use point::{
    assess_document, evaluate, evaluate_document, simulation_config, simulation_config_of, SweepMethod,
    SweepRow,
};
pub use runner::RunReport;
pub use table::{format_float, Column, ColumnKind, RowLayout, STATUS_FAILED, STATUS_OK, WARNING_SEPARATOR};

use crate::model::ModelError;
#[cfg(doc)]
use crate::model::TrainSpec;

/// Errors of the study layer: a badly written axis or grid (all of them are input errors).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// An axis could not be read.
    #[error("parameter `{text}`: {reason}")]
    BadAxis {
        /// The axis as given.
        text: String,
        /// What is wrong and what was expected.
        reason: String,
    },
    /// Two axes set the same field.
    #[error("parameter `{path}` is given twice; give all its values in one axis")]
    DuplicatePath {
        /// The repeated path.
        path: String,
    },
    /// A value of an axis cannot be applied to the base model (unknown path, wrong type).
    #[error("parameter `{path}`: {source}")]
    Override {
        /// The axis path.
        path: String,
        /// Why the override failed.
        source: ModelError,
    },
    /// The product of the axis lengths overflows.
    #[error("the grid is too large: the product of the axis lengths overflows")]
    TooLarge,
    /// A point index beyond the grid.
    #[error("grid index {index} is out of range: the grid has {len} points")]
    IndexOutOfRange {
        /// The index asked for.
        index: usize,
        /// Number of points.
        len: usize,
    },
    /// [`Sweep::spec`] of a study whose base model is not a star train.
    #[error("the study's base model is in the topology form; use Sweep::document")]
    NotStar,
    /// A method name that is not `exact`, `hht` or `dopri5`.
    #[error("unknown method `{name}`; expected exact, hht or dopri5")]
    UnknownMethod {
        /// The name given.
        name: String,
    },
}
