//! Contact force laws of one slice contact and their calibration (CONTACT.md §5).
//!
//! A slice contact of weight w and normal penetration δ_n > 0 carries F_c = w φ(δ_n, δ̇_n), with
//!
//! * `Linear` (unilateral): φ = max(0, k_s δ_n + c_s δ̇_n), k_s = k̄/(n_s ε_α), c_s = c̄/(n_s ε_α);
//! * `Impact` (ADAMS IMPACT): φ = max(0, k_sI δ_n^e + STEP(δ_n, 0, 0, d_max, 1) c_smax δ̇_n),
//!   k_sI = k_I/(n_s ε_α), c_smax = c_max/(n_s ε_α),
//!
//! and F_c = 0 for δ_n ≤ 0. ε_α is the flank's transverse contact ratio measured from the geometry.
//! Over a mesh cycle the mean of Σw is n_s ε_α, so the mean mesh stiffness is k̄ (or k_I) and the
//! instantaneous one k̄ L(τ)/L̄ (MODEL.md §6.4). The coast flank uses the stage's k̄, c̄ (or k_I,
//! c_max) with its own ε_α (C5). The paper's ADAMS values are read in SI at mesh level (C7):
//! k_I in N/m^1.5 for the whole mesh at the mean contact-line length, shared by the slices by
//! their line length. With e = 1 and k_I = k̄, `Impact` reduces to the linear calibration.
//! The evaluation reuses the lumped model's laws ([`MeshLaw::ContactLoss`], [`MeshLaw::Impact`]).

use crate::mesh::{MeshForce, MeshLaw};

/// The law of one slice contact per unit weight.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum ContactLaw {
    /// Unilateral linear spring–damper.
    Linear {
        /// Slice stiffness k_s [N/m].
        stiffness_n_per_m: f64,
        /// Slice damping c_s [N·s/m].
        damping_ns_per_m: f64,
    },
    /// ADAMS IMPACT.
    Impact {
        /// Slice stiffness k_sI [N/m^e].
        stiffness: f64,
        /// Force exponent e.
        exponent: f64,
        /// Slice full damping c_smax [N·s/m].
        max_damping_ns_per_m: f64,
        /// Penetration d_max at full damping [m].
        full_damping_depth_m: f64,
    },
}

impl ContactLaw {
    /// The slice law of a stage with mesh law `law`, mean stiffness k̄ and damping c̄, for
    /// `slices` slices and a flank contact ratio ε_α: `Impact` stays IMPACT, every other law
    /// becomes the unilateral linear calibration.
    pub fn calibrated(
        law: &MeshLaw,
        stiffness: f64,
        damping: f64,
        slices: usize,
        contact_ratio: f64,
    ) -> Self {
        let share = 1.0 / (slices as f64 * contact_ratio);
        match *law {
            MeshLaw::Impact { stiffness, exponent, max_damping_ns_per_m, full_damping_depth_m } => {
                ContactLaw::Impact {
                    stiffness: stiffness * share,
                    exponent,
                    max_damping_ns_per_m: max_damping_ns_per_m * share,
                    full_damping_depth_m,
                }
            }
            _ => {
                ContactLaw::Linear { stiffness_n_per_m: stiffness * share, damping_ns_per_m: damping * share }
            }
        }
    }

    fn mesh_law(&self) -> MeshLaw {
        match *self {
            ContactLaw::Linear { .. } => MeshLaw::ContactLoss,
            ContactLaw::Impact { stiffness, exponent, max_damping_ns_per_m, full_damping_depth_m } => {
                MeshLaw::Impact { stiffness, exponent, max_damping_ns_per_m, full_damping_depth_m }
            }
        }
    }

    /// φ(δ_n, δ̇_n) [N] and its partial derivatives, per unit weight.
    pub fn force(&self, gap_n_m: f64, rate_m_per_s: f64) -> MeshForce {
        match *self {
            ContactLaw::Linear { stiffness_n_per_m: k, damping_ns_per_m: c } => {
                self.mesh_law().force(gap_n_m, rate_m_per_s, k, c, 1.0)
            }
            ContactLaw::Impact { .. } => self.mesh_law().force(gap_n_m, rate_m_per_s, 0.0, 0.0, 1.0),
        }
    }

    /// Elastic energy per unit weight at penetration δ_n > 0, k δ^{e+1}/(e+1) [J].
    pub fn energy_j(&self, gap_n_m: f64) -> f64 {
        if gap_n_m <= 0.0 {
            return 0.0;
        }
        match *self {
            ContactLaw::Linear { stiffness_n_per_m: k, .. } => 0.5 * k * gap_n_m * gap_n_m,
            ContactLaw::Impact { stiffness, exponent, .. } => {
                stiffness * gap_n_m.powf(exponent + 1.0) / (exponent + 1.0)
            }
        }
    }

    /// A stiffness floor for the quasi-static Newton matrix [N/m per unit weight]: the linear
    /// stiffness, or the IMPACT tangent at d_max (its tangent vanishes at first touch).
    pub fn tangent_floor(&self) -> f64 {
        match *self {
            ContactLaw::Linear { stiffness_n_per_m, .. } => stiffness_n_per_m,
            ContactLaw::Impact { stiffness, exponent, full_damping_depth_m, .. } => {
                stiffness * exponent * full_damping_depth_m.powf(exponent - 1.0)
            }
        }
    }

    /// True for the IMPACT law.
    pub fn is_impact(&self) -> bool {
        matches!(self, ContactLaw::Impact { .. })
    }
}
