//! Potential-energy time-varying mesh stiffness (STIFFNESS.md §3): beam energies of both teeth
//! (Hertz, bending, shear, axial compression, Sainsot fillet foundation) for asymmetric involute
//! teeth with a rack-generated fillet, external and internal meshes, helical gears by slicing.
//!
//! Built once per mesh flank ([`FlankStiffness::new`]); the solvers see only the shape
//! [`PathStiffness`](super::PathStiffness).

mod foundation;
mod mesh;
mod profile;
mod section;
mod tooth;

pub use foundation::Foundation;
pub use mesh::{contact_radii, mesh_sum, pair_stiffness, PathTable, PATH_POINTS};
pub use profile::{default_tip_radius_coeff, max_tip_radius_coeff, RackFlank};
pub use tooth::{ComplianceParts, ToothModel};

use crate::gear::{Flank, MeshGeometry, MeshKind};

/// Grid of the cycle summary (§3.8).
pub const CYCLE_POINTS: usize = 4096;
/// Harmonics reported in the summary.
pub const HARMONICS: usize = 6;

/// Linear-elastic isotropic material of both gears.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Material {
    /// Young's modulus E [Pa].
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν.
    pub poisson: f64,
}

impl Material {
    /// Steel: E = 206 GPa, ν = 0.3.
    pub const STEEL: Self = Self { youngs_modulus_pa: 206e9, poisson: 0.3 };

    /// Shear modulus G = E / (2 (1 + ν)) [Pa].
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson))
    }

    /// Hertz compliance per unit contact-line length, q_h = 4 (1 − ν²) / (π E) [m²/N] (S8).
    pub fn hertz_compliance(&self) -> f64 {
        4.0 * (1.0 - self.poisson * self.poisson) / (std::f64::consts::PI * self.youngs_modulus_pa)
    }
}

/// A gear pair as the stiffness models need it: the mesh (outer gear drives the inner one; the
/// outer gear is the ring of an internal mesh), material, bores and rack tip radii.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GearPair {
    /// Mesh geometry.
    pub mesh: MeshGeometry,
    /// Material of both gears.
    pub material: Material,
    /// Bore radius r_int of the outer and the inner gear [m] (ignored for a ring).
    pub bore_radius_m: [f64; 2],
    /// Rack tip radius coefficient ρ_f* of the outer and the inner gear (ignored for a ring).
    pub tip_radius_coeff: [f64; 2],
}

/// Geometry the potential-energy model cannot take; `gear` is 0 (outer) or 1 (inner).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// The bore reaches the root circle.
    #[error("bore radius {bore_mm:.3} mm of gear {} must be smaller than its root radius {root_mm:.3} mm", gear + 1)]
    BoreBeyondRoot {
        /// Gear index.
        gear: usize,
        /// Bore radius [mm].
        bore_mm: f64,
        /// Root radius [mm].
        root_mm: f64,
    },
    /// Fewer than one pair in contact somewhere in the cycle.
    #[error("transverse contact ratio ε_α = {eps:.4} on the {flank:?} flank must be ≥ 1")]
    ContactRatioBelowOne {
        /// Flank.
        flank: Flank,
        /// ε_α.
        eps: f64,
    },
    /// The rack tip radius does not fit the rack (S9).
    #[error("rack tip radius coefficient {coeff} of gear {} must lie in (0, {max:.5}] (S9: straight flank down to the addendum depth, both tip arcs inside the tip land)", gear + 1)]
    TipRadiusDoesNotFit {
        /// Gear index.
        gear: usize,
        /// ρ_f* given.
        coeff: f64,
        /// Largest allowed.
        max: f64,
    },
}

impl GearPair {
    /// The two gears, outer first.
    fn gears(&self) -> [&crate::gear::Gear; 2] {
        [&self.mesh.outer, &self.mesh.inner]
    }

    /// Checks what the model needs: bores inside the roots, ε_α ≥ 1 on both flanks, tip radii
    /// that fit the rack.
    pub fn check(&self) -> Result<(), GeometryError> {
        for (i, g) in self.gears().into_iter().enumerate() {
            if g.internal {
                continue;
            }
            let form = g.form;
            let max = max_tip_radius_coeff(
                form.addendum_coeff,
                form.dedendum_coeff,
                [form.drive_pressure_angle_rad, form.coast_pressure_angle_rad],
            );
            let coeff = self.tip_radius_coeff[i];
            if !(coeff > 0.0 && coeff <= max * (1.0 + 1e-12)) {
                return Err(GeometryError::TipRadiusDoesNotFit { gear: i, coeff, max });
            }
            let bore = self.bore_radius_m[i];
            if bore.is_nan() || bore >= g.root_radius_m() {
                return Err(GeometryError::BoreBeyondRoot {
                    gear: i,
                    bore_mm: bore * 1e3,
                    root_mm: g.root_radius_m() * 1e3,
                });
            }
        }
        for flank in [Flank::Drive, Flank::Coast] {
            let eps = self.mesh.flank(flank).transverse_contact_ratio;
            if eps.is_nan() || eps < 1.0 {
                return Err(GeometryError::ContactRatioBelowOne { flank, eps });
            }
        }
        Ok(())
    }

    /// The tooth model of gear `i` loaded on `flank`.
    pub fn tooth(&self, i: usize, flank: Flank) -> ToothModel {
        let g = self.gears()[i];
        if g.internal {
            ToothModel::internal(g, flank, self.material)
        } else {
            ToothModel::external(g, flank, self.tip_radius_coeff[i], self.bore_radius_m[i], self.material)
        }
    }
}

/// Summary of k(τ) over one mesh cycle (§3.8).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CycleSummary {
    /// Mean over the grid [N/m].
    pub mean_n_per_m: f64,
    /// Exact mean b 𝒦(g_α)/p_bt [N/m].
    pub exact_mean_n_per_m: f64,
    /// Minimum [N/m].
    pub min_n_per_m: f64,
    /// Maximum [N/m].
    pub max_n_per_m: f64,
    /// (max − min) / mean.
    pub peak_to_peak_ratio: f64,
    /// Shape harmonics A_n, n = 1…6, of s = 1 + Σ A_n cos(2πnτ + φ_n).
    pub amplitudes: Vec<f64>,
    /// Phases φ_n [rad].
    pub phases_rad: Vec<f64>,
    /// Largest one-pair stiffness per unit width max κ [N/(mm·µm)] (the PE counterpart of c′).
    pub one_pair_max_n_per_mm_um: f64,
    /// Path mean of the one-pair stiffness ⟨κ⟩ [N/(mm·µm)].
    pub one_pair_mean_n_per_mm_um: f64,
}

/// The potential-energy stiffness of one mesh flank.
#[derive(Debug, Clone)]
pub struct FlankStiffness {
    /// Flank.
    pub flank: Flank,
    /// Pair stiffness along the path.
    pub table: PathTable,
    /// Compliance parts of the outer and inner tooth for a load at their reference circles
    /// [m²/N].
    pub split_at_reference: [ComplianceParts; 2],
    /// Hertz compliance q_h [m²/N].
    pub hertz_compliance: f64,
    /// Range warnings (Sainsot fit).
    pub warnings: Vec<String>,
}

impl FlankStiffness {
    /// Builds the path table of one flank (checks the geometry first).
    pub fn new(pair: &GearPair, flank: Flank) -> Result<Self, GeometryError> {
        pair.check()?;
        let teeth = [pair.tooth(0, flank), pair.tooth(1, flank)];
        let hertz = pair.material.hertz_compliance();
        let table = PathTable::new(&pair.mesh, flank, [&teeth[0], &teeth[1]], hertz);
        let names = match pair.mesh.kind {
            MeshKind::Internal => ["ring", "pinion"],
            MeshKind::External => ["gear 1", "gear 2"],
        };
        let warnings = teeth
            .iter()
            .zip(names)
            .filter_map(|(t, n)| t.foundation().and_then(|f| f.range_warning(n)))
            .collect();
        let split_at_reference = [0, 1].map(|i| teeth[i].compliance(pair.gears()[i].pitch_radius_m()));
        Ok(Self { flank, table, split_at_reference, hertz_compliance: hertz, warnings })
    }

    /// k(τ_i) on the uniform grid τ_i = i/n [N/m].
    pub fn curve(&self, n: usize) -> Vec<f64> {
        (0..n).map(|i| self.table.mesh_stiffness(i as f64 / n as f64)).collect()
    }

    /// The cycle summary on [`CYCLE_POINTS`] points.
    pub fn summary(&self) -> CycleSummary {
        let k = self.curve(CYCLE_POINTS);
        let n = k.len() as f64;
        let mean = k.iter().sum::<f64>() / n;
        let (min, max) = k.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        let (amplitudes, phases_rad) = (1..=HARMONICS)
            .map(|h| {
                let (mut re, mut im) = (0.0, 0.0);
                for (i, v) in k.iter().enumerate() {
                    let arg = -std::f64::consts::TAU * (h * i) as f64 / n;
                    re += v / mean * arg.cos();
                    im += v / mean * arg.sin();
                }
                (2.0 * (re * re + im * im).sqrt() / n, im.atan2(re))
            })
            .unzip();
        let kappa = &self.table.kappa_n_per_m2;
        let one_max = kappa.iter().fold(0.0_f64, |a, &v| a.max(v));
        let one_mean = self.table.cumulative_n_per_m[PATH_POINTS - 1] / self.table.path_m;
        CycleSummary {
            mean_n_per_m: mean,
            exact_mean_n_per_m: self.table.exact_mean_n_per_m(),
            min_n_per_m: min,
            max_n_per_m: max,
            peak_to_peak_ratio: (max - min) / mean,
            amplitudes,
            phases_rad,
            one_pair_max_n_per_mm_um: one_max / 1e9,
            one_pair_mean_n_per_mm_um: one_mean / 1e9,
        }
    }
}
