//! The rotating carrier frame (PLANETARY.md §4.1): translations of every body are carrier-frame
//! components, which adds per body j, on (x_j, y_j), the Coriolis (gyroscopic) block
//! `Ω_j G_j = Ω_j [[0, −2m_j], [2m_j, 0]]` (skew) to the damping and the centripetal softening
//! `−Ω_j² K_Ω,j = −Ω_j² diag(m_j, m_j)` to the stiffness. The constant centrifugal force on the
//! planets, `m_q Ω_c² a_n e_r,n`, is a load.

use super::Body;
use crate::math::Matrix;

/// Frame speed of every body (the speed Ω_f(j) of the carrier its set turns with) [rad/s].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CarrierFrame {
    /// Ω_f(j) per body, in body order [rad/s].
    pub body_speed_rad_per_s: Vec<f64>,
}

impl CarrierFrame {
    /// True when no body's frame turns.
    pub fn is_fixed(&self) -> bool {
        self.body_speed_rad_per_s.iter().all(|&w| w == 0.0)
    }

    /// Adds Ω G to `c` and −Ω² K_Ω to `k` for every body with kept x and y.
    pub fn add_terms(&self, bodies: &[Body], k: &mut Matrix, c: &mut Matrix) {
        for (b, &w) in bodies.iter().zip(&self.body_speed_rad_per_s) {
            if let (Some(x), Some(y), true) = (b.dofs[1], b.dofs[2], w != 0.0) {
                let m = b.mass_kg;
                k.add(x, x, -w * w * m);
                k.add(y, y, -w * w * m);
                c.add(x, y, -2.0 * m * w);
                c.add(y, x, 2.0 * m * w);
            }
        }
    }

    /// out += Ω G q̇ − Ω² K_Ω q: the frame terms of the internal force (the same terms
    /// [`CarrierFrame::add_terms`] puts into the matrices), allocation-free.
    pub fn add_force(&self, bodies: &[Body], q: &[f64], v: &[f64], out: &mut [f64]) {
        for (b, &w) in bodies.iter().zip(&self.body_speed_rad_per_s) {
            if let (Some(x), Some(y), true) = (b.dofs[1], b.dofs[2], w != 0.0) {
                let m = b.mass_kg;
                out[x] += -w * w * m * q[x] - 2.0 * m * w * v[y];
                out[y] += -w * w * m * q[y] + 2.0 * m * w * v[x];
            }
        }
    }

    /// The gyroscopic matrix G (without Ω) of `bodies` over `n` DOFs: skew, 2m on (y, x).
    pub fn gyroscopic(bodies: &[Body], n: usize) -> Matrix {
        let mut g = Matrix::zeros(n, n);
        for b in bodies {
            if let (Some(x), Some(y)) = (b.dofs[1], b.dofs[2]) {
                g.add(x, y, -2.0 * b.mass_kg);
                g.add(y, x, 2.0 * b.mass_kg);
            }
        }
        g
    }

    /// The diagonal of K_Ω (without Ω²) over `n` DOFs: m on x and y of every body.
    pub fn centripetal(bodies: &[Body], n: usize) -> Vec<f64> {
        let mut d = vec![0.0; n];
        for b in bodies {
            for i in [b.dofs[1], b.dofs[2]].into_iter().flatten() {
                d[i] = b.mass_kg;
            }
        }
        d
    }
}
