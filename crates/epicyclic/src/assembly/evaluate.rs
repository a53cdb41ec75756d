//! The hot-path evaluation of the residual form (MODEL.md §4.7) for time integrators:
//! internal force f(q, q̇, t) = K_s q + C_s q̇ + Σ_m F_m(δ_m, δ̇_m, t) g_m, the loads F0(t) and the
//! tangent matrices K_T = K_s + Σ ∂F/∂δ g gᵀ, C_T = C_s + Σ ∂F/∂δ̇ g gᵀ. Rotor angles are evaluated
//! once per time; the structural part uses the sparse element vectors. Nothing allocates after
//! [`Evaluator::new`].

use super::{SparseVector, System};
use crate::math::Matrix;
use crate::mesh::{MeshForce, MeshLaw};

/// Reusable evaluator of one system.
pub struct Evaluator<'a> {
    system: &'a System,
    sin: Vec<f64>,
    cos: Vec<f64>,
    angle: Vec<f64>,
    speed: Vec<f64>,
    load_factor: f64,
    /// Force, ∂F/∂δ and ∂F/∂δ̇ of every mesh at the last [`Evaluator::internal_force`] call.
    pub forces: Vec<MeshForce>,
    /// The mesh vectors g_m, contiguous (the columns of the low-rank tangent).
    columns: Vec<SparseVector>,
    /// Tangent weights of [`Evaluator::mesh_tangent`].
    weights: Vec<f64>,
    /// Error (e, ė) and stiffness factor k/k̄ of every mesh at the current time (they depend on the
    /// time only, so [`Evaluator::set_time`] computes them once for all evaluations at that time).
    at_time: Vec<(f64, f64, f64)>,
    /// Affine piece of every mesh law at the last evaluation ([`Evaluator::affine_segments`]).
    segments: Vec<u8>,
    /// Every law is piecewise affine in (δ, δ̇) (no IMPACT law).
    piecewise_affine: bool,
}

impl<'a> Evaluator<'a> {
    /// Evaluator with buffers sized for `system`.
    pub fn new(system: &'a System) -> Self {
        let r = system.rotors.len();
        let zero = MeshForce { force_n: 0.0, d_delta: 0.0, d_rate: 0.0 };
        let mut ev = Self {
            system,
            sin: vec![0.0; r],
            cos: vec![0.0; r],
            angle: vec![0.0; r],
            speed: vec![0.0; r],
            load_factor: 1.0,
            forces: vec![zero; system.meshes.len()],
            columns: system.meshes.iter().map(|m| m.g.clone()).collect(),
            weights: vec![0.0; system.meshes.len()],
            at_time: vec![(0.0, 0.0, 1.0); system.meshes.len()],
            segments: vec![0; system.meshes.len()],
            piecewise_affine: system.meshes.iter().all(|m| !matches!(m.law, MeshLaw::Impact { .. })),
        };
        ev.set_time(0.0);
        ev
    }

    /// The system being evaluated.
    pub fn system(&self) -> &'a System {
        self.system
    }

    /// Sets the time at which the next evaluations apply.
    pub fn set_time(&mut self, t: f64) {
        let d = &self.system.drive;
        let (theta, omega) = (d.input_angle_rad(t), d.input_speed_rad_per_s(t));
        for (r, rotor) in self.system.rotors.iter().enumerate() {
            let ratio = rotor.ratio();
            self.angle[r] = ratio * theta;
            self.speed[r] = ratio * omega;
            let (s, c) = self.angle[r].sin_cos();
            self.sin[r] = s;
            self.cos[r] = c;
        }
        self.load_factor = d.torque_factor(t);
        for m in 0..self.at_time.len() {
            let (e, de) = self.mesh_error(m);
            self.at_time[m] = (e, de, self.stiffness_factor(m));
        }
    }

    /// Error e and rate ė of mesh `m` at the current time.
    pub fn mesh_error(&self, m: usize) -> (f64, f64) {
        let err = &self.system.meshes[m].error;
        let mut e = err.constant_m;
        let mut de = 0.0;
        for h in &err.harmonics {
            let (s, c, w) = (self.sin[h.rotor], self.cos[h.rotor], self.speed[h.rotor]);
            e += h.re * s + h.im * c;
            de += w * (h.re * c - h.im * s);
        }
        (e, de)
    }

    /// Stiffness factor k/k̄ of mesh `m` at the current time.
    pub fn stiffness_factor(&self, m: usize) -> f64 {
        let v = &self.system.meshes[m].variation;
        if v.is_constant() {
            1.0
        } else {
            v.factor(v.tau(self.angle[v.rotor]))
        }
    }

    /// out = f(q, q̇, t): structural springs and dampers plus mesh forces by their laws; also
    /// stores each mesh's force and derivatives in [`Evaluator::forces`].
    pub fn internal_force(&mut self, q: &[f64], v: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        for e in &self.system.elements {
            let f = e.stiffness_n_per_m * e.g.dot(q) + e.damping_ns_per_m * e.g.dot(v);
            e.g.axpy(f, out);
        }
        if let Some(frame) = &self.system.frame {
            frame.add_force(&self.system.bodies, q, v, out);
        }
        self.evaluate_meshes(q, v);
        for (mesh, f) in self.system.meshes.iter().zip(&self.forces) {
            mesh.g.axpy(f.force_n, out);
        }
    }

    /// Evaluates every mesh law at (q, q̇) and the current time: force, ∂F/∂δ, ∂F/∂δ̇ and affine
    /// piece into [`Evaluator::forces`] and [`Evaluator::affine_segments`], as
    /// [`Evaluator::internal_force`] does, without assembling the generalised force vector.
    pub fn evaluate_meshes(&mut self, q: &[f64], v: &[f64]) {
        for m in 0..self.system.meshes.len() {
            let mesh = &self.system.meshes[m];
            let (e, de, kf) = self.at_time[m];
            let (d, dd) = (mesh.g.dot(q) + e, mesh.g.dot(v) + de);
            let f = mesh.law.force(d, dd, mesh.stiffness_n_per_m, mesh.damping_ns_per_m, kf);
            self.forces[m] = f;
            self.segments[m] = segment(&mesh.law, d, &f);
        }
    }

    /// out = F0(t), the applied loads with the torque ramp.
    pub fn loads(&self, out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        for l in &self.system.loads {
            out[l.dof] += self.load_factor * l.force_n;
        }
    }

    /// out += Σ_m (a ∂F_m/∂δ + b ∂F_m/∂δ̇) g_m g_mᵀ with the derivatives of the last
    /// [`Evaluator::internal_force`] call (the mesh part of a K_T, C_T combination).
    pub fn add_mesh_tangent(&self, a: f64, b: f64, out: &mut Matrix) {
        for (mesh, f) in self.system.meshes.iter().zip(&self.forces) {
            mesh.g.add_outer(a * f.d_delta + b * f.d_rate, out);
        }
    }

    /// The affine piece of every mesh law at the last [`Evaluator::internal_force`] call, when
    /// every law is piecewise affine in (δ, δ̇) at a fixed time (Linear, ContactLoss, Backlash);
    /// `None` with an IMPACT law. Two states with equal pieces see the same affine force law.
    pub fn affine_segments(&self) -> Option<&[u8]> {
        self.piecewise_affine.then_some(&self.segments[..])
    }

    /// The mesh part of a K_T, C_T combination in low-rank form: the mesh vectors g_m and the
    /// weights a ∂F_m/∂δ + b ∂F_m/∂δ̇ of the last [`Evaluator::internal_force`] call, so that
    /// [`Evaluator::add_mesh_tangent`] adds Σ_m w_m g_m g_mᵀ.
    pub fn mesh_tangent(&mut self, a: f64, b: f64) -> (&[SparseVector], &[f64]) {
        for (w, f) in self.weights.iter_mut().zip(&self.forces) {
            *w = a * f.d_delta + b * f.d_rate;
        }
        (&self.columns, &self.weights)
    }
}

/// The affine piece of `law` at deflection δ with response `f`: 0 for no force, 1 drive contact,
/// 2 coast contact (backlash); the linear law has one piece; IMPACT is not piecewise affine (its
/// pieces are never compared).
fn segment(law: &MeshLaw, delta: f64, f: &MeshForce) -> u8 {
    match *law {
        MeshLaw::Linear | MeshLaw::Impact { .. } => 0,
        MeshLaw::ContactLoss => u8::from(f.d_delta != 0.0 || f.d_rate != 0.0),
        MeshLaw::Backlash { backlash_m } => {
            if delta > 0.0 {
                1
            } else if delta < -backlash_m {
                2
            } else {
                0
            }
        }
    }
}

/// A sparse vector as the (index, value) pairs the low-rank solver reads.
impl AsRef<[(usize, f64)]> for SparseVector {
    fn as_ref(&self) -> &[(usize, f64)] {
        &self.entries
    }
}
