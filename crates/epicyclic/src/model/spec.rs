//! The raw model specification: mirrors the TOML file, human units at the edge (degrees, mm, µm,
//! r/min), every field with a default equal to the paper's Table 2 system (MODEL.md §10.1).
//!
//! Nothing here is checked; [`TrainSpec::validate`](crate::model::TrainSpec::validate) turns a
//! spec into a [`GearTrain`](crate::model::GearTrain) in SI units.

use serde::{Deserialize, Serialize};

pub use crate::mesh::iso6336::InternalReading;
pub use crate::mesh::StiffnessModel;

/// Where a stage's mean mesh stiffness k̄ comes from (STIFFNESS.md §7.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum StiffnessMean {
    /// The value of `mesh_stiffness_n_per_m` (default: the paper's Table 2).
    #[default]
    Value,
    /// ISO 6336-1 Method B on the drive flank, c_γα b (STIFFNESS.md §2).
    Iso6336,
    /// The potential-energy cycle mean of the drive flank (STIFFNESS.md §3).
    PotentialEnergy,
}

impl StiffnessMean {
    /// True for the default choice (then it is not written to model files).
    pub fn is_default(&self) -> bool {
        *self == Self::Value
    }
}

/// How the rigid-body rotation of the chain is removed and where the torque enters (§4.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum AnchorMode {
    /// Ring torque-driven and torsionally free, stars free on their pins, sun on an output-shaft
    /// spring to a generator held at nominal speed (the physical default).
    #[default]
    SunAnchored,
    /// Ring on a stiff input shaft to a motor at nominal speed, load torque on the sun.
    RingAnchored,
    /// The paper's equations: torsional springs to ground on every body, T_in on the ring and
    /// T_o on the sun at once (double-anchored; torque leaks to ground).
    PaperCompat,
}

/// A per-star quantity: one value for every star, or one value per star in star order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PerStar {
    /// The same value on every star.
    All(f64),
    /// One value per star (length must equal the number of stars).
    Each(Vec<f64>),
}

impl PerStar {
    /// The value for star `i` (0-based), or `None` when a list is too short.
    pub fn get(&self, i: usize) -> Option<f64> {
        match self {
            PerStar::All(v) => Some(*v),
            PerStar::Each(v) => v.get(i).copied(),
        }
    }

    /// The explicit per-star list for `n` stars (values missing from a short list are NaN, which
    /// validation rejects).
    pub fn expand(&self, n: usize) -> Vec<f64> {
        (0..n).map(|i| self.get(i).unwrap_or(f64::NAN)).collect()
    }
}

impl From<f64> for PerStar {
    fn from(v: f64) -> Self {
        PerStar::All(v)
    }
}

/// The whole two-stage star train (MODEL.md §0): ring → N small stars → coupled large stars → sun.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainSpec {
    /// Number of stars N (≥ 2).
    pub stars: u32,
    /// Star angles φ_i [deg], CCW from +x; omitted means equally spaced, 360°(i−1)/N.
    pub star_angles_deg: Option<Vec<f64>>,
    /// Torsional boundary mode (§4.5).
    pub anchor: AnchorMode,
    /// Sign σ of the projected (vector) errors: +1 interference-positive (default), −1 the paper's
    /// printed signs (§5.2, D13).
    pub error_sign: i32,
    /// Tooth numbers.
    pub teeth: TeethSpec,
    /// Rack data common to all gears.
    pub tooth: ToothSpec,
    /// Stage 1: ring with the small stars (internal meshes).
    pub stage1: StageSpec,
    /// Stage 2: large stars with the sun (external meshes).
    pub stage2: StageSpec,
    /// Torque and speed.
    pub operating: OperatingSpec,
    /// Material and body proportions used for masses from geometry (§2.7).
    pub material: MaterialSpec,
    /// Bearing supports of every body (§4.3).
    pub supports: SupportsSpec,
    /// Torsional coupling between the small and the large star of each compound star (§4.4).
    pub coupling: CouplingSpec,
    /// Torsional shafts and anchors (§4.5).
    pub shafts: ShaftsSpec,
    /// Mass and inertia overrides.
    pub bodies: BodiesSpec,
    /// Geometric errors of every body (§5).
    pub errors: ErrorsSpec,
    /// Time-integration settings used by `simulate` (ignored by the exact periodic solution).
    pub simulation: SimulationSpec,
    /// Settings of the tooth-contact verification model (`epicyclic verify`; CONTACT.md §10).
    /// The lumped model ignores them. Omitted from written files while at their defaults.
    #[serde(skip_serializing_if = "ContactSpec::is_default")]
    pub contact: ContactSpec,
}

/// How a transverse slice shares the force of its piece of contact line (CONTACT.md §4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum SliceWeighting {
    /// Fraction of the slice's contact-line piece on the active flanks: the summed line length
    /// equals MODEL.md §6.4's L(τ) exactly, for any number of slices (default).
    #[default]
    Linear,
    /// 1 when the slice's contact point is on the active flanks, else 0 (spur-slice count; the
    /// stiffness jumps and agrees with L(τ) only to O(1/n_s)).
    Sharp,
    /// Linear weights rescaled so that every mesh flank's total is n_s ε_α: constant mesh
    /// stiffness with the exact contact geometry (test mode for the constant-stiffness comparison).
    Normalised,
}

/// Helix twist sign h of each tooth set (CONTACT.md §2.5, C3): ±1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HelixSignsSpec {
    /// Ring.
    pub ring: i32,
    /// Every small star.
    pub small_star: i32,
    /// Every large star.
    pub large_star: i32,
    /// Sun.
    pub sun: i32,
}

impl Default for HelixSignsSpec {
    fn default() -> Self {
        Self { ring: -1, small_star: -1, large_star: -1, sun: 1 }
    }
}

/// The tooth-contact model's own parameters (CONTACT.md §10). Everything else (geometry, masses,
/// supports, loads, errors, drive mode) comes from the rest of the model file. The contact law
/// follows each stage's `law`: `Impact` stays IMPACT per slice contact, any other law becomes the
/// unilateral linear law calibrated to the stage's mesh stiffness and damping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactSpec {
    /// Transverse slices n_s across each face width.
    pub slices: u32,
    /// Arc thinning Δs of every tooth at its reference circle [mm], split equally between the two
    /// flanks (C4); the circumferential backlash of a mesh is the sum over its two gears.
    pub thinning_mm: f64,
    /// Slice weighting.
    pub weighting: SliceWeighting,
    /// Whether the coast flanks can come into contact.
    pub coast_contact: bool,
    /// Helix twist signs (the default reproduces MODEL.md's χ = +1).
    pub helix_signs: HelixSignsSpec,
    /// Assembly clocking θ_I⁰ of the ring [rad] (the stars are clocked to zero drive gap).
    pub ring_clocking_rad: f64,
    /// Assembly clocking θ_S⁰ of the sun [rad].
    pub sun_clocking_rad: f64,
    /// HHT-α time step of the contact model [s] (CONTACT.md §6.4).
    pub dt_s: f64,
}

impl Default for ContactSpec {
    fn default() -> Self {
        Self {
            slices: 20,
            thinning_mm: 0.1,
            weighting: SliceWeighting::Linear,
            coast_contact: true,
            helix_signs: HelixSignsSpec::default(),
            ring_clocking_rad: 0.0,
            sun_clocking_rad: 0.0,
            dt_s: 2e-5,
        }
    }
}

impl ContactSpec {
    /// True when every field has its default value (the section is then not written).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// Tooth numbers z of the four gear kinds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TeethSpec {
    /// Ring (internal gear), z_I.
    pub ring: u32,
    /// Small star, z_p1.
    pub small_star: u32,
    /// Large star, z_p2.
    pub large_star: u32,
    /// Sun, z_S.
    pub sun: u32,
}

/// Basic rack: module, helix angle, addendum and dedendum, star tip clearance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ToothSpec {
    /// Normal module m_n [mm].
    pub module_mm: f64,
    /// Reference helix angle β [deg].
    pub helix_angle_deg: f64,
    /// Addendum coefficient h_a*.
    pub addendum_coeff: f64,
    /// Dedendum coefficient h_f*.
    pub dedendum_coeff: f64,
    /// Minimum clearance between the tip circles of neighbouring stars, in normal modules.
    pub star_tip_clearance_modules: f64,
    /// Tip radius coefficient ρ_f* of the generating rack of the external gears (potential-energy
    /// stiffness only); omitted means the largest that fits both flanks' rack (STIFFNESS.md S9).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rack_tip_radius_coeff: Option<f64>,
}

/// One stage: flank angles, face width, mesh stiffness and damping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StageSpec {
    /// Drive-flank (loaded) normal pressure angle α_n^d [deg].
    pub drive_pressure_angle_deg: f64,
    /// Coast-flank normal pressure angle α_n^c [deg].
    pub coast_pressure_angle_deg: f64,
    /// Face width b [mm].
    pub face_width_mm: f64,
    /// Mean mesh stiffness k along the normal [N/m] (used when `stiffness_mean = "Value"`).
    pub mesh_stiffness_n_per_m: f64,
    /// Source of the mean stiffness: `Value` (the field above), `Iso6336` or `PotentialEnergy`
    /// (computed from the geometry, drive flank). Omitted from written files while `Value`.
    #[serde(skip_serializing_if = "StiffnessMean::is_default")]
    pub stiffness_mean: StiffnessMean,
    /// How ISO Method B reads the ring's virtual tooth number (S3). Omitted while the default.
    #[serde(skip_serializing_if = "is_default_reading")]
    pub iso_internal_reading: InternalReading,
    /// Mesh viscous damping c [N·s/m].
    pub mesh_damping_ns_per_m: f64,
    /// Axial sign χ of the normal (helix hand × torque direction), ±1.
    pub axial_sign: i32,
    /// Direct constant offset e^add added to each mesh's error along the normal [µm].
    pub extra_error_um: PerStar,
    /// Mesh force law (§7).
    pub law: MeshLawSpec,
    /// Mesh stiffness shape (§6): `Constant`, `Rectangular`, `ContactLine` or `PotentialEnergy`.
    pub stiffness_model: StiffnessModel,
    /// Mesh phase offset τ₀ of the stage, as a fraction of a mesh cycle (§6.2).
    pub mesh_phase_offset: f64,
}

/// Mesh force law of a stage, with its parameters in file units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", deny_unknown_fields)]
pub enum MeshLawSpec {
    /// F = k δ + c δ̇, tension allowed (default).
    #[default]
    Linear,
    /// Single-sided contact: no force when the teeth separate.
    ContactLoss,
    /// Drive and coast contact separated by a normal backlash.
    Backlash {
        /// Total normal backlash b_n [µm].
        #[serde(default = "default_backlash_um")]
        backlash_um: f64,
    },
    /// ADAMS IMPACT law (§7.3).
    Impact {
        /// Contact stiffness k_I [N/m^e].
        #[serde(default = "default_impact_stiffness")]
        stiffness: f64,
        /// Force exponent e.
        #[serde(default = "default_impact_exponent")]
        exponent: f64,
        /// Full damping c_max [N·s/m].
        #[serde(default = "default_impact_damping")]
        max_damping_ns_per_m: f64,
        /// Penetration at full damping d_max [mm].
        #[serde(default = "default_impact_depth")]
        full_damping_depth_mm: f64,
    },
}

fn default_backlash_um() -> f64 {
    100.0
}
fn default_impact_stiffness() -> f64 {
    2.85e10
}
fn default_impact_exponent() -> f64 {
    1.5
}
fn default_impact_damping() -> f64 {
    1e6
}
fn default_impact_depth() -> f64 {
    0.1
}

/// Initial state of a time integration (§8.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum InitialState {
    /// Frozen-time static solution at t = 0 (minimises the transient).
    #[default]
    FrozenStatic,
    /// q = q̇ = 0 (with ramps, as in the ADAMS model).
    Zero,
}

/// Time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum IntegratorKind {
    /// HHT-α (Newmark average acceleration for α = 0), fixed step, implicit.
    #[default]
    Hht,
    /// Adaptive Dormand–Prince 5(4), explicit (the paper's ode45).
    DormandPrince,
}

/// Time-integration settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// Integrator.
    pub method: IntegratorKind,
    /// Start of the load-sharing window t₀ [s].
    pub window_start_s: f64,
    /// Window length in common periods T_c (used when `window_end_s` is omitted).
    pub window_periods: u32,
    /// End of the window [s]; omitted means t₀ + n_w T_c.
    pub window_end_s: Option<f64>,
    /// HHT time step Δt [s] (also the output interval unless `output_dt_s` is given).
    pub dt_s: f64,
    /// Output (sampling) interval [s]; omitted means Δt.
    pub output_dt_s: Option<f64>,
    /// Steps n per period of the fastest mesh: when given, the step is
    /// Δt = min(`dt_s`, T_mesh,fast / n), worked out from the model's own input speed when it is
    /// validated (so every point of a speed sweep resolves its mesh period). The fastest mesh
    /// period is 2π / (Ω_I z_I max(1, z_p2/z_p1)) (stage 1 meshes at z_I Ω_I, stage 2 at
    /// z_S Ω_S = z_I z_p2 Ω_I / z_p1). Omitted (the default) means Δt = `dt_s`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steps_per_mesh_period: Option<u32>,
    /// HHT α ∈ [−1/3, 0].
    pub hht_alpha: f64,
    /// Dormand–Prince relative tolerance.
    pub rtol: f64,
    /// Dormand–Prince absolute tolerance.
    pub atol: f64,
    /// Initial state.
    pub initial: InitialState,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self {
            method: IntegratorKind::Hht,
            window_start_s: 0.2,
            window_periods: 1,
            window_end_s: None,
            dt_s: 1e-4,
            output_dt_s: None,
            steps_per_mesh_period: None,
            hht_alpha: -0.05,
            rtol: 1e-3,
            atol: 1e-6,
            initial: InitialState::FrozenStatic,
        }
    }
}

/// Applied torque and input speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OperatingSpec {
    /// Input torque T_in on the ring, CCW [N·m].
    pub input_torque_nm: f64,
    /// Input (ring) speed Ω_I, CCW [r/min].
    pub input_speed_rpm: f64,
    /// Load torque on the sun in `RingAnchored` mode [N·m]; omitted means the ideal output torque
    /// T_in z_p1 z_S / (z_I z_p2).
    pub load_torque_nm: Option<f64>,
    /// Duration of the STEP ramp of the input speed from 0 [s]; omitted means constant speed.
    pub speed_ramp_s: Option<f64>,
    /// Duration of the STEP ramp of the applied torques from 0 [s]; omitted means constant.
    pub torque_ramp_s: Option<f64>,
}

/// Steel annulus idealisation for masses from geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MaterialSpec {
    /// Density ρ [kg/m³].
    pub density_kg_per_m3: f64,
    /// Bore radius of the external gears as a fraction κ of the pitch radius.
    pub bore_ratio: f64,
    /// Ring rim thickness below the root circle, in normal modules.
    pub rim_thickness_modules: f64,
    /// Young's modulus E of every gear [GPa] (stiffness from geometry). Omitted while 206.
    #[serde(skip_serializing_if = "is_steel_modulus")]
    pub youngs_modulus_gpa: f64,
    /// Poisson's ratio ν of every gear (stiffness from geometry). Omitted while 0.3.
    #[serde(skip_serializing_if = "is_steel_poisson")]
    pub poisson_ratio: f64,
}

fn is_steel_modulus(v: &f64) -> bool {
    *v == 206.0
}

fn is_steel_poisson(v: &f64) -> bool {
    *v == 0.3
}

fn is_default_reading(v: &InternalReading) -> bool {
    *v == InternalReading::default()
}

/// Support of one body: isotropic radial spring on x, y; axial spring on z; damping ratio.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SupportSpec {
    /// Radial stiffness K_r on x and y [N/m]; 0 makes the member floating.
    pub radial_n_per_m: f64,
    /// Axial stiffness K_z [N/m]; omitted means equal to the radial stiffness (A7).
    pub axial_n_per_m: Option<f64>,
    /// Damping ratio ζ_b of the support, C = 2ζ√(K m).
    pub damping_ratio: f64,
}

/// Supports of the four body kinds (the star values apply to every star).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SupportsSpec {
    /// Ring.
    pub ring: SupportSpec,
    /// Sun.
    pub sun: SupportSpec,
    /// Every small star.
    pub small_star: SupportSpec,
    /// Every large star.
    pub large_star: SupportSpec,
}

/// Small–large star torsional coupling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CouplingSpec {
    /// Stiffness K_c referred to the small-star drive base radius [N/m] (A6):
    /// k_θ = K_c r_b,p1².
    pub stiffness_n_per_m: f64,
    /// Damping ratio ζ_c.
    pub damping_ratio: f64,
}

/// Torsional shafts in u-units (N/m on u = r_b θ).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ShaftsSpec {
    /// Sun output shaft K_So (`SunAnchored`; the sun's spring in `PaperCompat`) [N/m].
    pub output_stiffness_n_per_m: f64,
    /// Ring input shaft K_Ii (`RingAnchored`; the ring's spring in `PaperCompat`) [N/m].
    pub input_stiffness_n_per_m: f64,
    /// Star torsional springs to ground, `PaperCompat` only [N/m].
    pub star_stiffness_n_per_m: f64,
    /// Shaft damping ratio ζ_t (not used in `PaperCompat`, which has none).
    pub damping_ratio: f64,
}

/// Optional mass and polar moment of one body kind; omitted values come from geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct BodySpec {
    /// Mass m [kg].
    pub mass_kg: Option<f64>,
    /// Polar moment J [kg·m²].
    pub inertia_kg_m2: Option<f64>,
}

/// Mass overrides of the four body kinds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct BodiesSpec {
    /// Ring.
    pub ring: BodySpec,
    /// Sun.
    pub sun: BodySpec,
    /// Every small star.
    pub small_star: BodySpec,
    /// Every large star.
    pub large_star: BodySpec,
}

/// Errors of one body (§5): rotating eccentricity and bearing runout, fixed installation error,
/// constant base-pitch and profile errors. `T` is `f64` for the ring and sun and [`PerStar`] for
/// the stars.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default, bound(deserialize = "T: Deserialize<'de> + From<f64>"))]
pub struct BodyErrorSpec<T> {
    /// Manufacturing eccentricity E [µm] (rotates with the body).
    pub eccentricity_um: T,
    /// Eccentricity phase γ [rad], fixed frame from +x at t = 0.
    pub eccentricity_phase_rad: T,
    /// Bearing runout E_b [µm] (rotates with the body).
    pub runout_um: T,
    /// Runout phase γ_b [rad]; omitted means equal to the eccentricity phase (A10).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub runout_phase_rad: Option<T>,
    /// Installation error A [µm] (fixed in space).
    pub installation_um: T,
    /// Installation phase η [rad] (the paper's β_j).
    pub installation_phase_rad: T,
    /// Base pitch error e_p [µm], constant (A11), positive = interference.
    pub base_pitch_um: T,
    /// Profile error ξ [µm], constant (A11), positive = interference.
    pub profile_um: T,
}

impl<T: From<f64>> Default for BodyErrorSpec<T> {
    fn default() -> Self {
        Self {
            eccentricity_um: 6.0.into(),
            eccentricity_phase_rad: 0.5.into(),
            runout_um: 6.0.into(),
            runout_phase_rad: None,
            installation_um: 6.0.into(),
            installation_phase_rad: 0.5.into(),
            base_pitch_um: 6.0.into(),
            profile_um: 6.0.into(),
        }
    }
}

impl<T: From<f64>> BodyErrorSpec<T> {
    /// All errors zero.
    pub fn zero() -> Self {
        Self {
            eccentricity_um: 0.0.into(),
            eccentricity_phase_rad: 0.0.into(),
            runout_um: 0.0.into(),
            runout_phase_rad: None,
            installation_um: 0.0.into(),
            installation_phase_rad: 0.0.into(),
            base_pitch_um: 0.0.into(),
            profile_um: 0.0.into(),
        }
    }
}

/// Errors of all bodies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ErrorsSpec {
    /// Ring.
    pub ring: BodyErrorSpec<f64>,
    /// Sun.
    pub sun: BodyErrorSpec<f64>,
    /// Small stars (scalar = every star, list = per star).
    pub small_star: BodyErrorSpec<PerStar>,
    /// Large stars (scalar = every star, list = per star).
    pub large_star: BodyErrorSpec<PerStar>,
}

impl ErrorsSpec {
    /// Every error of every body zero.
    pub fn zero() -> Self {
        Self {
            ring: BodyErrorSpec::zero(),
            sun: BodyErrorSpec::zero(),
            small_star: BodyErrorSpec::zero(),
            large_star: BodyErrorSpec::zero(),
        }
    }
}

impl Default for TrainSpec {
    fn default() -> Self {
        Self {
            stars: 3,
            star_angles_deg: None,
            anchor: AnchorMode::SunAnchored,
            error_sign: 1,
            teeth: TeethSpec::default(),
            tooth: ToothSpec::default(),
            stage1: StageSpec { mesh_stiffness_n_per_m: 2e10, ..StageSpec::default() },
            stage2: StageSpec { mesh_stiffness_n_per_m: 1e10, ..StageSpec::default() },
            operating: OperatingSpec::default(),
            material: MaterialSpec::default(),
            supports: SupportsSpec::default(),
            coupling: CouplingSpec::default(),
            shafts: ShaftsSpec::default(),
            bodies: BodiesSpec::default(),
            errors: ErrorsSpec::default(),
            simulation: SimulationSpec::default(),
            contact: ContactSpec::default(),
        }
    }
}

impl Default for TeethSpec {
    fn default() -> Self {
        Self { ring: 160, small_star: 40, large_star: 80, sun: 40 }
    }
}

impl Default for ToothSpec {
    fn default() -> Self {
        Self {
            module_mm: 3.0,
            helix_angle_deg: 12.18,
            addendum_coeff: 1.0,
            dedendum_coeff: 1.25,
            star_tip_clearance_modules: 0.5,
            rack_tip_radius_coeff: None,
        }
    }
}

impl Default for StageSpec {
    fn default() -> Self {
        Self {
            drive_pressure_angle_deg: 30.0,
            coast_pressure_angle_deg: 20.0,
            face_width_mm: 80.0,
            mesh_stiffness_n_per_m: 1e10,
            stiffness_mean: StiffnessMean::Value,
            iso_internal_reading: InternalReading::InfiniteWheel,
            mesh_damping_ns_per_m: 1e6,
            axial_sign: 1,
            extra_error_um: PerStar::All(0.0),
            law: MeshLawSpec::Linear,
            stiffness_model: StiffnessModel::Constant,
            mesh_phase_offset: 0.0,
        }
    }
}

impl Default for OperatingSpec {
    fn default() -> Self {
        Self {
            input_torque_nm: 3e5,
            input_speed_rpm: 17.0,
            load_torque_nm: None,
            speed_ramp_s: None,
            torque_ramp_s: None,
        }
    }
}

impl Default for MaterialSpec {
    fn default() -> Self {
        Self {
            density_kg_per_m3: 7850.0,
            bore_ratio: 0.4,
            rim_thickness_modules: 5.0,
            youngs_modulus_gpa: 206.0,
            poisson_ratio: 0.3,
        }
    }
}

impl Default for SupportSpec {
    fn default() -> Self {
        Self { radial_n_per_m: 1e13, axial_n_per_m: None, damping_ratio: 0.05 }
    }
}

impl Default for SupportsSpec {
    fn default() -> Self {
        let stiff = |k: f64| SupportSpec { radial_n_per_m: k, ..SupportSpec::default() };
        Self { ring: stiff(1e13), small_star: stiff(1e13), large_star: stiff(2e13), sun: stiff(2e13) }
    }
}

impl Default for CouplingSpec {
    fn default() -> Self {
        Self { stiffness_n_per_m: 1e10, damping_ratio: 0.05 }
    }
}

impl Default for ShaftsSpec {
    fn default() -> Self {
        Self {
            output_stiffness_n_per_m: 1e10,
            input_stiffness_n_per_m: 1e10,
            star_stiffness_n_per_m: 1e10,
            damping_ratio: 0.05,
        }
    }
}
