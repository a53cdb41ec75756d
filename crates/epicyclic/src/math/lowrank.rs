//! Low-rank updates of a factorised matrix by the Woodbury identity.
//!
//! With J₀ factorised once and J = J₀ + G W Gᵀ, G = [g₁ … g_m] (sparse columns), W = diag(w):
//! y = J₀⁻¹ b, Z = J₀⁻¹ G, (I + W GᵀZ) t = W Gᵀ y, x = y − Z t solves J x = b exactly (to
//! round-off): one back-substitution with J₀ plus an m × m system, instead of an n × n
//! factorisation. The capacitance matrix I + W GᵀZ is regular whenever J and J₀ are
//! (det J = det J₀ · det(I + W GᵀZ)), also for w_r = 0 (that row is the identity) and w_r < 0 (a
//! mesh leaving contact, when J₀ holds it in contact). The identity loses accuracy in proportion to
//! the condition number of the capacitance matrix, so [`Woodbury::solve`] returns `None` above a
//! bound and the caller refactorises J instead.
//!
//! The capacitance system is a few meshes wide (6 for three stars, 12 contact flanks), where the
//! call overhead of a general LU dominates, so it is factorised by the short Gaussian elimination
//! with partial pivoting below (LAPACK's getrf order); J₀ itself goes through [`DenseInverse`].

use super::DenseInverse;

/// Buffers of the Woodbury solve for n coordinates and at most `rank` columns.
pub struct Woodbury {
    n: usize,
    rank: usize,
    /// Z = J₀⁻¹ G, n × rank column-major.
    z: Vec<f64>,
    /// S = GᵀZ, rank × rank column-major (s[i + rank j] = g_iᵀ z_j).
    s: Vec<f64>,
    /// The capacitance matrix I + W S, then its LU factors (rank × rank column-major).
    cap: Vec<f64>,
    pivots: Vec<usize>,
    /// t = (I + W S)⁻¹ W Gᵀ y.
    t: Vec<f64>,
    /// One column of the inverse (for the condition number).
    column: Vec<f64>,
    y: Vec<f64>,
}

impl Woodbury {
    /// Buffers for n coordinates and up to `rank` update columns.
    pub fn new(n: usize, rank: usize) -> Self {
        Self {
            n,
            rank,
            z: vec![0.0; n * rank],
            s: vec![0.0; rank * rank],
            cap: vec![0.0; rank * rank],
            pivots: vec![0; rank],
            t: vec![0.0; rank],
            column: vec![0.0; rank],
            y: vec![0.0; n],
        }
    }

    /// Number of update columns m.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// z_j = J₀⁻¹ g_j with `lu` holding J₀; `g` lists (index, value) pairs.
    pub fn set_column(&mut self, lu: &DenseInverse, j: usize, g: &[(usize, f64)]) {
        let n = self.n;
        lu.solve_sparse(g, &mut self.z[j * n..(j + 1) * n]);
    }

    /// S_ij = g_iᵀ z_j for every column j with `active(j)`, zero for the others (whose weight
    /// must then be zero in [`Woodbury::solve`]).
    pub fn set_products<C: AsRef<[(usize, f64)]>>(&mut self, columns: &[C], active: impl Fn(usize) -> bool) {
        let (n, m) = (self.n, self.rank);
        for j in 0..m {
            let z = &self.z[j * n..(j + 1) * n];
            for (i, g) in columns.iter().enumerate().take(m) {
                self.s[i + m * j] = if active(j) { dot(g.as_ref(), z) } else { 0.0 };
            }
        }
    }

    /// Solves (J₀ + G diag(w) Gᵀ) x = b in place (`x` holds b on entry) with `lu` holding J₀ and
    /// Z, S set for every column of non-zero weight. Returns the 1-norm condition number of the
    /// capacitance matrix C = I + W S (1 when every weight is zero; the bound (1 + ‖WS‖)/(1 − ‖WS‖)
    /// when ‖W S‖₁ < ½), or `None`, leaving `x` untouched, when C is singular or its condition
    /// number exceeds `max_condition`.
    pub fn solve<C: AsRef<[(usize, f64)]>>(
        &mut self,
        lu: &mut DenseInverse,
        columns: &[C],
        w: &[f64],
        max_condition: f64,
        x: &mut [f64],
    ) -> Option<f64> {
        let (n, m) = (self.n, self.rank);
        self.y.copy_from_slice(x);
        lu.solve_in_place(&mut self.y);
        if w.iter().all(|&wi| wi == 0.0) {
            x.copy_from_slice(&self.y);
            return Some(1.0);
        }
        for j in 0..m {
            for (i, &wi) in w.iter().enumerate().take(m) {
                let delta = if i == j { 1.0 } else { 0.0 };
                self.cap[i + m * j] = delta + wi * self.s[i + m * j];
            }
        }
        let norm = norm1(m, |i, j| self.cap[i + m * j]);
        // ‖W S‖₁ < ½ bounds the condition by (1 + ‖W S‖)/(1 − ‖W S‖) < 3 (Neumann series); only
        // larger updates (a mesh leaving contact) pay for the explicit inverse
        let update = norm1(m, |i, j| w[i] * self.s[i + m * j]);
        if !small_lu(m, &mut self.cap, &mut self.pivots) {
            return None;
        }
        let condition =
            if update < 0.5 { (1.0 + update) / (1.0 - update) } else { norm * self.inverse_norm1() };
        if condition.is_nan() || condition > max_condition {
            return None;
        }
        for (i, g) in columns.iter().enumerate().take(m) {
            self.t[i] = if w[i] == 0.0 { 0.0 } else { w[i] * dot(g.as_ref(), &self.y) };
        }
        small_solve(m, &self.cap, &self.pivots, &mut self.t);
        x.copy_from_slice(&self.y);
        for j in 0..m {
            let t = self.t[j];
            if t != 0.0 {
                for (xi, zi) in x.iter_mut().zip(&self.z[j * n..(j + 1) * n]) {
                    *xi -= t * zi;
                }
            }
        }
        Some(condition)
    }
}

impl Woodbury {
    /// ‖C⁻¹‖₁ of the factorised capacitance matrix C, column by column.
    fn inverse_norm1(&mut self) -> f64 {
        let m = self.rank;
        let mut norm = 0.0_f64;
        for j in 0..m {
            self.column.iter_mut().enumerate().for_each(|(i, c)| *c = if i == j { 1.0 } else { 0.0 });
            small_solve(m, &self.cap, &self.pivots, &mut self.column);
            norm = norm.max(self.column.iter().map(|c| c.abs()).sum());
        }
        norm
    }
}

/// LU factorisation with partial pivoting of the m × m column-major `a` in place (unit lower
/// factor below the diagonal, row interchanges in `pivots` as LAPACK's getrf). False when a pivot
/// is zero or not finite relative to the largest entry.
fn small_lu(m: usize, a: &mut [f64], pivots: &mut [usize]) -> bool {
    let scale = a.iter().fold(0.0_f64, |s, x| s.max(x.abs())).max(f64::MIN_POSITIVE);
    for k in 0..m {
        let p = (k..m).fold(k, |p, i| if a[i + m * k].abs() > a[p + m * k].abs() { i } else { p });
        let pivot = a[p + m * k];
        if !(pivot.is_finite() && pivot.abs() > scale * 1e-15) {
            return false;
        }
        pivots[k] = p;
        if p != k {
            for j in 0..m {
                a.swap(k + m * j, p + m * j);
            }
        }
        for i in k + 1..m {
            a[i + m * k] /= pivot;
        }
        for j in k + 1..m {
            let u = a[k + m * j];
            if u != 0.0 {
                for i in k + 1..m {
                    a[i + m * j] -= a[i + m * k] * u;
                }
            }
        }
    }
    true
}

/// Solves A x = b in place with the factors of [`small_lu`].
fn small_solve(m: usize, lu: &[f64], pivots: &[usize], b: &mut [f64]) {
    for (k, &p) in pivots.iter().enumerate().take(m) {
        b.swap(k, p);
    }
    for j in 0..m {
        let bj = b[j];
        for i in j + 1..m {
            b[i] -= lu[i + m * j] * bj;
        }
    }
    for j in (0..m).rev() {
        b[j] /= lu[j + m * j];
        let bj = b[j];
        for i in 0..j {
            b[i] -= lu[i + m * j] * bj;
        }
    }
}

fn dot(g: &[(usize, f64)], x: &[f64]) -> f64 {
    g.iter().map(|&(i, v)| v * x[i]).sum()
}

/// Largest absolute column sum of the m × m matrix with entries a(i, j).
fn norm1(m: usize, a: impl Fn(usize, usize) -> f64) -> f64 {
    (0..m).map(|j| (0..m).map(|i| a(i, j).abs()).sum::<f64>()).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{LuWorkspace, Matrix};

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    /// A diagonally dominant n × n matrix and m sparse columns of three entries each.
    fn problem(n: usize, m: usize, seed: &mut u64) -> (Matrix, Vec<Vec<(usize, f64)>>) {
        let mut a = Matrix::zeros(n, n);
        for j in 0..n {
            for i in 0..n {
                a.set(i, j, lcg(seed) + if i == j { n as f64 } else { 0.0 });
            }
        }
        let cols = (0..m).map(|j| (0..3).map(|k| ((j * 5 + k * 7) % n, lcg(seed) * 4.0)).collect()).collect();
        (a, cols)
    }

    // The Woodbury solve equals the solve with the updated matrix factorised directly. Both are
    // backward stable on a well-conditioned system (condition of A and of the capacitance matrix
    // ≈ 10), so they agree to a few hundred ulps: 1e-12 relative to ‖x‖∞.
    #[test]
    fn woodbury_equals_refactorising_the_updated_matrix() {
        let (n, m) = (12, 4);
        let mut seed = 7_u64;
        let (a0, cols) = problem(n, m, &mut seed);
        // weights: one removed-looking negative, one zero (its row is the identity), two positive
        let w = [-0.8, 0.0, 2.5, 7.0];
        let mut a = a0.clone();
        for (g, &wj) in cols.iter().zip(&w) {
            for &(i, gi) in g {
                for &(j, gj) in g {
                    a.add(i, j, wj * gi * gj);
                }
            }
        }
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut direct = b.clone();
        let mut lu = LuWorkspace::new(n);
        assert!(lu.factor(&a));
        lu.solve_in_place(&mut direct);
        let mut lu0 = DenseInverse::new(n);
        assert!(lu0.factor(&a0));
        let mut wb = Woodbury::new(n, m);
        for (j, g) in cols.iter().enumerate() {
            wb.set_column(&lu0, j, g);
        }
        wb.set_products(&cols, |_| true);
        let mut x = b.clone();
        let cond = wb.solve(&mut lu0, &cols, &w, 1e8, &mut x).expect("well conditioned");
        assert!(cond < 1e3, "capacitance condition {cond}");
        let scale = direct.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        for (xi, di) in x.iter().zip(&direct) {
            assert!((xi - di).abs() <= 1e-12 * scale, "{xi} vs {di}");
        }
    }

    // Removing a column that J₀ holds exactly (w = −1 on g with J₀ = D + g gᵀ, D singular along
    // g's support) leaves J singular: the capacitance matrix is then singular too, and the solve
    // refuses instead of returning garbage.
    #[test]
    fn an_update_that_makes_the_matrix_singular_is_refused() {
        let n = 3;
        let mut a0 = Matrix::zeros(n, n);
        a0.set(0, 0, 1.0);
        a0.set(1, 1, 1.0);
        // D = diag(1, 1, 0) plus g gᵀ with g = e₂
        a0.set(2, 2, 1.0);
        let cols = vec![vec![(2_usize, 1.0)]];
        let mut lu0 = DenseInverse::new(n);
        assert!(lu0.factor(&a0));
        let mut wb = Woodbury::new(n, 1);
        wb.set_column(&lu0, 0, &cols[0]);
        wb.set_products(&cols, |_| true);
        let mut x = vec![1.0, 2.0, 3.0];
        assert!(wb.solve(&mut lu0, &cols, &[-1.0], 1e8, &mut x).is_none());
        assert_eq!(x, vec![1.0, 2.0, 3.0], "x is left untouched");
    }
}
