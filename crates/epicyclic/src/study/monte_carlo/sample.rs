//! One sample (§2.3): draw the sources, form the coefficients, evaluate the grid, certify the
//! extrema of every star's load ratio and write the record (§3.1).

use super::extrema::{curvature_bound, force_min_slack, refine, Trig};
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
    /// basis[r * nt + l]: 1, cos n₁θ_l, −sin n₁θ_l, …
    basis: Vec<f64>,
    coef: Vec<f64>,
    sum: Vec<f64>,
    grid: Vec<f64>,
    sgrid: Vec<f64>,
    cs: Vec<(f64, f64)>,
    /// Source values of the current sample.
    pub inputs: Vec<(f64, f64)>,
}

impl<'a> SampleEvaluator<'a> {
    /// Buffers for `map`.
    pub fn new(map: &'a InfluenceMap) -> Self {
        let nt = map.grid_points();
        let nc = map.coefficient_count();
        let mut basis = vec![0.0; nc * nt];
        basis[..nt].iter_mut().for_each(|v| *v = 1.0);
        for (h, &n) in map.harmonics.iter().enumerate() {
            for l in 0..nt {
                // exact table index (n l mod n_t) keeps the grid values reproducible
                let (s, c) = (TAU * ((n as usize * l) % nt) as f64 / nt as f64).sin_cos();
                basis[(1 + 2 * h) * nt + l] = c;
                basis[(2 + 2 * h) * nt + l] = -s;
            }
        }
        Self {
            map,
            layout: RecordLayout::new(map),
            nt,
            nc,
            harmonics: map.harmonics.iter().map(|&n| f64::from(n)).collect(),
            basis,
            coef: vec![0.0; map.mesh_count() * nc],
            sum: vec![0.0; nc],
            grid: vec![0.0; map.mesh_count() * nt],
            sgrid: vec![0.0; nt],
            cs: vec![(0.0, 0.0); map.harmonics.len()],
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

    /// Evaluates the current coefficients into `row`.
    pub fn evaluate_coefficients(&mut self, row: &mut [f64]) {
        let (nt, nc) = (self.nt, self.nc);
        for m in 0..self.map.mesh_count() {
            let g = &mut self.grid[m * nt..(m + 1) * nt];
            g.copy_from_slice(&self.basis[..nt]);
            let c0 = self.coef[m * nc];
            g.iter_mut().for_each(|v| *v *= c0);
            for r in 1..nc {
                let c = self.coef[m * nc + r];
                for (v, b) in g.iter_mut().zip(&self.basis[r * nt..(r + 1) * nt]) {
                    *v += c * b;
                }
            }
        }
        let h = TAU / nt as f64;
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
        let meshes = &self.map.stages[k].meshes;
        let n = meshes.len();
        let stars = n as f64;
        self.sum.iter_mut().for_each(|v| *v = 0.0);
        self.sgrid.iter_mut().for_each(|v| *v = 0.0);
        for &m in meshes {
            for (s, c) in self.sum.iter_mut().zip(&self.coef[m * nc..(m + 1) * nc]) {
                *s += c;
            }
            for (s, g) in self.sgrid.iter_mut().zip(&self.grid[m * nt..(m + 1) * nt]) {
                *s += g;
            }
        }
        let sum = Trig { c: &self.sum, n: &self.harmonics };
        let mut fallback = false;
        let (mut best, mut best_star, mut best_theta) = (f64::NEG_INFINITY, 0, 0.0);
        let mut worst = f64::INFINITY;
        for (i, &m) in meshes.iter().enumerate() {
            let f = Trig { c: &self.coef[m * nc..(m + 1) * nc], n: &self.harmonics };
            let g = &self.grid[m * nt..(m + 1) * nt];
            let band = h * h / 8.0 * curvature_bound(f, sum, stars);
            let r = |l: usize| stars * g[l] / self.sgrid[l];
            let (mut gmax, mut gmin) = (f64::NEG_INFINITY, f64::INFINITY);
            let (mut lmax, mut lmin) = (0, 0);
            for l in 0..nt {
                let v = r(l);
                if v > gmax {
                    (gmax, lmax) = (v, l);
                }
                if v < gmin {
                    (gmin, lmin) = (v, l);
                }
            }
            let (mut vmax, mut tmax) = (gmax, lmax as f64 * h);
            let mut vmin = gmin;
            let (mut nmax, mut nmin) = (0, 0);
            // without harmonics every R_i is constant in θ: the grid value is exact
            if !self.harmonics.is_empty() {
                // refine the best grid points first: a candidate l whose value cannot beat the best
                // refined value, R(θ_l) + band ≤ best, holds no better extremum within h/2 (the
                // extremum's nearest grid point lies within the band of it), so it is skipped
                let (rv, t) = refine(f, sum, stars, lmax as f64 * h, h, 1.0, &mut self.cs);
                if rv > vmax {
                    (vmax, tmax) = (rv, t);
                }
                let (rv, _) = refine(f, sum, stars, lmin as f64 * h, h, -1.0, &mut self.cs);
                vmin = vmin.min(-rv);
                for l in 0..nt {
                    let v = r(l);
                    let theta = l as f64 * h;
                    if v >= gmax - band {
                        nmax += 1;
                        if l != lmax && v + band > vmax {
                            let (rv, t) = refine(f, sum, stars, theta, h, 1.0, &mut self.cs);
                            if rv > vmax {
                                (vmax, tmax) = (rv, t);
                            }
                        }
                    }
                    if v <= gmin + band {
                        nmin += 1;
                        if l != lmin && v - band < vmin {
                            let (rv, _) = refine(f, sum, stars, theta, h, -1.0, &mut self.cs);
                            vmin = vmin.min(-rv);
                        }
                    }
                }
            }
            fallback |= nmax > CANDIDATE_LIMIT || nmin > CANDIDATE_LIMIT;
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

    /// Grid minimum of F_m/F̄_m over all meshes, and whether the certified lower bound of some
    /// F_m reaches zero (possible contact loss, §2.7).
    fn min_force(&self, h: f64) -> (f64, bool) {
        let (nt, nc) = (self.nt, self.nc);
        let mut ratio = f64::INFINITY;
        let mut loss = false;
        for (m, &fbar) in self.map.mean_force_n.iter().enumerate() {
            let g = &self.grid[m * nt..(m + 1) * nt];
            let gmin = g.iter().copied().fold(f64::INFINITY, f64::min);
            let f = Trig { c: &self.coef[m * nc..(m + 1) * nc], n: &self.harmonics };
            loss |= gmin - force_min_slack(f, h) <= 0.0;
            ratio = ratio.min(gmin / fbar);
        }
        (ratio, loss)
    }
}
