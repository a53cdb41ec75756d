//! One tooth as a non-uniform cantilever on its foundation (STIFFNESS.md §3.2–3.4): the
//! compliance parts of a unit normal load at a point of the loaded flank.

use super::foundation::Foundation;
use super::profile::{external_flank, half_angle, internal_flank, RackFlank};
use super::section::ToothSections;
use super::Material;
use crate::gear::{Flank, Gear};

/// Compliance parts of one tooth per unit face width [m²/N] (transverse plane).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct ComplianceParts {
    /// Bending.
    pub bending: f64,
    /// Shear (factor 1.2).
    pub shear: f64,
    /// Axial compression.
    pub axial: f64,
    /// Fillet foundation (0 for a ring tooth, S15).
    pub foundation: f64,
}

impl ComplianceParts {
    /// Sum of the parts [m²/N].
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.foundation
    }
}

/// A tooth of one gear loaded on one flank.
#[derive(Debug, Clone)]
pub struct ToothModel {
    gear: Gear,
    flank: Flank,
    sections: ToothSections,
    foundation: Option<Foundation>,
    material: Material,
}

impl ToothModel {
    /// An external tooth with rack tip radius coefficient ρ_f* and bore radius r_int [m].
    pub fn external(
        gear: &Gear,
        flank: Flank,
        tip_radius_coeff: f64,
        bore_radius_m: f64,
        material: Material,
    ) -> Self {
        let other = other_flank(flank);
        let racks =
            [RackFlank::of(gear, flank, tip_radius_coeff), RackFlank::of(gear, other, tip_radius_coeff)];
        let rf = gear.root_radius_m();
        let theta = racks.map(|r| r.root_half_angle_rad(gear));
        let root_y = theta.iter().map(|t| rf * t.cos()).fold(f64::NEG_INFINITY, f64::max);
        let ra = gear.tip_radius_m();
        let end_y = [flank, other]
            .iter()
            .map(|&f| ra * half_angle(gear, f, ra).cos())
            .fold(f64::NEG_INFINITY, f64::max);
        let curves = [external_flank(gear, flank, &racks[0]), external_flank(gear, other, &racks[1])];
        let sections = ToothSections::new(&curves[0], &curves[1], root_y, end_y);
        let foundation = Foundation::new(rf, bore_radius_m, 0.5 * (theta[0] + theta[1]));
        Self { gear: *gear, flank, sections, foundation: Some(foundation), material }
    }

    /// A ring tooth: involute to the root circle, foundation neglected (S14, S15).
    pub fn internal(gear: &Gear, flank: Flank, material: Material) -> Self {
        let other = other_flank(flank);
        let (rf, ra) = (gear.root_radius_m(), gear.tip_radius_m());
        let root_y =
            [flank, other].iter().map(|&f| rf * half_angle(gear, f, rf).cos()).fold(f64::INFINITY, f64::min);
        let end_y =
            [flank, other].iter().map(|&f| ra * half_angle(gear, f, ra).cos()).fold(f64::INFINITY, f64::min);
        let curves = [internal_flank(gear, flank), internal_flank(gear, other)];
        let sections = ToothSections::new(&curves[0], &curves[1], root_y, end_y);
        Self { gear: *gear, flank, sections, foundation: None, material }
    }

    /// The Sainsot foundation of an external tooth.
    pub fn foundation(&self) -> Option<&Foundation> {
        self.foundation.as_ref()
    }

    /// Load angle τ_L at contact radius ρ: α − ψ (external), α + ψ (internal) [rad].
    pub fn load_angle_rad(&self, radius_m: f64) -> f64 {
        let alpha = (self.gear.base_radius_m(self.flank) / radius_m).min(1.0).acos();
        let psi = half_angle(&self.gear, self.flank, radius_m);
        if self.gear.internal {
            alpha + psi
        } else {
            alpha - psi
        }
    }

    /// Compliance parts of a unit normal load at radius ρ on the loaded flank.
    pub fn compliance(&self, radius_m: f64) -> ComplianceParts {
        let psi = half_angle(&self.gear, self.flank, radius_m);
        let (xp, yp) = (radius_m * psi.sin(), radius_m * psi.cos());
        let eta = self.sections.eta_of(yp);
        let tau = self.load_angle_rad(radius_m);
        let (s, c) = tau.sin_cos();
        let f = self.sections.at(eta);
        let ap = c * eta - s * xp;
        let e = self.material.youngs_modulus_pa;
        let bending = (ap * ap * f.i0 + c * c * f.i2 + s * s * f.iee - 2.0 * ap * c * f.i1
            + 2.0 * ap * s * f.ie
            - 2.0 * c * s * f.ie1)
            / e;
        let shear = 1.2 * c * c * f.a0 / self.material.shear_modulus_pa();
        let axial = s * s * f.a0 / e;
        let foundation = self.foundation.map_or(0.0, |fd| {
            let u = (yp - xp * tau.tan()) - fd.root_radius_m;
            fd.compliance(u, tau, e)
        });
        ComplianceParts { bending, shear, axial, foundation }
    }
}

fn other_flank(flank: Flank) -> Flank {
    match flank {
        Flank::Drive => Flank::Coast,
        Flank::Coast => Flank::Drive,
    }
}
