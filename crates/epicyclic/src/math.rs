//! Dense linear algebra behind a small interface.
//!
//! The systems here are small (n = 8 + 8N, 32 for three stars), so dense storage and direct
//! factorisations are the right tool. The backend is `faer`; its types stay inside this module so
//! the public API of the library only shows [`Matrix`] and plain slices.

mod inverse;
mod lowrank;
mod workspace;
pub use inverse::DenseInverse;
pub use lowrank::Woodbury;
pub use workspace::LuWorkspace;

use faer::linalg::solvers::Solve;
use faer::{MatRef, Side};

/// A dense real matrix stored column-major (`data[i + j * rows]` is entry (i, j)).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Matrix {
    /// An all-zero `rows × cols` matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self { rows, cols, data: vec![0.0; rows * cols] }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Entry (i, j).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.data[i + j * self.rows]
    }

    /// Adds `v` to entry (i, j).
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        self.data[i + j * self.rows] += v;
    }

    /// Sets entry (i, j).
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        self.data[i + j * self.rows] = v;
    }

    /// Copies `other` into `self` without reallocating (same shape required).
    pub fn copy_from(&mut self, other: &Matrix) {
        debug_assert_eq!((self.rows, self.cols), (other.rows, other.cols));
        self.data.copy_from_slice(&other.data);
    }

    /// Column-major entries.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// Rows as nested vectors (for serialisation and inspection).
    pub fn to_rows(&self) -> Vec<Vec<f64>> {
        (0..self.rows).map(|i| (0..self.cols).map(|j| self.get(i, j)).collect()).collect()
    }

    /// `out = self · x`.
    pub fn mul_vec_into(&self, x: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        for (j, &xj) in x.iter().enumerate().take(self.cols) {
            if xj == 0.0 {
                continue;
            }
            let col = &self.data[j * self.rows..(j + 1) * self.rows];
            for (o, &a) in out.iter_mut().zip(col) {
                *o += a * xj;
            }
        }
    }

    /// Largest |A_ij − A_ji|: zero for an exactly symmetric matrix.
    pub fn asymmetry(&self) -> f64 {
        let mut worst: f64 = 0.0;
        for i in 0..self.rows {
            for j in 0..self.cols.min(self.rows) {
                worst = worst.max((self.get(i, j) - self.get(j, i)).abs());
            }
        }
        worst
    }

    /// Largest |A_ij|.
    pub fn max_abs(&self) -> f64 {
        self.data.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    fn as_faer(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.data, self.rows, self.cols)
    }
}

/// LU factorisation (partial pivoting) of a square matrix, reusable for many right-hand sides.
pub struct Lu {
    lu: faer::linalg::solvers::PartialPivLu<f64>,
    n: usize,
}

impl Lu {
    /// Factorises `a`. Returns `None` when a pivot is zero or the factors are not finite.
    pub fn new(a: &Matrix) -> Option<Self> {
        let lu = a.as_faer().partial_piv_lu();
        let u = lu.U();
        let n = a.rows;
        let scale = a.max_abs().max(f64::MIN_POSITIVE);
        for i in 0..n {
            let d = u[(i, i)];
            if !d.is_finite() || d.abs() <= scale * 1e-15 {
                return None;
            }
        }
        Some(Self { lu, n })
    }

    /// Solves `A x = b` in place (`x` holds `b` on entry).
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let m = faer::MatMut::from_column_major_slice_mut(x, self.n, 1);
        self.lu.solve_in_place(m);
    }
}

/// True when the symmetric matrix `a` admits a Cholesky factorisation (is positive definite).
pub fn is_positive_definite(a: &Matrix) -> bool {
    a.as_faer().llt(Side::Lower).is_ok()
}

/// 2-norm condition number of a symmetric positive-definite matrix (ratio of extreme eigenvalues).
pub fn spd_condition_number(a: &Matrix) -> Option<f64> {
    let ev = a.as_faer().self_adjoint_eigenvalues(Side::Lower).ok()?;
    let lo = *ev.first()?;
    let hi = *ev.last()?;
    (lo > 0.0).then(|| hi / lo)
}

/// Eigen-decomposition of a symmetric matrix: eigenvalues ascending and the matching orthonormal
/// eigenvectors as columns of a [`Matrix`].
pub fn symmetric_eigen(a: &Matrix) -> Option<(Vec<f64>, Matrix)> {
    let evd = a.as_faer().self_adjoint_eigen(Side::Lower).ok()?;
    let n = a.rows;
    let s = evd.S();
    let values: Vec<f64> = (0..n).map(|i| s[i]).collect();
    let u = evd.U();
    let mut vectors = Matrix::zeros(n, n);
    for j in 0..n {
        for i in 0..n {
            vectors.set(i, j, u[(i, j)]);
        }
    }
    Some((values, vectors))
}

/// A complex number as a plain (re, im) pair, so no backend type leaks into the public API.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// Modulus |z|.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// Squared modulus |z|².
    pub fn norm_sqr(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
}

/// Eigen-decomposition of a general (non-symmetric) real square matrix: A v_j = λ_j v_j.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralEigen {
    /// Eigenvalues λ_j; complex ones come in conjugate pairs, real ones have `im == 0` exactly.
    pub values: Vec<Complex>,
    /// Right eigenvectors v_j, one `Vec` per eigenvalue (unit 2-norm, arbitrary complex phase).
    pub vectors: Vec<Vec<Complex>>,
}

/// Eigenvalues and right eigenvectors of a general real square matrix (real Schur form and
/// back-substitution). Returns `None` when the iteration fails or the result is not finite.
pub fn general_eigen(a: &Matrix) -> Option<GeneralEigen> {
    if a.rows != a.cols {
        return None;
    }
    let evd = a.as_faer().eigen().ok()?;
    let n = a.rows;
    let (s, u) = (evd.S(), evd.U());
    let values: Vec<Complex> = (0..n).map(|j| Complex { re: s[j].re, im: s[j].im }).collect();
    let vectors: Vec<Vec<Complex>> =
        (0..n).map(|j| (0..n).map(|i| Complex { re: u[(i, j)].re, im: u[(i, j)].im }).collect()).collect();
    let finite = values.iter().chain(vectors.iter().flatten()).all(|z| z.re.is_finite() && z.im.is_finite());
    finite.then_some(GeneralEigen { values, vectors })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_solves_a_known_system() {
        // [[4,1],[2,3]] x = [1,2] has the solution x = [0.1, 0.6].
        let mut a = Matrix::zeros(2, 2);
        a.set(0, 0, 4.0);
        a.set(0, 1, 1.0);
        a.set(1, 0, 2.0);
        a.set(1, 1, 3.0);
        let lu = Lu::new(&a).expect("regular");
        let mut x = [1.0, 2.0];
        lu.solve_in_place(&mut x);
        assert!((x[0] - 0.1).abs() < 1e-15 && (x[1] - 0.6).abs() < 1e-15);
    }

    #[test]
    fn singular_matrix_is_refused() {
        let a = Matrix::zeros(3, 3);
        assert!(Lu::new(&a).is_none());
    }

    #[test]
    fn general_eigen_finds_a_rotation_pair() {
        // [[0, 1], [-4, 0]] has eigenvalues ±2i (an undamped oscillator with ω = 2); exact in
        // binary, so 1e-14 only allows for the Schur iteration's round-off.
        let mut a = Matrix::zeros(2, 2);
        a.set(0, 1, 1.0);
        a.set(1, 0, -4.0);
        let evd = general_eigen(&a).expect("converges");
        let mut im: Vec<f64> = evd.values.iter().map(|z| z.im).collect();
        im.sort_by(f64::total_cmp);
        assert!((im[0] + 2.0).abs() < 1e-14 && (im[1] - 2.0).abs() < 1e-14);
        assert!(evd.values.iter().all(|z| z.re.abs() < 1e-14));
    }
}
