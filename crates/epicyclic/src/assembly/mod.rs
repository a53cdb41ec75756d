//! Assembly of the lumped-parameter model (MODEL.md §3–§5): DOF map, diagonal M, symmetric K and
//! C built only from element vectors (k g gᵀ), the excitation F(t) including the ė terms, and the
//! residual form R(q, q̇, t) of §4.7.
//!
//! Coordinates: every body has four DOFs in the local order (u, x, y, z), u = r_b θ with the
//! drive-flank base radius, x, y, z in the fixed frame; global index 4b + k with bodies ordered
//! ring, sun, small stars, large stars (§3.2). The [`System`] is topology-free: a list of bodies,
//! structural elements, meshes, loads and rotating frames, so other train layouts assemble into
//! the same type.

mod drive;
mod evaluate;
mod excitation;
mod frame;
mod sparse;
mod star_train;
mod topology;

pub use drive::Drive;
pub use evaluate::Evaluator;
pub use frame::CarrierFrame;
pub use star_train::assemble;
pub use topology::{assemble_topology, tangential_bearing_name};

pub use excitation::{Harmonic, MeshError, Rotor};
pub use sparse::SparseVector;

use crate::math::Matrix;
use crate::mesh::{MeshLaw, StiffnessVariation};

/// Local DOF order within a body.
pub const LOCAL_DOFS: [&str; 4] = ["u", "x", "y", "z"];

/// What role a body plays in the train.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum BodyRole {
    /// The ring (internal gear).
    Ring,
    /// The sun.
    Sun,
    /// Small star `i` (0-based).
    SmallStar(usize),
    /// Large star `i` (0-based).
    LargeStar(usize),
    /// Central member `index` of a general topology (sun, ring or carrier).
    Member(usize),
    /// Planet `planet` (0-based) of step `step` of planet set `set` of a general topology.
    Planet {
        /// Planet set.
        set: usize,
        /// Step within the set.
        step: usize,
        /// Planet index within the set (0-based).
        planet: usize,
    },
}

impl BodyRole {
    /// True for central members (ring, sun, carrier), whose motion decides the mode classes.
    pub fn is_central(self) -> bool {
        matches!(self, BodyRole::Ring | BodyRole::Sun | BodyRole::Member(_))
    }
}

/// One rigid body and its four DOFs.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Body {
    /// Short name (`ring`, `sun`, `p1_1`, `p2_3`).
    pub name: String,
    /// Role in the train.
    pub role: BodyRole,
    /// Global index of its first kept DOF (u for the star, where x, y, z follow).
    pub first_dof: usize,
    /// Global index of each local DOF (u, x, y, z); `None` where the DOF is eliminated (held) or
    /// absent (planar model).
    pub dofs: [Option<usize>; 4],
    /// Translational mass m [kg].
    pub mass_kg: f64,
    /// Torsional equivalent mass J / r_b² [kg].
    pub torsional_mass_kg: f64,
    /// Drive-flank base radius r_b [m] (u = r_b θ).
    pub base_radius_m: f64,
    /// Index of the rotating frame ([`Rotor`]) the body turns with.
    pub rotor: usize,
}

/// Kind of a structural (non-mesh) element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ElementKind {
    /// Bearing support spring to ground (x, y or z).
    Support,
    /// Torsional coupling of a compound star.
    Coupling,
    /// Torsional shaft or anchor spring to the nominally rotating ground.
    Shaft,
    /// Planet bearing (planet ↔ carrier pin), radial, tangential or axial (PLANETARY §3.3).
    Bearing,
}

/// A linear spring–damper acting on δ = gᵀ q.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Element {
    /// Description, e.g. `support x ring`.
    pub name: String,
    /// Element kind.
    pub kind: ElementKind,
    /// Element vector.
    pub g: SparseVector,
    /// Stiffness [N/m].
    pub stiffness_n_per_m: f64,
    /// Damping [N·s/m].
    pub damping_ns_per_m: f64,
}

/// A tooth mesh: spring–damper along the normal line of action, with its error excitation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Mesh {
    /// Description, e.g. `stage 1 star 2`.
    pub name: String,
    /// Stage index (0 = internal ring mesh, 1 = external sun mesh).
    pub stage: usize,
    /// Star index (0-based).
    pub star: usize,
    /// Mesh vector: δ = gᵀ q + e(t).
    pub g: SparseVector,
    /// Mean mesh stiffness k [N/m].
    pub stiffness_n_per_m: f64,
    /// Mesh damping c [N·s/m].
    pub damping_ns_per_m: f64,
    /// Cumulative error e(t) along the normal.
    pub error: MeshError,
    /// Torque this mesh's force applies to the output member per newton [m] (0 for stage 1).
    pub output_arm_m: f64,
    /// Force law.
    pub law: MeshLaw,
    /// Time variation of the stiffness.
    pub variation: StiffnessVariation,
}

impl Mesh {
    /// True for a linear law with constant stiffness (the matrix form is exact).
    pub fn is_linear_time_invariant(&self) -> bool {
        self.law.is_linear() && self.variation.is_constant()
    }
}

/// A constant generalised force on one DOF (a torque T on body j enters as T / r_bj on u_j).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Load {
    /// Global DOF.
    pub dof: usize,
    /// Generalised force [N].
    pub force_n: f64,
}

/// One stage's meshes and its error-free mean force per mesh (§4.8).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Stage {
    /// Name (`stage 1 (ring–small stars)`).
    pub name: String,
    /// Mesh indices, in star order.
    pub meshes: Vec<usize>,
    /// Analytic mean mesh force of the error-free train, F̄ [N].
    pub nominal_force_n: f64,
}

/// The assembled linear system M q̈ + C q̇ + K q = F(t), plus the elements it was built from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct System {
    /// Bodies in DOF order.
    pub bodies: Vec<Body>,
    /// Diagonal of M [kg].
    pub mass: Vec<f64>,
    /// Structural elements (supports, couplings, shafts).
    pub elements: Vec<Element>,
    /// Meshes.
    pub meshes: Vec<Mesh>,
    /// Stages (groups of meshes that share the load).
    pub stages: Vec<Stage>,
    /// Constant external loads F0.
    pub loads: Vec<Load>,
    /// Rotating frames; rotor 0 is the input member.
    pub rotors: Vec<Rotor>,
    /// Input speed and torque time histories (rotor 0 is driven by it).
    pub drive: Drive,
    /// Structural stiffness K_s [N/m].
    pub stiffness_structural: Matrix,
    /// Structural damping C_s [N·s/m].
    pub damping_structural: Matrix,
    /// Full linear stiffness K = K_s + Σ k g gᵀ [N/m].
    pub stiffness: Matrix,
    /// Full linear damping C = C_s + Σ c g gᵀ [N·s/m].
    pub damping: Matrix,
    /// Rotating carrier frame (PLANETARY §4): its Coriolis and centripetal terms are part of
    /// `damping*` and `stiffness*` above. `None` for a fixed frame (the star train).
    pub frame: Option<CarrierFrame>,
}

/// Errors of the assembly layer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AssemblyError {
    /// K is singular, indefinite or near-singular: some motion meets no spring, or the springs
    /// span more than double precision can resolve ([`crate::diagnose`]).
    #[error("{hint}")]
    Singular {
        /// The diagnosis: the motion in words and the fields that would hold it.
        hint: String,
    },
}

impl System {
    /// Number of DOFs n.
    pub fn dof_count(&self) -> usize {
        self.mass.len()
    }

    /// Human-readable name of DOF `i`, e.g. `u_ring`, `x_p1_2`.
    pub fn dof_name(&self, i: usize) -> String {
        let owner =
            self.bodies.iter().find_map(|b| b.dofs.iter().position(|d| *d == Some(i)).map(|l| (b, l)));
        match owner {
            Some((body, local)) => format!("{}_{}", LOCAL_DOFS[local], body.name),
            None => format!("dof_{i}"),
        }
    }

    /// Nominal rotation angle of rotor `r` at time t [rad]: Θ_r = ρ_r Θ_I(t) (§1.2).
    pub fn rotor_angle_rad(&self, r: usize, t: f64) -> f64 {
        self.rotors[r].ratio() * self.drive.input_angle_rad(t)
    }

    /// Nominal speed of rotor `r` at time t [rad/s].
    pub fn rotor_speed_rad_per_s(&self, r: usize, t: f64) -> f64 {
        self.rotors[r].ratio() * self.drive.input_speed_rad_per_s(t)
    }

    /// Steady speed of rotor `r` after any ramp [rad/s].
    pub fn rotor_steady_speed_rad_per_s(&self, r: usize) -> f64 {
        self.rotors[r].ratio() * self.drive.speed_rad_per_s
    }

    /// True when every mesh is linear with constant stiffness and nothing ramps: the exact
    /// periodic solution applies.
    pub fn is_linear_time_invariant(&self) -> bool {
        self.meshes.iter().all(Mesh::is_linear_time_invariant) && self.drive.is_steady()
    }

    /// Error e_m(t) [m] and its rate ė_m(t) [m/s] of mesh `m`.
    pub fn mesh_error(&self, m: usize, t: f64) -> (f64, f64) {
        let err = &self.meshes[m].error;
        let mut e = err.constant_m;
        let mut de = 0.0;
        for h in &err.harmonics {
            let (s, c) = self.rotor_angle_rad(h.rotor, t).sin_cos();
            let w = self.rotor_speed_rad_per_s(h.rotor, t);
            e += h.re * s + h.im * c;
            de += w * (h.re * c - h.im * s);
        }
        (e, de)
    }

    /// F0: the steady external loads (after any ramp) as a dense vector [N].
    pub fn load_vector(&self) -> Vec<f64> {
        let mut f = vec![0.0; self.dof_count()];
        for l in &self.loads {
            f[l.dof] += l.force_n;
        }
        f
    }

    /// F0(t) with the torque ramp, added into `out` [N].
    pub fn add_loads(&self, t: f64, out: &mut [f64]) {
        let s = self.drive.torque_factor(t);
        for l in &self.loads {
            out[l.dof] += s * l.force_n;
        }
    }

    /// F(t) = F0(t) − Σ_m (k_m e_m + c_m ė_m) g_m with the mean stiffnesses, written into `out`.
    pub fn excitation_into(&self, t: f64, out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = 0.0);
        self.add_loads(t, out);
        for (m, mesh) in self.meshes.iter().enumerate() {
            let (e, de) = self.mesh_error(m, t);
            mesh.g.axpy(-(mesh.stiffness_n_per_m * e + mesh.damping_ns_per_m * de), out);
        }
    }

    /// Mesh deflection δ = gᵀ q + e and its rate δ̇ = gᵀ q̇ + ė.
    pub fn mesh_deflection(&self, m: usize, q: &[f64], v: &[f64], t: f64) -> (f64, f64) {
        let (e, de) = self.mesh_error(m, t);
        let g = &self.meshes[m].g;
        (g.dot(q) + e, g.dot(v) + de)
    }

    /// Stiffness factor k(t)/k̄ of mesh `m` at time t (§6).
    pub fn stiffness_factor(&self, m: usize, t: f64) -> f64 {
        let v = &self.meshes[m].variation;
        if v.is_constant() {
            1.0
        } else {
            v.factor(v.tau(self.rotor_angle_rad(v.rotor, t)))
        }
    }

    /// Dynamic mesh force F(δ, δ̇, t) [N] of mesh `m` by its law (§7).
    pub fn mesh_force(&self, m: usize, q: &[f64], v: &[f64], t: f64) -> f64 {
        let mesh = &self.meshes[m];
        let (d, dd) = self.mesh_deflection(m, q, v, t);
        let kf = self.stiffness_factor(m, t);
        mesh.law.force(d, dd, mesh.stiffness_n_per_m, mesh.damping_ns_per_m, kf).force_n
    }

    /// Dynamic mesh force of every mesh, written into `out` [N].
    pub fn mesh_forces_into(&self, q: &[f64], v: &[f64], t: f64, out: &mut [f64]) {
        for (m, o) in out.iter_mut().enumerate().take(self.meshes.len()) {
            *o = self.mesh_force(m, q, v, t);
        }
    }

    /// Residual R(q, q̇, t) = F0(t) − C_s q̇ − K_s q − Σ_m F_m(δ_m, δ̇_m, t) g_m (§4.7), written into
    /// `out`. With the linear law and constant stiffness it equals F(t) − C q̇ − K q to round-off.
    pub fn residual_into(&self, q: &[f64], v: &[f64], t: f64, out: &mut [f64], scratch: &mut [f64]) {
        self.stiffness_structural.mul_vec_into(q, out);
        self.damping_structural.mul_vec_into(v, scratch);
        for (o, s) in out.iter_mut().zip(scratch.iter()) {
            *o = -*o - s;
        }
        self.add_loads(t, out);
        for (m, mesh) in self.meshes.iter().enumerate() {
            mesh.g.axpy(-self.mesh_force(m, q, v, t), out);
        }
    }

    /// Output torque delivered by the meshes to the output member, Σ_m arm_m F_m [N·m].
    pub fn output_torque_nm(&self, mesh_forces: &[f64]) -> f64 {
        self.meshes.iter().zip(mesh_forces).map(|(m, f)| m.output_arm_m * f).sum()
    }

    /// K_eff = K_b + Σ k g gᵀ − Σ_j Ω_j² K_Ω,j: the only stiffness a solver may use (PLANETARY
    /// §4.2); symmetric, so static solves keep any symmetric factorisation [N/m].
    pub fn stiffness_eff(&self) -> &Matrix {
        &self.stiffness
    }

    /// C_eff = C + Σ_j Ω_j G_j: not symmetric once a frame turns [N·s/m].
    pub fn damping_eff(&self) -> &Matrix {
        &self.damping
    }

    /// K without the centripetal term, K_eff + Σ_j Ω_j² K_Ω,j (the at-rest stiffness whose null
    /// space holds the rigid-body modes, PLANETARY §5.2) [N/m].
    pub fn stiffness_at_rest(&self) -> Matrix {
        let mut k = self.stiffness.clone();
        if let Some(f) = &self.frame {
            for (b, w) in self.bodies.iter().zip(&f.body_speed_rad_per_s) {
                for i in [b.dofs[1], b.dofs[2]].into_iter().flatten() {
                    k.add(i, i, w * w * b.mass_kg);
                }
            }
        }
        k
    }

    /// True when no frame turns, so C_eff is symmetric.
    pub fn is_symmetric(&self) -> bool {
        self.frame.as_ref().is_none_or(|f| f.is_fixed())
    }

    /// Rebuilds K and C from the element lists (after editing elements or meshes).
    pub fn rebuild_matrices(&mut self) {
        let n = self.dof_count();
        let mut ks = Matrix::zeros(n, n);
        let mut cs = Matrix::zeros(n, n);
        for e in &self.elements {
            e.g.add_outer(e.stiffness_n_per_m, &mut ks);
            e.g.add_outer(e.damping_ns_per_m, &mut cs);
        }
        if let Some(frame) = &self.frame {
            frame.add_terms(&self.bodies, &mut ks, &mut cs);
        }
        let (mut k, mut c) = (ks.clone(), cs.clone());
        for m in &self.meshes {
            m.g.add_outer(m.stiffness_n_per_m, &mut k);
            m.g.add_outer(m.damping_ns_per_m, &mut c);
        }
        self.stiffness_structural = ks;
        self.damping_structural = cs;
        self.stiffness = k;
        self.damping = c;
    }
}

#[cfg(test)]
mod tests;
