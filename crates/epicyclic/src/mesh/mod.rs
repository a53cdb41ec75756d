//! Mesh physics beyond the linear spring: force laws (MODEL.md §7), time-varying mesh stiffness
//! (§6) and the ADAMS STEP function (§7.4).

mod law;
mod step;
pub mod stiffness;

pub use law::{MeshForce, MeshLaw};
pub use step::{step, step_derivative};
pub use stiffness::{
    contact_line_length_m, iso6336, potential_energy, PathStiffness, StiffnessModel, StiffnessVariation,
};
