//! Modal analysis of the assembled linear system (MODEL.md §8.4, oracle O7 of §11).
//!
//! **Undamped modes.** `K φ = ω² M φ` with M diagonal and positive. With
//! `K̃ = M^{-1/2} K M^{-1/2}` (symmetric) and its orthonormal eigenvectors ψ, the mode shapes are
//! `φ_r = M^{-1/2} ψ_r`, mass-normalised: `Φᵀ M Φ = I` and `Φᵀ K Φ = diag(ω_r²)`. Frequencies are
//! angular, in rad/s, ascending. Shapes carry units kg^{-1/2} (q = Φ η with modal coordinates η
//! in m·√kg); the sign of each is fixed so that its largest entry is positive.
//!
//! **Damped modes.** The 2n eigenvalues of the state matrix `[[0, I], [−M⁻¹K, −M⁻¹C]]`. They are
//! computed from the similar, better balanced matrix `[[0, Ω], [−Ω, −Φᵀ C Φ]]` with
//! `Ω = diag(ω_r)` (state `(Ω η, η̇)` in the modal coordinates q = Φ η), which has the same
//! eigenvalues. An under-damped pair `λ = −ζ ω_n ± i ω_n √(1−ζ²)` gives the natural frequency
//! `ω_n = |λ|`, the damping ratio `ζ = −Re λ / |λ|`, the damped frequency `Im λ` and the decay time
//! constant `τ = −1 / Re λ` (amplitude ∝ e^{−t/τ}); an over-damped mode gives two real
//! eigenvalues λ₁, λ₂ with `ω_n = √(λ₁λ₂)`, `ζ = −(λ₁+λ₂)/(2ω_n) > 1`. Each damped eigenvalue is
//! matched to an undamped mode by where its modal displacement |η_r|² lies (each mode takes one
//! oscillating or two real eigenvalues; copies of a degenerate eigenvalue go to the modes of one
//! degenerate group). The match is exact for proportional damping; [`ModalDamping::overlap`]
//! says how clean it is when damping couples the modes (the default mesh damping of 1e6 N·s/m
//! over-damps several mesh modes, ζ up to ≈ 4).
//!
//! **Classes** (for equally spaced stars; Lin & Parker's planetary mode types, extended to the
//! compound star train): the DOFs of the central members (ring and sun) decide:
//! * [`ModeClass::RotationalAxial`]: central members move only in u and z (simple modes);
//! * [`ModeClass::Translational`]: central members move only in x and y (degenerate pairs);
//! * [`ModeClass::Planet`]: central members still, meshes strained (multiplicity N − 3);
//! * [`ModeClass::StarOnly`]: central members still and only star supports strained: one body per
//!   star moving perpendicular to its line of action, at √(K_r/m) (multiplicity N);
//! * [`ModeClass::Mixed`]: none of these (unequal spacing, accidental degeneracy).
//!
//! Classification works on the *group* of modes whose frequencies agree within a relative
//! tolerance, never on one vector: the modal kinetic energy per DOF summed over the group,
//! `Σ_{r∈g} m_i φ_ir²`, and the strain energy per element summed over the group,
//! `Σ_{r∈g} k_e (g_eᵀ φ_r)²`, do not change under any orthogonal rotation inside a degenerate
//! eigenspace, so the class and the shares reported for every member of a group are those of the
//! group.
//!
//! **Resonance map** ([`ResonanceMap`]): for this fixed-carrier linear model the natural
//! frequencies do not depend on speed; every excitation is a line ω = order · Ω_I through the
//! origin, and a mode is crossed at Ω_I = ω_r / order.
//!
//! ```
//! use epicyclic::modal::{ModalAnalysis, ModeClass};
//! let spec = epicyclic::model::preset("paper").unwrap();
//! let system = epicyclic::assembly::assemble(&spec.validate().unwrap()).unwrap();
//! let modal = ModalAnalysis::new(&system).unwrap();
//! let lowest = &modal.modes[0];
//! assert!((lowest.natural_frequency_rad_per_s / std::f64::consts::TAU - 1594.47).abs() < 0.01);
//! assert_eq!((lowest.class, modal.modes[1].multiplicity), (ModeClass::RotationalAxial, 2));
//! ```

mod campbell;
mod classify;
mod damped;
mod gyroscopic;
mod resonance;
mod selection;
mod undamped;

pub use campbell::{campbell, excitation_lines, speed_grid, CampbellDiagram, CampbellError, CampbellLine};
pub use classify::{classify, group_by_frequency};
pub use damped::DampedEigenvalue;
pub use gyroscopic::{train_modes, TrainMode, TrainModeClass, TrainModes, Whirl};
pub use resonance::{train_excitations, Crossing, Excitation, ExcitationKind, ResonanceMap};
pub use selection::{
    mesh_harmonic_selection, snap_cycle, GroupSelection, HarmonicSelection, REPORTED_MESH_HARMONICS,
};
pub use undamped::{undamped_modes, UndampedModes};

use crate::assembly::System;
use crate::math::Matrix;

/// Errors of the modal layer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModalError {
    /// A diagonal mass entry is zero, negative or not finite.
    #[error("mass entry of DOF {dof} is {mass_kg} kg: must be > 0 and finite")]
    NonPositiveMass {
        /// DOF name, e.g. `u_ring`.
        dof: String,
        /// The entry [kg].
        mass_kg: f64,
    },
    /// An eigenvalue ω² of K̃ = M^{-1/2} K M^{-1/2} is not positive (or round-off beyond the
    /// model's mechanisms): the masses and stiffnesses span more than double precision resolves.
    #[error("{diagnosis}")]
    NotPositiveDefinite {
        /// The offending eigenvalue [(rad/s)²].
        eigenvalue: f64,
        /// The motions at round-off, the spread of masses and the stiffest spring, in words
        /// ([`crate::diagnose::mass_scaled_diagnosis`]).
        diagnosis: String,
    },
    /// The eigen-solver did not converge or gave non-finite values.
    #[error("the {what} eigenvalue problem could not be solved")]
    EigenFailed {
        /// Which problem (`undamped`, `state-space`).
        what: String,
    },
    /// A request makes no sense (speed range, tolerance).
    #[error("{0}")]
    BadRequest(String),
    /// An output is not finite (the first one named): finite inputs whose scales overflow, e.g.
    /// a 1e-300 kg body on a 1e8 N/m spring.
    #[error("non-finite result: {0}")]
    NonFinite(String),
}

/// Why an eigen-solver failed on `matrix`: entries beyond what it can scale are the model's values
/// (non-finite result, the springs, dampers and masses named); otherwise the solver failed on
/// the `what` problem.
pub(crate) fn eigen_failure(
    system: &crate::assembly::System,
    matrix: &crate::math::Matrix,
    name: &str,
    what: &str,
) -> ModalError {
    match crate::diagnose::state_matrix_diagnosis(system, matrix, name) {
        Some(why) => ModalError::NonFinite(why),
        None => ModalError::EigenFailed { what: what.into() },
    }
}

/// The output guard of the modal layer: the first mode (1-based in the message) whose natural
/// frequency, damping ratio or shape is not finite, named, or `Ok`.
pub(crate) fn check_finite_modes<'a>(
    modes: impl IntoIterator<Item = (f64, Option<f64>, &'a [f64])>,
) -> Result<(), ModalError> {
    for (r, (omega, zeta, shape)) in modes.into_iter().enumerate() {
        let what = if !omega.is_finite() {
            "natural frequency"
        } else if zeta.is_some_and(|z| !z.is_finite()) {
            "damping ratio"
        } else if shape.iter().any(|v| !v.is_finite()) {
            "mode shape"
        } else {
            continue;
        };
        return Err(ModalError::NonFinite(format!(
            "the {what} of mode {} (natural frequency {} rad/s): check for a mass, stiffness or damping many orders of magnitude from the others",
            r + 1,
            crate::model::human_number(omega)
        )));
    }
    Ok(())
}

/// Tolerances of the grouping and classification.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ModalOptions {
    /// Two modes belong to one group when |ω_a − ω_b| ≤ tol · max(ω_a, ω_b) (O7 uses 1e-9).
    pub group_tolerance: f64,
    /// A share of modal kinetic or strain energy at or below this counts as zero (the
    /// symmetry-forbidden shares are round-off, about 1e-25, in an equally spaced train).
    pub share_tolerance: f64,
}

impl Default for ModalOptions {
    fn default() -> Self {
        Self { group_tolerance: 1e-9, share_tolerance: 1e-9 }
    }
}

/// Type of a mode (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum ModeClass {
    /// Central members move only in torsion u and axially z.
    RotationalAxial,
    /// Central members move only in the plane (x, y).
    Translational,
    /// Central members still; meshes strained.
    Planet,
    /// Central members still; only the star supports strained.
    StarOnly,
    /// None of the above.
    Mixed,
}

impl ModeClass {
    /// Short lower-case name for tables (`rotational-axial`, `translational`, …).
    pub fn label(self) -> &'static str {
        match self {
            ModeClass::RotationalAxial => "rotational-axial",
            ModeClass::Translational => "translational",
            ModeClass::Planet => "planet",
            ModeClass::StarOnly => "star-only",
            ModeClass::Mixed => "mixed",
        }
    }
}

/// Fractions of the modal kinetic energy `½ ω² φᵀ M φ` by where the motion is (sum 1), averaged
/// over the mode's frequency group.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct MotionShares {
    /// Torsion u and axial z of the ring and the sun.
    pub central_rotational_axial: f64,
    /// In-plane x, y of the ring and the sun.
    pub central_translational: f64,
    /// Every DOF of the star bodies.
    pub stars: f64,
}

/// Fractions of the modal strain energy `½ φᵀ K φ = ½ ω²` stored in each element type (sum 1),
/// summed over the mode's frequency group.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct EnergyShares {
    /// All tooth meshes.
    pub meshes: f64,
    /// Meshes per stage (index = stage).
    pub mesh_by_stage: Vec<f64>,
    /// Bearing supports.
    pub supports: f64,
    /// Compound-star torsional couplings.
    pub couplings: f64,
    /// Torsional shafts and anchors.
    pub shafts: f64,
}

/// Damping of one mode from its state-space eigenvalue(s).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ModalDamping {
    /// Natural frequency ω_n = |λ| (or √(λ₁λ₂) for an over-damped pair) [rad/s].
    pub natural_frequency_rad_per_s: f64,
    /// Damped frequency Im λ [rad/s] (0 when over-damped).
    pub damped_frequency_rad_per_s: f64,
    /// Damping ratio ζ = −Re λ / |λ| (≥ 1 when over-damped).
    pub damping_ratio: f64,
    /// Decay time constant τ = −1 / Re λ of the slower eigenvalue [s].
    pub decay_time_constant_s: f64,
    /// Smallest fraction of the matched eigenvector's modal displacement Σ|η_r|² that lies in this
    /// mode's group: 1 for proportional damping; well below 1 when damping couples modes so
    /// strongly that no damped mode belongs to one undamped mode (heavily damped mesh modes).
    pub overlap: f64,
}

/// One undamped mode with its group, class, energy shares and damping.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Mode {
    /// Position in ascending frequency order (0-based).
    pub index: usize,
    /// Undamped natural frequency ω [rad/s].
    pub natural_frequency_rad_per_s: f64,
    /// Index of its frequency group in [`ModalAnalysis::groups`].
    pub group: usize,
    /// Number of modes in its group (2 for a degenerate pair).
    pub multiplicity: usize,
    /// Class of its group.
    pub class: ModeClass,
    /// Kinetic-energy shares of its group.
    pub motion: MotionShares,
    /// Strain-energy shares of its group.
    pub energy: EnergyShares,
    /// Damping from the state-space eigenvalues, when one was matched to this mode.
    pub damping: Option<ModalDamping>,
    /// Mass-normalised shape φ (φᵀ M φ = 1) [kg^-1/2], in DOF order.
    pub shape: Vec<f64>,
}

/// Modes whose natural frequencies agree within [`ModalOptions::group_tolerance`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModeGroup {
    /// Index of the first mode of the group.
    pub first_mode: usize,
    /// Number of modes.
    pub multiplicity: usize,
    /// Mean natural frequency of the group [rad/s].
    pub natural_frequency_rad_per_s: f64,
    /// Class.
    pub class: ModeClass,
}

/// Result of the modal analysis of a [`System`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModalAnalysis {
    /// Undamped modes, ascending.
    pub modes: Vec<Mode>,
    /// Frequency groups, ascending.
    pub groups: Vec<ModeGroup>,
    /// State-space eigenvalues with Im λ ≥ 0 (one per conjugate pair, every real one; an
    /// imaginary part below 1e-7 |λ| is round-off of a double real eigenvalue and set to 0).
    pub damped: Vec<DampedEigenvalue>,
    /// The options used.
    pub options: ModalOptions,
}

impl ModalAnalysis {
    /// Full modal analysis with the default tolerances.
    pub fn new(system: &System) -> Result<Self, ModalError> {
        Self::with_options(system, ModalOptions::default())
    }

    /// Full modal analysis: undamped modes, groups, classes, energy shares, damped eigenvalues.
    pub fn with_options(system: &System, options: ModalOptions) -> Result<Self, ModalError> {
        check_options(&options)?;
        let undamped = undamped_modes(system)?;
        let ranges = group_by_frequency(&undamped.natural_frequencies_rad_per_s, options.group_tolerance);
        let (damped, damping) = damped::damped_modes(system, &undamped, &ranges)?;
        let mut modes = Vec::with_capacity(undamped.natural_frequencies_rad_per_s.len());
        let mut groups = Vec::with_capacity(ranges.len());
        for (g, range) in ranges.iter().enumerate() {
            let motion = classify::motion_shares(system, &undamped, range.clone());
            let energy = classify::energy_shares(system, &undamped, range.clone());
            let class = classify(&motion, &energy, options.share_tolerance);
            let omega = &undamped.natural_frequencies_rad_per_s[range.clone()];
            let mean = omega.iter().sum::<f64>() / omega.len() as f64;
            groups.push(ModeGroup {
                first_mode: range.start,
                multiplicity: range.len(),
                natural_frequency_rad_per_s: mean,
                class,
            });
            for r in range.clone() {
                modes.push(Mode {
                    index: r,
                    natural_frequency_rad_per_s: undamped.natural_frequencies_rad_per_s[r],
                    group: g,
                    multiplicity: range.len(),
                    class,
                    motion: motion.clone(),
                    energy: energy.clone(),
                    damping: damping[r],
                    shape: undamped.shape(r),
                });
            }
        }
        check_finite_modes(
            modes
                .iter()
                .map(|m| (m.natural_frequency_rad_per_s, m.damping.map(|d| d.damping_ratio), &m.shape[..])),
        )?;
        Ok(Self { modes, groups, damped, options })
    }

    /// Number of groups of each class, as (class, groups, modes) in the order of first appearance.
    pub fn class_counts(&self) -> Vec<(ModeClass, usize, usize)> {
        let mut out: Vec<(ModeClass, usize, usize)> = Vec::new();
        for g in &self.groups {
            match out.iter_mut().find(|(c, _, _)| *c == g.class) {
                Some(entry) => {
                    entry.1 += 1;
                    entry.2 += g.multiplicity;
                }
                None => out.push((g.class, 1, g.multiplicity)),
            }
        }
        out
    }

    /// The slowest decay time constant τ_max = 1 / min(−Re λ) over all state-space eigenvalues [s]
    /// (MODEL.md §9 uses it to size the transient); infinite if some eigenvalue does not decay.
    pub fn slowest_decay_time_constant_s(&self) -> Option<f64> {
        let slowest = self.damped.iter().map(|d| -d.value.re).reduce(f64::min)?;
        Some(if slowest > 0.0 { 1.0 / slowest } else { f64::INFINITY })
    }

    /// The smallest damping ratio ζ over the matched modes.
    pub fn min_damping_ratio(&self) -> Option<f64> {
        self.modes.iter().filter_map(|m| m.damping.map(|d| d.damping_ratio)).reduce(f64::min)
    }

    /// The mode shapes as the columns of Φ (n × n).
    pub fn shape_matrix(&self) -> Matrix {
        let n = self.modes.len();
        let mut phi = Matrix::zeros(n, n);
        for (j, m) in self.modes.iter().enumerate() {
            for (i, &v) in m.shape.iter().enumerate() {
                phi.set(i, j, v);
            }
        }
        phi
    }
}

fn check_options(o: &ModalOptions) -> Result<(), ModalError> {
    let ok = |v: f64| v.is_finite() && (0.0..1.0).contains(&v);
    if !ok(o.group_tolerance) || !ok(o.share_tolerance) {
        return Err(ModalError::BadRequest(format!(
            "modal tolerances must lie in [0, 1): group {}, share {}",
            o.group_tolerance, o.share_tolerance
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests;
