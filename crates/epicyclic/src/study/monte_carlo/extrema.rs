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

#[cfg(doc)]
use super::trig::sin_cos_series;
use super::trig::{series_skip, COSINE, SINE};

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
    #[inline(always)]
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
#[inline(always)]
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
#[inline(always)]
pub fn force_min_slack(a2: f64, h: f64) -> f64 {
    h * h / 8.0 * a2
}

/// Largest value over t ∈ [0, t_max] (t_max ≤ 1) of the bound a + (b − a) t + c t (1 − t) of a
/// function with end values a (t = 0) and b (t = 1) on an interval where c = |f''|max h²/2: the
/// linear interpolant plus the interpolation remainder.
#[inline(always)]
pub fn interval_bound(a: f64, b: f64, c: f64, t_max: f64) -> f64 {
    let at = |t: f64| a + (b - a) * t + c * t * (1.0 - t);
    let t = if c > 0.0 { (0.5 + (b - a) / (2.0 * c)).clamp(0.0, t_max) } else { 0.0 };
    at(t).max(at(t_max)).max(a)
}

/// Start of the refinement from the grid values a, b, c at θ_g − h, θ_g, θ_g + h: the vertex of
/// their parabola when it opens downwards, kept in the cell [−h/2, h/2] (0 otherwise).
#[inline(always)]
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

/// Refinements run side by side in lanes of this many (the arithmetic of every lane is the
/// scalar sequence of operations, so a lane's result does not depend on its neighbours; the
/// lanes let the processor overlap the long dependency chains of independent refinements and
/// the compiler use vector instructions).
pub const LANES: usize = 4;

type V = [f64; LANES];

/// Complex numbers, one per lane.
#[derive(Clone, Copy)]
struct Cv {
    re: V,
    im: V,
}

const ZERO: Cv = Cv { re: [0.0; LANES], im: [0.0; LANES] };

impl Cv {
    /// Lane-wise product, each lane (a.re b.re − a.im b.im, a.re b.im + a.im b.re).
    #[inline(always)]
    fn mul(&self, b: &Cv) -> Cv {
        let mut out = ZERO;
        for j in 0..LANES {
            out.re[j] = self.re[j] * b.re[j] - self.im[j] * b.im[j];
            out.im[j] = self.re[j] * b.im[j] + self.im[j] * b.re[j];
        }
        out
    }
}

/// One refinement: the local expansion of R = N F/S about grid point `l`, Newton from `delta0`.
#[derive(Clone, Copy)]
pub struct Job<'a> {
    /// Coefficients of F.
    pub fc: &'a [f64],
    /// Coefficients of S.
    pub sc: &'a [f64],
    /// Grid point θ_g = l h of the expansion.
    pub l: usize,
    /// N.
    pub stars: f64,
    /// +1 for the maximum, −1 for the minimum (R is scaled by it).
    pub sign: f64,
    /// Start offset δ₀ from θ_g [rad].
    pub delta0: f64,
}

/// Iteration state of one lane of [`Refiner::refine_all`].
#[derive(Clone, Copy, PartialEq)]
enum State {
    /// Newton / bisection iterations go on (the count so far).
    Active(u32),
    /// One last evaluation at the current δ, then done.
    Final,
    /// No job.
    Idle,
}

/// Reusable state of the local refinements of one map (harmonics, grid tables, lane scratch).
pub struct Refiner {
    /// Harmonic numbers n.
    n: Vec<f64>,
    /// n as bits: e^{inδ} is the product of the squares z^(2^b) of its set bits.
    bits: Vec<u32>,
    /// (cos n θ_l, sin n θ_l) per grid point and harmonic, point-major.
    table: Vec<(f64, f64)>,
    /// Highest series terms of the sine and cosine that |δ| ≤ h does not need.
    skip: (usize, usize),
    /// Per lane: A₀ of F and S, C'_n of F and S per harmonic.
    f0: V,
    s0: V,
    f: Vec<Cv>,
    s: Vec<Cv>,
    /// z^(2^b) for b = 0..squares, squares being the bit length of the largest harmonic.
    pow2: Vec<Cv>,
}

#[inline(always)]
fn mul(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

/// Per-lane bookkeeping of [`Refiner::refine_all`].
#[derive(Clone, Copy)]
struct Lane {
    state: State,
    job: usize,
    lo: f64,
    hi: f64,
    best: (f64, f64),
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
        let squares = (u32::BITS - top.leading_zeros()) as usize;
        Self {
            n: harmonics.iter().map(|&n| f64::from(n)).collect(),
            bits: harmonics.to_vec(),
            table,
            skip: series_skip(std::f64::consts::TAU / nt as f64),
            f0: [0.0; LANES],
            s0: [0.0; LANES],
            f: vec![ZERO; harmonics.len()],
            s: vec![ZERO; harmonics.len()],
            pow2: vec![ZERO; squares],
        }
    }

    /// (cos n θ_l, sin n θ_l) of harmonic slot `h` at grid point `l`.
    pub fn table(&self, h: usize, l: usize) -> (f64, f64) {
        self.table[l * self.n.len() + h]
    }

    /// Expands F and S of `job` about its grid point into lane `k`.
    #[inline(always)]
    fn expand(&mut self, k: usize, job: &Job) {
        self.f0[k] = job.fc[0];
        self.s0[k] = job.sc[0];
        let nh = self.n.len();
        for h in 0..nh {
            let e = self.table[job.l * nh + h];
            (self.f[h].re[k], self.f[h].im[k]) = mul((job.fc[1 + 2 * h], job.fc[2 + 2 * h]), e);
            (self.s[h].re[k], self.s[h].im[k]) = mul((job.sc[1 + 2 * h], job.sc[2 + 2 * h]), e);
        }
    }

    /// (R, R', R'') at θ_g + δ of every lane's expansion, scaled by `k` = sign · N: e^{iδ} by
    /// the series of [`sin_cos_series`] (the same operations), e^{inδ} by repeated squaring,
    /// then u = F/S, u' = (F' − u S')/S, u'' = (F'' − 2u'S' − u S'')/S (the derivatives of
    /// F = u S) and R = N u.
    #[inline(always)]
    fn ratio(&mut self, delta: &V, k: &V) -> (V, V, V) {
        let mut x = [0.0; LANES];
        for j in 0..LANES {
            x[j] = delta[j] * delta[j];
        }
        let (mut sn, mut cs) = ([1.0; LANES], [1.0; LANES]);
        for r in &SINE[self.skip.0..] {
            for j in 0..LANES {
                sn[j] = 1.0 - x[j] * r * sn[j];
            }
        }
        for r in &COSINE[self.skip.1..] {
            for j in 0..LANES {
                cs[j] = 1.0 - x[j] * r * cs[j];
            }
        }
        let mut z = Cv { re: cs, im: [0.0; LANES] };
        for j in 0..LANES {
            z.im[j] = delta[j] * sn[j];
        }
        for p in self.pow2.iter_mut() {
            *p = z;
            z = z.mul(&z);
        }
        let (mut fv, mut f1, mut f2) = (self.f0, [0.0; LANES], [0.0; LANES]);
        let (mut sv, mut s1, mut s2) = (self.s0, [0.0; LANES], [0.0; LANES]);
        for h in 0..self.n.len() {
            let (n, bits) = (self.n[h], self.bits[h]);
            let w = if bits.is_power_of_two() {
                self.pow2[bits.trailing_zeros() as usize]
            } else {
                power(&self.pow2, bits)
            };
            let fw = self.f[h].mul(&w);
            let sw = self.s[h].mul(&w);
            let nn = n * n;
            for j in 0..LANES {
                fv[j] += fw.re[j];
                f1[j] -= n * fw.im[j];
                f2[j] -= nn * fw.re[j];
                sv[j] += sw.re[j];
                s1[j] -= n * sw.im[j];
                s2[j] -= nn * sw.re[j];
            }
        }
        let (mut r, mut r1, mut r2) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for j in 0..LANES {
            let inv = 1.0 / sv[j];
            let u = fv[j] * inv;
            let u1 = (f1[j] - u * s1[j]) * inv;
            let u2 = (f2[j] - 2.0 * u1 * s1[j] - u * s2[j]) * inv;
            (r[j], r1[j], r2[j]) = (k[j] * u, k[j] * u1, k[j] * u2);
        }
        (r, r1, r2)
    }

    /// Refines the jobs `jobs(j)` for j < `out.len()` by safeguarded Newton on R' in [−h, h]
    /// from their δ₀, [`LANES`] side by side (a lane takes the next job when its own ends);
    /// `out[j]` = the best
    /// (sign · R, δ) evaluated for job j. A Newton step whose predicted gain |R' · step|/2 is
    /// below ε|R|/2 ends a job (the value is then converged to round-off); a bisection step
    /// below [`STEP_TOLERANCE_RAD`] and the 12th iteration end it after one last evaluation.
    #[inline(always)]
    pub fn refine_all<'j>(&mut self, jobs: impl Fn(usize) -> Job<'j>, h: f64, out: &mut [(f64, f64)]) {
        let idle = Lane { state: State::Idle, job: 0, lo: -h, hi: h, best: (f64::NEG_INFINITY, 0.0) };
        let mut lanes = [idle; LANES];
        let (mut delta, mut k) = ([0.0; LANES], [1.0; LANES]);
        let (mut next, count) = (0, out.len());
        let mut load = |r: &mut Self, j: usize, lane: &mut Lane, delta: &mut f64, k: &mut f64| {
            if next < count {
                let job = &jobs(next);
                r.expand(j, job);
                *delta = job.delta0;
                *k = job.sign * job.stars;
                *lane = Lane {
                    state: State::Active(0),
                    job: next,
                    lo: -h,
                    hi: h,
                    best: (f64::NEG_INFINITY, job.delta0),
                };
                next += 1;
            } else {
                lane.state = State::Idle;
            }
        };
        for j in 0..LANES {
            load(self, j, &mut lanes[j], &mut delta[j], &mut k[j]);
        }
        while lanes.iter().any(|l| l.state != State::Idle) {
            let (r, r1, r2) = self.ratio(&delta, &k);
            let mut newton = [0.0; LANES];
            for j in 0..LANES {
                newton[j] = delta[j] - r1[j] / r2[j];
            }
            for j in 0..LANES {
                let lane = &mut lanes[j];
                let done = match lane.state {
                    State::Idle => continue,
                    State::Final => {
                        if r[j] > lane.best.0 {
                            lane.best = (r[j], delta[j]);
                        }
                        true
                    }
                    State::Active(count) => step(lane, count, (r[j], r1[j], r2[j]), newton[j], &mut delta[j]),
                };
                if done {
                    out[lane.job] = lane.best;
                    load(self, j, lane, &mut delta[j], &mut k[j]);
                }
            }
        }
    }
}

/// One iteration of a lane at δ with (R, R', R'') and the Newton point: updates the bracket and
/// δ; returns whether the job has ended (otherwise the state says whether one last evaluation
/// follows).
#[inline(always)]
fn step(lane: &mut Lane, count: u32, (r, r1, r2): (f64, f64, f64), newton: f64, delta: &mut f64) -> bool {
    if r > lane.best.0 {
        lane.best = (r, *delta);
    }
    if r1 > 0.0 {
        lane.lo = *delta;
    } else {
        lane.hi = *delta;
    }
    if r2 < 0.0 && newton >= lane.lo && newton <= lane.hi {
        if (r1 * (newton - *delta)).abs() <= f64::EPSILON * r.abs() {
            return true;
        }
        *delta = newton;
    } else {
        let next = 0.5 * (lane.lo + lane.hi);
        let step = next - *delta;
        *delta = next;
        if step.abs() <= STEP_TOLERANCE_RAD {
            lane.state = State::Final;
            return false;
        }
    }
    lane.state = if count + 1 == 12 { State::Final } else { State::Active(count + 1) };
    false
}

/// z^n from the squares z^(2^b) of the set bits of n, lane-wise.
#[inline(always)]
fn power(pow2: &[Cv], mut bits: u32) -> Cv {
    let mut acc = Cv { re: [1.0; LANES], im: [0.0; LANES] };
    while bits != 0 {
        acc = acc.mul(&pow2[bits.trailing_zeros() as usize]);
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
