//! Error excitation of the meshes (MODEL.md §5): each error is an equivalent translation of a
//! body's tooth set, projected on the mesh exactly like the body's own (x, y) displacement,
//! i.e. through the x, y entries of the mesh vector g.
//!
//! A body error vector that turns with the body at angle Θ_r(t) + γ contributes
//! `E (g_x cos(Θ+γ) + g_y sin(Θ+γ)) = Im(P e^{iΘ})` with the phasor `P = E (g_y + i g_x) e^{iγ}`.
//! A mesh error is therefore a constant plus one phasor per rotating frame:
//! `e(t) = e₀ + Σ_r Im(P_r e^{iΘ_r(t)})` and `ė(t) = Σ_r Ω_r Re(P_r e^{iΘ_r(t)})`.

/// A rotating frame whose nominal angle is Θ_r = (num/den) Θ_input.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Rotor {
    /// Name (`ring`, `stars`, `sun`).
    pub name: String,
    /// Numerator of the signed speed ratio Ω_r / Ω_input.
    pub ratio_num: i64,
    /// Denominator (> 0) of the speed ratio.
    pub ratio_den: i64,
}

impl Rotor {
    /// Signed speed ratio Ω_r / Ω_input.
    pub fn ratio(&self) -> f64 {
        self.ratio_num as f64 / self.ratio_den as f64
    }
}

/// One harmonic of a mesh error: `Im((re + i im) e^{iΘ_rotor})` [m].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Harmonic {
    /// Rotating frame index.
    pub rotor: usize,
    /// Real part of the phasor [m] (the coefficient of sin Θ).
    pub re: f64,
    /// Imaginary part of the phasor [m] (the coefficient of cos Θ).
    pub im: f64,
}

/// Cumulative error of one mesh along its normal, positive = interference.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct MeshError {
    /// Constant part e₀ [m] (installation, base pitch, profile, direct offset).
    pub constant_m: f64,
    /// One harmonic per rotating frame that carries an error.
    pub harmonics: Vec<Harmonic>,
}

impl MeshError {
    /// Adds the projection of a body error vector of length `amplitude_m` at angle
    /// `Θ_rotor + phase_rad`, seen through the mesh-vector entries (g_x, g_y) of that body.
    pub fn add_rotating(&mut self, rotor: usize, amplitude_m: f64, phase_rad: f64, gx: f64, gy: f64) {
        if amplitude_m == 0.0 {
            return;
        }
        let (s, c) = phase_rad.sin_cos();
        // P = E (g_y + i g_x)(cos γ + i sin γ)
        let re = amplitude_m * (gy * c - gx * s);
        let im = amplitude_m * (gy * s + gx * c);
        match self.harmonics.iter_mut().find(|h| h.rotor == rotor) {
            Some(h) => {
                h.re += re;
                h.im += im;
            }
            None => self.harmonics.push(Harmonic { rotor, re, im }),
        }
    }

    /// Adds the projection of a body error vector fixed in space (installation error).
    pub fn add_fixed(&mut self, amplitude_m: f64, angle_rad: f64, gx: f64, gy: f64) {
        let (s, c) = angle_rad.sin_cos();
        self.constant_m += amplitude_m * (gx * c + gy * s);
    }
}
