//! The tolerance file (MONTECARLO.md §1.1): raw serde types in drawing units (µm, mm), every
//! table `deny_unknown_fields`. [`ToleranceSpec::validate`] turns it into an
//! [`ErrorModel`](super::ErrorModel) in SI units for one validated train.

use super::iso::Iso492Class;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A whole tolerance file: run settings and tolerances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ToleranceSpec {
    /// Sampling and reporting settings.
    pub monte_carlo: SettingsSpec,
    /// The tolerances.
    pub tolerances: TolerancesSpec,
}

/// Correlation groups (§1.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Correlation {
    /// Every source draws independently (M3).
    #[default]
    Independent,
    /// A_p2i ≡ A_p1i: both gears of a compound star sit on one line-bored axis.
    StarAxis,
    /// E_b,p2i ≡ E_b,p1i: one bearing pair per compound star.
    StarBearing,
    /// Both of the above.
    StarAxisAndBearing,
}

/// `[monte_carlo]`: sampling and reporting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SettingsSpec {
    /// Number of samples.
    pub samples: u64,
    /// 64-bit seed of the counter-based generator.
    pub seed: u64,
    /// Probabilities of the reported quantiles, each in (0, 1).
    pub quantiles: Vec<f64>,
    /// Threshold u of the reported exceedance probability P(LSC > u).
    pub threshold: f64,
    /// Confidence γ of the K_γ-equivalent upper tolerance bound, in (0, 1).
    pub confidence: f64,
    /// Correlation groups.
    pub correlation: Correlation,
    /// Samples per chunk B (part of the manifest).
    pub chunk_size: usize,
}

impl Default for SettingsSpec {
    fn default() -> Self {
        Self {
            samples: 100_000,
            seed: 0,
            quantiles: vec![0.5, 0.9, 0.95, 0.99],
            threshold: 1.10,
            confidence: 0.90,
            correlation: Correlation::Independent,
            chunk_size: 4096,
        }
    }
}

/// `[tolerances]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct TolerancesSpec {
    /// Gear flank quality classes per gear kind.
    pub gears: GearsSpec,
    /// Bearing running accuracy per body kind.
    pub bearings: BearingsSpec,
    /// Position tolerances of seats and star pins.
    pub position: PositionSpec,
    /// Explicit amplitude bounds of MODEL.md's error parameters per body kind (these win over
    /// the values derived from classes).
    pub explicit: ExplicitSpec,
    /// Default distributions.
    pub distributions: DistributionsSpec,
    /// Per-source overrides keyed `BODY.TYPE`: BODY = ring, sun, small_star, large_star, p1.I,
    /// p2.I (I from 1); TYPE = E, Eb, A, ep, xi, timing, eadd. A planetary model: BODY = ring,
    /// sun, planet, pin (every body of the kind), a member's name, STEP.I (a planet step) or
    /// pin.I; TYPE = E, Eb, A, ep, xi, er, et (er, et of pins).
    pub overrides: BTreeMap<String, OverrideSpec>,
}

/// Edition of ISO 1328-1 the classes refer to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum GearStandard {
    /// Flank tolerance classes 1–11.
    #[default]
    #[serde(rename = "ISO1328-1:2013")]
    Iso2013,
    /// Accuracy grades 0–12 (legacy drawings).
    #[serde(rename = "ISO1328-1:1995")]
    Iso1995,
}

/// `[tolerances.gears]`: one class per gear kind (omitted = no flank errors from classes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct GearsSpec {
    /// Edition of the classes.
    pub standard: GearStandard,
    /// Ring class.
    pub ring: Option<u8>,
    /// Sun class.
    pub sun: Option<u8>,
    /// Small-star class.
    pub small_star: Option<u8>,
    /// Large-star class.
    pub large_star: Option<u8>,
    /// Planet class (planetary models; not mapped yet: refused naming the field).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planet: Option<u8>,
}

/// Which bearing ring turns with the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum RotatingRing {
    /// A shaft on bearings: K_ia applies.
    #[default]
    Inner,
    /// A star on a fixed pin: K_ea applies (not carried yet).
    Outer,
}

/// One body kind's bearing: either `runout_um` or an ISO 492 class with the bore.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct BearingSpec {
    /// Radial runout K (total indicator reading) [µm].
    pub runout_um: Option<f64>,
    /// ISO 492 tolerance class.
    pub iso492_class: Option<Iso492Class>,
    /// Bore diameter [mm] (with `iso492_class`).
    pub bore_mm: Option<f64>,
    /// Which ring rotates (with `iso492_class`).
    pub rotating_ring: Option<RotatingRing>,
}

/// `[tolerances.bearings]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct BearingsSpec {
    /// Ring bearing.
    pub ring: Option<BearingSpec>,
    /// Sun bearing.
    pub sun: Option<BearingSpec>,
    /// Small-star bearing.
    pub small_star: Option<BearingSpec>,
    /// Large-star bearing.
    pub large_star: Option<BearingSpec>,
    /// Planet bearing of every planet step (planetary models): the runout of the planet's
    /// bearing, turning with the planet relative to its pin.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planet: Option<BearingSpec>,
}

/// `[tolerances.position]`: diameters t of ISO 1101 position zones [µm].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct PositionSpec {
    /// Ring bearing seat ⌀t [µm].
    pub ring_seat_um: Option<f64>,
    /// Sun bearing seat ⌀t [µm].
    pub sun_seat_um: Option<f64>,
    /// Star pin bore ⌀t [µm] (small and large star of a compound star alike).
    pub star_pin_um: Option<f64>,
    /// ± coordinate tolerances (radial, tangential) of the star pin bore [µm] (`uniform_box`);
    /// replaces `star_pin_um`.
    pub star_pin_box_um: Option<[f64; 2]>,
    /// Planet pin hole ⌀t in the carrier [µm] (planetary models): a vector error fixed in the
    /// carrier, uniform over the zone of radius t/2 by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planet_pin_um: Option<f64>,
    /// ± radial position tolerance of each planet pin hole [µm] (planetary models): the
    /// signed radial pin-hole error e_r (PLANETARY.md §6.2), uniform on ±bound by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planet_pin_radial_um: Option<f64>,
    /// ± tangential position tolerance of each planet pin hole [µm] (planetary models): the
    /// signed tangential pin-hole error e_t, uniform on ±bound by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planet_pin_tangential_um: Option<f64>,
}

/// Explicit amplitude bounds of one body kind, named as MODEL.md's error parameters [µm].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ExplicitBodySpec {
    /// Bound of the eccentricity amplitude E [µm].
    pub eccentricity_um: Option<f64>,
    /// Bound of the bearing-runout amplitude E_b [µm] (half the TIR).
    pub runout_um: Option<f64>,
    /// Bound of the installation amplitude A [µm] (half the zone diameter).
    pub installation_um: Option<f64>,
    /// Bound of |e_p| [µm].
    pub base_pitch_um: Option<f64>,
    /// Bound of |ξ| [µm].
    pub profile_um: Option<f64>,
    /// Compound-star timing: bound of the arc T_t at the large-star reference circle [µm]
    /// (large stars only).
    pub timing_um: Option<f64>,
    /// Bound of |e^add| of the body's star mesh [µm] (stars only).
    pub extra_error_um: Option<f64>,
}

/// `[tolerances.explicit]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ExplicitSpec {
    /// Ring.
    pub ring: Option<ExplicitBodySpec>,
    /// Sun.
    pub sun: Option<ExplicitBodySpec>,
    /// Every small star.
    pub small_star: Option<ExplicitBodySpec>,
    /// Every large star.
    pub large_star: Option<ExplicitBodySpec>,
    /// Every planet step of a planetary model (E, E_b, e_p, ξ; its seat is the pin).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planet: Option<ExplicitBodySpec>,
}

/// `[tolerances.distributions]`: the defaults of M4.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DistributionsSpec {
    /// Amplitude law of vector sources: `uniform_disc`, `rayleigh`, `uniform_radius`, `fixed`.
    pub vector: String,
    /// Law of scalar sources: `uniform`, `normal`, `fixed`.
    pub scalar: String,
    /// Truncation k of `rayleigh` and `normal` (σ = R/k).
    pub k: f64,
}

impl Default for DistributionsSpec {
    fn default() -> Self {
        Self { vector: "uniform_disc".into(), scalar: "uniform".into(), k: 3.0 }
    }
}

/// One entry of `[tolerances.overrides]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct OverrideSpec {
    /// Amplitude bound R [µm] (for vectors the bound of |v|, for scalars of |x|).
    pub bound_um: Option<f64>,
    /// Distribution name (as in `[tolerances.distributions]`).
    pub dist: Option<String>,
    /// Truncation k of `rayleigh` and `normal`.
    pub k: Option<f64>,
}

/// A bad tolerance file or setting: the field, the value as written and what was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct ToleranceError {
    /// Dotted path of the offending field.
    pub field: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl ToleranceError {
    /// An error on `field`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self { field: field.into(), message: message.into() }
    }
}

impl ToleranceSpec {
    /// Parses a tolerance file.
    pub fn from_toml_str(text: &str) -> Result<Self, ToleranceError> {
        toml::from_str(text)
            .map_err(|e| ToleranceError::new("tolerance file", e.to_string().trim_end().to_string()))
    }

    /// Writes the spec as TOML (the canonical form of manifests).
    pub fn to_toml_string(&self) -> Result<String, ToleranceError> {
        toml::to_string(self).map_err(|e| ToleranceError::new("tolerance file", e.to_string()))
    }
}
