//! Kinematics of a general epicyclic train (PLANETARY.md §1.4): Willis speeds, ideal torques,
//! load senses and the rational speed ratios behind the common period.
//!
//! Unknowns are the nominal speed of every central member and one spin per planet set (the steps
//! of a compound planet share it). Every mesh of central gear h with planet step q on carrier c
//! gives `z_h (Ω_h − Ω_c) = ι_h z_q (Ω_q − Ω_c)` (ι = −1 external, +1 internal), a held member
//! `Ω = 0` and the reference member (the input, or the carrier when no member is an input)
//! `Ω = 1`. Speeds are ratios Ω_j / Ω_ref. Lumped members without teeth use their base radii in
//! place of z (B11).
//!
//! Ideal (lossless) external torques satisfy `Σ T_j Ω_j = 0` for every admissible speed field,
//! so T lies in the span of the Willis rows with the planet columns eliminated; for a simple
//! planetary this gives `T_s : T_r : T_c = z_s : z_r : −(z_s + z_r)`. The load sense of a mesh
//! group is the sign of the ideal torque on its central gear (B12).

use crate::math::{symmetric_eigen, Matrix};

/// Speeds and torques of the rigid mechanism.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Kinematics {
    /// Ω_j / Ω_ref of every central member.
    pub member_ratio: Vec<f64>,
    /// Ω_q / Ω_ref of the planets of every set (absolute spin).
    pub planet_ratio: Vec<f64>,
    /// The ratios as reduced fractions (num, den) when every size is a tooth count, in the order
    /// members, then planet sets.
    pub rational: Option<Vec<(i64, i64)>>,
    /// Ideal external torque on every central member [N·m] (zero when no torque is applied).
    pub ideal_torque_nm: Vec<f64>,
    /// Mobility μ of the rigid mechanism (central members' free speeds).
    pub mobility: usize,
}

/// What the kinematics need to know of one member.
#[derive(Debug, Clone)]
pub struct MemberKin {
    /// Name for messages.
    pub name: String,
    /// ι: −1 external gear, +1 internal gear, 0 carrier.
    pub iota: f64,
    /// Effective size: teeth, or base radius when lumped.
    pub size: f64,
    /// Speed fixed to zero.
    pub held: bool,
    /// Applied torque [N·m] (sets the scale of the ideal torques).
    pub torque_nm: f64,
}

/// One mesh: (central member index, planet set index, planet step size).
#[derive(Debug, Clone, Copy)]
pub struct MeshKin {
    /// Central gear.
    pub gear: usize,
    /// Planet set.
    pub set: usize,
    /// Carrier member of that set.
    pub carrier: usize,
    /// Effective size of the planet step.
    pub step_size: f64,
}

/// Why the kinematics are not unique.
#[derive(Debug, Clone, PartialEq)]
pub enum KinematicsError {
    /// Too few speed conditions: these members' speeds are not fixed.
    UnderConstrained(Vec<String>),
    /// Conflicting speed conditions among these members.
    OverConstrained(Vec<String>),
}

/// Solves the Willis system with member `reference` at unit speed.
pub fn solve(
    members: &[MemberKin],
    sets: usize,
    meshes: &[MeshKin],
    reference: Option<usize>,
) -> Result<Kinematics, KinematicsError> {
    let n = members.len() + sets;
    let rows = willis_rows(members, meshes, n);
    let mobility = n - rank(&rows, n);
    let mut a = rows.clone();
    let mut b = vec![0.0; rows.len()];
    for (j, m) in members.iter().enumerate() {
        if m.held || Some(j) == reference {
            let mut r = vec![0.0; n];
            r[j] = 1.0;
            a.push(r);
            b.push(if Some(j) == reference && !m.held { 1.0 } else { 0.0 });
        }
    }
    let fixed = a.len() - rows.len();
    let names = |pred: &dyn Fn(usize) -> bool| {
        members.iter().enumerate().filter(|(j, _)| pred(*j)).map(|(_, m)| m.name.clone()).collect::<Vec<_>>()
    };
    if rank(&a, n) < n {
        let fixed_set = |j: usize| members[j].held || Some(j) == reference;
        return Err(KinematicsError::UnderConstrained(names(&|j| !fixed_set(j))));
    }
    let x = eliminate(&a, &b, n).1.unwrap_or_else(|| vec![f64::NAN; n]);
    let residual = a.iter().zip(&b).map(|(r, bi)| (dot(r, &x) - bi).abs()).fold(0.0, f64::max);
    if residual > 1e-9 || fixed > mobility {
        return Err(KinematicsError::OverConstrained(names(&|j| members[j].held || Some(j) == reference)));
    }
    let ideal_torque_nm = ideal_torques(members, &rows, sets);
    let integral =
        members.iter().map(|m| m.size).chain(meshes.iter().map(|m| m.step_size)).all(|s| s.fract() == 0.0);
    let rational = integral.then(|| x.iter().map(|&v| fraction(v)).collect());
    Ok(Kinematics {
        member_ratio: x[..members.len()].to_vec(),
        planet_ratio: x[members.len()..].to_vec(),
        rational,
        ideal_torque_nm,
        mobility,
    })
}

/// The kinematics of a train at rest: every speed zero, the ideal torques and mobility as for a
/// turning train.
pub fn at_rest(members: &[MemberKin], sets: usize, meshes: &[MeshKin]) -> Kinematics {
    let n = members.len() + sets;
    let rows = willis_rows(members, meshes, n);
    Kinematics {
        member_ratio: vec![0.0; members.len()],
        planet_ratio: vec![0.0; sets],
        rational: None,
        ideal_torque_nm: ideal_torques(members, &rows, sets),
        mobility: n - rank(&rows, n),
    }
}

fn willis_rows(members: &[MemberKin], meshes: &[MeshKin], n: usize) -> Vec<Vec<f64>> {
    meshes
        .iter()
        .map(|m| {
            let h = &members[m.gear];
            let q = members.len() + m.set;
            let mut r = vec![0.0; n];
            // z_h Ω_h − z_h Ω_c − ι z_q Ω_q + ι z_q Ω_c = 0
            r[m.gear] += h.size;
            r[m.carrier] -= h.size;
            r[q] -= h.iota * m.step_size;
            r[m.carrier] += h.iota * m.step_size;
            r
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Row echelon form of [A | b] by Gaussian elimination with partial pivoting: the rank of A
/// (pivots above 1e-12 of the largest entry) and, when the rank is full, the solution x.
fn eliminate(a: &[Vec<f64>], b: &[f64], n: usize) -> (usize, Option<Vec<f64>>) {
    let mut m: Vec<Vec<f64>> =
        a.iter().zip(b).map(|(r, bi)| r.iter().copied().chain([*bi]).collect()).collect();
    let tol = 1e-12 * a.iter().flatten().fold(0.0_f64, |x, v| x.max(v.abs())).max(f64::MIN_POSITIVE);
    let mut row = 0;
    let mut pivots = Vec::new();
    for col in 0..n {
        let Some(p) = (row..m.len()).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs())) else {
            break;
        };
        if m[p][col].abs() <= tol {
            continue;
        }
        m.swap(row, p);
        let pivot = m[row].clone();
        for (i, r) in m.iter_mut().enumerate() {
            let f = r[col] / pivot[col];
            if i != row && f != 0.0 {
                r.iter_mut().zip(&pivot).skip(col).for_each(|(v, p)| *v -= f * p);
            }
        }
        pivots.push(col);
        row += 1;
    }
    let rank = pivots.len();
    let x = (rank == n).then(|| (0..n).map(|i| m[i][n] / m[i][i]).collect());
    (rank, x)
}

fn rank(a: &[Vec<f64>], n: usize) -> usize {
    eliminate(a, &vec![0.0; a.len()], n).0
}

/// Ideal torques: the combination of Willis rows free of planet columns, scaled by the first
/// applied torque (zero when none is applied).
fn ideal_torques(members: &[MemberKin], rows: &[Vec<f64>], sets: usize) -> Vec<f64> {
    let nm = members.len();
    let k = rows.len();
    let mut p = Matrix::zeros(k, k);
    for a in 0..k {
        for b in 0..k {
            let s: f64 = (nm..nm + sets).map(|q| rows[a][q] * rows[b][q]).sum();
            p.set(a, b, s);
        }
    }
    let Some((ev, vecs)) = symmetric_eigen(&p) else { return vec![0.0; nm] };
    let top = ev.iter().copied().fold(0.0, f64::max).max(1.0);
    let Some(col) = ev.iter().position(|&v| v.abs() <= 1e-12 * top) else { return vec![0.0; nm] };
    let dir: Vec<f64> = (0..nm).map(|j| (0..k).map(|r| vecs.get(r, col) * rows[r][j]).sum()).collect();
    match members.iter().enumerate().find(|(j, m)| m.torque_nm != 0.0 && dir[*j].abs() > 0.0) {
        Some((j, m)) => {
            let s = m.torque_nm / dir[j];
            dir.iter().map(|d| d * s).collect()
        }
        None => vec![0.0; nm],
    }
}

/// Nearest fraction (num, den) with denominator ≤ 10⁹ (continued fractions); the Willis ratios of integer
/// tooth counts are exact fractions with small denominators.
pub fn fraction(x: f64) -> (i64, i64) {
    if x == 0.0 {
        return (0, 1);
    }
    let (mut h0, mut h1, mut k0, mut k1) = (0_i64, 1_i64, 1_i64, 0_i64);
    let mut v = x.abs();
    for _ in 0..40 {
        let a = v.floor();
        let (h2, k2) = (a as i64 * h1 + h0, a as i64 * k1 + k0);
        if k2 > 1_000_000_000 {
            break;
        }
        (h0, h1, k0, k1) = (h1, h2, k1, k2);
        if ((h1 as f64 / k1 as f64) - x.abs()).abs() <= 1e-12 * x.abs() {
            break;
        }
        v = 1.0 / (v - a);
    }
    (x.signum() as i64 * h1, k1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn member(name: &str, iota: f64, size: f64, held: bool, torque: f64) -> MemberKin {
        MemberKin { name: name.into(), iota, size, held, torque_nm: torque }
    }

    /// PLANETARY §1.4 example: 30/30/90, sun input at 100 rad/s, ring held: Ω_c = 25, ω_s = 75,
    /// ω_p = −75 rad/s (relative to the carrier); ideal torques 100 : 300 : −400 N·m. Exact
    /// fractions, so the tolerance is round-off.
    #[test]
    fn willis_speeds_and_ideal_torques_of_the_demo_train() {
        let members = [
            member("sun", -1.0, 30.0, false, 100.0),
            member("ring", 1.0, 90.0, true, 0.0),
            member("carrier", 0.0, 0.0, false, 0.0),
        ];
        let meshes = [
            MeshKin { gear: 0, set: 0, carrier: 2, step_size: 30.0 },
            MeshKin { gear: 1, set: 0, carrier: 2, step_size: 30.0 },
        ];
        let k = solve(&members, 1, &meshes, Some(0)).expect("unique");
        let w = 100.0;
        assert!((k.member_ratio[2] * w - 25.0).abs() < 1e-12);
        assert!(((k.member_ratio[0] - k.member_ratio[2]) * w - 75.0).abs() < 1e-12);
        assert!(((k.planet_ratio[0] - k.member_ratio[2]) * w + 75.0).abs() < 1e-12);
        assert_eq!(k.rational.as_ref().map(|r| r[2]), Some((1, 4)));
        assert_eq!(k.mobility, 2);
        let t = &k.ideal_torque_nm;
        assert!((t[0] - 100.0).abs() < 1e-9 && (t[1] - 300.0).abs() < 1e-9 && (t[2] + 400.0).abs() < 1e-9);
    }

    #[test]
    fn a_train_without_enough_speed_conditions_names_the_free_members() {
        let members = [
            member("sun", -1.0, 30.0, false, 0.0),
            member("ring", 1.0, 90.0, false, 0.0),
            member("carrier", 0.0, 0.0, false, 0.0),
        ];
        let meshes = [
            MeshKin { gear: 0, set: 0, carrier: 2, step_size: 30.0 },
            MeshKin { gear: 1, set: 0, carrier: 2, step_size: 30.0 },
        ];
        match solve(&members, 1, &meshes, Some(0)) {
            Err(KinematicsError::UnderConstrained(names)) => assert_eq!(names, ["ring", "carrier"]),
            other => panic!("expected under-constrained, got {other:?}"),
        }
    }
}
