//! Geometry oracles of CONTACT.md §8: CO1 (closed-form gap against brute-force involute
//! intersection), CO2 (linearisation equals the lumped mesh vectors; exact gradient), CO7
//! (backlash from the tooth thickness) and the §2.2 tables.

use super::*;
use crate::gear::Flank;
use crate::model::{preset, ErrorsSpec, TrainSpec};
use std::f64::consts::TAU;

fn model_of(spec: &TrainSpec) -> ContactModel {
    ContactModel::new(&spec.validate().expect("valid")).expect("contact model")
}

fn paper() -> ContactModel {
    model_of(&preset("paper").expect("preset"))
}

/// A small deterministic generator in [−1, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        2.0 * ((self.0 >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}

/// A perturbed state: random angles (tens of radians), 0.1 mm centre offsets, small z.
fn random_state(model: &ContactModel, rng: &mut Rng) -> Vec<f64> {
    let mut q = vec![0.0; model.dof_count()];
    for b in 0..model.bodies.len() {
        q[4 * b] = 30.0 * rng.next();
        q[4 * b + 1] = 1e-4 * rng.next();
        q[4 * b + 2] = 1e-4 * rng.next();
        q[4 * b + 3] = 1e-5 * rng.next();
    }
    q
}

/// Crossing of the involute of side `side` of the tooth with base-point angle λ with the line
/// through `origin` along `dir`: every root of the signed distance on the physical branch (roll
/// angle of sign −o, up to 1.2 rad, beyond every tip) by scanning and bisection, keeping the one
/// where the involute is normal to the line (the other root is an oblique crossing of the line's
/// far half, not a contact). Returns the point and |cos| of the angle between flank and line.
fn brute_crossing(
    teeth: &ToothSet,
    side: usize,
    centre: [f64; 2],
    lambda: f64,
    origin: [f64; 2],
    dir: [f64; 2],
) -> Option<([f64; 2], f64)> {
    let o = teeth.sides[side].orientation;
    let normal = [-dir[1], dir[0]];
    let point = |phi: f64| {
        let p = teeth.involute_point_m(side, lambda, phi);
        [centre[0] + p[0], centre[1] + p[1]]
    };
    let h = |phi: f64| along(point(phi), origin, normal);
    let steps = 1200;
    let mut best: Option<([f64; 2], f64)> = None;
    for i in 0..steps {
        let (mut lo, mut hi) = (-o * 1.2 * i as f64 / steps as f64, -o * 1.2 * (i + 1) as f64 / steps as f64);
        if h(lo).signum() == h(hi).signum() {
            continue;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if h(mid).signum() == h(lo).signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let phi = 0.5 * (lo + hi);
        let (p1, p2) = (point(phi + 1e-7), point(phi - 1e-7));
        let tangent = [p1[0] - p2[0], p1[1] - p2[1]];
        let cos = (along(tangent, [0.0, 0.0], dir) / tangent[0].hypot(tangent[1])).abs();
        if best.is_none_or(|(_, c)| cos < c) {
            best = Some((point(phi), cos));
        }
    }
    best
}

fn along(p: [f64; 2], q: [f64; 2], d: [f64; 2]) -> f64 {
    (p[0] - q[0]) * d[0] + (p[1] - q[1]) * d[1]
}

/// All crossings of side `side` of every tooth of body b within the flank's roll range.
fn crossings(teeth: &ToothSet, side: usize, pose: &BodyPose, line: &LineOfAction) -> Vec<[f64; 2]> {
    (0..teeth.teeth)
        .filter_map(|k| {
            let lambda = pose.theta_rad
                + TAU * f64::from(k) / f64::from(teeth.teeth)
                + teeth.sides[side].base_point_rad;
            brute_crossing(teeth, side, pose.centre_m, lambda, line.tangency_b_m, line.direction)
                .filter(|(_, cos)| *cos < 1e-6)
                .map(|(x, _)| x)
        })
        .collect()
}

// CO1: the closed-form gap of §3.3 equals a brute-force intersection of the involute curves of
// §2.2 with the current line, for both stages and both flanks, with 0.1 mm centre offsets and
// arbitrary angles. The prototype agreed to 4e-16 m; bisection to the last bit plus the
// subtraction of coordinates of 0.2 m leave a few 1e-16 m, so 5e-15 m.
#[test]
fn closed_form_gap_equals_brute_force_involute_intersection() {
    let model = paper();
    let mut ev = ContactEvaluator::new(&model);
    let mut rng = Rng(7);
    for _ in 0..3 {
        let q = random_state(&model, &mut rng);
        let poses = ev.poses(&q).to_vec();
        for f in model.flanks.iter().filter(|f| f.pair.star == 1) {
            let p = &f.pair;
            let (pa, pb) = (&poses[p.body_a], &poses[p.body_b]);
            let line = p.line(pa.centre_m, pb.centre_m).expect("line");
            let closed = p.slice_gap(&line, [pa.theta_rad, pb.theta_rad], [0.0, 0.0]).gap_t_m;
            let xa = crossings(&p.teeth_a, p.side_a, pa, &line);
            let xb = crossings(&p.teeth_b, p.side_b, pb, &line);
            let brute = xa
                .iter()
                .flat_map(|a| xb.iter().map(move |b| along(*a, *b, line.direction)))
                .min_by(|x, y| x.abs().total_cmp(&y.abs()))
                .expect("crossings");
            assert!(
                (brute - closed).abs() < 5e-15,
                "{:?} stage {}: brute {brute:e} closed {closed:e}",
                p.flank,
                p.stage
            );
        }
    }
}

// CO1: the inv-α_w closed forms of §3.3 on the drive flank, modulo p_bt (round-off of the
// angles of tens of radians times 0.2 m: 1e-13 m).
#[test]
fn involute_function_closed_forms_give_the_same_drive_gap() {
    let model = paper();
    let mut ev = ContactEvaluator::new(&model);
    let mut rng = Rng(11);
    let q = random_state(&model, &mut rng);
    let poses = ev.poses(&q).to_vec();
    for f in model.flanks.iter().filter(|f| f.pair.flank == Flank::Drive) {
        let p = &f.pair;
        let (pa, pb) = (&poses[p.body_a], &poses[p.body_b]);
        let line = p.line(pa.centre_m, pb.centre_m).expect("line");
        let closed = p.slice_gap(&line, [pa.theta_rad, pb.theta_rad], [0.0, 0.0]).gap_t_m;
        let (ra, rb) = (p.base_radius_a_m(), p.base_radius_b_m());
        let la = pa.theta_rad + p.teeth_a.sides[p.side_a].base_point_rad;
        let lb = pb.theta_rad + p.teeth_b.sides[p.side_b].base_point_rad;
        let (star, central) =
            if p.internal { (pb.centre_m, pa.centre_m) } else { (pa.centre_m, pb.centre_m) };
        let psi = (star[1] - central[1]).atan2(star[0] - central[0]);
        let inv = crate::gear::involute(line.working_angle_rad);
        let raw = if p.internal {
            (ra - rb) * (inv - psi) + ra * la - rb * lb
        } else {
            ra * la + rb * lb - (ra + rb) * (psi + inv) - std::f64::consts::PI * ra
        };
        let reduced = raw - p.base_pitch_m * (raw / p.base_pitch_m).round();
        assert!((reduced - closed).abs() < 1e-13, "stage {}: {reduced:e} vs {closed:e}", p.stage);
    }
}

// CO1: the closed-form crossing P_k = T + r_b (λ_k − τ) t(τ) (§2.3) lies on the involute of tooth
// k (1e-15 m), the flank is normal to the line there (finite-difference limit 1e-9), and tooth A's
// material lies on the −d side and B's on the +d side of its crossing, for every active crossing.
#[test]
fn flanks_cross_the_line_normally_with_material_on_the_expected_sides() {
    let model = paper();
    let mut ev = ContactEvaluator::new(&model);
    let (q, _) = model.nominal_state(0.0);
    let poses = ev.poses(&q).to_vec();
    let mut checked = 0;
    for f in &model.flanks {
        let p = &f.pair;
        let line = p.line(poses[p.body_a].centre_m, poses[p.body_b].centre_m).expect("line");
        let sides = [
            (&p.teeth_a, p.side_a, &poses[p.body_a], line.tangency_a_m, line.normal_a, -1.0),
            (&p.teeth_b, p.side_b, &poses[p.body_b], line.tangency_b_m, line.normal_b, 1.0),
        ];
        for (teeth, side, pose, tangency, n, sign) in sides {
            let fs = &teeth.sides[side];
            let (o, rb) = (fs.orientation, fs.base_radius_m);
            let tau = n[1].atan2(n[0]);
            let t = [-n[1], n[0]];
            for k in 0..teeth.teeth {
                let centre_line = pose.theta_rad + TAU * f64::from(k) / f64::from(teeth.teeth);
                let lambda = centre_line + fs.base_point_rad;
                let x = o * (o * (lambda - tau)).rem_euclid(TAU);
                let roll = o * rb * x;
                if roll < fs.roll_range_m.0 || roll > fs.roll_range_m.1 {
                    continue;
                }
                let closed = [tangency[0] + rb * x * t[0], tangency[1] + rb * x * t[1]];
                let curve = teeth.involute_point_m(side, lambda, -x);
                let on = [pose.centre_m[0] + curve[0], pose.centre_m[1] + curve[1]];
                assert!((on[0] - closed[0]).hypot(on[1] - closed[1]) < 1e-15, "P_k off the involute");
                let (p1, p2) = (
                    teeth.involute_point_m(side, lambda, -x + 1e-5),
                    teeth.involute_point_m(side, lambda, -x - 1e-5),
                );
                let tangent = [p1[0] - p2[0], p1[1] - p2[1]];
                let cos = along(tangent, [0.0, 0.0], line.direction) / tangent[0].hypot(tangent[1]);
                assert!(cos.abs() < 1e-9, "flank not normal to the line: {cos:e}");
                let rho = (closed[0] - pose.centre_m[0]).hypot(closed[1] - pose.centre_m[1]);
                let mid =
                    [pose.centre_m[0] + rho * centre_line.cos(), pose.centre_m[1] + rho * centre_line.sin()];
                assert!(
                    sign * along(mid, closed, line.direction) > 0.0,
                    "{:?} stage {} tooth {k}: material on the wrong side",
                    p.flank,
                    p.stage
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 4 * model.flanks.len(), "{checked} crossings checked");
}

// §2.2: the flank of side ± at radius ρ lies at polar angle θ + 2πk/z ± ψ^±(ρ) about the centre
// (the base-point angles λ₀ and the half-thickness formula agree; round-off 1e-12 rad).
#[test]
fn base_point_angles_place_the_flanks_at_the_tooth_half_thickness() {
    let model = paper();
    for body in &model.bodies[..4] {
        let t = &body.teeth;
        for side in [CCW, CW] {
            let s = &t.sides[side];
            for roll in [0.2, 0.6, 1.0] {
                let (lo, hi) = s.roll_range_m;
                let sr = lo + roll * (hi - lo);
                let phi = -s.orientation * sr / s.base_radius_m;
                let p = t.involute_point_m(side, s.base_point_rad, phi);
                let rho = p[0].hypot(p[1]);
                let psi = t.half_thickness_rad(side, rho).expect("outside the base circle");
                let expected = if side == CCW { psi } else { -psi };
                let angle = p[1].atan2(p[0]);
                assert!((angle - expected).abs() < 1e-12, "{} side {side}: {angle} vs {expected}", body.name);
            }
        }
    }
}

// CO2: at the assembled, error-free state c_f ∇δ_t, converted to u-units (∂/∂u = r_b⁻¹ ∂/∂θ),
// equals MODEL's mesh vector g_m for all 2N meshes (prototype: 1.1e-16).
#[test]
fn gap_gradient_at_assembly_equals_the_lumped_mesh_vectors() {
    let mut spec = preset("paper").expect("preset");
    spec.errors = ErrorsSpec::zero();
    let model = model_of(&spec);
    let mut ev = ContactEvaluator::new(&model);
    let (q, v) = model.nominal_state(0.0);
    let mut f = vec![0.0; model.dof_count()];
    ev.internal_force(&q, &v, &mut f);
    for (m, mesh) in model.layout.meshes.iter().enumerate() {
        let st = &ev.flanks[2 * m];
        let mut dense = vec![0.0; model.dof_count()];
        for (&i, &g) in st.dofs.iter().zip(&st.gradient) {
            dense[i] += if i % 4 == 0 { g / model.bodies[i / 4].drive_base_radius_m } else { g };
        }
        let mut lumped = vec![0.0; model.dof_count()];
        mesh.g.axpy(1.0, &mut lumped);
        for (i, (a, b)) in dense.iter().zip(&lumped).enumerate() {
            assert!((a - b).abs() < 1e-15, "mesh {m} dof {}: {a} vs {b}", model.dof_name(i));
        }
    }
}

/// Drive-flank transverse gap of flank k at slice plane Z = 0 as a function of q.
fn gap_of(model: &ContactModel, k: usize, q: &[f64]) -> f64 {
    let mut ev = ContactEvaluator::new(model);
    let poses = ev.poses(q).to_vec();
    let p = &model.flanks[k].pair;
    let (pa, pb) = (&poses[p.body_a], &poses[p.body_b]);
    let line = p.line(pa.centre_m, pb.centre_m).expect("line");
    p.slice_gap(&line, [pa.theta_rad, pb.theta_rad], [-pa.z_m, -pb.z_m]).gap_t_m
}

// CO2/§4.4: the analytic gradient is exact at perturbed states with errors: central differences
// agree to 1e-8 relative to the largest entry (the noise of differencing a gap of µm–mm built
// from coordinates of 0.2 m).
#[test]
fn analytic_gap_gradient_matches_finite_differences_at_perturbed_states() {
    let model = paper();
    let mut rng = Rng(3);
    let q = random_state(&model, &mut rng);
    let mut ev = ContactEvaluator::new(&model);
    let v = vec![0.0; model.dof_count()];
    let mut f = vec![0.0; model.dof_count()];
    ev.internal_force(&q, &v, &mut f);
    for k in 0..model.flanks.len() {
        let st = ev.flanks[k];
        let scale = st.gradient.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
        for (j, &i) in st.dofs.iter().enumerate() {
            let h = 1e-6;
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let fd = model.flanks[k].pair.cos_base_helix * (gap_of(&model, k, &qp) - gap_of(&model, k, &qm))
                / (2.0 * h);
            assert!(
                (fd - st.gradient[j]).abs() < 1e-8 * scale,
                "flank {k} {}: fd {fd} analytic {}",
                model.dof_name(i),
                st.gradient[j]
            );
        }
    }
}

/// Drive and coast transverse gaps at ζ = 0 of every mesh in the assembled error-free state.
fn assembled_gaps(thinning_mm: f64) -> Vec<(f64, f64)> {
    let mut spec = preset("paper").expect("preset");
    spec.errors = ErrorsSpec::zero();
    spec.contact.thinning_mm = thinning_mm;
    let model = model_of(&spec);
    let (q, _) = model.nominal_state(0.0);
    (0..model.flanks.len() / 2).map(|m| (gap_of(&model, 2 * m, &q), gap_of(&model, 2 * m + 1, &q))).collect()
}

// CO7: without thinning the mesh is tight (drive and coast gaps both 0, prototype 1e-16 m); with
// Δs = 0.1 mm the coast gap is −j_t cos α_t^c = −187.4285 µm in all six meshes (printed to 0.1 nm).
#[test]
fn tooth_thinning_gives_the_circumferential_backlash_on_the_coast_flank() {
    for (drive, coast) in assembled_gaps(0.0) {
        assert!(drive.abs() < 1e-15 && coast.abs() < 1e-15, "tight mesh: {drive:e}, {coast:e}");
    }
    let expected = -0.2e-3 * 20.422917_f64.to_radians().cos();
    for (drive, coast) in assembled_gaps(0.1) {
        assert!(drive.abs() < 1e-15, "drive {drive:e}");
        assert!((coast - expected).abs() < 1e-10 && (coast + 187.4285e-6).abs() < 1e-10, "coast {coast:e}");
    }
}

// CO7/§3.6: the stars are clocked to zero drive gap, θ_p1⁰ = 0.07691067 and θ_p2⁰ = −0.03845533
// (printed to 1e-8), and the compound timings κ_i are equal (round-off of stars at different angles, 1e-14).
#[test]
fn stars_are_clocked_identically_with_equal_compound_timing() {
    let model = paper();
    let n = model.star_count();
    for i in 0..n {
        assert!((model.bodies[2 + i].assembly_angle_rad - 0.07691067).abs() < 5e-9);
        assert!((model.bodies[2 + n + i].assembly_angle_rad + 0.03845533).abs() < 5e-9);
        assert!((model.star_timing_rad[i] - model.star_timing_rad[0]).abs() < 1e-14);
    }
}

// §2.2 table: base-point angles λ₀ of the drive and coast sides (printed to 1e-9 rad).
#[test]
fn base_point_angles_match_the_printed_table() {
    let model = paper();
    let table = [
        (0, CCW, -0.047518985),
        (0, CW, 0.006291053),
        (2, CCW, 0.054360219),
        (2, CW, -0.095588152),
        (5, CCW, 0.076360485),
        (5, CW, -0.035132553),
        (1, CCW, 0.095588152),
        (1, CW, -0.054360219),
    ];
    for (b, side, l0) in table {
        let got = model.bodies[b].teeth.sides[side].base_point_rad;
        assert!((got - l0).abs() < 6e-10, "{} side {side}: {got}", model.bodies[b].name);
    }
}

// §2.4/CO4: the active zone of each flank, measured from the geometry, has length ε_α p_bt with
// MODEL §2.5's contact ratios (printed to 1e-6).
#[test]
fn measured_contact_ratios_equal_the_lumped_geometry() {
    let model = paper();
    for f in &model.flanks {
        let expected = model.train.stages[f.pair.stage].mesh.flank(f.pair.flank).transverse_contact_ratio;
        assert!((f.contact_ratio - expected).abs() < 1e-12, "{} vs {expected}", f.contact_ratio);
    }
    let printed = [1.392132, 1.827773, 1.356296, 1.710773];
    let got = [
        model.flanks[0].contact_ratio,
        model.flanks[1].contact_ratio,
        model.flanks[6].contact_ratio,
        model.flanks[7].contact_ratio,
    ];
    for (g, p) in got.iter().zip(printed) {
        assert!((g - p).abs() < 5e-7, "{g} vs {p}");
    }
}
