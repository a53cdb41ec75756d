//! Sine and cosine without a libm call on the two arguments the per-sample path meets: a small
//! angle (a Newton step from a grid point, |δ| ≤ π/4) and a phase 2πu of a uniform u ∈ [0, 1).
//!
//! On |a| ≤ π/4 the Taylor series to a¹⁷ (sine) and a¹⁸ (cosine) leaves a remainder below
//! 1.3e-19 relative, far under one ulp, so the result is within a few ulp of the exact value
//! (Horner's rounding). The phase is reduced exactly: u − q/4 with q = round(4u) is exact in
//! binary64 (Sterbenz), so only the product 2π(u − q/4) rounds once before the series.

use std::f64::consts::TAU;

/// (sin a, cos a) for |a| ≤ π/4 by the Taylor series evaluated by Horner in a².
pub fn sin_cos_reduced(a: f64) -> (f64, f64) {
    sin_cos_series(a, (0, 0))
}

/// (sin a, cos a) by the Taylor series without its `skip` highest terms (sine, cosine): valid for
/// |a| up to the bound [`series_skip`] was given.
pub fn sin_cos_series(a: f64, skip: (usize, usize)) -> (f64, f64) {
    let x = a * a;
    let mut s = 1.0;
    for r in &SINE[skip.0..] {
        s = 1.0 - x * r * s;
    }
    let mut c = 1.0;
    for r in &COSINE[skip.1..] {
        c = 1.0 - x * r * c;
    }
    (a * s, c)
}

/// How many of the highest series terms |a| ≤ `bound` (≤ π/4) can drop while the first dropped
/// term stays below 1e-19 relative (sine, cosine).
pub fn series_skip(bound: f64) -> (usize, usize) {
    let x = bound * bound;
    // term j + 1 of the series (relative to the first) is the product of the j + 1 outermost
    // ratios times x^(j+1); once it is negligible, terms 0..=j (j ratios) suffice
    let keep = |ratios: &[f64]| {
        let mut term = 1.0;
        for (j, r) in ratios.iter().rev().enumerate() {
            term *= x * r;
            if term < 1e-19 {
                return ratios.len() - j;
            }
        }
        0
    };
    (keep(&SINE), keep(&COSINE))
}

/// Ratios of successive sine terms, innermost first: 1/((2k)(2k+1)) for k = 8 … 1 (to a¹⁷).
pub const SINE: [f64; 8] =
    [1.0 / 272.0, 1.0 / 210.0, 1.0 / 156.0, 1.0 / 110.0, 1.0 / 72.0, 1.0 / 42.0, 1.0 / 20.0, 1.0 / 6.0];

/// Ratios of successive cosine terms, innermost first: 1/((2k−1)(2k)) for k = 9 … 1 (to a¹⁸).
pub const COSINE: [f64; 9] = [
    1.0 / 306.0,
    1.0 / 240.0,
    1.0 / 182.0,
    1.0 / 132.0,
    1.0 / 90.0,
    1.0 / 56.0,
    1.0 / 30.0,
    1.0 / 12.0,
    1.0 / 2.0,
];

/// (sin 2πu, cos 2πu) for u ∈ [0, 1) (any finite u in fact: the quarter turn is taken mod 4).
pub fn sin_cos_turns(u: f64) -> (f64, f64) {
    // round half up by truncation of a non-negative value (u ≥ 0 here; libm's round is a call)
    let q = if u >= 0.0 { (4.0 * u + 0.5) as i64 as f64 } else { (4.0 * u).round() };
    let (s, c) = sin_cos_reduced(TAU * (u - 0.25 * q));
    match (q as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against libm on a dense set: the series and the exact reduction agree with sin/cos to
    /// 4 ulp of 1 (4.5e-16), the round-off of a dozen Horner steps.
    #[test]
    fn agrees_with_libm() {
        for i in 0..=100_000 {
            let u = i as f64 / 100_000.0 * (1.0 - f64::EPSILON);
            let (s, c) = sin_cos_turns(u);
            let (es, ec) = (TAU * u).sin_cos();
            // libm's own argument 2πu rounds: allow its error, |d(2πu)| ≤ ulp(2π) ≈ 8.9e-16
            assert!((s - es).abs() < 4.5e-16 + 8.9e-16, "u = {u}: sin {s} against {es}");
            assert!((c - ec).abs() < 4.5e-16 + 8.9e-16, "u = {u}: cos {c} against {ec}");
            let a = (u - 0.5) * std::f64::consts::FRAC_PI_2;
            let (s, c) = sin_cos_reduced(a);
            let (es, ec) = a.sin_cos();
            assert!((s - es).abs() < 4.5e-16 && (c - ec).abs() < 4.5e-16, "a = {a}");
        }
    }

    /// Exact values: quarter turns give exactly 0 and ±1, sin² + cos² = 1 to 4 ulp.
    #[test]
    fn quarter_turns_are_exact() {
        assert_eq!(sin_cos_turns(0.0), (0.0, 1.0));
        assert_eq!(sin_cos_turns(0.25), (1.0, -0.0));
        assert_eq!(sin_cos_turns(0.5), (-0.0, -1.0));
        assert_eq!(sin_cos_turns(0.75), (-1.0, 0.0));
        for i in 0..1000 {
            let (s, c) = sin_cos_turns(i as f64 / 997.0);
            assert!((s * s + c * c - 1.0).abs() < 9e-16);
        }
    }
}
