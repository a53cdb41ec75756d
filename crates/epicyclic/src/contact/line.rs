//! One mesh flank: the pairing of one side of member A with one side of member B, its current
//! line of action and the exact gradient of its gap (CONTACT.md §3.1, §3.2, §4.4).
//!
//! Stage 1 (internal): A = ring, B = small star; stage 2 (external): A = large star, B = sun.
//! From the current tooth-set centres, e = (C_star − C_central)/a′ with a′ = |C_star − C_central|,
//! e⊥ = rot₉₀(e), and cos α_w = (r_bA − r_bB)/a′ (internal) or (r_bA + r_bB)/a′ (external). With
//! c = cos α_w, s = sin α_w and the flank sign σ (+1 for stage-1 drive and stage-2 coast, −1
//! otherwise) the force direction on B and the tangency directions are
//!
//! d = σ c e⊥ − s e,   n_B = c e + σ s e⊥,   n_A = n_B (internal) or −n_B (external),
//!
//! the tangency points T = C + r_b n, their polar angles τ = atan2(n) and the common tangent length
//! L = a′ sin α_w. The signed base radii κ = ∂δ_t/∂λ are κ_A = ∓o_A r_bA (− for the ring) and
//! κ_B = o_B r_bB. The gradient of the transverse gap δ_t (§3.3) over the coordinates
//! (θ, x, y, z) of A and B is, exactly at any configuration,
//!
//! | | A | B |
//! |---|---|---|
//! | θ | κ_A + d·rot₉₀(ε_A) | κ_B − d·rot₉₀(ε_B) |
//! | (x, y) | +d | −d |
//! | z | −κ_A h_A tan β / r_A | −κ_B h_B tan β / r_B |
//!
//! and the normal gap δ_n = cos β_b δ_t has the gradient g = cos β_b ∇δ_t. The bodies feel one
//! resultant per mesh flank, Q = −F g with F the sum of its slice contact forces (§4.4).

use super::geometry::ToothSet;
use crate::gear::Flank;

/// Rotation by +90°.
pub(crate) fn rot90(v: [f64; 2]) -> [f64; 2] {
    [-v[1], v[0]]
}

pub(crate) fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The kinematic data of one mesh flank that do not change with the state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FlankPair {
    /// Stage (0: ring–small stars, internal; 1: large stars–sun, external).
    pub stage: usize,
    /// Star (0-based).
    pub star: usize,
    /// Drive or coast flank.
    pub flank: Flank,
    /// True for the internal (ring) mesh.
    pub internal: bool,
    /// Body index of member A.
    pub body_a: usize,
    /// Body index of member B.
    pub body_b: usize,
    /// Tooth set of A.
    pub teeth_a: ToothSet,
    /// Tooth set of B.
    pub teeth_b: ToothSet,
    /// Side of A that carries this flank ([`CCW`](super::geometry::CCW) or `CW`).
    pub side_a: usize,
    /// Side of B.
    pub side_b: usize,
    /// Flank sign σ of the line-of-action formulas.
    pub sigma: f64,
    /// Transverse base pitch p_bt, the same on A and B [m].
    pub base_pitch_m: f64,
    /// cos β_b of this flank.
    pub cos_base_helix: f64,
    /// sin β_b of this flank.
    pub sin_base_helix: f64,
}

/// The line of action of a mesh flank at the current centres.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct LineOfAction {
    /// Direction d of the force on B (unit, transverse) [–].
    pub direction: [f64; 2],
    /// Unit vector from C_A to its tangency point T_A.
    pub normal_a: [f64; 2],
    /// Unit vector from C_B to T_B.
    pub normal_b: [f64; 2],
    /// Tangency point T_A [m].
    pub tangency_a_m: [f64; 2],
    /// Tangency point T_B [m].
    pub tangency_b_m: [f64; 2],
    /// Polar angle τ_A of n_A [rad].
    pub tau_a_rad: f64,
    /// Polar angle τ_B of n_B [rad].
    pub tau_b_rad: f64,
    /// Common tangent length L = a′ sin α_w [m].
    pub length_m: f64,
    /// Working transverse pressure angle α_w [rad].
    pub working_angle_rad: f64,
    /// Current centre distance a′ [m].
    pub centre_distance_m: f64,
    /// Signed base radius κ_A = ∂δ_t/∂λ_A [m].
    pub kappa_a_m: f64,
    /// Signed base radius κ_B [m].
    pub kappa_b_m: f64,
}

impl FlankPair {
    /// Base radius of A's side [m].
    pub fn base_radius_a_m(&self) -> f64 {
        self.teeth_a.sides[self.side_a].base_radius_m
    }

    /// Base radius of B's side [m].
    pub fn base_radius_b_m(&self) -> f64 {
        self.teeth_b.sides[self.side_b].base_radius_m
    }

    /// The line of action for tooth-set centres `c_a`, `c_b` [m]; `None` when the centre
    /// distance admits no working pressure angle (|cos α_w| > 1).
    pub fn line(&self, c_a: [f64; 2], c_b: [f64; 2]) -> Option<LineOfAction> {
        let (rb_a, rb_b) = (self.base_radius_a_m(), self.base_radius_b_m());
        let (star, central) = if self.internal { (c_b, c_a) } else { (c_a, c_b) };
        let rel = [star[0] - central[0], star[1] - central[1]];
        let a = rel[0].hypot(rel[1]);
        let e = [rel[0] / a, rel[1] / a];
        let ep = rot90(e);
        let c = if self.internal { (rb_a - rb_b) / a } else { (rb_a + rb_b) / a };
        if c.is_nan() || c.abs() > 1.0 {
            return None;
        }
        let s = (1.0 - c * c).sqrt();
        let sg = self.sigma;
        let d = [sg * c * ep[0] - s * e[0], sg * c * ep[1] - s * e[1]];
        let nb = [c * e[0] + sg * s * ep[0], c * e[1] + sg * s * ep[1]];
        let na = if self.internal { nb } else { [-nb[0], -nb[1]] };
        let (oa, ob) =
            (self.teeth_a.sides[self.side_a].orientation, self.teeth_b.sides[self.side_b].orientation);
        let kappa_a = if self.internal { -oa * rb_a } else { oa * rb_a };
        Some(LineOfAction {
            direction: d,
            normal_a: na,
            normal_b: nb,
            tangency_a_m: [c_a[0] + rb_a * na[0], c_a[1] + rb_a * na[1]],
            tangency_b_m: [c_b[0] + rb_b * nb[0], c_b[1] + rb_b * nb[1]],
            tau_a_rad: na[1].atan2(na[0]),
            tau_b_rad: nb[1].atan2(nb[0]),
            length_m: a * s,
            working_angle_rad: c.acos(),
            centre_distance_m: a,
            kappa_a_m: kappa_a,
            kappa_b_m: ob * rb_b,
        })
    }

    /// Gradient of the normal gap δ_n = cos β_b δ_t over (θ_A, x_A, y_A, z_A, θ_B, x_B, y_B, z_B)
    /// at `line`, with the tooth-set offsets ε_A, ε_B (eccentricity and runout) [m] (module docs).
    pub fn normal_gradient(&self, line: &LineOfAction, eps_a: [f64; 2], eps_b: [f64; 2]) -> [f64; 8] {
        let d = line.direction;
        let cf = self.cos_base_helix;
        let (ka, kb) = (line.kappa_a_m, line.kappa_b_m);
        [
            cf * (ka + dot(d, rot90(eps_a))),
            cf * d[0],
            cf * d[1],
            -cf * ka * self.teeth_a.twist_rad_per_m,
            cf * (kb - dot(d, rot90(eps_b))),
            -cf * d[0],
            -cf * d[1],
            -cf * kb * self.teeth_b.twist_rad_per_m,
        ]
    }
}
