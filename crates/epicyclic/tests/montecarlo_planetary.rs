//! Tolerance Monte Carlo of planetary (topology) trains (MONTECARLO.md on PLANETARY.md's model):
//! superposition against a direct `PlanetaryRun` with the sample's errors (rotating carrier, pin
//! errors included), static determinacy of three planets on a floating sun, a single pin-hole
//! source against the deterministic run, exact relabelling and the per-planet maximum shares,
//! threads, and the input checks.

use epicyclic::model::{BodyErrors, Document, Topology, TopologySpec};
use epicyclic::solve::PeriodicSolution;
use epicyclic::study::monte_carlo::*;
use epicyclic::PlanetaryRun;

const DEMO_TOL: &str = include_str!("../../../examples/tolerances-demo-30-30-90.toml");

/// Every source of a planetary model at once: member eccentricity, runout, seat, pitch and
/// profile; planet eccentricity, runout, pitch and profile; pin holes as a zone and as ± radial
/// and tangential components.
const ALL_TOL: &str = "[tolerances.explicit.sun]\neccentricity_um = 12\nbase_pitch_um = 6\nprofile_um = 3\n\
[tolerances.explicit.ring]\neccentricity_um = 12\nbase_pitch_um = 6\nprofile_um = 3\n\
[tolerances.explicit.planet]\neccentricity_um = 12\nbase_pitch_um = 6\nprofile_um = 3\n\
[tolerances.bearings]\nsun = { runout_um = 16 }\nring = { runout_um = 16 }\nplanet = { runout_um = 16 }\n\
[tolerances.position]\nsun_seat_um = 20\nring_seat_um = 20\nplanet_pin_um = 20\n\
planet_pin_radial_um = 8\nplanet_pin_tangential_um = 8\n";

fn demo(sets: &[&str]) -> TopologySpec {
    let doc = Document::preset("demo-30-30-90").expect("preset").with_assignments(sets).expect("override");
    doc.as_topology().expect("topology").clone()
}

fn study(spec: &TopologySpec, tol: &str) -> (Topology, MonteCarlo) {
    let topo = spec.validate().expect("valid model");
    let tol = ToleranceSpec::from_toml_str(tol).expect("parses");
    let mc = MonteCarlo::from_topology(&topo, tol.validate_topology(&topo).expect("valid")).expect("linear");
    (topo, mc)
}

/// The topology with a sample's source values as its errors, written here from PLANETARY.md's
/// definitions (vectors in the carrier frame at t = 0 as amplitude and phase; pin vectors in the
/// planet's local radial/tangential components), independently of the library's mapping.
fn topology_with(topo: &Topology, mc: &MonteCarlo, w: &[(f64, f64)]) -> Topology {
    let mut t = topo.clone();
    let zero = BodyErrors { eccentricity_m: 0.0, runout_m: 0.0, installation_m: 0.0, ..t.members[0].errors };
    let zero = BodyErrors { base_pitch_m: 0.0, profile_m: 0.0, ..zero };
    t.members.iter_mut().for_each(|m| m.errors = zero);
    for set in &mut t.planet_sets {
        set.pin_errors_m.iter_mut().for_each(|p| *p = (0.0, 0.0));
        set.steps.iter_mut().flat_map(|s| s.planets.iter_mut()).for_each(|p| p.errors = zero);
    }
    for (c, &(x, y)) in mc.map.columns.iter().zip(w) {
        let s = &c.source;
        let part = s.body.topology.expect("a topology source").part;
        let i = s.body.star;
        let e = match part {
            TopologyPart::Member { member } => &mut t.members[member].errors,
            TopologyPart::Planet { set, step } => &mut t.planet_sets[set].steps[step].planets[i].errors,
            TopologyPart::Pin { set } => {
                let set = &mut t.planet_sets[set];
                let psi = set.angles_rad[i];
                let (er, et) = match s.kind {
                    SourceType::PinRadial => (x, 0.0),
                    SourceType::PinTangential => (0.0, x),
                    SourceType::Installation => {
                        (x * psi.cos() + y * psi.sin(), y * psi.cos() - x * psi.sin())
                    }
                    other => panic!("pin source {other:?}"),
                };
                set.pin_errors_m[i].0 += er;
                set.pin_errors_m[i].1 += et;
                continue;
            }
        };
        let (r, p) = (x.hypot(y), y.atan2(x));
        match s.kind {
            SourceType::Eccentricity => (e.eccentricity_m, e.eccentricity_phase_rad) = (r, p),
            SourceType::Runout => (e.runout_m, e.runout_phase_rad) = (r, p),
            SourceType::Installation => (e.installation_m, e.installation_phase_rad) = (r, p),
            SourceType::BasePitch => e.base_pitch_m = x,
            SourceType::Profile => e.profile_m = x,
            other => panic!("gear source {other:?}"),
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

/// Largest |F_sup − F_dir| / F̄ over 2001 times of a period and every mesh, for samples 0..5.
fn superposition_error(spec: &TopologySpec, tol: &str) -> f64 {
    let (topo, mc) = study(spec, tol);
    let mut ev = SampleEvaluator::new(&mc.map);
    let mut row = vec![0.0; mc.layout.width()];
    let fbar = mc.map.mean_force_n.iter().fold(0.0_f64, |a, f| a.max(f.abs()));
    let mut worst: f64 = 0.0;
    for s in 0..5 {
        ev.sample(7, s, 0, &mut row);
        let w = ev.inputs.clone();
        let c = ev.coefficients().to_vec();
        let run = PlanetaryRun::of(topology_with(&topo, &mc, &w), Default::default()).expect("runs");
        let direct: &PeriodicSolution = &run.steady.solution;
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
    worst
}

/// MC1 for planetary trains: the superposed forces equal the exact periodic solution of a
/// direct `PlanetaryRun` with the sample's errors set in the model, at 2001 times of the common
/// period, every mesh, five random samples, with every source (pins included), on the rotating
/// carrier of `demo-30-30-90` (Ω_c = 26.2 rad/s: Coriolis and centripetal terms), with N = 4 and
/// 5, and with the carrier held. Tolerance 1e-13 F̄: both sides are round-off of the same linear
/// algebra summed over ~40 sources (MONTECARLO.md measured 4e-15 for the star).
#[test]
fn mc1_superposition_against_a_direct_planetary_run() {
    let held =
        ["member[2].role={held={all_dofs=true}}", "member[1].role={output={shaft_stiffness_u_n_per_m=1e9}}"];
    for sets in [vec![], vec!["planet_set[0].count=4"], vec!["planet_set[0].count=5"], held.to_vec()] {
        let worst = superposition_error(&demo(&sets), ALL_TOL);
        assert!(worst < 1e-13, "{sets:?}: {worst:e}");
    }
}

/// The map has what the superposition test exercises: the three frequencies of the rotating
/// carrier (PLANETARY.md §6.3 in multiples of Ω₀ = Ω_c: housing and ring 1, sun and planets 3)
/// and influential pin sources; the radial pin components are absorbed (P14: equal pressure
/// angles, the planet's rotation cancels them), listed as such.
#[test]
fn the_demo_map_has_the_carrier_frame_harmonics_and_pin_sources() {
    let (topo, mc) = study(&demo(&[]), ALL_TOL);
    assert_eq!(mc.map.harmonics, vec![1, 3]);
    assert!((mc.map.fundamental_rad_per_s - topo.carrier_speed_rad_per_s(0)).abs() < 1e-12);
    assert_eq!(mc.map.grid_points(), 32);
    let labels: Vec<String> = mc.map.columns.iter().map(|c| c.source.label()).collect();
    for l in ["sun.E", "ring.Eb", "p.2.E", "pin.1.A", "pin.3.et"] {
        assert!(labels.iter().any(|x| x == l), "{l} in {labels:?}");
    }
    for i in 1..=3 {
        assert!(mc.map.absorbed.iter().any(|(l, _)| *l == format!("pin.{i}.er")), "{:?}", mc.map.absorbed);
    }
    assert_eq!(mc.layout.column("lsc_max_stage2_star3"), Some(mc.layout.star_max_column(1, 2)));
}

fn lsc(rec: &Records, mc: &MonteCarlo, k: usize) -> Vec<f64> {
    rec.column(mc.layout.lsc_column(k))
}

/// The demo with the carrier held (Ω_c = 0), ring output shaft, and a floating sun.
const FLOATING_SUN_HELD: [&str; 3] = [
    "member[2].role={held={all_dofs=true}}",
    "member[1].role={output={shaft_stiffness_u_n_per_m=1e9}}",
    "member[0].support.radial_n_per_m=0",
];

/// Largest |LSC − 1| of either group over 2000 samples of `ALL_TOL` at `rpm`.
fn spread(sets: &[&str], rpm: f64) -> f64 {
    let speed = format!("operating.input_speed_rpm={rpm}");
    let sets: Vec<&str> = sets.iter().copied().chain([speed.as_str()]).collect();
    let (_, mc) = study(&demo(&sets), ALL_TOL);
    let rec = mc.records(0..2000, 0);
    (0..2).flat_map(|k| lsc(&rec, &mc, k)).fold(0.0_f64, |a, v| a.max((v - 1.0).abs()))
}

/// MC12 for planetary trains: three planets and a floating sun are statically determinate
/// (PLANETARY.md §7.2): the sun's two force balances and the torque balance fix the three mesh
/// forces, so at Ω_c = 0 every sample's LSC is 1 in both groups under every source at once, up
/// to the inertia of the response to the rotating errors. At 1 r/min that inertia is
/// m ω² |x| / F̄ ≈ 0.66 kg · (0.105 rad/s)² · 60 µm / 790 N ≈ 6e-13: bound 1e-10. At speed the
/// residue is that inertia and grows as ω² (1000 against 100 r/min: a ratio of 100, accepted
/// within 70–140, the response approaching the modes a little); the same train with a supported
/// sun is far from 1 (so the test can fail). With the carrier turning (the demo, sun floating)
/// the centripetal term of the sun's own balance, −m Ω_c² x, adds to it; the values are printed.
#[test]
fn mc12_three_planets_on_a_floating_sun_share_equally() {
    let slow = spread(&FLOATING_SUN_HELD, 1.0);
    assert!(slow < 1e-10, "1 r/min: {slow:e}");
    let (s100, s1000) = (spread(&FLOATING_SUN_HELD, 100.0), spread(&FLOATING_SUN_HELD, 1000.0));
    assert!((70.0..140.0).contains(&(s1000 / s100)), "{s100:e} → {s1000:e}");
    let supported = spread(&FLOATING_SUN_HELD[..2], 1.0);
    assert!(supported > 1e-2, "{supported}");
    let turning = spread(&["member[0].support.radial_n_per_m=0"], 1000.0);
    eprintln!(
        "floating sun, N = 3, every source: max |LSC − 1| = {slow:.2e} (carrier held, 1 r/min), {s100:.2e} (100 r/min), \
         {s1000:.2e} (1000 r/min), {turning:.2e} (carrier turning, 1000 r/min); supported sun {supported:.3}"
    );
    assert!(turning < supported, "{turning} against {supported}");
}

/// A single pin-hole source (planet 1, tangential, fixed at +10 µm, so every sample is the same
/// gearbox) gives the per-planet maxima and the group LSCs of the deterministic `PlanetaryRun`
/// with that pin error in the model file (`pin_errors_um`). The error is fixed in the carrier, so
/// both sides are static in the carrier frame and exact: 1e-12.
#[test]
fn a_single_pin_source_equals_the_deterministic_run() {
    for n in [3, 4] {
        let count = format!("planet_set[0].count={n}");
        let tol = "[tolerances.overrides]\n\"pin.1.et\" = { bound_um = 10.0, dist = \"fixed\" }\n";
        let (_, mc) = study(&demo(&[&count]), tol);
        assert_eq!(mc.map.columns.len(), 1);
        let rec = mc.records(0..3, 0);
        let pinned = demo(&[&count, "planet_set[0].pin_errors_um=[{planet=1,tangential=10.0,radial=0.0}]"]);
        let run = PlanetaryRun::new(&pinned, Default::default()).expect("runs");
        for (k, st) in run.steady.sharing.stages.iter().enumerate() {
            for r in 0..3 {
                assert!((rec.value(r, mc.layout.lsc_column(k)) - st.lsc).abs() < 1e-12, "N = {n}, group {k}");
                for i in 0..n {
                    let v = rec.value(r, mc.layout.star_max_column(k, i));
                    assert!(
                        (v - st.star_max[i]).abs() < 1e-12,
                        "N = {n}, group {k}, planet {i}: {v} against {}",
                        st.star_max[i]
                    );
                }
            }
        }
        assert!(run.steady.sharing.stages[0].lsc > 1.01, "the error matters");
    }
}

/// Exact relabelling (MC7 on the rotating carrier): moving planet i's draws to planet i+1 (and
/// pin i's to pin i+1) and rotating every vector draw by 2π/N gives the train rotated by one
/// planet spacing, so the per-planet maxima permute, to 1e-12 (round-off of the influence sums).
/// Over 20 000 samples each planet carries its group's maximum in 1/N of them (binomial standard
/// error 0.0033; bound 5 of them).
#[test]
fn relabelling_permutes_the_planets_and_each_carries_one_nth() {
    let n = 3;
    let (_, mc) = study(&demo(&[]), ALL_TOL);
    let (s, c) = (std::f64::consts::TAU / n as f64).sin_cos();
    let mut ev = SampleEvaluator::new(&mc.map);
    let (mut a, mut b) = (vec![0.0; mc.layout.width()], vec![0.0; mc.layout.width()]);
    for sample in 0..40 {
        ev.sample(3, sample, 0, &mut a);
        let w = ev.inputs.clone();
        let moved: Vec<(f64, f64)> = mc
            .map
            .columns
            .iter()
            .map(|col| {
                let src = &col.source;
                let planet = matches!(src.body.kind, GearKind::Planet | GearKind::Carrier);
                let from = if planet { (src.body.star + n - 1) % n } else { src.body.star };
                let j = mc
                    .map
                    .columns
                    .iter()
                    .position(|o| {
                        o.source.kind == src.kind
                            && o.source.body.topology.map(|t| t.part) == src.body.topology.map(|t| t.part)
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
                assert!((p - q).abs() < 1e-12, "group {k} planet {i}: {p} against {q}");
            }
        }
    }
    let rec = mc.records(0..20_000, 0);
    let col = mc.layout.column("argmax_star_stage1").expect("column");
    for i in 1..=n {
        let share = rec.column(col).iter().filter(|&&v| v == i as f64).count() as f64 / 20_000.0;
        assert!((share - 1.0 / n as f64).abs() < 5.0 * 0.0033, "planet {i}: {share}");
    }
}

/// Determinism (MC18): records on 1 and 2 threads are bitwise identical.
#[test]
fn one_and_two_threads_give_the_same_bits() {
    let (_, mc) = study(&demo(&[]), DEMO_TOL);
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
        pool.install(|| mc.run_in_memory(9000))
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.values.len(), two.values.len());
    assert!(one.values.iter().zip(&two.values).all(|(a, b)| a.to_bits() == b.to_bits()));
}

fn refusal(spec: &TopologySpec, tol: &str) -> String {
    let topo = spec.validate().expect("valid model");
    let tol = ToleranceSpec::from_toml_str(tol).expect("parses");
    match tol.validate_topology(&topo) {
        Err(e) => e.to_string(),
        Ok(m) => MonteCarlo::from_topology(&topo, m).map(|_| ()).expect_err("refused").to_string(),
    }
}

/// Bad input names the field (or the cause) in the message.
#[test]
fn refusals_name_the_field() {
    let d = demo(&[]);
    let cases = [
        (&d, "[tolerances.gears]\nsmall_star = 5\n", "tolerances.gears.small_star"),
        (&d, "[tolerances.position]\nstar_pin_um = 5\n", "tolerances.position.star_pin_um"),
        (&d, "[tolerances.gears]\nsun = 5\n", "tolerances.gears.sun: class 5"),
        (&d, "[monte_carlo]\ncorrelation = \"star_axis\"\n", "monte_carlo.correlation"),
        (
            &d,
            "[tolerances.explicit.planet]\ninstallation_um = 5\n",
            "tolerances.explicit.planet.installation_um",
        ),
        (&d, "[tolerances.overrides]\n\"pin.4.et\" = { bound_um = 1 }\n", "unknown body \"pin.4\""),
        (&d, "[tolerances.overrides]\n\"pin.1.E\" = { bound_um = 1 }\n", "pin.1 has no source \"E\""),
        (
            &d,
            "[tolerances.position]\nplanet_pin_radial_um = -1\n",
            "tolerances.position.planet_pin_radial_um",
        ),
    ];
    for (spec, tol, want) in cases {
        let text = refusal(spec, tol);
        assert!(text.contains(want), "{tol}: {text}");
    }
    let contact = demo(&["planet_set[0].steps[0].meshes[0].stiffness_model=\"Rectangular\""]);
    let text = refusal(&contact, DEMO_TOL);
    assert!(text.contains("planet_set[0].steps[0].meshes[0].stiffness_model"), "{text}");
    let lin_parker = Document::preset("lin-parker-1999").expect("preset");
    let text = refusal(lin_parker.as_topology().expect("topology"), DEMO_TOL);
    assert!(text.contains("operating.input_speed_rpm"), "{text}");
    let free = Document::preset("lin-parker-1999")
        .expect("preset")
        .with_assignments(&["operating.input_speed_rpm=100"]);
    let text = refusal(free.expect("override").as_topology().expect("topology"), DEMO_TOL);
    assert!(text.contains("free rotation"), "{text}");
    let coprime = demo(&["member[0].teeth=29", "member[1].teeth=91", "planet_set[0].steps[0].teeth=31"]);
    let text = refusal(&coprime, DEMO_TOL);
    assert!(text.contains("harmonic") && text.contains("256"), "{text}");
    let star = epicyclic::model::preset("paper").expect("preset").validate().expect("valid");
    let tol = ToleranceSpec::from_toml_str("[tolerances.position]\nplanet_pin_tangential_um = 5\n")
        .expect("parses");
    let text = tol.validate(&star).expect_err("refused").to_string();
    assert!(text.contains("tolerances.position.planet_pin_tangential_um"), "{text}");
}
