//! End to end: `epicyclic mc` on planetary (topology) models: the preset command, the record
//! layout (`stage{k}` = mesh group, `star{i}` = planet), the store and its resume, and the
//! refusals (mc-design, star fields on a planetary model and the reverse, exit 2).

mod common;
use common::{epicyclic, scratch_dir, stderr, stdout};
use std::path::Path;

fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name).display().to_string()
}

/// `epicyclic mc --preset demo-30-30-90 --tolerances examples/tolerances-demo-30-30-90.toml`
/// prints per mesh group mean, std, p50, p95, p99 (sun and ring groups of simple planets share
/// the load identically up to inertia, PLANETARY.md P16: their means agree to 1e-4), N = 3.
#[test]
fn the_planetary_preset_command_prints_the_group_statistics() {
    let tol = example("tolerances-demo-30-30-90.toml");
    let o = epicyclic(&[
        "mc",
        "--preset",
        "demo-30-30-90",
        "--tolerances",
        &tol,
        "--samples",
        "4000",
        "--seed",
        "2026",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let stages = v["stages"].as_array().expect("stages");
    assert_eq!(stages.len(), 2);
    for st in stages {
        for key in ["mean", "std", "p50", "p95", "p99"] {
            let x = st[key].as_f64().expect(key);
            assert!(x.is_finite() && x > 0.0, "{key}: {x}");
        }
    }
    let (m1, m2) = (stages[0]["mean"].as_f64().unwrap_or(0.0), stages[1]["mean"].as_f64().unwrap_or(9.0));
    assert!(m1 > 1.05 && (m1 - m2).abs() < 1e-4, "{m1} against {m2}");
    assert_eq!(v["stars"].as_u64(), Some(3));
    let sources: Vec<&str> =
        v["sources"].as_array().expect("sources").iter().filter_map(|s| s["source"].as_str()).collect();
    assert!(sources.contains(&"pin.2.et") && sources.contains(&"p.3.E"), "{sources:?}");
}

/// With `--out` the records stream to chunk files in the planetary layout, and re-running the
/// same command keeps every file byte for byte (resume finds every chunk complete).
#[test]
fn the_store_holds_the_planet_columns_and_resumes() {
    let dir = scratch_dir("epicyclic-mc-planetary");
    let out = dir.path().join("study");
    let tol = example("tolerances-demo-30-30-90.toml");
    let args = [
        "mc",
        "--preset",
        "demo-30-30-90",
        "--set",
        "planet_set[0].count=4",
        "--tolerances",
        &tol,
        "--samples",
        "5000",
        "--chunk-size",
        "2048",
        "--records",
        "csv",
        "--out",
        out.to_str().expect("utf-8"),
    ];
    let o = epicyclic(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let manifest = std::fs::read_to_string(out.join("manifest.json")).expect("manifest");
    assert!(manifest.contains("lsc_max_stage2_star4") && manifest.contains("[[planet_set]]"), "{manifest}");
    let before = std::fs::read(out.join("chunks/chunk-000002.csv")).expect("chunk");
    let o = epicyclic(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("chunks/chunk-000002.csv")).expect("chunk"), before);
}

/// Bad input exits 2 with a message naming the field or the command's limit.
#[test]
fn planetary_refusals_exit_2_naming_the_field() {
    let dir = scratch_dir("epicyclic-mc-planetary-bad");
    let star_tol = example("tolerances-class5.toml");
    let o = epicyclic(&["mc", "--preset", "demo-30-30-90", "--tolerances", &star_tol, "--samples", "10"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("tolerances.gears.small_star: a star-train field"), "{}", stderr(&o));
    let tol = example("tolerances-demo-30-30-90.toml");
    let o = epicyclic(&["mc", "--tolerances", &tol, "--samples", "10"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("tolerances.bearings.planet"), "{}", stderr(&o));
    let o = epicyclic(&["mc-design", "--preset", "demo-30-30-90", "--tolerances", &tol, "--target", "1.1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("mc-design allocates ISO 1328 classes"), "{}", stderr(&o));
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[tolerances.position]\nplanet_pin_radial = 5\n").expect("write");
    let o = epicyclic(&["mc", "--preset", "demo-30-30-90", "--tolerances", bad.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("planet_pin_radial"), "{}", stderr(&o));
}
