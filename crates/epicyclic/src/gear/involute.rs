//! Involute function and roll lengths.

/// The involute function `inv α = tan α − α` [rad].
pub fn involute(alpha_rad: f64) -> f64 {
    alpha_rad.tan() - alpha_rad
}

/// Length of the tangent from a circle of radius `radius_m` to the base circle `base_radius_m`,
/// `√(r² − r_b²)` [m]; zero inside the base circle.
pub fn involute_roll_length(radius_m: f64, base_radius_m: f64) -> f64 {
    (radius_m * radius_m - base_radius_m * base_radius_m).max(0.0).sqrt()
}
