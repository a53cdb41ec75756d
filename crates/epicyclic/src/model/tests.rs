//! Model layer: presets as data, TOML round trips, overrides and validation messages.

use super::*;

const PAPER_TOML: &str = include_str!("../../../../examples/paper.toml");

#[test]
fn paper_example_file_parses_to_the_paper_preset() {
    let parsed = TrainSpec::from_toml_str(PAPER_TOML).expect("examples/paper.toml parses");
    let preset = preset("paper").expect("preset");
    assert_eq!(parsed, preset);
    assert_eq!(parsed.validate(), preset.validate());
}

#[test]
fn resolved_model_parses_back_to_the_same_train() {
    for (name, _) in PRESETS {
        let spec = preset(name).expect("preset");
        let text = spec.resolved().and_then(|r| r.to_toml_string()).expect("resolves");
        let back = TrainSpec::from_toml_str(&text).expect("parses back");
        assert_eq!(back.validate(), spec.validate(), "preset {name}");
        // every derived default is explicit: resolving again changes nothing
        assert_eq!(back.resolved().expect("resolves"), back, "preset {name}");
    }
}

#[test]
fn every_preset_validates_without_warnings() {
    for (name, _) in PRESETS {
        let train = preset(name).and_then(|s| s.validate()).expect("valid");
        assert!(train.warnings.is_empty(), "{name}: {:?}", train.warnings);
    }
}

#[test]
fn override_sets_nested_scalar_and_per_star_fields() {
    let spec = TrainSpec::default()
        .with_assignments(&[
            "stage1.drive_pressure_angle_deg=26",
            "errors.small_star.eccentricity_um=[6, 0, 0]",
            "anchor=PaperCompat",
            "operating.input_torque_nm=100000",
        ])
        .expect("overrides apply");
    assert_eq!(spec.stage1.drive_pressure_angle_deg, 26.0);
    assert_eq!(spec.errors.small_star.eccentricity_um, PerStar::Each(vec![6.0, 0.0, 0.0]));
    assert_eq!(spec.anchor, AnchorMode::PaperCompat);
    assert_eq!(spec.operating.input_torque_nm, 1e5);
    let one = spec.with_override("errors.small_star.eccentricity_um[1]", "2.5").expect("index");
    assert_eq!(one.errors.small_star.eccentricity_um, PerStar::Each(vec![6.0, 2.5, 0.0]));
}

fn message(spec: &TrainSpec) -> String {
    match spec.validate() {
        Ok(_) => String::from("(valid)"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn negative_mesh_stiffness_is_rejected_naming_the_field() {
    let mut spec = TrainSpec::default();
    spec.stage2.mesh_stiffness_n_per_m = -3e9;
    let m = message(&spec);
    assert!(m.starts_with("stage2.mesh_stiffness_n_per_m = -3000000000 N/m"), "{m}");
}

#[test]
fn fifty_degree_pressure_angle_gives_pointed_teeth() {
    let mut spec = TrainSpec::default();
    spec.stage1.drive_pressure_angle_deg = 50.0;
    let m = message(&spec);
    assert!(m.contains("stage1.drive_pressure_angle_deg = 50°") && m.contains("pointed"), "{m}");
}

#[test]
fn non_coaxial_tooth_numbers_are_rejected() {
    let mut spec = TrainSpec::default();
    spec.teeth.sun = 41;
    let m = message(&spec);
    assert!(m.starts_with("teeth = ") && m.contains("coaxial"), "{m}");
}

#[test]
fn five_stars_collide_with_the_default_teeth_and_fit_with_smaller_large_stars() {
    // MODEL.md §2.4: spacing 216.48 mm for N = 5 against 2 r_a,p2 + 0.5 m_n = 253.03 mm.
    let mut spec = TrainSpec { stars: 5, ..TrainSpec::default() };
    let m = message(&spec);
    assert!(m.starts_with("stars = 5") && m.contains("216.48"), "{m}");
    spec.teeth.large_star = 60;
    spec.teeth.sun = 60;
    assert!(spec.validate().is_ok(), "{}", message(&spec));
}

#[test]
fn four_stars_fit_the_default_teeth() {
    let spec = TrainSpec { stars: 4, ..TrainSpec::default() };
    assert!(spec.validate().is_ok(), "{}", message(&spec));
}

#[test]
fn unknown_key_in_a_model_file_is_named() {
    let err = TrainSpec::from_toml_str("[stage1]\nmesh_stifness_n_per_m = 2e10\n").expect_err("rejected");
    assert!(err.to_string().contains("mesh_stifness_n_per_m"), "{err}");
}

#[test]
fn per_star_list_of_the_wrong_length_is_rejected() {
    let mut spec = TrainSpec::default();
    spec.errors.large_star.installation_um = PerStar::Each(vec![1.0, 2.0]);
    let m = message(&spec);
    assert!(m.starts_with("errors.large_star.installation_um"), "{m}");
}

#[test]
fn non_finite_values_never_pass_validation() {
    for path in [
        "operating.input_speed_rpm",
        "supports.sun.radial_n_per_m",
        "errors.ring.profile_um",
        "coupling.stiffness_n_per_m",
    ] {
        let spec = TrainSpec::default().with_override(path, "nan").expect("override");
        let m = message(&spec);
        assert!(m.starts_with(path), "{path}: {m}");
    }
}

/// `simulation.steps_per_mesh_period` = n gives every model its own step from its own speed:
/// Δt = min(dt_s, T_mesh,fast / n) with T_mesh,fast = 60 / (rpm z_I max(1, z_p2/z_p1)) s (the
/// stage-2 mesh of the default teeth 160/40/80/40 runs at 320 × the ring's revolutions). The
/// expected values are written from the tooth numbers, not from the code's formula; the output
/// interval follows Δt when `output_dt_s` is omitted. Tolerance: one rounding of the quotient.
#[test]
fn steps_per_mesh_period_sets_the_step_from_the_fastest_mesh_at_each_speed() {
    let mut spec = TrainSpec::default();
    spec.simulation.steps_per_mesh_period = Some(32);
    for rpm in [100.0, 3000.0] {
        spec.operating.input_speed_rpm = rpm;
        let expected = 60.0 / (rpm * 320.0 * 32.0);
        let s = spec.validate().expect("valid").simulation;
        assert!((s.dt_s - expected).abs() <= 1e-15 * expected, "{rpm} r/min: {} s", s.dt_s);
        assert_eq!(s.output_dt_s, s.dt_s, "{rpm} r/min");
    }
    // dt_s caps it: at 100 r/min the mesh period / 10 = 187.5 µs is longer than dt_s = 1e-4 s
    spec.operating.input_speed_rpm = 100.0;
    spec.simulation.steps_per_mesh_period = Some(10);
    assert_eq!(spec.validate().expect("valid").simulation.dt_s, 1e-4);
}

#[test]
fn steps_per_mesh_period_is_omitted_from_written_files_while_unset() {
    let text = TrainSpec::default().to_toml_string().expect("writes");
    assert!(!text.contains("steps_per_mesh_period"), "{text}");
    let mut spec = TrainSpec::default();
    spec.simulation.steps_per_mesh_period = Some(24);
    let text = spec.to_toml_string().expect("writes");
    assert!(text.contains("steps_per_mesh_period = 24"), "{text}");
    assert_eq!(TrainSpec::from_toml_str(&text).expect("parses"), spec);
}

#[test]
fn steps_per_mesh_period_of_zero_or_too_many_names_the_field() {
    for n in [0, 10_001, u32::MAX] {
        let mut spec = TrainSpec::default();
        spec.simulation.steps_per_mesh_period = Some(n);
        let message = spec.validate().expect_err("invalid").to_string();
        assert!(message.contains("simulation.steps_per_mesh_period"), "{message}");
        assert!(message.contains(&n.to_string()) && message.contains("10000"), "{message}");
    }
}
