//! Geometry of asymmetric helical involute gears and of their meshes (MODEL.md §2).
//!
//! An asymmetric tooth has a *drive* flank (large pressure angle, loaded under the design torque)
//! and a *coast* flank (small pressure angle). Each flank has its own transverse pressure angle
//! `tan α_t = tan α_n / cos β`, base radius `r_b = r cos α_t`, base helix angle
//! `tan β_b = tan β cos α_t` and base pitch `p_bt = π m_t cos α_t`. Teeth are standard full depth
//! without profile shift (`h_a* = 1`, `h_f* = 1.25` by default), at the standard centre distance
//! unless told otherwise. All lengths are in metres and all angles in radians.

mod involute;
mod mass;
mod mesh;
pub mod phasing;

pub use involute::{involute, involute_roll_length};
pub use mass::{annulus_mass_properties, MassProperties};
pub use mesh::{FlankMesh, MeshGeometry, MeshKind};

/// Which side of an asymmetric tooth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Flank {
    /// The large-pressure-angle flank that carries the load under the design torque.
    Drive,
    /// The small-pressure-angle flank, in contact only under torque reversal or rebound.
    Coast,
}

/// Basic rack data shared by the gears of one mesh: normal module, helix angle, normal pressure
/// angles of both flanks and the addendum/dedendum coefficients.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ToothForm {
    /// Normal module m_n [m].
    pub normal_module_m: f64,
    /// Reference helix angle β [rad].
    pub helix_angle_rad: f64,
    /// Normal pressure angle of the drive flank α_n^d [rad].
    pub drive_pressure_angle_rad: f64,
    /// Normal pressure angle of the coast flank α_n^c [rad].
    pub coast_pressure_angle_rad: f64,
    /// Addendum coefficient h_a* (tip = reference + h_a* m_n for external gears).
    pub addendum_coeff: f64,
    /// Dedendum coefficient h_f* (root = reference − h_f* m_n for external gears).
    pub dedendum_coeff: f64,
}

impl ToothForm {
    /// Transverse module m_t = m_n / cos β [m].
    pub fn transverse_module_m(&self) -> f64 {
        self.normal_module_m / self.helix_angle_rad.cos()
    }

    /// Normal pressure angle of one flank [rad].
    pub fn normal_pressure_angle_rad(&self, flank: Flank) -> f64 {
        match flank {
            Flank::Drive => self.drive_pressure_angle_rad,
            Flank::Coast => self.coast_pressure_angle_rad,
        }
    }

    /// Transverse pressure angle of one flank, `tan α_t = tan α_n / cos β` [rad].
    pub fn transverse_pressure_angle_rad(&self, flank: Flank) -> f64 {
        (self.normal_pressure_angle_rad(flank).tan() / self.helix_angle_rad.cos()).atan()
    }

    /// Base helix angle of one flank, `tan β_b = tan β cos α_t` [rad].
    pub fn base_helix_angle_rad(&self, flank: Flank) -> f64 {
        (self.helix_angle_rad.tan() * self.transverse_pressure_angle_rad(flank).cos()).atan()
    }

    /// Transverse base pitch of one flank, `p_bt = π m_t cos α_t` [m].
    pub fn transverse_base_pitch_m(&self, flank: Flank) -> f64 {
        std::f64::consts::PI * self.transverse_module_m() * self.transverse_pressure_angle_rad(flank).cos()
    }

    /// Normal base pitch of one flank, `p_bn = p_bt cos β_b` [m].
    pub fn normal_base_pitch_m(&self, flank: Flank) -> f64 {
        self.transverse_base_pitch_m(flank) * self.base_helix_angle_rad(flank).cos()
    }
}

/// One gear (tooth set) of an asymmetric helical pair, external or internal.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Gear {
    /// Number of teeth z.
    pub teeth: u32,
    /// True for an internal (ring) gear.
    pub internal: bool,
    /// Rack data of the mesh this tooth set belongs to.
    pub form: ToothForm,
}

impl Gear {
    /// Reference (pitch) radius r = z m_t / 2 [m].
    pub fn pitch_radius_m(&self) -> f64 {
        f64::from(self.teeth) * self.form.transverse_module_m() / 2.0
    }

    /// Base radius of one flank, r_b = r cos α_t [m].
    pub fn base_radius_m(&self, flank: Flank) -> f64 {
        self.pitch_radius_m() * self.form.transverse_pressure_angle_rad(flank).cos()
    }

    /// Tip radius [m]: r + h_a* m_n outside, r − h_a* m_n for an internal gear.
    pub fn tip_radius_m(&self) -> f64 {
        let h = self.form.addendum_coeff * self.form.normal_module_m;
        if self.internal {
            self.pitch_radius_m() - h
        } else {
            self.pitch_radius_m() + h
        }
    }

    /// Root radius [m]: r − h_f* m_n outside, r + h_f* m_n for an internal gear.
    pub fn root_radius_m(&self) -> f64 {
        let h = self.form.dedendum_coeff * self.form.normal_module_m;
        if self.internal {
            self.pitch_radius_m() + h
        } else {
            self.pitch_radius_m() - h
        }
    }

    /// Angular half-thickness of the tooth on one flank at radius ρ [rad] (MODEL.md §2.4):
    /// `ψ = π/(2z) + inv α_t − inv α(ρ)` for external teeth, with the involute terms' sign
    /// flipped for an internal gear. Returns `None` inside the base circle of that flank.
    pub fn half_thickness_angle_rad(&self, flank: Flank, radius_m: f64) -> Option<f64> {
        let rb = self.base_radius_m(flank);
        if radius_m < rb {
            return None;
        }
        let alpha_rho = (rb / radius_m).acos();
        let alpha_t = self.form.transverse_pressure_angle_rad(flank);
        let sign = if self.internal { -1.0 } else { 1.0 };
        let half_space = std::f64::consts::PI / (2.0 * f64::from(self.teeth));
        Some(half_space + sign * (involute(alpha_t) - involute(alpha_rho)))
    }

    /// Transverse tooth thickness at the tip circle, `s_a = r_a (ψ^d + ψ^c)` [m]; `None` when the
    /// tip lies inside a base circle (no involute there).
    pub fn tip_thickness_m(&self) -> Option<f64> {
        let ra = self.tip_radius_m();
        let d = self.half_thickness_angle_rad(Flank::Drive, ra)?;
        let c = self.half_thickness_angle_rad(Flank::Coast, ra)?;
        Some(ra * (d + c))
    }

    /// Roll length from the base circle to the tip on one flank, `√(r_a² − r_b²)` [m].
    pub fn tip_roll_length_m(&self, flank: Flank) -> f64 {
        involute_roll_length(self.tip_radius_m(), self.base_radius_m(flank))
    }
}

#[cfg(test)]
mod tests;
