//! The certified maximum (and minimum) of R_i(θ) = N F_i(θ)/S(θ) over one period (§2.4).
//!
//! F_i and S are trigonometric polynomials with the harmonics of the map. A grid of n_t points
//! finds candidates; every grid point within `h²/8 · B₂` of the best is refined by a bracketed,
//! safeguarded Newton iteration on R', where B₂ bounds |R''| from the coefficient sums. The
//! global extremum lies within h/2 of a candidate, so max(grid, refined) is the extremum to
//! round-off.

/// A trigonometric polynomial view: coefficients [A₀, Re C₁, Im C₁, …] with harmonics `n`.
#[derive(Clone, Copy)]
pub struct Trig<'a> {
    /// Coefficients.
    pub c: &'a [f64],
    /// Harmonic numbers (same order as the coefficient pairs).
    pub n: &'a [f64],
}

impl Trig<'_> {
    /// (f, f', f'') at θ from precomputed (cos n θ, sin n θ).
    fn eval(&self, cs: &[(f64, f64)]) -> (f64, f64, f64) {
        let (mut f, mut d1, mut d2) = (self.c[0], 0.0, 0.0);
        for (h, &(c, s)) in cs.iter().enumerate() {
            let (a, b, n) = (self.c[1 + 2 * h], self.c[2 + 2 * h], self.n[h]);
            let v = a * c - b * s;
            f += v;
            d1 -= n * (a * s + b * c);
            d2 -= n * n * v;
        }
        (f, d1, d2)
    }

    /// 𝒜_p = Σ n^p |C_n| for p = 0, 1, 2, with 𝒜₀ including |A₀|.
    fn sums(&self) -> [f64; 3] {
        let mut a = [self.c[0].abs(), 0.0, 0.0];
        for (h, &n) in self.n.iter().enumerate() {
            let (re, im) = (self.c[1 + 2 * h], self.c[2 + 2 * h]);
            let m = (re * re + im * im).sqrt();
            a[0] += m;
            a[1] += n * m;
            a[2] += n * n * m;
        }
        a
    }
}

/// B₂ ≥ max |R''| of R = N F/S (§2.4), or ∞ when S may vanish.
pub fn curvature_bound(f: Trig, s: Trig, stars: f64) -> f64 {
    let af = f.sums();
    let as_ = s.sums();
    let smin = s.c[0] - (as_[0] - s.c[0].abs());
    if smin <= 0.0 {
        return f64::INFINITY;
    }
    stars / smin
        * (af[2]
            + 2.0 * af[1] * as_[1] / smin
            + af[0] * as_[2] / smin
            + 2.0 * af[0] * as_[1].powi(2) / smin.powi(2))
}

/// Lower bound of the minimum of F over the period from its grid minimum: min F ≥ grid min −
/// h²/8 𝒜₂(F) (the minimiser is within h/2 of a grid point where F' = 0).
pub fn force_min_slack(f: Trig, h: f64) -> f64 {
    h * h / 8.0 * f.sums()[2]
}

/// (R, R', R'') of R = N F/S at θ, scaled by `sign` (±1: maximum or minimum).
fn ratio(f: Trig, s: Trig, stars: f64, theta: f64, sign: f64, cs: &mut [(f64, f64)]) -> (f64, f64, f64) {
    let (sn, c) = theta.sin_cos();
    for (h, &n) in f.n.iter().enumerate() {
        cs[h] = power((c, sn), n as u32);
    }
    let (fv, f1, f2) = f.eval(cs);
    let (sv, s1, s2) = s.eval(cs);
    let num = f1 * sv - fv * s1;
    let r = stars * fv / sv;
    let r1 = stars * num / (sv * sv);
    let r2 = stars * ((f2 * sv - fv * s2) / (sv * sv) - 2.0 * s1 * num / (sv * sv * sv));
    (sign * r, sign * r1, sign * r2)
}

/// z^n of a unit complex number by binary exponentiation: one sincos per evaluation instead of
/// one per harmonic; the round-off is a few ulp times log₂ n.
fn power(z: (f64, f64), mut n: u32) -> (f64, f64) {
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let (mut acc, mut base) = ((1.0, 0.0), z);
    while n > 0 {
        if n & 1 == 1 {
            acc = mul(acc, base);
        }
        n >>= 1;
        if n > 0 {
            base = mul(base, base);
        }
    }
    acc
}

/// Stop when the Newton step is below this [rad]: R'(θ*) = 0, so the value is then converged to
/// |R''| · 1e-16 / 2, far below round-off of R itself.
const STEP_TOLERANCE_RAD: f64 = 1e-8;

/// Refines a candidate grid point θ_g by safeguarded Newton on R' in [θ_g − h, θ_g + h];
/// returns the best (sign · R, θ) met.
pub fn refine(
    f: Trig,
    s: Trig,
    stars: f64,
    theta_g: f64,
    h: f64,
    sign: f64,
    cs: &mut [(f64, f64)],
) -> (f64, f64) {
    let (mut lo, mut hi) = (theta_g - h, theta_g + h);
    let mut theta = theta_g;
    let mut best = (f64::NEG_INFINITY, theta);
    for _ in 0..12 {
        let (r, r1, r2) = ratio(f, s, stars, theta, sign, cs);
        if r > best.0 {
            best = (r, theta);
        }
        if r1 > 0.0 {
            lo = theta;
        } else {
            hi = theta;
        }
        let newton = theta - r1 / r2;
        let next = if r2 < 0.0 && newton >= lo && newton <= hi { newton } else { 0.5 * (lo + hi) };
        let step = next - theta;
        theta = next;
        if step.abs() <= STEP_TOLERANCE_RAD {
            break;
        }
    }
    let (r, _, _) = ratio(f, s, stars, theta, sign, cs);
    if r > best.0 {
        best = (r, theta);
    }
    best
}
