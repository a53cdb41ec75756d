//! End-to-end tests of the `epicyclic` binary: what a user types and what they see.

mod common;
use common::{epicyclic, stderr, stdout};

#[test]
fn default_run_prints_the_paper_stage_lsc_for_both_stages() {
    // MODEL.md O16: Ω₁ = Ω₂ = 1.264924 for the default model.
    let o = epicyclic(&["run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let stage_lines: Vec<&str> =
        text.lines().filter(|l| l.starts_with("stage ") && l.contains("(")).collect();
    assert_eq!(stage_lines.len(), 2, "{text}");
    for line in stage_lines {
        assert!(line.contains("1.264924"), "{line}");
    }
    assert!(text.contains("37500.000 N·m"), "{text}");
}

#[test]
fn json_summary_carries_the_stage_lsc() {
    let o = epicyclic(&["run", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    let stages = v["sharing"]["stages"].as_array().expect("stages");
    for s in stages {
        let lsc = s["lsc"].as_f64().expect("lsc");
        assert!((lsc - 1.264924).abs() < 5e-7, "{lsc}");
    }
}

fn assert_bad_input(args: &[&str], field: &str) {
    let o = epicyclic(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    assert!(stderr(&o).contains(field), "{args:?}: {}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

#[test]
fn negative_stiffness_exits_with_code_2_naming_the_field() {
    assert_bad_input(
        &["run", "--set", "stage1.mesh_stiffness_n_per_m=-3e9"],
        "stage1.mesh_stiffness_n_per_m",
    );
}

#[test]
fn fifty_degree_pressure_angle_exits_with_code_2_naming_the_field() {
    assert_bad_input(
        &["run", "--set", "stage2.drive_pressure_angle_deg=50"],
        "stage2.drive_pressure_angle_deg",
    );
}

#[test]
fn non_coaxial_teeth_exit_with_code_2_naming_the_field() {
    assert_bad_input(&["run", "--set", "teeth.large_star=81"], "teeth");
}

#[test]
fn five_stars_exit_with_code_2_naming_the_field() {
    assert_bad_input(&["run", "--set", "stars=5"], "stars = 5");
}

#[test]
fn unknown_toml_key_exits_with_code_2_naming_the_key() {
    let tmp = common::scratch_dir("epicyclic-cli-test-");
    let dir = tmp.path();
    std::fs::create_dir_all(dir).expect("temp dir");
    let path = dir.join("bad.toml");
    std::fs::write(&path, "stars = 3\n[stage1]\nface_widht_mm = 80\n").expect("write");
    assert_bad_input(&["run", path.to_str().expect("utf-8 path")], "face_widht_mm");
    assert_bad_input(&["run", "--preset", "nonesuch"], "nonesuch");
    assert_bad_input(&["run", dir.join("missing.toml").to_str().expect("path")], "missing.toml");
}

#[test]
fn show_model_output_runs_to_the_same_result() {
    let tmp = common::scratch_dir("epicyclic-show-");
    let dir = tmp.path();
    std::fs::create_dir_all(dir).expect("temp dir");
    let o = epicyclic(&["show-model", "--preset", "paper-compat"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let path = dir.join("resolved.toml");
    std::fs::write(&path, stdout(&o)).expect("write");
    let from_file = epicyclic(&["run", "--format", "json", path.to_str().expect("path")]);
    let from_preset = epicyclic(&["run", "--format", "json", "--preset", "paper-compat"]);
    let a: serde_json::Value = serde_json::from_str(&stdout(&from_file)).expect("json");
    let b: serde_json::Value = serde_json::from_str(&stdout(&from_preset)).expect("json");
    assert_eq!(a["sharing"], b["sharing"]);
}

#[test]
fn out_directory_gets_time_series_and_summary() {
    let tmp = common::scratch_dir("epicyclic-out-");
    let dir = tmp.path();
    let o = epicyclic(&["run", "--out", dir.to_str().expect("path")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).expect("csv written");
    let header = csv.lines().next().expect("header");
    assert!(header.starts_with("t_s,force_stage1_star1_n"), "{header}");
    assert_eq!(header.split(',').count(), 1 + 6 + 6);
    assert!(csv.lines().count() > 1000);
    let summary = std::fs::read_to_string(dir.join("summary.json")).expect("summary written");
    assert!(summary.contains("\"lsc\""));
}

#[test]
fn presets_are_listed() {
    let o = epicyclic(&["presets"]);
    let text = stdout(&o);
    for name in ["paper", "symmetric20", "paper-compat"] {
        assert!(text.lines().any(|l| l.starts_with(name)), "{text}");
    }
}

#[test]
fn simulate_adams_verification_runs_to_the_end_and_streams_the_time_series() {
    let tmp = common::scratch_dir("epicyclic-adams-");
    let dir = tmp.path();
    let o = epicyclic(&["simulate", "--preset", "adams-verification", "--out", dir.to_str().expect("path")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("solver: Completed at t = 0.5000 s"), "{text}");
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).expect("time series");
    // output every 1 ms from 0 to 0.5 s inclusive, plus the header
    assert_eq!(csv.lines().count(), 1 + 501);
    let first: Vec<f64> =
        csv.lines().nth(1).expect("row").split(',').map(|v| v.parse().expect("number")).collect();
    let last: Vec<f64> =
        csv.lines().last().expect("row").split(',').map(|v| v.parse().expect("number")).collect();
    assert_eq!(first[0], 0.0);
    assert!((last[0] - 0.5).abs() < 1e-12);
    // forces start near zero and end near the rated mean load (≈ 449 kN stage 1, 225 kN stage 2)
    assert!(first[1..7].iter().all(|&f| f < 5e3), "{first:?}");
    assert!(last[1..4].iter().all(|&f| f > 3.5e5 && f < 5.5e5), "{last:?}");
}

#[test]
fn simulate_with_a_bad_window_exits_with_code_2() {
    assert_bad_input(&["simulate", "--window", "0.5:0.2"], "--window");
    assert_bad_input(&["simulate", "--set", "simulation.hht_alpha=0.5"], "simulation.hht_alpha");
}

#[test]
fn unstable_explicit_run_exits_with_a_message_naming_time_and_dof() {
    let o = epicyclic(&["simulate", "--method", "dopri5", "--fixed-step", "1e-4", "--t-end", "0.1"]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("unstable at t =") && e.contains("degree of freedom"), "{e}");
}

#[test]
fn export_system_writes_matrices_and_mesh_vectors() {
    let tmp = common::scratch_dir("epicyclic-export-");
    let path = tmp.path().join("system.json");
    let o = epicyclic(&["export-system", "--out", path.to_str().expect("path")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("file")).expect("json");
    assert_eq!(v["mass"].as_array().map(Vec::len), Some(32));
    assert_eq!(v["stiffness"].as_array().map(Vec::len), Some(32));
    assert_eq!(v["meshes"].as_array().map(Vec::len), Some(6));
    assert_eq!(v["linear_time_invariant"], serde_json::Value::Bool(true));
}

#[test]
fn decimated_time_series_keeps_every_kth_sample() {
    let tmp = common::scratch_dir("epicyclic-decimate-");
    let dir = tmp.path();
    let o = epicyclic(&[
        "simulate",
        "--t-end",
        "0.01",
        "--window",
        "0:0.01",
        "--decimate",
        "10",
        "--out",
        dir.to_str().expect("path"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).expect("csv");
    // 101 samples at Δt = 1e-4 s from 0 to 0.01 s; every 10th kept: 11 rows plus the header
    assert_eq!(csv.lines().count(), 12);
    let t: Vec<f64> =
        csv.lines().skip(1).map(|l| l.split(',').next().expect("t").parse().expect("num")).collect();
    assert!((t[1] - 1e-3).abs() < 1e-12, "{t:?}");
}
