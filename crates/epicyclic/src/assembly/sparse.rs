//! Sparse element vectors g: every element contributes k g gᵀ to K and c g gᵀ to C, which keeps
//! both matrices exactly symmetric by construction (MODEL.md §4.1).

use crate::math::Matrix;

/// A sparse vector over the global DOFs: `(dof index, coefficient)` pairs.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct SparseVector {
    /// Non-zero entries.
    pub entries: Vec<(usize, f64)>,
}

impl SparseVector {
    /// Unit vector on one DOF.
    pub fn unit(dof: usize) -> Self {
        Self { entries: vec![(dof, 1.0)] }
    }

    /// gᵀ x.
    pub fn dot(&self, x: &[f64]) -> f64 {
        self.entries.iter().map(|&(i, g)| g * x[i]).sum()
    }

    /// out += s g.
    pub fn axpy(&self, s: f64, out: &mut [f64]) {
        for &(i, g) in &self.entries {
            out[i] += s * g;
        }
    }

    /// A += s g gᵀ (exactly symmetric: each product g_i g_j is formed once per pair of entries).
    pub fn add_outer(&self, s: f64, a: &mut Matrix) {
        for &(i, gi) in &self.entries {
            for &(j, gj) in &self.entries {
                a.add(i, j, s * (gi * gj));
            }
        }
    }
}
