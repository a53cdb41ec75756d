//! ISO 6336-1 Method B mesh stiffness (STIFFNESS.md §2): the chain
//! q′ → c′_th → c′ → c_γα, c_γβ for one flank of one gear pair.
//!
//! * q′ = C₁ + C₂/z_n1 + C₃/z_n2 + C₄x₁ + C₅x₁/z_n1 + C₆x₂ + C₇x₂/z_n2 + C₈x₁² + C₉x₂² [mm·µm/N],
//!   the minimum flexibility of a tooth pair, with the virtual tooth numbers
//!   z_n = z / (cos²β_b cos β).
//! * c′_th = 1/q′, c′ = c′_th C_M C_R C_B cos β (E/E_st) (load factor) [N/(mm·µm)], the single
//!   stiffness normal to the helix per unit face width.
//! * c_γα = c′ (0.75 ε_α + 0.25), c_γβ = 0.85 c_γα, and the mesh stiffness k̄ = c_γα b (S2:
//!   used directly as the normal stiffness), with 1 N/(mm·µm) = 1e9 N/m².
//!
//! Internal gears (S3) take z_n2 = ∞ by default; asymmetric teeth (S4) use the loaded flank's
//! rack angle in C_B, its β_b in z_n and its ε_α. Every value the specification marks as recalled
//! from memory or **check** that affects a result is listed in [`IsoBreakdown::notes`].

/// The coefficients C₁…C₉ of q′ (ISO 6336-1 Method B, confirmed in STIFFNESS.md §2.5).
const C: [f64; 9] = [0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182];
/// Theory-to-measurement correction C_M (solid disc gears).
const C_M: f64 = 0.8;
/// Reference Young's modulus of steel E_st [Pa].
const E_STEEL_PA: f64 = 206e9;
/// Line load below which the load correction applies [N/mm] (**check**).
const LOAD_THRESHOLD_N_PER_MM: f64 = 100.0;
/// 1 N/(mm·µm) in N/m².
pub const N_PER_MM_UM: f64 = 1e9;

/// How the ring's virtual tooth number enters q′ (STIFFNESS.md §2.3, S3, open point O1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum InternalReading {
    /// z_n2 = ∞: the C₃ and C₇ terms vanish (this specification's reading).
    #[default]
    InfiniteWheel,
    /// z_n2 < 0 (the `gfsReboucas/Drivetrain` reading), about 3 % stiffer on the default train.
    NegativeTeeth,
}

/// Everything Method B needs for one flank of one pair. Gear 1 is the pinion (fewer teeth), gear 2
/// the wheel; for an internal pair the wheel is the ring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsoInput {
    /// Pinion tooth number z₁.
    pub pinion_teeth: u32,
    /// Wheel tooth number z₂ (the ring for an internal pair).
    pub wheel_teeth: u32,
    /// True when the wheel is an internal gear.
    pub internal: bool,
    /// Reading of z_n2 for an internal pair.
    pub internal_reading: InternalReading,
    /// Reference helix angle β [rad].
    pub helix_angle_rad: f64,
    /// Base helix angle β_b of the loaded flank [rad].
    pub base_helix_angle_rad: f64,
    /// Normal rack pressure angle α_Pn of the loaded flank, pinion and wheel [rad].
    pub rack_pressure_angle_rad: [f64; 2],
    /// Rack dedendum h_fP/m_n of pinion and wheel.
    pub rack_dedendum_coeff: [f64; 2],
    /// Profile shift coefficients x₁, x₂.
    pub profile_shift: [f64; 2],
    /// Face width b [m].
    pub face_width_m: f64,
    /// Transverse contact ratio ε_α of the loaded flank.
    pub transverse_contact_ratio: f64,
    /// Young's moduli E₁, E₂ [Pa].
    pub youngs_modulus_pa: [f64; 2],
    /// Line load F_t K_A / b [N/mm] for the load correction; `None` skips it.
    pub line_load_n_per_mm: Option<f64>,
}

/// Every factor of the chain, in the standard's units (N/(mm·µm) for stiffness per unit width).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IsoBreakdown {
    /// Virtual tooth number of the pinion z_n1.
    pub z_n1: f64,
    /// Virtual tooth number of the wheel z_n2 (`None` = ∞, internal gear).
    pub z_n2: Option<f64>,
    /// Minimum tooth-pair flexibility q′ [mm·µm/N].
    pub q_prime_mm_um_per_n: f64,
    /// Theoretical single stiffness c′_th [N/(mm·µm)].
    pub c_prime_th_n_per_mm_um: f64,
    /// Theory-to-measurement factor C_M.
    pub c_m: f64,
    /// Gear blank factor C_R (1: solid discs or full-width annuli, S5).
    pub c_r: f64,
    /// Basic rack factor C_B (mean of the two gears).
    pub c_b: f64,
    /// cos β.
    pub cos_beta: f64,
    /// Material factor E/E_st with E = 2E₁E₂/(E₁+E₂).
    pub material_factor: f64,
    /// Load correction factor [(F_t K_A/b)/100]^0.25 below 100 N/mm, else 1.
    pub load_factor: f64,
    /// Line load used for the load correction [N/mm] (`None`: not evaluated).
    pub line_load_n_per_mm: Option<f64>,
    /// Single stiffness c′ [N/(mm·µm)].
    pub c_prime_n_per_mm_um: f64,
    /// Transverse contact ratio ε_α.
    pub transverse_contact_ratio: f64,
    /// Mean mesh stiffness per unit face width c_γα [N/(mm·µm)].
    pub c_gamma_alpha_n_per_mm_um: f64,
    /// c_γβ = 0.85 c_γα [N/(mm·µm)].
    pub c_gamma_beta_n_per_mm_um: f64,
    /// Mesh stiffness k̄ = c_γα b [N/m].
    pub k_n_per_m: f64,
    /// Assumptions and values marked **check** that this result depends on, and range warnings.
    pub notes: Vec<String>,
}

/// Basic rack factor of one gear, C_B = [1 + 0.5 (1.2 − h_fP/m_n)] [1 − 0.02 (20° − α_Pn)].
pub fn basic_rack_factor(rack_dedendum_coeff: f64, rack_pressure_angle_rad: f64) -> f64 {
    (1.0 + 0.5 * (1.2 - rack_dedendum_coeff)) * (1.0 - 0.02 * (20.0 - rack_pressure_angle_rad.to_degrees()))
}

/// Virtual tooth number z_n = z / (cos²β_b cos β).
pub fn virtual_teeth(teeth: f64, helix_angle_rad: f64, base_helix_angle_rad: f64) -> f64 {
    teeth / (base_helix_angle_rad.cos().powi(2) * helix_angle_rad.cos())
}

/// Minimum tooth-pair flexibility q′ [mm·µm/N]; `z_n2 = None` is an infinite wheel.
pub fn q_prime(z_n1: f64, z_n2: Option<f64>, x: [f64; 2]) -> f64 {
    let inv2 = z_n2.map_or(0.0, |z| 1.0 / z);
    C[0] + C[1] / z_n1
        + C[2] * inv2
        + C[3] * x[0]
        + C[4] * x[0] / z_n1
        + C[5] * x[1]
        + C[6] * x[1] * inv2
        + C[7] * x[0] * x[0]
        + C[8] * x[1] * x[1]
}

/// Runs the Method B chain for one flank.
pub fn method_b(input: &IsoInput) -> IsoBreakdown {
    let mut notes = vec![
        "S2: c_γα·b is used as the normal mesh stiffness (the transverse reading would be 1/cos²β_b higher; check, O2)"
            .to_string(),
    ];
    let zn = |z: u32| virtual_teeth(f64::from(z), input.helix_angle_rad, input.base_helix_angle_rad);
    let z_n1 = zn(input.pinion_teeth);
    let z_n2 = match (input.internal, input.internal_reading) {
        (false, _) => Some(zn(input.wheel_teeth)),
        (true, InternalReading::InfiniteWheel) => {
            notes
                .push("S3: internal gear read as z_n2 = ∞ (to check against ISO 6336-1 clause 9, O1)".into());
            None
        }
        (true, InternalReading::NegativeTeeth) => {
            notes.push("S3 variant: internal gear read as z_n2 < 0 (Drivetrain's reading; check, O1)".into());
            Some(-zn(input.wheel_teeth))
        }
    };
    let q = q_prime(z_n1, z_n2, input.profile_shift);
    let c_th = 1.0 / q;
    let cb = |i: usize| basic_rack_factor(input.rack_dedendum_coeff[i], input.rack_pressure_angle_rad[i]);
    let c_b = 0.5 * (cb(0) + cb(1));
    if input.rack_pressure_angle_rad.iter().any(|a| !(15.0..=25.0).contains(&a.to_degrees())) {
        notes.push(format!(
            "warning: rack pressure angle {:.1}° outside about 15–25°: C_B's pressure-angle term is extrapolated (S4; treat ±10 %)",
            input.rack_pressure_angle_rad[0].to_degrees()
        ));
    }
    let [e1, e2] = input.youngs_modulus_pa;
    let material_factor = 2.0 * e1 * e2 / (e1 + e2) / E_STEEL_PA;
    let load_factor = match input.line_load_n_per_mm {
        Some(w) if w < LOAD_THRESHOLD_N_PER_MM => {
            notes.push(format!(
                "load correction applied: line load {w:.1} N/mm < 100 N/mm, factor (w/100)^0.25 (threshold and exponent to check, O1)"
            ));
            (w / LOAD_THRESHOLD_N_PER_MM).powf(0.25)
        }
        _ => 1.0,
    };
    let cos_beta = input.helix_angle_rad.cos();
    let c_prime = c_th * C_M * c_b * cos_beta * material_factor * load_factor;
    let eps = input.transverse_contact_ratio;
    if eps < 1.2 {
        notes.push(format!(
            "warning: ε_α = {eps:.3} < 1.2: the standard allows c_γα up to 10 % lower; no reduction applied (check, O1)"
        ));
    }
    let c_ga = c_prime * (0.75 * eps + 0.25);
    IsoBreakdown {
        z_n1,
        z_n2,
        q_prime_mm_um_per_n: q,
        c_prime_th_n_per_mm_um: c_th,
        c_m: C_M,
        c_r: 1.0,
        c_b,
        cos_beta,
        material_factor,
        load_factor,
        line_load_n_per_mm: input.line_load_n_per_mm,
        c_prime_n_per_mm_um: c_prime,
        transverse_contact_ratio: eps,
        c_gamma_alpha_n_per_mm_um: c_ga,
        c_gamma_beta_n_per_mm_um: 0.85 * c_ga,
        k_n_per_m: c_ga * N_PER_MM_UM * input.face_width_m,
        notes,
    }
}

impl IsoInput {
    /// The Method B input for one flank of a gear pair without profile shift (MODEL A1): the
    /// pinion is the gear with fewer teeth (the external gear of an internal pair), the rack is the
    /// pair's own (h_fP = h_f* m_n, α_Pn the flank's normal pressure angle).
    pub fn for_pair(
        pair: &super::potential_energy::GearPair,
        flank: crate::gear::Flank,
        reading: InternalReading,
        line_load_n_per_mm: Option<f64>,
    ) -> Self {
        let mesh = &pair.mesh;
        let internal = mesh.kind == crate::gear::MeshKind::Internal;
        let (z_o, z_i) = (mesh.outer.teeth, mesh.inner.teeth);
        let (pinion, wheel) = if internal || z_i <= z_o { (z_i, z_o) } else { (z_o, z_i) };
        let form = mesh.inner.form;
        let fm = mesh.flank(flank);
        let alpha = form.normal_pressure_angle_rad(flank);
        let e = pair.material.youngs_modulus_pa;
        Self {
            pinion_teeth: pinion,
            wheel_teeth: wheel,
            internal,
            internal_reading: reading,
            helix_angle_rad: form.helix_angle_rad,
            base_helix_angle_rad: fm.base_helix_angle_rad,
            rack_pressure_angle_rad: [alpha, alpha],
            rack_dedendum_coeff: [form.dedendum_coeff, form.dedendum_coeff],
            profile_shift: [0.0, 0.0],
            face_width_m: mesh.face_width_m,
            transverse_contact_ratio: fm.transverse_contact_ratio,
            youngs_modulus_pa: [e, e],
            line_load_n_per_mm,
        }
    }
}
