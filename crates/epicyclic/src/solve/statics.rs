//! Static equilibrium `K q = F0 − Σ_m k_m ē_m g_m` (§8.1, §4.8), with ē the constant part of each
//! mesh error.

use super::SolveError;
use crate::assembly::System;
use crate::math::Lu;

/// Static displacements and mesh forces.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StaticSolution {
    /// Displacements q [m].
    pub displacements: Vec<f64>,
    /// Mesh forces k (gᵀ q + ē) [N].
    pub mesh_forces_n: Vec<f64>,
}

impl StaticSolution {
    /// Solves the static problem with the constant part of the errors.
    pub fn solve(system: &System) -> Result<Self, SolveError> {
        let lu = Lu::new(&system.stiffness)
            .ok_or_else(|| SolveError::Singular { what: "stiffness".into(), detail: String::new() })?;
        let mut q = system.load_vector();
        for mesh in &system.meshes {
            mesh.g.axpy(-mesh.stiffness_n_per_m * mesh.error.constant_m, &mut q);
        }
        lu.solve_in_place(&mut q);
        let mesh_forces_n: Vec<f64> =
            system.meshes.iter().map(|m| m.stiffness_n_per_m * (m.g.dot(&q) + m.error.constant_m)).collect();
        if let Some(m) = mesh_forces_n.iter().position(|f: &f64| !f.is_finite()) {
            let name = &system.meshes[m].name;
            return Err(SolveError::NonFinite(format!(
                "the static {name} mesh force is {}",
                mesh_forces_n[m]
            )));
        }
        Ok(Self { displacements: q, mesh_forces_n })
    }
}
