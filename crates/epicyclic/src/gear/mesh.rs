//! Geometry of one mesh, flank by flank: working pressure angle, transverse contact ratio and the
//! overlap ratio (MODEL.md §2.3, §2.5).

use super::{Flank, Gear};

/// External (two external gears) or internal (ring with an external pinion) mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum MeshKind {
    /// Both gears external: centres on opposite sides of the pitch point.
    External,
    /// The first gear is internal (a ring), the second external.
    Internal,
}

/// Quantities of one flank of a mesh.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FlankMesh {
    /// Working transverse pressure angle α_w [rad].
    pub working_pressure_angle_rad: f64,
    /// Base helix angle β_b [rad].
    pub base_helix_angle_rad: f64,
    /// Transverse base pitch p_bt [m].
    pub transverse_base_pitch_m: f64,
    /// Transverse contact ratio ε_α.
    pub transverse_contact_ratio: f64,
    /// Length of the active line of action g_α = ε_α p_bt [m].
    pub path_of_contact_m: f64,
}

/// A mesh of two gears at working centre distance a_w.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MeshGeometry {
    /// External or internal.
    pub kind: MeshKind,
    /// For an internal mesh the ring; otherwise the first external gear.
    pub outer: Gear,
    /// The (external) mating gear.
    pub inner: Gear,
    /// Working centre distance a_w [m].
    pub centre_distance_m: f64,
    /// Face width b [m].
    pub face_width_m: f64,
    /// Drive-flank quantities (the loaded flank under the design torque).
    pub drive: FlankMesh,
    /// Coast-flank quantities.
    pub coast: FlankMesh,
}

impl MeshGeometry {
    /// Builds the mesh of `outer` (the ring for an internal mesh) and `inner` at centre distance
    /// `centre_distance_m` with face width `face_width_m`. Returns `None` when the centre distance
    /// is not compatible with the base circles (|cos α_w| > 1) on some flank.
    pub fn new(
        kind: MeshKind,
        outer: Gear,
        inner: Gear,
        centre_distance_m: f64,
        face_width_m: f64,
    ) -> Option<Self> {
        let flank = |f| flank_mesh(kind, &outer, &inner, centre_distance_m, f);
        Some(Self {
            kind,
            outer,
            inner,
            centre_distance_m,
            face_width_m,
            drive: flank(Flank::Drive)?,
            coast: flank(Flank::Coast)?,
        })
    }

    /// Standard centre distance of the pair: (z_outer ∓ z_inner) m_t / 2 [m].
    pub fn standard_centre_distance_m(kind: MeshKind, outer: &Gear, inner: &Gear) -> f64 {
        match kind {
            MeshKind::Internal => outer.pitch_radius_m() - inner.pitch_radius_m(),
            MeshKind::External => outer.pitch_radius_m() + inner.pitch_radius_m(),
        }
    }

    /// Quantities of one flank.
    pub fn flank(&self, flank: Flank) -> &FlankMesh {
        match flank {
            Flank::Drive => &self.drive,
            Flank::Coast => &self.coast,
        }
    }

    /// Overlap ratio ε_β = b sin β / (π m_n), the same for both flanks.
    pub fn overlap_ratio(&self) -> f64 {
        let form = self.inner.form;
        self.face_width_m * form.helix_angle_rad.sin() / (std::f64::consts::PI * form.normal_module_m)
    }

    /// Total contact ratio ε_γ = ε_α + ε_β of one flank.
    pub fn total_contact_ratio(&self, flank: Flank) -> f64 {
        self.flank(flank).transverse_contact_ratio + self.overlap_ratio()
    }

    /// Distance along the line of action from the interference (tangency) point of each gear to
    /// the pitch-line constraint, as used by the interference checks of §2.4: returns
    /// `(a_w sin α_w, g_outer, g_inner)` for one flank [m].
    pub fn tangency_lengths_m(&self, flank: Flank) -> (f64, f64, f64) {
        let line = self.centre_distance_m * self.flank(flank).working_pressure_angle_rad.sin();
        (line, self.outer.tip_roll_length_m(flank), self.inner.tip_roll_length_m(flank))
    }
}

fn flank_mesh(
    kind: MeshKind,
    outer: &Gear,
    inner: &Gear,
    centre_distance_m: f64,
    flank: Flank,
) -> Option<FlankMesh> {
    let (rb_o, rb_i) = (outer.base_radius_m(flank), inner.base_radius_m(flank));
    let cos_w = match kind {
        MeshKind::Internal => (rb_o - rb_i) / centre_distance_m,
        MeshKind::External => (rb_o + rb_i) / centre_distance_m,
    };
    if cos_w.is_nan() || cos_w.abs() > 1.0 {
        return None;
    }
    let alpha_w = cos_w.acos();
    let line = centre_distance_m * alpha_w.sin();
    let (g_o, g_i) = (outer.tip_roll_length_m(flank), inner.tip_roll_length_m(flank));
    let path = match kind {
        MeshKind::Internal => g_i - g_o + line,
        MeshKind::External => g_o + g_i - line,
    };
    let pitch = inner.form.transverse_base_pitch_m(flank);
    Some(FlankMesh {
        working_pressure_angle_rad: alpha_w,
        base_helix_angle_rad: inner.form.base_helix_angle_rad(flank),
        transverse_base_pitch_m: pitch,
        transverse_contact_ratio: path / pitch,
        path_of_contact_m: path,
    })
}
