//! Model specification (serde, human units), validation and the validated [`GearTrain`] (SI).
//!
//! Presets are data: [`preset`] returns a [`TrainSpec`]; the `paper` preset is also shipped as
//! `examples/paper.toml` and parses to the identical model.

mod document;
pub mod kinematics;
mod lower;
mod number;
mod overrides;
mod pair;
mod spec;
mod stiffness;
pub mod topology;
mod train;
mod validate;

pub use document::{all_presets, is_topology_text, Document, ModelForm, ValidModel};
pub use lower::lower_star;
pub use number::{human_list, human_number};
pub use pair::{PairKind, PairSpec};
pub use spec::*;
pub use stiffness::iso_breakdown;
pub use topology::{topology_preset, Topology, TopologySpec, TOPOLOGY_PRESETS};
pub use train::*;

/// Errors of the model layer: parsing, overrides and validation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A field has an unacceptable value.
    #[error("{path} = {value}: {expected}")]
    Invalid {
        /// Dotted path of the field in the model file.
        path: String,
        /// The value given, with its unit.
        value: String,
        /// What was expected instead.
        expected: String,
    },
    /// The TOML text could not be read as a model (syntax, unknown key, wrong type).
    #[error("model file: {0}")]
    Parse(String),
    /// A `PATH=VALUE` override could not be applied.
    #[error("override `{assignment}`: {reason}")]
    Override {
        /// The override as given.
        assignment: String,
        /// Why it failed.
        reason: String,
    },
    /// No preset of that name.
    #[error("unknown preset `{name}`; known presets: {known}")]
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// Comma-separated list of known presets.
        known: String,
    },
}

/// Names and one-line descriptions of the built-in presets.
pub const PRESETS: &[(&str, &str)] = &[
    ("paper", "the paper's two-stage asymmetric (20°/30°) star train, Table 2 data, SunAnchored (default)"),
    ("symmetric20", "as `paper` with symmetric 20°/20° teeth in both stages (Table 1 SGSPA)"),
    ("paper-compat", "as `paper` with the paper's double-anchored torsional springs (PaperCompat)"),
    (
        "adams-verification",
        "the paper's ADAMS run (§VII): RingAnchored, 0.01 s speed and torque ramps, IMPACT law, contact-line stiffness, 0.5 s",
    ),
    (
        "adams-paper",
        "the ADAMS virtual prototype as CONTACT.md §9 defines it: adams-verification with perfect geometry (no errors)",
    ),
    (
        "realistic",
        "as `paper` with the mesh stiffness of the real 80 mm gears: ISO 6336-1 Method B means (drive flank), constant",
    ),
    (
        "realistic-tv",
        "as `realistic` with the potential-energy shape of k(τ) (time-varying stiffness, STIFFNESS.md §3)",
    ),
];

/// The built-in preset `name`.
pub fn preset(name: &str) -> Result<TrainSpec, ModelError> {
    let mut spec = TrainSpec::default();
    match name {
        "paper" => {}
        "symmetric20" => {
            spec.stage1.drive_pressure_angle_deg = 20.0;
            spec.stage2.drive_pressure_angle_deg = 20.0;
        }
        "paper-compat" => spec.anchor = AnchorMode::PaperCompat,
        "adams-verification" => adams_verification(&mut spec),
        "adams-paper" => {
            adams_verification(&mut spec);
            spec.errors = ErrorsSpec::zero();
        }
        "realistic" => realistic(&mut spec, StiffnessModel::Constant),
        "realistic-tv" => realistic(&mut spec, StiffnessModel::PotentialEnergy),
        _ => {
            let known = PRESETS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ");
            return Err(ModelError::UnknownPreset { name: name.to_string(), known });
        }
    }
    Ok(spec)
}

/// MODEL.md §10.3 `AdamsVerification` (A20): a very stiff input shaft stands in for the prescribed
/// input motion; speed 0 → 17 r/min and load torque 0 → 3.5e4 N·m (the "rated load torque" read as
/// the output torque, T_in = 2.8e5 N·m) both by STEP over 0.01 s; IMPACT law with the paper's
/// stiffnesses in N/m^1.5; the contact-line stiffness factor on k; Table 2 errors kept; q(0) = 0;
/// 0.5 s with output every 1 ms and a partial-period LSC window [0.1, 0.5] s. Δt = 1e-5 s resolves
/// the contact dynamics (§8.3).
fn adams_verification(spec: &mut TrainSpec) {
    spec.anchor = AnchorMode::RingAnchored;
    spec.shafts.input_stiffness_n_per_m = 1e13;
    spec.operating.input_torque_nm = 2.8e5;
    spec.operating.load_torque_nm = Some(3.5e4);
    spec.operating.speed_ramp_s = Some(0.01);
    spec.operating.torque_ramp_s = Some(0.01);
    for (stage, k) in [(&mut spec.stage1, 2.85e10), (&mut spec.stage2, 3.10e10)] {
        stage.law = MeshLawSpec::Impact {
            stiffness: k,
            exponent: 1.5,
            max_damping_ns_per_m: 1e6,
            full_damping_depth_mm: 0.1,
        };
        stage.stiffness_model = StiffnessModel::ContactLine;
    }
    spec.simulation = SimulationSpec {
        method: IntegratorKind::Hht,
        window_start_s: 0.1,
        window_periods: 1,
        window_end_s: Some(0.5),
        dt_s: 1e-5,
        output_dt_s: Some(1e-3),
        steps_per_mesh_period: None,
        hht_alpha: -0.05,
        rtol: 1e-3,
        atol: 1e-6,
        initial: InitialState::Zero,
    };
}

/// STIFFNESS.md §7.3 (S18): the default train with its ISO 6336-1 Method B mean stiffness
/// (drive flanks, 1.8608e9 / 1.7193e9 N/m) and the given shape.
fn realistic(spec: &mut TrainSpec, shape: StiffnessModel) {
    for stage in [&mut spec.stage1, &mut spec.stage2] {
        stage.stiffness_mean = StiffnessMean::Iso6336;
        stage.stiffness_model = shape;
    }
}

impl TrainSpec {
    /// Parses a model file. Unknown keys are errors; omitted keys take the `paper` defaults.
    pub fn from_toml_str(text: &str) -> Result<Self, ModelError> {
        toml::from_str(text).map_err(|e| ModelError::Parse(e.to_string()))
    }

    /// Writes the spec as TOML.
    pub fn to_toml_string(&self) -> Result<String, ModelError> {
        toml::to_string(self).map_err(|e| ModelError::Parse(e.to_string()))
    }

    /// The same model with every derived default written out: equal star angles, axial support
    /// stiffnesses, runout phases, masses and inertias from geometry, load torque. Validating the
    /// result gives the same [`GearTrain`].
    pub fn resolved(&self) -> Result<Self, ModelError> {
        let train = self.validate()?;
        let mut out = self.clone();
        // the degrees as given (or the equal spacing in degrees), not a round trip through radians
        let n = train.star_angles_rad.len();
        out.star_angles_deg =
            Some(self.star_angles_deg.clone().unwrap_or_else(|| validate::equal_star_angles_deg(n)));
        out.operating.load_torque_nm = Some(train.load_torque_nm);
        for (stage, model) in [&mut out.stage1, &mut out.stage2].into_iter().zip(&train.stages) {
            if stage.stiffness_mean != StiffnessMean::Value {
                stage.mesh_stiffness_n_per_m = model.stiffness_n_per_m;
            }
            let uses_pe = stage.stiffness_mean == StiffnessMean::PotentialEnergy
                || stage.stiffness_model == StiffnessModel::PotentialEnergy;
            // one field serves both stages: write the default only when both stages share it
            let shared = train.stages[0].pair.tip_radius_coeff == train.stages[1].pair.tip_radius_coeff;
            if uses_pe && shared && out.tooth.rack_tip_radius_coeff.is_none() {
                out.tooth.rack_tip_radius_coeff = Some(model.pair.tip_radius_coeff[0]);
            }
        }
        let fill = |b: &mut BodySpec, m: &BodyModel| {
            b.mass_kg = Some(m.mass.mass_kg);
            b.inertia_kg_m2 = Some(m.mass.inertia_kg_m2);
        };
        fill(&mut out.bodies.ring, &train.ring);
        fill(&mut out.bodies.sun, &train.sun);
        fill(&mut out.bodies.small_star, &train.small_stars[0]);
        fill(&mut out.bodies.large_star, &train.large_stars[0]);
        for s in [
            &mut out.supports.ring,
            &mut out.supports.sun,
            &mut out.supports.small_star,
            &mut out.supports.large_star,
        ] {
            s.axial_n_per_m = Some(s.axial_n_per_m.unwrap_or(s.radial_n_per_m));
        }
        let e = &mut out.errors;
        e.ring.runout_phase_rad = Some(e.ring.runout_phase_rad.unwrap_or(e.ring.eccentricity_phase_rad));
        e.sun.runout_phase_rad = Some(e.sun.runout_phase_rad.unwrap_or(e.sun.eccentricity_phase_rad));
        for s in [&mut e.small_star, &mut e.large_star] {
            if s.runout_phase_rad.is_none() {
                s.runout_phase_rad = Some(s.eccentricity_phase_rad.clone());
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests;
