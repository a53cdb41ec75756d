//! Mesh stiffness from geometry (STIFFNESS.md): ISO 6336-1 Method B (ST1–ST3, ST12), the
//! potential-energy TVMS (ST4–ST10, ST12), the runtime shape table, the realistic presets (ST13)
//! and the geometry errors. The oracle values were computed by the specification's independent
//! numpy prototype; printed values are checked to half a unit of their last printed digit
//! (`assert_printed`), which for the PE results is tighter than the 1e-4 the specification allows
//! for a different grid: this implementation uses the prototype's grid (12 001 section points,
//! 4001 path points, 4096 cycle points).

mod common;

use common::{assert_printed, paper, run};
use epicyclic::gear::Flank;
use epicyclic::mesh::iso6336::{basic_rack_factor, method_b, virtual_teeth, InternalReading, IsoInput};
use epicyclic::mesh::potential_energy::{FlankStiffness, RackFlank};
use epicyclic::mesh::{PathStiffness, StiffnessModel};
use epicyclic::model::{preset, GearTrain, ModelError, StiffnessMean, TrainSpec};

fn train(spec: &TrainSpec) -> GearTrain {
    spec.validate().expect("valid model")
}

fn pe(spec: &TrainSpec, stage: usize, flank: Flank) -> FlankStiffness {
    train(spec).stages[stage].potential_energy(flank).expect("PE geometry")
}

const FLANKS: [Flank; 2] = [Flank::Drive, Flank::Coast];

// ST1: ISO/TR 6336-30 example 1 (KISSsoft reference values): m_n 8 mm, 20°, z 17/103, b 100 mm,
// x 0.145/0, β 15.8°, a_w 500 mm, h_fP = 1.4 m_n. ε_α is formed here from the standard tips
// d_a = d + 2 m_n (1 + x) at a_w. z_n, c′_th and c′ agree with KISSsoft to all 7 printed digits;
// c_γα, c_γβ differ from KISSsoft's 17.46485 / 14.84512 by 1.3e-4 (ε_α from rounded tip data), so
// they are checked against the prototype's values to their printed digits.
#[test]
fn st1_iso_chain_reproduces_the_iso_tr_6336_30_example() {
    let (m, beta, alpha) = (8.0e-3, 15.8_f64.to_radians(), 20.0_f64.to_radians());
    let mt = m / beta.cos();
    let at = (alpha.tan() / beta.cos()).atan();
    let (r1, r2) = (17.0 * mt / 2.0, 103.0 * mt / 2.0);
    let (rb1, rb2) = (r1 * at.cos(), r2 * at.cos());
    let aw = 0.5;
    let awt = ((rb1 + rb2) / aw).acos();
    let (ra1, ra2) = (r1 + m * 1.145, r2 + m);
    let roll = |ra: f64, rb: f64| (ra * ra - rb * rb).sqrt();
    let eps = (roll(ra1, rb1) + roll(ra2, rb2) - aw * awt.sin()) / (std::f64::consts::PI * mt * at.cos());
    assert_printed(eps, "1.54934", "ε_α");
    let beta_b = (beta.tan() * at.cos()).atan();
    let iso = method_b(&IsoInput {
        pinion_teeth: 17,
        wheel_teeth: 103,
        internal: false,
        internal_reading: InternalReading::InfiniteWheel,
        helix_angle_rad: beta,
        base_helix_angle_rad: beta_b,
        rack_pressure_angle_rad: [alpha, alpha],
        rack_dedendum_coeff: [1.4, 1.4],
        profile_shift: [0.145, 0.0],
        face_width_m: 0.1,
        transverse_contact_ratio: eps,
        youngs_modulus_pa: [206e9, 206e9],
        line_load_n_per_mm: None,
    });
    assert_printed(iso.z_n1, "18.9051", "z_n1");
    assert_printed(iso.z_n2.expect("external wheel"), "114.5428", "z_n2");
    assert_printed(iso.c_prime_th_n_per_mm_um, "17.85584", "c′_th");
    assert_printed(iso.c_prime_n_per_mm_um, "12.37047", "c′");
    assert_printed(iso.c_gamma_alpha_n_per_mm_um, "17.46719", "c_γα");
    assert_printed(iso.c_gamma_beta_n_per_mm_um, "14.84711", "c_γβ");
    assert!((iso.c_b - 0.9).abs() < 1e-15, "C_B = {}", iso.c_b);
}

// ST2: the table of §2.7 for the default train (b = 80 mm), both stages and flanks, and the
// negative-z_n2 variant of stage 1.
#[test]
fn st2_iso_values_of_the_default_train_per_flank() {
    let t = train(&paper());
    let table = [
        ([
            (Flank::Drive, "17.9739", "23.2600", "1.8608e9", "19.7710"),
            (Flank::Coast, "14.9848", "24.2879", "1.9430e9", "20.6447"),
        ]),
        ([
            (Flank::Drive, "16.9590", "21.4908", "1.7193e9", "18.2672"),
            (Flank::Coast, "14.1433", "21.6828", "1.7346e9", "18.4304"),
        ]),
    ];
    for (k, rows) in table.iter().enumerate() {
        for &(flank, c_prime, c_ga, kbar, c_gb) in rows {
            let iso = t.stages[k].iso(flank);
            let what = format!("stage {} {flank:?}", k + 1);
            assert_printed(iso.c_prime_n_per_mm_um, c_prime, &format!("{what} c′"));
            assert_printed(iso.c_gamma_alpha_n_per_mm_um, c_ga, &format!("{what} c_γα"));
            assert_printed(iso.c_gamma_beta_n_per_mm_um, c_gb, &format!("{what} c_γβ"));
            assert_printed(iso.k_n_per_m, kbar, &format!("{what} k̄"));
            assert_eq!(iso.load_factor, 1.0, "default line loads are far above 100 N/mm");
        }
    }
    assert_printed(t.stages[0].iso(Flank::Drive).z_n1, "42.3345", "z_n1");
    assert!(t.stages[0].iso(Flank::Drive).z_n2.is_none(), "internal wheel: z_n2 = ∞");
    assert_printed(t.stages[1].iso(Flank::Coast).z_n2.expect("external"), "85.1909", "z_n2");
    let mut spec = paper();
    spec.stage1.iso_internal_reading = InternalReading::NegativeTeeth;
    let s1 = &train(&spec).stages[0];
    assert_printed(s1.iso(Flank::Drive).c_gamma_alpha_n_per_mm_um, "23.9774", "negative z drive c_γα");
    assert_printed(s1.iso(Flank::Coast).c_gamma_alpha_n_per_mm_um, "25.0326", "negative z coast c_γα");
    assert_printed(s1.iso(Flank::Drive).k_n_per_m, "1.9182e9", "negative z drive k̄");
    assert_printed(s1.iso(Flank::Coast).k_n_per_m, "2.0026e9", "negative z coast k̄");
}

// ST3: limits of the ISO chain. Symmetric 20° teeth: both flanks equal the coast column of §2.7.
// Spur, x = 0, C_B = 0.975: c′ = 0.8·0.975/q′ with q′ = C₁ (z_n → ∞), 13.5498 (40/40), 14.3536
// (40/80). C_B at 30/20/25°. c′ does not depend on the module; k̄ is exactly proportional to b.
#[test]
fn st3_iso_limits_and_invariances() {
    let t = train(&preset("symmetric20").expect("preset"));
    for (k, kbar) in [(0, "1.9430e9"), (1, "1.7346e9")] {
        let (d, c) = (t.stages[k].iso(Flank::Drive), t.stages[k].iso(Flank::Coast));
        assert_printed(d.k_n_per_m, kbar, "symmetric drive");
        assert!((d.k_n_per_m - c.k_n_per_m).abs() <= 1e-12 * c.k_n_per_m, "drive = coast");
    }
    let spur = |z1: f64, z2: Option<f64>| {
        let q = epicyclic::mesh::iso6336::q_prime(z1, z2, [0.0, 0.0]);
        0.8 * basic_rack_factor(1.25, 20f64.to_radians()) / q
    };
    assert_printed(spur(1e300, None), "16.5149", "c′ (z_n → ∞)");
    assert_printed(spur(40.0, Some(40.0)), "13.5498", "c′ 40/40");
    assert_printed(spur(40.0, Some(80.0)), "14.3536", "c′ 40/80");
    for (deg, cb) in [(30.0, 1.17), (20.0, 0.975), (25.0, 1.0725)] {
        assert!((basic_rack_factor(1.25, f64::to_radians(deg)) - cb).abs() < 1e-12, "C_B at {deg}°");
    }
    assert!((virtual_teeth(40.0, 0.0, 0.0) - 40.0).abs() < 1e-12);
    let mut spec = paper();
    let base = train(&spec).stages[1].iso(Flank::Drive);
    spec.tooth.module_mm = 12.0;
    let big = train(&spec).stages[1].iso(Flank::Drive);
    assert_printed(base.c_prime_n_per_mm_um, "16.959026", "c′ at 3 mm");
    assert_printed(big.c_prime_n_per_mm_um, "16.959026", "c′ at 12 mm");
    let mut spec = paper();
    spec.stage2.face_width_mm = 160.0;
    let wide = train(&spec).stages[1].iso(Flank::Drive);
    assert!((wide.k_n_per_m / base.k_n_per_m - 2.0).abs() < 1e-14, "k̄ ∝ b");
}

// ST3/§2.2: the load correction applies below 100 N/mm (about T_in < 5893 N·m for stage 1) and
// says so in the notes; at the default load it does not.
#[test]
fn iso_load_correction_applies_only_below_100_n_per_mm_and_is_noted() {
    let mut spec = paper();
    spec.operating.input_torque_nm = 3e5 / 100.0;
    let t = train(&spec);
    let iso = t.stages[0].iso(Flank::Drive);
    assert!((t.stages[0].line_load_n_per_mm - 50.911).abs() < 1e-3, "{}", t.stages[0].line_load_n_per_mm);
    let expected = (t.stages[0].line_load_n_per_mm / 100.0).powf(0.25);
    assert!((iso.load_factor - expected).abs() < 1e-15);
    assert!(iso.notes.iter().any(|n| n.starts_with("load correction applied")), "{:?}", iso.notes);
    assert!(train(&paper()).stages[0].iso(Flank::Drive).notes.iter().all(|n| !n.starts_with("load")));
}

// ST4: the PE results of §3.9 (means, min, max, p-p, harmonics, one-pair maximum) and the
// published default curves (256 points per flank, data/stiffness_tvms_default.csv) pointwise.
#[test]
fn st4_potential_energy_of_the_default_train_matches_the_published_curves() {
    let rows = [
        (
            0,
            Flank::Drive,
            "2.5575e9",
            "2.4649e9",
            "2.6278e9",
            "6.37",
            "26.784",
            [".03145", ".01032", ".00283", ".00179"],
        ),
        (
            0,
            Flank::Coast,
            "3.0422e9",
            "3.0046e9",
            "3.1515e9",
            "4.83",
            "23.956",
            [".01875", ".01018", ".00463", ".00113"],
        ),
        (
            1,
            Flank::Drive,
            "1.6942e9",
            "1.6246e9",
            "1.7343e9",
            "6.48",
            "17.605",
            [".03221", ".01314", ".00097", ".00188"],
        ),
        (
            1,
            Flank::Coast,
            "1.9230e9",
            "1.8866e9",
            "2.0020e9",
            "6.00",
            "15.637",
            [".02843", ".01197", ".00190", ".00081"],
        ),
    ];
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/stiffness_tvms_default.csv"
    ))
    .expect("curve file");
    let curves: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split(',').map(|v| v.trim().parse().expect("number")).collect())
        .collect();
    assert_eq!(curves.len(), 256);
    let spec = paper();
    for (col, (k, flank, mean, min, max, pp, one, amps)) in rows.into_iter().enumerate() {
        let p = pe(&spec, k, flank);
        let s = p.summary();
        let what = format!("stage {} {flank:?}", k + 1);
        assert_printed(s.mean_n_per_m, mean, &format!("{what} mean"));
        assert_printed(s.min_n_per_m, min, &format!("{what} min"));
        assert_printed(s.max_n_per_m, max, &format!("{what} max"));
        assert_printed(100.0 * s.peak_to_peak_ratio, pp, &format!("{what} p-p %"));
        assert_printed(s.one_pair_max_n_per_mm_um, one, &format!("{what} one-pair max"));
        for (n, a) in amps.iter().enumerate() {
            assert_printed(s.amplitudes[n], &format!("0{a}"), &format!("{what} A{}", n + 1));
        }
        // pointwise against the prototype's curve: the same grids, so 1e-6 relative
        for row in &curves {
            let (tau, expected) = (row[0], row[col + 1]);
            let got = p.table.mesh_stiffness(tau);
            assert!((got / expected - 1.0).abs() < 1e-6, "{what} τ = {tau}: {got:e} vs {expected:e}");
        }
    }
}

// ST5: the part split at the reference circle, drive flank, per unit width [1e-12 m²/N].
#[test]
fn st5_part_split_at_the_reference_circle() {
    let spec = paper();
    let s1 = pe(&spec, 0, Flank::Drive);
    let s2 = pe(&spec, 1, Flank::Drive);
    let cases = [
        (s1.split_at_reference[0], ["0.7173", "6.3161", "0.7384", "0"], "ring"),
        (s1.split_at_reference[1], ["1.0327", "7.3066", "0.6800", "16.8059"], "small star"),
        (s2.split_at_reference[0], ["0.8742", "6.8960", "0.7042", "18.7426"], "large star"),
        (s2.split_at_reference[1], ["1.0327", "7.3066", "0.6800", "16.8059"], "sun"),
    ];
    for (parts, printed, name) in cases {
        let got = [parts.bending, parts.shear, parts.axial, parts.foundation].map(|v| v * 1e12);
        for (g, p) in got.iter().zip(printed) {
            assert_printed(*g, p, name);
        }
    }
    assert_printed(s1.hertz_compliance * 1e12, "5.6245", "q_h");
}

// ST6: symmetric teeth give drive = coast exactly (1e-12); helical means and p-p; spur meshes:
// ε_α, mean, min, max, the double-contact fraction equals ε_α − 1 and k(τ) jumps exactly at the
// entry (τ = 0) and the exit (τ = ε_α − 1) of a pair. (STIFFNESS.md says "the largest jump sits at
// τ = ε_α − 1"; that holds for stage 1, while in stage 2 the entry jump is the larger one.)
#[test]
fn st6_symmetric_teeth_and_spur_meshes() {
    let spec = preset("symmetric20").expect("preset");
    for (k, mean, pp) in [(0, "2.9000e9", "4.82"), (1, "1.8429e9", "5.96")] {
        let (d, c) = (pe(&spec, k, Flank::Drive), pe(&spec, k, Flank::Coast));
        let (kd, kc) = (d.curve(512), c.curve(512));
        assert!(kd.iter().zip(&kc).all(|(a, b)| (a - b).abs() <= 1e-12 * a), "stage {k}: drive = coast");
        let s = d.summary();
        assert_printed(s.mean_n_per_m, mean, "symmetric mean");
        assert_printed(100.0 * s.peak_to_peak_ratio, pp, "symmetric p-p");
    }
    let mut spur = spec.clone();
    spur.tooth.helix_angle_deg = 0.0;
    let t = train(&spur);
    for (k, eps, mean, min, max) in [
        (0, "1.899654", "2.8204e9", "1.6988e9", "3.0303e9"),
        (1, "1.769640", "1.7889e9", "1.1209e9", "2.0230e9"),
    ] {
        let e = t.stages[k].mesh.drive.transverse_contact_ratio;
        assert_printed(e, eps, "spur ε_α");
        let p = t.stages[k].potential_energy(Flank::Drive).expect("PE");
        let s = p.summary();
        assert_printed(s.mean_n_per_m, mean, "spur mean");
        assert_printed(s.min_n_per_m, min, "spur min");
        assert_printed(s.max_n_per_m, max, "spur max");
        let n = 4096;
        let curve = p.curve(n);
        let threshold = 0.5 * (s.min_n_per_m + s.max_n_per_m);
        let double = curve.iter().filter(|&&v| v > threshold).count() as f64 / n as f64;
        assert!((double - (e - 1.0)).abs() < 1e-3, "double-contact fraction {double} vs {}", e - 1.0);
        // the two largest jumps: a pair enters at τ = 0 (the wrap from the last point) and one
        // leaves at τ = ε_α − 1; between them the curve is continuous
        let d = |i: usize| (curve[(i + 1) % n] - curve[i]).abs();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| d(j).total_cmp(&d(i)));
        let mut at: Vec<f64> = order[..2].iter().map(|&i| (i as f64 + 1.0) / n as f64 % 1.0).collect();
        at.sort_by(f64::total_cmp);
        assert!(at[0] == 0.0, "a pair enters at τ = 0: jumps at {at:?}");
        assert!(
            (at[1] - (e - 1.0)).abs() < 1.0 / n as f64,
            "exit jump at τ = {}, ε_α − 1 = {}",
            at[1],
            e - 1.0
        );
        assert!(d(order[2]) < 0.05 * d(order[1]), "no third jump");
    }
    assert_printed(t.stages[0].iso(Flank::Drive).k_n_per_m, "2.0444e9", "spur ISO stage 1");
    assert_printed(t.stages[1].iso(Flank::Drive).k_n_per_m, "1.8111e9", "spur ISO stage 2");
}

// §3.2: the rack-generated fillet meets the involute at the form radius r_F with the same point
// (the prototype agrees to 1e-15; here 1e-12 relative to the radius, after the trigonometry).
#[test]
fn fillet_meets_the_involute_at_the_form_radius() {
    let t = train(&paper());
    for gear in [t.sun.gear, t.large_stars[0].gear, t.small_stars[0].gear] {
        for flank in FLANKS {
            let rack = RackFlank::of(&gear, flank, 0.30851);
            let last = *rack.fillet(&gear).last().expect("points");
            let rf = rack.form_radius_m(&gear, flank);
            let psi = gear.half_thickness_angle_rad(flank, rf).expect("outside the base circle");
            let (x, y) = (rf * psi.sin(), rf * psi.cos());
            let d = ((last.0 - x).powi(2) + (last.1 - y).powi(2)).sqrt();
            assert!(d < 1e-12 * rf, "{flank:?} z = {}: gap {d:e} m", gear.teeth);
            let first = rack.fillet(&gear)[0];
            let r0 = (first.0.powi(2) + first.1.powi(2)).sqrt();
            assert!((r0 - gear.root_radius_m()).abs() < 1e-12, "fillet starts on the root circle");
        }
    }
}

// ST7: helical slicing. n_s midpoint slices converge to the closed formula as O(1/n_s): max
// relative difference 5.18e-3 (100 slices) and 1.60e-3 (400), a ratio near 3.2. The grid mean
// equals the exact b 𝒦(g_α)/p_bt to 1e-8 (the tabulation error STIFFNESS.md §4 states); the exact
// mean itself agrees with the prototype's 1.6941627125e9 to 6e-7 (both integrate κ by trapezoids
// on 4001 path points; the spec allows 1e-4 for PE results), checked to 1e-6.
#[test]
fn st7_discrete_slices_converge_to_the_closed_formula() {
    let p = pe(&paper(), 1, Flank::Drive);
    let n = 1024;
    let exact: Vec<f64> = p.curve(n);
    let err = |slices| {
        (0..n)
            .map(|i| (p.table.mesh_stiffness_sliced(i as f64 / n as f64, slices) / exact[i] - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let (e100, e400) = (err(100), err(400));
    assert_printed(e100, "5.18e-3", "100 slices");
    assert_printed(e400, "1.60e-3", "400 slices");
    assert!((e100 / e400 - 3.2).abs() < 0.1, "ratio {}", e100 / e400);
    let s = p.summary();
    assert!(
        (s.exact_mean_n_per_m / 1.6941627125e9 - 1.0).abs() < 1e-6,
        "exact mean {:e}",
        s.exact_mean_n_per_m
    );
    assert!((s.mean_n_per_m / s.exact_mean_n_per_m - 1.0).abs() < 1e-8, "grid mean");
}

// ST8: scaling laws. k̄/b is the same for b = 40, 80, 160 mm; doubling the module at fixed z, b,
// bore ratio and ρ_f* leaves k̄ unchanged (helical) and the whole spur curve unchanged; doubling E
// doubles k (ν fixed, every compliance ∝ 1/E).
#[test]
fn st8_scaling_with_face_width_module_and_modulus() {
    let stage2 = |f: &dyn Fn(&mut TrainSpec)| {
        let mut spec = paper();
        f(&mut spec);
        pe(&spec, 1, Flank::Drive)
    };
    let per_width: Vec<f64> = [40.0, 80.0, 160.0]
        .iter()
        .map(|&b| stage2(&|s| s.stage2.face_width_mm = b).summary().exact_mean_n_per_m / (b * 1e-3))
        .collect();
    // identical to round-off for every b; the value agrees with the prototype's 2.11770338e10 to
    // 6e-7 (see ST7), checked to 1e-6
    assert!(per_width.iter().all(|v| (v / per_width[1] - 1.0).abs() < 1e-12), "{per_width:?}");
    assert!((per_width[1] / 2.11770338e10 - 1.0).abs() < 1e-6, "{per_width:?}");
    let base = stage2(&|_| {}).summary().exact_mean_n_per_m;
    let big = stage2(&|s| s.tooth.module_mm = 6.0).summary().exact_mean_n_per_m;
    assert!((big / base - 1.0).abs() < 1e-9, "module ratio {}", big / base);
    let spur = |m: f64| {
        stage2(&|s| {
            s.tooth.helix_angle_deg = 0.0;
            s.tooth.module_mm = m;
        })
        .curve(256)
    };
    let (a, b) = (spur(3.0), spur(6.0));
    assert!(a.iter().zip(&b).all(|(x, y)| (x / y - 1.0).abs() < 1e-9), "spur curve module-invariant");
    let stiff = stage2(&|s| s.material.youngs_modulus_gpa = 412.0).summary().exact_mean_n_per_m;
    assert!((stiff / base - 2.0).abs() < 1e-12, "E doubled: {}", stiff / base);
}

// ST9: the helical mesh's Fourier coefficient n is the spur slice's times b e^{−iπnε_β}
// sinc(n ε_β) (stage 2 drive, ε_β = 1.790884). The helical curve is continuous, so its 4096-point
// DFT is accurate; its cosine amplitudes 2|ĉ_n| are STIFFNESS.md's 5.4573e7 (n = 1) and 2.2253e7
// (n = 2) N/m (the spec calls them |ĉ_n|), checked to 1e-4, the PE tolerance (n = 1 is 5.457246e7
// here). The spur slice jumps where pairs enter and leave, so a sampled DFT of it depends on the
// sample at the jump at the 1e-3 level (the spec's 5.4564e7 vs 5.4573e7); here its coefficients
// are the exact integrals (1/p_bt) ∫ κ(ξ) e^{−2πinξ/p_bt} dξ over the path (trapezoids on the
// 4001-point table), and the relation is checked to 1e-4.
#[test]
fn st9_helical_harmonics_are_the_spur_slice_times_the_sinc() {
    let t = train(&paper());
    let eps_beta = t.stages[1].mesh.overlap_ratio();
    assert_printed(eps_beta, "1.790884", "ε_β");
    let p = t.stages[1].potential_energy(Flank::Drive).expect("PE");
    let n = 4096;
    let helical = p.curve(n);
    let table = &p.table;
    let dft = |h: usize| {
        let (mut re, mut im) = (0.0, 0.0);
        for (i, x) in helical.iter().enumerate() {
            let arg = -std::f64::consts::TAU * (h * i) as f64 / n as f64;
            re += x * arg.cos();
            im += x * arg.sin();
        }
        2.0 * (re * re + im * im).sqrt() / n as f64
    };
    let spur = |h: usize| {
        let (mut re, mut im) = (0.0, 0.0);
        for i in 1..table.xi_m.len() {
            let d = table.xi_m[i] - table.xi_m[i - 1];
            for j in [i - 1, i] {
                let arg = -std::f64::consts::TAU * h as f64 * table.xi_m[j] / table.pitch_m;
                re += 0.5 * d * table.kappa_n_per_m2[j] * arg.cos();
                im += 0.5 * d * table.kappa_n_per_m2[j] * arg.sin();
            }
        }
        2.0 * (re * re + im * im).sqrt() / table.pitch_m
    };
    for (h, printed) in [(1, 5.4573e7), (2, 2.2253e7)] {
        let x = std::f64::consts::PI * h as f64 * eps_beta;
        let sinc = (x.sin() / x).abs();
        let (hel, sp) = (dft(h), spur(h) * table.width_m * sinc);
        assert!((hel / printed - 1.0).abs() < 1e-4, "helical n = {h}: {hel:e} vs {printed:e}");
        assert!((hel / sp - 1.0).abs() < 1e-4, "n = {h}: helical {hel:e} vs spur × b sinc {sp:e}");
    }
}

// ST10: shape harmonics A_n of the contact-line model (MODEL §6.4) next to the PE ones: the PE
// shape has a first harmonic about 30 % and a second about 17 % smaller (stage 1).
#[test]
fn st10_contact_line_harmonics_exceed_the_potential_energy_ones() {
    let t = train(&paper());
    for (k, printed) in [(0, [".04682", ".01232", ".00438"]), (1, [".04585", ".01584", ".00183"])] {
        let f = t.stages[k].mesh.drive;
        let v = epicyclic::mesh::StiffnessVariation {
            model: StiffnessModel::ContactLine,
            rotor: 0,
            teeth_factor: 1.0,
            star_angle_rad: 0.0,
            phase_offset: 0.0,
            contact_ratio: f.transverse_contact_ratio,
            base_pitch_m: f.transverse_base_pitch_m,
            face_width_m: t.stages[k].mesh.face_width_m,
            base_helix_rad: f.base_helix_angle_rad,
        };
        let n = 4096;
        for (h, a) in printed.iter().enumerate() {
            let (mut re, mut im) = (0.0, 0.0);
            for i in 0..n {
                let tau = i as f64 / n as f64;
                let arg = -std::f64::consts::TAU * ((h + 1) * i) as f64 / n as f64;
                re += v.factor(tau) * arg.cos();
                im += v.factor(tau) * arg.sin();
            }
            assert_printed(2.0 * (re * re + im * im).sqrt() / n as f64, &format!("0{a}"), "contact-line A_n");
        }
        let pe_a = t.stages[k].potential_energy(Flank::Drive).expect("PE").summary().amplitudes;
        assert!(pe_a[0] < 0.75 * 0.04682_f64.max(0.04585), "PE A1 smaller than the contact-line A1");
    }
}

// ST12: the drive pressure-angle sweep (coast 20°), drive flank, ISO and PE means [e9 N/m].
#[test]
fn st12_drive_pressure_angle_sweep() {
    let rows = [
        (20.0, ["1.9430", "1.7346"], ["2.9000", "1.8429"]),
        (24.0, ["1.8764", "1.7078"], ["2.7018", "1.7573"]),
        (28.0, ["1.8571", "1.7092"], ["2.5905", "1.7084"]),
        (30.0, ["1.8608", "1.7193"], ["2.5575", "1.6942"]),
        (34.0, ["1.8904", "1.7565"], ["2.5349", "1.6914"]),
    ];
    for (deg, iso, pe_means) in rows {
        let mut spec = paper();
        spec.stage1.drive_pressure_angle_deg = deg;
        spec.stage2.drive_pressure_angle_deg = deg;
        let t = train(&spec);
        for k in 0..2 {
            assert_printed(
                t.stages[k].iso(Flank::Drive).k_n_per_m / 1e9,
                iso[k],
                &format!("ISO {deg}° stage {}", k + 1),
            );
            let mean = t.stages[k].potential_energy(Flank::Drive).expect("PE").summary().exact_mean_n_per_m;
            assert_printed(mean / 1e9, pe_means[k], &format!("PE {deg}° stage {}", k + 1));
        }
    }
}

// §3.8: the solvers' compact shape (257 Hermite nodes) reproduces k(τ)/k̄ of the full table to
// 1e-6 and has cycle mean 1 (to 1e-8, the error of a 4096-point rectangle rule on a curve with
// kinks, STIFFNESS.md §4).
#[test]
fn runtime_shape_reproduces_the_full_table() {
    let spec = paper();
    for k in 0..2 {
        let p = pe(&spec, k, Flank::Drive);
        let shape = PathStiffness::from_table(&p.table);
        let mean = p.table.exact_mean_n_per_m();
        let n = 4096;
        let mut sum = 0.0;
        for i in 0..n {
            let tau = i as f64 / n as f64;
            let s = shape.factor(tau);
            sum += s;
            assert!((s - p.table.mesh_stiffness(tau) / mean).abs() < 1e-6, "stage {k} τ = {tau}");
        }
        assert!((sum / n as f64 - 1.0).abs() < 1e-8, "mean {}", sum / n as f64);
    }
}

// ST13: stage LSC of the exact periodic solution with the `realistic` preset (ISO drive means,
// constant): 1.058417 for both stages, to 1e-6 (the exact solution's own accuracy is ~1e-12, the
// prototype printed six decimals). The same with the negative-z_n2 reading (1.059647) and with the
// PE means (1.071676).
#[test]
fn st13_realistic_preset_gives_the_published_lsc() {
    let realistic = preset("realistic").expect("preset");
    let t = train(&realistic);
    assert_printed(t.stages[0].stiffness_n_per_m, "1.8608e9", "k̄₁");
    assert_printed(t.stages[1].stiffness_n_per_m, "1.7193e9", "k̄₂");
    let lsc = |spec: &TrainSpec| run(spec).sharing.stages.iter().map(|s| s.lsc).collect::<Vec<_>>();
    for (what, spec, expected) in [
        ("ISO", realistic.clone(), 1.058417),
        (
            "ISO negative z",
            {
                let mut s = realistic.clone();
                s.stage1.iso_internal_reading = InternalReading::NegativeTeeth;
                s
            },
            1.059647,
        ),
        (
            "PE means",
            {
                let mut s = realistic.clone();
                s.stage1.stiffness_mean = StiffnessMean::PotentialEnergy;
                s.stage2.stiffness_mean = StiffnessMean::PotentialEnergy;
                s
            },
            1.071676,
        ),
    ] {
        for (k, v) in lsc(&spec).into_iter().enumerate() {
            assert!((v - expected).abs() < 1e-6, "{what} stage {}: {v} vs {expected}", k + 1);
        }
    }
}

// `realistic-tv` carries the PE shape to the solvers; show-model's resolved spec writes the
// computed mean and validates to the same train.
#[test]
fn realistic_tv_builds_the_potential_energy_shape_and_resolves_stably() {
    let spec = preset("realistic-tv").expect("preset");
    let t = train(&spec);
    assert!(matches!(t.stages[0].stiffness_model, StiffnessModel::PathTable(_)));
    assert!(!t.is_linear_time_invariant());
    let resolved = spec.resolved().expect("resolved");
    assert_printed(resolved.stage1.mesh_stiffness_n_per_m, "1.8608e9", "resolved k̄₁");
    assert_eq!(resolved.tooth.rack_tip_radius_coeff.map(|c| (c * 1e5).round()), Some(30851.0));
    let again = TrainSpec::from_toml_str(&resolved.to_toml_string().expect("toml")).expect("parse");
    assert_eq!(train(&again).stages, t.stages);
}

fn invalid_path(spec: &TrainSpec) -> String {
    match spec.validate() {
        Err(ModelError::Invalid { path, value, expected }) => format!("{path} = {value}: {expected}"),
        other => panic!("expected an invalid field, got {other:?}"),
    }
}

// Bad geometry names the field: a bore beyond the root, a rack tip radius that does not fit, a
// non-physical material; with the PE model requested only (the paper's stiffness needs none).
#[test]
fn bad_geometry_for_the_stiffness_models_names_the_field() {
    let mut spec = preset("realistic-tv").expect("preset");
    spec.material.bore_ratio = 0.95;
    let m = invalid_path(&spec);
    assert!(m.starts_with("material.bore_ratio = 0.95 (bore radius"), "{m}");
    let mut spec = preset("realistic-tv").expect("preset");
    spec.tooth.rack_tip_radius_coeff = Some(0.45);
    let m = invalid_path(&spec);
    assert!(m.starts_with("tooth.rack_tip_radius_coeff = 0.45: stage1: must lie in (0, 0.30851]"), "{m}");
    let mut spec = preset("realistic").expect("preset");
    spec.material.youngs_modulus_gpa = -1.0;
    assert!(invalid_path(&spec).starts_with("material.youngs_modulus_gpa = -1 GPa"));
    let mut spec = paper();
    spec.material.bore_ratio = 0.95;
    assert!(spec.validate().is_ok(), "the paper's stiffness does not use the bores for stiffness");
}

// The rack tip radius default of S9: 0.30851 for 20°/30°, 0.37995 for 20°/20°.
#[test]
fn default_rack_tip_radius_follows_s9() {
    use epicyclic::mesh::potential_energy::default_tip_radius_coeff;
    let r = |a: f64, b: f64| default_tip_radius_coeff(1.0, 1.25, [a.to_radians(), b.to_radians()]);
    assert_printed(r(30.0, 20.0), "0.30851", "20°/30°");
    assert_printed(r(20.0, 20.0), "0.37995", "20°/20°");
}

// ST11, the external anchor (STIFFNESS.md §5): ross-rotordynamics 3.1.0 on its own fixture
// (62/62, m 2 mm, b 20 mm, 20° spur, bore 35 mm; `Mesh(gear_tvms, deepcopy(gear_tvms))`, 1000
// points with the end point, measured for this test: mean 3.736548e8, min 2.293235e8, max
// 4.195694e8 N/m). This specification's three formula choices (§5.3) raise ross's mean by the
// factor 1.0449 the prototype found; checked to 1e-4 (the PE tolerance, and the last printed digit
// of the factor). The pair is the one of examples/pairs/ross_62_62.toml.
#[test]
fn st11_ross_case_differs_from_ross_by_the_three_documented_choices() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/pairs/ross_62_62.toml"))
            .expect("pair file");
    let pair = epicyclic::model::PairSpec::from_toml_str(&text).expect("parse").validate().expect("valid");
    let s = FlankStiffness::new(&pair, Flank::Drive).expect("PE").summary();
    let ratio = s.mean_n_per_m / 3.736548e8;
    assert!((ratio - 1.0449).abs() < 1e-4, "mean {:e}, ratio to ross {ratio}", s.mean_n_per_m);
}
