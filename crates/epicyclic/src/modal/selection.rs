//! The selection rule of mesh harmonics (PLANETARY.md §9.4) from the assembled system: harmonic
//! l of a mesh group's excitation (stiffness variation or pitch error) acts on the structure as
//! `v_l = Σ_n e^{2πi l τ_n} g_n`, with τ_n the mesh-cycle variable of planet n's mesh at t = 0.
//! Its content on the central members' u, z (net torque, axial force) excites rotational modes,
//! on their x, y (net radial force) translational modes; with neither it excites planet modes
//! only. The closed form for equal spacing is [`crate::gear::phasing::selection_rule`].

use crate::assembly::System;
use crate::gear::phasing::ExcitedClass;
use std::f64::consts::TAU;

/// Mesh harmonics l = 1..=this in the selection report of `epicyclic modes` and the Python
/// package's `modes()` (and the mesh lines of the Campbell diagram).
pub const REPORTED_MESH_HARMONICS: u32 = 5;

/// A cycle variable within this of a simple fraction k/d (d ≤ [`SNAP_DENOMINATOR`]) is reported
/// as that fraction: the phases of identical, equally spaced planets are exact fractions (z k / N
/// cycles) that round-off of z ψ / 2π leaves at 1e-15 off.
const SNAP_TOL: f64 = 1e-12;
/// Largest denominator a reported phase is snapped to.
const SNAP_DENOMINATOR: u32 = 64;

/// Amplitude share below which a content counts as absent: the sums cancel exactly in exact
/// arithmetic, so what is left is round-off of N unit phasors (≈ N · 1e-16).
const CONTENT_TOL: f64 = 1e-9;

/// What harmonic l of one mesh group excites.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HarmonicSelection {
    /// Mesh harmonic l (1 = the mesh frequency).
    pub harmonic: u32,
    /// The mode class it excites.
    pub class: ExcitedClass,
    /// |v_l| on central u, z relative to its largest possible value, the in-phase sum
    /// (N Σ_n |g_n|² on those DOFs)^{1/2}: 1 when every planet's mesh acts in phase there, 0
    /// when they cancel.
    pub rotational_share: f64,
    /// The same on central x, y.
    pub translational_share: f64,
}

/// The selection of one mesh group (a central gear and its planets).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GroupSelection {
    /// Group (stage) name, e.g. `sun–p`.
    pub group: String,
    /// Mesh-cycle variable τ_n of each planet's mesh at t = 0 [cycles, 0 ≤ τ < 1]. A value
    /// within 1e-12 cycles of a fraction k/d with d ≤ 64 is reported as that fraction (0, 1/2,
    /// 2/3, …), so an exact 0 prints as 0, not 1.8e-15; the shares are computed from the
    /// unrounded values.
    pub phases: Vec<f64>,
    /// Harmonics 1..=L.
    pub harmonics: Vec<HarmonicSelection>,
}

/// The selection of harmonics 1..=`harmonics` for every mesh group whose central gear has
/// teeth (lumped meshes have no mesh cycle and are left out).
pub fn mesh_harmonic_selection(system: &System, harmonics: u32) -> Vec<GroupSelection> {
    let (rot, trans) = central_dofs(system);
    system
        .stages
        .iter()
        .filter(|st| st.meshes.iter().all(|&m| system.meshes[m].variation.teeth_factor != 0.0))
        .map(|st| {
            let phases: Vec<f64> = st.meshes.iter().map(|&m| system.meshes[m].variation.tau(0.0)).collect();
            let list = (1..=harmonics)
                .map(|l| {
                    let share = |dofs: &[usize]| content(system, &st.meshes, &phases, l, dofs);
                    let (r, t) = (share(&rot), share(&trans));
                    HarmonicSelection {
                        harmonic: l,
                        class: classify(r, t),
                        rotational_share: r,
                        translational_share: t,
                    }
                })
                .collect();
            GroupSelection {
                group: st.name.clone(),
                phases: phases.into_iter().map(snap_cycle).collect(),
                harmonics: list,
            }
        })
        .collect()
}

/// τ rounded to the nearest fraction k/d (d ≤ 64) when it lies within 1e-12 cycles of it, taken
/// modulo 1 (a cycle variable of 1 − 1e-15 is 0).
pub fn snap_cycle(tau: f64) -> f64 {
    for d in 1..=SNAP_DENOMINATOR {
        let d = f64::from(d);
        let k = (tau * d).round();
        if (tau - k / d).abs() <= SNAP_TOL {
            return (k / d).rem_euclid(1.0) + 0.0;
        }
    }
    tau
}

fn classify(rotational: f64, translational: f64) -> ExcitedClass {
    match (rotational > CONTENT_TOL, translational > CONTENT_TOL) {
        (true, false) => ExcitedClass::Rotational,
        (false, true) => ExcitedClass::Translational,
        (false, false) => ExcitedClass::Planet,
        (true, true) => ExcitedClass::Mixed,
    }
}

/// Central (u, z) and (x, y) DOF indices.
fn central_dofs(system: &System) -> (Vec<usize>, Vec<usize>) {
    let (mut rot, mut trans) = (Vec::new(), Vec::new());
    for b in system.bodies.iter().filter(|b| b.role.is_central()) {
        rot.extend([b.dofs[0], b.dofs[3]].into_iter().flatten());
        trans.extend([b.dofs[1], b.dofs[2]].into_iter().flatten());
    }
    (rot, trans)
}

/// |Σ_n e^{2πilτ_n} g_n| on `dofs` over (N Σ_n |g_n|² on `dofs`)^{1/2} (≤ 1 by Cauchy–Schwarz); 0
/// when the g_n have none.
fn content(system: &System, meshes: &[usize], phases: &[f64], l: u32, dofs: &[usize]) -> f64 {
    let (mut coherent, mut incoherent) = (0.0, 0.0);
    for &d in dofs {
        let (mut re, mut im) = (0.0, 0.0);
        for (&m, &tau) in meshes.iter().zip(phases) {
            let g = system.meshes[m].g.entries.iter().find(|(i, _)| *i == d).map_or(0.0, |e| e.1);
            let (s, c) = (TAU * f64::from(l) * tau).sin_cos();
            re += c * g;
            im += s * g;
            incoherent += g * g;
        }
        coherent += re * re + im * im;
    }
    if incoherent == 0.0 {
        0.0
    } else {
        (coherent / (meshes.len() as f64 * incoherent)).sqrt()
    }
}
