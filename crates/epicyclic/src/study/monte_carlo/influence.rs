//! The influence map (MONTECARLO.md §2.1–§2.2): one harmonic solve per excitation frequency turns
//! every error source into the complex mesh-force influence H_mj, so that a sample's mesh forces
//! are `F_m(θ) = F̄_m + Σ_j Re(H_mj w_j e^{i n_j θ})`, θ = Ω₀ t, exactly for the linear model.
//!
//! The error projection is read off the assembled mesh vectors: a vector source of body b enters
//! mesh m with `ψ_mj = σ (g_x − i g_y)`, (g_x, g_y) being the body's x, y entries of g_m (this is
//! MODEL.md §5.2 with its signs and c_k), a constant with `ψ = c_k = cos β_b` of the stage, the
//! direct offset with ψ = 1 on its own mesh.

use super::sources::{GearKind, Source, SourceType};
use super::ErrorModel;
use crate::assembly::{assemble, BodyRole, System};
use crate::gear::Flank;
use crate::math::{Lu, Matrix};
use crate::model::GearTrain;

/// Why a model cannot be studied by the influence method.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InfluenceError {
    /// A model field makes the train nonlinear or time-varying.
    #[error("{field} = {value}: Monte Carlo needs {expected}")]
    NotLinear {
        /// Offending model field.
        field: String,
        /// Its value as written.
        value: String,
        /// What is needed.
        expected: String,
    },
    /// The model does not assemble.
    #[error("the model does not assemble: {0}")]
    Assembly(String),
    /// A dynamic stiffness is singular.
    #[error("the dynamic stiffness is singular at harmonic {harmonic} (an undamped resonance)")]
    Singular {
        /// Harmonic number n of Ω₀.
        harmonic: i64,
    },
    /// A source's body is not in the system.
    #[error("source {0} has no body in the assembled system")]
    MissingBody(String),
    /// The exact periodic solve of a planetary train fails.
    #[error("the exact periodic solve fails: {0}")]
    Solve(String),
    /// A rotor's speed is too high a multiple of the common base frequency to grid.
    #[error(
        "rotor {rotor} turns at {ratio} of the input speed relative to the carrier, harmonic {harmonic} of the \
         common base frequency: Monte Carlo grids harmonics up to {limit} (n_t = 8 n_max points per period); \
         tooth counts with common factors give a higher base frequency"
    )]
    Harmonics {
        /// Rotor name.
        rotor: String,
        /// Its speed ratio relative to the carrier, as a fraction of the input speed.
        ratio: String,
        /// Its harmonic number n of Ω₀.
        harmonic: i64,
        /// The largest accepted.
        limit: u32,
    },
}

/// The influence of one source on every mesh.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Column {
    /// The source.
    pub source: Source,
    /// Signed harmonic number n_j of Ω₀ (0 for fixed vectors and constants).
    pub harmonic: i64,
    /// Coefficient slot: 0 = the constant A₀, h ≥ 1 = the h-th entry of [`InfluenceMap::harmonics`].
    pub slot: usize,
    /// H_mj per mesh [N per m of error], (re, im).
    pub influence: Vec<(f64, f64)>,
    /// ψ_mj per mesh: the error of mesh m is Re(ψ_mj w_j e^{i n_j θ}) [m per m], (re, im).
    pub projection: Vec<(f64, f64)>,
}

/// A stage as the map sees it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StageMap {
    /// Name.
    pub name: String,
    /// Mesh indices in star order.
    pub meshes: Vec<usize>,
}

/// Everything a sample needs: mean forces, influence columns, the harmonic set and the grid.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct InfluenceMap {
    /// Mean mesh forces F̄_m of the error-free train [N].
    pub mean_force_n: Vec<f64>,
    /// Distinct |n| > 0 in increasing order (default 1, 4, 8).
    pub harmonics: Vec<u32>,
    /// Stages.
    pub stages: Vec<StageMap>,
    /// Columns of the influential sources, in source-id order.
    pub columns: Vec<Column>,
    /// Sources dropped as absorbed: (label, max |H| relative to the rigid-mesh force k|ψ|).
    pub absorbed: Vec<(String, f64)>,
    /// Fundamental Ω₀ [rad/s] (signed with the input speed): θ = Ω₀ t.
    pub fundamental_rad_per_s: f64,
}

/// One source's solved influence before the map is put together.
pub(super) struct Solved {
    /// The source.
    pub(super) source: Source,
    /// Signed harmonic number n_j of Ω₀.
    pub(super) harmonic: i64,
    /// ψ_mj per mesh (re, im).
    pub(super) projection: Vec<(f64, f64)>,
    /// H_mj per mesh (re, im).
    pub(super) influence: Vec<(f64, f64)>,
}

/// A source column counts as absorbed when its largest |H_mj| is below this fraction of the
/// force a rigidly held mesh would see, max k_m |ψ_mj| (MC19 states zero to 1e-12 relative).
const ABSORBED: f64 = 1e-10;

/// The model fields that must be linear and time-invariant, checked one by one so the error
/// names the field.
pub fn check_linear(train: &GearTrain) -> Result<(), InfluenceError> {
    for (k, s) in train.stages.iter().enumerate() {
        if !s.law.is_linear() {
            return Err(InfluenceError::NotLinear {
                field: format!("stage{}.law", k + 1),
                value: format!("{:?}", s.law).split([' ', '{', '(']).next().unwrap_or("").to_string(),
                expected: "the linear mesh law (superposition of error influences)".into(),
            });
        }
        if s.stiffness_model != crate::mesh::StiffnessModel::Constant {
            return Err(InfluenceError::NotLinear {
                field: format!("stage{}.stiffness_model", k + 1),
                value: format!("\"{:?}\"", s.stiffness_model),
                expected: "constant stiffness (\"Constant\")".into(),
            });
        }
    }
    for (field, v) in
        [("operating.speed_ramp_s", train.speed_ramp_s), ("operating.torque_ramp_s", train.torque_ramp_s)]
    {
        if let Some(v) = v {
            return Err(InfluenceError::NotLinear {
                field: field.into(),
                value: format!("{v} s"),
                expected: "constant speed and torque (omit the ramp)".into(),
            });
        }
    }
    Ok(())
}

/// The train with every deterministic error zero (its system gives F̄ and the matrices).
fn error_free(train: &GearTrain) -> GearTrain {
    let mut t = train.clone();
    let zero = |b: &mut crate::model::BodyModel| b.errors = crate::model::BodyErrors::NONE;
    zero(&mut t.ring);
    zero(&mut t.sun);
    t.small_stars.iter_mut().chain(t.large_stars.iter_mut()).for_each(zero);
    for s in &mut t.stages {
        s.extra_error_m.iter_mut().for_each(|e| *e = 0.0);
    }
    t
}

fn system_body(system: &System, s: &Source) -> Option<usize> {
    let role = match s.body.kind {
        GearKind::Ring => BodyRole::Ring,
        GearKind::Sun => BodyRole::Sun,
        GearKind::SmallStar => BodyRole::SmallStar(s.body.star),
        GearKind::LargeStar => BodyRole::LargeStar(s.body.star),
        GearKind::Planet | GearKind::Carrier => return None,
    };
    system.bodies.iter().position(|b| b.role == role)
}

/// ψ_mj of source `s` on every mesh (re, im).
fn projection(system: &System, train: &GearTrain, s: &Source) -> Result<Vec<(f64, f64)>, InfluenceError> {
    let b = system_body(system, s).ok_or_else(|| InfluenceError::MissingBody(s.label()))?;
    let first = system.bodies[b].first_dof;
    let entry = |g: &crate::assembly::SparseVector, dof: usize| {
        g.entries.iter().filter(|(i, _)| *i == dof).map(|(_, v)| v).sum::<f64>()
    };
    let sigma = train.error_sign;
    let psi = system
        .meshes
        .iter()
        .map(|mesh| {
            let in_mesh = mesh.g.entries.iter().any(|(i, _)| (first..first + 4).contains(i));
            let c = train.stages[mesh.stage].mesh.flank(Flank::Drive).base_helix_angle_rad.cos();
            let own = mesh.star == s.body.star
                && match s.body.kind {
                    GearKind::SmallStar => mesh.stage == 0,
                    GearKind::LargeStar => mesh.stage == 1,
                    _ => false,
                };
            match s.kind {
                _ if !in_mesh => (0.0, 0.0),
                SourceType::Eccentricity | SourceType::Runout | SourceType::Installation => {
                    (sigma * entry(&mesh.g, first + 1), -sigma * entry(&mesh.g, first + 2))
                }
                SourceType::BasePitch | SourceType::Profile => (c, 0.0),
                SourceType::Timing => (if own { c } else { 0.0 }, 0.0),
                SourceType::DirectOffset => (if own { 1.0 } else { 0.0 }, 0.0),
                SourceType::PinRadial | SourceType::PinTangential => (0.0, 0.0),
            }
        })
        .collect();
    Ok(psi)
}

/// The real 2n form of Z(ω) = K − ω²M + iωC.
fn dynamic_stiffness(system: &System, w: f64) -> Matrix {
    let n = system.dof_count();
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
    a
}

/// H_mj for every mesh from ψ_mj at ω: q̂ = −Z⁻¹ Σ_m (k_m + iωc_m) ψ_m g_m,
/// H_m = (k_m + iωc_m)(g_m·q̂ + ψ_m).
fn influence(system: &System, lu: &Lu, w: f64, psi: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let n = system.dof_count();
    let mut rhs = vec![0.0; 2 * n];
    for (mesh, &(pr, pi)) in system.meshes.iter().zip(psi) {
        let (k, c) = (mesh.stiffness_n_per_m, mesh.damping_ns_per_m * w);
        let (re, im) = rhs.split_at_mut(n);
        mesh.g.axpy(-(k * pr - c * pi), re);
        mesh.g.axpy(-(k * pi + c * pr), im);
    }
    lu.solve_in_place(&mut rhs);
    let (qr, qi) = rhs.split_at(n);
    system
        .meshes
        .iter()
        .zip(psi)
        .map(|(mesh, &(pr, pi))| {
            let (dr, di) = (mesh.g.dot(qr) + pr, mesh.g.dot(qi) + pi);
            let (k, c) = (mesh.stiffness_n_per_m, mesh.damping_ns_per_m * w);
            (k * dr - c * di, k * di + c * dr)
        })
        .collect()
}

/// Harmonic number of each rotor: ratio_r / (Ω₀/Ω_I).
fn rotor_harmonics(system: &System) -> Vec<i64> {
    let ratios: Vec<(i64, i64)> = system.rotors.iter().map(|r| (r.ratio_num, r.ratio_den)).collect();
    let f = crate::solve::fundamental_ratio(&ratios);
    system.rotors.iter().map(|r| (r.ratio() / f).round() as i64).collect()
}

impl InfluenceMap {
    /// The precompute of §2.2 for `train` and the sources of `model`.
    pub fn new(train: &GearTrain, model: &ErrorModel) -> Result<Self, InfluenceError> {
        check_linear(train)?;
        let train = error_free(train);
        let system = assemble(&train).map_err(|e| InfluenceError::Assembly(e.to_string()))?;
        let rotor_n = rotor_harmonics(&system);
        let ratios: Vec<(i64, i64)> = system.rotors.iter().map(|r| (r.ratio_num, r.ratio_den)).collect();
        let fundamental = system.drive.speed_rad_per_s * crate::solve::fundamental_ratio(&ratios);
        let mean_force_n = mean_forces(&system)?;
        let mut pending = Vec::new();
        for s in &model.sources {
            let b = system_body(&system, s).ok_or_else(|| InfluenceError::MissingBody(s.label()))?;
            let n = if s.kind.rotates() { rotor_n[system.bodies[b].rotor] } else { 0 };
            pending.push((s.clone(), n, projection(&system, &train, s)?));
        }
        let mut freqs: Vec<i64> = pending.iter().map(|p| p.1).collect();
        freqs.sort_unstable();
        freqs.dedup();
        let mut solved = Vec::new();
        for &n in &freqs {
            let w = n as f64 * fundamental;
            let lu =
                Lu::new(&dynamic_stiffness(&system, w)).ok_or(InfluenceError::Singular { harmonic: n })?;
            for (source, _, psi) in pending.iter().filter(|p| p.1 == n) {
                let h = influence(&system, &lu, w, psi);
                solved.push(Solved {
                    source: source.clone(),
                    harmonic: n,
                    projection: psi.clone(),
                    influence: h,
                });
            }
        }
        Ok(Self::from_solved(mean_force_n, &system, solved, fundamental))
    }

    /// The map from every source's solved influence (in solve order): absorbed columns dropped
    /// (listed in that order), the harmonic set and slots, the columns in source-id order.
    /// The stages and the mesh stiffnesses (for the absorbed-column test) come from `system`.
    pub(super) fn from_solved(
        mean_force_n: Vec<f64>,
        system: &System,
        solved: Vec<Solved>,
        fundamental: f64,
    ) -> Self {
        let stiffness_n_per_m: Vec<f64> = system.meshes.iter().map(|m| m.stiffness_n_per_m).collect();
        let stages: Vec<StageMap> = system
            .stages
            .iter()
            .map(|s| StageMap { name: s.name.clone(), meshes: s.meshes.clone() })
            .collect();
        let mut columns = Vec::new();
        let mut absorbed = Vec::new();
        for Solved { source, harmonic, projection, influence: h } in solved {
            let rigid = stiffness_n_per_m
                .iter()
                .zip(&projection)
                .map(|(k, p)| k * p.0.hypot(p.1))
                .fold(0.0, f64::max);
            let largest = h.iter().map(|z| z.0.hypot(z.1)).fold(0.0, f64::max);
            if largest <= ABSORBED * rigid || rigid == 0.0 {
                absorbed.push((source.label(), if rigid > 0.0 { largest / rigid } else { 0.0 }));
            } else {
                columns.push(Column { source, harmonic, slot: 0, influence: h, projection });
            }
        }
        let mut harmonics: Vec<u32> =
            columns.iter().filter(|c| c.harmonic != 0).map(|c| c.harmonic.unsigned_abs() as u32).collect();
        harmonics.sort_unstable();
        harmonics.dedup();
        for c in &mut columns {
            c.slot = match c.harmonic {
                0 => 0,
                n => 1 + harmonics.iter().position(|&h| h == n.unsigned_abs() as u32).unwrap_or(0),
            };
        }
        columns.sort_by_key(|c| c.source.id);
        Self { mean_force_n, harmonics, stages, columns, absorbed, fundamental_rad_per_s: fundamental }
    }

    /// Number of meshes.
    pub fn mesh_count(&self) -> usize {
        self.mean_force_n.len()
    }

    /// Real coefficients per mesh: A₀, then (Re C_n, Im C_n) per harmonic.
    pub fn coefficient_count(&self) -> usize {
        1 + 2 * self.harmonics.len()
    }

    /// Grid size n_t = max(32, 8 n_max) rounded up to a power of two (§2.4).
    pub fn grid_points(&self) -> usize {
        let nmax = self.harmonics.last().copied().unwrap_or(0) as usize;
        (8 * nmax).max(32).next_power_of_two()
    }

    /// c = c̄ + T x: the coefficients of every mesh force for the source values `w` (one
    /// (X, Y) or (x, 0) per column, in metres), written into `out` (mesh-major, length
    /// meshes × [`coefficient_count`](Self::coefficient_count)).
    pub fn coefficients_into(&self, w: &[(f64, f64)], out: &mut [f64]) {
        let nc = self.coefficient_count();
        out.iter_mut().for_each(|v| *v = 0.0);
        for (m, f) in self.mean_force_n.iter().enumerate() {
            out[m * nc] = *f;
        }
        for (col, &(x, y)) in self.columns.iter().zip(w) {
            if x == 0.0 && y == 0.0 {
                continue;
            }
            let conj = if col.harmonic < 0 { -1.0 } else { 1.0 };
            for (m, &(hr, hi)) in col.influence.iter().enumerate() {
                // H w, conjugated for negative harmonics
                let (re, im) = (hr * x - hi * y, conj * (hr * y + hi * x));
                if col.slot == 0 {
                    out[m * nc] += re;
                } else {
                    let base = m * nc + 2 * col.slot - 1;
                    out[base] += re;
                    out[base + 1] += im;
                }
            }
        }
    }

    /// The deterministic errors of `train` as source values, one per column (MC2 runs MODEL.md's
    /// default errors through this path).
    pub fn inputs_of(&self, train: &GearTrain) -> Vec<(f64, f64)> {
        self.columns
            .iter()
            .map(|c| {
                let s = &c.source;
                let body = match s.body.kind {
                    GearKind::Ring => &train.ring,
                    GearKind::Sun => &train.sun,
                    GearKind::SmallStar => &train.small_stars[s.body.star],
                    GearKind::LargeStar => &train.large_stars[s.body.star],
                    GearKind::Planet | GearKind::Carrier => return (0.0, 0.0),
                };
                let e = &body.errors;
                let polar = |r: f64, p: f64| (r * p.cos(), r * p.sin());
                match s.kind {
                    SourceType::Eccentricity => polar(e.eccentricity_m, e.eccentricity_phase_rad),
                    SourceType::Runout => polar(e.runout_m, e.runout_phase_rad),
                    SourceType::Installation => polar(e.installation_m, e.installation_phase_rad),
                    SourceType::BasePitch => (e.base_pitch_m, 0.0),
                    SourceType::Profile => (e.profile_m, 0.0),
                    SourceType::Timing => (0.0, 0.0),
                    SourceType::DirectOffset => {
                        let stage = if s.body.kind == GearKind::SmallStar { 0 } else { 1 };
                        (train.stages[stage].extra_error_m[s.body.star], 0.0)
                    }
                    SourceType::PinRadial | SourceType::PinTangential => (0.0, 0.0),
                }
            })
            .collect()
    }
}

/// F̄_m = k_m g_mᵀ K⁻¹ F₀.
fn mean_forces(system: &System) -> Result<Vec<f64>, InfluenceError> {
    let lu = Lu::new(&system.stiffness).ok_or(InfluenceError::Singular { harmonic: 0 })?;
    let mut q = system.load_vector();
    lu.solve_in_place(&mut q);
    Ok(system.meshes.iter().map(|m| m.stiffness_n_per_m * m.g.dot(&q)).collect())
}
