//! The certified maximum (and minimum) of R_i(θ) = N F_i(θ)/S(θ) over one period (§2.4).
//!
//! F_i and S are trigonometric polynomials with the harmonics of the map. A grid of n_t points
//! finds candidates. B₂ bounds |R''| from the coefficient sums, so on a grid interval
//! [θ_l, θ_l+1] R stays below the linear interpolant of its end values plus B₂/2 (θ−θ_l)(θ_l+1−θ)
//! (the interpolation remainder). Every interval whose bound can exceed the best refined value
//! is refined by a bracketed, safeguarded Newton iteration on R' from its better end; the global
//! extremum lies in one of them, so max(grid, refined) is the extremum to round-off. The
//! interval bound is never weaker than the band `h²/8 · B₂` of the spec (its largest value over
//! the interval is max(end values) + B₂h²/8 at most) and usually leaves the grid maximiser's own
//! refinement as the only one.
//!
//! A refinement works on the local expansion about its grid point θ_g: with the tabulated
//! e^{i n θ_g}, F(θ_g + δ) = A₀ + Σ_n Re(C'_n e^{i n δ}) with C'_n = C_n e^{i n θ_g}, and e^{iδ}
//! for |δ| ≤ h comes from a short series, so no trigonometric call is made per iteration.

use super::trig::{series_skip, sin_cos_series};

/// A trigonometric polynomial view: coefficients [A₀, Re C₁, Im C₁, …] with harmonics `n`.
#[derive(Clone, Copy)]
pub struct Trig<'a> {
    /// Coefficients.
    pub c: &'a [f64],
    /// Harmonic numbers (same order as the coefficient pairs).
    pub n: &'a [f64],
}

impl Trig<'_> {
    /// 𝒜_p = Σ n^p |C_n| for p = 0, 1, 2, with 𝒜₀ including |A₀|.
    pub fn sums(&self) -> [f64; 3] {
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

/// B₂ ≥ max |R''| of R = N F/S (§2.4) from the sums 𝒜_p of F and of S, or ∞ when S may vanish.
pub fn curvature_bound(af: [f64; 3], s0: f64, as_: [f64; 3], stars: f64) -> f64 {
    let smin = s0 - (as_[0] - s0.abs());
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
pub fn force_min_slack(a2: f64, h: f64) -> f64 {
    h * h / 8.0 * a2
}

/// Largest value over t ∈ [0, t_max] (t_max ≤ 1) of the bound a + (b − a) t + c t (1 − t) of a
/// function with end values a (t = 0) and b (t = 1) on an interval where c = |f''|max h²/2: the
/// linear interpolant plus the interpolation remainder.
pub fn interval_bound(a: f64, b: f64, c: f64, t_max: f64) -> f64 {
    let at = |t: f64| a + (b - a) * t + c * t * (1.0 - t);
    let t = if c > 0.0 { (0.5 + (b - a) / (2.0 * c)).clamp(0.0, t_max) } else { 0.0 };
    at(t).max(at(t_max)).max(a)
}

/// Start of the refinement from the grid values a, b, c at θ_g − h, θ_g, θ_g + h: the vertex of
/// their parabola when it opens downwards, kept in the cell [−h/2, h/2] (0 otherwise).
pub fn parabola_vertex(a: f64, b: f64, c: f64, h: f64) -> f64 {
    let curv = a - 2.0 * b + c;
    if curv < 0.0 {
        (h * (a - c) / (2.0 * curv)).clamp(-0.5 * h, 0.5 * h)
    } else {
        0.0
    }
}

/// Stop when the Newton step is below this [rad]: R'(θ*) = 0, so the value is then converged to
/// |R''| · 1e-16 / 2, far below round-off of R itself.
const STEP_TOLERANCE_RAD: f64 = 1e-8;

/// One harmonic of the local expansion.
#[derive(Clone, Copy)]
struct Term {
    /// Harmonic number n.
    n: f64,
    /// n as bits: e^{inδ} is the product of the squares z^(2^b) of its set bits.
    bits: u32,
    /// C'_n of F (re, im).
    f: (f64, f64),
    /// C'_n of S (re, im).
    s: (f64, f64),
}

/// Reusable state of the local refinements of one map (harmonics, grid tables, scratch).
pub struct Refiner {
    terms: Vec<Term>,
    /// Number of repeated squares of e^{iδ} the largest harmonic needs.
    squares: usize,
    /// (cos n θ_l, sin n θ_l) per grid point and harmonic, point-major.
    table: Vec<(f64, f64)>,
    /// A₀ of F and of S.
    f0: f64,
    s0: f64,
    /// Highest series terms of the sine and cosine that |δ| ≤ h does not need.
    skip: (usize, usize),
    /// z^(2^b) for b = 0..squares.
    pow2: [(f64, f64); 32],
}

fn mul(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

impl Refiner {
    /// State for the harmonics `n` on a grid of `nt` points with the exact tables
    /// cos/sin(2π (n l mod n_t)/n_t) of the grid.
    pub fn new(harmonics: &[u32], nt: usize) -> Self {
        let mut table = Vec::with_capacity(harmonics.len() * nt);
        for l in 0..nt {
            for &n in harmonics {
                let (s, c) = (std::f64::consts::TAU * ((n as usize * l) % nt) as f64 / nt as f64).sin_cos();
                table.push((c, s));
            }
        }
        let top = harmonics.iter().copied().max().unwrap_or(0);
        Self {
            terms: harmonics
                .iter()
                .map(|&n| Term { n: f64::from(n), bits: n, f: (0.0, 0.0), s: (0.0, 0.0) })
                .collect(),
            squares: (u32::BITS - top.leading_zeros()) as usize,
            table,
            f0: 0.0,
            s0: 0.0,
            skip: series_skip(std::f64::consts::TAU / nt as f64),
            pow2: [(0.0, 0.0); 32],
        }
    }

    /// (cos n θ_l, sin n θ_l) of harmonic slot `h` at grid point `l`.
    pub fn table(&self, h: usize, l: usize) -> (f64, f64) {
        self.table[l * self.terms.len() + h]
    }

    /// Expands F (coefficients `fc`) and S (`sc`) about grid point `l`.
    pub fn expand(&mut self, fc: &[f64], sc: &[f64], l: usize) {
        self.f0 = fc[0];
        self.s0 = sc[0];
        let k = self.terms.len();
        let table = &self.table[l * k..(l + 1) * k];
        let pairs = fc[1..].chunks_exact(2).zip(sc[1..].chunks_exact(2));
        for ((t, &e), (f, s)) in self.terms.iter_mut().zip(table).zip(pairs) {
            t.f = mul((f[0], f[1]), e);
            t.s = mul((s[0], s[1]), e);
        }
    }

    /// (R, R', R'') at θ_g + δ of the current expansion, scaled by `sign`: e^{inδ} from e^{iδ}
    /// by repeated squaring, then u = F/S, u' = (F' − u S')/S, u'' = (F'' − 2u'S' − u S'')/S
    /// (the derivatives of F = u S) and R = N u.
    fn ratio(&mut self, stars: f64, delta: f64, sign: f64) -> (f64, f64, f64) {
        let (sn, cs) = sin_cos_series(delta, self.skip);
        let mut z = (cs, sn);
        for p in self.pow2.iter_mut().take(self.squares) {
            *p = z;
            z = mul(z, z);
        }
        let (mut fv, mut f1, mut f2) = (self.f0, 0.0, 0.0);
        let (mut sv, mut s1, mut s2) = (self.s0, 0.0, 0.0);
        for t in &self.terms {
            let w = if t.bits.is_power_of_two() {
                self.pow2[t.bits.trailing_zeros() as usize & 31]
            } else {
                power(&self.pow2, t.bits)
            };
            let (fr, fi) = mul(t.f, w);
            let (sr, si) = mul(t.s, w);
            fv += fr;
            f1 -= t.n * fi;
            f2 -= t.n * t.n * fr;
            sv += sr;
            s1 -= t.n * si;
            s2 -= t.n * t.n * sr;
        }
        let inv = 1.0 / sv;
        let u = fv * inv;
        let u1 = (f1 - u * s1) * inv;
        let u2 = (f2 - 2.0 * u1 * s1 - u * s2) * inv;
        let k = sign * stars;
        (k * u, k * u1, k * u2)
    }

    /// Refines the current expansion by safeguarded Newton on R' in [−h, h] from δ₀; returns the
    /// best (sign · R, δ) evaluated. A Newton step whose predicted gain |R' · step|/2 is below
    /// ε|R|/2 ends the iteration (the value is then converged to round-off); a bisection ends
    /// when its step is below [`STEP_TOLERANCE_RAD`], with one last evaluation.
    pub fn refine(&mut self, stars: f64, delta0: f64, h: f64, sign: f64) -> (f64, f64) {
        let (mut lo, mut hi) = (-h, h);
        let mut delta = delta0;
        let mut best = (f64::NEG_INFINITY, delta);
        for _ in 0..12 {
            let (r, r1, r2) = self.ratio(stars, delta, sign);
            if r > best.0 {
                best = (r, delta);
            }
            if r1 > 0.0 {
                lo = delta;
            } else {
                hi = delta;
            }
            let newton = delta - r1 / r2;
            if r2 < 0.0 && newton >= lo && newton <= hi {
                if (r1 * (newton - delta)).abs() <= f64::EPSILON * r.abs() {
                    return best;
                }
                delta = newton;
            } else {
                let next = 0.5 * (lo + hi);
                let step = next - delta;
                delta = next;
                if step.abs() <= STEP_TOLERANCE_RAD {
                    break;
                }
            }
        }
        let (r, _, _) = self.ratio(stars, delta, sign);
        if r > best.0 {
            best = (r, delta);
        }
        best
    }
}

/// z^n from the squares z^(2^b) of the set bits of n.
fn power(pow2: &[(f64, f64); 32], mut bits: u32) -> (f64, f64) {
    let mut acc = (1.0, 0.0);
    while bits != 0 {
        acc = mul(acc, pow2[bits.trailing_zeros() as usize & 31]);
        bits &= bits - 1;
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interval bound is a bound: for f = cos(n t + φ) (|f''| ≤ n²) sampled at the ends of
    /// intervals of width h, no point of the interval (dense check) exceeds it, and it is never
    /// above max(a, b) + c/4 (the spec's band).
    #[test]
    fn interval_bound_bounds_a_trigonometric_function() {
        for n in [1.0, 4.0, 8.0] {
            for k in 0..200 {
                let (h, phi, t0) = (0.098, 0.37 * k as f64, 0.011 * k as f64);
                let f = |t: f64| (n * t + phi).cos();
                let c = n * n * h * h / 2.0;
                let (a, b) = (f(t0), f(t0 + h));
                let whole = interval_bound(a, b, c, 1.0);
                let half = interval_bound(a, b, c, 0.5);
                assert!(whole <= a.max(b) + c / 4.0 + 1e-15);
                for j in 0..=100 {
                    let t = j as f64 / 100.0;
                    assert!(f(t0 + t * h) <= whole + 1e-15, "n {n} k {k} t {t}");
                    if t <= 0.5 {
                        assert!(f(t0 + t * h) <= half + 1e-15, "half: n {n} k {k} t {t}");
                    }
                }
            }
        }
    }

    /// The parabola through three samples of a parabola has its exact vertex; a convex triple
    /// gives no start (0), and the start stays in the cell.
    #[test]
    fn parabola_vertex_of_a_parabola() {
        let h = 0.1;
        let p = |x: f64| 2.0 - 3.0 * (x - 0.03) * (x - 0.03);
        let v = parabola_vertex(p(-h), p(0.0), p(h), h);
        assert!((v - 0.03).abs() < 1e-15, "{v}");
        assert_eq!(parabola_vertex(1.0, 0.0, 1.0, h), 0.0);
        assert!(parabola_vertex(0.0, 1.0, 1.0 - 1e-9, h) <= 0.5 * h);
    }
}
