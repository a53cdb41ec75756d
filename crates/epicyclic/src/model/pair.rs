//! A single gear pair for `epicyclic stiffness --pair FILE` (STIFFNESS.md §7.2): the data a user
//! enters into rating software, checked and converted to a [`GearPair`].
//!
//! Gear 1 drives gear 2; in an internal pair gear 1 is the ring. Teeth are standard (no profile
//! shift, MODEL A1) at the standard centre distance.

use super::ModelError;
use crate::gear::{Flank, Gear, MeshGeometry, MeshKind, ToothForm};
use crate::mesh::potential_energy::{default_tip_radius_coeff, GearPair, GeometryError, Material};
use serde::{Deserialize, Serialize};

/// External or internal pair, as written in the pair file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PairKind {
    /// Two external gears.
    External,
    /// Gear 1 is a ring (internal gear), gear 2 an external pinion.
    Internal,
}

/// The pair file (TOML). Every key is required except the rack tip radius (S9 default), the
/// profile shift (must be 0) and the line load (no ISO load correction when omitted).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairSpec {
    /// "external" or "internal".
    pub kind: PairKind,
    /// Tooth numbers [z₁, z₂] (gear 1 drives; the ring first for an internal pair).
    pub teeth: [u32; 2],
    /// Normal module m_n [mm].
    pub module_mm: f64,
    /// Reference helix angle β [deg].
    pub helix_angle_deg: f64,
    /// Drive-flank normal pressure angle [deg].
    pub drive_pressure_angle_deg: f64,
    /// Coast-flank normal pressure angle [deg].
    pub coast_pressure_angle_deg: f64,
    /// Face width b [mm].
    pub face_width_mm: f64,
    /// Bore radii [r₁, r₂] [mm] (the ring's is ignored).
    pub bore_radius_mm: [f64; 2],
    /// Addendum coefficient h_a*.
    pub addendum_coeff: f64,
    /// Dedendum coefficient h_f*.
    pub dedendum_coeff: f64,
    /// Young's modulus E [GPa].
    pub youngs_modulus_gpa: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
    /// Rack tip radius coefficient ρ_f*; omitted means the S9 default.
    #[serde(default)]
    pub rack_tip_radius_coeff: Option<f64>,
    /// Profile shift coefficients [x₁, x₂]; only 0 is supported.
    #[serde(default)]
    pub profile_shift: Option<[f64; 2]>,
    /// Line load F_t K_A / b [N/mm] for ISO's load correction; omitted means none.
    #[serde(default)]
    pub line_load_n_per_mm: Option<f64>,
}

fn invalid(path: &str, value: String, expected: impl Into<String>) -> ModelError {
    ModelError::Invalid { path: path.to_string(), value, expected: expected.into() }
}

fn in_range(path: &str, v: f64, unit: &str, lo: f64, hi: f64) -> Result<f64, ModelError> {
    if v.is_finite() && v > lo && v < hi {
        Ok(v)
    } else {
        Err(invalid(
            path,
            format!("{v} {unit}").trim_end().to_string(),
            format!("must lie strictly between {lo} and {hi}"),
        ))
    }
}

impl PairSpec {
    /// Parses a pair file; unknown keys are errors.
    pub fn from_toml_str(text: &str) -> Result<Self, ModelError> {
        toml::from_str(text).map_err(|e| ModelError::Parse(e.to_string()))
    }

    /// Checks the pair and converts it to SI.
    pub fn validate(&self) -> Result<GearPair, ModelError> {
        if let Some(x) = self.profile_shift.filter(|x| x.iter().any(|v| *v != 0.0)) {
            return Err(invalid(
                "profile_shift",
                format!("[{}, {}]", x[0], x[1]),
                "profile shift is not yet supported by the potential-energy profile: must be [0, 0]",
            ));
        }
        for (i, z) in self.teeth.iter().enumerate() {
            if *z < 8 {
                return Err(invalid(&format!("teeth[{i}]"), z.to_string(), "must be at least 8 teeth"));
            }
        }
        if let Some(w) = self.line_load_n_per_mm {
            in_range("line_load_n_per_mm", w, "N/mm", 0.0, f64::INFINITY)?;
        }
        let internal = self.kind == PairKind::Internal;
        if internal && self.teeth[0] <= self.teeth[1] {
            return Err(invalid(
                "teeth[0]",
                self.teeth[0].to_string(),
                "the ring (gear 1) must have more teeth than the pinion",
            ));
        }
        let form = self.form()?;
        let b = in_range("face_width_mm", self.face_width_mm, "mm", 0.0, f64::INFINITY)? * 1e-3;
        let gear = |teeth, internal| Gear { teeth, internal, form };
        let (outer, inner) = (gear(self.teeth[0], internal), gear(self.teeth[1], false));
        let kind = if internal { MeshKind::Internal } else { MeshKind::External };
        let a = MeshGeometry::standard_centre_distance_m(kind, &outer, &inner);
        let mesh = MeshGeometry::new(kind, outer, inner, a, b).ok_or_else(|| {
            invalid(
                "drive_pressure_angle_deg",
                format!("{}°", self.drive_pressure_angle_deg),
                "no working pressure angle exists",
            )
        })?;
        for (i, g) in [outer, inner].iter().enumerate() {
            if !g.tip_thickness_m().is_some_and(|s| s > 0.0) {
                return Err(invalid(
                    &format!("teeth[{i}]"),
                    g.teeth.to_string(),
                    "the teeth are pointed or the tip lies inside a base circle",
                ));
            }
        }
        let material = Material {
            youngs_modulus_pa: in_range(
                "youngs_modulus_gpa",
                self.youngs_modulus_gpa,
                "GPa",
                0.0,
                f64::INFINITY,
            )? * 1e9,
            poisson: in_range("poisson_ratio", self.poisson_ratio, "", -1.0, 0.5)?,
        };
        let coeff = self.rack_tip_radius_coeff.unwrap_or_else(|| {
            default_tip_radius_coeff(
                form.addendum_coeff,
                form.dedendum_coeff,
                [form.drive_pressure_angle_rad, form.coast_pressure_angle_rad],
            )
        });
        let mut bore = [0.0; 2];
        for (i, g) in [outer, inner].iter().enumerate() {
            if !g.internal {
                bore[i] = in_range(
                    &format!("bore_radius_mm[{i}]"),
                    self.bore_radius_mm[i],
                    "mm",
                    0.0,
                    f64::INFINITY,
                )? * 1e-3;
            }
        }
        let pair = GearPair { mesh, material, bore_radius_m: bore, tip_radius_coeff: [coeff, coeff] };
        pair.check().map_err(|e| self.geometry_error(&e))?;
        Ok(pair)
    }

    fn form(&self) -> Result<ToothForm, ModelError> {
        let module = in_range("module_mm", self.module_mm, "mm", 0.0, f64::INFINITY)?;
        let helix = self.helix_angle_deg;
        if !(helix.is_finite() && (0.0..45.0).contains(&helix)) {
            return Err(invalid("helix_angle_deg", format!("{helix}°"), "must lie in [0, 45)"));
        }
        let drive = in_range("drive_pressure_angle_deg", self.drive_pressure_angle_deg, "°", 0.0, 60.0)?;
        let coast = in_range("coast_pressure_angle_deg", self.coast_pressure_angle_deg, "°", 0.0, 60.0)?;
        let addendum = in_range("addendum_coeff", self.addendum_coeff, "", 0.0, f64::INFINITY)?;
        let dedendum = in_range("dedendum_coeff", self.dedendum_coeff, "", addendum, f64::INFINITY)?;
        Ok(ToothForm {
            normal_module_m: module * 1e-3,
            helix_angle_rad: helix.to_radians(),
            drive_pressure_angle_rad: drive.to_radians(),
            coast_pressure_angle_rad: coast.to_radians(),
            addendum_coeff: addendum,
            dedendum_coeff: dedendum,
        })
    }

    fn geometry_error(&self, e: &GeometryError) -> ModelError {
        match *e {
            GeometryError::BoreBeyondRoot { gear, root_mm, .. } => invalid(
                &format!("bore_radius_mm[{gear}]"),
                format!("{} mm", self.bore_radius_mm[gear]),
                format!("must be smaller than the root radius of gear {}, {root_mm:.2} mm", gear + 1),
            ),
            GeometryError::ContactRatioBelowOne { flank, eps } => invalid(
                if flank == Flank::Drive { "drive_pressure_angle_deg" } else { "coast_pressure_angle_deg" },
                format!(
                    "{}° (ε_α = {eps:.3})",
                    if flank == Flank::Drive {
                        self.drive_pressure_angle_deg
                    } else {
                        self.coast_pressure_angle_deg
                    }
                ),
                "the transverse contact ratio of this flank must be ≥ 1",
            ),
            GeometryError::TipRadiusDoesNotFit { coeff, max, .. } => invalid(
                "rack_tip_radius_coeff",
                coeff.to_string(),
                format!("must lie in (0, {max:.5}] (S9: both rack tip arcs must fit the rack)"),
            ),
        }
    }
}
