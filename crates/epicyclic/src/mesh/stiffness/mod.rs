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

/// Above this many contact lines in the plane of action, [`contact_line_length_m`] sums the
/// lines in closed form instead of one by one: real gears have a few (ε_α + ε_β ≲ 10), and an
/// absurd face width (8e13 mm gave 2e12 lines) must not make one evaluation last minutes.
const LINES_SUMMED_ONE_BY_ONE: f64 = 4096.0;

/// Total contact-line length L(τ) [m] of a helical mesh with transverse contact ratio ε_α, base
/// pitch p_bt [m], face width b [m] and base helix angle β_b [rad] (MODEL.md §6.4).
pub fn contact_line_length_m(tau: f64, eps: f64, pitch_m: f64, width_m: f64, base_helix_rad: f64) -> f64 {
    let g_alpha = eps * pitch_m;
    let tan_b = base_helix_rad.tan();
    let reach = g_alpha + width_m * tan_b;
    if tan_b != 0.0 && reach / pitch_m > LINES_SUMMED_ONE_BY_ONE {
        return long_face_line_length_m(tau, g_alpha, pitch_m, width_m, base_helix_rad);
    }
    summed_line_length_m(tau, g_alpha, pitch_m, width_m, base_helix_rad)
}

/// L(τ) line by line: line j sits at c_j = (τ + j) p_bt along the plane of action.
fn summed_line_length_m(tau: f64, g_alpha: f64, pitch_m: f64, width_m: f64, base_helix_rad: f64) -> f64 {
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

/// L(τ) of a helical mesh with many lines (β_b ≠ 0): with a = min(g_α, b tan β_b) and
/// B = max(g_α, b tan β_b), a line at c < a has length c / sin β_b (it rises from the corner), a
/// line at a ≤ c ≤ B spans the plateau min(g_α / tan β_b, b) / cos β_b, and a line at
/// B < c ≤ g_α + b tan β_b has (g_α + b tan β_b − c) / sin β_b. The rising and falling lines
/// (about ε_α each) are summed one by one, the plateau lines counted.
fn long_face_line_length_m(tau: f64, g_alpha: f64, pitch_m: f64, width_m: f64, base_helix_rad: f64) -> f64 {
    let tan_b = base_helix_rad.tan();
    let face = width_m * tan_b;
    let (low, high, reach) = (g_alpha.min(face), g_alpha.max(face), g_alpha + face);
    let at = |j: f64| (tau + j) * pitch_m;
    let mut total = 0.0;
    let mut j = 0.0;
    while at(j) < low {
        total += at(j) / tan_b;
        j += 1.0;
    }
    let last_plateau = (high / pitch_m - tau).floor();
    if last_plateau >= j {
        total += (last_plateau - j + 1.0) * low / tan_b;
        j = last_plateau + 1.0;
    }
    while at(j) <= reach {
        total += (reach - at(j)).max(0.0) / tan_b;
        j += 1.0;
    }
    total / base_helix_rad.cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    // The closed form counts the plateau lines that the line-by-line sum adds one at a time, so
    // both give the same L(τ) up to the sum's round-off: n additions of terms of similar size
    // lose at most n ε relative, 2e4 × 1.1e-16 ≈ 2e-12 for the widest case here, well inside 1e-10.
    #[test]
    fn contact_lines_in_closed_form_equal_the_line_by_line_sum() {
        let (eps, pitch) = (1.62, 8.86e-3);
        for beta in [0.05_f64, 0.2, 0.6] {
            for width in [0.08, 2.0, 40.0, 400.0] {
                for k in 0..37 {
                    let tau = f64::from(k) / 37.0;
                    let summed = summed_line_length_m(tau, eps * pitch, pitch, width, beta);
                    let closed = long_face_line_length_m(tau, eps * pitch, pitch, width, beta);
                    assert!(
                        (closed - summed).abs() <= 1e-10 * summed,
                        "β {beta} b {width} τ {tau}: {closed} vs {summed}"
                    );
                }
            }
        }
        // the public function switches to the closed form only past the line limit, and stays fast
        let huge = contact_line_length_m(0.3, eps, pitch, 8e10, 0.2);
        let mean = eps * 8e10 / 0.2_f64.cos();
        assert!((huge / mean - 1.0).abs() < 1e-6, "{}", huge / mean);
    }
}
