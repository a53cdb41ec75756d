//! Fillet-foundation (gear body) compliance of Sainsot, Velex & Duverger 2004 (STIFFNESS.md §3.4):
//!
//! q_f = cos²τ_L / E · [L* (u_f/S_f)² + M* (u_f/S_f) + P* (1 + Q* tan²τ_L)]  [m²/N per unit width],
//!
//! with the fitted X*(h_fi, θ_f) = A/θ_f² + B h_fi² + C h_fi/θ_f + D/θ_f + E h_fi + F, h_fi = r_f/r_int,
//! θ_f the mean root half-angle of the two flanks and S_f = 2 r_f θ_f (S12). The coefficient table
//! is the one in `petrobras/ross` (`_inv_kf`), which reproduces Sainsot's.

/// Rows L*, M*, P*, Q*; columns A…F.
const COEFFICIENTS: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],
];

/// Range of h_fi believed covered by the fit (check, O5).
const H_RANGE: (f64, f64) = (1.4, 7.0);
/// Range of θ_f [rad] believed covered by the fit (check, O5).
const THETA_RANGE: (f64, f64) = (0.01, 0.12);

/// The foundation of one tooth: Sainsot's four factors for its (h_fi, θ_f).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foundation {
    /// Root radius r_f [m].
    pub root_radius_m: f64,
    /// Root arc S_f = 2 r_f θ_f [m].
    pub root_arc_m: f64,
    /// h_fi = r_f / r_int.
    pub h_fi: f64,
    /// θ_f [rad].
    pub theta_f_rad: f64,
    factors: [f64; 4],
}

impl Foundation {
    /// Foundation of a tooth with root radius r_f, bore radius r_int and mean root half-angle θ_f.
    pub fn new(root_radius_m: f64, bore_radius_m: f64, theta_f_rad: f64) -> Self {
        let h = root_radius_m / bore_radius_m;
        let t = theta_f_rad;
        let factors =
            COEFFICIENTS.map(|[a, b, c, d, e, f]| a / (t * t) + b * h * h + c * h / t + d / t + e * h + f);
        Self { root_radius_m, root_arc_m: 2.0 * root_radius_m * t, h_fi: h, theta_f_rad: t, factors }
    }

    /// Compliance per unit width [m²/N] for a load at distance u_f from the root circle along the
    /// tooth axis and load angle τ_L, with Young's modulus E [Pa].
    pub fn compliance(&self, u_f_m: f64, load_angle_rad: f64, youngs_pa: f64) -> f64 {
        let [l, m, p, q] = self.factors;
        let ratio = u_f_m / self.root_arc_m;
        let c = load_angle_rad.cos();
        c * c / youngs_pa * (l * ratio * ratio + m * ratio + p * (1.0 + q * load_angle_rad.tan().powi(2)))
    }

    /// A warning when (h_fi, θ_f) lies outside the range the fit is believed to cover.
    pub fn range_warning(&self, gear: &str) -> Option<String> {
        let outside = |v: f64, (lo, hi): (f64, f64)| v < lo || v > hi;
        (outside(self.h_fi, H_RANGE) || outside(self.theta_f_rad, THETA_RANGE)).then(|| {
            format!(
                "warning: {gear}: Sainsot foundation h_fi = {:.2}, θ_f = {:.3} rad outside the fitted range (about {}–{} and {}–{} rad; check, O5)",
                self.h_fi, self.theta_f_rad, H_RANGE.0, H_RANGE.1, THETA_RANGE.0, THETA_RANGE.1
            )
        })
    }
}
