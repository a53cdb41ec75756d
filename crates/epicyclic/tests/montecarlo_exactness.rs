//! MONTECARLO.md oracles on exactness and determinism: MC1 (superposition against a direct
//! solve), MC3 (ψ form against the assembled error), MC7 (relabelling), MC17 (certified maximum
//! against a dense-grid oracle), MC18 (threads, extension), MC20 (ISO 1328-1:2013 table), and the
//! input checks (non-LTI model, tolerance errors naming the field).

use epicyclic::assembly::assemble;
use epicyclic::model::{preset, GearTrain, TrainSpec};
use epicyclic::solve::PeriodicSolution;
use epicyclic::study::monte_carlo::iso::{iso1328_2013, iso492_kia_um, Iso492Class};
use epicyclic::study::monte_carlo::*;

const CLASS5: &str = include_str!("../../../examples/tolerances-class5.toml");

fn paper() -> TrainSpec {
    preset("paper").expect("preset")
}

fn study(spec: &TrainSpec, tol: &str) -> (GearTrain, MonteCarlo) {
    let t = spec.validate().expect("valid model");
    let tol = ToleranceSpec::from_toml_str(tol).expect("parses");
    let mc = MonteCarlo::new(&t, tol.validate(&t).expect("valid")).expect("linear");
    (t, mc)
}

/// The train with a sample's source values as its deterministic errors.
fn train_with(t: &GearTrain, mc: &MonteCarlo, w: &[(f64, f64)]) -> GearTrain {
    let mut t = t.clone();
    let none = t.ring.errors.eccentricity_m * 0.0;
    for b in std::iter::once(&mut t.ring)
        .chain(std::iter::once(&mut t.sun))
        .chain(t.small_stars.iter_mut())
        .chain(t.large_stars.iter_mut())
    {
        let e = &mut b.errors;
        (e.eccentricity_m, e.runout_m, e.installation_m, e.base_pitch_m, e.profile_m) =
            (none, none, none, none, none);
    }
    for (c, &(x, y)) in mc.map.columns.iter().zip(w) {
        let s = &c.source;
        let body = match s.body.kind {
            GearKind::Ring => &mut t.ring,
            GearKind::Sun => &mut t.sun,
            GearKind::SmallStar => &mut t.small_stars[s.body.star],
            GearKind::LargeStar => &mut t.large_stars[s.body.star],
            GearKind::Planet | GearKind::Carrier => unreachable!("planetary kinds: not in a star train"),
        };
        let e = &mut body.errors;
        let (r, p) = (x.hypot(y), y.atan2(x));
        match s.kind {
            SourceType::Eccentricity => (e.eccentricity_m, e.eccentricity_phase_rad) = (r, p),
            SourceType::Runout => (e.runout_m, e.runout_phase_rad) = (r, p),
            SourceType::Installation => (e.installation_m, e.installation_phase_rad) = (r, p),
            SourceType::BasePitch => e.base_pitch_m = x,
            SourceType::Profile => e.profile_m = x,
            _ => panic!("no direct counterpart"),
        }
    }
    t
}

/// Superposed mesh force F_m(θ) from the coefficients.
fn force(mc: &MonteCarlo, c: &[f64], m: usize, theta: f64) -> f64 {
    let nc = mc.map.coefficient_count();
    let c = &c[m * nc..(m + 1) * nc];
    mc.map.harmonics.iter().enumerate().fold(c[0], |a, (h, &n)| {
        let (s, co) = (f64::from(n) * theta).sin_cos();
        a + c[1 + 2 * h] * co - c[2 + 2 * h] * s
    })
}

const MC1_TOL: &str = "[tolerances.explicit.ring]\neccentricity_um = 12\nrunout_um = 8\ninstallation_um = 10\n\
base_pitch_um = 6\nprofile_um = 3\n[tolerances.explicit.sun]\neccentricity_um = 12\nrunout_um = 8\n\
installation_um = 10\nbase_pitch_um = 6\nprofile_um = 3\n[tolerances.explicit.small_star]\neccentricity_um = 12\n\
runout_um = 8\ninstallation_um = 10\nbase_pitch_um = 6\nprofile_um = 3\n[tolerances.explicit.large_star]\n\
eccentricity_um = 12\nrunout_um = 8\ninstallation_um = 10\nbase_pitch_um = 6\nprofile_um = 3\n";

/// MC1: the superposed forces equal the project's own exact periodic solver run on the sample's
/// errors (an independent code path: per-rotor phasor sums, one complex solve per rotor) to
/// 1e-13 of F̄ at 2001 times, for N = 3, 4, PaperCompat, RingAnchored and σ = −1.
#[test]
fn mc1_superposition_against_a_direct_solve() {
    for sets in [
        vec![],
        vec!["stars=4"],
        vec!["anchor=\"PaperCompat\""],
        vec!["anchor=\"RingAnchored\""],
        vec!["error_sign=-1"],
    ] {
        let spec = paper().with_assignments(&sets).expect("override");
        let (t, mc) = study(&spec, MC1_TOL);
        let mut ev = SampleEvaluator::new(&mc.map);
        let mut row = vec![0.0; mc.layout.width()];
        let mut worst: f64 = 0.0;
        for s in 0..5 {
            ev.sample(7, s, 0, &mut row);
            let w = ev.inputs.clone();
            let c = ev.coefficients().to_vec();
            let direct = PeriodicSolution::solve(&assemble(&train_with(&t, &mc, &w)).expect("assembles"))
                .expect("solves");
            let fbar = mc.map.mean_force_n[0];
            let mut f = vec![0.0; mc.map.mesh_count()];
            for l in 0..2001 {
                let time = direct.period_s * l as f64 / 2000.0;
                direct.mesh_forces_into(time, &mut f);
                for (m, fd) in f.iter().enumerate() {
                    let fs = force(&mc, &c, m, mc.map.fundamental_rad_per_s * time);
                    worst = worst.max((fs - fd).abs() / fbar);
                }
            }
        }
        assert!(worst < 1e-13, "{sets:?}: {worst:e}");
    }
}

/// MC3: Re Σ_j ψ_mj w_j e^{i n_j θ} equals the assembled system's mesh error (MODEL.md §5.2 as
/// the assembly writes it) for random per-body errors and times, to 1e-18 m.
#[test]
fn mc3_projection_against_the_assembled_error() {
    let (t, mc) = study(&paper(), MC1_TOL);
    let mut ev = SampleEvaluator::new(&mc.map);
    let mut row = vec![0.0; mc.layout.width()];
    for s in 0..5 {
        ev.sample(11, s, 0, &mut row);
        let system = assemble(&train_with(&t, &mc, &ev.inputs)).expect("assembles");
        for l in 0..50 {
            let time = 0.0137 * l as f64;
            let theta = mc.map.fundamental_rad_per_s * time;
            for m in 0..system.meshes.len() {
                let e: f64 = mc
                    .map
                    .columns
                    .iter()
                    .zip(&ev.inputs)
                    .map(|(c, &(x, y))| {
                        let (pr, pi) = c.projection[m];
                        let (s, co) = (c.harmonic as f64 * theta).sin_cos();
                        let (wr, wi) = (x * co - y * s, x * s + y * co);
                        pr * wr - pi * wi
                    })
                    .sum();
                let (direct, _) = system.mesh_error(m, time);
                assert!((e - direct).abs() < 1e-18, "mesh {m}: {e:e} against {direct:e}");
            }
        }
    }
}

/// MC7: moving star i's draws to star i+1 and rotating every vector by 2π/N permutes the
/// per-star maxima exactly (the train is symmetric under rotation by 2π/N), to 1e-13.
#[test]
fn mc7_relabelling_permutes_the_star_maxima() {
    let (_, mc) = study(&paper(), CLASS5);
    let n = 3;
    let (s, c) = (std::f64::consts::TAU / n as f64).sin_cos();
    let mut ev = SampleEvaluator::new(&mc.map);
    let (mut a, mut b) = (vec![0.0; mc.layout.width()], vec![0.0; mc.layout.width()]);
    for sample in 0..50 {
        ev.sample(3, sample, 0, &mut a);
        let w = ev.inputs.clone();
        let moved: Vec<(f64, f64)> = mc
            .map
            .columns
            .iter()
            .map(|col| {
                let src = &col.source;
                let from = match src.body.kind {
                    GearKind::SmallStar | GearKind::LargeStar => (src.body.star + n - 1) % n,
                    _ => src.body.star,
                };
                let j = mc
                    .map
                    .columns
                    .iter()
                    .position(|o| {
                        o.source.kind == src.kind
                            && o.source.body.kind == src.body.kind
                            && o.source.body.star == from
                    })
                    .expect("partner column");
                let (x, y) = w[j];
                if src.kind.is_vector() {
                    (x * c - y * s, x * s + y * c)
                } else {
                    (x, 0.0)
                }
            })
            .collect();
        ev.evaluate(&moved, &mut b);
        for k in 0..2 {
            for i in 0..n {
                let (p, q) =
                    (a[mc.layout.star_max_column(k, i)], b[mc.layout.star_max_column(k, (i + 1) % n)]);
                assert!((p - q).abs() < 1e-13, "stage {k} star {i}: {p} against {q}");
            }
        }
    }
}

/// MC17: the certified band maximum equals a dense-grid oracle (4096 points per period, every
/// dense local maximum polished by Newton on R' with numerical derivatives of the closed form)
/// to 1e-12 on 40 samples: a miss of the right basin would show as an error of order 1e-3.
#[test]
fn mc17_certified_maximum_against_a_dense_oracle() {
    let (_, mc) = study(&paper(), CLASS5);
    let mut ev = SampleEvaluator::new(&mc.map);
    let mut row = vec![0.0; mc.layout.width()];
    let dense = 4096;
    for sample in 0..40 {
        ev.sample(5, sample, 0, &mut row);
        let c = ev.coefficients().to_vec();
        for (k, st) in mc.map.stages.iter().enumerate() {
            let n = st.meshes.len() as f64;
            let r = |i: usize, th: f64| {
                let s: f64 = st.meshes.iter().map(|&m| force(&mc, &c, m, th)).sum();
                n * force(&mc, &c, st.meshes[i], th) / s
            };
            let mut best = f64::NEG_INFINITY;
            for i in 0..st.meshes.len() {
                let h = std::f64::consts::TAU / dense as f64;
                for l in 0..dense {
                    let th = l as f64 * h;
                    let (a, b, cc) = (r(i, th - h), r(i, th), r(i, th + h));
                    if b >= a && b >= cc {
                        // golden-section polish in [th − h, th + h]
                        let (mut lo, mut hi) = (th - h, th + h);
                        for _ in 0..80 {
                            let (m1, m2) = (lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo));
                            if r(i, m1) < r(i, m2) {
                                lo = m1;
                            } else {
                                hi = m2;
                            }
                        }
                        best = best.max(r(i, 0.5 * (lo + hi))).max(b);
                    }
                }
            }
            let certified = row[mc.layout.lsc_column(k)];
            assert!(
                (certified - best).abs() < 1e-12,
                "sample {sample} stage {k}: {certified} against {best}"
            );
        }
    }
}

const FIXED_6UM: &str = include_str!("../../../examples/tolerances-fixed-6um.toml");

/// Dense extrema of R_i = N F_i / S over one period: every local maximum and minimum of a
/// 4096-point grid polished by golden section in its two neighbouring cells.
fn dense_extrema(r: &dyn Fn(f64) -> f64) -> (f64, f64) {
    let dense = 4096;
    let h = std::f64::consts::TAU / dense as f64;
    let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
    for l in 0..dense {
        let th = l as f64 * h;
        let (a, b, c) = (r(th - h), r(th), r(th + h));
        for sign in [1.0, -1.0] {
            if sign * b >= sign * a && sign * b >= sign * c {
                let (mut x0, mut x1) = (th - h, th + h);
                for _ in 0..80 {
                    let (m1, m2) = (x0 + 0.382 * (x1 - x0), x0 + 0.618 * (x1 - x0));
                    if sign * r(m1) < sign * r(m2) {
                        x0 = m1;
                    } else {
                        x1 = m2;
                    }
                }
                let v = r(0.5 * (x0 + x1));
                if sign > 0.0 {
                    hi = hi.max(v).max(b);
                } else {
                    lo = lo.min(v).min(b);
                }
            }
        }
    }
    (hi, lo)
}

/// MC17 for every record extremum: each star's certified maximum and minimum equal the dense
/// oracle to 1e-12 (a wrong basin shows as 1e-8 or more). Sample 81525 of the MC4 setting has
/// two local minima of star 1 in adjacent grid cells, 7.7e-8 apart in value (a refinement that
/// starts in the wrong one and is not redone from the other cell misses the deeper one).
#[test]
fn mc17_star_extrema_against_a_dense_oracle() {
    for (tol, seed, samples) in
        [(FIXED_6UM, 2026, vec![81525, 0, 1, 2, 3, 4, 5]), (CLASS5, 5, (40..48).collect::<Vec<u64>>())]
    {
        let (_, mc) = study(&paper(), tol);
        let mut ev = SampleEvaluator::new(&mc.map);
        let mut row = vec![0.0; mc.layout.width()];
        for &sample in &samples {
            ev.sample(seed, sample, 0, &mut row);
            let c = ev.coefficients().to_vec();
            for (k, st) in mc.map.stages.iter().enumerate() {
                let n = st.meshes.len();
                for i in 0..n {
                    let r = |th: f64| {
                        let s: f64 = st.meshes.iter().map(|&m| force(&mc, &c, m, th)).sum();
                        n as f64 * force(&mc, &c, st.meshes[i], th) / s
                    };
                    let (hi, lo) = dense_extrema(&r);
                    let col = mc.layout.star_max_column(k, i);
                    let (max, min) = (row[col], row[col + n]);
                    assert!(
                        (max - hi).abs() < 1e-12,
                        "sample {sample} stage {k} star {i}: max {max} against {hi}"
                    );
                    assert!(
                        (min - lo).abs() < 1e-12,
                        "sample {sample} stage {k} star {i}: min {min} against {lo}"
                    );
                }
            }
        }
    }
}

/// MC18: records are bitwise identical on 1 and 2 threads, and extending n → 2n leaves the
/// first n records bitwise unchanged (chunks of 4096: the 2n run reuses no state).
#[test]
fn mc18_thread_count_and_extension_do_not_change_records() {
    let (_, mc) = study(&paper(), CLASS5);
    let pool = |n| rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("pool");
    let one = pool(1).install(|| mc.run_in_memory(10_000));
    let two = pool(2).install(|| mc.run_in_memory(10_000));
    assert!(one.values.iter().zip(&two.values).all(|(a, b)| a.to_bits() == b.to_bits()));
    let double = pool(2).install(|| mc.run_in_memory(20_000));
    assert!(one.values.iter().zip(&double.values).all(|(a, b)| a.to_bits() == b.to_bits()));
    let s1 = summarise(&mc, &one);
    let s2 = summarise(&mc, &two);
    assert_eq!(format!("{s1:?}"), format!("{s2:?}"));
}

/// MC20: ISO 1328-1:2013 values for the default gears, classes 4/5/6, as tabulated in §1.2
/// (f_pT, F_pT, F_rT, f_HαT, f_fαT, F_αT, F_βT), computed from the train's own geometry.
#[test]
fn mc20_iso1328_2013_table() {
    let t = paper().validate().expect("valid");
    let table: [(GearKind, [[f64; 7]; 3]); 3] = [
        (
            GearKind::Ring,
            [
                [4.7, 19.0, 17.0, 4.0, 4.7, 6.0, 9.0],
                [6.5, 27.0, 25.0, 5.5, 6.5, 9.0, 13.0],
                [9.5, 39.0, 35.0, 8.0, 9.5, 12.0, 18.0],
            ],
        ),
        (
            GearKind::SmallStar,
            [
                [4.5, 14.0, 13.0, 3.8, 4.7, 6.0, 8.5],
                [6.5, 20.0, 18.0, 5.5, 6.5, 8.5, 12.0],
                [9.0, 29.0, 26.0, 7.5, 9.5, 12.0, 17.0],
            ],
        ),
        (
            GearKind::LargeStar,
            [
                [4.6, 16.0, 15.0, 3.9, 4.7, 6.0, 8.5],
                [6.5, 23.0, 21.0, 5.5, 6.5, 8.5, 12.0],
                [9.0, 33.0, 30.0, 7.5, 9.5, 12.0, 17.0],
            ],
        ),
    ];
    let sun = gear_size(&t, GearKind::Sun);
    let small = gear_size(&t, GearKind::SmallStar);
    assert!((sun.diameter_mm - small.diameter_mm).abs() < 1e-9, "sun and small star share the table row");
    for (kind, rows) in table {
        for (row, class) in rows.iter().zip([4u8, 5, 6]) {
            let v = iso1328_2013(gear_size(&t, kind), class).expect("in range");
            let got = [
                v.single_pitch.rounded_um,
                v.cumulative_pitch.rounded_um,
                v.runout.rounded_um,
                v.profile_slope.rounded_um,
                v.profile_form.rounded_um,
                v.profile_total.rounded_um,
                v.helix_total.rounded_um,
            ];
            for (g, e) in got.iter().zip(row) {
                assert!((g - e).abs() < 1e-9, "{kind:?} class {class}: {got:?} against {row:?}");
            }
            assert!(v.runout.status.starts_with("check"), "F_rT stays marked check");
        }
    }
    // §1.3 example: a P5 bearing of bore 150 mm has K_ia = 8 um
    assert_eq!(iso492_kia_um(Iso492Class::P5, 150.0), Ok(8.0));
}

/// A nonlinear or time-varying model is refused with an error naming the field.
#[test]
fn non_lti_models_are_refused_naming_the_field() {
    for (set, field) in [
        ("stage1.stiffness_model=\"ContactLine\"", "stage1.stiffness_model"),
        ("stage2.law={kind=\"ContactLoss\"}", "stage2.law"),
        ("operating.torque_ramp_s=0.01", "operating.torque_ramp_s"),
    ] {
        let t = paper().with_assignments(&[set]).expect("override").validate().expect("valid");
        let tol = ToleranceSpec::from_toml_str(CLASS5).expect("parses").validate(&t).expect("valid");
        let err = MonteCarlo::new(&t, tol).expect_err("refused").to_string();
        assert!(err.starts_with(field), "{err}");
    }
}

/// Tolerance-file errors name the field and the expectation.
#[test]
fn tolerance_errors_name_the_field() {
    let t = paper().validate().expect("valid");
    let cases = [
        ("[tolerances.gears]\nring = 12", "tolerances.gears.ring"),
        ("[tolerances.gears]\nrign = 5", "rign"),
        ("[tolerances.bearings]\nsun = { iso492_class = \"P5\" }", "tolerances.bearings.sun.bore_mm"),
        ("[tolerances.position]\nring_seat_um = -3", "tolerances.position.ring_seat_um"),
        ("[tolerances.overrides]\n\"p1.7.E\" = { bound_um = 4 }", "tolerances.overrides.\"p1.7.E\""),
        ("[tolerances.distributions]\nvector = \"uniform\"", "tolerances.distributions.vector"),
        ("[monte_carlo]\nquantiles = [0.5, 1.5]", "monte_carlo.quantiles[1]"),
    ];
    for (text, field) in cases {
        let err =
            ToleranceSpec::from_toml_str(text).and_then(|s| s.validate(&t).map(|_| ())).expect_err(text);
        assert!(err.to_string().contains(field), "{text}: {err}");
    }
}
