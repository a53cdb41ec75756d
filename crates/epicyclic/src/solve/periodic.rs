//! Exact periodic steady state of the linear constant-stiffness model (§8.2).
//!
//! The forcing is a constant plus one sinusoid per rotating frame r at the signed frequency
//! ω_r = Ω_r. With e_m = Im(P_m e^{iω t}) the harmonic forcing is
//! `F̂ = −Σ_m (k_m + iω c_m) P_m g_m`, the response solves `(K − ω² M + iω C) q̂ = F̂` and
//! `q(t) = q₀ + Σ_r Im(q̂_r e^{iω_r t})`. Superposition is exact. The complex system is solved
//! as the equivalent real system of twice the size.

use super::{SolveError, StaticSolution};
use crate::assembly::System;
use crate::math::{Lu, Matrix};

/// The response to one rotating frame's excitation: phasors of displacements and mesh forces.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HarmonicResponse {
    /// Rotor index.
    pub rotor: usize,
    /// Signed angular frequency ω [rad/s].
    pub omega_rad_per_s: f64,
    /// Real parts of q̂ [m].
    pub displacement_re: Vec<f64>,
    /// Imaginary parts of q̂ [m].
    pub displacement_im: Vec<f64>,
    /// Real parts of the mesh-force phasors F̂_m [N].
    pub force_re: Vec<f64>,
    /// Imaginary parts of the mesh-force phasors [N].
    pub force_im: Vec<f64>,
}

/// The exact periodic steady state: mean plus harmonics, evaluable at any time.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PeriodicSolution {
    /// Common period T_c [s].
    pub period_s: f64,
    /// Mean (static) part.
    pub mean: StaticSolution,
    /// One response per excited rotating frame.
    pub harmonics: Vec<HarmonicResponse>,
}

impl PeriodicSolution {
    /// Solves the steady state of `system`.
    pub fn solve(system: &System) -> Result<Self, SolveError> {
        if !system.is_linear_time_invariant() {
            return Err(SolveError::BadRequest(
                "the exact periodic solution needs linear meshes with constant stiffness at constant speed and \
                 torque; use time integration (`simulate`) for this model"
                    .into(),
            ));
        }
        let mean = StaticSolution::solve(system)?;
        let mut harmonics = Vec::new();
        for r in 0..system.rotors.len() {
            if system.meshes.iter().any(|m| m.error.harmonics.iter().any(|h| h.rotor == r)) {
                harmonics.push(harmonic(system, r)?);
            }
        }
        Ok(Self { period_s: super::common_period_s(system), mean, harmonics })
    }

    /// Mesh forces F_m(t) [N] into `out`.
    pub fn mesh_forces_into(&self, t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.mean.mesh_forces_n);
        for h in &self.harmonics {
            let (s, c) = (h.omega_rad_per_s * t).sin_cos();
            for (m, o) in out.iter_mut().enumerate() {
                *o += h.force_re[m] * s + h.force_im[m] * c;
            }
        }
    }

    /// Displacements q(t) [m] and velocities q̇(t) [m/s] into `q` and `v`.
    pub fn state_into(&self, t: f64, q: &mut [f64], v: &mut [f64]) {
        q.copy_from_slice(&self.mean.displacements);
        v.iter_mut().for_each(|x| *x = 0.0);
        for h in &self.harmonics {
            let w = h.omega_rad_per_s;
            let (s, c) = (w * t).sin_cos();
            for i in 0..q.len() {
                let (re, im) = (h.displacement_re[i], h.displacement_im[i]);
                q[i] += re * s + im * c;
                v[i] += w * (re * c - im * s);
            }
        }
    }

    /// Uniform samples over `periods` common periods, `samples_per_period` per period, without
    /// the end point (so sample means over whole periods are exact): times [s] and mesh forces
    /// (row per sample).
    pub fn sample_mesh_forces(&self, periods: usize, samples_per_period: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
        let count = periods.max(1) * samples_per_period.max(1);
        let dt = self.period_s * periods.max(1) as f64 / count as f64;
        let m = self.mean.mesh_forces_n.len();
        let times: Vec<f64> = (0..count).map(|k| k as f64 * dt).collect();
        let forces = times
            .iter()
            .map(|&t| {
                let mut f = vec![0.0; m];
                self.mesh_forces_into(t, &mut f);
                f
            })
            .collect();
        (times, forces)
    }
}

fn harmonic(system: &System, rotor: usize) -> Result<HarmonicResponse, SolveError> {
    let n = system.dof_count();
    let w = system.rotor_steady_speed_rad_per_s(rotor);
    // Phasor of each mesh error for this rotor.
    let phasors: Vec<(f64, f64)> = system
        .meshes
        .iter()
        .map(|m| {
            m.error
                .harmonics
                .iter()
                .filter(|h| h.rotor == rotor)
                .fold((0.0, 0.0), |a, h| (a.0 + h.re, a.1 + h.im))
        })
        .collect();
    // F̂ = −Σ (k + iωc) P g
    let mut rhs = vec![0.0; 2 * n];
    for (mesh, &(pr, pi)) in system.meshes.iter().zip(&phasors) {
        let (k, c) = (mesh.stiffness_n_per_m, mesh.damping_ns_per_m * w);
        let (fr, fi) = (-(k * pr - c * pi), -(k * pi + c * pr));
        let (re, im) = rhs.split_at_mut(n);
        mesh.g.axpy(fr, re);
        mesh.g.axpy(fi, im);
    }
    // [[A, −ωC], [ωC, A]] [q_re; q_im] = [F_re; F_im], A = K − ω² M
    let mut a = Matrix::zeros(2 * n, 2 * n);
    for j in 0..n {
        for i in 0..n {
            let kij = system.stiffness.get(i, j) - if i == j { w * w * system.mass[i] } else { 0.0 };
            let cij = w * system.damping.get(i, j);
            a.set(i, j, kij);
            a.set(i + n, j + n, kij);
            a.set(i, j + n, -cij);
            a.set(i + n, j, cij);
        }
    }
    let lu = Lu::new(&a).ok_or_else(|| SolveError::Singular {
        what: "dynamic stiffness".into(),
        detail: format!(" at ω = {w} rad/s (resonance of an undamped mode)"),
    })?;
    lu.solve_in_place(&mut rhs);
    let (q_re, q_im) = rhs.split_at(n);
    let mut force_re = Vec::with_capacity(phasors.len());
    let mut force_im = Vec::with_capacity(phasors.len());
    for (mesh, &(pr, pi)) in system.meshes.iter().zip(&phasors) {
        let (dr, di) = (mesh.g.dot(q_re) + pr, mesh.g.dot(q_im) + pi);
        let (k, c) = (mesh.stiffness_n_per_m, mesh.damping_ns_per_m * w);
        force_re.push(k * dr - c * di);
        force_im.push(k * di + c * dr);
    }
    Ok(HarmonicResponse {
        rotor,
        omega_rad_per_s: w,
        displacement_re: q_re.to_vec(),
        displacement_im: q_im.to_vec(),
        force_re,
        force_im,
    })
}
