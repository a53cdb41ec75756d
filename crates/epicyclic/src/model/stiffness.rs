//! Mesh stiffness from geometry in the model (STIFFNESS.md §7.1): each stage's mean k̄ is a value,
//! ISO 6336-1 Method B or the potential-energy mean (drive flank), and its shape one of the
//! stiffness models; a potential-energy shape is built here, once, so the solvers see only a
//! stiffness law.

use super::spec::{StageSpec, StiffnessMean, TrainSpec};
use super::train::StageModel;
use super::ModelError;
use crate::gear::{Flank, MeshGeometry};
use crate::mesh::iso6336::{method_b, InternalReading, IsoBreakdown, IsoInput};
use crate::mesh::potential_energy::{
    default_tip_radius_coeff, FlankStiffness, GearPair, GeometryError, Material,
};
use crate::mesh::{PathStiffness, StiffnessModel};

/// What validation resolved for one stage's stiffness.
pub(super) struct ResolvedStiffness {
    /// Mean k̄ [N/m].
    pub mean_n_per_m: f64,
    /// Shape (a potential-energy request replaced by its table).
    pub model: StiffnessModel,
    /// Warnings of the computation.
    pub warnings: Vec<String>,
}

impl TrainSpec {
    /// Material of the gears in SI.
    pub(super) fn gear_material(&self) -> Result<Material, ModelError> {
        let m = &self.material;
        let e = m.youngs_modulus_gpa;
        if !(e.is_finite() && e > 0.0) {
            return Err(invalid(
                "material.youngs_modulus_gpa",
                format!("{e} GPa"),
                "must be a finite number > 0",
            ));
        }
        let nu = m.poisson_ratio;
        if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
            return Err(invalid(
                "material.poisson_ratio",
                format!("{nu}"),
                "must lie strictly between -1 and 0.5",
            ));
        }
        Ok(Material { youngs_modulus_pa: e * 1e9, poisson: nu })
    }

    /// Nominal line loads F_t/b [N/mm] of the two stages at the reference circles, from the input
    /// torque: F_t = T_in/(N r_ring) in stage 1 and T_out/(N r_sun) with the ideal output torque
    /// T_out = T_in z_p1 z_S/(z_I z_p2) in stage 2.
    pub(super) fn line_loads_n_per_mm(&self, n: usize, meshes: [&MeshGeometry; 2]) -> [f64; 2] {
        let t = &self.teeth;
        let torque = self.operating.input_torque_nm.abs();
        let out = torque * f64::from(t.small_star) * f64::from(t.sun)
            / (f64::from(t.ring) * f64::from(t.large_star));
        let nf = n as f64;
        let load = |m: &MeshGeometry, torque: f64, r: f64| torque / (nf * r) / (m.face_width_m * 1e3);
        [
            load(meshes[0], torque, meshes[0].outer.pitch_radius_m()),
            load(meshes[1], out, meshes[1].inner.pitch_radius_m()),
        ]
    }

    /// The gear pair of a stage for the stiffness models: bores κ r of the external gears, rack
    /// tip radius given or the S9 default.
    pub(super) fn gear_pair(&self, mesh: MeshGeometry, material: Material) -> GearPair {
        let form = mesh.inner.form;
        let coeff = self.tooth.rack_tip_radius_coeff.unwrap_or_else(|| {
            default_tip_radius_coeff(
                form.addendum_coeff,
                form.dedendum_coeff,
                [form.drive_pressure_angle_rad, form.coast_pressure_angle_rad],
            )
        });
        let bore = |g: &crate::gear::Gear| {
            if g.internal {
                0.0
            } else {
                self.material.bore_ratio * g.pitch_radius_m()
            }
        };
        GearPair {
            mesh,
            material,
            bore_radius_m: [bore(&mesh.outer), bore(&mesh.inner)],
            tip_radius_coeff: [coeff, coeff],
        }
    }
}

/// Resolves the mean and the shape of one stage; `bore_ratio` names the bore field in errors.
pub(super) fn resolve(
    stage: &str,
    s: &StageSpec,
    pair: &GearPair,
    line_load_n_per_mm: f64,
    bore_ratio: f64,
) -> Result<ResolvedStiffness, ModelError> {
    let build = || FlankStiffness::new(pair, Flank::Drive).map_err(|e| geometry_error(stage, &e, bore_ratio));
    let pe = match (s.stiffness_mean, s.stiffness_model) {
        (StiffnessMean::PotentialEnergy, _) | (_, StiffnessModel::PotentialEnergy) => Some(build()?),
        _ => None,
    };
    let mut warnings: Vec<String> = pe
        .iter()
        .flat_map(|p| p.warnings.iter().map(|w| format!("{stage}: {}", w.trim_start_matches("warning: "))))
        .collect();
    let mean_n_per_m = match (s.stiffness_mean, &pe) {
        (StiffnessMean::Iso6336, _) => {
            let iso = iso_breakdown(pair, Flank::Drive, s.iso_internal_reading, line_load_n_per_mm);
            // the load correction and the ε_α < 1.2 rule change or qualify the value: warn; the
            // C_B extrapolation of asymmetric drive flanks (S4) is reported by `epicyclic
            // stiffness` in its notes, not on every run (the presets validate without warnings)
            let flagged = iso.notes.iter().filter(|n| n.starts_with("load") || n.contains("ε_α"));
            warnings
                .extend(flagged.map(|n| format!("{stage}: ISO 6336: {}", n.trim_start_matches("warning: "))));
            iso.k_n_per_m
        }
        (StiffnessMean::PotentialEnergy, Some(p)) => p.table.exact_mean_n_per_m(),
        _ => positive(&format!("{stage}.mesh_stiffness_n_per_m"), s.mesh_stiffness_n_per_m)?,
    };
    let model = match (s.stiffness_model, &pe) {
        (StiffnessModel::PotentialEnergy, Some(p)) => {
            StiffnessModel::PathTable(PathStiffness::from_table(&p.table))
        }
        (m, _) => m,
    };
    Ok(ResolvedStiffness { mean_n_per_m, model, warnings })
}

/// ISO Method B for one flank of a stage's pair.
pub fn iso_breakdown(
    pair: &GearPair,
    flank: Flank,
    reading: InternalReading,
    line_load_n_per_mm: f64,
) -> IsoBreakdown {
    method_b(&IsoInput::for_pair(pair, flank, reading, Some(line_load_n_per_mm)))
}

impl StageModel {
    /// ISO 6336-1 Method B of this stage on one flank, with the stage's nominal line load.
    pub fn iso(&self, flank: Flank) -> IsoBreakdown {
        iso_breakdown(&self.pair, flank, self.iso_internal_reading, self.line_load_n_per_mm)
    }

    /// The potential-energy stiffness of this stage on one flank.
    pub fn potential_energy(&self, flank: Flank) -> Result<FlankStiffness, GeometryError> {
        FlankStiffness::new(&self.pair, flank)
    }
}

fn positive(path: &str, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(invalid(path, format!("{v} N/m"), "must be a finite number > 0"))
    }
}

fn invalid(path: &str, value: String, expected: &str) -> ModelError {
    ModelError::Invalid { path: path.to_string(), value, expected: expected.to_string() }
}

/// A geometry error of the potential-energy model as a model error naming the field.
fn geometry_error(stage: &str, e: &GeometryError, bore_ratio: f64) -> ModelError {
    match *e {
        GeometryError::BoreBeyondRoot { bore_mm, root_mm, gear } => ModelError::Invalid {
            path: "material.bore_ratio".into(),
            value: format!("{bore_ratio} (bore radius {bore_mm:.2} mm)"),
            expected: format!(
                "{stage}: the bore of gear {} must stay inside its root circle ({root_mm:.2} mm)",
                gear + 1
            ),
        },
        GeometryError::ContactRatioBelowOne { flank, eps } => ModelError::Invalid {
            path: format!(
                "{stage}.{}_pressure_angle_deg",
                if flank == Flank::Drive { "drive" } else { "coast" }
            ),
            value: format!("ε_α = {eps:.4}"),
            expected: "a transverse contact ratio ≥ 1".into(),
        },
        GeometryError::TipRadiusDoesNotFit { coeff, max, .. } => ModelError::Invalid {
            path: "tooth.rack_tip_radius_coeff".into(),
            value: format!("{coeff}"),
            expected: format!(
                "{stage}: must lie in (0, {max:.5}] (S9: both rack tip arcs must fit the rack)"
            ),
        },
    }
}
