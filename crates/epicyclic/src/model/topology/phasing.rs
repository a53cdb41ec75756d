//! The sun–ring phase of simple planets (PLANETARY.md §9.3) applied to a validated topology: the
//! ring mesh's offset τ_r0 follows from the sun mesh's τ_s0 and the geometry, so that
//! τ_rn − τ_sn = γ_rs for every planet (§9.2, with the assembly condition).
//!
//! With all Θ = 0 at t = 0, `τ_hn(0) = frac(−s_h z_h ψ_n/2π + τ_h0)` (§9.1) and s_r = −s_s, so
//! `τ_r1 − τ_s1 = τ_r0 − τ_s0 + s_s (z_s + z_r) ψ_1/2π`; hence
//! `τ_r0 = τ_s0 + γ_rs − s_s (z_s + z_r) ψ_1/2π`.

use super::validate::Rack;
use super::{MemberKind, Topology};
use crate::gear::phasing::{cycle_fraction, StandardTeeth, SunRingGeometry};
use crate::model::ModelError;
use std::f64::consts::TAU;

/// Sets the ring-mesh phase of every simple planet whose sun and ring carry tooth data;
/// `racks[j]` is the tooth data of member j.
pub(super) fn apply_sun_ring_phase(topo: &mut Topology, racks: &[Option<Rack>]) -> Result<(), ModelError> {
    for s in 0..topo.planet_sets.len() {
        let Some((sun, ring, gamma)) = sun_ring(topo, s, racks) else { continue };
        let set = &topo.planet_sets[s];
        let mesh = &set.steps[0].meshes;
        if mesh[ring].phase_offset != 0.0 {
            return Err(ModelError::Invalid {
                path: format!("planet_set[{s}].steps[0].meshes[{ring}].mesh_phase_offset"),
                value: format!("{} cycles", crate::model::human_number(mesh[ring].phase_offset)),
                expected: "0: the ring mesh of a simple planet takes its phase from the sun mesh and the tooth geometry (PLANETARY.md §9.3)".into(),
            });
        }
        let teeth = |i: usize| f64::from(topo.members[mesh[i].gear].teeth.unwrap_or(0));
        let spin = topo.relative_spin(mesh[sun].gear, s);
        let tau_r0 =
            mesh[sun].phase_offset + gamma - spin * (teeth(sun) + teeth(ring)) * set.angles_rad[0] / TAU;
        topo.planet_sets[s].steps[0].meshes[ring].phase_offset = cycle_fraction(tau_r0);
    }
    Ok(())
}

/// (sun mesh index, ring mesh index, γ_rs) of set `s` when it is a simple planet meshing one sun
/// and one ring, all with tooth data.
fn sun_ring(topo: &Topology, s: usize, racks: &[Option<Rack>]) -> Option<(usize, usize, f64)> {
    let set = &topo.planet_sets[s];
    let [step] = set.steps.as_slice() else { return None };
    let kind = |i: usize| topo.members[step.meshes[i].gear].kind;
    let find = |k: MemberKind| (0..step.meshes.len()).find(|&i| kind(i) == k);
    let (sun, ring) = (find(MemberKind::ExternalGear)?, find(MemberKind::InternalGear)?);
    if step.meshes.len() != 2 {
        return None;
    }
    let (gs, gr) = (step.meshes[sun].gear, step.meshes[ring].gear);
    let rack = racks[gs]?;
    let teeth = [topo.members[gs].teeth?, step.teeth?, topo.members[gr].teeth?];
    let geometry = SunRingGeometry::standard(&StandardTeeth {
        teeth,
        transverse_module_m: rack.module_m / rack.beta.cos(),
        pressure_angle_rad: rack.alpha_t(),
        addendum_m: rack.module_m,
    });
    // the planet turns against the sun relative to the carrier (external mesh)
    let planet_spin = -topo.relative_spin(gs, s);
    Some((sun, ring, geometry.lattice_phase(topo.load_sense(gs), planet_spin)))
}
