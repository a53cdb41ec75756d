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
//! [`check_stiffness`] is called by the star assembly and by the response paths of a topology
//! model (`PlanetaryRun`, `PlanetarySimulationRun`), so every path (statics, periodic, time
//! integration, modal, contact) meets it before it solves; a topology's at-rest K is judged (the
//! carrier frame's centripetal softening is checked after it). Bodies are named as the model
//! names them (the sun, small star 2; a topology's members and planets by their names) and the
//! fields are the model file's (`supports.sun.axial_n_per_m`, `member[0].support.axial_n_per_m`,
//! `planet_set[0].bearing.radial_n_per_m`).
//!
//! The modal paths, which accept a mechanism (planetary rigid-body modes), meet
//! [`mass_scaled_diagnosis`] instead when M^{-1/2} K M^{-1/2} has more round-off eigenvalues than
//! the springs leave free motions ([`free_motion_count`]), and [`state_matrix_diagnosis`] when a
//! state matrix is beyond what the eigen-solver can scale.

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
    let at_rest;
    let k = if system.frame.is_some() {
        at_rest = system.stiffness_at_rest();
        &at_rest
    } else {
        &system.stiffness
    };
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
    let (null, modes) = unit_null_space(system)?;
    (null > 0).then(|| mechanism(system, &modes, null))
}

/// Number of mechanisms: motions that deform no spring of non-zero stiffness (the rigid-body
/// modes a modal analysis must find, no more).
pub fn free_motion_count(system: &System) -> usize {
    unit_null_space(system).map_or(0, |(null, _)| null)
}

/// (dimension of the null space, eigenvectors ascending) of the unit-stiffness matrix.
fn unit_null_space(system: &System) -> Option<(usize, Matrix)> {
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
    Some((values.iter().take_while(|&&v| v <= NULL_RATIO * top).count(), modes))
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
    let combined = combined_motion(vectors, 0..count);
    let words = describe_motion(system, &combined);
    let fields = holding_fields(system, &combined);
    let topology = is_topology(system);
    let motions = match (count, topology) {
        (1, false) => format!("the model has a mechanism, a motion that deforms no spring: {words}"),
        (_, false) => format!("the model has {count} mechanisms, motions that deform no spring, together: {words}"),
        // a train's mechanisms are its free rotations and translations (the words of `modes`)
        (_, true) => format!(
            "the train has {count} free rotation(s) or translation(s), motions that deform no spring (together: {words})"
        ),
    };
    let fix = match (fields.is_empty(), topology) {
        (true, false) => "check the supports, shafts and anchor".to_string(),
        (true, true) => {
            "check the supports, planet bearings and member roles (held members, shafts)".to_string()
        }
        (false, _) => format!("to hold it, set {}", fields.join(", or ")),
    };
    let modes = if topology { "; or use `modes`, which reports rigid-body modes" } else { "" };
    StiffnessDiagnosis {
        condition: f64::INFINITY,
        fields,
        message: format!("the stiffness matrix is singular: {motions}; {fix}{modes}"),
    }
}

/// Several motions (columns `cols` of `vectors`) described together through the diagonal of
/// their projector Σ_j v_j v_jᵀ, which does not depend on the basis the eigen-solver returns.
fn combined_motion(vectors: &Matrix, cols: impl Iterator<Item = usize> + Clone) -> Vec<f64> {
    (0..vectors.rows()).map(|i| cols.clone().map(|j| vectors.get(i, j).powi(2)).sum::<f64>().sqrt()).collect()
}

/// True for a general topology (members and planets), false for the star train.
fn is_topology(system: &System) -> bool {
    system.bodies.iter().any(|b| matches!(b.role, BodyRole::Member(_) | BodyRole::Planet { .. }))
}

/// The model-file name of a star body's support section (`ring`, `sun`, `small_star`,
/// `large_star`).
fn support_key(system: &System, body: usize) -> String {
    match system.bodies[body].role {
        BodyRole::Ring => "ring".into(),
        BodyRole::Sun => "sun".into(),
        BodyRole::SmallStar(_) => "small_star".into(),
        BodyRole::LargeStar(_) => "large_star".into(),
        BodyRole::Member(_) | BodyRole::Planet { .. } => system.bodies[body].name.clone(),
    }
}

/// Words for a body: `the sun`, `small star 2`; a topology's `the carrier`, `planet p_1`.
fn body_words(system: &System, body: usize) -> String {
    let name = &system.bodies[body].name;
    match system.bodies[body].role {
        BodyRole::Ring => "the ring".into(),
        BodyRole::Sun => "the sun".into(),
        BodyRole::SmallStar(i) => format!("small star {}", i + 1),
        BodyRole::LargeStar(i) => format!("large star {}", i + 1),
        BodyRole::Member(_) => format!("the {name}"),
        BodyRole::Planet { .. } => format!("planet {name}"),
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

/// Stiffness of the element called `name` [N/m] (0 when the model has none).
fn named_stiffness(system: &System, name: &str) -> f64 {
    system.elements.iter().filter(|e| e.name == name).map(|e| e.stiffness_n_per_m).sum()
}

/// The fields whose springs would hold the motion `v`: its DOFs with no spring to ground (a
/// planet's: no bearing to its carrier); the translations when there are any (the stars and
/// planets turn freely on their pins by design, and a floating member is held by its bearing,
/// not by a torsional anchor).
fn holding_fields(system: &System, v: &[f64]) -> Vec<String> {
    let all = free_dof_fields(system, v);
    let translations: Vec<String> = all.iter().filter(|(k, _)| *k != 0).map(|(_, f)| f.clone()).collect();
    if translations.is_empty() {
        all.into_iter().map(|(_, f)| f).collect()
    } else {
        translations
    }
}

/// (local DOF, field) of each DOF of `v` whose holding spring is 0 N/m.
fn free_dof_fields(system: &System, v: &[f64]) -> Vec<(usize, String)> {
    let mut out: Vec<(usize, String)> = Vec::new();
    for (b, s) in shares(system, v).iter().enumerate() {
        for (k, &share) in s.iter().enumerate() {
            if share < MENTION {
                continue;
            }
            for (field, stiffness) in holding_springs(system, b, k) {
                if stiffness == 0.0 && !out.iter().any(|(_, f)| *f == field) {
                    out.push((k, field));
                }
            }
        }
    }
    out
}

/// The springs that hold local DOF `k` (u, x, y, z) of body `b`: (field with a note, stiffness
/// [N/m]). A star body or a central member is held by its supports and shafts to ground, a planet
/// by its bearing to the carrier (radial and tangential act on x and y together); a planet's
/// rotation has no spring of its own.
fn holding_springs(system: &System, b: usize, k: usize) -> Vec<(String, f64)> {
    let body = &system.bodies[b];
    let BodyRole::Planet { set, .. } = body.role else {
        let Some(dof) = body.dofs[k] else { return Vec::new() };
        return vec![(field_for(system, b, k), ground_stiffness(system, dof))];
    };
    let bearing = |dir: &str| {
        let name = format!("bearing {dir} {}", body.name);
        (format!("planet_set[{set}].bearing.{dir}_n_per_m (now 0 N/m)"), named_stiffness(system, &name))
    };
    match k {
        1 | 2 => vec![bearing("radial"), bearing("tangential")],
        3 => vec![bearing("axial")],
        _ => Vec::new(),
    }
}

/// The field of the spring to ground on local DOF `k` (u, x, y, z) of star body or central
/// member `b`, with a note on its value.
fn field_for(system: &System, b: usize, k: usize) -> String {
    if let BodyRole::Member(j) = system.bodies[b].role {
        return match LOCAL_DOFS[k] {
            "x" | "y" => format!("member[{j}].support.radial_n_per_m (now 0 N/m)"),
            "z" => format!("member[{j}].support.axial_n_per_m (now 0 N/m)"),
            _ => format!("member[{j}].role (held, or a shaft_stiffness_u_n_per_m)"),
        };
    }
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

/// (body, local DOF) owning global DOF `dof`.
fn owner(system: &System, dof: usize) -> Option<(usize, usize)> {
    system
        .bodies
        .iter()
        .enumerate()
        .find_map(|(b, body)| body.dofs.iter().position(|d| *d == Some(dof)).map(|k| (b, k)))
}

/// The stiffest spring of the model, named by its field: `stage1.mesh_stiffness_n_per_m = 1e300 N/m`.
fn stiffest_spring(system: &System) -> String {
    springs(system)
        .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
        .map_or_else(|| "none".into(), |(k, f)| format!("{f} = {} N/m", human_number(k)))
}

/// (stiffness [N/m], field) of every mesh and element.
fn springs(system: &System) -> impl Iterator<Item = (f64, String)> + '_ {
    let meshes = system.meshes.iter().map(|m| (m.stiffness_n_per_m, mesh_field(system, m)));
    meshes.chain(system.elements.iter().map(|e| (e.stiffness_n_per_m, element_field(system, e))))
}

/// The stiffness field of a mesh: `stage1.mesh_stiffness_n_per_m`, or a topology's
/// `planet_set[0].steps[0].meshes[1].stiffness_n_per_m` (mesh groups are numbered set by set,
/// step by step, mesh by mesh).
fn mesh_field(system: &System, m: &crate::assembly::Mesh) -> String {
    let planet = |mesh: &crate::assembly::Mesh| {
        mesh.g.entries.iter().find_map(|&(i, _)| match owner(system, i).map(|(b, _)| system.bodies[b].role) {
            Some(BodyRole::Planet { set, step, .. }) => Some((set, step)),
            _ => None,
        })
    };
    let Some((set, step)) = planet(m) else {
        return format!("stage{}.mesh_stiffness_n_per_m", m.stage + 1);
    };
    let mut groups: Vec<usize> = system
        .meshes
        .iter()
        .filter(|o| o.stage < m.stage && planet(o) == Some((set, step)))
        .map(|o| o.stage)
        .collect();
    groups.dedup();
    format!("planet_set[{set}].steps[{step}].meshes[{}].stiffness_n_per_m", groups.len())
}

/// The stiffness field of a structural element.
fn element_field(system: &System, e: &crate::assembly::Element) -> String {
    let Some((b, k)) = e.g.entries.iter().find_map(|&(i, _)| owner(system, i)) else {
        return e.name.clone();
    };
    let plain = |f: String| f.split(' ').next().unwrap_or_default().to_string();
    match (e.kind, system.bodies[b].role) {
        (ElementKind::Coupling, BodyRole::Planet { set, .. }) => {
            format!("planet_set[{set}].compound.coupling.stiffness_u_n_per_m")
        }
        (ElementKind::Coupling, _) => "coupling.stiffness_n_per_m".into(),
        (ElementKind::Bearing, _) => {
            // the carrier's entries come first: name the bearing by its planet
            let planet =
                e.g.entries
                    .iter()
                    .filter_map(|&(i, _)| owner(system, i))
                    .find_map(|(b, _)| matches!(system.bodies[b].role, BodyRole::Planet { .. }).then_some(b));
            let dir = e.name.split(' ').nth(1).unwrap_or("radial");
            match planet.map(|p| system.bodies[p].role) {
                Some(BodyRole::Planet { set, .. }) => format!("planet_set[{set}].bearing.{dir}_n_per_m"),
                _ => e.name.clone(),
            }
        }
        (_, BodyRole::Planet { .. }) => format!("the {} of {}", e.name, system.bodies[b].name),
        (ElementKind::Shaft, BodyRole::Member(j)) => match e.name.as_str() {
            "output shaft" => format!("member[{j}].role.output.shaft_stiffness_u_n_per_m"),
            "input shaft" => format!("member[{j}].role.input.shaft_stiffness_u_n_per_m"),
            _ => format!("member[{j}].role.held.torsional_stiffness_u_n_per_m"),
        },
        (ElementKind::Support | ElementKind::Shaft, _) => plain(field_for(system, b, k)),
    }
}

/// A derived quantity (condition number, mass ratio) to three significant digits: `1.25e292`.
fn approx(v: f64) -> String {
    human_number(format!("{v:.2e}").parse().unwrap_or(v))
}

/// Why the mass-normalised stiffness K̃ = M^{-1/2} K M^{-1/2} gives no frequencies although K itself
/// passed [`check_stiffness`] (or, for a topology, has only its `free` mechanisms): `eigenvalues`
/// (ascending) and `vectors` are K̃'s; the eigenvalues at or below `tolerance` × the largest (or
/// negative) beyond the `free` mechanisms are round-off, not frequencies. Their motions are named
/// (in mass-weighted coordinates, the shares of kinetic energy), with the spread of the masses and
/// the stiffest spring: values farther apart than double precision resolves.
pub fn mass_scaled_diagnosis(
    system: &System,
    (eigenvalues, vectors): (&[f64], &Matrix),
    free: usize,
    tolerance: f64,
) -> StiffnessDiagnosis {
    let top = eigenvalues.iter().copied().fold(0.0, f64::max);
    let zero: Vec<usize> = (0..eigenvalues.len())
        .filter(|&r| !(eigenvalues[r] > tolerance * top && eigenvalues[r].is_finite()))
        .collect();
    let suspect = zero.len().saturating_sub(free).max(1);
    // the mechanisms' exact zeros cannot be told from the round-off ones by value: all are named
    let words = describe_motion(system, &combined_motion(vectors, zero.iter().copied()));
    let (light, heavy) = mass_extremes(system);
    let mechanisms = match free {
        0 => "the springs hold every motion".to_string(),
        f => format!("the springs leave only {f} motion(s) free"),
    };
    let bound = if tolerance > 0.0 {
        format!("zero, negative or at most {} of the largest, {} (rad/s)²", approx(tolerance), approx(top))
    } else {
        format!("zero or negative, the largest being {} (rad/s)²", approx(top))
    };
    StiffnessDiagnosis {
        condition: f64::INFINITY,
        fields: Vec::new(),
        message: format!(
            "the mass-normalised stiffness M^-1/2 K M^-1/2 is near-singular: {suspect} of its eigenvalues ω² are round-off ({bound}) though {mechanisms}; the motions at round-off: {words}. The masses span a factor {} (lightest {light}, heaviest {heavy}) and the stiffest spring is {}: values that far apart are beyond what double precision resolves",
            approx(mass_span(system)),
            stiffest_spring(system)
        ),
    }
}

/// Heaviest over lightest diagonal mass entry.
fn mass_span(system: &System) -> f64 {
    let (lo, hi) = system.mass.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &m| (lo.min(m), hi.max(m)));
    hi / lo
}

/// The lightest and the heaviest mass entry in words: `u_ring 3.1 kg`.
fn mass_extremes(system: &System) -> (String, String) {
    let pick = |better: fn(f64, f64) -> bool| {
        let mut best = 0;
        for (i, &m) in system.mass.iter().enumerate() {
            if better(m, system.mass[best]) {
                best = i;
            }
        }
        format!("{} {} kg", system.dof_name(best), approx(system.mass.get(best).copied().unwrap_or(0.0)))
    };
    (pick(|a, b| a < b), pick(|a, b| a > b))
}

/// The largest entry magnitude a state matrix may hold: its square must not overflow, which the
/// eigen-solver's scaling needs.
const STATE_ENTRY_LIMIT: f64 = 1e150;

/// When a state matrix `a` (entries of the size of a frequency or a damping rate) holds a
/// non-finite entry or one beyond what the eigen-solver can scale, why in words: the largest
/// damper and the stiffest spring of the model, as the entries are c/m and √(k/m). `what` names
/// the matrix.
pub fn state_matrix_diagnosis(system: &System, a: &Matrix, what: &str) -> Option<String> {
    let largest =
        a.as_slice()
            .iter()
            .map(|v| v.abs())
            .fold(0.0, |m: f64, v| if v.is_nan() { f64::INFINITY } else { m.max(v) });
    if largest <= STATE_ENTRY_LIMIT {
        return None;
    }
    let damper = springs_damping(system)
        .filter(|d| d.0 != 0.0)
        .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
        .map_or_else(String::new, |(c, f)| {
            format!("the largest damping is {} = {} N·s/m, ", damping_field(&f), human_number(c))
        });
    Some(format!(
        "the {what} matrix reaches {}, beyond what the eigen-solver can scale (1e150): {damper}the stiffest spring is {}, the lightest mass {}",
        approx(largest),
        stiffest_spring(system),
        mass_extremes(system).0
    ))
}

/// The damping field beside a stiffness field: `…shaft_stiffness_u_n_per_m` →
/// `…shaft_damping_u_ns_per_m`, `…bearing.radial_n_per_m` → `…bearing.radial_ns_per_m`; a star
/// support, damped by a ratio, as `the damping of supports.ring.radial_n_per_m`.
fn damping_field(stiffness: &str) -> String {
    if stiffness.contains("stiffness") {
        stiffness.replace("stiffness", "damping").replace("_n_per_m", "_ns_per_m")
    } else if stiffness.starts_with("member[") || stiffness.starts_with("planet_set[") {
        stiffness.replace("_n_per_m", "_ns_per_m")
    } else {
        format!("the damping of {stiffness}")
    }
}

/// (damping [N·s/m], stiffness field of the same spring) of every mesh and element.
fn springs_damping(system: &System) -> impl Iterator<Item = (f64, String)> + '_ {
    let meshes = system.meshes.iter().map(|m| (m.damping_ns_per_m, mesh_field(system, m)));
    meshes.chain(system.elements.iter().map(|e| (e.damping_ns_per_m, element_field(system, e))))
}

/// The softest non-zero structural spring (support, shaft, coupling or bearing), named by its
/// field: what lets a load carry the bodies far.
pub fn softest_spring(system: &System) -> String {
    system
        .elements
        .iter()
        .filter(|e| e.stiffness_n_per_m > 0.0)
        .min_by(|a, b| a.stiffness_n_per_m.total_cmp(&b.stiffness_n_per_m))
        .map_or_else(
            || "none".into(),
            |e| format!("{} = {} N/m", element_field(system, e), human_number(e.stiffness_n_per_m)),
        )
}
