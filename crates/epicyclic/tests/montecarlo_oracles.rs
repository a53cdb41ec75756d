//! MONTECARLO.md §7 oracles of the tolerance Monte Carlo (MC1–MC19).

use epicyclic::model::{preset, GearTrain, TrainSpec};
use epicyclic::study::monte_carlo::*;

const FIXED_6UM: &str = include_str!("../../../examples/tolerances-fixed-6um.toml");

fn train(spec: &TrainSpec) -> GearTrain {
    spec.validate().expect("valid model")
}

fn paper() -> TrainSpec {
    preset("paper").expect("preset")
}

fn study(spec: &TrainSpec, tol: &str) -> MonteCarlo {
    let t = train(spec);
    let tol = ToleranceSpec::from_toml_str(tol).expect("tolerance file parses");
    MonteCarlo::new(&t, tol.validate(&t).expect("valid tolerances")).expect("linear model")
}

/// MC4 (bitwise regression for RNG layout 1): the first 8 stage-1 LSCs of seed 2026 as the spec
/// prints them to 10 decimals; 1e-9 is the spec's stated match for this layout.
#[test]
fn mc4_first_samples_match_the_layout() {
    let mc = study(&paper(), FIXED_6UM);
    let rec = mc.records(0..8, 0);
    let expected = [
        1.2731003361,
        1.2264906802,
        1.2650608243,
        1.2859536523,
        1.2259633633,
        1.2488202552,
        1.1326421959,
        1.3166186716,
    ];
    for (i, e) in expected.iter().enumerate() {
        let v = rec.value(i, mc.layout.lsc_column(0));
        assert!((v - e).abs() < 1e-9, "sample {i}: {v:.10} against {e}");
    }
}

/// MC2: MODEL.md's default errors as one sample through the superposition path give O16's
/// 1.264924 (stages 1.264923886 / 1.264923872); 1e-8 covers the 9-digit print.
#[test]
fn mc2_default_errors_through_the_superposition_path() {
    let spec = paper();
    let mc = study(&spec, FIXED_6UM);
    let t = train(&spec);
    let inputs = mc.map.inputs_of(&t);
    let mut ev = SampleEvaluator::new(&mc.map);
    let mut row = vec![0.0; mc.layout.width()];
    ev.evaluate(&inputs, &mut row);
    let (s1, s2) = (row[mc.layout.lsc_column(0)], row[mc.layout.lsc_column(1)]);
    assert!((s1 - 1.264923886).abs() < 1e-8, "stage 1 {s1:.10}");
    assert!((s2 - 1.264923872).abs() < 1e-8, "stage 2 {s2:.10}");
}

const CLASS5: &str = include_str!("../../../examples/tolerances-class5.toml");

fn with(spec: &TrainSpec, sets: &[&str]) -> TrainSpec {
    spec.with_assignments(sets).expect("override")
}

fn lsc(mc: &MonteCarlo, rec: &Records, k: usize) -> Vec<f64> {
    rec.column(mc.layout.lsc_column(k))
}

/// MC4, MC4c, MC6, MC14 on one run of the fixed-6 µm setting, seed 2026, n = 1e5. The spec
/// prints 6 decimals from the same RNG layout, so every statistic must match to 5e-7 (half a
/// unit of the last printed digit); the star means are a symmetry check within 4 standard errors.
#[test]
fn mc4_fixed_6um_distribution() {
    let mc = study(&paper(), FIXED_6UM);
    let rec = mc.run_in_memory(100_000);
    let s = summarise(&mc, &rec);
    let st = &s.stages[0];
    let close = |v: f64, e: f64, what: &str| assert!((v - e).abs() < 5e-7, "{what}: {v:.7} against {e}");
    close(st.mean, 1.274625, "mean");
    close(st.std, 0.067478, "std");
    close(st.p50, 1.273964, "P50");
    close(st.p90, 1.361776, "P90");
    close(st.p95, 1.387785, "P95");
    close(st.p99, 1.436546, "P99");
    close(st.min, 1.041985, "min");
    close(st.max, 1.601989, "max");
    // MC4c: the minimum LSC (unloading)
    close(st.lsc_min[0], 0.725570, "mean of the minimum");
    close(st.lsc_min[1], 0.726197, "median of the minimum");
    close(st.lsc_min[2], 0.402343, "least minimum");
    assert_eq!(s.contact_loss_fraction, 0.0);
    // MC6: symmetric stars, stage 1 = stage 2 to 2.3e-7 per sample (O14)
    for (i, m) in st.star_means.iter().enumerate() {
        assert!((m - 1.1914).abs() < 4.0 * 3.0e-4 + 2e-4, "star {i} mean {m}");
    }
    for sh in &st.star_shares {
        assert!((sh - 1.0 / 3.0).abs() < 0.006, "share {sh}");
    }
    let (a, b) = (lsc(&mc, &rec, 0), lsc(&mc, &rec, 1));
    let d = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(d < 2.5e-7, "stage 1 against stage 2: {d:e}");
    // MC14: the vector-only worst case stack-up bounds every sample
    let wc = st.worst_case.numerator_form;
    assert!((wc - 1.748755).abs() < 5e-7, "worst case {wc}");
    assert!(st.max < wc);
}

/// MC4b, the large sample of the fixed-6 µm setting (seed 777, n = 1e6): the spec prints six
/// decimals from the same RNG layout, so each statistic must match to 5e-7 (half a unit of the
/// last printed digit), P99.9 included. Expensive (10⁶ samples, about 10 s of CPU), so ignored
/// in CI; run it with
/// `cargo test --release -p epicyclic --test montecarlo_oracles mc4b -- --ignored`.
#[test]
#[ignore]
fn mc4b_fixed_6um_large_sample() {
    let mc = study(&paper(), FIXED_6UM.replace("seed = 2026", "seed = 777").as_str());
    assert_eq!(mc.seed(), 777);
    let rec = mc.run_in_memory(1_000_000);
    let s = summarise(&mc, &rec);
    let st = &s.stages[0];
    let mut v = lsc(&mc, &rec, 0);
    v.sort_by(f64::total_cmp);
    let expected = [
        ("mean", st.mean, 1.274459),
        ("std", st.std, 0.067340),
        ("P50", st.p50, 1.273782),
        ("P90", st.p90, 1.361260),
        ("P95", st.p95, 1.387173),
        ("P99", st.p99, 1.436133),
        ("P99.9", quantile_sorted(&v, 0.999), 1.489791),
    ];
    for (what, value, spec) in expected {
        assert!((value - spec).abs() < 5e-7, "{what}: {value:.7} against {spec}");
    }
    // the spec's standard error of the mean, 0.000067 = std/√n
    assert!((st.sem - 0.000067).abs() < 5e-7, "sem {}", st.sem);
}

/// MC5: as MC4 with A_p2i ≡ A_p1i (star_axis), same RNG layout; 6-decimal match.
#[test]
fn mc5_star_axis_correlation() {
    let tol = FIXED_6UM.replace("correlation = \"independent\"", "correlation = \"star_axis\"");
    let mc = study(&paper(), &tol);
    let s = summarise(&mc, &mc.run_in_memory(100_000));
    let st = &s.stages[0];
    for (v, e) in
        [(st.mean, 1.279813), (st.std, 0.069420), (st.p95, 1.396775), (st.p99, 1.446694), (st.max, 1.585193)]
    {
        assert!((v - e).abs() < 5e-7, "{v:.7} against {e}");
    }
}

/// MC14, full form: bounds of 6 µm on every source with the constants free in ±6 µm give the
/// numerator-form stack-up 2.033995.
#[test]
fn mc14_worst_case_with_free_constants() {
    let tol = FIXED_6UM.replace("scalar = \"fixed\"", "scalar = \"uniform\"");
    let mc = study(&paper(), &tol);
    let wc = worst_case(&mc, 0).numerator_form;
    assert!((wc - 2.033995).abs() < 5e-7, "{wc}");
}

fn only(source: &str) -> String {
    format!("[tolerances.distributions]\nvector = \"fixed\"\nscalar = \"fixed\"\n{source}")
}

/// MC8: a single rotating source is phase-invariant: E_I = 12 µm gives 1.142620 for every
/// sample (O16d), spread below 1e-9. Two same-speed sources E_I, E_bI at 6 µm give
/// Ω = 1 + k |w_E + w_Eb| with one constant k (= 11 884.995 m⁻¹), to 1e-12 of Ω − 1.
#[test]
fn mc8_rotating_sources_are_phase_invariant() {
    let mc = study(&paper(), &only("[tolerances.explicit.ring]\neccentricity_um = 12.0"));
    let v = lsc(&mc, &mc.records(0..200, 0), 0);
    let (lo, hi) = v.iter().fold((f64::MAX, f64::MIN), |a, &x| (a.0.min(x), a.1.max(x)));
    assert!(hi - lo < 1e-9, "spread {:e}", hi - lo);
    assert!((lo - 1.142620).abs() < 5e-7, "{lo}");
    let mc = study(&paper(), &only("[tolerances.explicit.ring]\neccentricity_um = 6.0\nrunout_um = 6.0"));
    let mut ev = SampleEvaluator::new(&mc.map);
    let mut row = vec![0.0; mc.layout.width()];
    for s in 0..50 {
        ev.sample(mc.seed(), s, 0, &mut row);
        let w: (f64, f64) = ev.inputs.iter().fold((0.0, 0.0), |a, x| (a.0 + x.0, a.1 + x.1));
        let k = (row[mc.layout.lsc_column(0)] - 1.0) / w.0.hypot(w.1);
        assert!((k - 11_884.995).abs() < 5e-3, "sample {s}: k = {k}");
    }
}

/// MC9: a single fixed vector A_I = 6 µm at a uniform phase gives Ω = 1 + c cos U,
/// U ~ U(−π/3, π/3), c = 0.0713100: every sample in [1 + c/2, 1 + c] and the sample mean within
/// 4 standard errors of 1 + 3√3c/(2π) = 1.058973.
#[test]
fn mc9_fixed_vector_closed_form() {
    let mc = study(&paper(), &only("[tolerances.explicit.ring]\ninstallation_um = 6.0"));
    let rec = mc.run_in_memory(100_000);
    let v = lsc(&mc, &rec, 0);
    let c = 0.0713100;
    for &x in &v {
        assert!(x >= 1.0 + c / 2.0 - 1e-6 && x <= 1.0 + c + 1e-6, "{x}");
    }
    let s = summarise(&mc, &rec);
    let mean = 1.0 + 3.0 * 3f64.sqrt() * c / (2.0 * std::f64::consts::PI);
    assert!((s.stages[0].mean - mean).abs() < 4.0 * s.stages[0].sem, "{} against {mean}", s.stages[0].mean);
    assert!((s.stages[0].max - (1.0 + c)).abs() < 2e-6);
}

fn scaled(mc: &MonteCarlo, spec: &TrainSpec, lambda: f64) -> MonteCarlo {
    let mut model = mc.model.clone();
    model.sources.iter_mut().for_each(|s| s.bound_m *= lambda);
    MonteCarlo::new(&train(spec), model).expect("map")
}

/// MC10: every bound × λ with the same draws scales Ω − 1 by λ up to the 1e-6 relative variation
/// of S = Σ F (the spec measures 1.2e-7; 3e-7 leaves room for other samples).
#[test]
fn mc10_linear_scaling_of_the_bounds() {
    let spec = paper();
    let mc = study(&spec, CLASS5);
    let base = lsc(&mc, &mc.records(0..500, 0), 0);
    for lambda in [0.5, 2.0, 3.0] {
        let m = scaled(&mc, &spec, lambda);
        let v = lsc(&m, &m.records(0..500, 0), 0);
        for (a, b) in base.iter().zip(&v) {
            let r = (b - 1.0) / (a - 1.0);
            assert!((r - lambda).abs() < 3e-7 * lambda, "λ = {lambda}: ratio {r}");
        }
    }
}

/// MC11: halving the torque doubles Ω − 1 per sample (the errors' forces do not depend on the
/// torque), to the 5e-8 the spec measures.
#[test]
fn mc11_torque_scaling() {
    let spec = paper();
    let a = study(&spec, CLASS5);
    let b = study(&with(&spec, &["operating.input_torque_nm=1.5e5"]), CLASS5);
    let (x, y) = (lsc(&a, &a.records(0..500, 0), 0), lsc(&b, &b.records(0..500, 0), 0));
    for (p, q) in x.iter().zip(&y) {
        let r = (q - 1.0) / (p - 1.0);
        assert!((r - 2.0).abs() < 1e-7, "{r}");
    }
}

/// MC12: three stars with a floating sun or ring are statically determinate: Ω = 1 for every
/// sample to 1e-6; four stars with a floating sun are not. "Floating" is an exactly zero radial
/// support with the axial support kept at its default (a zero axial support too would be a
/// mechanism of the helical train, which the assembly refuses by name).
#[test]
fn mc12_floating_member_shares_exactly() {
    const SUN: [&str; 2] = ["supports.sun.radial_n_per_m=0", "supports.sun.axial_n_per_m=2e13"];
    const RING: [&str; 2] = ["supports.ring.radial_n_per_m=0", "supports.ring.axial_n_per_m=1e13"];
    for sets in [SUN, RING] {
        let mc = study(&with(&paper(), &sets), CLASS5);
        let v = lsc(&mc, &mc.records(0..300, 0), 0);
        let d = v.iter().map(|x| (x - 1.0).abs()).fold(0.0, f64::max);
        assert!(d < 1e-6, "{sets:?}: {d:e}");
    }
    let mc = study(&with(&paper(), &[SUN[0], SUN[1], "stars=4"]), CLASS5);
    let v = lsc(&mc, &mc.records(0..300, 0), 0);
    assert!(v.iter().any(|x| x - 1.0 > 1e-3));
}

/// MC15: with stiff supports, Ω − 1 is proportional to the series stiffness of each star's
/// path: k₁ = k₂ = 1.45e9 against 2e10/1e10 multiplies it by 0.17929 for every sample (the spec
/// measures a spread of 6e-6).
#[test]
fn mc15_stiffness_proportionality() {
    let spec = paper();
    let a = study(&spec, CLASS5);
    let b = study(
        &with(&spec, &["stage1.mesh_stiffness_n_per_m=1.45e9", "stage2.mesh_stiffness_n_per_m=1.45e9"]),
        CLASS5,
    );
    let (x, y) = (lsc(&a, &a.records(0..300, 0), 0), lsc(&b, &b.records(0..300, 0), 0));
    for (p, q) in x.iter().zip(&y) {
        let r = (q - 1.0) / (p - 1.0);
        assert!((r - 0.17929).abs() < 1e-5 + 6e-6, "{r}");
    }
}

/// MC19: the central gears' constants are equal on all meshes of their stage and have zero
/// influence in `SunAnchored` (dropped, below 1e-12 relative); in `PaperCompat` they act.
#[test]
fn mc19_absorbed_sources() {
    let mc = study(&paper(), CLASS5);
    for label in ["ring.ep", "ring.xi", "sun.ep", "sun.xi"] {
        let a = mc.map.absorbed.iter().find(|(l, _)| l == label);
        assert!(a.is_some_and(|(_, r)| *r < 1e-12), "{label}: {a:?}");
    }
    let mc = study(&with(&paper(), &["anchor=\"PaperCompat\""]), CLASS5);
    assert!(mc.map.columns.iter().any(|c| c.source.label() == "ring.ep"));
}

/// MC13: Level-0 linear shares of mesh (1,1) for the §3.3 tolerances (deterministic: ISO values,
/// influence map), to the spec's 4 decimals; Sobol totals (Jansen) on the linear output
/// F_{1,1}(1 rad)/F̄ equal them within ±0.003 at n = 1e5.
#[test]
fn mc13_linear_shares_and_sobol_on_a_linear_output() {
    let mc = study(&paper(), CLASS5);
    let shares = linear_shares(&mc, 0);
    let get = |g: &str| shares.iter().find(|s| s.group == g).map_or(f64::NAN, |s| s.share);
    for (g, e) in [
        ("ring eccentricity", 0.3943),
        ("small star eccentricity", 0.1363),
        ("small star base pitch", 0.0703),
        ("ring bearing runout", 0.0631),
        ("ring installation", 0.0631),
        ("sun eccentricity", 0.0511),
        ("large star eccentricity", 0.0464),
        ("small star bearing runout", 0.0421),
        ("small star installation", 0.0421),
    ] {
        assert!((get(g) - e).abs() < 6e-5, "{g}: {} against {e}", get(g));
    }
    let idx = sobol(&mc, 100_000, SobolOutput::MeshForce { mesh: 0, theta: 1.0 });
    for i in &idx {
        assert!(
            (i.total - get(&i.group)).abs() < 0.003,
            "{}: S_T {} against {}",
            i.group,
            i.total,
            get(&i.group)
        );
    }
}
