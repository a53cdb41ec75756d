//! One sample (§2.3): draw the sources, form the coefficients, evaluate the grid, certify the
//! extrema of every star's load ratio and write the record (§3.1).

use super::extrema::{curvature_bound, force_min_slack, interval_bound, parabola_vertex, Refiner, Trig};
use super::influence::InfluenceMap;
use super::rng::uniforms;
use std::f64::consts::TAU;

/// Above this many candidates per stage and extremum the record sets `band_fallback` (every
/// candidate is still refined, so the value stays certified).
pub const CANDIDATE_LIMIT: usize = 64;

/// Kind of a record column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ColumnType {
    /// Sample index (u64).
    Index,
    /// Real value.
    Float,
    /// Small integer (star number from 1).
    Integer,
    /// 0/1 flag.
    Flag,
}

/// Names and types of the record columns, in order (the layout is part of the manifest).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RecordLayout {
    /// Column names.
    pub names: Vec<String>,
    /// Column types.
    pub types: Vec<ColumnType>,
    /// Stars per stage.
    pub stars: Vec<usize>,
}

impl RecordLayout {
    /// The layout for `map`: `sample`, then per stage k `lsc_stageK`, `lsc_min_stageK`,
    /// `argmax_star_stageK`, `argmax_theta_stageK`, `lsc_max_stageK_starI`…,
    /// `lsc_min_stageK_starI`…, then `min_force_ratio`, `contact_loss`, `band_fallback`.
    pub fn new(map: &InfluenceMap) -> Self {
        let mut names = vec!["sample".to_string()];
        let mut types = vec![ColumnType::Index];
        let mut push = |n: String, t| {
            names.push(n);
            types.push(t);
        };
        for (k, st) in map.stages.iter().enumerate() {
            let k = k + 1;
            push(format!("lsc_stage{k}"), ColumnType::Float);
            push(format!("lsc_min_stage{k}"), ColumnType::Float);
            push(format!("argmax_star_stage{k}"), ColumnType::Integer);
            push(format!("argmax_theta_stage{k}"), ColumnType::Float);
            for i in 0..st.meshes.len() {
                push(format!("lsc_max_stage{k}_star{}", i + 1), ColumnType::Float);
            }
            for i in 0..st.meshes.len() {
                push(format!("lsc_min_stage{k}_star{}", i + 1), ColumnType::Float);
            }
        }
        push("min_force_ratio".into(), ColumnType::Float);
        push("contact_loss".into(), ColumnType::Flag);
        push("band_fallback".into(), ColumnType::Flag);
        Self { names, types, stars: map.stages.iter().map(|s| s.meshes.len()).collect() }
    }

    /// Values per record (the sample index included as column 0).
    pub fn width(&self) -> usize {
        self.names.len()
    }

    /// Column of the stage-`k` LSC (0-based stage).
    pub fn lsc_column(&self, k: usize) -> usize {
        1 + self.stars[..k].iter().map(|n| 4 + 2 * n).sum::<usize>()
    }

    /// Column of star `i`'s maximum in stage `k`.
    pub fn star_max_column(&self, k: usize, i: usize) -> usize {
        self.lsc_column(k) + 4 + i
    }

    /// Column of a name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}

/// Fills `out` with the source values of `sample`: column j draws from `stream_of(j)`.
pub fn draw_inputs(
    map: &InfluenceMap,
    seed: u64,
    sample: u64,
    stream_of: impl Fn(usize) -> u32,
    out: &mut [(f64, f64)],
) {
    for (j, (col, o)) in map.columns.iter().zip(out.iter_mut()).enumerate() {
        let s = &col.source;
        let (x, y) = s.dist.unit_draw(uniforms(seed, sample, s.draw_id, stream_of(j)), s.kind.is_vector());
        *o = (s.bound_m * x, s.bound_m * y);
    }
}

/// Reusable per-thread buffers for evaluating samples of one map.
pub struct SampleEvaluator<'a> {
    map: &'a InfluenceMap,
    layout: RecordLayout,
    nt: usize,
    nc: usize,
    harmonics: Vec<f64>,
    /// Per block of [`BLOCK`] grid points, per coefficient r ≥ 1 (cos n₁θ, −sin n₁θ, …), the
    /// basis values of the block's points.
    blocks: Vec<f64>,
    coef: Vec<f64>,
    /// 𝒜₀, 𝒜₁, 𝒜₂ of every mesh force.
    sums: Vec<[f64; 3]>,
    sum: Vec<f64>,
    grid: Vec<f64>,
    /// N / S(θ_l) of the current stage.
    inv: Vec<f64>,
    /// R_i(θ_l) of one star.
    ratio: Vec<f64>,
    refiner: Refiner,
    /// Source values of the current sample.
    pub inputs: Vec<(f64, f64)>,
}

/// One star's grid cells for the refinement of its extrema.
struct Cell<'c> {
    /// R_i(θ_l).
    ratio: &'c [f64],
    /// Coefficients of F_i and of S.
    fc: &'c [f64],
    sum: &'c [f64],
    stars: f64,
    /// Grid step [rad].
    h: f64,
    /// B₂h²/2.
    c: f64,
}

impl Cell<'_> {
    /// sign · R at grid point l (periodic).
    fn v(&self, l: usize, sign: f64) -> f64 {
        // n_t is a power of two
        sign * self.ratio[l & (self.ratio.len() - 1)]
    }

    /// Upper bound of sign · R over the cell of l from the interval bounds of its two halves.
    fn bound(&self, l: usize, sign: f64) -> f64 {
        let nt = self.ratio.len();
        let x = self.v(l, sign);
        interval_bound(x, self.v(l + 1, sign), self.c, 0.5).max(interval_bound(
            x,
            self.v(l + nt - 1, sign),
            self.c,
            0.5,
        ))
    }

    /// Refines the cell of l for the maximum of sign · R: (sign · R, θ). The refinement starts
    /// at the vertex of the parabola through the three grid values; it counts for the cell when
    /// it ends inside it, otherwise the cell is refined again from its grid point, as the spec's
    /// band search does.
    fn refine(&self, refiner: &mut Refiner, l: usize, sign: f64) -> (f64, f64) {
        let (nt, h) = (self.ratio.len(), self.h);
        refiner.expand(self.fc, self.sum, l);
        let start = parabola_vertex(self.v(l + nt - 1, sign), self.v(l, sign), self.v(l + 1, sign), h);
        let (mut r, mut d) = refiner.refine(self.stars, start, h, sign);
        if d.abs() > 0.5 * h && start != 0.0 {
            let (r0, d0) = refiner.refine(self.stars, 0.0, h, sign);
            if r0 > r {
                (r, d) = (r0, d0);
            }
        }
        (r, l as f64 * h + d)
    }
}

/// Grid points of the evaluation loops per block (n_t is a power of two ≥ 32).
const BLOCK: usize = 8;

impl<'a> SampleEvaluator<'a> {
    /// Buffers for `map`.
    pub fn new(map: &'a InfluenceMap) -> Self {
        let nt = map.grid_points();
        let nc = map.coefficient_count();
        let refiner = Refiner::new(&map.harmonics, nt);
        let mut blocks = Vec::with_capacity((nc - 1) * nt);
        for b in 0..nt / BLOCK {
            for h in 0..map.harmonics.len() {
                // exact table index (n l mod n_t) keeps the grid values reproducible
                let points = b * BLOCK..(b + 1) * BLOCK;
                blocks.extend(points.clone().map(|l| refiner.table(h, l).0));
                blocks.extend(points.map(|l| -refiner.table(h, l).1));
            }
        }
        Self {
            map,
            layout: RecordLayout::new(map),
            nt,
            nc,
            harmonics: map.harmonics.iter().map(|&n| f64::from(n)).collect(),
            blocks,
            coef: vec![0.0; map.mesh_count() * nc],
            sums: vec![[0.0; 3]; map.mesh_count()],
            sum: vec![0.0; nc],
            grid: vec![0.0; map.mesh_count() * nt],
            inv: vec![0.0; nt],
            ratio: vec![0.0; nt],
            refiner,
            inputs: vec![(0.0, 0.0); map.columns.len()],
        }
    }

    /// The record layout.
    pub fn layout(&self) -> &RecordLayout {
        &self.layout
    }

    /// The mesh-force coefficients of the last evaluated sample (mesh-major).
    pub fn coefficients(&self) -> &[f64] {
        &self.coef
    }

    /// Draws sample `sample` of `stream` and evaluates it into `row` (width of the layout).
    pub fn sample(&mut self, seed: u64, sample: u64, stream: u32, row: &mut [f64]) {
        let mut inputs = std::mem::take(&mut self.inputs);
        draw_inputs(self.map, seed, sample, |_| stream, &mut inputs);
        self.evaluate(&inputs, row);
        self.inputs = inputs;
        row[0] = sample as f64;
    }

    /// Evaluates the source values `inputs` into `row` (column 0, the index, is left alone).
    pub fn evaluate(&mut self, inputs: &[(f64, f64)], row: &mut [f64]) {
        self.map.coefficients_into(inputs, &mut self.coef);
        self.evaluate_coefficients(row);
    }

    /// F_m(θ_l) = A₀ + Σ_r c_r basis_r(θ_l) of every mesh, in blocks of grid points held in
    /// registers (the same sum order as term by term, so the same values).
    fn fill_grid(&mut self) {
        let (nt, nc) = (self.nt, self.nc);
        for m in 0..self.map.mesh_count() {
            let c = &self.coef[m * nc..(m + 1) * nc];
            let g = &mut self.grid[m * nt..(m + 1) * nt];
            // without harmonics every force is its constant A₀
            g.fill(c[0]);
            let rows = (nc - 1) * BLOCK;
            for (out, block) in g.chunks_exact_mut(BLOCK).zip(self.blocks.chunks_exact(rows.max(1))) {
                let mut acc = [c[0]; BLOCK];
                for (&cr, basis) in c[1..].iter().zip(block.chunks_exact(BLOCK)) {
                    for (a, &v) in acc.iter_mut().zip(basis) {
                        *a += cr * v;
                    }
                }
                out.copy_from_slice(&acc);
            }
            self.sums[m] = Trig { c, n: &self.harmonics }.sums();
        }
    }

    /// Evaluates the current coefficients into `row`.
    pub fn evaluate_coefficients(&mut self, row: &mut [f64]) {
        self.fill_grid();
        let h = TAU / self.nt as f64;
        let mut col = 1;
        let mut fallback = false;
        for k in 0..self.map.stages.len() {
            fallback |= self.stage(k, h, &mut row[col..]);
            col += 4 + 2 * self.map.stages[k].meshes.len();
        }
        let (ratio, loss) = self.min_force(h);
        row[col] = ratio;
        row[col + 1] = f64::from(u8::from(loss));
        row[col + 2] = f64::from(u8::from(fallback));
    }

    /// Certified extrema of stage `k` into `out` ([lsc, lsc_min, argmax star, argmax θ,
    /// maxima…, minima…]); returns whether a candidate limit was exceeded.
    fn stage(&mut self, k: usize, h: f64, out: &mut [f64]) -> bool {
        let (nt, nc) = (self.nt, self.nc);
        let map = self.map;
        let meshes = &map.stages[k].meshes;
        let n = meshes.len();
        let stars = n as f64;
        self.sum.iter_mut().for_each(|v| *v = 0.0);
        self.inv.iter_mut().for_each(|v| *v = 0.0);
        for &m in meshes {
            for (s, c) in self.sum.iter_mut().zip(&self.coef[m * nc..(m + 1) * nc]) {
                *s += c;
            }
            for (s, g) in self.inv.iter_mut().zip(&self.grid[m * nt..(m + 1) * nt]) {
                *s += g;
            }
        }
        self.inv.iter_mut().for_each(|s| *s = stars / *s);
        let sum_sums = Trig { c: &self.sum, n: &self.harmonics }.sums();
        let mut fallback = false;
        let (mut best, mut best_star, mut best_theta) = (f64::NEG_INFINITY, 0, 0.0);
        let mut worst = f64::INFINITY;
        for (i, &m) in meshes.iter().enumerate() {
            for ((r, g), v) in self.ratio.iter_mut().zip(&self.grid[m * nt..(m + 1) * nt]).zip(&self.inv) {
                *r = g * v;
            }
            let b2 = curvature_bound(self.sums[m], self.sum[0], sum_sums, stars);
            let ([vmax, vmin], tmax, over) = self.star_extrema(m, stars, b2, h);
            fallback |= over;
            out[4 + i] = vmax;
            out[4 + n + i] = vmin;
            if vmax > best {
                (best, best_star, best_theta) = (vmax, i, tmax.rem_euclid(TAU));
            }
            worst = worst.min(vmin);
        }
        out[0] = best;
        out[1] = worst;
        out[2] = (best_star + 1) as f64;
        out[3] = best_theta;
        fallback
    }

    /// The certified maximum and minimum of the ratio grid in `self.ratio` of mesh `m`:
    /// ([max, min], θ of the max, whether more than [`CANDIDATE_LIMIT`] grid points lie within
    /// the band h²/8 B₂ of a grid extremum).
    ///
    /// Every grid cell [θ_l − h/2, θ_l + h/2] that may hold a value beyond the best refined one
    /// is refined: the cell of the grid extremum first, then any other whose bound — the smaller
    /// of the band bound R(θ_l) + B₂h²/8 and the interval bounds of its two halves — exceeds it.
    fn star_extrema(&mut self, m: usize, stars: f64, b2: f64, h: f64) -> ([f64; 2], f64, bool) {
        let r = &self.ratio;
        let (mut gmax, mut gmin, mut lmax, mut lmin) = (r[0], r[0], 0, 0);
        for (l, &x) in r.iter().enumerate().skip(1) {
            if x > gmax {
                (gmax, lmax) = (x, l);
            }
            if x < gmin {
                (gmin, lmin) = (x, l);
            }
        }
        // without harmonics every R_i is constant in θ: the grid value is exact
        if self.harmonics.is_empty() {
            return ([gmax, gmin], 0.0, false);
        }
        let cell = Cell {
            ratio: r,
            fc: &self.coef[m * self.nc..(m + 1) * self.nc],
            sum: &self.sum,
            stars,
            h,
            c: 0.5 * b2 * h * h,
        };
        let refiner = &mut self.refiner;
        let mut ext = [(1.0, gmax, lmax), (-1.0, -gmin, lmin)].map(|(sign, g, l)| {
            let (v, t) = cell.refine(refiner, l, sign);
            if g > v {
                (g, l as f64 * h)
            } else {
                (v, t)
            }
        });
        let band = 0.25 * cell.c;
        // a few ulp of slack for the rounding of the grid values
        let slack = 4.0 * f64::EPSILON * gmax.abs().max(gmin.abs());
        let (hi, lo) = (gmax - band - slack, gmin + band + slack);
        let mut count = [0, 0];
        for (l, &x) in r.iter().enumerate() {
            if x < hi && x > lo {
                continue;
            }
            for (k, (sign, g, lg)) in [(1.0, gmax, lmax), (-1.0, -gmin, lmin)].into_iter().enumerate() {
                let v = sign * x;
                if v < g - band - slack {
                    continue;
                }
                count[k] += usize::from(v >= g - band);
                let best = ext[k].0;
                if l == lg || v + band + slack <= best || cell.bound(l, sign) + slack <= best {
                    continue;
                }
                let (val, t) = cell.refine(refiner, l, sign);
                if val > best {
                    ext[k] = (val, t);
                }
            }
        }
        ([ext[0].0, -ext[1].0], ext[0].1, count[0] > CANDIDATE_LIMIT || count[1] > CANDIDATE_LIMIT)
    }

    /// Grid minimum of F_m/F̄_m over all meshes, and whether the certified lower bound of some
    /// F_m reaches zero (possible contact loss, §2.7).
    fn min_force(&self, h: f64) -> (f64, bool) {
        let nt = self.nt;
        let mut ratio = f64::INFINITY;
        let mut loss = false;
        for (m, &fbar) in self.map.mean_force_n.iter().enumerate() {
            let g = &self.grid[m * nt..(m + 1) * nt];
            let gmin = g.iter().fold(f64::INFINITY, |a, &x| if x < a { x } else { a });
            loss |= gmin - force_min_slack(self.sums[m][2], h) <= 0.0;
            ratio = ratio.min(gmin / fbar);
        }
        (ratio, loss)
    }
}
