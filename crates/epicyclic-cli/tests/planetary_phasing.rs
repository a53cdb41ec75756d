//! End to end: the mesh-harmonic selection report of `epicyclic modes` (PLANETARY §9.4) for a
//! toothed planetary model, and time-varying stiffness requested in a topology file.

mod common;
use common::{epicyclic, stderr, stdout};

fn json(args: &[&str]) -> serde_json::Value {
    let o = epicyclic(args);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("JSON on stdout")
}

/// 30 sun teeth, N = 4: the §9.4 row planet, rotational, planet, rotational, planet, for both
/// groups, in the JSON key `mesh_harmonics` and in the text table; the modes keys stay.
#[test]
fn modes_reports_which_modes_each_mesh_harmonic_excites() {
    let args = ["modes", "--preset", "demo-30-30-90", "--set", "planet_set[0].count=4"];
    let v = json(&[&args[..], &["--format", "json"]].concat());
    let groups = v["mesh_harmonics"].as_array().expect("mesh_harmonics");
    assert_eq!(groups.len(), 2);
    for g in groups {
        let classes: Vec<&str> = g["harmonics"]
            .as_array()
            .expect("harmonics")
            .iter()
            .map(|h| h["class"].as_str().expect("class"))
            .collect();
        assert_eq!(classes, ["planet", "rotational", "planet", "rotational", "planet"], "{}", g["group"]);
    }
    assert!(v["modes"][0]["frequency_hz"].is_number() && v["modes"][0]["class"].is_string());
    let text = stdout(&epicyclic(&args));
    assert!(text.contains("mesh harmonics excite") && text.contains("2× rotational"), "{text}");
}

/// A lumped model has no mesh cycle: no `mesh_harmonics` key (its output keeps its bytes).
#[test]
fn lumped_models_have_no_selection_report() {
    let v = json(&["modes", "--preset", "lin-parker-1999", "--format", "json"]);
    assert!(v.get("mesh_harmonics").is_none());
}

/// A time-varying shape on a lumped mesh exits 2 naming the field.
#[test]
fn time_varying_stiffness_on_a_lumped_mesh_is_rejected() {
    let o = epicyclic(&[
        "modes",
        "--preset",
        "lin-parker-1999",
        "--set",
        "planet_set[0].steps[0].meshes[0].stiffness_model=\"Rectangular\"",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("planet_set[0].steps[0].meshes[0].stiffness_model"), "{}", stderr(&o));
}
