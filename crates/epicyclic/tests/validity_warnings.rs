//! Validity warnings on the dynamics (issue 12, "What to build" 2): an excitation within a few per
//! cent of a natural frequency, with that mode's damping, and a fixed time step that does not
//! resolve the fastest motion the integrator must follow. Each test places the model where the
//! answer is known from the gear ratios and the modal analysis, and checks both sides of the
//! threshold; the paper's presets, run as published, give neither warning.

use epicyclic::assembly::{assemble, System};
use epicyclic::modal::ModalAnalysis;
use epicyclic::model::{preset, GearTrain};
use epicyclic::validity::{resonance_warnings, time_step_warning, RESONANCE_BAND, STEPS_PER_PERIOD};
use std::f64::consts::TAU;

fn model(name: &str, sets: &[String]) -> (GearTrain, System, ModalAnalysis) {
    let train =
        preset(name).and_then(|s| s.with_assignments(sets)).and_then(|s| s.validate()).expect("valid");
    let system = assemble(&train).expect("assembles");
    let modes = ModalAnalysis::new(&system).expect("modes");
    (train, system, modes)
}

fn speed_set(rpm: f64) -> Vec<String> {
    vec![format!("operating.input_speed_rpm={rpm}")]
}

/// |Ω_S / Ω_I| = z_I z_p2 / (z_p1 z_S), from the tooth counts.
fn sun_ratio(train: &GearTrain) -> f64 {
    let (n, d) = train.sun_speed_ratio();
    (n as f64 / d as f64).abs()
}

// The sun's once-per-revolution line ω = |Ω_S/Ω_I| Ω_I put 2 % above the lowest natural frequency
// is warned about, naming the mode and its damping ratio from the modal analysis; 2·band away it
// is not. In the paper's constant-stiffness linear model the mesh lines excite nothing, so a
// speed that puts mesh 1 (z_I Ω_I) on the lowest mode is not warned about.
#[test]
fn an_excitation_within_five_per_cent_of_a_natural_frequency_is_warned_with_its_damping() {
    let (train, _, modes) = model("paper", &[]);
    let f1 = modes.groups[0].natural_frequency_rad_per_s;
    let zeta = modes.modes[0].damping.expect("damped").damping_ratio;
    let rpm_for = |w: f64, order: f64| w / order * 60.0 / TAU;
    let rpm = rpm_for(1.02 * f1, sun_ratio(&train));
    let (train, system, modes) = model("paper", &speed_set(rpm));
    let warnings = resonance_warnings(&train, &system, &modes);
    let sun: Vec<&String> = warnings.iter().filter(|w| w.contains("the sun 1× excitation")).collect();
    assert_eq!(sun.len(), 1, "{warnings:?}");
    let expected_zeta = format!("damping ratio {} %", epicyclic::model::human_number(round3(100.0 * zeta)));
    assert!(sun[0].contains("2 % from mode 1 ") && sun[0].contains(&expected_zeta), "{}", sun[0]);
    let rpm = rpm_for((1.0 + 2.0 * RESONANCE_BAND) * f1, sun_ratio(&train));
    let (train, system, modes) = model("paper", &speed_set(rpm));
    assert!(resonance_warnings(&train, &system, &modes).iter().all(|w| !w.contains("sun 1×")));
    let mesh1 = f64::from(train.ring.gear.teeth);
    let (train, system, modes) = model("paper", &speed_set(rpm_for(f1, mesh1)));
    let warnings = resonance_warnings(&train, &system, &modes);
    assert!(warnings.iter().all(|w| !w.contains("mesh")), "{warnings:?}");
}

// With time-varying stiffness (realistic-tv) the mesh line does excite: mesh 1 at 1 % below the
// lowest mode is warned about.
#[test]
fn a_time_varying_mesh_line_on_a_natural_frequency_is_warned() {
    let (train, _, modes) = model("realistic-tv", &[]);
    let f1 = modes.groups[0].natural_frequency_rad_per_s;
    let rpm = 0.99 * f1 / f64::from(train.ring.gear.teeth) * 60.0 / TAU;
    let (train, system, modes) = model("realistic-tv", &speed_set(rpm));
    let warnings = resonance_warnings(&train, &system, &modes);
    assert!(
        warnings.iter().any(|w| w.contains("the mesh 1 1× excitation") && w.contains("from mode 1 ")),
        "{warnings:?}"
    );
}

// The paper's presets at their published speed excite far below their modes: no warning.
#[test]
fn the_presets_as_published_have_no_resonance_or_time_step_warning() {
    for name in [
        "paper",
        "symmetric20",
        "paper-compat",
        "adams-verification",
        "adams-paper",
        "realistic",
        "realistic-tv",
    ] {
        let (train, system, modes) = model(name, &[]);
        assert!(resonance_warnings(&train, &system, &modes).is_empty(), "{name}");
        assert_eq!(time_step_warning(&train, &system, &modes, train.simulation.dt_s), None, "{name}");
    }
}

// In the linear paper model every mode lies far above three times the highest excitation, so
// the fastest motion to follow is the fastest rotor's once-per-revolution, max(1, z_I/z_p1,
// |Ω_S/Ω_I|) Ω_I: the step limit is 2π / (20 ω), warned just above it and not just below.
#[test]
fn a_time_step_above_twenty_steps_per_period_of_the_fastest_line_is_warned() {
    let (train, system, modes) = model("paper", &[]);
    let star = f64::from(train.ring.gear.teeth) / f64::from(train.small_stars[0].gear.teeth);
    let w = train.input_speed_rad_per_s * 1f64.max(star).max(sun_ratio(&train));
    let limit = TAU / (STEPS_PER_PERIOD * w);
    assert_eq!(time_step_warning(&train, &system, &modes, 0.99 * limit), None);
    let warning = time_step_warning(&train, &system, &modes, 1.01 * limit).expect("warned");
    assert!(
        warning.starts_with("time step: simulation.dt_s = ") && warning.contains("excitation"),
        "{warning}"
    );
}

// With a contact law (adams-paper, IMPACT) contact loss rings the meshes: the step must also
// resolve the lowest mode whose strain energy is mostly in the meshes (the preset's 1e-5 s does,
// 2e-4 s does not and is warned, naming that mode).
#[test]
fn with_a_contact_law_the_step_must_resolve_the_lowest_mesh_mode() {
    let (train, system, modes) = model("adams-paper", &[]);
    let mesh_mode = modes.modes.iter().find(|m| m.energy.meshes > 0.5).expect("a mesh mode");
    let limit = TAU / (STEPS_PER_PERIOD * mesh_mode.natural_frequency_rad_per_s);
    assert!(train.simulation.dt_s < limit);
    assert_eq!(time_step_warning(&train, &system, &modes, 0.99 * limit), None);
    let warning = time_step_warning(&train, &system, &modes, 1.01 * limit).expect("warned");
    assert!(warning.contains(&format!("mesh mode {} ", mesh_mode.index + 1)), "{warning}");
}

fn round3(v: f64) -> f64 {
    let scale = 10f64.powi(2 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
}
