//! What an implicit integrator sees of a model (MODEL.md §8.3, WAVE2 seam D): a second-order
//! system `M q̈ = F0(t) − f(q, q̇, t)` with a diagonal mass matrix, whose internal-force tangent is
//! a constant structural part plus a low-rank part, ∂f = K_s + Σ_r (∂F_r/∂δ_r) g_r g_rᵀ (and the
//! same with C_s, ∂F_r/∂δ̇_r), one column g_r per mesh (lumped model) or per mesh flank (tooth
//! contact). HHT-α factorises the structural part with reference column weights once per step size
//! and solves each Newton iteration by the Woodbury identity (`math::Woodbury`), never writing the
//! state tangent into a dense matrix unless the small system is ill-conditioned.

use crate::assembly::{Evaluator, SparseVector};
use crate::math::Matrix;

/// The state-dependent tangent ΔJ = G W Gᵀ of the last internal-force evaluation: column g_r and
/// weight w_r = a ∂F_r/∂δ_r + b ∂F_r/∂δ̇_r for every mesh or flank.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LowRank<'a> {
    /// g_r, δ_r = g_rᵀ q (+ offsets that do not depend on q).
    pub columns: &'a [SparseVector],
    /// w_r.
    pub weights: &'a [f64],
}

impl LowRank<'_> {
    /// out += G W Gᵀ (the dense form: the refactorising path and its fallback).
    pub fn add_to(&self, out: &mut Matrix) {
        for (g, &w) in self.columns.iter().zip(self.weights) {
            g.add_outer(w, out);
        }
    }
}

/// A second-order model `M q̈ = F0(t) − f(q, q̇, t)` with a diagonal mass matrix, as the implicit
/// integrator sees it. The lumped [`Evaluator`] and the tooth-contact model's evaluator both
/// implement it, so HHT-α is written once. `f` is the internal force (springs, dampers, mesh or
/// contact forces) and `F0` the applied loads. The tangent of `f` splits into a constant
/// structural part and the low-rank state part of the last [`SecondOrder::internal_force`] call.
/// The structural matrices need not be symmetric (rotating-frame terms C + ΩG).
pub(crate) trait SecondOrder {
    /// Number of coordinates n.
    fn dof_count(&self) -> usize;
    /// Diagonal of M (kg, or kg·m² for angle coordinates).
    fn mass(&self) -> &[f64];
    /// Sets the time of the next evaluations [s].
    fn set_time(&mut self, t: f64);
    /// `out = f(q, q̇, t)` at the current time; remembers what the tangent needs.
    fn internal_force(&mut self, q: &[f64], v: &[f64], out: &mut [f64]);
    /// `out = F0(t)` at the current time.
    fn loads(&self, out: &mut [f64]);
    /// (K, C) when f is linear with constant coefficients (the iteration matrix is then constant).
    fn linear_matrices(&self) -> Option<(&Matrix, &Matrix)>;
    /// The constant structural part (K_s, C_s) of the tangent.
    fn structural_matrices(&self) -> (&Matrix, &Matrix);
    /// The state tangent G W Gᵀ of the last internal-force call, w_r = a ∂F_r/∂δ + b ∂F_r/∂δ̇.
    fn state_tangent(&mut self, a: f64, b: f64) -> LowRank<'_>;
    /// Number of tangent columns (meshes or flanks).
    fn tangent_rank(&self) -> usize;
    /// True when the columns g_r do not depend on the state, so J₀⁻¹ G can be kept per step size.
    fn fixed_columns(&self) -> bool {
        false
    }
    /// Reference weights a k_r + b c_r folded into the factorised matrix J₀ (fixed columns only;
    /// zero by default), written into `out`.
    fn reference_weights(&self, a: f64, b: f64, out: &mut [f64]) {
        let _ = (a, b);
        out.iter_mut().for_each(|w| *w = 0.0);
    }
    /// Evaluates at (q, q̇) what the samples and the affine-piece check read — the output forces
    /// and [`SecondOrder::affine_segments`] — without necessarily the internal force; `scratch`
    /// (n entries) may be overwritten. HHT-α calls it at the end of a step whose internal force
    /// follows from the balance equation. By default the full internal force.
    fn evaluate_outputs(&mut self, q: &[f64], v: &[f64], scratch: &mut [f64]) {
        self.internal_force(q, v, scratch);
    }
    /// The per-mesh output forces [N] of the last internal-force call, written into `out` (what
    /// the samples carry as `mesh_forces_n`).
    fn output_forces(&self, out: &mut [f64]);
    /// The affine piece of every mesh law at the last internal-force call when f is piecewise
    /// affine in (q, q̇) at every fixed time, else `None`. A Newton correction computed with the
    /// tangent of one piece is exact when the corrected state lies in the same pieces.
    fn affine_segments(&self) -> Option<&[u8]> {
        None
    }
    /// True when f is affine in (q, q̇) at every fixed time (coefficients may vary with time, as a
    /// linear mesh law with time-varying stiffness): one Newton iteration with the tangent at that
    /// time is then exact, and the convergence check is skipped.
    fn affine_in_state(&self) -> bool {
        false
    }
    /// Size of a displacement correction [m] (angle coordinates times their radius).
    fn correction_m(&self, dq: &[f64]) -> f64 {
        dq.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
    }
    /// Largest step the model currently allows [s] (for example while a short impact lasts).
    fn step_limit_s(&self) -> Option<f64> {
        None
    }
}

impl SecondOrder for Evaluator<'_> {
    fn dof_count(&self) -> usize {
        self.system().dof_count()
    }
    fn mass(&self) -> &[f64] {
        &self.system().mass
    }
    fn set_time(&mut self, t: f64) {
        Evaluator::set_time(self, t);
    }
    fn internal_force(&mut self, q: &[f64], v: &[f64], out: &mut [f64]) {
        Evaluator::internal_force(self, q, v, out);
    }
    fn loads(&self, out: &mut [f64]) {
        Evaluator::loads(self, out);
    }
    fn linear_matrices(&self) -> Option<(&Matrix, &Matrix)> {
        let s = self.system();
        s.meshes.iter().all(|m| m.is_linear_time_invariant()).then_some((&s.stiffness, &s.damping))
    }
    fn structural_matrices(&self) -> (&Matrix, &Matrix) {
        let s = self.system();
        (&s.stiffness_structural, &s.damping_structural)
    }
    fn state_tangent(&mut self, a: f64, b: f64) -> LowRank<'_> {
        let (columns, weights) = self.mesh_tangent(a, b);
        LowRank { columns, weights }
    }
    fn tangent_rank(&self) -> usize {
        self.system().meshes.len()
    }
    fn fixed_columns(&self) -> bool {
        true
    }
    /// The mean mesh stiffness and damping: the matrix the linear law with constant stiffness has.
    fn reference_weights(&self, a: f64, b: f64, out: &mut [f64]) {
        for (w, m) in out.iter_mut().zip(&self.system().meshes) {
            *w = a * m.stiffness_n_per_m + b * m.damping_ns_per_m;
        }
    }
    /// The mesh laws only: the structural forces are not needed for the samples.
    fn evaluate_outputs(&mut self, q: &[f64], v: &[f64], _scratch: &mut [f64]) {
        self.evaluate_meshes(q, v);
    }
    fn output_forces(&self, out: &mut [f64]) {
        for (o, f) in out.iter_mut().zip(&self.forces) {
            *o = f.force_n;
        }
    }
    fn affine_segments(&self) -> Option<&[u8]> {
        Evaluator::affine_segments(self)
    }
    fn affine_in_state(&self) -> bool {
        self.system().meshes.iter().all(|m| m.law.is_linear())
    }
}
