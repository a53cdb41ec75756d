//! The exit-code rule (src/exit.rs; README "Exit codes") on the inputs the CLI fuzz campaign
//! found exiting 1 (issue 12): each is a model whose values make the problem unsolvable, so it
//! must exit 2 with the cause named (the field, the body or the quantity), never 1, which is kept
//! for solver failures on sane models (an unstable explicit integration, tests/cli.rs).

mod common;

use common::{epicyclic, stderr};

/// Runs `args`, asserts exit 2 with an `error:` line holding every one of `words`.
fn assert_exit_2_naming(args: &[&str], words: &[&str]) {
    let o = epicyclic(args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    let error = e.lines().find(|l| l.starts_with("error: ")).unwrap_or_default();
    for w in words {
        assert!(error.contains(w), "{args:?}: `{w}` missing from {error}");
    }
}

// verify's contact model: a 4.3 km runout carries a star off its meshes (the chain loses all
// contact); a 65 N/m support, a 1e4 N/m coupling or a 1e300 N·m load put the equilibrium metres
// to 1e290 m away, beyond what the contact iteration can travel: the softest spring is named.
#[test]
fn contact_models_the_load_cannot_hold_exit_2_naming_the_cause() {
    assert_exit_2_naming(
        &["verify", "--preset", "paper", "--set", "errors.small_star.runout_um=4294967296"],
        &["lost all contact", "tooth errors or the loads"],
    );
    assert_exit_2_naming(
        &["verify", "--preset", "symmetric20", "--set", "supports.small_star.radial_n_per_m=65"],
        &["too soft for its load", "supports.small_star.radial_n_per_m = 65 N/m"],
    );
    assert_exit_2_naming(
        &["verify", "--preset", "paper", "--set", "coupling.stiffness_n_per_m=1e4"],
        &["too soft for its load", "coupling.stiffness_n_per_m = 10000 N/m"],
    );
    assert_exit_2_naming(
        &["verify", "--preset", "paper-compat", "--set", "operating.load_torque_nm=1e300"],
        &["too soft for its load", "largest applied torque 1e300 N·m"],
    );
}

// modes: masses 28 to 70 orders apart (a huge inertia, a 9e18-module rim, a 1e12 dedendum) leave
// M^-1/2 K M^-1/2 at round-off; a 5e28 damping ratio gives a non-finite damping ratio of a mode;
// a 1e300 N·s/m shaft damper a state matrix the eigen-solver cannot scale. Each names its cause.
#[test]
fn modal_problems_beyond_double_precision_exit_2_naming_the_cause() {
    assert_exit_2_naming(
        &[
            "modes",
            "--preset",
            "symmetric20",
            "--set",
            "bodies.small_star.inertia_kg_m2=1.364498976153958e28",
        ],
        &["mass-normalised stiffness", "near-singular", "masses span a factor", "small star"],
    );
    assert_exit_2_naming(
        &["modes", "--preset", "paper-compat", "--set", "material.rim_thickness_modules=9223372036854775807"],
        &["near-singular", "heaviest u_ring"],
    );
    assert_exit_2_naming(
        &[
            "modes",
            "--preset",
            "adams-paper",
            "--set",
            "tooth.dedendum_coeff=1.25e12",
            "--set",
            "supports.large_star.axial_n_per_m=2.5",
        ],
        &["near-singular", "the ring moves"],
    );
    assert_exit_2_naming(
        &["modes", "--preset", "paper", "--set", "supports.large_star.damping_ratio=5.0000000000000005e28"],
        &["non-finite result: the damping ratio of mode 2", "23950.51357 rad/s"],
    );
    assert_exit_2_naming(
        &[
            "modes",
            "--preset",
            "demo-30-30-90",
            "--set",
            "member[2].role.output.shaft_damping_u_ns_per_m=1e300",
        ],
        &[
            "beyond what the eigen-solver can scale",
            "member[2].role.output.shaft_damping_u_ns_per_m = 1e300 N·s/m",
        ],
    );
}

// run: 1e300 µm eccentricity makes the total mesh force of a stage negative, so load sharing is
// undefined; the force is printed rounded (it was 289 digits) with the cause.
#[test]
fn undefined_load_sharing_exits_2_with_the_force_rounded() {
    assert_exit_2_naming(
        &[
            "run",
            "--preset",
            "symmetric20",
            "--set",
            "errors.small_star.eccentricity_um=1e300",
            "--set",
            "errors.large_star.profile_um=1",
        ],
        &["load sharing of stage 1", "-4.26357488e288 N is not positive", "tooth errors' forces outweigh"],
    );
}

// Planetary models through the binary: a free member (planar = false leaves every axial motion
// free) and a 1e300 N/m mesh are refused by `run`, `simulate` and `modes` alike with exit 2.
#[test]
fn planetary_mechanisms_exit_2_on_run_simulate_and_modes() {
    let short = ["--t-end", "0.002", "--window", "0:0.002"];
    for cmd in ["run", "simulate"] {
        let mut args = vec![cmd, "--preset", "demo-30-30-90", "--set", "planar=false"];
        if cmd == "simulate" {
            args.extend(short);
        }
        assert_exit_2_naming(
            &args,
            &["free rotation(s) or translation(s)", "member[2].support.axial_n_per_m"],
        );
    }
    let mesh = "planet_set[0].steps[0].meshes[0].stiffness_n_per_m=1e300";
    for cmd in ["run", "modes"] {
        assert_exit_2_naming(
            &[cmd, "--preset", "demo-30-30-90", "--set", mesh],
            &["planet_set[0].steps[0].meshes[0].stiffness_n_per_m = 1e300 N/m"],
        );
    }
}

// The 8e13 mm face width ran `simulate` past the fuzz limit of 60 s: the contact-line stiffness
// summed 2e12 lines per evaluation. The lines are now counted in closed form (a library test
// checks it equals the line-by-line sum), so the run ends; the limit here only catches a hang.
#[test]
fn an_absurd_face_width_no_longer_hangs_simulate() {
    let start = std::time::Instant::now();
    let o = epicyclic(&[
        "simulate",
        "--preset",
        "adams-verification",
        "--set",
        "stage2.face_width_mm=8e13",
        "--t-end",
        "0.002",
        "--window",
        "0:0.002",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("stage2.face_width_mm = 80000000000000 mm"), "{}", stderr(&o));
    assert!(start.elapsed() < std::time::Duration::from_secs(60), "{:?}", start.elapsed());
}

// The CLI campaign's seed 4001 found `stiffness` still running after 60 s at a face width of
// 9.2e18 mm: the potential-energy slice formula stepped through 1e17 tooth pairs. The pairs on
// the plateau are now counted (a library test checks the count against the pair-by-pair sum).
#[test]
fn an_absurd_face_width_no_longer_hangs_stiffness() {
    let start = std::time::Instant::now();
    let o = epicyclic(&[
        "stiffness",
        "--preset",
        "adams-paper",
        "--set",
        "stage2.face_width_mm=9223372036854775807",
        "--set",
        "stage1.face_width_mm=2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(start.elapsed() < std::time::Duration::from_secs(60), "{:?}", start.elapsed());
}

// `--help` states the rule and README's table holds every code (checked against the binary's
// own text, so neither can drift from exit.rs).
#[test]
fn help_and_readme_document_the_exit_codes() {
    let o = epicyclic(&["--help"]);
    let help = common::stdout(&o);
    assert!(help.contains("Exit codes: 0 success; 2 the input or the model is unusable"), "{help}");
    assert!(help.contains("1 an internal or numerical failure"), "{help}");
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).expect("README");
    for row in ["| 0 |", "| 2 |", "| 1 |"] {
        assert!(readme.contains(row), "README lacks the exit-code row {row}");
    }
    assert!(readme.contains("load sharing undefined") && readme.contains("mechanism"), "README exit codes");
}
