//! The eight "What was seen" items of issue 12, each as a user typed it: the message names the
//! cause and the field, numbers read as a person writes them, and the exit code is the documented
//! one (0 success, 2 unusable input or model, 1 internal failure).

mod common;
use common::{epicyclic, scratch_dir, stderr, stdout};

/// Runs `epicyclic run --set a --set b …`.
fn run_with(sets: &[&str]) -> std::process::Output {
    let mut args = vec!["run"];
    for s in sets {
        args.extend(["--set", s]);
    }
    epicyclic(&args)
}

/// No Rust debug format (`Some(`, `[0.0,`), no unrounded float and no panic in a message.
fn assert_readable(text: &str) {
    for bad in ["Some(", "None", ".0,", ".0]", "99999999", "00000000001", "panicked"] {
        assert!(!text.contains(bad), "`{bad}` in: {text}");
    }
}

fn assert_exit_2_naming(sets: &[&str], needles: &[&str]) -> String {
    let o = run_with(sets);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{sets:?}: {e}");
    for n in needles {
        assert!(e.contains(n), "{sets:?}: `{n}` missing from: {e}");
    }
    assert_readable(&e);
    e
}

// Item 1: a helix angle out of range says the range in plain numbers and how the hand is given; a
// negative angle (left hand) is accepted and, the train being mirrored in z, shares the load
// exactly as the right hand does (MODEL.md §3.4: χ only flips the z displacements).
#[test]
fn helix_angle_range_is_plain_and_a_left_hand_helix_is_accepted() {
    assert_exit_2_naming(
        &["tooth.helix_angle_deg=90"],
        &["tooth.helix_angle_deg = 90 deg", "-45 and 45", "left-hand"],
    );
    let left = run_with(&["tooth.helix_angle_deg=-12.18"]);
    assert!(left.status.success(), "{}", stderr(&left));
    let right = epicyclic(&["run"]);
    assert_eq!(stdout(&left), stdout(&right));
}

// Item 2: the coast angle that makes the teeth pointed is the field named, with the value typed.
#[test]
fn pointed_teeth_from_the_coast_angle_name_the_coast_field_rounded() {
    assert_exit_2_naming(
        &["stage1.coast_pressure_angle_deg=45"],
        &["stage1.coast_pressure_angle_deg = 45°", "pointed", "drive 30°, coast 45°"],
    );
}

// Item 3: a list is printed as a list of numbers.
#[test]
fn colliding_star_angles_are_printed_as_a_plain_list() {
    assert_exit_2_naming(&["star_angles_deg=[0,0,0]"], &["star_angles_deg = [0, 0, 0] deg", "collide"]);
}

// Item 4: a floating sun without an axial support is a mechanism (the sun slides axially while
// the helical meshes turn the large stars); the message says so and names the field to set; a
// 1e300 N/m mesh stiffness is named as the stiffest spring of a near-singular matrix.
#[test]
fn floating_sun_is_diagnosed_as_a_mechanism_with_the_field_to_set() {
    assert_exit_2_naming(
        &["supports.sun.radial_n_per_m=0"],
        &[
            "mechanism",
            "the sun moves axially",
            "supports.sun.axial_n_per_m",
            "follows supports.sun.radial_n_per_m",
        ],
    );
    assert_exit_2_naming(
        &["stage1.mesh_stiffness_n_per_m=1e300"],
        &["near-singular", "stage1.mesh_stiffness_n_per_m = 1e300 N/m"],
    );
    // with the axial support kept, the floating sun is a normal study and runs
    let o = run_with(&["supports.sun.radial_n_per_m=0", "supports.sun.axial_n_per_m=2e13"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

// Item 5: a linear law carrying tension is warned about on stderr and in the JSON.
#[test]
fn tension_in_a_linear_mesh_is_warned_about_on_stderr_and_in_json() {
    let o = epicyclic(&["run", "--format", "json", "--set", "errors.ring.eccentricity_um=1e9"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("carries tension") && stderr(&o).contains("ContactLoss"), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    let warnings = v["warnings"].as_array().expect("warnings");
    assert!(warnings.iter().any(|w| w.as_str().is_some_and(|w| w.contains("tension"))), "{warnings:?}");
    // the paper's model keeps every mesh in compression: no tension warning (its Table 2
    // stiffness is warned about, MONTECARLO.md §3.3); the realistic preset has no warning at all
    let o = epicyclic(&["run", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    let warnings = v["warnings"].as_array().expect("warnings");
    assert!(warnings.iter().all(|w| w.as_str().is_some_and(|w| !w.contains("tension"))), "{warnings:?}");
    let o = epicyclic(&["run", "--preset", "realistic", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    assert_eq!(v["warnings"].as_array().map(Vec::len), Some(0), "{}", stdout(&o));
}

// Item 6: show-model writes the equal star angles as typed numbers and parses back to the same
// model (show-model of its own output is identical).
#[test]
fn show_model_prints_round_star_angles_and_parses_back_identically() {
    let o = epicyclic(&["show-model"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("star_angles_deg = [0.0, 120.0, 240.0]"), "{text}");
    let dir = scratch_dir("epicyclic-seen-show-");
    let path = dir.path().join("resolved.toml");
    std::fs::write(&path, &text).expect("write");
    let again = epicyclic(&["show-model", path.to_str().expect("path")]);
    assert_eq!(stdout(&again), text);
}

// Item 7: `verify` with four stars runs (it indexed the stage of mesh m as m / 3). A 10 ms window
// keeps the test short; the LSC of perfect geometry is 1.
#[test]
fn verify_runs_with_four_stars() {
    let o = epicyclic(&[
        "verify",
        "--preset",
        "adams-paper",
        "--set",
        "stars=4",
        "--set",
        "simulation.window_end_s=0.11",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("| | 4 |"), "{}", stdout(&o));
}

// Item 8: the tests' scratch directories remove themselves.
#[test]
fn scratch_directories_remove_themselves() {
    let path = {
        let dir = scratch_dir("epicyclic-seen-scratch-");
        std::fs::write(dir.path().join("f"), "x").expect("write");
        dir.path().to_path_buf()
    };
    assert!(!path.exists(), "{} left behind", path.display());
}

// Exit codes: documented in --help.
#[test]
fn help_documents_the_exit_codes() {
    let o = epicyclic(&["--help"]);
    let text = stdout(&o);
    assert!(text.contains("Exit codes: 0 success; 2 the input or the model is unusable"), "{text}");
}

// What to build 2: the dynamics warnings reach the user on stderr and in the JSON `warnings`:
// realistic-tv at 400 r/min puts its mesh 1 line within 1 % of mode 1; a 0.05 s step gives a
// few steps per revolution of the sun (ten steps keep the run short).
#[test]
fn resonance_and_time_step_warnings_are_on_stderr_and_in_json() {
    let cases: [(&[&str], &str); 2] = [
        (
            &["run", "--preset", "realistic-tv", "--set", "operating.input_speed_rpm=400"],
            "resonance: the mesh 1 1×",
        ),
        (
            &["simulate", "--t-end", "0.5", "--window", "0:0.5", "--set", "simulation.dt_s=0.05"],
            "time step: simulation.dt_s = 0.05 s",
        ),
    ];
    for (args, text) in cases {
        let o = epicyclic(&[args, &["--format", "json"]].concat());
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stderr(&o).contains(&format!("warning: {text}")), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
        let warnings = v["warnings"].as_array().expect("warnings");
        assert!(warnings.iter().any(|w| w.as_str().is_some_and(|w| w.starts_with(text))), "{warnings:?}");
    }
}
