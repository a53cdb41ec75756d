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

/// Pin loads (PLANETARY §7.1) in the JSON and the table: with a 10 µm tangential pin error on
/// planet 1 the pins share unequally, and for these simple spur planets with α_s = α_r they share
/// as the mesh groups do (P16's dynamic tolerance 1e-5: the rotating carrier adds inertia terms).
#[test]
fn run_reports_pin_load_sharing() {
    let pin = "planet_set[0].pin_errors_um=[{planet=1,tangential=10,radial=0}]";
    let v = json(&["run", "--preset", "demo-30-30-90", "--set", pin, "--format", "json"]);
    let pins = v["pin_loads"].as_array().expect("pin_loads");
    assert_eq!(pins.len(), 1);
    let lsc = pins[0]["lsc"].as_f64().expect("lsc");
    let group = v["sharing"]["stages"][0]["lsc"].as_f64().expect("group lsc");
    assert!(lsc > 1.01 && (lsc - group).abs() < 1e-5, "pins {lsc}, group {group}");
    let text = stdout(&epicyclic(&["run", "--preset", "demo-30-30-90", "--set", pin]));
    assert!(text.contains("pins  set 1"), "{text}");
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

/// `demo-30-30-90` with a 10 µm tangential pin-hole error on planet 1, the carrier turning at
/// 250 r/min, every mesh, bearing and support damped.
const PIN_ERROR_CASE: [&str; 16] = [
    "--set",
    "planet_set[0].pin_errors_um=[{planet=1,tangential=10.0}]",
    "--set",
    "planet_set[0].steps[0].meshes[0].damping_ns_per_m=1e4",
    "--set",
    "planet_set[0].steps[0].meshes[1].damping_ns_per_m=1e4",
    "--set",
    "planet_set[0].bearing.radial_ns_per_m=1e3",
    "--set",
    "planet_set[0].bearing.tangential_ns_per_m=1e3",
    "--set",
    "member[0].support.radial_ns_per_m=1e3",
    "--set",
    "member[1].support.radial_ns_per_m=1e3",
    "--set",
    "member[2].support.radial_ns_per_m=1e3",
];

fn group_lsc(v: &serde_json::Value) -> Vec<(String, f64)> {
    let stages = v["sharing"]["stages"].as_array().expect("stages");
    stages
        .iter()
        .map(|s| (s["name"].as_str().expect("name").to_string(), s["lsc"].as_f64().expect("lsc")))
        .collect()
}

/// A pin-hole error is carrier-attached, so the steady state is constant in the carrier frame
/// (PLANETARY §6.3): `run` solves K_eff q = F0 + F_cf − Σ k e g exactly. `simulate` starts from
/// rest (q = q̇ = 0) and integrates with HHT-α through the Coriolis and centripetal terms of the
/// System's operators; once the start-up transient has decayed it must sit on the same state. The
/// slowest damped mode leaves a residue measured at 2e-11 at the window start (0.2 s); 1e-9 keeps
/// a margin of 50 and is far below the effect of the error itself (LSC − 1 ≈ 0.065).
#[test]
fn simulate_of_a_planetary_model_reaches_the_exact_steady_state_per_mesh_group() {
    let base = ["--preset", "demo-30-30-90", "--format", "json"];
    let exact = json(&[&["run"][..], &base, &PIN_ERROR_CASE].concat());
    let simulated = json(&[&["simulate", "--initial", "zero"][..], &base, &PIN_ERROR_CASE].concat());
    assert!(simulated["method"].as_str().expect("method").starts_with("time integration, HHT-α"));
    assert_eq!(simulated["solver"]["stop"], "Completed");
    assert!((simulated["carrier_speed_rpm"].as_f64().expect("speed") - 250.0).abs() < 1e-9);
    let (a, b) = (group_lsc(&exact), group_lsc(&simulated));
    assert_eq!(a.len(), 2, "sun and ring groups");
    for ((name_a, x), (name_b, y)) in a.iter().zip(&b) {
        assert_eq!(name_a, name_b);
        assert!(*x > 1.05, "the pin error changes the sharing: {x}");
        assert!((x - y).abs() < 1e-9, "{name_a}: exact {x} vs simulated {y}");
    }
}

#[test]
fn simulate_of_a_planetary_model_writes_the_time_series_and_the_summary() {
    let dir = std::env::temp_dir().join(format!("epicyclic-planetary-sim-{}", std::process::id()));
    let d = dir.to_str().expect("path");
    let o = epicyclic(&[
        "simulate",
        "--preset",
        "demo-30-30-90",
        "--t-end",
        "0.01",
        "--window",
        "0:0.01",
        "--out",
        d,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).expect("csv");
    assert_eq!(csv.lines().count(), 1 + 101, "header and one row per 1e-4 s step from 0 to 0.01 s");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("json"))
            .expect("json");
    assert_eq!(summary["samples"].as_u64(), Some(100));
    let _ = std::fs::remove_dir_all(&dir);
}

fn exported(args: &[&str], name: &str) -> serde_json::Value {
    let file = std::env::temp_dir().join(format!("epicyclic-export-{name}-{}.json", std::process::id()));
    let f = file.to_str().expect("path");
    let o = epicyclic(&[&["export-system"][..], args, &["--out", f]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let v = serde_json::from_str(&std::fs::read_to_string(&file).expect("file")).expect("json");
    let _ = std::fs::remove_file(&file);
    v
}

fn matrix(v: &serde_json::Value, key: &str) -> Vec<Vec<f64>> {
    let rows = v[key].as_array().expect("matrix");
    rows.iter()
        .map(|r| r.as_array().expect("row").iter().map(|x| x.as_f64().expect("number")).collect())
        .collect()
}

/// The exported planetary system is in the carrier frame (PLANETARY §4.2): against the same train
/// at rest, K changes by exactly −Ω_c² m on x and y of every body (all translations are
/// carrier-frame components, B3), and C by a skew (Coriolis) term; nothing else changes. The entries are
/// sums of a few terms of size ≤ 1e9, so 1e-6 N/m (relative 1e-15) is round-off.
#[test]
fn export_system_of_a_planetary_model_states_and_holds_the_frame_terms() {
    let turning = exported(&["--preset", "demo-30-30-90"], "turning");
    let rest = exported(&["--preset", "demo-30-30-90", "--set", "operating.input_speed_rpm=0"], "rest");
    let w = turning["frame"]["carrier_speed_rad_per_s"].as_f64().expect("Ω_c");
    assert!((w - 1000.0 / 4.0 * std::f64::consts::TAU / 60.0).abs() < 1e-12);
    assert_eq!(turning["frame"]["centripetal_in"][0], "stiffness");
    let names: Vec<String> = turning["dof_names"]
        .as_array()
        .expect("names")
        .iter()
        .map(|n| n.as_str().expect("name").into())
        .collect();
    let mass: Vec<f64> =
        turning["mass"].as_array().expect("mass").iter().map(|m| m.as_f64().expect("m")).collect();
    let (k1, k0) = (matrix(&turning, "stiffness"), matrix(&rest, "stiffness"));
    let (c1, c0) = (matrix(&turning, "damping"), matrix(&rest, "damping"));
    let n = names.len();
    let mut turned = 0;
    for i in 0..n {
        for j in 0..n {
            let translational = |d: usize| names[d].starts_with('x') || names[d].starts_with('y');
            let diag = i == j && translational(i);
            let expected_k = if diag { -w * w * mass[i] } else { 0.0 };
            turned += usize::from(diag);
            assert!((k1[i][j] - k0[i][j] - expected_k).abs() < 1e-6, "K[{}][{}]", names[i], names[j]);
            let skew = c1[i][j] - c0[i][j];
            assert!(
                (skew + (c1[j][i] - c0[j][i])).abs() < 1e-9,
                "Coriolis is skew: {} {}",
                names[i],
                names[j]
            );
        }
    }
    assert_eq!(turned, 2 * 6, "x and y of sun, ring, carrier and three planets");
    let star = exported(&["--preset", "paper"], "star");
    assert!(star.get("frame").is_none(), "a star train has a fixed frame");
}

/// A sweep over the planet count of a planetary model: one row per point with the LSC of every
/// mesh group, each bitwise the LSC `run` prints for that count (every point is solved from its
/// own model by the same path, and the table writes the shortest text that reads back to the same
/// bits); the same command on the same directory resumes with nothing left to compute.
#[test]
fn sweep_over_the_planet_count_gives_the_run_lsc_of_every_group_and_resumes() {
    let dir = std::env::temp_dir().join(format!("epicyclic-planetary-sweep-{}", std::process::id()));
    let d = dir.to_str().expect("path");
    let pin = "planet_set[0].pin_errors_um=[{planet=1,tangential=10.0}]";
    let args = [
        "sweep",
        "--preset",
        "demo-30-30-90",
        "--set",
        pin,
        "--param",
        "planet_set[0].count=3,4,5",
        "--out",
        d,
    ];
    let o = epicyclic(&[&args[..], &["--progress", "never"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).expect("csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert!(header.contains(&"stage2_star5_max_lsc"), "planet columns up to N = 5: {header:?}");
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    for (line, n) in lines.zip(["3", "4", "5"]) {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells[col("status")], "ok");
        let count = format!("planet_set[0].count={n}");
        let run =
            json(&["run", "--preset", "demo-30-30-90", "--set", pin, "--set", &count, "--format", "json"]);
        for (k, (_, lsc)) in group_lsc(&run).iter().enumerate() {
            let cell: f64 = cells[col(&format!("stage{}_lsc", k + 1))].parse().expect("number");
            assert_eq!(cell.to_bits(), lsc.to_bits(), "N = {n}, group {}", k + 1);
        }
    }
    let again = epicyclic(&[&args[..], &["--progress", "never"]].concat());
    assert!(stdout(&again).contains("3 from an earlier run, 0 computed now"), "{}", stdout(&again));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `run` of a planetary model with time-varying mesh stiffness (both meshes rectangular) solves
/// the periodic steady state by shooting over the carrier-frame mesh period instead of exiting 2:
/// exit 0, the star's time-varying method name, one LSC per mesh group, pin loads; with a pin
/// error the planets share unequally. `simulate` takes `steps_per_mesh_period` for it too.
#[test]
fn run_of_a_time_varying_planetary_model_is_the_periodic_steady_state() {
    let tv = [
        "--set",
        "planet_set[0].steps[0].meshes[0].stiffness_model=Rectangular",
        "--set",
        "planet_set[0].steps[0].meshes[1].stiffness_model=Rectangular",
    ];
    let args = [&["run", "--preset", "demo-30-30-90", "--format", "json"][..], &tv, &PIN_ERROR_CASE].concat();
    let v = json(&args);
    assert!(v["method"].as_str().expect("method").contains("time-varying stiffness"), "{}", v["method"]);
    let groups = group_lsc(&v);
    assert_eq!(groups.len(), 2);
    assert!(groups.iter().all(|(_, lsc)| *lsc > 1.01 && lsc.is_finite()), "{groups:?}");
    assert!(v["pin_loads"][0]["lsc"].as_f64().expect("pin lsc") > 1.01);
    let sim = [
        &["simulate", "--preset", "demo-30-30-90", "--format", "json", "--t-end", "0.01"][..],
        &tv,
        &["--set", "simulation.steps_per_mesh_period=16"],
    ]
    .concat();
    let o = epicyclic(&sim);
    assert!(o.status.success(), "{}", stderr(&o));
}
