//! Periodic steady state of the linear time-periodic model (time-varying mesh stiffness, linear
//! laws, steady drive) without transients (STIFFNESS.md O7): shooting with the monodromy matrix
//! over the common mesh period T_m, one rotating frame at a time.
//!
//! The model is M q̈ + C q̇ + K(t) q = F(t) with K(t) = K_s + Σ_m k̄_m s_m(t) g_m g_mᵀ periodic in
//! T_m (the lcm of the mesh periods) and F(t) = F₀ − Σ_m (k_m(t) e_m + c_m ė_m) g_m. The error has a
//! constant part and one phasor per rotating frame, e_m = e₀ + Σ_r Im(P_{r,m} e^{iω_r t}). By
//! superposition and Floquet's theorem the steady response is q₀(t) + Σ_r Im(z_r(t)) with q₀
//! T_m-periodic and z_r(t + T_m) = λ_r z_r(t), λ_r = e^{iω_r T_m}, where z_r answers the complex
//! forcing e^{iω_r t} f̂_r(t), f̂_r = −Σ_m (k_m(t) + iω_r c_m) P_{r,m} g_m.
//!
//! One pass of the Newmark average-acceleration rule (γ = ½, β = ¼, the HHT-α scheme at α = 0)
//! over T_m with N steps carries the 2n unit states and every forcing: x_N = Φ x₀ + b. The periodic
//! conditions (I − Φ) x₀ = b₀ and (λ_r I − Φ) x₀ = b_r give the initial states; a second pass
//! records the mesh deflections. The result is the exact periodic solution of the discretised
//! model (it converges as O(Δt²) to the continuous one) and is what a long HHT-α run at α = 0 with
//! the same step tends to.

use super::SolveError;
use crate::assembly::{SparseVector, System};
use crate::math::{Lu, LuWorkspace, Matrix};

const GAMMA: f64 = 0.5;
const BETA: f64 = 0.25;

/// The periodic steady state with time-varying stiffness, on the step grid of one mesh period.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeVaryingPeriodic {
    /// Common period T_c of all excitations [s].
    pub period_s: f64,
    /// Common mesh period T_m [s] (T_c is a whole multiple of it).
    pub mesh_period_s: f64,
    /// Newmark steps per mesh period N.
    pub steps_per_mesh_period: usize,
    /// gᵀq₀ and gᵀq̇₀ of the constant-forcing part at each step j = 0…N−1, per mesh, then per
    /// observed element.
    mean: Vec<Vec<(f64, f64)>>,
    /// Per rotating frame: λ_r and the complex gᵀz_r, gᵀż_r at each step, per mesh, then per
    /// observed element.
    harmonics: Vec<FrameResponse>,
    /// Structural elements whose deflections were recorded too (indices into `System::elements`).
    elements: Vec<usize>,
}

#[derive(Debug, Clone, PartialEq)]
struct FrameResponse {
    lambda: (f64, f64),
    /// (re, im) of gᵀz and of gᵀż per step and mesh.
    deflection: Vec<Vec<[f64; 4]>>,
}

/// What one pass integrates: the columns of states and the forcing of each column.
struct Pass<'a> {
    system: &'a System,
    dt: f64,
    steps: usize,
}

impl Pass<'_> {
    /// K(t) = K_s + Σ k̄_m s_m(t) g gᵀ.
    fn stiffness_at(&self, t: f64, out: &mut Matrix) {
        out.copy_from(&self.system.stiffness_structural);
        for (m, mesh) in self.system.meshes.iter().enumerate() {
            mesh.g.add_outer(mesh.stiffness_n_per_m * self.system.stiffness_factor(m, t), out);
        }
    }

    /// Forcing of column kind `kind` at time t into `out` (kind 0: homogeneous; 1: constant part;
    /// 2 + 2r and 3 + 2r: real and imaginary parts of frame r's complex forcing).
    fn forcing(&self, kind: Forcing, t: f64, out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = 0.0);
        let s = self.system;
        match kind {
            Forcing::None => {}
            Forcing::Constant => {
                self.system.add_loads(t, out);
                for (m, mesh) in s.meshes.iter().enumerate() {
                    let k = mesh.stiffness_n_per_m * s.stiffness_factor(m, t);
                    mesh.g.axpy(-k * mesh.error.constant_m, out);
                }
            }
            Forcing::Frame { rotor, imaginary } => {
                let w = s.rotor_steady_speed_rad_per_s(rotor);
                let (sn, cs) = (w * t).sin_cos();
                for (m, mesh) in s.meshes.iter().enumerate() {
                    let (pr, pi) = phasor(s, m, rotor);
                    let k = mesh.stiffness_n_per_m * s.stiffness_factor(m, t);
                    let c = mesh.damping_ns_per_m * w;
                    // f̂ = −(k + iωc) P, times e^{iωt}
                    let (fr, fi) = (-(k * pr - c * pi), -(k * pi + c * pr));
                    let (er, ei) = (fr * cs - fi * sn, fr * sn + fi * cs);
                    mesh.g.axpy(if imaginary { ei } else { er }, out);
                }
            }
        }
    }

    /// Integrates every column over the pass; calls `record(step, columns)` at steps 0…N−1 and
    /// returns the final states. Each column is (q, v, a) of length 3n.
    fn run(
        &self,
        columns: &mut [Vec<f64>],
        kinds: &[Forcing],
        mut record: impl FnMut(usize, &[Vec<f64>]),
    ) -> Result<(), SolveError> {
        let s = self.system;
        let n = s.dof_count();
        let dt = self.dt;
        let mut k = Matrix::zeros(n, n);
        let mut lhs = Matrix::zeros(n, n);
        let mut lu = LuWorkspace::new(n);
        let (mut f, mut tmp, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.stiffness_at(0.0, &mut k);
        for (col, &kind) in columns.iter_mut().zip(kinds) {
            self.forcing(kind, 0.0, &mut f);
            initial_acceleration(s, &k, col, &f, &mut tmp);
        }
        for step in 0..self.steps {
            record(step, columns);
            let t1 = (step + 1) as f64 * dt;
            self.stiffness_at(t1, &mut k);
            for j in 0..n {
                for i in 0..n {
                    let mut v = GAMMA * dt * s.damping.get(i, j) + BETA * dt * dt * k.get(i, j);
                    if i == j {
                        v += s.mass[i];
                    }
                    lhs.set(i, j, v);
                }
            }
            if !lu.factor(&lhs) {
                return Err(SolveError::Singular {
                    what: "Newmark step".into(),
                    detail: format!(" at t = {t1} s"),
                });
            }
            for (col, &kind) in columns.iter_mut().zip(kinds) {
                self.forcing(kind, t1, &mut f);
                let (q, rest) = col.split_at_mut(n);
                let (v, a) = rest.split_at_mut(n);
                for i in 0..n {
                    q[i] += dt * v[i] + dt * dt * (0.5 - BETA) * a[i];
                    v[i] += dt * (1.0 - GAMMA) * a[i];
                }
                s.damping.mul_vec_into(v, &mut tmp);
                k.mul_vec_into(q, &mut rhs);
                for i in 0..n {
                    rhs[i] = f[i] - tmp[i] - rhs[i];
                }
                lu.solve_in_place(&mut rhs);
                a.copy_from_slice(&rhs);
                for i in 0..n {
                    q[i] += BETA * dt * dt * a[i];
                    v[i] += GAMMA * dt * a[i];
                }
            }
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Forcing {
    None,
    Constant,
    Frame { rotor: usize, imaginary: bool },
}

/// a₀ = M⁻¹ (f − C v − K q) for a column (q, v, a).
fn initial_acceleration(s: &System, k: &Matrix, col: &mut [f64], f: &[f64], tmp: &mut [f64]) {
    let n = s.dof_count();
    let (q, rest) = col.split_at_mut(n);
    let (v, a) = rest.split_at_mut(n);
    s.damping.mul_vec_into(v, tmp);
    k.mul_vec_into(q, a);
    for i in 0..n {
        a[i] = (f[i] - tmp[i] - a[i]) / s.mass[i];
    }
}

/// Σ of the error phasors of rotor r on mesh m.
fn phasor(s: &System, m: usize, rotor: usize) -> (f64, f64) {
    s.meshes[m]
        .error
        .harmonics
        .iter()
        .filter(|h| h.rotor == rotor)
        .fold((0.0, 0.0), |a, h| (a.0 + h.re, a.1 + h.im))
}

/// The common mesh period T_m of the time-varying meshes [s]: the mesh frequency of mesh m is
/// |z_m ρ_r| Ω_I with ρ_r = n_r/d_r, and T_m = 2π/(Ω_I gcd_m(|z_m| n_r / d_r)).
pub fn mesh_period_s(system: &System) -> f64 {
    let ratios: Vec<(i64, i64)> = system
        .meshes
        .iter()
        .filter(|m| !m.variation.is_constant())
        .map(|m| {
            let r = &system.rotors[m.variation.rotor];
            (r.ratio_num * m.variation.teeth_factor.round() as i64, r.ratio_den)
        })
        .collect();
    if ratios.is_empty() {
        return super::common_period_s(system);
    }
    std::f64::consts::TAU / (system.drive.speed_rad_per_s.abs() * super::fundamental_ratio(&ratios))
}

impl TimeVaryingPeriodic {
    /// Solves the periodic steady state with `steps` Newmark steps per mesh period.
    pub fn solve(system: &System, steps: usize) -> Result<Self, SolveError> {
        Self::solve_observing(system, steps, &[])
    }

    /// As [`TimeVaryingPeriodic::solve`], also recording the deflections of the structural
    /// `elements` (indices into `System::elements`, e.g. the planet bearings) at every step, for
    /// [`TimeVaryingPeriodic::element_force_at_step`]. The mesh results are the same numbers.
    pub fn solve_observing(system: &System, steps: usize, elements: &[usize]) -> Result<Self, SolveError> {
        if let Some(&e) = elements.iter().find(|&&e| e >= system.elements.len()) {
            return Err(SolveError::BadRequest(format!(
                "element {e} observed, but the system has {} elements",
                system.elements.len()
            )));
        }
        if !system.meshes.iter().all(|m| m.law.is_linear()) || !system.drive.is_steady() {
            return Err(SolveError::BadRequest(
                "the periodic solution with time-varying stiffness needs linear meshes at constant speed and \
                 torque; use time integration (`simulate`) for this model"
                    .into(),
            ));
        }
        if steps < 8 {
            return Err(SolveError::BadRequest(format!(
                "steps per mesh period = {steps}: must be at least 8"
            )));
        }
        let n = system.dof_count();
        let period_s = super::common_period_s(system);
        let mesh_period_s = mesh_period_s(system);
        let pass = Pass { system, dt: mesh_period_s / steps as f64, steps };
        let rotors: Vec<usize> = (0..system.rotors.len())
            .filter(|&r| system.meshes.iter().any(|m| m.error.harmonics.iter().any(|h| h.rotor == r)))
            .collect();
        let mut kinds = vec![Forcing::None; 2 * n];
        kinds.push(Forcing::Constant);
        for &rotor in &rotors {
            kinds.push(Forcing::Frame { rotor, imaginary: false });
            kinds.push(Forcing::Frame { rotor, imaginary: true });
        }
        let mut columns: Vec<Vec<f64>> = kinds
            .iter()
            .enumerate()
            .map(|(i, _)| {
                let mut c = vec![0.0; 3 * n];
                if i < 2 * n {
                    c[i] = 1.0;
                }
                c
            })
            .collect();
        pass.run(&mut columns, &kinds, |_, _| {})?;
        let phi = matrix(2 * n, 2 * n, |i, j| columns[j][i]);
        let mut starts = vec![periodic_start(&phi, &columns[2 * n][..2 * n])?];
        for (k, &rotor) in rotors.iter().enumerate() {
            let w = system.rotor_steady_speed_rad_per_s(rotor);
            let lambda = ((w * mesh_period_s).cos(), (w * mesh_period_s).sin());
            let (br, bi) = (&columns[2 * n + 1 + 2 * k][..2 * n], &columns[2 * n + 2 + 2 * k][..2 * n]);
            let (xr, xi) = periodic_start_complex(&phi, br, bi, lambda)?;
            starts.push(xr);
            starts.push(xi);
        }
        let mut second: Vec<Vec<f64>> = starts
            .into_iter()
            .map(|x| {
                let mut c = x;
                c.resize(3 * n, 0.0);
                c
            })
            .collect();
        let kinds2 = kinds[2 * n..].to_vec();
        let mut mean = Vec::with_capacity(steps);
        let mut frames: Vec<FrameResponse> = rotors
            .iter()
            .map(|&r| {
                let w = system.rotor_steady_speed_rad_per_s(r);
                FrameResponse {
                    lambda: ((w * mesh_period_s).cos(), (w * mesh_period_s).sin()),
                    deflection: Vec::with_capacity(steps),
                }
            })
            .collect();
        // the recorded vectors: every mesh, then the observed elements
        let vectors: Vec<&SparseVector> = system
            .meshes
            .iter()
            .map(|mesh| &mesh.g)
            .chain(elements.iter().map(|&e| &system.elements[e].g))
            .collect();
        let m = vectors.len();
        pass.run(&mut second, &kinds2, |_, cols| {
            let proj = |c: &Vec<f64>, i: usize| (vectors[i].dot(&c[..n]), vectors[i].dot(&c[n..2 * n]));
            mean.push((0..m).map(|i| proj(&cols[0], i)).collect());
            for (k, fr) in frames.iter_mut().enumerate() {
                let (re, im) = (&cols[1 + 2 * k], &cols[2 + 2 * k]);
                fr.deflection.push(
                    (0..m)
                        .map(|i| {
                            let (a, b) = (proj(re, i), proj(im, i));
                            [a.0, b.0, a.1, b.1]
                        })
                        .collect(),
                );
            }
        })?;
        Ok(Self {
            period_s,
            mesh_period_s,
            steps_per_mesh_period: steps,
            mean,
            harmonics: frames,
            elements: elements.to_vec(),
        })
    }

    /// Step length Δt = T_m / N [s].
    pub fn step_s(&self) -> f64 {
        self.mesh_period_s / self.steps_per_mesh_period as f64
    }

    /// Number of steps in one common period, T_c / Δt.
    pub fn steps_per_period(&self) -> usize {
        (self.period_s / self.step_s()).round() as usize
    }

    /// gᵀq and gᵀq̇ of recorded vector `i` (meshes first, then the observed elements) at global
    /// step `step`, with the frame powers λ_r^cycle of that step.
    fn projection(&self, step: usize, powers: &[(f64, f64)], i: usize) -> (f64, f64) {
        let j = step % self.steps_per_mesh_period;
        let (mut d, mut dd) = self.mean[j][i];
        for (h, &(pr, pi)) in self.harmonics.iter().zip(powers) {
            let [zr, zi, vr, vi] = h.deflection[j][i];
            d += pr * zi + pi * zr;
            dd += pr * vi + pi * vr;
        }
        (d, dd)
    }

    fn powers(&self, step: usize) -> Vec<(f64, f64)> {
        let cycle = step / self.steps_per_mesh_period;
        self.harmonics.iter().map(|h| complex_pow(h.lambda, cycle)).collect()
    }

    /// Force k δ + c δ̇ [N] of structural element `element` (one passed to
    /// [`TimeVaryingPeriodic::solve_observing`]) at global step `step`; `None` for an element that
    /// was not observed.
    pub fn element_force_at_step(&self, system: &System, step: usize, element: usize) -> Option<f64> {
        let slot = self.elements.iter().position(|&e| e == element)?;
        let (d, dd) = self.projection(step, &self.powers(step), system.meshes.len() + slot);
        let el = &system.elements[element];
        Some(el.stiffness_n_per_m * d + el.damping_ns_per_m * dd)
    }

    /// Mesh forces F_m = k̄ s_m(t) δ + c δ̇ at global step `step` (t = step Δt) into `out` [N].
    pub fn mesh_forces_at_step(&self, system: &System, step: usize, out: &mut [f64]) {
        let t = step as f64 * self.step_s();
        let powers = self.powers(step);
        for (m, o) in out.iter_mut().enumerate() {
            let (d, dd) = self.projection(step, &powers, m);
            let (e, de) = system.mesh_error(m, t);
            let mesh = &system.meshes[m];
            *o = mesh.stiffness_n_per_m * system.stiffness_factor(m, t) * (d + e)
                + mesh.damping_ns_per_m * (dd + de);
        }
    }

    /// Samples over one common period at every `stride`-th step, without the end point: times [s]
    /// and mesh forces (row per sample).
    pub fn sample_mesh_forces(&self, system: &System, stride: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
        let steps: Vec<usize> = (0..self.steps_per_period()).step_by(stride.max(1)).collect();
        let times = steps.iter().map(|&k| k as f64 * self.step_s()).collect();
        let forces = steps
            .iter()
            .map(|&k| {
                let mut f = vec![0.0; system.meshes.len()];
                self.mesh_forces_at_step(system, k, &mut f);
                f
            })
            .collect();
        (times, forces)
    }
}

/// A dense matrix with entries f(i, j).
fn matrix(rows: usize, cols: usize, f: impl Fn(usize, usize) -> f64) -> Matrix {
    let mut a = Matrix::zeros(rows, cols);
    for j in 0..cols {
        for i in 0..rows {
            a.set(i, j, f(i, j));
        }
    }
    a
}

/// λᵏ for a unit complex λ.
fn complex_pow(lambda: (f64, f64), k: usize) -> (f64, f64) {
    let angle = lambda.1.atan2(lambda.0) * k as f64;
    (angle.cos(), angle.sin())
}

/// x₀ with (I − Φ) x₀ = b.
fn periodic_start(phi: &Matrix, b: &[f64]) -> Result<Vec<f64>, SolveError> {
    let n = phi.rows();
    let a = matrix(n, n, |i, j| if i == j { 1.0 } else { 0.0 } - phi.get(i, j));
    let lu = Lu::new(&a).ok_or_else(singular)?;
    let mut x = b.to_vec();
    lu.solve_in_place(&mut x);
    Ok(x)
}

/// x₀ = x_r + i x_i with (λ I − Φ) x₀ = b_r + i b_i.
fn periodic_start_complex(
    phi: &Matrix,
    br: &[f64],
    bi: &[f64],
    lambda: (f64, f64),
) -> Result<(Vec<f64>, Vec<f64>), SolveError> {
    let n = phi.rows();
    let (c, s) = lambda;
    let a = matrix(2 * n, 2 * n, |i, j| {
        let (bi_, bj) = (i / n, j / n);
        let (ii, jj) = (i % n, j % n);
        let diag = if ii == jj { 1.0 } else { 0.0 };
        match (bi_, bj) {
            (0, 0) | (1, 1) => c * diag - phi.get(ii, jj),
            (0, 1) => -s * diag,
            _ => s * diag,
        }
    });
    let lu = Lu::new(&a).ok_or_else(singular)?;
    let mut x: Vec<f64> = br.iter().chain(bi).copied().collect();
    lu.solve_in_place(&mut x);
    let xi = x.split_off(n);
    Ok((x, xi))
}

fn singular() -> SolveError {
    SolveError::Singular {
        what: "periodicity (I − Φ)".into(),
        detail: " (a Floquet multiplier of the time-varying model equals the excitation's)".into(),
    }
}
