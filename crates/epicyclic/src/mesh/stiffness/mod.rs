//! Time-varying mesh stiffness k(t) = k̄ · factor(τ(t)) (MODEL.md §6).
//!
//! The mesh cycle variable τ ∈ [0, 1) counts tooth passages of the central gear through the mesh
//! position φ_i: `τ = frac(z (Θ(t) − φ_i)/2π + τ₀)` with z = z_I for the ring meshes and z = −z_S
//! for the sun meshes (the sun turns clockwise, so both increase with time). τ = 0 is the instant a
//! new pair enters contact on the drive flank.
//!
//! * Rectangular wave (§6.3): n(τ)/ε with n = ⌊ε⌋ + 1 for τ < ε − ⌊ε⌋, else ⌊ε⌋.
//! * Contact-line length (§6.4): L(τ)/L̄, the total length of the contact lines
//!   `ξ = (τ + j) p_bt − ζ tan β_b` inside the plane of action [0, g_α] × [0, b], with
//!   L̄ = ε_α b / cos β_b.
//! * Potential energy (STIFFNESS.md §3): k(τ)/k̄ from the pair stiffness of both teeth along the
//!   path ([`potential_energy`]), carried to the solvers as a [`PathStiffness`].
//!
//! The mean k̄ itself can come from ISO 6336-1 Method B ([`iso6336`]) or the potential-energy
//! method; the model layer chooses (`stiffness_mean`).

pub mod iso6336;
pub mod potential_energy;
mod shape;

pub use shape::{PathStiffness, SHAPE_NODES};

/// Which stiffness model (the shape of k(τ)/k̄) a mesh uses.
// `PathTable` is a 4 KB fixed-size table on purpose: the enum and `StiffnessVariation` stay `Copy`
// (no heap, shared by the solvers' hot loops, relied on by existing tests).
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize, Default)]
pub enum StiffnessModel {
    /// k = k̄ (the paper's model).
    #[default]
    Constant,
    /// Spur-like rectangular wave between ⌊ε⌋ and ⌊ε⌋ + 1 pairs.
    Rectangular,
    /// Proportional to the total contact-line length of the helical mesh.
    ContactLine,
    /// The potential-energy shape of the drive flank (STIFFNESS.md §3), computed from the gear
    /// geometry when the model is validated (which replaces it by [`StiffnessModel::PathTable`]).
    PotentialEnergy,
    /// A computed potential-energy shape (never read from a model file).
    #[serde(skip_deserializing)]
    PathTable(PathStiffness),
}

/// Everything a mesh needs to evaluate its stiffness factor.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StiffnessVariation {
    /// Model.
    pub model: StiffnessModel,
    /// Rotor (rotating frame) of the central gear that clocks the mesh.
    pub rotor: usize,
    /// Signed tooth count z of the central gear in τ (z_I for the ring, −z_S for the sun).
    pub teeth_factor: f64,
    /// Star angle φ_i [rad].
    pub star_angle_rad: f64,
    /// Phase offset τ₀ (fraction of a mesh cycle).
    pub phase_offset: f64,
    /// Drive-flank transverse contact ratio ε_α.
    pub contact_ratio: f64,
    /// Drive-flank transverse base pitch p_bt [m].
    pub base_pitch_m: f64,
    /// Face width b [m].
    pub face_width_m: f64,
    /// Drive-flank base helix angle β_b [rad].
    pub base_helix_rad: f64,
}

impl StiffnessVariation {
    /// True when the factor is identically 1.
    pub fn is_constant(&self) -> bool {
        self.model == StiffnessModel::Constant
    }

    /// Mesh cycle variable τ ∈ [0, 1) for the central gear at nominal angle `theta_rad`.
    pub fn tau(&self, theta_rad: f64) -> f64 {
        let x =
            self.teeth_factor * (theta_rad - self.star_angle_rad) / std::f64::consts::TAU + self.phase_offset;
        let f = x - x.floor();
        if f >= 1.0 {
            0.0
        } else {
            f
        }
    }

    /// Stiffness factor k/k̄ at cycle position τ.
    pub fn factor(&self, tau: f64) -> f64 {
        match self.model {
            StiffnessModel::Constant => 1.0,
            StiffnessModel::Rectangular => {
                let eps = self.contact_ratio;
                let n_minus = eps.floor();
                let n = if tau < eps - n_minus { n_minus + 1.0 } else { n_minus };
                n / eps
            }
            StiffnessModel::ContactLine => {
                let mean = self.contact_ratio * self.face_width_m / self.base_helix_rad.cos();
                contact_line_length_m(
                    tau,
                    self.contact_ratio,
                    self.base_pitch_m,
                    self.face_width_m,
                    self.base_helix_rad,
                ) / mean
            }
            StiffnessModel::PathTable(shape) => shape.factor(tau),
            // validation always replaces the request by the computed table; an unvalidated
            // request has no geometry and falls back to the constant factor
            StiffnessModel::PotentialEnergy => 1.0,
        }
    }
}

/// Total contact-line length L(τ) [m] of a helical mesh with transverse contact ratio ε_α, base
/// pitch p_bt [m], face width b [m] and base helix angle β_b [rad] (MODEL.md §6.4).
pub fn contact_line_length_m(tau: f64, eps: f64, pitch_m: f64, width_m: f64, base_helix_rad: f64) -> f64 {
    let g_alpha = eps * pitch_m;
    let tan_b = base_helix_rad.tan();
    let reach = g_alpha + width_m * tan_b;
    let mut total = 0.0;
    let mut j = 0.0;
    loop {
        let c = (tau + j) * pitch_m;
        if c > reach {
            break;
        }
        if tan_b == 0.0 {
            if c < g_alpha {
                total += width_m;
            }
        } else {
            let lo = ((c - g_alpha) / tan_b).max(0.0);
            let hi = (c / tan_b).min(width_m);
            total += (hi - lo).max(0.0) / base_helix_rad.cos();
        }
        j += 1.0;
    }
    total
}
