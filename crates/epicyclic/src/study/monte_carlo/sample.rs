//! One sample (§2.3): draw the sources, form the coefficients, evaluate the grid, certify the
//! extrema of every star's load ratio and write the record (§3.1).

use super::extrema::{curvature_bound, force_min_slack, interval_bound, parabola_vertex, Job, Refiner, Trig};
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
    /// Coefficients of S of every stage (stage-major) and their sums 𝒜_p.
    sum: Vec<f64>,
    sum_sums: Vec<[f64; 3]>,
    grid: Vec<f64>,
    /// N / S(θ_l) of the current stage.
    inv: Vec<f64>,
    /// R_i(θ_l) of every mesh (mesh-major).
    ratio: Vec<f64>,
    /// Grid extrema of every mesh's ratio.
    extrema: Vec<GridExtrema>,
    /// The first refinements of every mesh's maximum and minimum, and their results.
    specs: Vec<Spec>,
    refined: Vec<(f64, f64)>,
    /// Further cells that may beat the first refinements (all meshes; mesh m's from
    /// `candidates_of[m]`), and their results.
    candidates: Vec<Spec>,
    candidates_of: Vec<std::ops::Range<usize>>,
    candidates_refined: Vec<(f64, f64)>,
    /// Grid points within the band of each mesh's maximum and minimum.
    band_counts: Vec<[usize; 2]>,
    again: Again,
    refiner: Refiner,
    /// The vector instruction set of this CPU.
    arch: pulp::Arch,
    /// Source values of the current sample.
    pub inputs: Vec<(f64, f64)>,
}

/// Grid maximum and minimum of one star's R_i and the constant of its interval bound.
#[derive(Clone, Copy, Default)]
struct GridExtrema {
    gmax: f64,
    lmax: usize,
    gmin: f64,
    lmin: usize,
    /// B₂h²/2.
    c: f64,
}

/// One cell refinement: the maximum of sign · R of mesh `mesh` (stage `stage`) in the cell of
/// grid point `l`, started at `start` (offset from θ_l).
#[derive(Clone, Copy)]
struct Spec {
    mesh: usize,
    stage: usize,
    l: usize,
    sign: f64,
    stars: f64,
    start: f64,
}

/// One star's grid cells for the refinement of its extrema.
struct Cell<'c> {
    /// R_i(θ_l).
    ratio: &'c [f64],
    /// B₂h²/2.
    c: f64,
}

impl Cell<'_> {
    /// sign · R at grid point l (periodic).
    #[inline(always)]
    fn v(&self, l: usize, sign: f64) -> f64 {
        // n_t is a power of two
        sign * self.ratio[l & (self.ratio.len() - 1)]
    }

    /// Upper bound of sign · R over the cell of l from the interval bounds of its two halves.
    #[inline(always)]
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

    /// The refinement of the cell of l for the maximum of sign · R, started at the vertex of the
    /// parabola through the three grid values.
    #[inline(always)]
    fn spec(&self, mesh: usize, stage: usize, stars: f64, l: usize, sign: f64, h: f64) -> Spec {
        let nt = self.ratio.len();
        let start = parabola_vertex(self.v(l + nt - 1, sign), self.v(l, sign), self.v(l + 1, sign), h);
        Spec { mesh, stage, l, sign, stars, start }
    }
}

/// The coefficients the refinements expand: F of every mesh, S of every stage.
struct Coefficients<'c> {
    coef: &'c [f64],
    sum: &'c [f64],
    nc: usize,
}

impl Coefficients<'_> {
    #[inline(always)]
    fn job(&self, s: &Spec, delta0: f64) -> Job<'_> {
        let nc = self.nc;
        Job {
            fc: &self.coef[s.mesh * nc..(s.mesh + 1) * nc],
            sc: &self.sum[s.stage * nc..(s.stage + 1) * nc],
            l: s.l,
            stars: s.stars,
            sign: s.sign,
            delta0,
        }
    }
}

/// Refines the cells `specs` (side by side, [`Refiner::refine_all`]) into `out` = (sign · R, θ).
/// A refinement counts for its cell when it ends inside it, otherwise the cell is refined again
/// from its grid point (as the spec's band search does; these second runs side by side too, the
/// indices in `again`) and the better of the two counts.
#[inline(always)]
fn refine_cells(
    refiner: &mut Refiner,
    cf: &Coefficients,
    h: f64,
    specs: &[Spec],
    out: &mut [(f64, f64)],
    again: &mut Again,
) {
    refiner.refine_all(|j| cf.job(&specs[j], specs[j].start), h, out);
    again.cells.clear();
    for (j, (s, r)) in specs.iter().zip(out.iter()).enumerate() {
        if r.1.abs() > 0.5 * h && s.start != 0.0 {
            again.cells.push(j);
        }
    }
    if !again.cells.is_empty() {
        again.refined.resize(again.cells.len(), (0.0, 0.0));
        refiner.refine_all(|j| cf.job(&specs[again.cells[j]], 0.0), h, &mut again.refined);
        for (&j, r0) in again.cells.iter().zip(&again.refined) {
            if r0.0 > out[j].0 {
                out[j] = *r0;
            }
        }
    }
    for (s, r) in specs.iter().zip(out.iter_mut()) {
        r.1 += s.l as f64 * h;
    }
}

/// Scratch of [`refine_cells`]: the cells refined again from their grid point, and the results.
#[derive(Default)]
struct Again {
    cells: Vec<usize>,
    refined: Vec<(f64, f64)>,
}

/// The walk over one star's grid points that may lie in the cell of a value beyond a grid
/// extremum (within the band h²/8 B₂ plus round-off slack of it).
struct Walk<'c> {
    cell: Cell<'c>,
    /// (sign, sign · grid extremum, its grid point) of the maximum and the minimum.
    ext: [(f64, f64, usize); 2],
    band: f64,
    slack: f64,
}

impl<'c> Walk<'c> {
    #[inline(always)]
    fn new(ratio: &'c [f64], e: &GridExtrema) -> Self {
        Self {
            cell: Cell { ratio, c: e.c },
            ext: [(1.0, e.gmax, e.lmax), (-1.0, -e.gmin, e.lmin)],
            band: 0.25 * e.c,
            // a few ulp of slack for the rounding of the grid values
            slack: 4.0 * f64::EPSILON * e.gmax.abs().max(e.gmin.abs()),
        }
    }

    /// Calls `visit(e, l, sign, sign · R(θ_l))` for every grid point within the band plus slack
    /// of extremum e (0 the maximum, 1 the minimum), in grid order; returns how many lie within
    /// the band itself.
    #[inline(always)]
    fn run(&self, mut visit: impl FnMut(usize, usize, f64, f64)) -> [usize; 2] {
        let (band, slack) = (self.band, self.slack);
        let (hi, lo) = (self.ext[0].1 - band - slack, -self.ext[1].1 + band + slack);
        let mut count = [0, 0];
        let inside = |x: f64| x < hi && x > lo;
        for (b, block) in self.cell.ratio.chunks_exact(BLOCK).enumerate() {
            // most blocks lie wholly inside: one test per block without branches
            if block.iter().fold(true, |all, &x| all & inside(x)) {
                continue;
            }
            for (l, &x) in (b * BLOCK..).zip(block) {
                if inside(x) {
                    continue;
                }
                for (e, &(sign, g, _)) in self.ext.iter().enumerate() {
                    let v = sign * x;
                    if v < g - band - slack {
                        continue;
                    }
                    count[e] += usize::from(v >= g - band);
                    visit(e, l, sign, v);
                }
            }
        }
        count
    }

    /// Whether the cell of grid point l (other than the extremum's own) may hold a value of
    /// sign · R above `best`: its band bound and the interval bounds of its halves exceed it.
    #[inline(always)]
    fn open(&self, e: usize, l: usize, sign: f64, v: f64, best: f64) -> bool {
        let (band, slack) = (self.band, self.slack);
        !(l == self.ext[e].2 || v + band + slack <= best || self.cell.bound(l, sign) + slack <= best)
    }
}

/// The first grid maximum and minimum of `r` and their points: the values and points a scan
/// with strict comparisons from r[0] finds, computed in [`BLOCK`] lanes (max and min are exact
/// in any order) and then located by equality. A NaN at r[0] (which no comparison displaces)
/// stays, as in the scan.
#[inline(always)]
fn grid_extrema(r: &[f64]) -> (f64, usize, f64, usize) {
    let (mut hi, mut lo) = ([r[0]; BLOCK], [r[0]; BLOCK]);
    for block in r.chunks_exact(BLOCK) {
        for ((h, l), &x) in hi.iter_mut().zip(lo.iter_mut()).zip(block) {
            *h = if x > *h { x } else { *h };
            *l = if x < *l { x } else { *l };
        }
    }
    let fold = |v: [f64; BLOCK], better: fn(f64, f64) -> bool| {
        v.into_iter().fold(v[0], |a, x| if better(x, a) { x } else { a })
    };
    let (gmax, gmin) = (fold(hi, |x, a| x > a), fold(lo, |x, a| x < a));
    // the first point holding the extremum (−0 and +0 compare equal: the value is taken there)
    let lmax = r.iter().position(|&x| x == gmax).unwrap_or(0);
    let lmin = r.iter().position(|&x| x == gmin).unwrap_or(0);
    (r[lmax], lmax, r[lmin], lmin)
}

/// [`SampleEvaluator::evaluate_coefficients`] as a [`pulp::WithSimd`] operation.
struct Evaluate<'e, 'a> {
    ev: &'e mut SampleEvaluator<'a>,
    row: &'e mut [f64],
}

impl pulp::WithSimd for Evaluate<'_, '_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        self.ev.evaluate_here(self.row);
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
        let meshes = map.mesh_count();
        Self {
            map,
            layout: RecordLayout::new(map),
            nt,
            nc,
            harmonics: map.harmonics.iter().map(|&n| f64::from(n)).collect(),
            blocks,
            coef: vec![0.0; meshes * nc],
            sums: vec![[0.0; 3]; meshes],
            sum: vec![0.0; map.stages.len() * nc],
            sum_sums: vec![[0.0; 3]; map.stages.len()],
            grid: vec![0.0; meshes * nt],
            inv: vec![0.0; nt],
            ratio: vec![0.0; meshes * nt],
            extrema: vec![GridExtrema::default(); meshes],
            specs: Vec::with_capacity(2 * meshes),
            refined: Vec::with_capacity(2 * meshes),
            candidates: Vec::new(),
            candidates_of: vec![0..0; meshes],
            candidates_refined: Vec::new(),
            band_counts: vec![[0, 0]; meshes],
            again: Again::default(),
            refiner,
            arch: pulp::Arch::new(),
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
    #[inline(always)]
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
        // compiled once per instruction set and chosen at run time (AVX2 where the CPU has it);
        // every lane of every loop performs the scalar operations in the scalar order, without
        // fused multiply-adds, so every instruction set gives the same bits
        let arch = self.arch;
        arch.dispatch(Evaluate { ev: self, row });
    }

    /// [`Self::evaluate_coefficients`] with the instruction set of the caller (inlined into
    /// each of [`Evaluate`]'s versions).
    #[inline(always)]
    fn evaluate_here(&mut self, row: &mut [f64]) {
        self.fill_grid();
        let h = TAU / self.nt as f64;
        for k in 0..self.map.stages.len() {
            self.stage_grid(k, h);
        }
        self.refine_primaries(h);
        let mut col = 1;
        let mut fallback = false;
        let mut first = 0;
        for k in 0..self.map.stages.len() {
            fallback |= self.stage(k, h, first, &mut row[col..]);
            first += 2 * self.map.stages[k].meshes.len();
            col += 4 + 2 * self.map.stages[k].meshes.len();
        }
        let (ratio, loss) = self.min_force(h);
        row[col] = ratio;
        row[col + 1] = f64::from(u8::from(loss));
        row[col + 2] = f64::from(u8::from(fallback));
    }

    /// S of stage `k`, the ratio grids R_i(θ_l) = N F_i/S of its stars, their grid extrema and
    /// curvature bounds.
    #[inline(always)]
    fn stage_grid(&mut self, k: usize, h: f64) {
        let (nt, nc) = (self.nt, self.nc);
        let meshes = &self.map.stages[k].meshes;
        let stars = meshes.len() as f64;
        let sum = &mut self.sum[k * nc..(k + 1) * nc];
        sum.iter_mut().for_each(|v| *v = 0.0);
        self.inv.iter_mut().for_each(|v| *v = 0.0);
        for &m in meshes {
            for (s, c) in sum.iter_mut().zip(&self.coef[m * nc..(m + 1) * nc]) {
                *s += c;
            }
            for (s, g) in self.inv.iter_mut().zip(&self.grid[m * nt..(m + 1) * nt]) {
                *s += g;
            }
        }
        self.inv.iter_mut().for_each(|s| *s = stars / *s);
        let sum_sums = Trig { c: sum, n: &self.harmonics }.sums();
        self.sum_sums[k] = sum_sums;
        for &m in meshes {
            let r = &mut self.ratio[m * nt..(m + 1) * nt];
            for ((r, g), v) in r.iter_mut().zip(&self.grid[m * nt..(m + 1) * nt]).zip(&self.inv) {
                *r = g * v;
            }
            let (gmax, lmax, gmin, lmin) = grid_extrema(r);
            let b2 = curvature_bound(self.sums[m], self.sum[k * nc], sum_sums, stars);
            self.extrema[m] = GridExtrema { gmax, lmax, gmin, lmin, c: 0.5 * b2 * h * h };
        }
    }

    /// The refinements of every star's grid maximum and minimum cells (stage by stage, star by
    /// star, maximum then minimum), side by side.
    #[inline(always)]
    fn refine_primaries(&mut self, h: f64) {
        self.specs.clear();
        self.refined.clear();
        if self.harmonics.is_empty() {
            return;
        }
        let nt = self.nt;
        for (k, st) in self.map.stages.iter().enumerate() {
            let stars = st.meshes.len() as f64;
            for &m in &st.meshes {
                let e = self.extrema[m];
                let cell = Cell { ratio: &self.ratio[m * nt..(m + 1) * nt], c: e.c };
                self.specs.push(cell.spec(m, k, stars, e.lmax, 1.0, h));
                self.specs.push(cell.spec(m, k, stars, e.lmin, -1.0, h));
            }
        }
        self.refined.resize(self.specs.len(), (0.0, 0.0));
        let cf = Coefficients { coef: &self.coef, sum: &self.sum, nc: self.nc };
        refine_cells(&mut self.refiner, &cf, h, &self.specs, &mut self.refined, &mut self.again);
        // every cell that may beat the first refinement of its extremum; the walk of
        // `star_extrema` refines a subset of these one by one, so all are refined here side by
        // side and it takes their results
        self.candidates.clear();
        let mut first = 0;
        for (k, st) in self.map.stages.iter().enumerate() {
            let stars = st.meshes.len() as f64;
            for &m in &st.meshes {
                let from = self.candidates.len();
                let best = self.first_extrema(m, first, h).map(|e| e.0);
                let walk = Walk::new(&self.ratio[m * nt..(m + 1) * nt], &self.extrema[m]);
                self.band_counts[m] = walk.run(|e, l, sign, v| {
                    if walk.open(e, l, sign, v, best[e]) {
                        self.candidates.push(walk.cell.spec(m, k, stars, l, sign, h));
                    }
                });
                self.candidates_of[m] = from..self.candidates.len();
                first += 2;
            }
        }
        self.candidates_refined.resize(self.candidates.len(), (0.0, 0.0));
        refine_cells(
            &mut self.refiner,
            &cf,
            h,
            &self.candidates,
            &mut self.candidates_refined,
            &mut self.again,
        );
    }

    /// The better of the grid extremum and the refinement of its cell, (sign · R, θ), for the
    /// maximum and the minimum of mesh `m` (first refinements at `first`).
    #[inline(always)]
    fn first_extrema(&self, m: usize, first: usize, h: f64) -> [(f64, f64); 2] {
        let e = &self.extrema[m];
        let better = |g: f64, l: usize, (v, t): (f64, f64)| if g > v { (g, l as f64 * h) } else { (v, t) };
        [better(e.gmax, e.lmax, self.refined[first]), better(-e.gmin, e.lmin, self.refined[first + 1])]
    }

    /// Certified extrema of stage `k` into `out` ([lsc, lsc_min, argmax star, argmax θ,
    /// maxima…, minima…]), its first refinements at `first` of the primaries; returns whether a
    /// candidate limit was exceeded.
    #[inline(always)]
    fn stage(&mut self, k: usize, h: f64, first: usize, out: &mut [f64]) -> bool {
        let meshes = &self.map.stages[k].meshes;
        let n = meshes.len();
        let mut fallback = false;
        let (mut best, mut best_star, mut best_theta) = (f64::NEG_INFINITY, 0, 0.0);
        let mut worst = f64::INFINITY;
        for (i, &m) in meshes.iter().enumerate() {
            let ([vmax, vmin], tmax, over) = self.star_extrema(m, h, first + 2 * i);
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

    /// The certified maximum and minimum of mesh `m`'s ratio grid (stage `k`; its first
    /// refinements at `first`): ([max, min], θ of the max, whether more than
    /// [`CANDIDATE_LIMIT`] grid points lie within the band h²/8 B₂ of a grid extremum).
    ///
    /// Every grid cell [θ_l − h/2, θ_l + h/2] that may hold a value beyond the best refined one
    /// is refined: the cell of the grid extremum first, then any other whose bound — the smaller
    /// of the band bound R(θ_l) + B₂h²/8 and the interval bounds of its two halves — exceeds it.
    #[inline(always)]
    fn star_extrema(&self, m: usize, h: f64, first: usize) -> ([f64; 2], f64, bool) {
        let nt = self.nt;
        let e = self.extrema[m];
        // without harmonics every R_i is constant in θ: the grid value is exact
        if self.harmonics.is_empty() {
            return ([e.gmax, e.gmin], 0.0, false);
        }
        let first_best = self.first_extrema(m, first, h);
        let mut ext = first_best;
        let count = self.band_counts[m];
        // the walk again, taking the refinements in the order they were listed: the cells open
        // against the current best (a subset of those open against the first refinements)
        let mut refined = self.candidates_refined[self.candidates_of[m].clone()].iter();
        if refined.len() > 0 {
            let walk = Walk::new(&self.ratio[m * nt..(m + 1) * nt], &e);
            walk.run(|e, l, sign, v| {
                if !walk.open(e, l, sign, v, first_best[e].0) {
                    return;
                }
                let Some(&res) = refined.next() else { return };
                let best = ext[e].0;
                if walk.open(e, l, sign, v, best) && res.0 > best {
                    ext[e] = res;
                }
            });
        }
        ([ext[0].0, -ext[1].0], ext[0].1, count[0] > CANDIDATE_LIMIT || count[1] > CANDIDATE_LIMIT)
    }

    /// Grid minimum of F_m/F̄_m over all meshes (the `min_force_ratio` column: not refined; it
    /// exceeds the true minimum by at most max_m h²/8 𝒜₂(F_m)/F̄_m, tested in
    /// tests/montecarlo_min_force.rs), and whether the certified lower bound of some F_m reaches
    /// zero (possible contact loss, §2.7).
    #[inline(always)]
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::monte_carlo::{MonteCarlo, ToleranceSpec};
    use pulp::Simd;

    /// Records do not depend on the CPU (§5.2): the evaluation compiled for the baseline
    /// instruction set (pulp's scalar path) and the one the dispatch picks on this machine (AVX2
    /// where present) give the same bits for every column of 300 samples of both example
    /// tolerance files; so does AVX2 explicitly where the CPU has it.
    #[test]
    fn every_instruction_set_gives_the_same_bits() {
        let train = crate::model::preset("paper").expect("preset").validate().expect("valid");
        for tol in [
            include_str!("../../../../../examples/tolerances-fixed-6um.toml"),
            include_str!("../../../../../examples/tolerances-class5.toml"),
        ] {
            let spec = ToleranceSpec::from_toml_str(tol).expect("parses");
            let mc = MonteCarlo::new(&train, spec.validate(&train).expect("valid")).expect("linear");
            let mut ev = SampleEvaluator::new(&mc.map);
            let w = mc.layout.width();
            let (mut a, mut b, mut c) = (vec![0.0; w], vec![0.0; w], vec![0.0; w]);
            for i in 0..300 {
                let mut inputs = vec![(0.0, 0.0); mc.map.columns.len()];
                draw_inputs(&mc.map, mc.seed(), i, |_| 0, &mut inputs);
                mc.map.coefficients_into(&inputs, &mut ev.coef);
                ev.evaluate_coefficients(&mut a);
                pulp::Scalar::new().vectorize(Evaluate { ev: &mut ev, row: &mut b });
                #[cfg(target_arch = "x86_64")]
                if let Some(v3) = pulp::x86::V3::try_new() {
                    Simd::vectorize(v3, Evaluate { ev: &mut ev, row: &mut c });
                    assert!(a.iter().zip(&c).all(|(x, y)| x.to_bits() == y.to_bits()), "sample {i}: AVX2");
                }
                assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()), "sample {i}: scalar");
            }
        }
    }
}
