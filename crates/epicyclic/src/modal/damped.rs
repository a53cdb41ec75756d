//! Damped modes from the state-space eigenvalues (§8.4).
//!
//! In modal coordinates q = Φ η the free motion is `η̈ + Ĉ η̇ + Ω² η = 0` with `Ĉ = Φᵀ C Φ`. The
//! state `z = (Ω η, η̇)` obeys `ż = [[0, Ω], [−Ω, −Ĉ]] z`: similar to the textbook state matrix
//! `[[0, I], [−M⁻¹K, −M⁻¹C]]` (same eigenvalues) but with entries of the size of ω instead of ω²,
//! which keeps the eigenvalues accurate to about ε ω_max. The modal displacement of an
//! eigenvector is `η_r = z_r / ω_r`; its weights |η_r|² decide the undamped group it belongs to.

use super::{ModalDamping, ModalError, UndampedModes};
use crate::assembly::System;
use crate::math::{general_eigen, Complex, Matrix};
use std::ops::Range;

/// One state-space eigenvalue λ (Im λ ≥ 0; conjugates omitted) and the mode it was matched to.
/// The state-space problem has 2n eigenvalues: an oscillating damped mode is one conjugate pair
/// (listed once), an over-damped one two real eigenvalues (both listed).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DampedEigenvalue {
    /// λ [rad/s]: free motion ∝ e^{λ t}.
    pub value: Complex,
    /// Undamped mode it was assigned to, if any.
    pub mode: Option<usize>,
}

impl DampedEigenvalue {
    /// Natural frequency |λ| [rad/s].
    pub fn natural_frequency_rad_per_s(&self) -> f64 {
        self.value.abs()
    }

    /// Damping ratio −Re λ / |λ| (1 for a real eigenvalue).
    pub fn damping_ratio(&self) -> f64 {
        -self.value.re / self.value.abs()
    }

    /// Decay time constant −1 / Re λ [s].
    pub fn decay_time_constant_s(&self) -> f64 {
        -1.0 / self.value.re
    }

    /// Capacity it takes in a group: an oscillating pair stands for one mode, a real eigenvalue
    /// for half of an over-damped one.
    fn units(&self) -> usize {
        if self.value.im > 0.0 {
            2
        } else {
            1
        }
    }
}

/// State-space eigenvalues and the damping of every undamped mode (None where nothing matched).
pub(super) fn damped_modes(
    system: &System,
    modes: &UndampedModes,
    groups: &[Range<usize>],
) -> Result<(Vec<DampedEigenvalue>, Vec<Option<ModalDamping>>), ModalError> {
    let a = balanced_state_matrix(system, modes);
    let evd =
        general_eigen(&a).ok_or_else(|| super::eigen_failure(system, &a, "damped state", "state-space"))?;
    let n = modes.len();
    let mut eigen = Vec::new();
    let mut weights = Vec::new();
    for (value, vector) in evd.values.iter().zip(&evd.vectors) {
        let value = snap_to_real(*value);
        if value.im >= 0.0 {
            eigen.push(DampedEigenvalue { value, mode: None });
            weights.push(group_weights(&vector[..n], modes, groups));
        }
    }
    let slots = assign(&eigen, &weights, groups);
    let mut damping = vec![None; n];
    for (mode, slot) in damping.iter_mut().enumerate() {
        let used: Vec<usize> = (0..eigen.len()).filter(|&d| slots[d] == Some(mode)).collect();
        let group = groups.iter().position(|r| r.contains(&mode));
        if let (false, Some(g)) = (used.is_empty(), group) {
            let overlap = used.iter().map(|&d| weights[d][g]).fold(1.0, f64::min);
            *slot = Some(modal_damping(used.iter().map(|&d| eigen[d].value), overlap));
        }
    }
    for (e, slot) in eigen.iter_mut().zip(&slots) {
        e.mode = *slot;
    }
    Ok((eigen, damping))
}

/// |Im λ| ≤ this × |λ| is round-off of a real eigenvalue: a double real eigenvalue (the two
/// copies of a degenerate over-damped mode) may come out of the Schur iteration as a conjugate
/// pair with a tiny imaginary part. Only ζ within ~1e-14 of 1 could be affected, which is
/// critical damping to every practical purpose.
const REAL_TOLERANCE: f64 = 1e-7;

/// λ with a round-off imaginary part set to zero (both members of such a pair become real).
fn snap_to_real(z: Complex) -> Complex {
    if z.im.abs() <= REAL_TOLERANCE * z.abs() {
        Complex { re: z.re, im: 0.0 }
    } else {
        z
    }
}

/// `[[0, Ω], [−Ω, −Φᵀ C Φ]]` (2n × 2n).
fn balanced_state_matrix(system: &System, modes: &UndampedModes) -> Matrix {
    let n = modes.len();
    let c = &system.damping;
    let mut c_phi = Matrix::zeros(n, n);
    let mut col = vec![0.0; n];
    for r in 0..n {
        c.mul_vec_into(&modes.shape(r), &mut col);
        for (i, v) in col.iter().enumerate() {
            c_phi.set(i, r, *v);
        }
    }
    let mut a = Matrix::zeros(2 * n, 2 * n);
    for r in 0..n {
        let w = modes.natural_frequencies_rad_per_s[r];
        a.set(r, n + r, w);
        a.set(n + r, r, -w);
        for s in 0..n {
            let c_rs: f64 = (0..n).map(|i| modes.entry(i, r) * c_phi.get(i, s)).sum();
            a.set(n + r, n + s, -c_rs);
        }
    }
    a
}

/// Fraction of the modal displacement Σ|η_r|² of one eigenvector that lies in each group.
fn group_weights(z: &[Complex], modes: &UndampedModes, groups: &[Range<usize>]) -> Vec<f64> {
    let eta: Vec<f64> =
        z.iter().zip(&modes.natural_frequencies_rad_per_s).map(|(v, w)| v.norm_sqr() / (w * w)).collect();
    let total: f64 = eta.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    groups.iter().map(|g| eta[g.clone()].iter().sum::<f64>() / total).collect()
}

/// Relative distance below which damped eigenvalues count as one degenerate cluster: the copies
/// of a degenerate pair agree to round-off (~1e-12 here), distinct ones differ by far more.
const CLUSTER_TOLERANCE: f64 = 1e-7;

/// Mode each eigenvalue is assigned to. Every mode holds 2 units: one oscillating eigenvalue or
/// two real ones (an over-damped mode). Clusters of equal eigenvalues go whole, best mean weight
/// first, to a group of the same multiplicity, copy i to the group's mode i: by symmetry the
/// copies of a degenerate damped mode belong to a degenerate undamped group, and every mode of
/// that group then gets the same damping. Oscillating clusters are placed before real ones (they
/// need a whole mode); whatever is left goes one by one to the mode with most room in its best
/// group, so every eigenvalue finds a mode.
fn assign(eigen: &[DampedEigenvalue], weights: &[Vec<f64>], groups: &[Range<usize>]) -> Vec<Option<usize>> {
    let mut left: Vec<usize> = vec![2; groups.last().map_or(0, |g| g.end)];
    let mut slot = vec![None; eigen.len()];
    let clusters = clusters(eigen);
    for units in [2, 1] {
        let same_size = |c: usize, g: usize| {
            clusters[c].len() == groups[g].len() && eigen[clusters[c][0]].units() == units
        };
        for (_, c, g) in ranked(&clusters, weights, groups.len(), same_size) {
            let fits = groups[g].clone().all(|m| left[m] >= units);
            if slot[clusters[c][0]].is_none() && fits {
                for (&d, m) in clusters[c].iter().zip(groups[g].clone()) {
                    left[m] -= units;
                    slot[d] = Some(m);
                }
            }
        }
    }
    let singles: Vec<Vec<usize>> = (0..eigen.len()).filter(|&d| slot[d].is_none()).map(|d| vec![d]).collect();
    for units in [2, 1] {
        let kind = |k: usize, _: usize| eigen[singles[k][0]].units() == units;
        for (_, k, g) in ranked(&singles, weights, groups.len(), kind) {
            let d = singles[k][0];
            let room =
                groups[g].clone().filter(|&m| left[m] >= units).max_by_key(|&m| (left[m], usize::MAX - m));
            if let (None, Some(m)) = (slot[d], room) {
                left[m] -= units;
                slot[d] = Some(m);
            }
        }
    }
    slot
}

/// Eigenvalue indices grouped by |λ_a − λ_b| ≤ tol |λ_a| (consecutive in |λ| order).
fn clusters(eigen: &[DampedEigenvalue]) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..eigen.len()).collect();
    order.sort_by(|&a, &b| eigen[a].value.abs().total_cmp(&eigen[b].value.abs()));
    let mut out: Vec<Vec<usize>> = Vec::new();
    for d in order {
        let joins = out.last().is_some_and(|c| {
            let (p, q) = (eigen[c[0]].value, eigen[d].value);
            Complex { re: p.re - q.re, im: p.im - q.im }.abs() <= CLUSTER_TOLERANCE * p.abs()
        });
        match out.last_mut() {
            Some(c) if joins => c.push(d),
            _ => out.push(vec![d]),
        }
    }
    out
}

/// (mean weight, item, group) for every admissible pair, best first.
fn ranked(
    items: &[Vec<usize>],
    weights: &[Vec<f64>],
    groups: usize,
    admissible: impl Fn(usize, usize) -> bool,
) -> Vec<(f64, usize, usize)> {
    let mut pairs = Vec::with_capacity(items.len() * groups);
    for (k, item) in items.iter().enumerate() {
        for g in (0..groups).filter(|&g| admissible(k, g)) {
            let w = item.iter().map(|&d| weights[d][g]).sum::<f64>() / item.len() as f64;
            pairs.push((w, k, g));
        }
    }
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    pairs
}

/// Damping of one mode from its eigenvalue(s): an oscillating λ gives ω_n = |λ|, ζ = −Re λ/|λ|,
/// τ = −1/Re λ; two real λ₁, λ₂ (an over-damped mode) give ω_n = √(λ₁λ₂), ζ = −(λ₁+λ₂)/(2ω_n)
/// and τ from the slower one; a lone real λ gives ω_n = |λ|, ζ = 1.
fn modal_damping(values: impl Iterator<Item = Complex>, overlap: f64) -> ModalDamping {
    let v: Vec<Complex> = values.collect();
    if let Some(z) = v.iter().find(|z| z.im > 0.0) {
        return ModalDamping {
            natural_frequency_rad_per_s: z.abs(),
            damped_frequency_rad_per_s: z.im,
            damping_ratio: -z.re / z.abs(),
            decay_time_constant_s: -1.0 / z.re,
            overlap,
        };
    }
    let l1 = v.first().map_or(f64::NAN, |z| z.re);
    let l2 = v.get(1).map_or(l1, |z| z.re);
    let wn = (l1 * l2).abs().sqrt();
    ModalDamping {
        natural_frequency_rad_per_s: wn,
        damped_frequency_rad_per_s: 0.0,
        damping_ratio: -(l1 + l2) / (2.0 * wn),
        decay_time_constant_s: -1.0 / l1.max(l2),
        overlap,
    }
}
