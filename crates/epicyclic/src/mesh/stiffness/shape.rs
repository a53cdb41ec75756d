//! A compact, `Copy` stiffness shape for the solvers (STIFFNESS.md §3.8): the potential-energy
//! pair stiffness along the path, resampled on [`SHAPE_NODES`] nodes, and the closed slice formula.
//!
//! The solvers see only s(τ) = k(τ)/k̄. The cumulative 𝒦(ξ) = ∫₀^ξ κ is stored with its derivative
//! κ at every node and interpolated by cubic Hermite segments (error O(h⁴)); its cycle mean is
//! k̄ = b 𝒦(g_α)/p_bt exactly, so the mean of s is 1 by construction. The type is `Copy` (no heap)
//! because [`StiffnessVariation`](super::StiffnessVariation) is.

use super::potential_energy::{mesh_sum, PathTable};

/// Nodes of the resampled path table.
pub const SHAPE_NODES: usize = 257;

/// The potential-energy mesh-stiffness shape of one mesh flank.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathStiffness {
    /// 𝒦 at the nodes, divided by 𝒦(g_α).
    cumulative: [f64; SHAPE_NODES],
    /// κ at the nodes times g_α / 𝒦(g_α) (the derivative of the normalised 𝒦 in units of ξ/g_α).
    rate: [f64; SHAPE_NODES],
    /// Path of contact g_α [m].
    pub path_m: f64,
    /// Transverse base pitch p_bt [m].
    pub pitch_m: f64,
    /// Lead b tan β_b [m].
    pub lead_m: f64,
    /// Face width b [m].
    pub width_m: f64,
}

impl PathStiffness {
    /// Resamples a potential-energy path table.
    pub fn from_table(table: &PathTable) -> Self {
        let total = table.cumulative_n_per_m[table.cumulative_n_per_m.len() - 1];
        let mut cumulative = [0.0; SHAPE_NODES];
        let mut rate = [0.0; SHAPE_NODES];
        for i in 0..SHAPE_NODES {
            let xi = table.path_m * i as f64 / (SHAPE_NODES - 1) as f64;
            cumulative[i] = table.cumulative_at(xi) / total;
            rate[i] = table.kappa_at(xi) * table.path_m / total;
        }
        Self {
            cumulative,
            rate,
            path_m: table.path_m,
            pitch_m: table.pitch_m,
            lead_m: table.lead_m,
            width_m: table.width_m,
        }
    }

    /// Normalised 𝒦 and its derivative at ξ (clipped to the path), by cubic Hermite segments.
    fn hermite(&self, xi_m: f64) -> (f64, f64) {
        let u = (xi_m / self.path_m).clamp(0.0, 1.0) * (SHAPE_NODES - 1) as f64;
        let i = (u.floor() as usize).min(SHAPE_NODES - 2);
        let t = u - i as f64;
        let h = 1.0 / (SHAPE_NODES - 1) as f64;
        let (p0, p1, m0, m1) =
            (self.cumulative[i], self.cumulative[i + 1], self.rate[i] * h, self.rate[i + 1] * h);
        let (t2, t3) = (t * t, t * t * t);
        let value = (2.0 * t3 - 3.0 * t2 + 1.0) * p0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * p1
            + (t3 - t2) * m1;
        let slope = ((6.0 * t2 - 6.0 * t) * p0
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (-6.0 * t2 + 6.0 * t) * p1
            + (3.0 * t2 - 2.0 * t) * m1)
            / h;
        (value, slope)
    }

    /// The factor s(τ) = k(τ)/k̄ (mean 1 over a cycle).
    pub fn factor(&self, tau: f64) -> f64 {
        let g = self.path_m;
        let k = mesh_sum(
            tau,
            self.pitch_m,
            g,
            self.lead_m,
            self.width_m,
            |x| self.hermite(x).0,
            |x| if (0.0..=g).contains(&x) { self.hermite(x).1 / g } else { 0.0 },
        );
        k * self.pitch_m / self.width_m
    }
}

impl serde::Serialize for PathStiffness {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("PathStiffness", 6)?;
        st.serialize_field("path_m", &self.path_m)?;
        st.serialize_field("pitch_m", &self.pitch_m)?;
        st.serialize_field("lead_m", &self.lead_m)?;
        st.serialize_field("width_m", &self.width_m)?;
        st.serialize_field("cumulative", &self.cumulative[..])?;
        st.serialize_field("rate", &self.rate[..])?;
        st.end()
    }
}
