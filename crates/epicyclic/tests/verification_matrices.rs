//! MODEL.md §11, oracles O1 and O1b: structure of the assembled matrices and agreement of the
//! nonlinear residual form (§4.7) with the matrix form (§4.1).

use epicyclic::assembly::{assemble, System};
use epicyclic::math::{is_positive_definite, spd_condition_number};
use epicyclic::model::{preset, AnchorMode, PerStar, TrainSpec};

const ANCHORS: [AnchorMode; 3] = [AnchorMode::SunAnchored, AnchorMode::RingAnchored, AnchorMode::PaperCompat];

fn system_of(spec: &TrainSpec) -> System {
    let train = spec.validate().expect("valid model");
    assemble(&train).expect("assembles")
}

fn paper_with(anchor: AnchorMode) -> TrainSpec {
    let mut spec = preset("paper").expect("preset");
    spec.anchor = anchor;
    spec
}

/// splitmix64: a small deterministic generator, so the random points are reproducible.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform on [-1, 1).
    fn symmetric(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

// O1: K and C are assembled only from k g gᵀ terms (§4.1), so they must be *exactly* symmetric,
// bit for bit, in every anchor mode: ‖K − Kᵀ‖_max = 0. Tolerance 0 because symmetric assembly
// makes the (i, j) and (j, i) entries the same sums of the same products in the same order.
// (This test caught `s * gi * gj`, which evaluates (s·g_i)·g_j for (i, j) but (s·g_j)·g_i for
// (j, i) and differed in the last bit; `add_outer` now forms s·(g_i·g_j).)
#[test]
fn stiffness_and_damping_matrices_are_exactly_symmetric() {
    for anchor in ANCHORS {
        let system = system_of(&paper_with(anchor));
        let n = system.dof_count();
        assert_eq!(n, 32, "8 + 8N DOFs for N = 3");
        for (name, m) in [("K", &system.stiffness), ("C", &system.damping)] {
            assert_eq!((m.rows(), m.cols()), (n, n));
            for i in 0..n {
                for j in 0..n {
                    let (a, b) = (m.get(i, j), m.get(j, i));
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "{anchor:?}: {name}[{i},{j}] = {a:e} ≠ {name}[{j},{i}] = {b:e}"
                    );
                }
            }
            assert_eq!(m.asymmetry(), 0.0, "{anchor:?}: {name}");
            assert!(m.max_abs() > 0.0, "{anchor:?}: {name} is not empty");
        }
    }
}

// O1: M is diagonal by construction (stored as its diagonal); each body contributes
// (J/r_b², m, m, m) in the local order (u, x, y, z) (§3.2, §4.1), all strictly positive.
#[test]
fn mass_matrix_is_diagonal_with_positive_body_masses() {
    for anchor in ANCHORS {
        let system = system_of(&paper_with(anchor));
        assert_eq!(system.mass.len(), system.dof_count());
        for body in &system.bodies {
            let m = &system.mass[body.first_dof..body.first_dof + 4];
            assert!(body.mass_kg.is_finite() && body.mass_kg > 0.0, "{}", body.name);
            assert!(body.torsional_mass_kg.is_finite() && body.torsional_mass_kg > 0.0, "{}", body.name);
            assert_eq!(
                m,
                [body.torsional_mass_kg, body.mass_kg, body.mass_kg, body.mass_kg],
                "{}",
                body.name
            );
        }
    }
}

// O1: every anchor mode removes the free rotation of the chain, so K is positive definite and
// its Cholesky factorisation succeeds (§4.5). A single floating member (radial support 0, axial
// kept, §4.3) stays positive definite. Ring and sun floating together is a mechanism for N = 3
// (issue 12): both translate while the stars turn, deforming no mesh (docs/reproduction.md says
// so too) unless the paper's torsional springs hold every star; K's two lowest eigenvalues are round-off (about 1e-6 N/m against 2e13), so the
// Cholesky factorisation this test once asserted succeeded only by round-off. The assembly now
// refuses it, naming the fields that would hold it.
#[test]
fn stiffness_matrix_admits_cholesky_in_every_anchor_mode() {
    for anchor in ANCHORS {
        let system = system_of(&paper_with(anchor));
        assert!(is_positive_definite(&system.stiffness), "{anchor:?}");
        for (ring, sun) in [(true, false), (false, true)] {
            let mut floating = paper_with(anchor);
            if ring {
                floating.supports.ring.radial_n_per_m = 0.0;
                floating.supports.ring.axial_n_per_m = Some(1e13);
            }
            if sun {
                floating.supports.sun.radial_n_per_m = 0.0;
                floating.supports.sun.axial_n_per_m = Some(2e13);
            }
            assert!(
                is_positive_definite(&system_of(&floating).stiffness),
                "{anchor:?}, floating {ring} {sun}"
            );
        }
        let mut both = paper_with(anchor);
        both.supports.ring.radial_n_per_m = 0.0;
        both.supports.ring.axial_n_per_m = Some(1e13);
        both.supports.sun.radial_n_per_m = 0.0;
        both.supports.sun.axial_n_per_m = Some(2e13);
        let assembled = assemble(&both.validate().expect("valid"));
        if anchor == AnchorMode::PaperCompat {
            // the paper's torsional springs on every star hold the star rotations
            assert!(is_positive_definite(&assembled.expect("assembles").stiffness));
        } else {
            let refused = assembled.expect_err("a mechanism").to_string();
            assert!(
                refused.contains("mechanism") && refused.contains("supports.ring.radial_n_per_m"),
                "{anchor:?}: {refused}"
            );
        }
    }
}

// O1 discriminates: without a torsional anchor the rigid rotation of the chain meets no spring.
// SunAnchored with a zero output shaft is refused by validation or assembly, never accepted.
#[test]
fn stiffness_matrix_without_a_torsional_anchor_is_rejected() {
    let mut spec = paper_with(AnchorMode::SunAnchored);
    spec.shafts.output_stiffness_n_per_m = 0.0;
    let accepted = spec.validate().ok().map(|train| assemble(&train).is_ok());
    assert_ne!(accepted, Some(true), "a chain free to rotate must not assemble");
}

// O1: the default condition number of K is ≈ 1.3e4 (printed with two digits, so the value must
// round to 1.3e4: within [1.25e4, 1.35e4)).
#[test]
fn default_stiffness_condition_number_is_about_1_3e4() {
    let system = system_of(&preset("paper").expect("preset"));
    let cond = spd_condition_number(&system.stiffness).expect("SPD");
    assert!((1.25e4..1.35e4).contains(&cond), "cond(K) = {cond:e}");
}

// O1b: with the linear law the residual R(q, q̇, t) = F0 − C_s q̇ − K_s q − Σ F_m g_m of §4.7
// equals F(t) − C q̇ − K q of §4.1 at any (q, q̇, t), to 1e-12 relative. The scale of the
// round-off is the largest of the terms that cancel (|F|, |K q|, |C q̇|), so the difference is
// measured against that. Random points from a fixed seed, in all three anchor modes, with
// distinct per-star errors so every harmonic and constant term is exercised.
#[test]
fn residual_form_with_linear_law_equals_matrix_form() {
    let mut rng = SplitMix64(0x5eed_f0b1);
    for anchor in ANCHORS {
        let mut spec = paper_with(anchor);
        spec.errors.small_star.eccentricity_um = PerStar::Each(vec![6.0, 2.0, 9.0]);
        spec.errors.large_star.installation_phase_rad = PerStar::Each(vec![0.5, 1.7, -2.2]);
        spec.stage2.extra_error_um = PerStar::Each(vec![3.0, 0.0, -1.0]);
        let system = system_of(&spec);
        let n = system.dof_count();
        let (mut r, mut scratch, mut f) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut kq, mut cv) = (vec![0.0; n], vec![0.0; n]);
        for _ in 0..200 {
            // displacements of the size of the static solution (1e-4 m), velocities of the size
            // Ω × error (1e-4 m/s), times anywhere in a few periods
            let q: Vec<f64> = (0..n).map(|_| 2e-4 * rng.symmetric()).collect();
            let v: Vec<f64> = (0..n).map(|_| 1e-3 * rng.symmetric()).collect();
            let t = 10.0 * (rng.symmetric() + 1.0);
            system.residual_into(&q, &v, t, &mut r, &mut scratch);
            system.excitation_into(t, &mut f);
            system.stiffness.mul_vec_into(&q, &mut kq);
            system.damping.mul_vec_into(&v, &mut cv);
            let scale = max_abs(&f).max(max_abs(&kq)).max(max_abs(&cv));
            for i in 0..n {
                let matrix_form = f[i] - cv[i] - kq[i];
                assert!(
                    (r[i] - matrix_form).abs() <= 1e-12 * scale,
                    "{anchor:?} t = {t}: dof {} residual {} vs matrix form {} (scale {scale:e})",
                    system.dof_name(i),
                    r[i],
                    matrix_form
                );
            }
        }
    }
}
