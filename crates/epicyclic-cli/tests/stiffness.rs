//! `epicyclic stiffness` end to end (STIFFNESS.md §7.2): the JSON keys the issue names, the pair
//! file, CSV and plots, bad geometry exiting with code 2 naming the field, and the `realistic`
//! preset through `run` and `show-model`.

mod common;

use common::{epicyclic, stderr, stdout};
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let o = epicyclic(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("JSON on stdout")
}

fn num(v: &Value, path: &[&str]) -> f64 {
    path.iter().fold(v, |v, k| &v[*k]).as_f64().unwrap_or_else(|| panic!("{path:?} is a number"))
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("epicyclic-stiffness-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

// The model's meshes: two meshes, both flanks, the named keys; the drive values are ST2's ISO
// numbers (printed digits) and ST4's PE mean.
#[test]
fn model_meshes_as_json_carry_the_named_keys_and_st2_values() {
    let v = json(&["stiffness", "--format", "json"]);
    let meshes = v["meshes"].as_array().expect("meshes[]");
    assert_eq!(meshes.len(), 2);
    for (m, (c_prime, c_ga, k, pe)) in
        meshes.iter().zip([(17.9739, 23.2600, 1.8608e9, 2.5575e9), (16.9590, 21.4908, 1.7193e9, 1.6942e9)])
    {
        for flank in ["drive", "coast"] {
            for key in
                [["iso", "c_prime_n_per_mm_um"], ["iso", "c_gamma_alpha_n_per_mm_um"], ["iso", "k_n_per_m"]]
            {
                num(&m[flank], &key);
            }
            for key in ["mean_n_per_m", "min_n_per_m", "max_n_per_m"] {
                num(&m[flank], &["potential_energy", key]);
            }
        }
        let d = &m["drive"];
        assert!((num(d, &["iso", "c_prime_n_per_mm_um"]) - c_prime).abs() < 5e-5);
        assert!((num(d, &["iso", "c_gamma_alpha_n_per_mm_um"]) - c_ga).abs() < 5e-5);
        assert!((num(d, &["iso", "k_n_per_m"]) - k).abs() < 5e4);
        assert!((num(d, &["potential_energy", "mean_n_per_m"]) - pe).abs() < 5e4);
        assert!(d["iso"]["notes"].as_array().is_some_and(|n| !n.is_empty()), "notes list");
    }
}

// A pair file with exactly the keys (the ross fixture of STIFFNESS.md §5); spur symmetric
// teeth give drive = coast.
#[test]
fn pair_file_as_json() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/pairs/ross_62_62.toml");
    let v = json(&["stiffness", "--pair", file, "--format", "json"]);
    let m = &v["meshes"][0];
    assert_eq!(m["kind"], "external");
    for key in ["mean_n_per_m", "min_n_per_m", "max_n_per_m"] {
        let (d, c) =
            (num(&m["drive"], &["potential_energy", key]), num(&m["coast"], &["potential_energy", key]));
        assert!((d - c).abs() <= 1e-12 * d, "{key}: symmetric teeth");
    }
    let (min, mean, max) = (
        num(&m["drive"], &["potential_energy", "min_n_per_m"]),
        num(&m["drive"], &["potential_energy", "mean_n_per_m"]),
        num(&m["drive"], &["potential_energy", "max_n_per_m"]),
    );
    assert!(min < mean && mean < max, "{min} {mean} {max}");
}

// --csv writes the curve of every mesh and flank (τ plus one column each, --points rows);
// --plot writes one PNG and SVG per mesh.
#[test]
fn csv_and_plots_are_written() {
    let dir = scratch("csv");
    let csv = dir.join("k.csv");
    let o = epicyclic(&[
        "stiffness",
        "--points",
        "64",
        "--csv",
        csv.to_str().expect("utf-8"),
        "--plot",
        "--out",
        dir.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).expect("csv");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "tau,k_mesh1_drive_n_per_m,k_mesh1_coast_n_per_m,k_mesh2_drive_n_per_m,k_mesh2_coast_n_per_m"
    );
    assert_eq!(lines.len(), 65);
    for stem in ["stiffness_stage1", "stiffness_stage2"] {
        for ext in ["png", "svg"] {
            assert!(dir.join(format!("{stem}.{ext}")).exists(), "{stem}.{ext}");
        }
    }
}

fn bad_pair(name: &str, edit: impl Fn(String) -> String, field: &str) {
    let base =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/pairs/ross_62_62.toml"))
            .expect("pair file");
    let path = scratch(name).join("pair.toml");
    std::fs::write(&path, edit(base)).expect("write");
    let o = epicyclic(&["stiffness", "--pair", path.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
    assert!(stderr(&o).contains(field), "{name}: {}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

// Bad geometry exits with code 2 naming the field: a bore beyond the root, a rack tip radius that
// does not fit, a profile shift (not supported), ε_α < 1 (a very short addendum), an unknown key.
#[test]
fn bad_pair_geometry_exits_with_code_2_naming_the_field() {
    bad_pair("bore", |s| s.replace("[17.5, 17.5]", "[17.5, 70.0]"), "bore_radius_mm[1] = 70 mm");
    bad_pair("tip", |s| s + "rack_tip_radius_coeff = 0.5\n", "rack_tip_radius_coeff = 0.5");
    bad_pair("shift", |s| s + "profile_shift = [0.2, 0.0]\n", "profile_shift = [0.2, 0]");
    bad_pair(
        "eps",
        |s| s.replace("addendum_coeff = 1.0", "addendum_coeff = 0.3"),
        "drive_pressure_angle_deg",
    );
    bad_pair("unknown", |s| s + "colour = 1\n", "colour");
}

// `run --preset realistic` gives the ST13 stage LSC 1.058417 for both stages, and `show-model`
// prints the computed mean next to the choice.
#[test]
fn realistic_preset_runs_and_shows_the_computed_mean() {
    let v = json(&["run", "--preset", "realistic", "--format", "json"]);
    let stages = v["sharing"]["stages"].as_array().expect("sharing.stages");
    for s in stages {
        let lsc = s["lsc"].as_f64().expect("lsc");
        assert!((lsc - 1.058417).abs() < 1e-6, "{lsc}");
    }
    let o = epicyclic(&["show-model", "--preset", "realistic"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains(
            "stiffness_mean = \"Iso6336\" # computed: 1.8608e9 N/m (ISO 6336-1 Method B, drive flank)"
        ),
        "{text}"
    );
    assert!(text.contains("stiffness_mean = \"Iso6336\" # computed: 1.7193e9 N/m"), "{text}");
}

// A bore beyond the root in a model that uses the PE shape exits with code 2 naming the field.
#[test]
fn bad_bore_in_a_model_exits_with_code_2() {
    let o = epicyclic(&["run", "--preset", "realistic-tv", "--set", "material.bore_ratio=0.95"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("material.bore_ratio = 0.95"), "{}", stderr(&o));
}
