//! Mechanism diagnosis (issue 12, What to build 1) on every path and for planetary models: a
//! singular or near-singular stiffness is refused before any solve with the motion in words
//! (the bodies named as the model names them) and the fields that would hold it; the modal
//! paths, which accept a train's own mechanisms as rigid-body modes, refuse round-off beyond
//! them. The property behind each "fix" check: setting the fields the diagnosis names makes the
//! same model solvable, so the named fields really are what holds the free motion.

use epicyclic::assembly::{assemble_topology, AssemblyError};
use epicyclic::diagnose::{check_stiffness, free_motion_count};
use epicyclic::modal::{train_modes, ModalAnalysis, ModalError};
use epicyclic::model::{preset, topology_preset, TopologySpec};
use epicyclic::{Error, PeriodicRun, PlanetaryRun, PlanetarySimulationRun, RunOptions, SimulationRequest};

fn topology(name: &str, sets: &[&str]) -> TopologySpec {
    topology_preset(name)
        .expect("a planetary preset")
        .expect("parses")
        .with_assignments(sets)
        .expect("applies")
}

/// The refusal of `PlanetaryRun` on `spec`, as text (it must be the assembly's diagnosis).
fn planetary_refusal(spec: &TopologySpec) -> String {
    match PlanetaryRun::new(spec, RunOptions::default()) {
        Err(Error::Assembly(AssemblyError::Singular { hint })) => hint,
        other => panic!("expected a diagnosed singular stiffness, got {:?}", other.map(|r| r.steady.sharing)),
    }
}

fn assert_names(message: &str, words: &[&str]) {
    for w in words {
        assert!(message.contains(w), "`{w}` missing from: {message}");
    }
}

// A planetary model whose members and planets all float axially (planar = false with the
// presets' zero axial supports and bearings): six free translations, each member named by its
// name and each field by its path; with the named fields set the same model runs.
#[test]
fn a_planetary_model_with_free_members_names_them_and_the_fields_that_hold_them() {
    let spec = topology("demo-30-30-90", &["planar=false"]);
    let message = planetary_refusal(&spec);
    assert_names(
        &message,
        &[
            "6 free rotation(s) or translation(s)",
            "the sun moves axially",
            "the carrier moves axially",
            "planet p_1 moves axially",
            "member[0].support.axial_n_per_m",
            "member[1].support.axial_n_per_m",
            "member[2].support.axial_n_per_m",
            "planet_set[0].bearing.axial_n_per_m",
        ],
    );
    assert!(!message.contains("small star") && !message.contains("supports."), "star names in {message}");
    let held = topology(
        "demo-30-30-90",
        &[
            "planar=false",
            "member[0].support.axial_n_per_m=1e8",
            "member[1].support.axial_n_per_m=1e8",
            "member[2].support.axial_n_per_m=1e8",
            "planet_set[0].bearing.axial_n_per_m=1e8",
        ],
    );
    assert!(PlanetaryRun::new(&held, RunOptions::default()).is_ok());
    // the same diagnosis stops the time integration before its first step
    let request = SimulationRequest { t_end_s: Some(1e-3), ..Default::default() };
    match PlanetarySimulationRun::new(&spec, &request, &mut epicyclic::solve::NullObserver) {
        Err(Error::Assembly(AssemblyError::Singular { hint })) => assert_eq!(hint, message),
        other => panic!("expected the diagnosis, got {:?}", other.map(|r| r.outcome)),
    }
    // and the modes report exactly these six as rigid-body modes, no more
    let modes = train_modes(&assemble_topology(&spec.validate().expect("valid"))).expect("modes");
    assert_eq!(modes.rigid_body, 6);
}

// Zero planet bearings (radial and tangential): the planets float in their plane; the fields are
// the set's bearing fields, the count the number of free motions (three radial slides and, with
// the tangential bearing gone, the carrier's rotation on top).
#[test]
fn planets_without_bearings_name_the_bearing_fields() {
    let spec = topology(
        "demo-30-30-90",
        &["planet_set[0].bearing.radial_n_per_m=0", "planet_set[0].bearing.tangential_n_per_m=0"],
    );
    let message = planetary_refusal(&spec);
    assert_names(
        &message,
        &[
            "planet p_2 turns and moves radially",
            "planet_set[0].bearing.radial_n_per_m (now 0 N/m)",
            "planet_set[0].bearing.tangential_n_per_m (now 0 N/m)",
        ],
    );
    let system = assemble_topology(&spec.validate().expect("valid"));
    assert_eq!(free_motion_count(&system), 4, "{message}");
}

// A train with members free to turn (lin-parker-1999: sun and carrier `free`, at rest): one free
// rotation, the members' role fields named (the existing wording "free rotation" is kept, which
// the Python test of this refusal reads).
#[test]
fn a_free_rotation_of_a_planetary_train_names_the_member_roles() {
    let spec = topology("lin-parker-1999", &[]);
    let message = planetary_refusal(&spec);
    assert_names(
        &message,
        &["1 free rotation", "the sun turns", "the carrier turns", "member[0].role", "member[2].role"],
    );
}

// A 1e300 N/m planetary mesh: near-singular (not a mechanism), the mesh named by its path. Before,
// `run` reported "15 free rotations" and `modes` 15 rigid-body modes of a train that has none.
#[test]
fn an_absurd_planetary_mesh_stiffness_is_near_singular_on_every_path() {
    let spec = topology("demo-30-30-90", &["planet_set[0].steps[0].meshes[1].stiffness_n_per_m=1e300"]);
    let message = planetary_refusal(&spec);
    assert_names(
        &message,
        &["near-singular", "planet_set[0].steps[0].meshes[1].stiffness_n_per_m = 1e300 N/m"],
    );
    let system = assemble_topology(&spec.validate().expect("valid"));
    assert_eq!(free_motion_count(&system), 0);
    match train_modes(&system) {
        Err(e @ (ModalError::NotPositiveDefinite { .. } | ModalError::NonFinite(_))) => {
            assert_names(&e.to_string(), &["planet_set[0].steps[0].meshes[1].stiffness_n_per_m = 1e300 N/m"])
        }
        other => panic!("expected a refusal naming the mesh, got {:?}", other.map(|m| m.rigid_body)),
    }
}

// Masses 28 orders apart leave K fine but M^-1/2 K M^-1/2 at round-off: the modal paths (star and
// planetary) refuse it naming the heavy body and the spread instead of "the stiffness matrix is
// singular".
#[test]
fn masses_beyond_double_precision_are_named_by_the_modal_paths() {
    let spec = preset("symmetric20")
        .and_then(|s| s.with_assignments(&["bodies.small_star.inertia_kg_m2=1.364498976153958e28"]))
        .expect("applies");
    let system = epicyclic::assembly::assemble(&spec.validate().expect("valid")).expect("K itself is fine");
    match ModalAnalysis::new(&system) {
        Err(e @ ModalError::NotPositiveDefinite { .. }) => {
            assert_names(&e.to_string(), &["mass-normalised stiffness", "masses span a factor", "small star"])
        }
        other => panic!("expected the mass diagnosis, got {:?}", other.map(|a| a.modes.len())),
    }
    let spec = topology("demo-30-30-90", &["member[0].torsional_mass_kg=1e28"]);
    match train_modes(&assemble_topology(&spec.validate().expect("valid"))) {
        Err(e @ ModalError::NotPositiveDefinite { .. }) => {
            assert_names(&e.to_string(), &["the sun turns", "heaviest u_sun 1e28 kg"])
        }
        other => panic!("expected the mass diagnosis, got {:?}", other.map(|m| m.rigid_body)),
    }
}

// The star's floating sun and 1e300 N/m mesh (What was seen, item 4) on the library paths: the
// same diagnosis from `check_stiffness` as from the periodic run, the statics and time
// integration (which assemble through it) and the contact model (built on the same assembly).
#[test]
fn the_star_diagnosis_reaches_every_path() {
    let floating = preset("paper").and_then(|s| s.with_assignments(&["supports.sun.radial_n_per_m=0"]));
    let train = floating.expect("applies").validate().expect("valid");
    let message = match epicyclic::assembly::assemble(&train) {
        Err(AssemblyError::Singular { hint }) => hint,
        other => panic!("expected the diagnosis, got {:?}", other.map(|s| s.dof_count())),
    };
    assert_names(&message, &["mechanism", "the sun moves axially", "supports.sun.axial_n_per_m"]);
    match epicyclic::contact::ContactModel::new(&train) {
        Err(epicyclic::contact::ContactError::Assembly(AssemblyError::Singular { hint })) => {
            assert_eq!(hint, message)
        }
        other => panic!("expected the diagnosis, got {:?}", other.map(|m| m.flanks.len())),
    }
    let stiff = preset("paper").and_then(|s| s.with_assignments(&["stage1.mesh_stiffness_n_per_m=1e300"]));
    match PeriodicRun::new(&stiff.expect("applies")) {
        Err(Error::Assembly(AssemblyError::Singular { hint })) => {
            assert_names(&hint, &["near-singular", "stage1.mesh_stiffness_n_per_m = 1e300 N/m"])
        }
        other => panic!("expected the diagnosis, got {:?}", other.map(|r| r.sharing.stages.len())),
    }
    // the presets themselves pass the check (no false alarm)
    for name in ["paper", "symmetric20", "paper-compat", "adams-paper", "adams-verification"] {
        let system = epicyclic::assembly::assemble(&preset(name).expect("preset").validate().expect("valid"));
        assert!(check_stiffness(&system.expect("assembles")).is_ok(), "{name}");
    }
    let system = assemble_topology(&topology("demo-30-30-90", &[]).validate().expect("valid"));
    assert!(check_stiffness(&system).is_ok());
}
