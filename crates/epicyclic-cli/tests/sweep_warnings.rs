//! Validity warnings reach the sweep table: the `warnings` column (the last) of sweep.csv and
//! sweep.parquet holds, for every point, the warnings `epicyclic run` gives for that point's
//! model, joined by " | ", and is empty where there are none; a directory written before the
//! column existed is refused, naming the cause.

mod common;
use common::{epicyclic, scratch_dir, stderr, stdout};
use std::path::Path;

/// The rows of a sweep.csv as maps from column name to cell.
fn rows(dir: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut reader = csv::Reader::from_path(dir.join("sweep.csv")).expect("sweep.csv");
    let header: Vec<String> = reader.headers().expect("header").iter().map(str::to_string).collect();
    assert_eq!(header.last().map(String::as_str), Some("warnings"), "warnings is the last column");
    reader
        .records()
        .map(|r| header.iter().cloned().zip(r.expect("row").iter().map(str::to_string)).collect())
        .collect()
}

/// The smallest `stage*_star*_min_lsc` of a row.
fn min_lsc(row: &std::collections::HashMap<String, String>) -> f64 {
    row.iter()
        .filter(|(k, v)| k.ends_with("_min_lsc") && !v.is_empty())
        .map(|(_, v)| v.parse::<f64>().expect("number"))
        .fold(f64::INFINITY, f64::min)
}

/// The ring's eccentricity from 0 to 100 µm in 10 µm steps: the minimum star LSC falls linearly
/// through zero between 50 and 60 µm (0.101 at 50, −0.014 at 60), so the linear law carries
/// tension from the seventh point on. Property: each row's warnings are exactly the `warnings` of
/// `epicyclic run --format json` for that point's model (same messages, same order), the tension
/// warning is in exactly the rows whose minimum star LSC is ≤ 0, and the Parquet column holds
/// the same text (null where the CSV cell is empty).
#[test]
fn tension_warnings_are_in_exactly_the_rows_where_a_linear_mesh_goes_into_tension() {
    let dir = scratch_dir("epicyclic-sweep-warnings-");
    let out = dir.path().to_str().expect("utf-8");
    let o = epicyclic(&["sweep", "--param", "errors.ring.eccentricity_um=0:100:11", "--out", out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = rows(dir.path());
    assert_eq!(rows.len(), 11);
    let mut warned = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let value = &row["errors.ring.eccentricity_um"];
        let r =
            epicyclic(&["run", "--set", &format!("errors.ring.eccentricity_um={value}"), "--format", "json"]);
        assert!(r.status.success(), "{}", stderr(&r));
        let json: serde_json::Value = serde_json::from_str(&stdout(&r)).expect("JSON");
        let expected: Vec<&str> = json["warnings"]
            .as_array()
            .expect("warnings")
            .iter()
            .map(|w| w.as_str().expect("text"))
            .collect();
        let cell = &row["warnings"];
        let got: Vec<&str> = if cell.is_empty() { Vec::new() } else { cell.split(" | ").collect() };
        assert_eq!(got, expected, "point {i} ({value} µm)");
        let tension = got.iter().any(|w| w.contains("carries tension"));
        assert_eq!(tension, min_lsc(row) <= 0.0, "point {i}: min LSC {}", min_lsc(row));
        if tension {
            warned.push(i);
        }
        // the paper preset's mesh stiffness (≈ 1 m of face width) is warned about at every point
        assert!(got.iter().any(|w| w.contains("ISO 6336 estimate")), "point {i}: {got:?}");
    }
    assert_eq!(warned, (6..11).collect::<Vec<_>>(), "the tension warning starts at 60 µm");
    assert!(stdout(&o).contains("point 0 has warnings: stage1.mesh_stiffness"), "{}", stdout(&o));
    assert!(stderr(&o).contains("11 of 11 points have warnings"), "{}", stderr(&o));
    #[cfg(feature = "parquet")]
    assert_eq!(parquet_warnings(&dir.path().join("sweep.parquet")), {
        rows.iter().map(|r| Some(r["warnings"].clone()).filter(|w| !w.is_empty())).collect::<Vec<_>>()
    });
}

/// The `warnings` column of a sweep.parquet, `None` for a null.
#[cfg(feature = "parquet")]
fn parquet_warnings(path: &Path) -> Vec<Option<String>> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let reader = SerializedFileReader::new(std::fs::File::open(path).expect("open")).expect("Parquet");
    let rows = reader.get_row_iter(None).expect("rows");
    rows.map(|row| {
        let row = row.expect("row");
        let (_, field) =
            row.get_column_iter().find(|(name, _)| *name == "warnings").expect("a warnings column");
        match field {
            Field::Str(s) => Some(s.clone()),
            Field::Null => None,
            other => panic!("warnings is not text: {other:?}"),
        }
    })
    .collect()
}

/// A planetary sweep (topology model, exact): a tangential pin error on planet 1 growing from 0
/// to 300 µm. Property: the tension warning is in exactly the rows whose minimum planet LSC is
/// ≤ 0, and there are rows of both kinds.
#[test]
fn planetary_sweep_rows_carry_the_tension_warning_where_a_planet_mesh_goes_into_tension() {
    let dir = scratch_dir("epicyclic-sweep-warnings-planetary-");
    let out = dir.path().to_str().expect("utf-8");
    let param = "planet_set[0].pin_errors_um=[{planet=1,tangential=0.0}],[{planet=1,tangential=100.0}],[{planet=1,tangential=200.0}],[{planet=1,tangential=300.0}]";
    let o = epicyclic(&[
        "sweep",
        "--preset",
        "demo-30-30-90",
        "--param",
        param,
        "--out",
        out,
        "--progress",
        "never",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = rows(dir.path());
    let tense: Vec<bool> = rows.iter().map(|r| min_lsc(r) <= 0.0).collect();
    let warned: Vec<bool> = rows.iter().map(|r| r["warnings"].contains("carries tension")).collect();
    assert_eq!(warned, tense);
    assert!(tense.contains(&true) && tense.contains(&false), "the range crosses zero: {tense:?}");
}

/// A directory written by the previous layout (`epicyclic sweep 1`, no `warnings` column) is not
/// resumed with rows that lack the column: exit code 2, and the message names the version and
/// the missing column.
#[test]
fn a_directory_of_the_layout_without_warnings_is_refused_naming_the_cause() {
    let dir = scratch_dir("epicyclic-sweep-warnings-old-");
    let out = dir.path().to_str().expect("utf-8");
    let args = ["sweep", "--param", "stage1.drive_pressure_angle_deg=20,24", "--out", out, "--max-runs", "1"];
    assert!(epicyclic(&args).status.success());
    // what version 1 wrote: its format tag, and no warnings column in the definition or the journal
    let definition = dir.path().join("sweep.json");
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&definition).expect("sweep.json")).expect("JSON");
    json["format"] = "epicyclic sweep 1".into();
    json["columns"].as_array_mut().expect("columns").retain(|c| c != "warnings");
    std::fs::write(&definition, serde_json::to_string_pretty(&json).expect("text")).expect("write");
    let csv = std::fs::read_to_string(dir.path().join("sweep.csv")).expect("csv");
    let old: String = csv.lines().map(|l| format!("{}\n", &l[..l.rfind(',').expect("a comma")])).collect();
    std::fs::write(dir.path().join("sweep.csv"), &old).expect("write");
    let o = epicyclic(&args);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let message = stderr(&o);
    assert!(message.contains("epicyclic sweep 1") && message.contains("`warnings` column"), "{message}");
    assert_eq!(std::fs::read_to_string(dir.path().join("sweep.csv")).expect("csv"), old, "left untouched");
}

/// A sweep (`--method exact`) of a planetary model with time-varying mesh stiffness solves each
/// point as `run` does (monodromy shooting, not the constant-stiffness harmonic solution): every
/// group LSC of the row is bitwise the one `run --format json` prints for that point.
#[test]
fn time_varying_planetary_sweep_rows_are_the_run_of_each_point() {
    let dir = scratch_dir("epicyclic-sweep-warnings-tv-");
    let out = dir.path().to_str().expect("utf-8");
    // both meshes rectangular, everything damped (the case of tests/planetary.rs)
    let tv: Vec<String> = [
        "planet_set[0].steps[0].meshes[0].stiffness_model=Rectangular",
        "planet_set[0].steps[0].meshes[1].stiffness_model=Rectangular",
        "planet_set[0].steps[0].meshes[0].damping_ns_per_m=1e4",
        "planet_set[0].steps[0].meshes[1].damping_ns_per_m=1e4",
        "planet_set[0].bearing.radial_ns_per_m=1e3",
        "planet_set[0].bearing.tangential_ns_per_m=1e3",
        "member[0].support.radial_ns_per_m=1e3",
        "member[1].support.radial_ns_per_m=1e3",
        "member[2].support.radial_ns_per_m=1e3",
    ]
    .iter()
    .flat_map(|s| ["--set".to_string(), s.to_string()])
    .collect();
    let tv: Vec<&str> = tv.iter().map(String::as_str).collect();
    let values = ["[{planet=1,tangential=5.0}]", "[{planet=1,tangential=10.0}]"];
    let param = format!("planet_set[0].pin_errors_um={}", values.join(","));
    // time-varying stiffness is not time-invariant: the sweep's default would be hht
    let sweep = [
        &["sweep", "--preset", "demo-30-30-90", "--method", "exact", "--param", &param, "--out", out][..],
        &tv,
    ]
    .concat();
    let o = epicyclic(&sweep);
    assert!(o.status.success(), "{}", stderr(&o));
    for (row, value) in rows(dir.path()).iter().zip(values) {
        assert_eq!(row["status"], "ok", "{}", row["error"]);
        let set = format!("planet_set[0].pin_errors_um={value}");
        let run =
            [&["run", "--preset", "demo-30-30-90", "--format", "json", "--set", &set][..], &tv].concat();
        let r = epicyclic(&run);
        assert!(r.status.success(), "{}", stderr(&r));
        let json: serde_json::Value = serde_json::from_str(&stdout(&r)).expect("JSON");
        for (k, stage) in json["sharing"]["stages"].as_array().expect("stages").iter().enumerate() {
            let cell: f64 = row[&format!("stage{}_lsc", k + 1)].parse().expect("number");
            assert_eq!(cell.to_bits(), stage["lsc"].as_f64().expect("lsc").to_bits(), "{value}, group {k}");
        }
    }
}
