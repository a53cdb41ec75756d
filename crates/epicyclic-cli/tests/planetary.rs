//! End to end: planetary (topology) models through `run` and `modes`, as the issue states the
//! commands, and bad planetary input exiting 2 with the field named.

mod common;
use common::{epicyclic, stderr, stdout};

fn json(args: &[&str]) -> serde_json::Value {
    let o = epicyclic(args);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("JSON on stdout")
}

#[test]
fn run_demo_reports_one_lsc_per_mesh_group() {
    let v = json(&["run", "--preset", "demo-30-30-90", "--format", "json"]);
    let stages = v["sharing"]["stages"].as_array().expect("stages");
    assert_eq!(stages.len(), 2, "sun and ring groups");
    for s in stages {
        // no errors: equal shares to round-off
        assert!((s["lsc"].as_f64().expect("lsc") - 1.0).abs() < 1e-12);
    }
}

#[test]
fn modes_of_lin_parker_list_the_rigid_body_mode_and_the_planet_modes_for_four_planets() {
    for (set, n) in [(None, 3usize), (Some("planet_set[0].count=4"), 4)] {
        let mut args = vec!["modes", "--preset", "lin-parker-1999", "--format", "json"];
        if let Some(s) = set {
            args.extend(["--set", s]);
        }
        let v = json(&args);
        let modes = v["modes"].as_array().expect("modes");
        assert_eq!(modes.len(), 3 * (n + 3));
        assert_eq!(modes[0]["class"], "rigid-body");
        assert_eq!(modes[0]["frequency_hz"].as_f64(), Some(0.0));
        let planet = modes.iter().filter(|m| m["class"] == "planet").count();
        assert_eq!(planet, 3 * (n - 3));
        assert!(modes.iter().all(|m| m["multiplicity"].as_u64().is_some()));
    }
}

#[test]
fn campbell_writes_the_csv_and_the_plot() {
    let dir = std::env::temp_dir().join(format!("epicyclic-campbell-{}", std::process::id()));
    let d = dir.to_str().expect("path");
    let o =
        epicyclic(&["modes", "--preset", "lin-parker-1999", "--campbell", "0:3000:31", "--out", d, "--plot"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("campbell.csv")).expect("csv");
    assert_eq!(csv.lines().count(), 32);
    assert!(dir.join("campbell.png").exists() && dir.join("campbell.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

fn rejected(args: &[&str], field: &str) {
    let o = epicyclic(args);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains(field), "{}", stderr(&o));
}

#[test]
fn bad_planetary_input_exits_2_naming_the_field() {
    let demo = ["run", "--preset", "demo-30-30-90", "--set"];
    rejected(&[&demo[..], &["planet_set[0].count=7"]].concat(), "planet_set[0].count");
    rejected(&[&demo[..], &["planet_set[0].count=6"]].concat(), "96.0 mm");
    // a member both held and input
    rejected(&[&demo[..], &["member[0].role={held={},input={torque_n_m=1.0}}"]].concat(), "role");
    // a planet of a second carrier meshing the sun the first set already meshes
    let dir = std::env::temp_dir().join(format!("epicyclic-two-carriers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let base =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/demo-30-30-90.toml"))
            .expect("example");
    let (members, sets) = base.split_at(base.find("[[planet_set]]").expect("set"));
    let carrier2 = "[[member]]\nname = \"carrier2\"\nkind = \"carrier\"\npin_radius_mm = 90.0\nmass_kg = 1.0\ntorsional_mass_kg = 1.0\n\n";
    let set2 = sets.replacen("carrier = \"carrier\"", "carrier = \"carrier2\"", 1);
    let file = dir.join("two.toml");
    std::fs::write(&file, format!("{members}{carrier2}{sets}\n{set2}")).expect("write");
    rejected(&["run", file.to_str().expect("path")], "planet_set[1].steps[0].meshes[0].gear");
    let _ = std::fs::remove_dir_all(&dir);
}
