//! Input speed and torque histories (MODEL.md §1.2, §7.4): constant, or a STEP ramp from zero.
//!
//! With the ramp Ω_I(t) = Ω* STEP(t, 0, 0, t_r, 1) the nominal angle has the closed form
//! Θ_I = Ω* t_r [(t/t_r)³ − ½ (t/t_r)⁴] for t ≤ t_r and Ω* (t − t_r/2) after.

use crate::mesh::step;

/// How the input member is driven.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Drive {
    /// Steady input speed Ω* [rad/s].
    pub speed_rad_per_s: f64,
    /// Speed ramp duration t_r [s] (None = constant speed from t = 0).
    pub speed_ramp_s: Option<f64>,
    /// Torque ramp duration [s] (None = constant loads).
    pub torque_ramp_s: Option<f64>,
}

impl Drive {
    /// Nominal input angle Θ_I(t) [rad].
    pub fn input_angle_rad(&self, t: f64) -> f64 {
        let w = self.speed_rad_per_s;
        match self.speed_ramp_s {
            None => w * t,
            Some(_) if t <= 0.0 => 0.0,
            Some(tr) if t < tr => {
                let x = t / tr;
                w * tr * (x.powi(3) - 0.5 * x.powi(4))
            }
            Some(tr) => w * (t - 0.5 * tr),
        }
    }

    /// Nominal input speed Ω_I(t) [rad/s].
    pub fn input_speed_rad_per_s(&self, t: f64) -> f64 {
        match self.speed_ramp_s {
            None => self.speed_rad_per_s,
            Some(tr) => step(t, 0.0, 0.0, tr, self.speed_rad_per_s),
        }
    }

    /// Factor on the applied torques at time t (STEP from 0 to 1 over the ramp).
    pub fn torque_factor(&self, t: f64) -> f64 {
        match self.torque_ramp_s {
            None => 1.0,
            Some(tr) => step(t, 0.0, 0.0, tr, 1.0),
        }
    }

    /// True when neither speed nor torque ramps.
    pub fn is_steady(&self) -> bool {
        self.speed_ramp_s.is_none() && self.torque_ramp_s.is_none()
    }
}
