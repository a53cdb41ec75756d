//! Mesh force laws F(δ, δ̇) along the normal line of action (MODEL.md §7). δ is measured from first
//! contact on the drive flank (positive = compression), k is the instantaneous stiffness of the
//! mesh (its mean times the time-varying factor of §6) and c its viscous damping.

use super::step::{step, step_derivative};

/// Mesh force law.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum MeshLaw {
    /// F = k δ + c δ̇ for every δ (tension allowed), the paper's ODE model.
    Linear,
    /// Single-sided: F = H(δ)(k δ + c δ̇), clamped at F ≥ 0.
    ContactLoss,
    /// Drive contact for δ > 0, free flight for −b_n ≤ δ ≤ 0, coast contact for δ < −b_n
    /// (approximated along the drive-flank normal).
    Backlash {
        /// Total normal backlash b_n [m].
        backlash_m: f64,
    },
    /// ADAMS IMPACT: F = max(0, k_I δ^e + STEP(δ, 0, 0, d_max, c_max) δ̇) for δ > 0, else 0.
    Impact {
        /// Contact stiffness k_I [N/m^e] (multiplied by the time-varying factor).
        stiffness: f64,
        /// Force exponent e.
        exponent: f64,
        /// Full damping c_max [N·s/m], reached at penetration d_max.
        max_damping_ns_per_m: f64,
        /// Penetration d_max at which damping is full [m].
        full_damping_depth_m: f64,
    },
}

/// Force and its partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshForce {
    /// F [N].
    pub force_n: f64,
    /// ∂F/∂δ [N/m].
    pub d_delta: f64,
    /// ∂F/∂δ̇ [N·s/m].
    pub d_rate: f64,
}

impl MeshLaw {
    /// True for the linear law (the matrix form applies).
    pub fn is_linear(&self) -> bool {
        matches!(self, MeshLaw::Linear)
    }

    /// Force at deflection δ [m] and rate δ̇ [m/s], with stiffness factor `kf` (1 for constant
    /// stiffness) applied to the mean stiffness `k` [N/m] (or to k_I for `Impact`) and damping `c`.
    pub fn force(&self, delta: f64, rate: f64, k: f64, c: f64, kf: f64) -> MeshForce {
        let linear = |active: bool, offset: f64| {
            if active {
                MeshForce { force_n: k * kf * (delta + offset) + c * rate, d_delta: k * kf, d_rate: c }
            } else {
                MeshForce { force_n: 0.0, d_delta: 0.0, d_rate: 0.0 }
            }
        };
        match *self {
            MeshLaw::Linear => linear(true, 0.0),
            MeshLaw::ContactLoss => {
                let f = linear(delta > 0.0, 0.0);
                if f.force_n < 0.0 {
                    MeshForce { force_n: 0.0, d_delta: 0.0, d_rate: 0.0 }
                } else {
                    f
                }
            }
            MeshLaw::Backlash { backlash_m } => {
                if delta > 0.0 {
                    linear(true, 0.0)
                } else if delta < -backlash_m {
                    linear(true, backlash_m)
                } else {
                    linear(false, 0.0)
                }
            }
            MeshLaw::Impact { stiffness, exponent, max_damping_ns_per_m, full_damping_depth_m } => {
                if delta <= 0.0 {
                    return MeshForce { force_n: 0.0, d_delta: 0.0, d_rate: 0.0 };
                }
                let kk = stiffness * kf;
                let damp = step(delta, 0.0, 0.0, full_damping_depth_m, max_damping_ns_per_m);
                let ddamp = step_derivative(delta, 0.0, 0.0, full_damping_depth_m, max_damping_ns_per_m);
                let f = kk * delta.powf(exponent) + damp * rate;
                if f <= 0.0 {
                    MeshForce { force_n: 0.0, d_delta: 0.0, d_rate: 0.0 }
                } else {
                    MeshForce {
                        force_n: f,
                        d_delta: kk * exponent * delta.powf(exponent - 1.0) + ddamp * rate,
                        d_rate: damp,
                    }
                }
            }
        }
    }
}
