//! Pin-load sharing (PLANETARY.md §7.1): `LSC^pin_n(t) = N F^t_n(t) / Σ_j F^t_j(t)`, with `F^t_n`
//! the tangential force of planet n's bearing on its carrier pin (F = k δ + c δ̇ of the
//! tangential bearing element, summed over the steps of a compound planet), and the set value
//! `max_n max_t LSC^pin_n` over the samples. It is the load a pin, a planet bearing and the
//! carrier plate see; for torsionally free simple planets with equal pressure angles it equals the
//! mesh groups' LSC (§7.1, group equality).

use super::AnalysisError;
use crate::assembly::{tangential_bearing_name, BodyRole, System};
use crate::solve::PeriodicSolution;

/// Pin-load sharing of one planet set over the sampled steady state.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PinLoadSharing {
    /// Planet set (1-based, as in the file's order).
    pub set: usize,
    /// Set value max_n max_t LSC^pin_n over the samples (not refined between samples).
    pub lsc: f64,
    /// max_t LSC^pin_n per planet.
    pub planet_max: Vec<f64>,
    /// min_t LSC^pin_n per planet.
    pub planet_min: Vec<f64>,
    /// Mean tangential pin force per planet over the samples [N], positive in the sense of the
    /// set's total pin force (so a planet carrying load in the same sense as the others is > 0).
    pub mean_force_n: Vec<f64>,
}

/// The tangential bearing elements of each planet of each set: `out[set][planet]` lists element
/// indices (one per step that has a tangential bearing).
fn bearing_elements(system: &System) -> Vec<Vec<Vec<usize>>> {
    let mut out: Vec<Vec<Vec<usize>>> = Vec::new();
    for body in &system.bodies {
        let BodyRole::Planet { set, planet, .. } = body.role else { continue };
        let name = tangential_bearing_name(&body.name);
        let Some(e) = system.elements.iter().position(|e| e.name == name) else { continue };
        if out.len() <= set {
            out.resize(set + 1, Vec::new());
        }
        if out[set].len() <= planet {
            out[set].resize(planet + 1, Vec::new());
        }
        out[set][planet].push(e);
    }
    out
}

/// The tangential bearing elements of every planet of every set, flattened (the elements a
/// solver must observe for [`pin_load_sharing_from`]).
pub fn tangential_bearing_elements(system: &System) -> Vec<usize> {
    bearing_elements(system).into_iter().flatten().flatten().collect()
}

/// Pin-load sharing of every planet set of `system` from the periodic `solution` at `times_s`.
/// A set without tangential bearing stiffness (rigid pins are not modelled as elements) is
/// skipped; a set whose total pin force vanishes at a sample is an error (the ratio is undefined).
pub fn pin_load_sharing(
    system: &System,
    solution: &PeriodicSolution,
    times_s: &[f64],
) -> Result<Vec<PinLoadSharing>, AnalysisError> {
    let n = system.dof_count();
    let (mut q, mut v) = (vec![0.0; n], vec![0.0; n]);
    let mut at = usize::MAX;
    pin_load_sharing_from(system, times_s, |k, e| {
        if k != at {
            solution.state_into(times_s[k], &mut q, &mut v);
            at = k;
        }
        let el = &system.elements[e];
        el.stiffness_n_per_m * el.g.dot(&q) + el.damping_ns_per_m * el.g.dot(&v)
    })
}

/// Pin-load sharing from the force `element_force(k, e)` [N] of structural element `e` at sample
/// k (time `times_s[k]`), for any solution that can give it (the exact periodic one, the
/// time-varying shooting one); the rules of [`pin_load_sharing`].
pub fn pin_load_sharing_from(
    system: &System,
    times_s: &[f64],
    mut element_force: impl FnMut(usize, usize) -> f64,
) -> Result<Vec<PinLoadSharing>, AnalysisError> {
    let sets = bearing_elements(system);
    let mut out = Vec::new();
    for (s, planets) in sets.iter().enumerate() {
        if planets.is_empty() || planets.iter().any(Vec::is_empty) {
            continue;
        }
        let count = planets.len();
        let (mut max, mut min, mut sum) = (vec![f64::MIN; count], vec![f64::MAX; count], vec![0.0; count]);
        let mut forces = Vec::with_capacity(count);
        for (k, &t) in times_s.iter().enumerate() {
            forces.clear();
            forces.extend(planets.iter().map(|els| els.iter().map(|&e| element_force(k, e)).sum::<f64>()));
            let total: f64 = forces.iter().sum();
            if total == 0.0 || !total.is_finite() {
                return Err(AnalysisError::UndefinedLsc {
                    stage: format!("the pins of planet set {}", s + 1),
                    t_s: t,
                    total_n: total,
                });
            }
            for (i, f) in forces.iter().enumerate() {
                let lsc = count as f64 * f / total;
                max[i] = max[i].max(lsc);
                min[i] = min[i].min(lsc);
                sum[i] += f;
            }
        }
        let samples = times_s.len().max(1) as f64;
        out.push(PinLoadSharing {
            set: s + 1,
            lsc: max.iter().copied().fold(f64::MIN, f64::max),
            planet_max: max,
            planet_min: min,
            mean_force_n: {
                let sense = sum.iter().sum::<f64>().signum();
                sum.iter().map(|f| sense * f / samples).collect()
            },
        });
    }
    Ok(out)
}
