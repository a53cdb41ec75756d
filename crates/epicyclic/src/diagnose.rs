//! Mechanism diagnosis: why a stiffness matrix cannot be solved, in words.
//!
//! Every DOF of the lumped model is a length (u = r_b θ, x, y, z in metres), so K [N/m] can be
//! judged as it stands. Its eigenvalues λ₁ ≤ … ≤ λ_n and orthonormal eigenvectors tell:
//!
//! * **a mechanism** when the springs' topology leaves a motion free: K rebuilt with every
//!   stiffness set to 1 has a null eigenvector (eigenvalue ≤ [`NULL_RATIO`] of its largest). That
//!   eigenvector is a motion that deforms no spring. It is named body by body (which bodies turn, move
//!   radially or axially) with the model fields that would hold it: the DOFs of the motion that
//!   have no spring to ground.
//! * **a near-singular matrix** when λ_n / λ₁ > [`MAX_CONDITION`] (or K is not positive
//!   definite in floating point): the softest and the stiffest motion are named, with the
//!   stiffest spring of the model.
//!
//! [`check_stiffness`] is called by the assembly, so every path (statics, periodic, time
//! integration, modal) meets it before it solves.

use crate::assembly::{BodyRole, ElementKind, System, LOCAL_DOFS};
use crate::math::{symmetric_eigen, Matrix};
use crate::model::human_number;

/// An eigenvalue of the unit-stiffness matrix below this fraction of its largest is zero: its
/// entries are geometric factors of order 1 (the smallest, sin² of a base helix angle, is above
/// 1e-3), and the eigen-solver's error is about n ε ≈ 1e-13 for n ≤ 520 DOFs.
pub const NULL_RATIO: f64 = 1e-12;

/// The largest condition number accepted: with ε ≈ 1.1e-16 a solve keeps about
/// −log₁₀(ε κ) ≈ 3 significant digits at 1e13, which is what the load-sharing outputs print.
pub const MAX_CONDITION: f64 = 1e13;

/// Share of a motion's squared amplitude below which a DOF is not mentioned.
const MENTION: f64 = 0.01;

/// Why K cannot be solved, with the sentence for the user.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct StiffnessDiagnosis {
    /// Condition number λ_n / λ₁ (infinite for a mechanism).
    pub condition: f64,
    /// Fields that would hold the free motion (empty for a near-singular matrix).
    pub fields: Vec<String>,
    /// The full explanation: the motion in words and what to set.
    pub message: String,
}

/// Checks that K of `system` is positive definite and well conditioned; otherwise names the
/// motion that meets no spring (or the spread of stiffnesses) and the fields that would fix it.
pub fn check_stiffness(system: &System) -> Result<(), StiffnessDiagnosis> {
    let k = &system.stiffness;
    if k.as_slice().iter().any(|v| !v.is_finite()) {
        return Err(StiffnessDiagnosis {
            condition: f64::INFINITY,
            fields: Vec::new(),
            message: format!(
                "the stiffness matrix has non-finite entries: the stiffest spring is {}",
                stiffest_spring(system)
            ),
        });
    }
    if let Some(d) = mechanism_of_topology(system) {
        return Err(d);
    }
    let cholesky_ok = crate::math::is_positive_definite(k);
    let Some((values, vectors)) = symmetric_eigen(k) else {
        return if cholesky_ok { Ok(()) } else { Err(near_singular(system, f64::INFINITY, String::new())) };
    };
    let n = values.len();
    let (lo, hi, typical) = (values[0], values[n - 1], values[n / 2]);
    let condition = if lo > 0.0 { hi / lo } else { f64::INFINITY };
    if cholesky_ok && condition <= MAX_CONDITION {
        return Ok(());
    }
    let stiff = describe_motion(system, &column(&vectors, n - 1));
    // when the largest eigenvalue dwarfs the median one, the small ones are its round-off
    let motions = if typical > 0.0 && hi / typical <= MAX_CONDITION {
        format!("Softest motion: {}. Stiffest motion: {stiff}", describe_motion(system, &column(&vectors, 0)))
    } else {
        format!("Stiffest motion: {stiff}")
    };
    Err(near_singular(system, condition, motions))
}

/// The free motions of the spring topology alone: K rebuilt with every spring and mesh of non-zero
/// stiffness set to 1 N/m keeps the geometry (the g vectors, entries of order 1) and loses the
/// magnitudes, so its null space is exactly the mechanisms, free of the round-off of stiffnesses
/// that span many decades.
fn mechanism_of_topology(system: &System) -> Option<StiffnessDiagnosis> {
    let n = system.dof_count();
    let mut unit = Matrix::zeros(n, n);
    let vectors = system
        .elements
        .iter()
        .filter(|e| e.stiffness_n_per_m != 0.0)
        .map(|e| &e.g)
        .chain(system.meshes.iter().filter(|m| m.stiffness_n_per_m != 0.0).map(|m| &m.g));
    for g in vectors {
        for &(i, gi) in &g.entries {
            for &(j, gj) in &g.entries {
                unit.add(i, j, gi * gj);
            }
        }
    }
    let (values, modes) = symmetric_eigen(&unit)?;
    let top = values.last().copied().unwrap_or(0.0).max(f64::MIN_POSITIVE);
    let null = values.iter().take_while(|&&v| v <= NULL_RATIO * top).count();
    (null > 0).then(|| mechanism(system, &modes, null))
}

fn near_singular(system: &System, condition: f64, motions: String) -> StiffnessDiagnosis {
    StiffnessDiagnosis {
        condition,
        fields: Vec::new(),
        message: format!(
            "the stiffness matrix is near-singular: {}, more than double precision can resolve (at most 1e13). {motions}; the stiffest spring is {}",
            if condition.is_finite() {
                format!("its stiffest and softest motions differ by a factor {} (condition number)", human_number(condition))
            } else {
                "it is not positive definite in floating point (condition number beyond 1e16)".to_string()
            },
            stiffest_spring(system)
        ),
    }
}

fn column(vectors: &Matrix, j: usize) -> Vec<f64> {
    (0..vectors.rows()).map(|i| vectors.get(i, j)).collect()
}

/// The diagnosis of the `count` lowest (free) motions. Several free motions are described
/// together through the diagonal of their projector Σ_j v_j v_jᵀ, which does not depend on the
/// basis the eigen-solver happens to return.
fn mechanism(system: &System, vectors: &Matrix, count: usize) -> StiffnessDiagnosis {
    let n = vectors.rows();
    let combined: Vec<f64> =
        (0..n).map(|i| (0..count).map(|j| vectors.get(i, j).powi(2)).sum::<f64>().sqrt()).collect();
    let words = describe_motion(system, &combined);
    let fields = holding_fields(system, &combined);
    let motions = if count == 1 {
        format!("a mechanism, a motion that deforms no spring: {words}")
    } else {
        format!("{count} mechanisms, motions that deform no spring, together: {words}")
    };
    let fix = if fields.is_empty() {
        "check the supports, shafts and anchor".to_string()
    } else {
        format!("to hold it, set {}", fields.join(", or "))
    };
    StiffnessDiagnosis {
        condition: f64::INFINITY,
        fields,
        message: format!("the stiffness matrix is singular: the model has {motions}; {fix}"),
    }
}

/// The model-file name of a body's support section (`ring`, `sun`, `small_star`, `large_star`).
fn support_key(system: &System, body: usize) -> String {
    match system.bodies[body].role {
        BodyRole::Ring => "ring".into(),
        BodyRole::Sun => "sun".into(),
        BodyRole::SmallStar(_) => "small_star".into(),
        BodyRole::LargeStar(_) => "large_star".into(),
        BodyRole::Member(_) | BodyRole::Planet { .. } => system.bodies[body].name.clone(),
    }
}

/// Words for a body group: `the sun`, `small star 2`.
fn body_words(system: &System, body: usize) -> String {
    match system.bodies[body].role {
        BodyRole::Ring => "the ring".into(),
        BodyRole::Sun => "the sun".into(),
        BodyRole::SmallStar(i) => format!("small star {}", i + 1),
        BodyRole::LargeStar(i) => format!("large star {}", i + 1),
        BodyRole::Member(_) | BodyRole::Planet { .. } => system.bodies[body].name.clone(),
    }
}

/// Per body: the squared amplitude of each local DOF (u, x, y, z).
fn shares(system: &System, v: &[f64]) -> Vec<[f64; 4]> {
    let total: f64 = v.iter().map(|a| a * a).sum::<f64>().max(f64::MIN_POSITIVE);
    system
        .bodies
        .iter()
        .map(|b| std::array::from_fn(|k| b.dofs[k].and_then(|i| v.get(i)).map_or(0.0, |a| a * a / total)))
        .collect()
}

/// A motion in words: `the sun moves axially; small star 1 turns; …`.
pub fn describe_motion(system: &System, v: &[f64]) -> String {
    let parts: Vec<String> = shares(system, v)
        .iter()
        .enumerate()
        .filter_map(|(b, s)| {
            let mut verbs = Vec::new();
            if s[0] >= MENTION {
                verbs.push("turns");
            }
            if s[1] + s[2] >= MENTION {
                verbs.push("moves radially");
            }
            if s[3] >= MENTION {
                verbs.push("moves axially");
            }
            (!verbs.is_empty()).then(|| format!("{} {}", body_words(system, b), verbs.join(" and ")))
        })
        .collect();
    if parts.is_empty() {
        "no body moves noticeably".into()
    } else {
        parts.join(", ")
    }
}

/// Stiffness of the springs to ground on DOF `dof` [N/m].
fn ground_stiffness(system: &System, dof: usize) -> f64 {
    system
        .elements
        .iter()
        .filter(|e| matches!(e.kind, ElementKind::Support | ElementKind::Shaft))
        .filter(|e| e.g.entries.iter().any(|&(i, _)| i == dof))
        .map(|e| e.stiffness_n_per_m)
        .sum()
}

/// The fields whose springs would hold the motion `v`: its DOFs with no spring to ground; the
/// translations when there are any (the stars turn freely on their pins by design, and a
/// floating member is held by its bearing, not by a torsional anchor).
fn holding_fields(system: &System, v: &[f64]) -> Vec<String> {
    let all = free_dof_fields(system, v);
    let translations: Vec<String> = all.iter().filter(|(k, _)| *k != 0).map(|(_, f)| f.clone()).collect();
    if translations.is_empty() {
        all.into_iter().map(|(_, f)| f).collect()
    } else {
        translations
    }
}

/// (local DOF, field) of each DOF of `v` without a spring to ground.
fn free_dof_fields(system: &System, v: &[f64]) -> Vec<(usize, String)> {
    let mut out: Vec<(usize, String)> = Vec::new();
    for (b, s) in shares(system, v).iter().enumerate() {
        for (k, &share) in s.iter().enumerate() {
            if share < MENTION || ground_stiffness(system, system.bodies[b].first_dof + k) != 0.0 {
                continue;
            }
            let field = field_for(system, b, k);
            if !out.iter().any(|(_, f)| *f == field) {
                out.push((k, field));
            }
        }
    }
    out
}

/// The field of the spring to ground on local DOF `k` (u, x, y, z) of body `b`.
fn field_for(system: &System, b: usize, k: usize) -> String {
    let key = support_key(system, b);
    let radial = format!("supports.{key}.radial_n_per_m");
    match (LOCAL_DOFS[k], system.bodies[b].role) {
        ("x" | "y", _) => format!("{radial} (now 0 N/m)"),
        ("z", _) => format!("supports.{key}.axial_n_per_m (now 0 N/m; it follows {radial} when not given)"),
        (_, BodyRole::Ring) => "shafts.input_stiffness_n_per_m (with anchor = RingAnchored)".into(),
        (_, BodyRole::Sun) => "shafts.output_stiffness_n_per_m (with anchor = SunAnchored)".into(),
        _ => "shafts.star_stiffness_n_per_m (with anchor = PaperCompat)".into(),
    }
}

/// The stiffest spring of the model, named by its field: `stage1.mesh_stiffness_n_per_m = 1e300 N/m`.
fn stiffest_spring(system: &System) -> String {
    let meshes = system
        .meshes
        .iter()
        .map(|m| (m.stiffness_n_per_m, format!("stage{}.mesh_stiffness_n_per_m", m.stage + 1)));
    let elements = system.elements.iter().map(|e| (e.stiffness_n_per_m, element_field(system, e)));
    meshes
        .chain(elements)
        .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
        .map_or_else(|| "none".into(), |(k, f)| format!("{f} = {} N/m", human_number(k)))
}

fn element_field(system: &System, e: &crate::assembly::Element) -> String {
    let first = e.g.entries.first().map_or(0, |&(i, _)| i);
    let (b, k) = (first / 4, first % 4);
    match e.kind {
        ElementKind::Coupling => "coupling.stiffness_n_per_m".into(),
        ElementKind::Support | ElementKind::Shaft if b < system.bodies.len() => {
            let f = field_for(system, b, k);
            f.split(' ').next().unwrap_or_default().to_string()
        }
        _ => e.name.clone(),
    }
}
