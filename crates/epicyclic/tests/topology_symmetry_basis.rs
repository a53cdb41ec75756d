//! P7 (PLANETARY.md §8.1, §11): the symmetry-adapted real basis block-diagonalises K and M of
//! `lin-parker-1999` with N = 4, 5, 6 equally spaced planets.
//!
//! Basis: the central members' u (harmonic k = 0) and x, y (k = 1); for every planet-local DOF
//! (u, ζ radial, η tangential) the patterns Σ_n cos(kψ_n) e_n and Σ_n sin(kψ_n) e_n for
//! k = 0..⌊N/2⌋ (the sine pattern vanishes for k = 0 and k = N/2), normalised. Cyclic symmetry
//! makes every entry of Bᵀ K B and Bᵀ M B between different k vanish in exact arithmetic.

use epicyclic::assembly::{assemble_topology, BodyRole, System};
use epicyclic::math::Matrix;
use epicyclic::model::{topology_preset, Topology};

/// One basis vector (dense) and its harmonic k.
struct Mode {
    k: usize,
    v: Vec<f64>,
}

fn unit(n: usize, entries: &[(usize, f64)]) -> Vec<f64> {
    let mut v = vec![0.0; n];
    for &(i, c) in entries {
        v[i] += c;
    }
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.iter().map(|x| x / norm).collect()
}

fn basis(system: &System, topo: &Topology) -> Vec<Mode> {
    let n = system.dof_count();
    let psi = &topo.planet_sets[0].angles_rad;
    let planets = psi.len();
    let mut out = Vec::new();
    let mut planet_dofs = vec![[0usize; 3]; planets];
    for b in &system.bodies {
        let d = |l: usize| b.dofs[l].expect("planar u, x, y kept");
        match b.role {
            BodyRole::Planet { planet, .. } => planet_dofs[planet] = [d(0), d(1), d(2)],
            _ => {
                out.push(Mode { k: 0, v: unit(n, &[(d(0), 1.0)]) });
                out.push(Mode { k: 1, v: unit(n, &[(d(1), 1.0)]) });
                out.push(Mode { k: 1, v: unit(n, &[(d(2), 1.0)]) });
            }
        }
    }
    for k in 0..=planets / 2 {
        for sine in [false, true] {
            if sine && (k == 0 || 2 * k == planets) {
                continue;
            }
            let pattern = |x: f64| if sine { x.sin() } else { x.cos() };
            for local in 0..3 {
                let mut e = Vec::new();
                for (p, &a) in psi.iter().enumerate() {
                    let w = pattern(k as f64 * a);
                    let [u, x, y] = planet_dofs[p];
                    match local {
                        0 => e.push((u, w)),
                        1 => e.extend([(x, w * a.cos()), (y, w * a.sin())]),
                        _ => e.extend([(x, -w * a.sin()), (y, w * a.cos())]),
                    }
                }
                out.push(Mode { k, v: unit(n, &e) });
            }
        }
    }
    assert_eq!(out.len(), n, "the basis spans every DOF");
    out
}

/// max over pairs of different harmonics of |bᵢᵀ A bⱼ|, relative to max |A|.
fn off_block(a: &Matrix, basis: &[Mode]) -> f64 {
    let n = a.rows();
    let av: Vec<Vec<f64>> =
        basis.iter().map(|b| (0..n).map(|i| (0..n).map(|j| a.get(i, j) * b.v[j]).sum()).collect()).collect();
    let mut worst: f64 = 0.0;
    for bi in basis {
        for (bj, abj) in basis.iter().zip(&av) {
            if bi.k != bj.k {
                let x: f64 = bi.v.iter().zip(abj).map(|(p, q)| p * q).sum();
                worst = worst.max(x.abs());
            }
        }
    }
    worst / a.max_abs()
}

/// The tolerance 1e-14 is P7's: the cancellations are exact in exact arithmetic; round-off of
/// sums of N terms of cos kψ_n (ψ_n = 2π n/N rounded) stays near 1e-16 (the prototype: 8e-16).
/// A basis pattern with the wrong k (a sign or angle error in the mesh vectors) gives O(1).
#[test]
fn p7_symmetry_adapted_basis_block_diagonalises_k_and_m() {
    for planets in [4, 5, 6] {
        let spec = topology_preset("lin-parker-1999")
            .expect("preset")
            .expect("spec")
            .with_override("planet_set[0].count", &planets.to_string())
            .expect("count");
        let topo = spec.validate().expect("valid");
        let system = assemble_topology(&topo);
        let b = basis(&system, &topo);
        let mut mass = Matrix::zeros(system.dof_count(), system.dof_count());
        for (i, m) in system.mass.iter().enumerate() {
            mass.set(i, i, *m);
        }
        let (k, m) = (off_block(&system.stiffness, &b), off_block(&mass, &b));
        eprintln!("N = {planets}: off-block K {k:e}, M {m:e}");
        assert!(k <= 1e-14, "N = {planets}: K off-block {k:e}");
        assert!(m <= 1e-14, "N = {planets}: M off-block {m:e}");
        // the check can fail: the central x, y put in harmonic 0 couple to the k = 1 planet
        // patterns through the meshes and bearings, an O(1) off-block term
        let mut wrong = basis(&system, &topo);
        for w in wrong.iter_mut().take(9).filter(|w| w.k == 1) {
            w.k = 0;
        }
        let control = off_block(&system.stiffness, &wrong);
        assert!(control > 1e-3, "N = {planets}: control {control:e}");
    }
}
