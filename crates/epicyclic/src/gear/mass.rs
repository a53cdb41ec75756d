//! Mass and polar moment of a gear body idealised as a steel annulus (MODEL.md §2.7).

/// Mass [kg] and polar moment of inertia about the axis [kg·m²].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MassProperties {
    /// Mass m [kg].
    pub mass_kg: f64,
    /// Polar moment J [kg·m²].
    pub inertia_kg_m2: f64,
}

/// Annulus of density ρ, outer radius r_o, inner radius r_i and width b:
/// `m = ρ π (r_o² − r_i²) b`, `J = m (r_o² + r_i²) / 2`.
pub fn annulus_mass_properties(
    density_kg_per_m3: f64,
    outer_radius_m: f64,
    inner_radius_m: f64,
    width_m: f64,
) -> MassProperties {
    let (ro2, ri2) = (outer_radius_m.powi(2), inner_radius_m.powi(2));
    let mass_kg = density_kg_per_m3 * std::f64::consts::PI * (ro2 - ri2) * width_m;
    MassProperties { mass_kg, inertia_kg_m2: 0.5 * mass_kg * (ro2 + ri2) }
}
