//! What a Monte Carlo summary states about its train, for either model form.

use crate::model::ValidModel;

/// The train facts a Monte Carlo summary reports (`epicyclic mc`, Python `monte_carlo`).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainFacts {
    /// Stars (star train) or planets of the first planet set (topology) per stage.
    pub stars: usize,
    /// Mean mesh stiffness of each stage (star train) or mesh group (topology) [N/m].
    pub mesh_stiffness_n_per_m: Vec<f64>,
    /// Validity warnings on the model (a stiffness beyond twice the ISO 6336 estimate; star
    /// trains only so far).
    pub warnings: Vec<String>,
}

impl TrainFacts {
    /// The facts of a validated model.
    pub fn of(model: &ValidModel) -> Self {
        match model {
            ValidModel::Star(t) => Self {
                stars: t.star_count(),
                mesh_stiffness_n_per_m: t.stages.iter().map(|st| st.stiffness_n_per_m).collect(),
                warnings: crate::validity::stiffness_warnings(t),
            },
            ValidModel::Topology(t) => Self {
                stars: t.planet_sets.first().map_or(0, |s| s.angles_rad.len()),
                mesh_stiffness_n_per_m: t
                    .planet_sets
                    .iter()
                    .flat_map(|set| {
                        set.steps.iter().flat_map(|st| st.meshes.iter().map(|m| m.stiffness_n_per_m))
                    })
                    .collect(),
                warnings: Vec::new(),
            },
        }
    }
}
