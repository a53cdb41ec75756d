//! Tolerance values from the standards (MONTECARLO.md §1.2, §1.3), in µm as the standards give
//! them: ISO 1328-1:2013 flank tolerance classes, ISO 1328-1:1995 accuracy grades and the ISO 492
//! radial runout K_ia of radial bearings.
//!
//! Items the spec marks **check** (not yet verified against the standard's own text) carry that
//! status in [`IsoValue::status`], and every report prints it next to the value.

/// One tolerance value with its provenance.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IsoValue {
    /// Symbol, e.g. `F_rT`.
    pub symbol: &'static str,
    /// Value as rounded by the standard's rule [µm].
    pub rounded_um: f64,
    /// Value before rounding [µm].
    pub unrounded_um: f64,
    /// `firm`, or `check: …` with what is unverified, or the standard's informative status.
    pub status: &'static str,
}

/// Flank tolerances of one gear [µm].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FlankTolerances {
    /// Edition, e.g. `ISO 1328-1:2013 class 5`.
    pub edition: String,
    /// Single pitch f_pT (f_pt in 1995).
    pub single_pitch: IsoValue,
    /// Total cumulative pitch F_pT.
    pub cumulative_pitch: IsoValue,
    /// Runout F_rT.
    pub runout: IsoValue,
    /// Profile slope f_HαT.
    pub profile_slope: IsoValue,
    /// Profile form f_fαT.
    pub profile_form: IsoValue,
    /// Total profile F_αT.
    pub profile_total: IsoValue,
    /// Total helix F_βT (reported only: no tilt DOF, M5).
    pub helix_total: IsoValue,
}

/// Geometry a flank tolerance depends on (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearSize {
    /// Reference diameter d = z m_n / cos β [mm].
    pub diameter_mm: f64,
    /// Normal module m_n [mm].
    pub module_mm: f64,
    /// Face width b [mm].
    pub face_width_mm: f64,
    /// Number of teeth z.
    pub teeth: u32,
    /// Reference helix angle β [deg].
    pub helix_deg: f64,
}

const STATUS_RUNOUT_2013: &str = "check: F_rT = 0.9 F_pT (unrounded, then rounded) as in the open 2013 \
implementations; whether the runout annex is normative is unverified";
const STATUS_ROUNDING_2013: &str =
    "check: three-band rounding (1 / 0.5 / 0.1 um) assumed for the 2013 edition";
const STATUS_INFORMATIVE_1995: &str =
    "informative (ISO 1328-1:1995 annex B, not a mandatory inspection item)";
const STATUS_RUNOUT_1995: &str =
    "ISO 1328-2:1997 annex B, applies if agreed between purchaser and manufacturer";

/// The rounding rule of §1.2: above 10 µm to 1 µm, from 5 to 10 µm to 0.5 µm, below 5 µm to
/// 0.1 µm, applied after the step factor.
pub fn round_tolerance_um(x: f64) -> f64 {
    let step = if x > 10.0 {
        1.0
    } else if x >= 5.0 {
        0.5
    } else {
        0.1
    };
    // x/step rounds half away from zero; multiplying by 10 first keeps 0.1 steps exact-ish
    if step == 0.1 {
        (x * 10.0).round() / 10.0
    } else {
        (x / step).round() * step
    }
}

fn value(symbol: &'static str, class5: f64, factor: f64, status: &'static str) -> IsoValue {
    let unrounded_um = class5 * factor;
    IsoValue { symbol, rounded_um: round_tolerance_um(unrounded_um), unrounded_um, status }
}

/// Why a standard's table cannot give a value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct IsoRangeError(pub String);

/// ISO 1328-1:2013 tolerances of flank tolerance class `class` (1..=11) for a gear of `size`.
pub fn iso1328_2013(size: GearSize, class: u8) -> Result<FlankTolerances, IsoRangeError> {
    if !(1..=11).contains(&class) {
        return Err(IsoRangeError(format!("class {class} is outside ISO 1328-1:2013 (1 to 11)")));
    }
    check_range_2013(size)?;
    let (d, m, b) = (size.diameter_mm, size.module_mm, size.face_width_mm);
    let f = std::f64::consts::SQRT_2.powi(i32::from(class) - 5);
    let fpt = 0.001 * d + 0.4 * m + 5.0;
    let fp = 0.002 * d + 0.55 * d.sqrt() + 0.7 * m + 12.0;
    let fha = 0.4 * m + 0.001 * d + 4.0;
    let ffa = 0.55 * m + 5.0;
    let fhb = 0.05 * d.sqrt() + 0.35 * b.sqrt() + 4.0;
    let ffb = 0.07 * d.sqrt() + 0.45 * b.sqrt() + 4.0;
    Ok(FlankTolerances {
        edition: format!("ISO 1328-1:2013 class {class}"),
        single_pitch: value("f_pT", fpt, f, STATUS_ROUNDING_2013),
        cumulative_pitch: value("F_pT", fp, f, STATUS_ROUNDING_2013),
        runout: value("F_rT", 0.9 * fp, f, STATUS_RUNOUT_2013),
        profile_slope: value("f_HaT", fha, f, STATUS_ROUNDING_2013),
        profile_form: value("f_faT", ffa, f, STATUS_ROUNDING_2013),
        profile_total: value("F_aT", fha.hypot(ffa), f, STATUS_ROUNDING_2013),
        helix_total: value("F_bT", fhb.hypot(ffb), f, STATUS_ROUNDING_2013),
    })
}

fn check_range_2013(s: GearSize) -> Result<(), IsoRangeError> {
    let checks = [
        (s.module_mm, 0.5, 70.0, "normal module", "mm"),
        (s.diameter_mm, 5.0, 15_000.0, "reference diameter", "mm"),
        (s.face_width_mm, 4.0, 1_200.0, "face width", "mm"),
        (f64::from(s.teeth), 5.0, 1_000.0, "number of teeth", ""),
        (s.helix_deg, 0.0, 45.0, "helix angle", "deg"),
    ];
    for (v, lo, hi, what, unit) in checks {
        if !(lo..=hi).contains(&v) {
            return Err(IsoRangeError(format!(
                "{what} {v:.4} {unit} is outside the range of ISO 1328-1:2013 ({lo} to {hi} {unit}); give explicit \
                 values in [tolerances.explicit]"
            )));
        }
    }
    Ok(())
}

/// Geometric mean of the interval (lower, upper] of `limits` that holds `x`; a value on a limit
/// belongs to the lower interval (as gfsReboucas/Drivetrain; the spec marks this **check**).
fn interval_mean(x: f64, limits: &[f64], what: &str) -> Result<f64, IsoRangeError> {
    for w in limits.windows(2) {
        if x >= w[0] && x <= w[1] {
            return Ok((w[0] * w[1]).sqrt());
        }
    }
    let (lo, hi) = (limits[0], limits[limits.len() - 1]);
    Err(IsoRangeError(format!(
        "{what} {x:.4} mm is outside the range of ISO 1328-1:1995 ({lo} to {hi} mm); give explicit values"
    )))
}

const D_LIMITS: [f64; 13] =
    [5., 20., 50., 125., 280., 560., 1000., 1600., 2500., 4000., 6000., 8000., 10000.];
const M_LIMITS: [f64; 9] = [0.5, 2., 3.5, 6., 10., 16., 25., 40., 70.];
const B_LIMITS: [f64; 10] = [4., 10., 20., 40., 80., 160., 250., 400., 650., 1000.];

/// ISO 1328-1:1995 tolerances of accuracy grade `grade` (0..=12), from the geometric means of
/// the interval limits of d, m and b.
pub fn iso1328_1995(size: GearSize, grade: u8) -> Result<FlankTolerances, IsoRangeError> {
    if grade > 12 {
        return Err(IsoRangeError(format!("grade {grade} is outside ISO 1328-1:1995 (0 to 12)")));
    }
    let d = interval_mean(size.diameter_mm, &D_LIMITS, "reference diameter")?;
    let m = interval_mean(size.module_mm, &M_LIMITS, "normal module")?;
    let b = interval_mean(size.face_width_mm, &B_LIMITS, "face width")?;
    let f = 2f64.powf(0.5 * (f64::from(grade) - 5.0));
    let fp = 0.3 * m + 1.25 * d.sqrt() + 7.0;
    Ok(FlankTolerances {
        edition: format!("ISO 1328-1:1995 grade {grade}"),
        single_pitch: value("f_pt", 0.3 * (m + 0.4 * d.sqrt()) + 4.0, f, "firm"),
        cumulative_pitch: value("F_p", fp, f, "firm"),
        runout: value("F_r", 0.8 * fp, f, STATUS_RUNOUT_1995),
        profile_slope: value("f_Ha", 2.0 * m.sqrt() + 0.14 * d.sqrt() + 0.5, f, STATUS_INFORMATIVE_1995),
        profile_form: value("f_fa", 2.5 * m.sqrt() + 0.17 * d.sqrt() + 0.5, f, STATUS_INFORMATIVE_1995),
        profile_total: value("F_a", 3.2 * m.sqrt() + 0.22 * d.sqrt() + 0.7, f, "firm"),
        helix_total: value("F_b", 0.1 * d.sqrt() + 0.63 * b.sqrt() + 4.2, f, "firm"),
    })
}

/// ISO 492 tolerance classes of radial bearings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Iso492Class {
    /// Normal tolerance class.
    Normal,
    /// Class 6.
    P6,
    /// Class 5.
    P5,
    /// Class 4 (not carried yet).
    P4,
    /// Class 2 (not carried yet).
    P2,
}

/// K_ia of radial bearings [µm], bore over 18 to 630 mm: (upper bore limit, Normal, P6, P5).
const KIA: [(f64, f64, f64, f64); 10] = [
    (30., 13., 8., 4.),
    (50., 15., 10., 5.),
    (80., 20., 10., 5.),
    (120., 25., 13., 6.),
    (180., 30., 18., 8.),
    (250., 40., 20., 10.),
    (315., 50., 25., 13.),
    (400., 60., 30., 15.),
    (500., 65., 35., 17.),
    (630., 70., 40., 19.),
];

/// Radial runout K_ia of the inner ring of an assembled radial bearing [µm] (ISO 492, bore over
/// 18 up to 630 mm, classes Normal, P6, P5). Returns why not otherwise.
pub fn iso492_kia_um(class: Iso492Class, bore_mm: f64) -> Result<f64, IsoRangeError> {
    let column = match class {
        Iso492Class::Normal => 0,
        Iso492Class::P6 => 1,
        Iso492Class::P5 => 2,
        Iso492Class::P4 | Iso492Class::P2 => {
            return Err(IsoRangeError(format!(
                "ISO 492 class {class:?} is not carried yet (to be transcribed from the standard); give runout_um"
            )))
        }
    };
    if bore_mm > 18.0 {
        let mut lower = 18.0;
        for (upper, n, p6, p5) in KIA {
            if bore_mm > lower && bore_mm <= upper {
                return Ok([n, p6, p5][column]);
            }
            lower = upper;
        }
    }
    Err(IsoRangeError(format!(
        "bore {bore_mm:.1} mm is outside the carried ISO 492 K_ia table (over 18 up to 630 mm); give runout_um"
    )))
}
