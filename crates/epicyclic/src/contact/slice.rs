//! Contact detection in one transverse slice of one mesh flank (CONTACT.md §3.3–§3.5, §4.2).
//!
//! In the fixed plane z = Z the local axial coordinate of body b is ζ_b = Z − z_b. The roll
//! distances of the flank crossings of the tooth-0 representatives on the current line are
//! s_A = o_A r_bA (λ_A(ζ_A) − τ_A) and s_B = o_B r_bB (λ_B(ζ_B) − τ_B), the angle differences
//! formed as (θ − τ) + λ₀ + h ζ tan β/r and reduced modulo the angular pitch before scaling, so
//! that the total angles (tens of radians) cost no precision. The transverse gap of the facing
//! pair, positive when the flanks overlap, is
//!
//! δ_t = rem±(s_A + s_B − L, p_bt) (external),   δ_t = rem±(L + s_B − s_A, p_bt) (internal),
//!
//! with rem±(x, p) = x − p round(x/p); it serves every candidate pair of the slice. The contact
//! sits midway between the two crossings, at A's roll distance s_A^c = s_A − δ_t/2 (external) or
//! s_A + δ_t/2 (internal), and is on active flanks iff s_A^c lies in the active zone
//! `[S_lo, S_hi] = [s_lo,A, s_hi,A] ∩ [L − s_hi,B, L − s_lo,B]` (external) or
//! `[s_lo,A, s_hi,A] ∩ [L + s_lo,B, L + s_hi,B]` (internal), of length ε_α p_bt. Candidates are
//! the teeth whose contact lies within the slice half-spread h_w = ½ Δb tan β_b of the zone: at
//! most three per slice. A candidate's weight is the fraction of its piece of inclined contact
//! line, `[s_A^c − h_w, s_A^c + h_w]`, inside the zone (`Linear`), or 1 when s_A^c lies in
//! `[S_lo, S_hi)` (`Sharp`).

use super::geometry::{reduce, ToothSet};
use super::line::{FlankPair, LineOfAction};
use crate::model::SliceWeighting;

/// The gap of one slice and the representative tooth of A.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliceGap {
    /// Transverse gap δ_t reduced into (−p_bt/2, p_bt/2], without flank offsets [m].
    pub gap_t_m: f64,
    /// Roll distance s_A of the representative tooth of A [m].
    pub roll_a_m: f64,
    /// Index of that tooth (0 ≤ k < z_A).
    pub tooth_a: i64,
}

/// One candidate tooth pair of a slice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Roll distance of the contact point in A's coordinate, s_A^c [m].
    pub contact_roll_m: f64,
    /// Slice weight w ∈ [0, 1] (before any `Normalised` rescaling).
    pub weight: f64,
    /// Tooth index of A.
    pub tooth_a: i64,
}

/// Roll distance of the representative tooth of side `side` of `teeth` at body angle θ, tangency
/// angle τ and local axial coordinate ζ, and that tooth's index.
fn roll(teeth: &ToothSet, side: usize, theta: f64, tau: f64, zeta: f64) -> (f64, i64) {
    let s = &teeth.sides[side];
    let x = (theta - tau) + s.base_point_rad + teeth.twist_rad_per_m * zeta;
    let (reduced, n) = reduce(x, teeth.angular_pitch_rad());
    let z = i64::from(teeth.teeth);
    (s.orientation * s.base_radius_m * reduced, (-(n as i64)).rem_euclid(z))
}

impl FlankPair {
    /// §3.3: the gap of the slice at local axial coordinates ζ_A, ζ_B [m] for body angles θ_A, θ_B
    /// [rad] and the current `line`.
    pub fn slice_gap(&self, line: &LineOfAction, theta: [f64; 2], zeta: [f64; 2]) -> SliceGap {
        let (sa, tooth_a) = roll(&self.teeth_a, self.side_a, theta[0], line.tau_a_rad, zeta[0]);
        let (sb, _) = roll(&self.teeth_b, self.side_b, theta[1], line.tau_b_rad, zeta[1]);
        let raw = if self.internal { line.length_m + sb - sa } else { sa + sb - line.length_m };
        SliceGap { gap_t_m: reduce(raw, self.base_pitch_m).0, roll_a_m: sa, tooth_a }
    }

    /// §3.4: the active zone [S_lo, S_hi] in A's roll coordinate for the tangent length L [m].
    pub fn zone_m(&self, length_m: f64) -> (f64, f64) {
        let (a_lo, a_hi) = self.teeth_a.sides[self.side_a].roll_range_m;
        let (b_lo, b_hi) = self.teeth_b.sides[self.side_b].roll_range_m;
        let (lo, hi) = if self.internal {
            (length_m + b_lo, length_m + b_hi)
        } else {
            (length_m - b_hi, length_m - b_lo)
        };
        (a_lo.max(lo), a_hi.min(hi))
    }

    /// Roll distance of the contact point of a pair with gap δ_t whose A crossing is at s_A.
    pub fn contact_roll_m(&self, roll_a_m: f64, gap_t_m: f64) -> f64 {
        if self.internal {
            roll_a_m + 0.5 * gap_t_m
        } else {
            roll_a_m - 0.5 * gap_t_m
        }
    }

    /// Calls `visit` for every candidate pair of a slice whose representative contact lies at
    /// `contact_roll_m` (tooth `tooth_a`): the teeth spaced p_bt apart whose contact lies within
    /// `half_spread_m` of the zone `(lo, hi)`, with their weights.
    pub fn for_each_candidate(
        &self,
        zone: (f64, f64),
        contact_roll_m: f64,
        tooth_a: i64,
        half_spread_m: f64,
        weighting: SliceWeighting,
        mut visit: impl FnMut(Candidate),
    ) {
        let p = self.base_pitch_m;
        let (lo, hi) = zone;
        let start = lo - half_spread_m;
        let mut s = start + (contact_roll_m - start).rem_euclid(p);
        let z = i64::from(self.teeth_a.teeth);
        let o = self.teeth_a.sides[self.side_a].orientation as i64;
        while s <= hi + half_spread_m {
            let weight = slice_weight(s, zone, half_spread_m, weighting);
            let shift = ((s - contact_roll_m) / p).round() as i64;
            visit(Candidate { contact_roll_m: s, weight, tooth_a: (tooth_a + o * shift).rem_euclid(z) });
            s += p;
        }
    }
}

/// §4.2: the weight of a contact at roll distance s with half-spread h in the zone (lo, hi).
pub fn slice_weight(s: f64, (lo, hi): (f64, f64), h: f64, weighting: SliceWeighting) -> f64 {
    let sharp = || if s >= lo && s < hi { 1.0 } else { 0.0 };
    match weighting {
        SliceWeighting::Sharp => sharp(),
        SliceWeighting::Linear | SliceWeighting::Normalised => {
            if h <= 0.0 {
                return sharp();
            }
            ((s + h).min(hi) - (s - h).max(lo)).max(0.0) / (2.0 * h)
        }
    }
}
