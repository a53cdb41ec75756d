//! Reusable LU factorisation for hot loops: the matrix storage, the permutation and faer's scratch
//! memory are allocated once, so refactorising and solving allocate nothing.

use super::Matrix;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{Mat, MatMut, Par};

/// Preallocated LU (partial pivoting) of an n × n matrix.
pub struct LuWorkspace {
    n: usize,
    lu: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    scratch: MemBuffer,
    factored: bool,
}

impl LuWorkspace {
    /// Workspace for n × n systems.
    pub fn new(n: usize) -> Self {
        let req = factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default())
            .or(solve::solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq));
        Self {
            n,
            lu: Mat::zeros(n, n),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            scratch: MemBuffer::new(req),
            factored: false,
        }
    }

    /// Factorises `a` (copied into the workspace). Returns false when a pivot is zero or not
    /// finite (the matrix is singular to working precision); the workspace is then unusable until
    /// the next successful factorisation.
    pub fn factor(&mut self, a: &Matrix) -> bool {
        let n = self.n;
        for j in 0..n {
            for i in 0..n {
                self.lu[(i, j)] = a.get(i, j);
            }
        }
        let stack = MemStack::new(&mut self.scratch);
        factor::lu_in_place(
            self.lu.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        let scale = a.max_abs().max(f64::MIN_POSITIVE);
        self.factored = (0..n).all(|i| {
            let d = self.lu[(i, i)];
            d.is_finite() && d.abs() > scale * 1e-15
        });
        self.factored
    }

    /// Solves A x = b in place with the last factorisation (`x` holds b on entry).
    pub fn solve_in_place(&mut self, x: &mut [f64]) {
        debug_assert!(self.factored, "solve before a successful factorisation");
        let n = self.n;
        // SAFETY-free: the permutation arrays were written by `lu_in_place` and are consistent.
        let perm = PermRef::new_checked(&self.perm, &self.perm_inv, n);
        let stack = MemStack::new(&mut self.scratch);
        let rhs = MatMut::from_column_major_slice_mut(x, n, 1);
        solve::solve_in_place(self.lu.as_ref(), self.lu.as_ref(), perm, rhs, Par::Seq, stack);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn workspace_matches_the_allocating_lu_on_a_random_system() {
        let n = 7;
        let mut a = Matrix::zeros(n, n);
        let mut seed = 12345_u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for j in 0..n {
            for i in 0..n {
                a.set(i, j, rnd() + if i == j { 0.1 } else { 0.0 });
            }
        }
        let b: Vec<f64> = (0..n).map(|i| i as f64 - 2.0).collect();
        let mut ws = LuWorkspace::new(n);
        assert!(ws.factor(&a));
        let mut x = b.clone();
        ws.solve_in_place(&mut x);
        let mut ax = vec![0.0; n];
        a.mul_vec_into(&x, &mut ax);
        // residual at round-off level relative to ‖A‖‖x‖
        let scale = a.max_abs() * x.iter().fold(0.0_f64, |m, v| m.max(v.abs())) * n as f64;
        for (r, bi) in ax.iter().zip(&b) {
            assert!((r - bi).abs() <= 1e-13 * scale.max(1.0), "{r} vs {bi}");
        }
    }
}
