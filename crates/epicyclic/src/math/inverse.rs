//! The explicit inverse of a small matrix that is solved with many times.
//!
//! The Newton matrices of HHT-α are factorised once per step size and then solved with at every
//! step (n = 32 for three stars). At that size a general solver's dispatch, blocking and
//! permutation checks cost several times the 2n² flops of its two triangular solves, and even
//! plain substitution spends most of its time in the short columns of the triangles. Solving with
//! the inverse is one matrix–vector product over full columns, which the compiler vectorises. The
//! inverse is formed column by column from the LU factors of [`LuWorkspace`] (partial pivoting),
//! so each of its columns carries the forward error of one LU solve, ≈ κ(A) ε; the product adds
//! n ε ‖A⁻¹‖ ‖b‖, the same order. For the mass-dominated Newton matrices (κ ≈ 10³) that is
//! ≈ 1e-13 relative: the paths agree to round-off (tests compare them on the full model). Sparse
//! right-hand sides (the mesh columns g of a low-rank update) cost n per entry.

use super::{LuWorkspace, Matrix};

/// The inverse of an n × n matrix. Nothing allocates after [`DenseInverse::new`].
pub struct DenseInverse {
    n: usize,
    lu: LuWorkspace,
    /// A⁻¹ column-major: entry (i, j) at i + n j.
    inv: Vec<f64>,
    work: Vec<f64>,
    /// The vector instruction set of this CPU.
    arch: pulp::Arch,
}

impl DenseInverse {
    /// Workspace for n × n systems.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            lu: LuWorkspace::new(n),
            inv: vec![0.0; n * n],
            work: vec![0.0; n],
            arch: pulp::Arch::new(),
        }
    }

    /// Factorises `a` and forms its inverse. False when `a` is singular to working precision (as
    /// [`LuWorkspace::factor`]); the workspace is then unusable until the next successful call.
    pub fn factor(&mut self, a: &Matrix) -> bool {
        if !self.lu.factor(a) {
            return false;
        }
        let n = self.n;
        for j in 0..n {
            self.work.iter_mut().enumerate().for_each(|(i, w)| *w = if i == j { 1.0 } else { 0.0 });
            self.lu.solve_in_place(&mut self.work);
            self.inv[n * j..n * (j + 1)].copy_from_slice(&self.work);
        }
        true
    }

    /// x ← A⁻¹ x (`x` holds b on entry).
    pub fn solve_in_place(&mut self, x: &mut [f64]) {
        // compiled once per instruction set and chosen at run time (AVX2 where the CPU has it)
        self.arch.dispatch(MatVec { a: &self.inv, x, out: &mut self.work });
        x.copy_from_slice(&self.work);
    }

    /// out = A⁻¹ g for a sparse g given as (index, value) pairs.
    pub fn solve_sparse(&self, g: &[(usize, f64)], out: &mut [f64]) {
        let n = self.n;
        out.iter_mut().for_each(|o| *o = 0.0);
        for &(k, v) in g {
            for (o, a) in out.iter_mut().zip(&self.inv[n * k..n * (k + 1)]) {
                *o += a * v;
            }
        }
    }
}

/// out = A x for the column-major A, as a [`pulp::WithSimd`] operation.
struct MatVec<'a> {
    a: &'a [f64],
    x: &'a [f64],
    out: &'a mut [f64],
}

impl pulp::WithSimd for MatVec<'_> {
    type Output = ();

    /// Column by column, four at a time: out_i = (((out_i + a_i0 x_0) + a_i1 x_1) + …). Every
    /// out_i sums in the column order whatever the vector width (the vectors run over i), so
    /// every instruction set gives the same bits.
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        let Self { a, x, out } = self;
        let n = out.len();
        out.iter_mut().for_each(|o| *o = 0.0);
        let blocks = a.chunks_exact(4 * n);
        let rest = blocks.remainder();
        for (columns, xs) in blocks.zip(x.chunks_exact(4)) {
            let (c0, c) = columns.split_at(n);
            let (c1, c) = c.split_at(n);
            let (c2, c3) = c.split_at(n);
            let (x0, x1, x2, x3) = (xs[0], xs[1], xs[2], xs[3]);
            for ((((o, p), q), r), s) in out.iter_mut().zip(c0).zip(c1).zip(c2).zip(c3) {
                *o = *o + p * x0 + q * x1 + r * x2 + s * x3;
            }
        }
        for (column, &xj) in rest.chunks_exact(n).zip(&x[x.len() - x.len() % 4..]) {
            for (o, p) in out.iter_mut().zip(column) {
                *o += p * xj;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random(n: usize, diagonal: f64, seed: &mut u64) -> Matrix {
        let mut a = Matrix::zeros(n, n);
        for j in 0..n {
            for i in 0..n {
                *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let r = (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                a.set(i, j, r + if i == j { diagonal } else { 0.0 });
            }
        }
        a
    }

    // Solving with the inverse and with the LU factors it was formed from agree to the forward
    // error of either, ≈ κ ε: on a random 19 × 19 system with a weak diagonal (pivoting happens,
    // κ ≈ 10²–10³) that is below 1e-12 of ‖x‖∞, where a wrong row order or transposed inverse
    // would miss by O(1). 19 is not a multiple of 4, so the columns outside the blocks of four
    // are covered too.
    #[test]
    fn inverse_solve_equals_the_lu_solve() {
        let n = 19;
        let a = random(n, 0.3, &mut 99_u64);
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos()).collect();
        let mut ws = LuWorkspace::new(n);
        assert!(ws.factor(&a));
        let mut reference = b.clone();
        ws.solve_in_place(&mut reference);
        let mut inv = DenseInverse::new(n);
        assert!(inv.factor(&a));
        let mut x = b.clone();
        inv.solve_in_place(&mut x);
        let scale = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (xi, ri) in x.iter().zip(&reference) {
            assert!((xi - ri).abs() <= 1e-12 * scale, "{xi} vs {ri}");
        }
        // a sparse right-hand side gives the same as its dense form
        let g = [(3_usize, 2.0), (11, -0.5)];
        let mut dense = vec![0.0; n];
        dense[3] = 2.0;
        dense[11] = -0.5;
        inv.solve_in_place(&mut dense);
        let mut sparse = vec![0.0; n];
        inv.solve_sparse(&g, &mut sparse);
        for (s, d) in sparse.iter().zip(&dense) {
            assert!((s - d).abs() <= 1e-14 * d.abs().max(1.0), "{s} vs {d}");
        }
    }

    #[test]
    fn a_singular_matrix_is_refused() {
        let mut a = Matrix::zeros(2, 2);
        a.set(0, 0, 1.0);
        a.set(0, 1, 2.0);
        a.set(1, 0, 2.0);
        a.set(1, 1, 4.0);
        assert!(!DenseInverse::new(2).factor(&a));
    }
}
