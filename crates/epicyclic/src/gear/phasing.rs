//! Mesh phasing of planetary trains (PLANETARY.md §9): the mesh-cycle offsets of every planet's
//! meshes, in-phase or sequential meshing, and the sun–ring phase γ_rs of a simple planet, in
//! closed form (standard teeth) and by the general lattice algorithm (shifted, non-standard or
//! asymmetric teeth).
//!
//! The mesh-cycle variable of mesh (h, n) is `τ_hn = frac(s_h z_h (Θ_h − Θ_c − ψ_n)/2π + τ_h0)`
//! with `s_h = sgn(Ω_h − Ω_c)` (§9.1); [`crate::mesh::StiffnessVariation::tau`] evaluates it with
//! `teeth_factor = s_h z_h`. τ = 0 is the instant a new tooth pair enters contact. All lengths in
//! metres, angles in radians, phases in mesh cycles ∈ [0, 1).

use super::involute::{involute, involute_roll_length};
use std::f64::consts::{PI, TAU};

/// `x − ⌊x⌋` in [0, 1) (a result that rounds to 1 is returned as 0).
pub fn cycle_fraction(x: f64) -> f64 {
    let f = x - x.floor();
    if f >= 1.0 {
        0.0
    } else {
        f
    }
}

/// Cycle offset of the mesh of a central gear with `teeth` teeth and relative spin
/// `spin = s_h = ±1` at a planet at ψ [rad], at t = 0 (all Θ = 0), with the group offset τ_h0
/// (§9.1): `frac(−s_h z_h ψ/2π + τ_h0)`; with τ_h0 = 0 the planet at ψ lags one at ψ = 0 by
/// `frac(s_h z_h ψ/2π)` cycles (§9.2).
pub fn mesh_offset(spin: f64, teeth: u32, psi_rad: f64, tau0: f64) -> f64 {
    cycle_fraction(-spin * f64::from(teeth) * psi_rad / TAU + tau0)
}

/// How the planets of an equally spaced set mesh with one central gear (§9.2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Meshing {
    /// `z/N` an integer: every mesh of the group has the same phase.
    InPhase,
    /// Otherwise: neighbouring planets differ by `frac(z/N)` of a cycle.
    Sequential {
        /// `frac(z/N)` [cycles].
        step: f64,
    },
}

/// In-phase or sequential meshing of `planets` equally spaced planets with a gear of `teeth`.
pub fn meshing(teeth: u32, planets: u32) -> Meshing {
    if planets == 0 || teeth % planets == 0 {
        Meshing::InPhase
    } else {
        Meshing::Sequential { step: f64::from(teeth % planets) / f64::from(planets) }
    }
}

/// One side (sun or ring mesh) of a simple planet: the planet flank it loads and the active
/// segment of its line of action.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FlankContact {
    /// Base radius r_bq of the loaded planet flank [m].
    pub planet_base_radius_m: f64,
    /// Half base-thickness angle ψ_bh of the planet tooth on that flank,
    /// `π/(2z_q) + inv α_0 + 2 x_q tan α_0 / z_q` [rad].
    pub half_base_thickness_rad: f64,
    /// Working transverse pressure angle α_w of the mesh [rad].
    pub working_pressure_angle_rad: f64,
    /// Active segment [ℓ_lo, ℓ_hi] along the line of action, measured from the planet's tangency
    /// point toward the pitch point [m].
    pub segment_m: (f64, f64),
}

impl FlankContact {
    /// Base pitch `p_b = 2π r_bq / z_q` [m].
    pub fn base_pitch_m(&self, planet_teeth: u32) -> f64 {
        TAU * self.planet_base_radius_m / f64::from(planet_teeth)
    }

    /// Distance of the pitch point from the planet's tangency point, `r_bq tan α_w` [m].
    pub fn pitch_point_m(&self) -> f64 {
        self.planet_base_radius_m * self.working_pressure_angle_rad.tan()
    }

    /// Transverse contact ratio ε_α = (ℓ_hi − ℓ_lo) / p_b.
    pub fn contact_ratio(&self, planet_teeth: u32) -> f64 {
        (self.segment_m.1 - self.segment_m.0) / self.base_pitch_m(planet_teeth)
    }
}

/// Transverse geometry of one simple planet between a sun and a ring (§9.3).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SunRingGeometry {
    /// Planet tooth count z_q.
    pub planet_teeth: u32,
    /// The sun–planet mesh.
    pub sun: FlankContact,
    /// The ring–planet mesh.
    pub ring: FlankContact,
}

/// Tooth counts, transverse module and pressure angle, addendum of standard (zero-shift,
/// symmetric) teeth at the standard centre distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StandardTeeth {
    /// Sun, planet and ring tooth counts.
    pub teeth: [u32; 3],
    /// Transverse module m_t [m].
    pub transverse_module_m: f64,
    /// Transverse pressure angle α_t [rad].
    pub pressure_angle_rad: f64,
    /// Addendum h_a* m_n [m].
    pub addendum_m: f64,
}

impl SunRingGeometry {
    /// Standard teeth: α_ws = α_wr = α_0, ψ_bh = π/(2z_q) + inv α_0, tips at r ± h_a.
    pub fn standard(t: &StandardTeeth) -> Self {
        let [zs, zq, zr] = t.teeth.map(f64::from);
        let alpha = t.pressure_angle_rad;
        let r = |z: f64| z * t.transverse_module_m / 2.0;
        let rb = |z: f64| r(z) * alpha.cos();
        let a = r(zs) + r(zq);
        let g_s = involute_roll_length(r(zs) + t.addendum_m, rb(zs));
        let g_q = involute_roll_length(r(zq) + t.addendum_m, rb(zq));
        let g_r = involute_roll_length(r(zr) - t.addendum_m, rb(zr));
        let side = |segment_m| FlankContact {
            planet_base_radius_m: rb(zq),
            half_base_thickness_rad: PI / (2.0 * zq) + involute(alpha),
            working_pressure_angle_rad: alpha,
            segment_m,
        };
        Self {
            planet_teeth: t.teeth[1],
            sun: side((a * alpha.sin() - g_s, g_q)),
            ring: side((g_r - (rb(zr) - rb(zq)) * alpha.tan(), g_q)),
        }
    }

    /// Approach lengths (A_s, A_r) [m]: the distance along each line of action from the entry of
    /// a tooth pair to the pitch point, for the drive sense `d = ς s_s` (+1: with ς = +1 the sun
    /// turns CCW relative to the carrier; entry at the planet tip on the sun mesh, at the ring tip
    /// on the ring mesh). −1 swaps both entries.
    pub fn approach_lengths_m(&self, drive: f64) -> (f64, f64) {
        let (s, r) = (&self.sun, &self.ring);
        if drive > 0.0 {
            (s.segment_m.1 - s.pitch_point_m(), r.pitch_point_m() - r.segment_m.0)
        } else {
            (s.pitch_point_m() - s.segment_m.0, r.segment_m.1 - r.pitch_point_m())
        }
    }

    /// The standard closed form (§9.3): `γ_rs = frac((A_r − A_s)/p_b + (1 − z_q)/2)`, valid for
    /// symmetric, zero-shift teeth at the standard centre distance.
    pub fn standard_phase(&self, drive: f64) -> f64 {
        let (a_s, a_r) = self.approach_lengths_m(drive);
        let pb = self.sun.base_pitch_m(self.planet_teeth);
        cycle_fraction((a_r - a_s) / pb + (1.0 - f64::from(self.planet_teeth)) / 2.0)
    }

    /// The general lattice algorithm (§9.3): `γ_rs = τ_r − τ_s` (mod 1) from the contact lattice
    /// of the planet's teeth, at any planet rotation; `load_sense` ς = ±1 picks the loaded
    /// flanks, `planet_spin` = sgn θ̇_q (relative to the carrier) the entry ends.
    pub fn lattice_phase(&self, load_sense: f64, planet_spin: f64) -> f64 {
        let tau_s = self.lattice_tau(
            &self.sun,
            PI - load_sense * self.sun.working_pressure_angle_rad,
            load_sense,
            planet_spin,
        );
        let tau_r = self.lattice_tau(
            &self.ring,
            load_sense * self.ring.working_pressure_angle_rad,
            -load_sense,
            planet_spin,
        );
        cycle_fraction(tau_r - tau_s)
    }

    /// τ of one mesh at θ_q = 0: contacts at `ℓ ≡ f r_bq (θ_q + f ψ_bh − θ_T) (mod p_b)`,
    /// `τ = frac(sgn(ℓ̇)(ℓ − ℓ_entry)/p_b)`, the entry being the segment end contacts leave.
    fn lattice_tau(&self, m: &FlankContact, theta_t: f64, f: f64, planet_spin: f64) -> f64 {
        let pb = m.base_pitch_m(self.planet_teeth);
        let ell = f * m.planet_base_radius_m * (f * m.half_base_thickness_rad - theta_t);
        let rate = f * planet_spin;
        let entry = if rate > 0.0 { m.segment_m.0 } else { m.segment_m.1 };
        cycle_fraction(rate.signum() * (ell - entry) / pb)
    }
}

/// Which modes harmonic l of the mesh excitation of a group excites (§9.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ExcitedClass {
    /// Net torque (and axial force), no net radial force on the central members.
    Rotational,
    /// Net radial force on the central members, no net torque.
    Translational,
    /// No net force or torque on any central member.
    Planet,
    /// Both net torque and net radial force (unequal spacing or unequal planets; never from
    /// [`selection_rule`]).
    Mixed,
}

impl ExcitedClass {
    /// Lower-case name, as the modal classes print.
    pub fn label(self) -> &'static str {
        match self {
            ExcitedClass::Rotational => "rotational",
            ExcitedClass::Translational => "translational",
            ExcitedClass::Planet => "planet",
            ExcitedClass::Mixed => "mixed",
        }
    }
}

/// The selection rule in closed form for N equally spaced planets: harmonic l has planet-index
/// harmonic `k ≡ −l s_s z_s (mod N)`; k = 0 → rotational, k = ±1 → translational, else planet.
pub fn selection_rule(harmonic: u32, sun_teeth: u32, planets: u32) -> ExcitedClass {
    let n = u64::from(planets.max(1));
    let k = (u64::from(harmonic) * u64::from(sun_teeth)) % n;
    if k == 0 {
        ExcitedClass::Rotational
    } else if k == 1 || k == n - 1 {
        ExcitedClass::Translational
    } else {
        ExcitedClass::Planet
    }
}

#[cfg(test)]
#[path = "phasing_tests.rs"]
mod tests;
