//! Validity warnings on results: outputs that a model computes faithfully but that its physics
//! does not cover. They go to the user (stderr and `warnings: [...]` in the JSON), never silently.

use crate::analysis::LoadSharing;
use crate::assembly::System;
use crate::model::human_number;

/// A warning for every star of a stage with a linear mesh law whose mesh force falls to zero or
/// below (minimum LSC ≤ 0): the linear law then carries tension, which real teeth cannot, so the
/// load sharing there is not physical. Stages with a contact law (their force stops at zero) are
/// not reported.
pub fn tension_warnings(system: &System, sharing: &LoadSharing) -> Vec<String> {
    let mut out = Vec::new();
    for (s, stage) in sharing.stages.iter().enumerate() {
        let linear = system
            .stages
            .get(s)
            .is_some_and(|st| st.meshes.iter().all(|&m| system.meshes[m].law.is_linear()));
        if !linear {
            continue;
        }
        let tense: Vec<String> = stage
            .star_min
            .iter()
            .enumerate()
            .filter(|(_, &lsc)| lsc <= 0.0)
            .map(|(i, &lsc)| format!("star {} (min LSC {})", i + 1, human_number(lsc)))
            .collect();
        if !tense.is_empty() {
            out.push(format!(
                "{}: the mesh force falls to zero or below at {}: the linear law carries tension there, which teeth cannot, so this load sharing is not physical; run `simulate` with stage{}.law = {{ kind = \"ContactLoss\" }} (or Backlash)",
                stage.name,
                tense.join(", "),
                s + 1
            ));
        }
    }
    out
}

/// The first non-finite mesh force of a sampled history, named (`stage 1 star 2 mesh force at
/// t = 0.0125 s`), or `None` when every force is finite: the output guard of the user-level runs.
pub fn first_non_finite_force(system: &System, times_s: &[f64], forces_n: &[Vec<f64>]) -> Option<String> {
    times_s.iter().zip(forces_n).find_map(|(t, row)| {
        row.iter().position(|f| !f.is_finite()).map(|m| {
            let name = system.meshes.get(m).map_or_else(|| format!("mesh {m}"), |mesh| mesh.name.clone());
            format!("the {name} mesh force at t = {} s is {}", human_number(*t), row[m])
        })
    })
}
