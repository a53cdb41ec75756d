//! Both flanks of every tooth of a gear as exact involutes of their own base circles
//! (CONTACT.md §2.1–§2.5).
//!
//! A tooth has a CCW-facing side (+, outward normal with a positive CCW tangential component) and
//! a CW-facing side (−). Side ± has the transverse pressure angle α_t^± at the reference circle,
//! the base radius r_b^± = r cos α_t^± and the base pitch 2π r_b^±/z. The reference-circle arc
//! thinning Δs is split equally between the two sides (C4), so the angular half-thickness at
//! radius ρ (cos α^±(ρ) = r_b^±/ρ) is
//!
//! * external: ψ^±(ρ) = π/(2z) − Δs/(2r) + inv α_t^± − inv α^±(ρ),
//! * ring:     ψ^±(ρ) = π/(2z) − Δs/(2r) − inv α_t^± + inv α^±(ρ).
//!
//! Tooth k has its centre line at polar angle θ + 2πk/z about the tooth-set centre, its + flank
//! at θ + 2πk/z + ψ^+(ρ) and its − flank at θ + 2πk/z − ψ^−(ρ). The involute of side ± starts on
//! its base circle at the base-point angle λ_k = θ + 2πk/z + λ₀^± with
//! λ₀^± = ±(π/(2z) − Δs/(2r) ± inv α_t^±) (+ inv for external gears, − for the ring).
//!
//! Involute property (§2.3): a line tangent to the base circle at polar angle τ is crossed by the
//! flank of tooth k at roll distance s_k = o r_b (λ_k − τ) from the tangency point, with the
//! orientation o = +1 (external +, ring −) or −1 (external −, ring +). The active flank is the
//! roll range between the form circle and the tip (§2.4); C2: the involute reaches the root
//! circle (external r_F = max(r_f, r_b), ring r_F = r_f). A transverse section at axial position
//! ζ from mid-face is the mid-face section turned by h ζ tan β / r (§2.5), the same for both
//! sides because the lead is common.

use crate::gear::{involute, involute_roll_length, Flank, Gear};
use std::f64::consts::PI;

/// Index of the CCW-facing (+) side in [`ToothSet::sides`].
pub const CCW: usize = 0;
/// Index of the CW-facing (−) side in [`ToothSet::sides`].
pub const CW: usize = 1;

/// One side (+ or −) of every tooth of a gear.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FlankSide {
    /// Whether this side is the drive or the coast flank.
    pub flank: Flank,
    /// Transverse pressure angle α_t at the reference circle [rad].
    pub pressure_angle_rad: f64,
    /// Base radius r_b [m].
    pub base_radius_m: f64,
    /// Orientation o = ±1: +1 when the involute crosses the tangents of its base circle on the CCW
    /// side of the tangency point.
    pub orientation: f64,
    /// Base-point angle λ₀ of tooth 0 relative to the body angle [rad].
    pub base_point_rad: f64,
    /// Active roll-distance range [s_lo, s_hi] from the base circle [m] (§2.4).
    pub roll_range_m: (f64, f64),
}

/// The tooth set of one gear body: both flank sides, the helix twist and the tooth count.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ToothSet {
    /// Number of teeth z.
    pub teeth: u32,
    /// True for the internal (ring) gear.
    pub internal: bool,
    /// Reference radius r [m].
    pub pitch_radius_m: f64,
    /// Reference-circle arc thinning Δs of every tooth [m].
    pub thinning_m: f64,
    /// Helix twist sign h = ±1.
    pub helix_sign: f64,
    /// Turn of a transverse section per metre of axial position, h tan β / r [rad/m].
    pub twist_rad_per_m: f64,
    /// The sides, indexed by [`CCW`] and [`CW`].
    pub sides: [FlankSide; 2],
}

impl ToothSet {
    /// The tooth set of `gear` whose drive flank is side `drive_side` ([`CCW`] or [`CW`]), with
    /// arc thinning `thinning_m` [m] and helix sign `helix_sign` (±1).
    pub fn new(gear: &Gear, drive_side: usize, thinning_m: f64, helix_sign: f64) -> Self {
        let z = f64::from(gear.teeth);
        let r = gear.pitch_radius_m();
        let half = PI / (2.0 * z) - thinning_m / (2.0 * r);
        let side = |index: usize| {
            let flank = if index == drive_side { Flank::Drive } else { Flank::Coast };
            let alpha = gear.form.transverse_pressure_angle_rad(flank);
            let rb = gear.base_radius_m(flank);
            let sign = if index == CCW { 1.0 } else { -1.0 };
            let inv = if gear.internal { -involute(alpha) } else { involute(alpha) };
            let orientation = if gear.internal { -sign } else { sign };
            FlankSide {
                flank,
                pressure_angle_rad: alpha,
                base_radius_m: rb,
                orientation,
                base_point_rad: sign * (half + inv),
                roll_range_m: roll_range(gear, rb),
            }
        };
        Self {
            teeth: gear.teeth,
            internal: gear.internal,
            pitch_radius_m: r,
            thinning_m,
            helix_sign,
            twist_rad_per_m: helix_sign * gear.form.helix_angle_rad.tan() / r,
            sides: [side(CCW), side(CW)],
        }
    }

    /// Index of the side that is `flank`.
    pub fn side_of(&self, flank: Flank) -> usize {
        if self.sides[CCW].flank == flank {
            CCW
        } else {
            CW
        }
    }

    /// Angular pitch 2π/z [rad].
    pub fn angular_pitch_rad(&self) -> f64 {
        std::f64::consts::TAU / f64::from(self.teeth)
    }

    /// Angular half-thickness ψ of side `side` at radius ρ [rad] (module docs); `None` inside
    /// that side's base circle.
    pub fn half_thickness_rad(&self, side: usize, radius_m: f64) -> Option<f64> {
        let s = &self.sides[side];
        if radius_m < s.base_radius_m {
            return None;
        }
        let alpha_rho = (s.base_radius_m / radius_m).acos();
        let z = f64::from(self.teeth);
        let base = PI / (2.0 * z) - self.thinning_m / (2.0 * self.pitch_radius_m);
        let sign = if self.internal { -1.0 } else { 1.0 };
        Some(base + sign * (involute(s.pressure_angle_rad) - involute(alpha_rho)))
    }

    /// Point of the involute of side `side` of the tooth whose base point lies at polar angle λ,
    /// unrolled by the roll angle φ (φ has the sign of −o on the physical branch), relative to
    /// the tooth-set centre [m]: `r_b (n(λ+φ) − φ t(λ+φ))` with n, t the radial and CCW tangent
    /// unit vectors. Its roll distance from the tangency point at λ + φ is −o r_b φ.
    pub fn involute_point_m(&self, side: usize, lambda_rad: f64, roll_rad: f64) -> [f64; 2] {
        let rb = self.sides[side].base_radius_m;
        let (s, c) = (lambda_rad + roll_rad).sin_cos();
        [rb * (c + roll_rad * s), rb * (s - roll_rad * c)]
    }
}

/// §2.4 with C2: external [√(max(r_f, r_b)² − r_b²), √(r_a² − r_b²)], ring
/// [√(r_a² − r_b²), √(r_f² − r_b²)].
fn roll_range(gear: &Gear, rb: f64) -> (f64, f64) {
    let (tip, root) = (gear.tip_radius_m(), gear.root_radius_m());
    if gear.internal {
        (involute_roll_length(tip, rb), involute_roll_length(root, rb))
    } else {
        (involute_roll_length(root.max(rb), rb), involute_roll_length(tip, rb))
    }
}

/// Angle `x` reduced into (−p/2, p/2] by whole multiples of `p`, and the multiple:
/// `x = reduced + p · n`.
pub(crate) fn reduce(x: f64, p: f64) -> (f64, f64) {
    let n = (x / p).round();
    (x - n * p, n)
}
