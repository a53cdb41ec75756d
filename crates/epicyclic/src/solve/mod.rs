//! Solutions of the assembled system: static equilibrium (MODEL.md §8.1), the exact periodic
//! steady state by superposition of harmonic solves (§8.2), and time integration (§8.3) with
//! HHT-α and Dormand–Prince through one interface, [`simulate`], feeding [`Observer`]s.

mod dopri;
mod hht;
mod integrate;
mod model;
mod observer;
mod periodic;
mod periodic_tv;
mod statics;

pub(crate) use integrate::SampleSource;
pub use integrate::{
    simulate, simulate_with, IntegrationError, Method, RunOutcome, RunStats, SimConfig, StopReason,
    TangentUpdate,
};
pub(crate) use model::{LowRank, SecondOrder};
pub use observer::{Decimate, Flow, NullObserver, Observer, Sample, Trajectory};
pub use periodic::{HarmonicResponse, PeriodicSolution};
pub use periodic_tv::{mesh_period_s, TimeVaryingPeriodic};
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
    /// A result is not finite (the inputs are finite but too large to combine): the first named.
    #[error("non-finite result: {0}")]
    NonFinite(String),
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
    let ratios: Vec<(i64, i64)> = system.rotors.iter().map(|r| (r.ratio_num, r.ratio_den)).collect();
    std::f64::consts::TAU / (system.drive.speed_rad_per_s.abs() * fundamental_ratio(&ratios))
}

/// gcd(n_k) / lcm(d_k) of the speed ratios n_k/d_k, each reduced to lowest terms: the common
/// fundamental as a multiple of the input speed.
pub fn fundamental_ratio(ratios: &[(i64, i64)]) -> f64 {
    let mut g = 0_i64;
    let mut l = 1_i64;
    for &(n, d) in ratios {
        let c = gcd(n, d).max(1);
        let (num, den) = ((n / c).abs(), (d / c).abs());
        if num == 0 || den == 0 {
            continue;
        }
        g = gcd(g, num);
        l = l / gcd(l, den) * den;
    }
    g.max(1) as f64 / l as f64
}

/// The period of the fastest mesh of the system [s]: mesh m is clocked by rotor r_m (a speed ratio
/// n_r/d_r of the input, relative to the carrier in a planetary train) with the signed tooth count
/// z_m of its clocking gear (`StiffnessVariation::teeth_factor`), so its mesh frequency is
/// |z_m n_r / d_r| Ω_I (PLANETARY §6.3: z_h |Ω_h − Ω_c|), whatever its stiffness shape. The largest
/// ratio is chosen exactly (integer cross-multiplication) and rounded once, so
/// T = 2π / (|Ω_I| fl(|z n| / d)). `None` when no mesh has teeth (lumped meshes have no mesh
/// cycle) or the input is at rest.
pub fn fastest_mesh_period_s(system: &crate::assembly::System) -> Option<f64> {
    let fastest = system
        .meshes
        .iter()
        .filter(|m| m.variation.teeth_factor != 0.0)
        .map(|m| {
            let r = &system.rotors[m.variation.rotor];
            (
                (m.variation.teeth_factor.round() as i128 * i128::from(r.ratio_num)).abs(),
                i128::from(r.ratio_den).abs(),
            )
        })
        .filter(|&(n, d)| n != 0 && d != 0)
        .max_by(|a, b| (a.0 * b.1).cmp(&(b.0 * a.1)))?;
    let speed = system.drive.speed_rad_per_s.abs();
    (speed > 0.0).then(|| std::f64::consts::TAU / (speed * (fastest.0 as f64 / fastest.1 as f64)))
}
