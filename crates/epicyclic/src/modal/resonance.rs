//! Campbell-style resonance map (MODEL.md §1.1 for the frequencies).
//!
//! With a fixed carrier and constant mesh stiffness the natural frequencies do not depend on the
//! input speed Ω_I: they are horizontal lines. Every excitation is proportional to Ω_I,
//! `ω_e = order · Ω_I`, a line through the origin:
//! * rotation of rotor r, harmonic h: order = h |ρ_r| (ρ_r = Ω_r / Ω_I, ring 1, stars z_I/z_p1,
//!   sun −z_I z_p2 /(z_p1 z_S));
//! * mesh of stage 1, harmonic h: order = h z_I |ρ_ring| (ω_m1 = z_I |Ω_I|);
//! * mesh of stage 2, harmonic h: order = h z_S |ρ_sun| (ω_m2 = z_S |Ω_S|).
//!
//! Mode group g is crossed by excitation e at Ω_I = ω_g / order_e.

use super::{ModalAnalysis, ModalError};
use crate::assembly::{BodyRole, System};
use crate::model::GearTrain;

/// Source of an excitation line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ExcitationKind {
    /// Once-per-revolution (and harmonics) of a rotating frame: eccentricity, runout.
    Rotation {
        /// Index into [`System::rotors`].
        rotor: usize,
    },
    /// Tooth-mesh frequency (and harmonics) of a stage: time-varying stiffness, pitch errors.
    Mesh {
        /// Stage index (0 = ring–small stars, 1 = large stars–sun).
        stage: usize,
    },
}

/// One excitation line ω = order · Ω_I.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Excitation {
    /// Label for tables and legends, e.g. `sun 1×`, `mesh 2 3×`.
    pub name: String,
    /// Source.
    pub kind: ExcitationKind,
    /// Harmonic number h ≥ 1.
    pub harmonic: u32,
    /// Excitation frequency per unit input speed, ω_e / Ω_I (dimensionless).
    pub order: f64,
}

/// The rotation harmonics 1..=`rotation_harmonics` of every rotor and the mesh harmonics
/// 1..=`mesh_harmonics` of both stages of a star train. Rotors that do not turn are skipped.
pub fn train_excitations(
    train: &GearTrain,
    system: &System,
    rotation_harmonics: u32,
    mesh_harmonics: u32,
) -> Vec<Excitation> {
    let mut out = Vec::new();
    for (r, rotor) in system.rotors.iter().enumerate() {
        let ratio = rotor.ratio().abs();
        if ratio == 0.0 {
            continue;
        }
        for h in 1..=rotation_harmonics {
            let name = format!("{} {h}×", rotor.name);
            out.push(Excitation {
                name,
                kind: ExcitationKind::Rotation { rotor: r },
                harmonic: h,
                order: f64::from(h) * ratio,
            });
        }
    }
    let ratio_of = |role: BodyRole| {
        let body = system.bodies.iter().find(|b| b.role == role);
        body.and_then(|b| system.rotors.get(b.rotor)).map_or(0.0, |r| r.ratio().abs())
    };
    let stages = [
        (f64::from(train.ring.gear.teeth) * ratio_of(BodyRole::Ring), "mesh 1"),
        (f64::from(train.sun.gear.teeth) * ratio_of(BodyRole::Sun), "mesh 2"),
    ];
    for (stage, (base, label)) in stages.into_iter().enumerate() {
        if base == 0.0 {
            continue;
        }
        for h in 1..=mesh_harmonics {
            let name = format!("{label} {h}×");
            out.push(Excitation {
                name,
                kind: ExcitationKind::Mesh { stage },
                harmonic: h,
                order: f64::from(h) * base,
            });
        }
    }
    out
}

/// A crossing of a natural frequency by an excitation line.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Crossing {
    /// Input speed Ω_I at the crossing [rad/s].
    pub speed_rad_per_s: f64,
    /// Mode group crossed (index into [`ModalAnalysis::groups`]).
    pub group: usize,
    /// First mode of that group.
    pub mode: usize,
    /// Its multiplicity.
    pub multiplicity: usize,
    /// Natural frequency of the group [rad/s].
    pub natural_frequency_rad_per_s: f64,
    /// Excitation (index into [`ResonanceMap::excitations`]).
    pub excitation: usize,
}

/// Natural frequencies against input speed with the excitation lines and their crossings.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ResonanceMap {
    /// Highest input speed of the map [rad/s] (the map starts at 0).
    pub speed_max_rad_per_s: f64,
    /// Operating input speed of the model [rad/s].
    pub operating_speed_rad_per_s: f64,
    /// Natural frequency of every mode group [rad/s] (independent of speed).
    pub natural_frequencies_rad_per_s: Vec<f64>,
    /// Excitation lines.
    pub excitations: Vec<Excitation>,
    /// Crossings with 0 < Ω_I ≤ `speed_max_rad_per_s`, ascending in speed.
    pub crossings: Vec<Crossing>,
}

impl ResonanceMap {
    /// Builds the map over 0 < Ω_I ≤ `speed_max_rad_per_s`.
    pub fn new(
        modes: &ModalAnalysis,
        excitations: Vec<Excitation>,
        operating_speed_rad_per_s: f64,
        speed_max_rad_per_s: f64,
    ) -> Result<Self, ModalError> {
        if !(speed_max_rad_per_s > 0.0 && speed_max_rad_per_s.is_finite()) {
            return Err(ModalError::BadRequest(format!(
                "the highest speed of the resonance map is {speed_max_rad_per_s} rad/s: must be > 0 and finite"
            )));
        }
        let mut crossings = Vec::new();
        for (e, exc) in excitations.iter().enumerate() {
            for (g, group) in modes.groups.iter().enumerate() {
                let speed = group.natural_frequency_rad_per_s / exc.order;
                if exc.order > 0.0 && speed <= speed_max_rad_per_s {
                    crossings.push(Crossing {
                        speed_rad_per_s: speed,
                        group: g,
                        mode: group.first_mode,
                        multiplicity: group.multiplicity,
                        natural_frequency_rad_per_s: group.natural_frequency_rad_per_s,
                        excitation: e,
                    });
                }
            }
        }
        crossings.sort_by(|a, b| a.speed_rad_per_s.total_cmp(&b.speed_rad_per_s));
        Ok(Self {
            speed_max_rad_per_s,
            operating_speed_rad_per_s,
            natural_frequencies_rad_per_s: modes
                .groups
                .iter()
                .map(|g| g.natural_frequency_rad_per_s)
                .collect(),
            excitations,
            crossings,
        })
    }

    /// The input speed [rad/s] at which the fastest fundamental line (harmonic 1, largest order)
    /// reaches `frequency_rad_per_s`: a natural top for the map (e.g. at 1.5 × the lowest natural
    /// frequency the 2× and 3× harmonics cross the next modes too).
    pub fn speed_reaching(excitations: &[Excitation], frequency_rad_per_s: f64) -> Option<f64> {
        let fastest = excitations.iter().filter(|e| e.harmonic == 1).map(|e| e.order).reduce(f64::max)?;
        (fastest > 0.0).then(|| frequency_rad_per_s / fastest)
    }
}
