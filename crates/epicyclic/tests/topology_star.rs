//! Oracle P1 (PLANETARY.md §1.6): the MODEL.md star train lowered into the general topology
//! (carrier held rigid in every DOF, compound planets on a coupling, bearings to the held
//! carrier) gives the identical system and results.

use epicyclic::assembly::{assemble, assemble_topology, System};
use epicyclic::math::Matrix;
use epicyclic::model::{lower_star, preset};
use epicyclic::{RunOptions, SteadyState};

fn both(name: &str) -> (System, System) {
    let train = preset(name).expect("preset").validate().expect("valid");
    (assemble(&train).expect("assembles"), assemble_topology(&lower_star(&train)))
}

/// max |A − B| / max |A| (0 for identical matrices).
fn rel_diff(a: &Matrix, b: &Matrix) -> f64 {
    let mut d: f64 = 0.0;
    for i in 0..a.rows() {
        for j in 0..a.cols() {
            d = d.max((a.get(i, j) - b.get(i, j)).abs());
        }
    }
    d / a.max_abs()
}

fn sorted(g: &epicyclic::assembly::SparseVector) -> Vec<(usize, f64)> {
    let mut e = g.entries.clone();
    e.sort_by_key(|x| x.0);
    e
}

/// M, K, C, F0 and every mesh vector and error agree entry by entry. The two builders sum the
/// same products in a different order (bearings on e_r, e_t instead of x, y supports), so the
/// tolerance is the round-off of one addition, 1e-15 relative (the prototype saw 2e-16, 2.9e-16).
#[test]
fn the_star_presets_lowered_into_the_topology_give_the_same_matrices_and_mesh_vectors() {
    for name in ["paper", "symmetric20", "paper-compat", "adams-verification"] {
        let (star, topo) = both(name);
        assert_eq!(star.dof_count(), topo.dof_count(), "{name}: DOF count");
        assert_eq!(star.mass, topo.mass, "{name}: M");
        let names: Vec<String> = (0..star.dof_count()).map(|i| star.dof_name(i)).collect();
        let names_t: Vec<String> = (0..topo.dof_count()).map(|i| topo.dof_name(i)).collect();
        assert_eq!(names, names_t, "{name}: DOF order");
        for (what, a, b) in [
            ("K", &star.stiffness, &topo.stiffness),
            ("C", &star.damping, &topo.damping),
            ("K_s", &star.stiffness_structural, &topo.stiffness_structural),
        ] {
            let d = rel_diff(a, b);
            assert!(d <= 1e-15, "{name}: {what} differs by {d:e} relative");
        }
        assert_eq!(topo.stiffness.asymmetry(), 0.0, "{name}: K exactly symmetric");
        let (f, ft) = (star.load_vector(), topo.load_vector());
        let scale = f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(f.iter().zip(&ft).all(|(a, b)| (a - b).abs() <= 1e-15 * scale), "{name}: F0");
        assert_eq!(star.meshes.len(), topo.meshes.len());
        for (m, mt) in star.meshes.iter().zip(&topo.meshes) {
            assert_eq!((m.stage, m.star), (mt.stage, mt.star), "{name}: mesh order");
            for ((i, a), (j, b)) in sorted(&m.g).into_iter().zip(sorted(&mt.g)) {
                assert!(i == j && (a - b).abs() <= 1e-15, "{name} {}: g[{i}] {a} vs g[{j}] {b}", m.name);
            }
            let e = (m.error.constant_m - mt.error.constant_m).abs();
            assert!(e <= 1e-15 * m.error.constant_m.abs().max(1e-9), "{name} {}: constant error", m.name);
            assert_eq!(m.variation.teeth_factor, mt.variation.teeth_factor);
            assert_eq!(m.output_arm_m, mt.output_arm_m, "{name}: output arm");
            let ratio = |s: &System, h: &epicyclic::assembly::Harmonic| s.rotors[h.rotor].ratio();
            for h in &m.error.harmonics {
                let ht = mt
                    .error
                    .harmonics
                    .iter()
                    .find(|x| ratio(&topo, x) == ratio(&star, h))
                    .expect("same rotor speed");
                assert!((h.re - ht.re).abs() <= 1e-20 && (h.im - ht.im).abs() <= 1e-20, "{name}: phasor");
            }
        }
        for (s, st) in star.stages.iter().zip(&topo.stages) {
            let d = (s.nominal_force_n - st.nominal_force_n).abs() / s.nominal_force_n;
            assert!(d <= 1e-14, "{name}: nominal force {} vs {}", s.nominal_force_n, st.nominal_force_n);
        }
    }
}

/// O16 through the general path: stage LSC 1.2649239 in both stages (printed digits, 5e-8), and
/// mesh forces equal to the direct path to 1e-14 F̄ (prototype 2.5e-15).
#[test]
fn the_default_star_through_the_topology_gives_the_papers_load_sharing() {
    let (star, topo) = both("paper");
    let a = SteadyState::of(&star, RunOptions::default()).expect("solves");
    let b = SteadyState::of(&topo, RunOptions::default()).expect("solves");
    for s in &b.sharing.stages {
        assert!((s.lsc - 1.2649239).abs() < 5e-8, "{}: {}", s.name, s.lsc);
    }
    let fbar = star.stages[0].nominal_force_n;
    for (fa, fb) in a.mesh_forces_n.iter().zip(&b.mesh_forces_n) {
        for (x, y) in fa.iter().zip(fb) {
            assert!((x - y).abs() <= 1e-14 * fbar, "{x} vs {y}");
        }
    }
}
