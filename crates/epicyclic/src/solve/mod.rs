//! Solutions of the assembled linear system: static equilibrium (MODEL.md §8.1) and the exact
//! periodic steady state by superposition of harmonic solves (§8.2).

mod periodic;
mod statics;

pub use periodic::{HarmonicResponse, PeriodicSolution};
pub use statics::StaticSolution;

/// Errors of the solution layer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// A linear system could not be factorised.
    #[error("the {what} matrix is singular{detail}")]
    Singular {
        /// Which matrix.
        what: String,
        /// Extra context, e.g. the excitation frequency.
        detail: String,
    },
    /// A sampling request makes no sense.
    #[error("{0}")]
    BadRequest(String),
}

/// Greatest common divisor of two non-negative integers.
pub(crate) fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a.abs()
    } else {
        gcd(b, a % b)
    }
}

/// The common period T_c of every rotor of the system [s] (§1.1): with each speed ratio written
/// as n_k/d_k in lowest terms, the fundamental is Ω_I gcd(n_k) / lcm(d_k).
pub fn common_period_s(system: &crate::assembly::System) -> f64 {
    let mut g = 0_i64;
    let mut l = 1_i64;
    for r in &system.rotors {
        let d = gcd(r.ratio_num, r.ratio_den).max(1);
        let (num, den) = ((r.ratio_num / d).abs(), (r.ratio_den / d).abs());
        if num == 0 {
            continue;
        }
        g = gcd(g, num);
        l = l / gcd(l, den) * den;
    }
    let fundamental = system.input_speed_rad_per_s.abs() * g.max(1) as f64 / l as f64;
    std::f64::consts::TAU / fundamental
}
