//! The tooth-contact multibody model: the in-house "virtual prototype" that verifies the lumped
//! model (CONTACT.md; every symbol of MODEL.md keeps its meaning).
//!
//! It is independent of the lumped model in mechanism. It keeps the same rigid bodies, but with
//! the **total** rotation angle θ_b of each body (§1.2); gives every tooth both real flanks, exact
//! involutes of the drive and coast base circles placed by the tooth thickness and the thinning
//! Δs (backlash, §2); moves the tooth sets with the eccentricities (turning with the body) and the
//! installation offsets (fixed) as geometric offsets of their centres (§1.3); recomputes the line
//! of action from the current centres at every evaluation (§3.2); cuts the face into n_s
//! transverse slices in which each facing tooth pair on each flank is a contact with a
//! closed-form signed gap (§3.3); weights a slice contact by the part of its contact line on the
//! active flanks (§4.2); applies a unilateral linear or ADAMS-IMPACT law per contact (§5); and
//! integrates the Newton–Euler equations in the fixed frame with HHT-α (§6). Time-varying mesh
//! stiffness, contact ratio, backlash, coast contact and the axial forces are therefore outputs of
//! the geometry. Shared with the lumped model are only the parameters, the definitions of the
//! outputs (mesh forces, load-sharing coefficients of MODEL.md §9) and generic code: the HHT-α
//! integrator, observers, statistics, errors, the STEP function and the load-sharing analysis.
//!
//! Conventions: SI units; angles CCW about +z; coordinates (θ, x, y, z) per body in the lumped
//! body order (ring, sun, small stars, large stars); mesh flanks indexed 2m (drive) and 2m + 1
//! (coast) for the lumped mesh m. Assumptions C1–C8 of CONTACT.md §11 apply: rigid bodies with the
//! mass centre on the axis, involutes from the root to the tip without relief (C2), helix signs
//! (C3), equal thinning (C4), the stage's stiffness on the coast flank (C5), one face per mesh
//! centred at z = 0 (C6), ADAMS stiffness in SI at mesh level (C7). The motion driver is the stiff
//! spring–damper (a2) of §1.5; the constraint variant (a1) is not provided.
//!
//! ```
//! use epicyclic::contact::{ContactModel, ContactRun};
//! let train = epicyclic::model::preset("paper").unwrap().validate().unwrap();
//! let model = ContactModel::new(&train).unwrap();
//! let run = ContactRun::quasi_static(&model, &[0.0, 1e-3]).unwrap();
//! let f = run.samples[0].meshes[0].drive_force_n;
//! assert!(f > 3e5 && f < 7e5);
//! ```

mod compare;
mod dynamics;
mod evaluate;
mod geometry;
mod law;
mod line;
mod model;
mod outputs;
mod slice;
mod statics;

pub use compare::{refine_extremes, LumpedQuasiStatic};
pub use dynamics::{
    contact_sim_config, initial_state, simulate, simulate_from, simulate_from_with, ContactRun,
};
pub use evaluate::{BodyPose, ContactEvaluator, FlankState};
pub use geometry::{FlankSide, ToothSet, CCW, CW};
pub use law::ContactLaw;
pub use line::{FlankPair, LineOfAction};
pub use model::{ContactBody, ContactModel, MeshFlank, Spring};
pub use outputs::{load_sharing, ContactRecorder, ContactSample, MeshOutput};
pub use slice::{slice_weight, Candidate, SliceGap};
pub use statics::QuasiStatic;

use crate::analysis::AnalysisError;
use crate::assembly::AssemblyError;
use crate::model::human_number;
use crate::solve::IntegrationError;

/// Errors of the contact model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// The lumped layout of the train could not be assembled.
    #[error(transparent)]
    Assembly(#[from] AssemblyError),
    /// The geometry of a mesh flank is impossible.
    #[error("{mesh}: {detail}")]
    Geometry {
        /// Which mesh flank.
        mesh: String,
        /// What is wrong.
        detail: String,
    },
    /// The quasi-static Newton iteration did not converge.
    #[error("the quasi-static contact solution did not converge at t = {t_s:.6e} s after {iterations} iterations (last update {step_m:.3e} m)")]
    StaticDiverged {
        /// Time [s].
        t_s: f64,
        /// Iterations done.
        iterations: u32,
        /// Size of the last update [m].
        step_m: f64,
    },
    /// The quasi-static Newton update is far larger than the iteration can travel: the
    /// equilibrium lies where no spring holds the bodies (a spring too soft for the load, or a
    /// load too large), far outside the tooth geometry.
    #[error("the quasi-static contact equilibrium at t = {} s lies about {} m from the nominal state (Newton's last update), beyond the {} m the contact iteration can travel: the train is too soft for its load (the softest spring is {softest}; the largest applied torque {} N·m)", human_number(*t_s), approx(*distance_m), human_number(*travel_m), human_number(*torque_nm))]
    FarEquilibrium {
        /// Time [s].
        t_s: f64,
        /// Size of the last (full) Newton update [m].
        distance_m: f64,
        /// The longest distance the limited iteration travels [m].
        travel_m: f64,
        /// The softest structural spring, with its field and value.
        softest: String,
        /// The largest applied torque at full load [N·m].
        torque_nm: f64,
    },
    /// The quasi-static Newton matrix is singular: some chain has lost all contact.
    #[error("the quasi-static contact stiffness is singular at t = {t_s:.6e} s: a chain of bodies has lost all contact (the tooth errors or the loads carry a body off its meshes, where no spring holds it)")]
    StaticSingular {
        /// Time [s].
        t_s: f64,
    },
    /// Time integration failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// Load sharing is undefined.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// An output is not finite (the first one named): finite inputs whose scales overflow.
    #[error("non-finite result: {0}")]
    NonFinite(String),
    /// The request cannot be served by the contact model.
    #[error("{0}")]
    Unsupported(String),
}

/// A derived length to three significant digits: `4.73e1` reads `47.3`.
fn approx(v: f64) -> String {
    human_number(format!("{v:.2e}").parse().unwrap_or(v))
}

#[cfg(test)]
mod tests;
