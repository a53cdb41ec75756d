//! Mesh kinematics, contact zones and helical slicing (STIFFNESS.md §3.6–3.8).
//!
//! The pair stiffness κ(ξ) [N/m²] is tabulated along the transverse path of contact ξ ∈ [0, g_α]
//! (contact starts at the driven gear's tip). Pairs at cycle position τ sit at ξ_j = (τ + j) p_bt;
//! a helical slice at face position ζ shifts them by −ζ tan β_b. Summed over slices and pairs,
//!
//! k(τ) = Σ_j [𝒦(min(g_α, c_j)) − 𝒦(max(0, c_j − b tan β_b))] / tan β_b,  c_j = (τ + j) p_bt,
//!
//! with 𝒦(ξ) = ∫₀^ξ κ (the limit of infinitely many slices); β_b = 0 gives k = b Σ_j κ(c_j).

use super::profile::interp;
use super::tooth::{ComplianceParts, ToothModel};
use crate::gear::{Flank, MeshGeometry, MeshKind};

/// Points of the pair-stiffness table along the path.
pub const PATH_POINTS: usize = 4001;

/// The pair stiffness along the path of contact of one flank, and the mesh built from it.
#[derive(Debug, Clone)]
pub struct PathTable {
    /// Path coordinates ξ [m], uniform on [0, g_α].
    pub xi_m: Vec<f64>,
    /// Normal pair stiffness per unit face width κ(ξ) [N/m²].
    pub kappa_n_per_m2: Vec<f64>,
    /// Cumulative 𝒦(ξ) = ∫₀^ξ κ [N/m].
    pub cumulative_n_per_m: Vec<f64>,
    /// Length of the path g_α [m].
    pub path_m: f64,
    /// Transverse base pitch p_bt [m].
    pub pitch_m: f64,
    /// Face width b [m].
    pub width_m: f64,
    /// Lead of the contact lines across the face, b tan β_b [m].
    pub lead_m: f64,
}

/// Contact radii (ρ_outer, ρ_inner) at path coordinate ξ [m] (§3.6). The outer gear (ring or
/// first external gear) drives; contact starts at the inner (driven) gear's tip.
pub fn contact_radii(mesh: &MeshGeometry, flank: Flank, xi_m: f64) -> (f64, f64) {
    let (rb1, rb2) = (mesh.outer.base_radius_m(flank), mesh.inner.base_radius_m(flank));
    let (line, _, g2) = mesh.tangency_lengths_m(flank);
    let l2 = g2 - xi_m;
    let l1 = match mesh.kind {
        MeshKind::External => line - l2,
        MeshKind::Internal => l2 + line,
    };
    ((rb1 * rb1 + l1 * l1).sqrt(), (rb2 * rb2 + l2 * l2).sqrt())
}

/// Normal stiffness of one pair per unit face width, κ = 1 / (cos²β_b (q₁ + q₂) + cos β_b q_h)
/// [N/m²] (§3.1), from the two teeth's compliance parts and the Hertz compliance q_h.
pub fn pair_stiffness(q1: &ComplianceParts, q2: &ComplianceParts, hertz: f64, base_helix_rad: f64) -> f64 {
    let cb = base_helix_rad.cos();
    1.0 / (cb * cb * (q1.total() + q2.total()) + cb * hertz)
}

impl PathTable {
    /// Tabulates κ(ξ) for the two teeth (outer, inner) of `mesh` on `flank`.
    pub fn new(mesh: &MeshGeometry, flank: Flank, teeth: [&ToothModel; 2], hertz: f64) -> Self {
        let fm = mesh.flank(flank);
        let path_m = fm.path_of_contact_m;
        let xi_m: Vec<f64> = (0..PATH_POINTS).map(|i| path_m * i as f64 / (PATH_POINTS - 1) as f64).collect();
        let kappa_n_per_m2: Vec<f64> = xi_m
            .iter()
            .map(|&xi| {
                let (r1, r2) = contact_radii(mesh, flank, xi);
                pair_stiffness(
                    &teeth[0].compliance(r1),
                    &teeth[1].compliance(r2),
                    hertz,
                    fm.base_helix_angle_rad,
                )
            })
            .collect();
        let mut cumulative_n_per_m = vec![0.0; PATH_POINTS];
        for i in 1..PATH_POINTS {
            cumulative_n_per_m[i] = cumulative_n_per_m[i - 1]
                + 0.5 * (xi_m[i] - xi_m[i - 1]) * (kappa_n_per_m2[i] + kappa_n_per_m2[i - 1]);
        }
        Self {
            xi_m,
            kappa_n_per_m2,
            cumulative_n_per_m,
            path_m,
            pitch_m: fm.transverse_base_pitch_m,
            width_m: mesh.face_width_m,
            lead_m: mesh.face_width_m * fm.base_helix_angle_rad.tan(),
        }
    }

    /// κ at ξ (0 outside the path) [N/m²].
    pub fn kappa_at(&self, xi_m: f64) -> f64 {
        if (0.0..=self.path_m).contains(&xi_m) {
            interp(&self.xi_m, &self.kappa_n_per_m2, xi_m)
        } else {
            0.0
        }
    }

    /// 𝒦(ξ) clipped to [0, g_α] [N/m].
    pub fn cumulative_at(&self, xi_m: f64) -> f64 {
        interp(&self.xi_m, &self.cumulative_n_per_m, xi_m.clamp(0.0, self.path_m))
    }

    /// Mesh stiffness k(τ) by the closed slice formula [N/m].
    pub fn mesh_stiffness(&self, tau: f64) -> f64 {
        mesh_sum(
            tau,
            self.pitch_m,
            self.path_m,
            self.lead_m,
            self.width_m,
            |x| self.cumulative_at(x),
            |x| self.kappa_at(x),
        )
    }

    /// Mesh stiffness k(τ) from `slices` uncoupled spur slices (midpoint rule), the check of the
    /// closed formula (§3.7) [N/m].
    pub fn mesh_stiffness_sliced(&self, tau: f64, slices: usize) -> f64 {
        let dz = self.width_m / slices as f64;
        let tan_b = self.lead_m / self.width_m;
        let reach = self.path_m + self.lead_m;
        (0..slices)
            .map(|i| {
                let shift = (i as f64 + 0.5) * dz * tan_b;
                let mut sum = 0.0;
                let mut c = tau * self.pitch_m;
                while c - shift <= reach {
                    sum += self.kappa_at(c - shift);
                    c += self.pitch_m;
                }
                sum * dz
            })
            .sum()
    }

    /// Exact cycle mean k̄ = b 𝒦(g_α) / p_bt [N/m].
    pub fn exact_mean_n_per_m(&self) -> f64 {
        self.width_m * self.cumulative_n_per_m[PATH_POINTS - 1] / self.pitch_m
    }
}

/// Σ over the pairs of the closed slice formula; `cumulative` is 𝒦 clipped to the path, `kappa`
/// is κ (0 outside), used when the lead is zero (spur).
pub fn mesh_sum(
    tau: f64,
    pitch_m: f64,
    path_m: f64,
    lead_m: f64,
    width_m: f64,
    cumulative: impl Fn(f64) -> f64,
    kappa: impl Fn(f64) -> f64,
) -> f64 {
    let mut sum = 0.0;
    let mut c = tau * pitch_m;
    if lead_m <= 0.0 {
        while c <= path_m {
            sum += kappa(c);
            c += pitch_m;
        }
        return width_m * sum;
    }
    if (path_m + lead_m) / pitch_m > PAIRS_SUMMED_ONE_BY_ONE {
        return plateau_counted_sum(tau, pitch_m, path_m, lead_m, &cumulative) * width_m / lead_m;
    }
    while c - lead_m <= path_m {
        sum += cumulative(c.min(path_m)) - cumulative((c - lead_m).max(0.0));
        c += pitch_m;
    }
    sum * width_m / lead_m
}

/// Above this many pairs in contact (a lead of thousands of base pitches: a face width far
/// beyond any gear) the pairs on the plateau are counted instead of summed one by one, so the
/// work stays bounded; below it the sum is the one-by-one loop, bit for bit as before.
const PAIRS_SUMMED_ONE_BY_ONE: f64 = 4096.0;

/// Σ_j [𝒦(min(c_j, g_α)) − 𝒦(max(c_j − L, 0))] over c_j = (τ + j) p_b with c_j − L ≤ g_α, for a
/// lead L > g_α: the pairs with g_α ≤ c_j ≤ L all contribute 𝒦(g_α) − 𝒦(0), and are counted;
/// the rising pairs (c_j < g_α) and the falling ones (c_j > L), about ε_α each, are summed.
fn plateau_counted_sum(
    tau: f64,
    pitch_m: f64,
    path_m: f64,
    lead_m: f64,
    cumulative: &impl Fn(f64) -> f64,
) -> f64 {
    let term = |j: f64| {
        let c = (tau + j) * pitch_m;
        cumulative(c.min(path_m)) - cumulative((c - lead_m).max(0.0))
    };
    let first_plateau = (path_m / pitch_m - tau).ceil().max(0.0);
    let last_plateau = (lead_m / pitch_m - tau).floor();
    let mut sum = 0.0;
    let mut j = 0.0;
    while j < first_plateau {
        sum += term(j);
        j += 1.0;
    }
    if last_plateau >= first_plateau {
        sum += (last_plateau - first_plateau + 1.0) * (cumulative(path_m) - cumulative(0.0));
        j = last_plateau + 1.0;
    }
    // the falling pairs: at most g_α / p_b + 1 of them, stepped by an integer count, since at a
    // lead of 1e17 pitches j + 1 rounds back to j
    let falling = ((path_m + lead_m) / pitch_m - tau).floor() - j + 1.0;
    let falling = falling.clamp(0.0, (path_m / pitch_m).ceil() + 2.0) as usize;
    for k in 0..falling {
        sum += term(j + k as f64);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth 𝒦 on a path of 1.6 base pitches (p_b = 1): 𝒦(ξ) = ξ² (3 − ξ).
    fn cumulative(x: f64) -> f64 {
        let x = x.clamp(0.0, 1.6);
        x * x * (3.0 - x)
    }

    #[test]
    fn counted_plateau_equals_the_pair_by_pair_sum() {
        // 3000 pairs (below the switch, so mesh_sum is the pair-by-pair loop): the two sums differ
        // by round-off only, ≤ n ε ≈ 7e-13 relative for n = 3000 terms of one sign.
        for tau in [0.0, 0.137, 0.5, 0.999] {
            let (pitch, path, lead, width) = (1.0, 1.6, 2998.3, 0.08);
            let looped = mesh_sum(tau, pitch, path, lead, width, cumulative, |_| 0.0);
            let counted = plateau_counted_sum(tau, pitch, path, lead, &cumulative) * width / lead;
            assert!(((looped - counted) / looped).abs() < 1e-11, "τ {tau}: {looped} vs {counted}");
        }
    }

    #[test]
    fn an_absurd_lead_is_summed_in_bounded_work_and_tends_to_the_mean() {
        // L = 1e17 p_b: the pair-by-pair loop would take 1e17 steps. Every pair but ~2 ε_α is on
        // the plateau, so k → b 𝒦(g_α) / p_b to O(g_α / L).
        let (pitch, path, lead, width) = (1.0, 1.6, 1e17, 1e15);
        let k = mesh_sum(0.3, pitch, path, lead, width, cumulative, |_| 0.0);
        let mean = width * cumulative(path) / pitch;
        assert!(k.is_finite() && ((k - mean) / mean).abs() < 1e-9, "{k} vs {mean}");
    }
}
