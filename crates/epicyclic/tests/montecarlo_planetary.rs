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
