//! The ADAMS STEP function: a cubic blend from h₀ at x₀ to h₁ at x₁ with zero slope at both ends,
//! `h₀ + (h₁ − h₀) Δ² (3 − 2Δ)` with `Δ = (x − x₀)/(x₁ − x₀)` (MODEL.md §7.4).

/// STEP(x, x₀, h₀, x₁, h₁).
pub fn step(x: f64, x0: f64, h0: f64, x1: f64, h1: f64) -> f64 {
    if x <= x0 {
        h0
    } else if x >= x1 {
        h1
    } else {
        let d = (x - x0) / (x1 - x0);
        h0 + (h1 - h0) * d * d * (3.0 - 2.0 * d)
    }
}

/// d STEP / dx: `(h₁ − h₀) 6Δ(1 − Δ)/(x₁ − x₀)` inside the interval, 0 outside.
pub fn step_derivative(x: f64, x0: f64, h0: f64, x1: f64, h1: f64) -> f64 {
    if x <= x0 || x >= x1 {
        0.0
    } else {
        let d = (x - x0) / (x1 - x0);
        (h1 - h0) * 6.0 * d * (1.0 - d) / (x1 - x0)
    }
}
