//! Tooth-axis sections and the seven cumulative section integrals (STIFFNESS.md §3.2, §3.4).
//!
//! At height y the section of a tooth runs from −x_O(y) to x_L(y) (L the loaded flank, O the other):
//! h = x_L + x_O, A = h, I = h³/12 per unit width, centroid offset e = (x_L − x_O)/2. The beam
//! coordinate η runs from the root section (S11) to the tip. Every energy integral of a contact
//! point at η_P is a combination of ∫I⁻¹, ∫ηI⁻¹, ∫η²I⁻¹, ∫eI⁻¹, ∫ηeI⁻¹, ∫e²I⁻¹ and ∫A⁻¹ from 0
//! to η_P, tabulated once by the trapezoid rule.

use super::profile::FlankCurve;

/// Grid points of the section tables.
const SECTION_POINTS: usize = 12_001;

/// The seven integrals at one η [SI: m⁻³, m⁻², m⁻¹, m⁻², m⁻¹, m⁻¹, dimensionless].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SectionIntegrals {
    /// ∫ 1/I dη.
    pub i0: f64,
    /// ∫ η/I dη.
    pub i1: f64,
    /// ∫ η²/I dη.
    pub i2: f64,
    /// ∫ e/I dη.
    pub ie: f64,
    /// ∫ η e/I dη.
    pub ie1: f64,
    /// ∫ e²/I dη.
    pub iee: f64,
    /// ∫ 1/A dη.
    pub a0: f64,
}

impl SectionIntegrals {
    fn integrands(eta: f64, h: f64, e: f64) -> Self {
        let inv_i = 12.0 / (h * h * h);
        Self {
            i0: inv_i,
            i1: eta * inv_i,
            i2: eta * eta * inv_i,
            ie: e * inv_i,
            ie1: eta * e * inv_i,
            iee: e * e * inv_i,
            a0: 1.0 / h,
        }
    }

    fn lerp(a: &Self, b: &Self, w: f64) -> Self {
        let l = |p: f64, q: f64| p + w * (q - p);
        Self {
            i0: l(a.i0, b.i0),
            i1: l(a.i1, b.i1),
            i2: l(a.i2, b.i2),
            ie: l(a.ie, b.ie),
            ie1: l(a.ie1, b.ie1),
            iee: l(a.iee, b.iee),
            a0: l(a.a0, b.a0),
        }
    }

    fn add_trapezoid(&self, a: &Self, b: &Self, d: f64) -> Self {
        let t = |acc: f64, p: f64, q: f64| acc + 0.5 * d * (p + q);
        Self {
            i0: t(self.i0, a.i0, b.i0),
            i1: t(self.i1, a.i1, b.i1),
            i2: t(self.i2, a.i2, b.i2),
            ie: t(self.ie, a.ie, b.ie),
            ie1: t(self.ie1, a.ie1, b.ie1),
            iee: t(self.iee, a.iee, b.iee),
            a0: t(self.a0, a.a0, b.a0),
        }
    }
}

/// Cumulative section integrals of one tooth loaded on one flank.
#[derive(Debug, Clone)]
pub struct ToothSections {
    /// Height y₀ of the root section (η = 0) [m].
    pub root_y_m: f64,
    /// +1 when η = y − y₀ (external tooth), −1 when η = y₀ − y (internal tooth).
    pub direction: f64,
    step_m: f64,
    cumulative: Vec<SectionIntegrals>,
}

impl ToothSections {
    /// Tabulates the integrals from the root section y₀ to the far end y_end along the tooth axis,
    /// for loaded flank `loaded` and other flank `other`.
    pub fn new(loaded: &FlankCurve, other: &FlankCurve, root_y_m: f64, end_y_m: f64) -> Self {
        let direction = if end_y_m >= root_y_m { 1.0 } else { -1.0 };
        let length = (end_y_m - root_y_m).abs();
        let step_m = length / (SECTION_POINTS - 1) as f64;
        let mut cumulative = Vec::with_capacity(SECTION_POINTS);
        let mut acc = SectionIntegrals::default();
        let mut prev: Option<SectionIntegrals> = None;
        for i in 0..SECTION_POINTS {
            let eta = i as f64 * step_m;
            let y = root_y_m + direction * eta;
            let (xl, xo) = (loaded.x_at(y), other.x_at(y));
            let e = 0.5 * (xl - xo);
            let f = SectionIntegrals::integrands(eta, xl + xo, e);
            if let Some(p) = prev {
                acc = acc.add_trapezoid(&p, &f, step_m);
            }
            cumulative.push(acc);
            prev = Some(f);
        }
        Self { root_y_m, direction, step_m, cumulative }
    }

    /// Beam coordinate η of a point at height y [m].
    pub fn eta_of(&self, y_m: f64) -> f64 {
        self.direction * (y_m - self.root_y_m)
    }

    /// The integrals from 0 to η [m], linear between grid points (η is clamped to the table).
    pub fn at(&self, eta_m: f64) -> SectionIntegrals {
        let n = self.cumulative.len();
        let u = (eta_m / self.step_m).clamp(0.0, (n - 1) as f64);
        let i = (u.floor() as usize).min(n - 2);
        SectionIntegrals::lerp(&self.cumulative[i], &self.cumulative[i + 1], u - i as f64)
    }
}
