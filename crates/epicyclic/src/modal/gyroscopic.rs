//! Modes of a general epicyclic train (PLANETARY.md §5.3, §8): rigid-body modes removed first,
//! the gyroscopic eigenproblem for a turning carrier, and the mode classes.
//!
//! With S = M^{-1/2}, the rigid-body modes are the null space of S K S (K without the
//! centripetal term), reported at 0 Hz with their own class. The remaining modes are solved on
//! the M-orthogonal complement T (orthonormal in mass-weighted coordinates): at Ω_c = 0 the
//! symmetric problem `Tᵀ S K S T`; otherwise the state matrix
//! `[[0, I], [−Tᵀ S K_eff S T, −Tᵀ S C_eff S T]]` with C_eff = C + Ω_c G, whose eigenvalues
//! λ = iω (undamped) give the frequencies ω = Im λ > 0.
//!
//! Classes (§8.1 rule): the mass-weighted share of a mode group's motion on the central members'
//! x, y below 1e-7 → rotational; on their u, z below 1e-7 → translational; both → planet mode;
//! otherwise mixed. Groups join frequencies within 1e-8 relative. Translational modes at
//! Ω_c ≠ 0 split into a forward and a backward whirl (sense of the central members' orbit in the
//! carrier frame).

use super::ModalError;
use crate::assembly::System;
use crate::math::{general_eigen, symmetric_eigen, Complex, Matrix};
use std::f64::consts::TAU;

/// Class of a mode of an epicyclic train.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrainModeClass {
    /// Zero-frequency mechanism motion (fewer torsional references than the mobility).
    RigidBody,
    /// Central members only turn (and move axially): harmonic 0.
    Rotational,
    /// Central members only translate: harmonic ±1 (pairs at Ω_c = 0).
    Translational,
    /// Central members at rest: harmonics 2..N−2, multiplicity N − 3.
    Planet,
    /// None of these (unequal spacing, accidental degeneracy).
    Mixed,
}

/// Whirl sense of a translational mode in the carrier frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Whirl {
    /// Central members orbit CCW (with the carrier).
    Forward,
    /// Central members orbit CW.
    Backward,
}

/// One mode.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrainMode {
    /// Position in ascending order (0-based; rigid-body modes first).
    pub index: usize,
    /// Frequency ω [rad/s] (0 for rigid-body modes).
    pub frequency_rad_per_s: f64,
    /// Number of modes of its frequency group.
    pub multiplicity: usize,
    /// Index of its group.
    pub group: usize,
    /// Class of its group.
    pub class: TrainModeClass,
    /// Whirl of a translational mode at Ω_c ≠ 0.
    pub whirl: Option<Whirl>,
    /// Share of the group's kinetic energy on central x, y.
    pub central_translational: f64,
    /// Share on central u, z.
    pub central_rotational: f64,
    /// Mode shape φ over the n DOFs (row i is the DOF `System::dof_name(i)`), normalised to
    /// φᴴ M φ = 1 with its largest component real and positive. At Ω_c = 0 (and for rigid-body
    /// modes) it is real (imaginary parts exactly 0) and the shapes are M-orthonormal; at Ω_c ≠ 0
    /// it is the complex gyroscopic shape (q = Re(φ e^{iωt}) in the carrier frame). Not part of the
    /// JSON (`serde(skip)`).
    #[serde(skip)]
    pub shape: Vec<Complex>,
    /// Modal damping ratio ζ [-]: at Ω_c = 0 φᵀ C φ / (2ω) of the undamped mode (exact when C is
    /// diagonal in the modes, e.g. C = βK gives ζ = βω/2), at Ω_c ≠ 0 −Re λ / |λ| of the
    /// gyroscopic eigenvalue λ (which includes C). `None` for a rigid-body mode. Not part of the
    /// JSON.
    #[serde(skip)]
    pub damping_ratio: Option<f64>,
}

/// The modes of a train at one carrier speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrainModes {
    /// Carrier speed Ω_c [rad/s] of the system analysed.
    pub carrier_speed_rad_per_s: f64,
    /// Number of rigid-body modes.
    pub rigid_body: usize,
    /// All modes, ascending, rigid-body modes first.
    pub modes: Vec<TrainMode>,
    /// Largest |Re λ| / |λ| of the gyroscopic eigenvalues (0 at Ω_c = 0): round-off for an
    /// undamped, anchored or reduced train (P9).
    pub max_real_part_ratio: f64,
}

impl TrainMode {
    /// Frequency [Hz].
    pub fn frequency_hz(&self) -> f64 {
        self.frequency_rad_per_s / TAU
    }
}

/// Relative eigenvalue threshold for a rigid-body mode of S K S.
const RIGID_TOL: f64 = 1e-10;
/// Share below which a motion counts as absent (§8.1).
const SHARE_TOL: f64 = 1e-7;
/// Relative frequency tolerance of a group (§8.1).
const GROUP_TOL: f64 = 1e-8;

/// Modes of `system` (any topology; the star's fixed frame too).
pub fn train_modes(system: &System) -> Result<TrainModes, ModalError> {
    let n = system.dof_count();
    let s = inverse_sqrt_mass(system)?;
    let k0 = system.stiffness_at_rest();
    let reduced = scaled(&k0, &s);
    let (lam, psi) = symmetric_eigen(&reduced)
        .ok_or_else(|| super::eigen_failure(system, &reduced, "mass-normalised stiffness", "undamped"))?;
    let top = lam.iter().copied().fold(0.0, f64::max);
    let rigid: Vec<usize> = (0..n).filter(|&r| lam[r].abs() <= RIGID_TOL * top).collect();
    // the springs' own mechanisms are the rigid-body modes; more zeros are round-off of masses
    // and stiffnesses too far apart (a 1e300 N/m mesh made every other mode "rigid")
    let free = crate::diagnose::free_motion_count(system);
    // (a non-finite ω², an overflow of masses far apart, is named by the output guard below)
    if rigid.len() != free && lam.iter().all(|l| l.is_finite()) {
        let d = crate::diagnose::mass_scaled_diagnosis(system, (&lam, &psi), free, RIGID_TOL);
        return Err(ModalError::NotPositiveDefinite { eigenvalue: lam[0], diagnosis: d.message });
    }
    let flex: Vec<usize> = (0..n).filter(|r| !rigid.contains(r)).collect();
    let speed = system.frame.as_ref().and_then(|f| f.body_speed_rad_per_s.first().copied()).unwrap_or(0.0);
    let mut raw: Vec<RawMode> = Vec::new();
    let mut max_re = 0.0;
    if system.is_symmetric() && speed == 0.0 {
        for &r in &flex {
            if lam[r] < 0.0 {
                let d = crate::diagnose::mass_scaled_diagnosis(system, (&lam, &psi), free, RIGID_TOL);
                return Err(ModalError::NotPositiveDefinite { eigenvalue: lam[r], diagnosis: d.message });
            }
            let w = lam[r].sqrt();
            let v = real_shape(&s, &psi, r);
            let zeta = modal_damping(system.damping_eff(), &v, w);
            raw.push(RawMode { w, shape: v, zeta: Some(zeta) });
        }
    } else {
        max_re = gyroscopic(system, &s, (&lam, &psi), &flex, &mut raw)?;
    }
    raw.sort_by(|a, b| a.w.total_cmp(&b.w));
    let mut modes: Vec<TrainMode> = Vec::new();
    for (i, &r) in rigid.iter().enumerate() {
        modes.push(TrainMode {
            index: i,
            frequency_rad_per_s: 0.0,
            multiplicity: rigid.len(),
            group: 0,
            class: TrainModeClass::RigidBody,
            whirl: None,
            central_translational: 0.0,
            central_rotational: 1.0,
            shape: real_shape(&s, &psi, r),
            damping_ratio: None,
        });
    }
    classify_groups(system, &raw, speed, !rigid.is_empty(), &mut modes);
    super::check_finite_modes(modes.iter().map(|m| (m.frequency_rad_per_s, m.damping_ratio, &[][..])))?;
    if let Some(m) = modes.iter().find(|m| m.shape.iter().any(|z| !(z.re.is_finite() && z.im.is_finite()))) {
        return Err(ModalError::NonFinite(format!(
            "the mode shape of mode {} (natural frequency {} rad/s): check for a mass or stiffness many orders of magnitude from the others",
            m.index + 1,
            m.frequency_rad_per_s
        )));
    }
    Ok(TrainModes {
        carrier_speed_rad_per_s: speed,
        rigid_body: rigid.len(),
        modes,
        max_real_part_ratio: max_re,
    })
}

/// A mode before classification: frequency [rad/s], shape, damping ratio.
struct RawMode {
    w: f64,
    shape: Vec<Complex>,
    zeta: Option<f64>,
}

/// φ = S ψ_r of column r of the orthonormal basis ψ of S K S: M-orthonormal, real; the sign
/// making its largest component positive.
fn real_shape(s: &[f64], psi: &Matrix, r: usize) -> Vec<Complex> {
    let v: Vec<f64> = (0..s.len()).map(|i| s[i] * psi.get(i, r)).collect();
    let big = v.iter().copied().fold(0.0_f64, |a, x| if x.abs() > a.abs() { x } else { a });
    let sign = if big < 0.0 { -1.0 } else { 1.0 };
    v.iter().map(|&x| Complex { re: sign * x, im: 0.0 }).collect()
}

/// ζ = φᵀ C φ / (2ω) of a real, M-normalised shape.
fn modal_damping(c: &Matrix, phi: &[Complex], w: f64) -> f64 {
    let n = phi.len();
    let mut q = 0.0;
    for j in 0..n {
        for i in 0..n {
            q += phi[i].re * c.get(i, j) * phi[j].re;
        }
    }
    q / (2.0 * w)
}

/// φ scaled to φᴴ M φ = 1 and turned so that its largest component is real and positive.
fn normalised(system: &System, phi: Vec<Complex>) -> Vec<Complex> {
    let norm: f64 = phi.iter().zip(&system.mass).map(|(z, m)| m * z.norm_sqr()).sum::<f64>().sqrt();
    let Some(at) = (0..phi.len()).max_by(|&i, &j| phi[i].norm_sqr().total_cmp(&phi[j].norm_sqr())) else {
        return phi;
    };
    let a = phi[at].abs();
    if norm == 0.0 || a == 0.0 {
        return phi;
    }
    // multiply by conj(φ_at)/|φ_at| / norm; the largest entry is then |φ_at|/norm, exactly real
    let (cr, ci) = (phi[at].re / (a * norm), -phi[at].im / (a * norm));
    let mut out: Vec<Complex> =
        phi.iter().map(|z| Complex { re: z.re * cr - z.im * ci, im: z.re * ci + z.im * cr }).collect();
    out[at] = Complex { re: a / norm, im: 0.0 };
    out
}

fn inverse_sqrt_mass(system: &System) -> Result<Vec<f64>, ModalError> {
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

fn scaled(a: &Matrix, s: &[f64]) -> Matrix {
    let n = s.len();
    let mut out = Matrix::zeros(n, n);
    for j in 0..n {
        for i in 0..n {
            out.set(i, j, s[i] * a.get(i, j) * s[j]);
        }
    }
    out
}

/// Tᵀ A T for the columns `cols` of the orthonormal basis `psi`.
fn project(a: &Matrix, psi: &Matrix, cols: &[usize]) -> Matrix {
    let n = psi.rows();
    let r = cols.len();
    let mut at = Matrix::zeros(n, r);
    for (c, &col) in cols.iter().enumerate() {
        for i in 0..n {
            let v: f64 = (0..n).map(|k| a.get(i, k) * psi.get(k, col)).sum();
            at.set(i, c, v);
        }
    }
    let mut out = Matrix::zeros(r, r);
    for (a_idx, &ca) in cols.iter().enumerate() {
        for b in 0..r {
            out.set(a_idx, b, (0..n).map(|i| psi.get(i, ca) * at.get(i, b)).sum());
        }
    }
    out
}

/// Gyroscopic modes on the complement of the rigid modes; returns max |Re λ|/|λ|_max.
///
/// In the at-rest modal coordinates η (q = S ψ η, ψᵀ S K S ψ = Ω₀²) the state `(Ω₀ η, η̇)` obeys
/// `[[0, Ω₀], [−K̂_eff Ω₀⁻¹, −Ĉ_eff]]`: every entry is of the size of a frequency instead of ω²,
/// so the eigenvalues are accurate to about ε ω_max (as `damped.rs` does for Ω_c = 0).
fn gyroscopic(
    system: &System,
    s: &[f64],
    (lam, psi): (&[f64], &Matrix),
    flex: &[usize],
    out: &mut Vec<RawMode>,
) -> Result<f64, ModalError> {
    let n = system.dof_count();
    let r = flex.len();
    let k = project(&scaled(system.stiffness_eff(), s), psi, flex);
    let c = project(&scaled(system.damping_eff(), s), psi, flex);
    let w0: Vec<f64> = flex.iter().map(|&f| lam[f].max(0.0).sqrt()).collect();
    if let Some(i) = w0.iter().position(|&w| w == 0.0) {
        let free = n - r;
        let d = crate::diagnose::mass_scaled_diagnosis(system, (lam, psi), free, RIGID_TOL);
        return Err(ModalError::NotPositiveDefinite { eigenvalue: lam[flex[i]], diagnosis: d.message });
    }
    let mut a = Matrix::zeros(2 * r, 2 * r);
    for i in 0..r {
        a.set(i, r + i, w0[i]);
        for (j, wj) in w0.iter().enumerate() {
            a.set(r + i, j, -k.get(i, j) / wj);
            a.set(r + i, r + j, -c.get(i, j));
        }
    }
    let evd = general_eigen(&a)
        .ok_or_else(|| super::eigen_failure(system, &a, "gyroscopic state", "gyroscopic"))?;
    let top = evd.values.iter().map(|z| z.abs()).fold(0.0, f64::max);
    let mut max_re: f64 = 0.0;
    for (lam, v) in evd.values.iter().zip(&evd.vectors) {
        max_re = max_re.max(lam.re.abs() / top.max(f64::MIN_POSITIVE));
        if lam.im <= 0.0 {
            continue;
        }
        // physical shape φ = S ψ η with η = z₁ / Ω₀
        let phi = (0..n)
            .map(|i| {
                let (re, im) = flex.iter().enumerate().fold((0.0, 0.0), |(re, im), (c, &col)| {
                    let t = psi.get(i, col) / w0[c];
                    (re + t * v[c].re, im + t * v[c].im)
                });
                Complex { re: s[i] * re, im: s[i] * im }
            })
            .collect();
        let zeta = -lam.re / lam.abs().max(f64::MIN_POSITIVE);
        out.push(RawMode { w: lam.im, shape: normalised(system, phi), zeta: Some(zeta) });
    }
    Ok(max_re)
}

/// Central (x, y) and (u, z) kinetic shares of a group of shapes (each normalised to φᴴ M φ = 1).
fn shares(system: &System, shapes: &[&Vec<Complex>]) -> (f64, f64) {
    let (mut xy, mut uz, mut total) = (0.0, 0.0, 0.0);
    for phi in shapes {
        let norm: f64 = phi.iter().zip(&system.mass).map(|(z, m)| m * z.norm_sqr()).sum();
        for b in &system.bodies {
            for (l, d) in b.dofs.iter().enumerate() {
                if let Some(i) = *d {
                    let e = system.mass[i] * phi[i].norm_sqr() / norm;
                    total += e;
                    if b.role.is_central() {
                        if l == 1 || l == 2 {
                            xy += e;
                        } else {
                            uz += e;
                        }
                    }
                }
            }
        }
    }
    (xy / total, uz / total)
}

/// Whirl sense from the central members' orbits: x = Re(X e^{iωt}), y = Re(Y e^{iωt}) turns CCW
/// when Im(X̄ Y) < 0.
fn whirl(system: &System, phi: &[Complex]) -> Whirl {
    let mut s = 0.0;
    for b in system.bodies.iter().filter(|b| b.role.is_central()) {
        if let (Some(x), Some(y)) = (b.dofs[1], b.dofs[2]) {
            let (xr, xi, yr, yi) = (phi[x].re, phi[x].im, phi[y].re, phi[y].im);
            s += b.mass_kg * (xr * yi - xi * yr);
        }
    }
    if s < 0.0 {
        Whirl::Forward
    } else {
        Whirl::Backward
    }
}

fn classify_groups(
    system: &System,
    raw: &[RawMode],
    speed: f64,
    has_rigid: bool,
    modes: &mut Vec<TrainMode>,
) {
    let mut start = 0;
    let mut group = usize::from(has_rigid);
    while start < raw.len() {
        let w0 = raw[start].w;
        let end =
            (start..raw.len()).find(|&r| (raw[r].w - w0).abs() > GROUP_TOL * raw[r].w).unwrap_or(raw.len());
        let shapes: Vec<&Vec<Complex>> = raw[start..end].iter().map(|m| &m.shape).collect();
        let (xy, uz) = shares(system, &shapes);
        let class = match (xy <= SHARE_TOL, uz <= SHARE_TOL) {
            (true, true) => TrainModeClass::Planet,
            (true, false) => TrainModeClass::Rotational,
            (false, true) => TrainModeClass::Translational,
            (false, false) => TrainModeClass::Mixed,
        };
        for m in &raw[start..end] {
            let whirl =
                (class == TrainModeClass::Translational && speed != 0.0).then(|| whirl(system, &m.shape));
            modes.push(TrainMode {
                index: modes.len(),
                frequency_rad_per_s: m.w,
                multiplicity: end - start,
                group,
                class,
                whirl,
                central_translational: xy,
                central_rotational: uz,
                shape: m.shape.clone(),
                damping_ratio: m.zeta,
            });
        }
        group += 1;
        start = end;
    }
}
