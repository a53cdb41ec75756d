//! Mode shapes and modal damping of `modal::train_modes` (PLANETARY.md §8), and the Campbell
//! diagram's excitation lines (§6.3, §9.4) computed in the library.

use epicyclic::assembly::{assemble_topology, System};
use epicyclic::gear::phasing::ExcitedClass;
use epicyclic::math::Complex;
use epicyclic::modal::{campbell, speed_grid, train_modes, TrainModeClass};
use epicyclic::model::{topology_preset, TopologySpec};
use std::f64::consts::TAU;

fn preset(name: &str) -> TopologySpec {
    topology_preset(name).expect("known").expect("builds")
}

fn system(spec: &TopologySpec) -> System {
    assemble_topology(&spec.validate().expect("valid"))
}

/// φᴴ A ψ for a dense A (rows of `a` as a closure).
fn form(a: impl Fn(usize, usize) -> f64, phi: &[Complex], psi: &[Complex]) -> Complex {
    let (mut re, mut im) = (0.0, 0.0);
    for (i, p) in phi.iter().enumerate() {
        for (j, q) in psi.iter().enumerate() {
            let v = a(i, j);
            if v == 0.0 {
                continue;
            }
            // conj(φ_i) v ψ_j
            re += v * (p.re * q.re + p.im * q.im);
            im += v * (p.re * q.im - p.im * q.re);
        }
    }
    Complex { re, im }
}

/// At Ω_c = 0 (`lin-parker-1999`, N = 3 and 4, one rigid-body mode each) the shapes are real and
/// M-orthonormal, ΦᵀMΦ = I (the eigenvectors of the symmetric S K S are orthonormal; 1e-12 is
/// round-off of n = 18..21 terms of order 1), the rigid-body mode is in the null space of K, and
/// each shape's Rayleigh quotient φᵀKφ / φᵀMφ is its ω² (1e-10 relative: ω² spans 6 decades
/// from the lowest to the highest mode, the eigen-solver's error is ε of the largest).
#[test]
fn shapes_at_rest_are_m_orthonormal_and_reproduce_the_frequencies() {
    for count in [3, 4] {
        let mut spec = preset("lin-parker-1999");
        spec.planet_set[0].count = Some(count);
        let s = system(&spec);
        let m = train_modes(&s).expect("modes");
        let n = s.dof_count();
        assert_eq!(m.modes.len(), n);
        assert_eq!(m.rigid_body, 1);
        let mass = |i: usize, j: usize| if i == j { s.mass[i] } else { 0.0 };
        let k = s.stiffness_eff();
        let top = m.modes.last().expect("modes").frequency_rad_per_s.powi(2);
        for a in &m.modes {
            assert!(a.shape.iter().all(|z| z.im == 0.0), "real at Ω_c = 0");
            for b in &m.modes {
                let p = form(mass, &a.shape, &b.shape);
                let expected = if a.index == b.index { 1.0 } else { 0.0 };
                assert!(
                    (p.re - expected).abs() < 1e-12,
                    "N = {count}: φ{}ᵀMφ{} = {}",
                    a.index,
                    b.index,
                    p.re
                );
            }
            let rq = form(|i, j| k.get(i, j), &a.shape, &a.shape).re;
            let w2 = a.frequency_rad_per_s.powi(2);
            if a.class == TrainModeClass::RigidBody {
                assert!(rq.abs() < 1e-10 * top, "rigid-body mode: φᵀKφ = {rq}");
                assert_eq!(a.damping_ratio, None);
            } else {
                assert!((rq - w2).abs() < 1e-10 * w2, "N = {count} mode {}: {rq} vs ω² {w2}", a.index);
                assert_eq!(a.damping_ratio, Some(0.0), "the preset has no damping");
            }
        }
    }
}

/// Stiffness-proportional damping C = βK (every element's c = β k) is diagonal in the undamped
/// modes, so ζ_r = β ω_r / 2 exactly; β = 1e-6 s gives ζ of 0.3 % to 9 % over the spectrum. The
/// tolerance (1e-9 relative) is the round-off of φᵀCφ.
#[test]
fn proportional_damping_gives_zeta_beta_omega_over_two() {
    let beta = 1e-6;
    let mut spec = preset("lin-parker-1999");
    let set = &mut spec.planet_set[0];
    for m in &mut set.steps[0].meshes {
        m.damping_ns_per_m = beta * m.stiffness_n_per_m;
    }
    set.bearing.radial_ns_per_m = beta * set.bearing.radial_n_per_m;
    set.bearing.tangential_ns_per_m = beta * set.bearing.tangential_n_per_m;
    for m in &mut spec.member {
        m.support.radial_ns_per_m = beta * m.support.radial_n_per_m;
    }
    if let epicyclic::model::topology::RoleSpec::Held(h) = &mut spec.member[1].role {
        h.torsional_damping_u_ns_per_m = beta * h.torsional_stiffness_u_n_per_m.unwrap_or(0.0);
    }
    let s = system(&spec);
    // C = βK in the assembled matrices, up to the rounding of sums of entries of the size of the
    // largest (entries that cancel to 0 keep a residue of ε max|K|)
    let n = s.dof_count();
    let kmax = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| s.stiffness_eff().get(i, j).abs())
        .fold(0.0, f64::max);
    for i in 0..n {
        for j in 0..n {
            let (c, k) = (s.damping_eff().get(i, j), s.stiffness_eff().get(i, j));
            assert!(
                (c - beta * k).abs() <= 1e-14 * beta * kmax,
                "C ≠ βK at ({i}, {j}) {} {}: {c} vs {}",
                s.dof_name(i),
                s.dof_name(j),
                beta * k
            );
        }
    }
    let m = train_modes(&s).expect("modes");
    for mode in m.modes.iter().filter(|x| x.class != TrainModeClass::RigidBody) {
        let zeta = mode.damping_ratio.expect("defined");
        let expected = beta * mode.frequency_rad_per_s / 2.0;
        assert!(
            (zeta - expected).abs() < 1e-9 * expected,
            "mode {}: ζ {zeta} vs βω/2 {expected}",
            mode.index
        );
    }
}

/// At Ω_c ≠ 0 (demo-30-30-90 at 3000 r/min of the sun, carrier at 750 r/min; anchored by its
/// carrier shaft) the complex shapes satisfy the gyroscopic eigenproblem mode by mode: with
/// m = φᴴMφ (= 1 by the normalisation), g = φᴴ C_eff φ (C_eff = ΩG here, skew, so g is imaginary)
/// and k = φᴴ K_eff φ, the quadratic −ω² m + iω g + k vanishes at the reported ω (1e-9 of ω²:
/// the state-space eigenvectors carry the eigen-solver's ε ω_max error); the damping ratio of an
/// undamped train is round-off.
#[test]
fn gyroscopic_shapes_reproduce_their_frequencies() {
    let mut spec = preset("demo-30-30-90");
    spec.operating.input_speed_rpm = 3000.0;
    let s = system(&spec);
    assert!(!s.is_symmetric(), "the carrier turns");
    let m = train_modes(&s).expect("modes");
    let mass = |i: usize, j: usize| if i == j { s.mass[i] } else { 0.0 };
    let (c, k) = (s.damping_eff(), s.stiffness_eff());
    for mode in &m.modes {
        let phi = &mode.shape;
        let mm = form(mass, phi, phi);
        assert!((mm.re - 1.0).abs() < 1e-12 && mm.im.abs() < 1e-12, "φᴴMφ = {mm:?}");
        let big =
            phi.iter()
                .copied()
                .fold(Complex::default(), |a, z| if z.norm_sqr() > a.norm_sqr() { z } else { a });
        assert!(big.im == 0.0 && big.re > 0.0, "largest entry real positive: {big:?}");
        let g = form(|i, j| c.get(i, j), phi, phi);
        let kk = form(|i, j| k.get(i, j), phi, phi);
        let w = mode.frequency_rad_per_s;
        // −ω² m + iω g + k with g = g.re + i g.im: real part −ω² + k.re − ω g.im, imaginary k.im + ω g.re
        let re = -w * w * mm.re + kk.re - w * g.im;
        let im = kk.im + w * g.re;
        assert!(re.hypot(im) < 1e-9 * w * w, "mode {} at {w} rad/s: residual {re:e}, {im:e}", mode.index);
        assert!(mode.damping_ratio.expect("defined").abs() < 1e-12, "undamped: {:?}", mode.damping_ratio);
    }
}

/// The Campbell lines of the library: in `demo-30-30-90` (sun input, ring held) the sun and ring
/// meshes share their frequency z_s |Ω_s − Ω_c| = z_r |Ω_c| = 22.5 Ω_s (orders written from the
/// tooth numbers), so each harmonic is one line naming both gears; the carrier's and the ring's
/// once-per-revolution lines (1/4) and the sun's and planet's (3/4) coincide as well. No two lines
/// left share an order. The modes at each speed are those of `train_modes` at that speed.
#[test]
fn campbell_lines_merge_coincident_sources() {
    let topo = preset("demo-30-30-90").validate().expect("valid");
    let speeds: Vec<f64> = speed_grid(0.0, 3000.0, 4).iter().map(|r| r * TAU / 60.0).collect();
    assert_eq!(speed_grid(0.0, 3000.0, 4), vec![0.0, 1000.0, 2000.0, 3000.0]);
    let d = campbell(&topo, &speeds).expect("campbell");
    assert!(d.reference_is_input);
    let names: Vec<&str> = d.lines.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(d.lines.len(), 7, "{names:?}");
    assert_eq!(d.lines[0].name, "carrier 1× = ring 1×");
    assert!((d.lines[0].order - 0.25).abs() < 1e-15);
    assert_eq!(d.lines[1].name, "sun 1× = planet 1×");
    assert!((d.lines[1].order - 0.75).abs() < 1e-15);
    for (l, line) in d.lines[2..].iter().enumerate() {
        let h = l as u32 + 1;
        assert_eq!(line.harmonic, h);
        assert!((line.order - 22.5 * f64::from(h)).abs() < 1e-12, "{}: {}", line.name, line.order);
        assert!(line.name.starts_with(&format!("mesh sun, ring {h}×")), "{}", line.name);
        // N = 3, z_s = 30: every harmonic is a multiple of N, so rotational (§9.4)
        assert_eq!(line.class, Some(ExcitedClass::Rotational), "{}", line.name);
    }
    for (i, a) in d.lines.iter().enumerate() {
        for b in &d.lines[i + 1..] {
            assert!((a.order - b.order).abs() > 1e-9 * a.order, "{} and {} coincide", a.name, b.name);
        }
    }
    for (w, row) in speeds.iter().zip(&d.frequencies_hz) {
        let direct = train_modes(&assemble_topology(&topo.at_speed(*w))).expect("modes");
        let hz: Vec<f64> = direct.modes.iter().map(|x| x.frequency_hz()).collect();
        assert_eq!(&hz, row, "at {w} rad/s");
    }
    assert!((d.carrier_speeds_rad_per_s[1] - speeds[1] / 4.0).abs() < 1e-12);
}
