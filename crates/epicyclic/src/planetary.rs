//! The user tier for general epicyclic trains: topology model → validated [`Topology`] →
//! [`System`] → exact periodic steady state → load sharing per mesh group (PLANETARY.md §4.3,
//! §7).

use crate::assembly::{assemble_topology, AssemblyError, System};
use crate::math::{is_positive_definite, symmetric_eigen, Matrix};
use crate::model::{Topology, TopologySpec};
use crate::run::{Error, RunOptions, SteadyState};

/// One exact periodic steady-state run of a topology model.
#[derive(Debug, Clone)]
pub struct PlanetaryRun {
    /// The validated model.
    pub topology: Topology,
    /// The assembled system (carrier-frame terms included).
    pub system: System,
    /// Steady state, samples and load sharing (one stage per mesh group).
    pub steady: SteadyState,
}

impl PlanetaryRun {
    /// Validates and runs `spec`.
    pub fn new(spec: &TopologySpec, options: RunOptions) -> Result<Self, Error> {
        Self::of(spec.validate()?, options)
    }

    /// Runs a validated topology. Response analyses need an anchored train (§4.4): K_eff must be
    /// positive definite.
    pub fn of(topology: Topology, options: RunOptions) -> Result<Self, Error> {
        let system = assemble_topology(&topology);
        check_anchored(
            &system,
            topology.planet_sets.first().map_or(0.0, |_| topology.carrier_speed_rad_per_s(0)),
        )?;
        let steady = SteadyState::of_constant_if_static(&system, options)?;
        Ok(Self { topology, system, steady })
    }
}

/// Number of zero eigenvalues of M^{-1/2} K M^{-1/2} (relative 1e-10 of the largest): rigid-body
/// modes of the structural stiffness `k`.
pub(crate) fn free_rotations(system: &System, k: &Matrix) -> usize {
    let n = system.dof_count();
    let s: Vec<f64> = system.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let mut a = Matrix::zeros(n, n);
    for j in 0..n {
        for i in 0..n {
            a.set(i, j, s[i] * k.get(i, j) * s[j]);
        }
    }
    let Some((ev, _)) = symmetric_eigen(&a) else { return n };
    let top = ev.iter().copied().fold(0.0, f64::max);
    ev.iter().filter(|&&v| v.abs() <= 1e-10 * top).count()
}

fn check_anchored(system: &System, carrier_speed: f64) -> Result<(), AssemblyError> {
    let r = free_rotations(system, &system.stiffness_at_rest());
    if r > 0 {
        let hint = format!(
            "train has {r} free rotation(s): give it as many torsional references (held members, shafts) as its mobility, or use `modes`, which reports rigid-body modes"
        );
        return Err(AssemblyError::Singular { hint });
    }
    if !is_positive_definite(&system.stiffness) {
        let hint =
            format!("centripetal softening exceeds support stiffness at Ω_c = {carrier_speed:.4} rad/s");
        return Err(AssemblyError::Singular { hint });
    }
    Ok(())
}
