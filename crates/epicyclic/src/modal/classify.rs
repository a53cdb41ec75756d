//! Frequency groups, group-invariant energy shares and the mode classes (O7).
//!
//! For a group g of M-orthonormal modes, `P_i = Σ_{r∈g} m_i φ_ir²` is the diagonal of the
//! M-weighted projector onto the group's eigenspace, and `E_e = Σ_{r∈g} k_e (g_eᵀ φ_r)²` is a
//! trace over it; both are unchanged by any orthogonal rotation of the basis inside the group.

use super::{EnergyShares, ModeClass, MotionShares, UndampedModes};
use crate::assembly::{ElementKind, SparseVector, System};
use std::ops::Range;

/// Splits ascending frequencies into groups: a mode joins the current group while
/// |ω − ω_first| ≤ `rel_tol` · ω (compared with the group's first member, so groups do not drift).
pub fn group_by_frequency(omega: &[f64], rel_tol: f64) -> Vec<Range<usize>> {
    let mut groups = Vec::new();
    let mut start = 0;
    for r in 1..=omega.len() {
        let closes = r == omega.len() || (omega[r] - omega[start]).abs() > rel_tol * omega[r].abs();
        if closes {
            groups.push(start..r);
            start = r;
        }
    }
    groups
}

/// Kinetic-energy shares of the group `range`, averaged over its modes.
pub(super) fn motion_shares(system: &System, modes: &UndampedModes, range: Range<usize>) -> MotionShares {
    let mut out = MotionShares::default();
    let count = range.len() as f64;
    for body in &system.bodies {
        let central = body.role.is_central();
        for (local, i) in body.dofs.iter().enumerate().filter_map(|(l, d)| d.map(|i| (l, i))) {
            let p: f64 =
                range.clone().map(|r| system.mass[i] * modes.entry(i, r).powi(2)).sum::<f64>() / count;
            match (central, local) {
                (false, _) => out.stars += p,
                (true, 1 | 2) => out.central_translational += p,
                (true, _) => out.central_rotational_axial += p,
            }
        }
    }
    out
}

/// Strain-energy shares of the group `range`: Σ_r k_e (g_eᵀφ_r)² per element type, divided by
/// the total Σ_r φ_rᵀ K φ_r (= Σ ω_r²; dividing by the computed total keeps the shares summing to
/// one even for the lowest modes, whose ω² carries an absolute round-off of about ε ω_max²).
pub(super) fn energy_shares(system: &System, modes: &UndampedModes, range: Range<usize>) -> EnergyShares {
    let strain = |g: &SparseVector, k: f64| -> f64 {
        range
            .clone()
            .map(|r| k * g.entries.iter().map(|&(i, c)| c * modes.entry(i, r)).sum::<f64>().powi(2))
            .sum()
    };
    let mut out = EnergyShares { mesh_by_stage: vec![0.0; system.stages.len()], ..EnergyShares::default() };
    for e in &system.elements {
        let v = strain(&e.g, e.stiffness_n_per_m);
        match e.kind {
            ElementKind::Support | ElementKind::Bearing => out.supports += v,
            ElementKind::Coupling => out.couplings += v,
            ElementKind::Shaft => out.shafts += v,
        }
    }
    for m in &system.meshes {
        let v = strain(&m.g, m.stiffness_n_per_m);
        out.meshes += v;
        if let Some(s) = out.mesh_by_stage.get_mut(m.stage) {
            *s += v;
        }
    }
    let total = (out.meshes + out.supports + out.couplings + out.shafts).max(f64::MIN_POSITIVE);
    for v in [&mut out.meshes, &mut out.supports, &mut out.couplings, &mut out.shafts]
        .into_iter()
        .chain(out.mesh_by_stage.iter_mut())
    {
        *v /= total;
    }
    out
}

/// Class of a mode group from its shares; a share ≤ `tol` counts as zero.
///
/// Central members still (both central shares zero): [`ModeClass::StarOnly`] when meshes,
/// couplings and shafts store no energy, else [`ModeClass::Planet`]. Otherwise
/// [`ModeClass::RotationalAxial`] when the central x, y share is zero, [`ModeClass::Translational`]
/// when the central u, z share is zero, and [`ModeClass::Mixed`] when both are present.
pub fn classify(motion: &MotionShares, energy: &EnergyShares, tol: f64) -> ModeClass {
    let no_axial_torsion = motion.central_rotational_axial <= tol;
    let no_translation = motion.central_translational <= tol;
    match (no_axial_torsion, no_translation) {
        (true, true) if energy.meshes + energy.couplings + energy.shafts <= tol => ModeClass::StarOnly,
        (true, true) => ModeClass::Planet,
        (false, true) => ModeClass::RotationalAxial,
        (true, false) => ModeClass::Translational,
        (false, false) => ModeClass::Mixed,
    }
}
