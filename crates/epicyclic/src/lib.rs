//! # epicyclic
//!
//! Dynamic load sharing of star and planetary gear trains with asymmetric helical teeth.
//!
//! The data flow is one-way: a [`model::TrainSpec`] (raw, human units, mirrors the TOML file) is
//! validated into a [`model::GearTrain`] (checked physics, SI units), assembled into an
//! [`assembly::System`] (DOF map, M, C, K, mesh elements, excitation), solved ([`solve`]) and
//! analysed ([`analysis`]). The physics follows the project's MODEL.md; section numbers in the
//! docs refer to it.
//!
//! ```
//! let spec = epicyclic::model::preset("paper").unwrap();
//! let run = epicyclic::PeriodicRun::new(&spec).unwrap();
//! assert!((run.sharing.stages[0].lsc - 1.264924).abs() < 1e-6);
//! ```
#![warn(missing_docs)]

pub mod analysis;
pub mod assembly;
pub mod contact;
pub mod diagnose;
pub mod gear;
pub mod guard;
pub mod math;
pub mod mesh;
pub mod modal;
pub mod model;
pub mod planetary_summary;
pub mod solve;
pub mod study;
pub mod summary;
pub mod validity;

mod planetary;
mod run;
pub use planetary::{PlanetaryPeriodic, PlanetaryRun, PlanetarySimulationRun};
pub use run::{sim_config, sim_config_of, Error, PeriodicRun, RunOptions, SimulationRun, SteadyState};
mod run_request;
pub use run_request::{method_label, SimulationRequest};
mod run_tv;
pub use run_tv::{
    has_time_varying_mesh, PlanetaryTimeVaryingRun, TimeVaryingRun, DEFAULT_STEPS_PER_MESH_PERIOD,
};
