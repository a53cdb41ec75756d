//! What a comparison with the lumped model needs (CONTACT.md §3.6, §8 CO9, §9.4): the lumped mesh
//! phases that put MODEL.md §6.4's contact-line stiffness in phase with this model, the lumped
//! frozen-time (quasi-static) mesh forces with time-varying stiffness, and the refinement of
//! sampled load-sharing extremes on a fine local grid.
//!
//! Mesh phase (§3.6; τ = 0 when a drive contact line sits at the start of the active path on the
//! leading face end, ζ = −b/2 for C3):
//! τ₁,ᵢ(0) = frac(z_I(θ_I⁰ − φᵢ)/2π + z_I(λ⁺₀,I − α_w1)/2π + (½b tan β_b1 + L₁ + s_hi,p1)/p_bt1),
//! τ₂,ᵢ(0) = frac(−z_S(θ_S⁰ − φᵢ)/2π − z_S(λ⁺₀,S + α_w2)/2π + (½b tan β_b2 + s_hi,S)/p_bt2);
//! MODEL's τ_k,i(t) = frac(z_k(Θ(t) − φᵢ)/2π + τ_k,0) then needs τ₁,₀ = frac(z_I θ_I⁰/2π + …) and
//! τ₂,₀ = frac(−z_S θ_S⁰/2π + …).

use super::model::ContactModel;
use super::ContactError;
use crate::analysis::LoadSharing;
use crate::assembly::{Evaluator, System};
use crate::gear::Flank;
use crate::math::{LuWorkspace, Matrix};
use std::f64::consts::TAU;

fn frac(x: f64) -> f64 {
    x - x.floor()
}

impl ContactModel {
    /// The lumped stage phase offsets τ₁,₀, τ₂,₀ [cycles] of this model's clocking (module docs).
    pub fn lumped_phase_offsets(&self) -> [f64; 2] {
        let mut out = [0.0; 2];
        for (stage, slot) in out.iter_mut().enumerate() {
            let f =
                self.flanks.iter().find(|f| f.pair.stage == stage && f.pair.flank == Flank::Drive).map(|f| {
                    (
                        f,
                        f.pair.line(
                            self.bodies[f.pair.body_a].nominal_axis_m,
                            self.bodies[f.pair.body_b].nominal_axis_m,
                        ),
                    )
                });
            let Some((f, Some(line))) = f else { continue };
            let p = &f.pair;
            let lead = 0.5 * f.face_width_m * p.sin_base_helix / p.cos_base_helix;
            *slot = if stage == 0 {
                let ring = &self.bodies[0];
                let z = f64::from(ring.teeth.teeth);
                let l0 = ring.teeth.sides[p.side_a].base_point_rad;
                let s_hi = p.teeth_b.sides[p.side_b].roll_range_m.1;
                frac(
                    z * (ring.assembly_angle_rad + l0 - line.working_angle_rad) / TAU
                        + (lead + line.length_m + s_hi) / p.base_pitch_m,
                )
            } else {
                let sun = &self.bodies[1];
                let z = f64::from(sun.teeth.teeth);
                let l0 = sun.teeth.sides[p.side_b].base_point_rad;
                let s_hi = p.teeth_b.sides[p.side_b].roll_range_m.1;
                frac(
                    -z * (sun.assembly_angle_rad + l0 + line.working_angle_rad) / TAU
                        + (lead + s_hi) / p.base_pitch_m,
                )
            };
        }
        out
    }
}

/// Frozen-time mesh forces of a lumped `system` with a linear law and any stiffness model at
/// time t: K(t) q = F0(t) − Σ (k_m(t) e_m + c_m ė_m) g_m, F_m = k_m(t)(g_mᵀq + e_m) + c_m ė_m
/// (inertia and the vibration rates neglected, the quasi-static regime of MODEL.md §0).
pub struct LumpedQuasiStatic<'a> {
    ev: Evaluator<'a>,
    k: Matrix,
    lu: LuWorkspace,
    q: Vec<f64>,
}

impl<'a> LumpedQuasiStatic<'a> {
    /// A solver for `system`; its mesh laws must be linear.
    pub fn new(system: &'a System) -> Result<Self, ContactError> {
        if !system.meshes.iter().all(|m| m.law.is_linear()) {
            return Err(ContactError::Unsupported(
                "the lumped quasi-static forces need the linear mesh law".into(),
            ));
        }
        let n = system.dof_count();
        Ok(Self {
            ev: Evaluator::new(system),
            k: Matrix::zeros(n, n),
            lu: LuWorkspace::new(n),
            q: vec![0.0; n],
        })
    }

    /// Mesh forces at time t into `out` [N].
    pub fn forces_into(&mut self, t: f64, out: &mut [f64]) -> Result<(), ContactError> {
        let system = self.ev.system();
        self.ev.set_time(t);
        self.k.copy_from(&system.stiffness_structural);
        self.ev.loads(&mut self.q);
        for (m, mesh) in system.meshes.iter().enumerate() {
            let k = mesh.stiffness_n_per_m * self.ev.stiffness_factor(m);
            let (e, de) = self.ev.mesh_error(m);
            mesh.g.add_outer(k, &mut self.k);
            mesh.g.axpy(-(k * e + mesh.damping_ns_per_m * de), &mut self.q);
        }
        if !self.lu.factor(&self.k) {
            return Err(ContactError::StaticSingular { t_s: t });
        }
        self.lu.solve_in_place(&mut self.q);
        for (m, (mesh, o)) in system.meshes.iter().zip(out.iter_mut()).enumerate() {
            let k = mesh.stiffness_n_per_m * self.ev.stiffness_factor(m);
            let (e, de) = self.ev.mesh_error(m);
            *o = k * (mesh.g.dot(&self.q) + e) + mesh.damping_ns_per_m * de;
        }
        Ok(())
    }
}

/// Polishes the per-star extremes of sampled load sharing: around every sampled maximum and
/// minimum time, `forces_at` is evaluated on a grid of spacing `dt_s` over ± `half_width_s`, and
/// every extreme (LSC, its time, the largest force, the peak LSC) is updated with what the grid
/// finds. The window means are kept (they need the uniform samples).
pub fn refine_extremes(
    sharing: &mut LoadSharing,
    layout: &System,
    half_width_s: f64,
    dt_s: f64,
    mut forces_at: impl FnMut(f64, &mut [f64]) -> Result<(), ContactError>,
) -> Result<(), ContactError> {
    let mut centres: Vec<f64> = sharing
        .stages
        .iter()
        .flat_map(|s| s.star_max_time_s.iter().chain(&s.star_min_time_s).copied())
        .collect();
    centres.sort_by(f64::total_cmp);
    centres.dedup_by(|a, b| (*a - *b).abs() < half_width_s);
    let steps = (half_width_s / dt_s).ceil() as i64;
    let (lo, hi) = sharing.window_s;
    let mut f = vec![0.0; layout.meshes.len()];
    for c in centres {
        for j in -steps..=steps {
            let t = c + j as f64 * dt_s;
            if t < lo || t >= hi {
                continue;
            }
            forces_at(t, &mut f)?;
            update_extremes(sharing, layout, t, &f);
        }
    }
    for s in &mut sharing.stages {
        s.lsc = s.star_max.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let fmax = s.max_force_n.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        s.peak_lsc = s.mean_force_n.len() as f64 * fmax / s.mean_force_n.iter().sum::<f64>();
    }
    Ok(())
}

fn update_extremes(sharing: &mut LoadSharing, layout: &System, t: f64, f: &[f64]) {
    for (s, stage) in sharing.stages.iter_mut().zip(&layout.stages) {
        let total: f64 = stage.meshes.iter().map(|&m| f[m]).sum();
        if total.is_nan() || total <= 0.0 {
            continue;
        }
        for (i, &m) in stage.meshes.iter().enumerate() {
            let lsc = stage.meshes.len() as f64 * f[m] / total;
            if lsc > s.star_max[i] {
                s.star_max[i] = lsc;
                s.star_max_time_s[i] = t;
            }
            if lsc < s.star_min[i] {
                s.star_min[i] = lsc;
                s.star_min_time_s[i] = t;
            }
            s.max_force_n[i] = s.max_force_n[i].max(f[m]);
        }
    }
}
