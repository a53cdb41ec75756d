//! Undamped modes `K φ = ω² M φ` by the symmetric reduction `K̃ = M^{-1/2} K M^{-1/2}` (§8.4).

use super::ModalError;
use crate::assembly::System;
use crate::math::{symmetric_eigen, Matrix};

/// Undamped natural frequencies and mass-normalised mode shapes.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct UndampedModes {
    /// Natural frequencies ω_r [rad/s], ascending.
    pub natural_frequencies_rad_per_s: Vec<f64>,
    /// Mode shapes φ_r as the columns of Φ, with Φᵀ M Φ = I [kg^-1/2].
    pub shapes: Matrix,
}

impl UndampedModes {
    /// Number of modes (= number of DOFs).
    pub fn len(&self) -> usize {
        self.natural_frequencies_rad_per_s.len()
    }

    /// True when there are no modes.
    pub fn is_empty(&self) -> bool {
        self.natural_frequencies_rad_per_s.is_empty()
    }

    /// Entry i of shape r.
    pub fn entry(&self, i: usize, r: usize) -> f64 {
        self.shapes.get(i, r)
    }

    /// Shape r as a vector in DOF order.
    pub fn shape(&self, r: usize) -> Vec<f64> {
        (0..self.shapes.rows()).map(|i| self.shapes.get(i, r)).collect()
    }
}

/// Solves `K φ = ω² M φ` for the assembled system: ω ascending, Φ mass-normalised, each shape
/// signed so that its largest-magnitude entry is positive (deterministic output).
pub fn undamped_modes(system: &System) -> Result<UndampedModes, ModalError> {
    let inv_sqrt_m = inverse_sqrt_masses(system)?;
    let n = inv_sqrt_m.len();
    let k = &system.stiffness;
    let mut reduced = Matrix::zeros(n, n);
    for j in 0..n {
        for i in 0..n {
            reduced.set(i, j, inv_sqrt_m[i] * k.get(i, j) * inv_sqrt_m[j]);
        }
    }
    let (lambda, psi) = symmetric_eigen(&reduced)
        .ok_or_else(|| super::eigen_failure(system, &reduced, "mass-normalised stiffness", "undamped"))?;
    if let Some(&bad) = lambda.iter().find(|l| !(**l > 0.0 && l.is_finite())) {
        let d = crate::diagnose::mass_scaled_diagnosis(system, (&lambda, &psi), 0, 0.0);
        return Err(ModalError::NotPositiveDefinite { eigenvalue: bad, diagnosis: d.message });
    }
    let mut shapes = Matrix::zeros(n, n);
    for r in 0..n {
        let column: Vec<f64> = inv_sqrt_m.iter().enumerate().map(|(i, s)| s * psi.get(i, r)).collect();
        let sign = largest_entry_sign(&column);
        for (i, v) in column.iter().enumerate() {
            shapes.set(i, r, sign * v);
        }
    }
    Ok(UndampedModes { natural_frequencies_rad_per_s: lambda.iter().map(|l| l.sqrt()).collect(), shapes })
}

/// 1/√m_i of every diagonal mass entry, refusing non-positive or non-finite masses.
fn inverse_sqrt_masses(system: &System) -> Result<Vec<f64>, ModalError> {
    system
        .mass
        .iter()
        .enumerate()
        .map(|(i, &m)| {
            if m > 0.0 && m.is_finite() {
                Ok(1.0 / m.sqrt())
            } else {
                Err(ModalError::NonPositiveMass { dof: system.dof_name(i), mass_kg: m })
            }
        })
        .collect()
}

/// +1 or −1 so that the largest-magnitude entry of `v` becomes positive (first one on ties).
fn largest_entry_sign(v: &[f64]) -> f64 {
    let best = v.iter().copied().fold(0.0_f64, |b, x| if x.abs() > b.abs() { x } else { b });
    if best < 0.0 {
        -1.0
    } else {
        1.0
    }
}
