//! Tooth profiles in the transverse plane (STIFFNESS.md §3.2): the involute of each flank and the
//! rack-generated trochoidal fillet of an external gear (S9); ring teeth are involute to the root
//! circle (S14).
//!
//! Frame of one tooth: origin at the gear centre, y along the tooth axis (through the middle of the
//! tooth at the reference circle), x the distance from the axis towards the flank in question.

use crate::gear::{involute, Flank, Gear};
use std::f64::consts::PI;

/// Points of the involute table of one flank.
const INVOLUTE_POINTS: usize = 3000;
/// Points of the fillet table of one flank.
const FILLET_POINTS: usize = 1500;

/// One flank of one tooth as a table of (y, x) points with y increasing.
#[derive(Debug, Clone)]
pub struct FlankCurve {
    /// Heights along the tooth axis [m], increasing.
    pub y_m: Vec<f64>,
    /// Distance of the flank from the tooth axis at those heights [m].
    pub x_m: Vec<f64>,
}

impl FlankCurve {
    /// x at height y, linear between table points and held constant beyond the ends.
    pub fn x_at(&self, y: f64) -> f64 {
        interp(&self.y_m, &self.x_m, y)
    }
}

/// Linear interpolation in an increasing table, clamped to the end values.
pub fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let i = xs.partition_point(|&v| v <= x).clamp(1, n - 1);
    let (x0, x1) = (xs[i - 1], xs[i]);
    let w = if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.0 };
    ys[i - 1] + w * (ys[i] - ys[i - 1])
}

/// Half-angle ψ of a flank at radius ρ from the tooth axis (MODEL.md §2.4) [rad].
pub fn half_angle(gear: &Gear, flank: Flank, radius_m: f64) -> f64 {
    let rb = gear.base_radius_m(flank);
    let alpha = (rb / radius_m).min(1.0).acos();
    let alpha_t = gear.form.transverse_pressure_angle_rad(flank);
    let half = PI / (2.0 * f64::from(gear.teeth));
    if gear.internal {
        half - involute(alpha_t) + involute(alpha)
    } else {
        half + involute(alpha_t) - involute(alpha)
    }
}

/// Point (x, y) of a flank's involute at radius ρ in the tooth frame [m].
pub fn involute_point(gear: &Gear, flank: Flank, radius_m: f64) -> (f64, f64) {
    let psi = half_angle(gear, flank, radius_m);
    (radius_m * psi.sin(), radius_m * psi.cos())
}

/// Rack data of one flank in the transverse section (S9): pressure angle α_t, dedendum h_f and
/// tip radius ρ_f [m].
#[derive(Debug, Clone, Copy)]
pub struct RackFlank {
    /// Transverse pressure angle α_t [rad].
    pub alpha_rad: f64,
    /// Dedendum h_f = h_f* m_n [m].
    pub dedendum_m: f64,
    /// Tip radius ρ_f = ρ_f* m_n [m].
    pub tip_radius_m: f64,
}

impl RackFlank {
    /// Rack flank of `gear` on `flank` with tip radius coefficient ρ_f*.
    pub fn of(gear: &Gear, flank: Flank, tip_radius_coeff: f64) -> Self {
        Self {
            alpha_rad: gear.form.transverse_pressure_angle_rad(flank),
            dedendum_m: gear.form.dedendum_coeff * gear.form.normal_module_m,
            tip_radius_m: tip_radius_coeff * gear.form.normal_module_m,
        }
    }

    /// Half-space offset a = π m_t/4 − (h_f − ρ_f) tan α − ρ_f / cos α [m].
    fn offset_m(&self, gear: &Gear) -> f64 {
        let mt = gear.form.transverse_module_m();
        PI * mt / 4.0
            - (self.dedendum_m - self.tip_radius_m) * self.alpha_rad.tan()
            - self.tip_radius_m / self.alpha_rad.cos()
    }

    /// Root half-angle θ_f = π/z − a/r at which the fillet meets the root circle [rad].
    pub fn root_half_angle_rad(&self, gear: &Gear) -> f64 {
        PI / f64::from(gear.teeth) - self.offset_m(gear) / gear.pitch_radius_m()
    }

    /// Form radius r_F where fillet and involute meet [m].
    pub fn form_radius_m(&self, gear: &Gear, flank: Flank) -> f64 {
        let (sa, r, rb) = (self.alpha_rad.sin(), gear.pitch_radius_m(), gear.base_radius_m(flank));
        let d = self.dedendum_m - self.tip_radius_m * (1.0 - sa);
        (rb * rb + (r * sa - d / sa).powi(2)).sqrt()
    }

    /// The fillet point generated at rack shift s, in the tooth frame: (x, y) [m].
    fn fillet_point(&self, gear: &Gear, s: f64) -> (f64, f64) {
        let r = gear.pitch_radius_m();
        let a = self.offset_m(gear);
        let yc = -(self.dedendum_m - self.tip_radius_m);
        let (cx, cy) = (s - a, r + yc);
        let (dx, dy) = (cx, cy - r);
        let len = (dx * dx + dy * dy).sqrt();
        let (px, py) = (cx + self.tip_radius_m * dx / len, cy + self.tip_radius_m * dy / len);
        let phi = s / r;
        let (qx, qy) = (px * phi.cos() - py * phi.sin(), px * phi.sin() + py * phi.cos());
        let ccw = (-qx).atan2(qy);
        let theta = PI / f64::from(gear.teeth) - ccw;
        let rho = (qx * qx + qy * qy).sqrt();
        (rho * theta.sin(), rho * theta.cos())
    }

    /// Fillet points (x, y) [m] from the root point (s = a) up to the form point.
    pub fn fillet(&self, gear: &Gear) -> Vec<(f64, f64)> {
        let a = self.offset_m(gear);
        let yc = -(self.dedendum_m - self.tip_radius_m);
        let s1 = yc / self.alpha_rad.tan() + a;
        (0..FILLET_POINTS)
            .map(|i| {
                let w = i as f64 / (FILLET_POINTS - 1) as f64;
                self.fillet_point(gear, a + w * (s1 - a))
            })
            .collect()
    }
}

/// The flank curve of an external gear: fillet from the root circle, then involute to the tip.
pub fn external_flank(gear: &Gear, flank: Flank, rack: &RackFlank) -> FlankCurve {
    let mut pts = rack.fillet(gear);
    let (r_form, r_tip) = (rack.form_radius_m(gear, flank), gear.tip_radius_m());
    pts.extend((1..INVOLUTE_POINTS).map(|i| {
        let rho = r_form + (r_tip - r_form) * i as f64 / (INVOLUTE_POINTS - 1) as f64;
        involute_point(gear, flank, rho)
    }));
    monotone(pts)
}

/// The flank curve of an internal gear: involute from the tip circle out to the root circle (S14).
pub fn internal_flank(gear: &Gear, flank: Flank) -> FlankCurve {
    let (r_tip, r_root) = (gear.tip_radius_m(), gear.root_radius_m());
    let pts = (0..INVOLUTE_POINTS)
        .map(|i| {
            let rho = r_tip + (r_root - r_tip) * i as f64 / (INVOLUTE_POINTS - 1) as f64;
            involute_point(gear, flank, rho)
        })
        .collect();
    monotone(pts)
}

/// Sorts by y and drops points that do not increase y (the table must be a function x(y)).
fn monotone(mut pts: Vec<(f64, f64)>) -> FlankCurve {
    pts.sort_by(|p, q| p.1.total_cmp(&q.1));
    let mut curve = FlankCurve { y_m: Vec::with_capacity(pts.len()), x_m: Vec::with_capacity(pts.len()) };
    for (x, y) in pts {
        if curve.y_m.last().is_none_or(|&last| y > last) {
            curve.y_m.push(y);
            curve.x_m.push(x);
        }
    }
    curve
}

/// Default rack tip radius coefficient ρ_f* (S9): the largest equal value for both flanks that
/// keeps each straight rack flank down to the addendum depth, fits both tip arcs in the rack tip
/// land and does not exceed ISO 53 profile A's 0.38. Angles are the normal pressure angles.
pub fn default_tip_radius_coeff(addendum: f64, dedendum: f64, normal_angles_rad: [f64; 2]) -> f64 {
    max_tip_radius_coeff(addendum, dedendum, normal_angles_rad).min(0.38)
}

/// The largest ρ_f* the S9 inequalities allow (without the 0.38 cap).
pub fn max_tip_radius_coeff(addendum: f64, dedendum: f64, normal_angles_rad: [f64; 2]) -> f64 {
    let clearance = dedendum - addendum;
    let flank_limit =
        normal_angles_rad.iter().map(|a| clearance / (1.0 - a.sin())).fold(f64::INFINITY, f64::min);
    let land = PI / 2.0 - dedendum * normal_angles_rad.iter().map(|a| a.tan()).sum::<f64>();
    let arcs: f64 = normal_angles_rad.iter().map(|a| (PI / 4.0 - a / 2.0).tan()).sum();
    flank_limit.min(land / arcs)
}
