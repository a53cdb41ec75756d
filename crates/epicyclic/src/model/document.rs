//! A model document in either file form: the two-stage star train of MODEL.md ([`TrainSpec`],
//! `[stage1]`, `[teeth]`, ...) or a general epicyclic train as topology data ([`TopologySpec`],
//! `[[member]]`, `[[planet_set]]`, PLANETARY.md §1.2). The CLI and the Python package read,
//! override, print and assemble models through it, so neither front end detects the form itself.

use super::topology::{topology_preset, TOPOLOGY_PRESETS};
use super::{preset, GearTrain, ModelError, Topology, TopologySpec, TrainSpec, PRESETS};
use crate::assembly::{assemble, assemble_topology, AssemblyError, System};

/// Which of the two file forms a model is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelForm {
    /// The two-stage star train (MODEL.md).
    Star,
    /// Topology data: members and planet sets (PLANETARY.md).
    Topology,
}

impl ModelForm {
    /// `star` or `topology`.
    pub fn name(self) -> &'static str {
        match self {
            ModelForm::Star => "star",
            ModelForm::Topology => "topology",
        }
    }
}

/// A model as written in a file, in either form (before validation).
// one value per model, moved rarely: the size difference of the variants costs nothing
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Document {
    /// A star-train model.
    Star(TrainSpec),
    /// A general epicyclic train.
    Topology(TopologySpec),
}

/// A validated model in either form.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum ValidModel {
    /// A validated star train.
    Star(GearTrain),
    /// A validated general epicyclic train.
    Topology(Topology),
}

impl From<TrainSpec> for Document {
    fn from(spec: TrainSpec) -> Self {
        Document::Star(spec)
    }
}

impl From<TopologySpec> for Document {
    fn from(spec: TopologySpec) -> Self {
        Document::Topology(spec)
    }
}

/// Top-level tables that only the topology form has.
const TOPOLOGY_TABLES: [&str; 2] = ["member", "planet_set"];

/// True when the TOML `text` is written in the topology form: it has a `[[member]]` or a
/// `[[planet_set]]` table. Text that is not TOML at all counts as the star form (whose parser
/// then reports the syntax error).
pub fn is_topology_text(text: &str) -> bool {
    text.parse::<toml::Table>().is_ok_and(|t| TOPOLOGY_TABLES.iter().any(|k| t.contains_key(*k)))
}

/// Every built-in preset, star presets first: `(name, description)`.
pub fn all_presets() -> impl Iterator<Item = (&'static str, &'static str)> {
    PRESETS.iter().chain(TOPOLOGY_PRESETS).copied()
}

impl Document {
    /// Parses a model file, in the form its tables show (see [`is_topology_text`]). Unknown keys
    /// are errors; omitted keys of the star form take the `paper` values.
    pub fn from_toml_str(text: &str) -> Result<Self, ModelError> {
        if is_topology_text(text) {
            TopologySpec::from_toml_str(text).map(Document::Topology)
        } else {
            TrainSpec::from_toml_str(text).map(Document::Star)
        }
    }

    /// The built-in preset `name`, star or planetary. An unknown name is an error listing both
    /// kinds of presets.
    pub fn preset(name: &str) -> Result<Self, ModelError> {
        if let Some(spec) = topology_preset(name) {
            return spec.map(Document::Topology);
        }
        preset(name).map(Document::Star).map_err(|e| match e {
            ModelError::UnknownPreset { name, .. } => {
                let known = all_presets().map(|(n, _)| n).collect::<Vec<_>>().join(", ");
                ModelError::UnknownPreset { name, known }
            }
            other => other,
        })
    }

    /// The file form.
    pub fn form(&self) -> ModelForm {
        match self {
            Document::Star(_) => ModelForm::Star,
            Document::Topology(_) => ModelForm::Topology,
        }
    }

    /// The star spec, when the model is a star train.
    pub fn as_star(&self) -> Option<&TrainSpec> {
        match self {
            Document::Star(s) => Some(s),
            Document::Topology(_) => None,
        }
    }

    /// The topology spec, when the model is in the topology form.
    pub fn as_topology(&self) -> Option<&TopologySpec> {
        match self {
            Document::Topology(s) => Some(s),
            Document::Star(_) => None,
        }
    }

    /// A copy with the field at the dotted `path` set to `value` (TOML syntax), as `--set`.
    pub fn with_override(&self, path: &str, value: &str) -> Result<Self, ModelError> {
        Ok(match self {
            Document::Star(s) => Document::Star(s.with_override(path, value)?),
            Document::Topology(s) => Document::Topology(s.with_override(path, value)?),
        })
    }

    /// Applies `PATH=VALUE` assignments in order.
    pub fn with_assignments<S: AsRef<str>>(&self, assignments: &[S]) -> Result<Self, ModelError> {
        Ok(match self {
            Document::Star(s) => Document::Star(s.with_assignments(assignments)?),
            Document::Topology(s) => Document::Topology(s.with_assignments(assignments)?),
        })
    }

    /// The model as TOML in its own form (the star form exactly as [`TrainSpec::to_toml_string`]).
    pub fn to_toml_string(&self) -> Result<String, ModelError> {
        match self {
            Document::Star(s) => s.to_toml_string(),
            Document::Topology(s) => s.to_toml_string(),
        }
    }

    /// The model with every derived default written out (`show-model`): the star form's
    /// [`TrainSpec::resolved`]; a topology model writes every field already, so it is checked and
    /// returned as it is.
    pub fn resolved(&self) -> Result<Self, ModelError> {
        match self {
            Document::Star(s) => s.resolved().map(Document::Star),
            Document::Topology(s) => s.validate().map(|_| self.clone()),
        }
    }

    /// Validates the model.
    pub fn validate(&self) -> Result<ValidModel, ModelError> {
        Ok(match self {
            Document::Star(s) => ValidModel::Star(s.validate()?),
            Document::Topology(s) => ValidModel::Topology(s.validate()?),
        })
    }
}

impl ValidModel {
    /// The file form it came from.
    pub fn form(&self) -> ModelForm {
        match self {
            ValidModel::Star(_) => ModelForm::Star,
            ValidModel::Topology(_) => ModelForm::Topology,
        }
    }

    /// Non-fatal findings of validation.
    pub fn warnings(&self) -> &[String] {
        match self {
            ValidModel::Star(t) => &t.warnings,
            ValidModel::Topology(t) => &t.warnings,
        }
    }

    /// The assembled [`System`]: the star train's own assembly (with its mechanism diagnosis), or
    /// the topology's, whose operators include the carrier-frame terms C + Ω_c G and
    /// K − Ω_c² K_Ω.
    pub fn assemble(&self) -> Result<System, AssemblyError> {
        match self {
            ValidModel::Star(t) => assemble(t),
            ValidModel::Topology(t) => Ok(assemble_topology(t)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_form_follows_the_tables() {
        assert!(!is_topology_text("[stage1]\ndrive_pressure_angle_deg = 26.0\n"));
        assert!(!is_topology_text("not = [toml"));
        for (name, _) in TOPOLOGY_PRESETS {
            let doc = Document::preset(name).expect("preset");
            assert_eq!(doc.form(), ModelForm::Topology);
            let text = doc.to_toml_string().expect("toml");
            assert!(is_topology_text(&text));
            assert_eq!(Document::from_toml_str(&text).expect("parses"), doc);
        }
        let star = Document::preset("paper").expect("preset");
        let text = star.to_toml_string().expect("toml");
        assert_eq!(text, preset("paper").expect("paper").to_toml_string().expect("toml"));
        assert_eq!(Document::from_toml_str(&text).expect("parses"), star);
    }

    #[test]
    fn an_unknown_preset_lists_both_kinds() {
        let e = Document::preset("nope").expect_err("unknown");
        let text = e.to_string();
        assert!(text.contains("paper") && text.contains("lin-parker-1999"), "{text}");
    }

    #[test]
    fn overrides_reach_array_entries_of_either_form() {
        let doc = Document::preset("demo-30-30-90").expect("preset");
        let four = doc.with_assignments(&["planet_set[0].count=4"]).expect("override");
        assert_eq!(four.as_topology().and_then(|s| s.planet_set[0].count), Some(4));
        let star = Document::preset("paper").expect("preset").with_override("stars", "4").expect("override");
        assert_eq!(star.as_star().map(|s| s.stars), Some(4));
        assert!(doc.with_override("planet_set[0].no_such_field", "1").is_err());
    }
}
