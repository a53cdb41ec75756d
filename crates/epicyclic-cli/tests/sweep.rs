//! End-to-end tests of `epicyclic sweep`: resuming after `--max-runs` and after a real kill,
//! 1 thread against 2, bad input, a directory of another sweep, failed points, Parquet, and the
//! MODEL.md O21 pressure-angle study.

mod common;
use common::{epicyclic, stderr, stdout};
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> tempfile::TempDir {
    common::scratch_dir(&format!("epicyclic-sweep-test-{name}-"))
}

/// Runs a sweep of `params` into `out` with extra arguments; asserts success.
fn sweep(params: &[&str], out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["sweep"];
    for p in params {
        args.extend(["--param", p]);
    }
    let out_text = out.to_str().expect("utf-8 path");
    args.extend(["--out", out_text]);
    args.extend(extra);
    let o = epicyclic(&args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    o
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Data lines (not the header) of a CSV file.
fn data_lines(path: &Path) -> usize {
    std::fs::read_to_string(path).map_or(0, |t| t.lines().count().saturating_sub(1))
}

/// The `K computed now` count of the summary.
fn computed_now(o: &Output) -> usize {
    let text = stdout(o);
    let line = text.lines().find(|l| l.contains("computed now")).unwrap_or_else(|| panic!("{text}"));
    let before = line.split(" computed now").next().unwrap_or_default();
    before.rsplit(' ').next().and_then(|n| n.parse().ok()).unwrap_or_else(|| panic!("{line}"))
}

/// Asserts that the output files of two sweep directories are byte for byte the same.
fn assert_same_files(a: &Path, b: &Path) {
    assert!(read(&a.join("sweep.csv")) == read(&b.join("sweep.csv")), "sweep.csv differs");
    if cfg!(feature = "parquet") {
        assert!(read(&a.join("sweep.parquet")) == read(&b.join("sweep.parquet")), "sweep.parquet differs");
    }
}

/// 4 × 3 points with errors that make the stars differ.
const SMALL: [&str; 2] =
    ["stage1.drive_pressure_angle_deg=20:32:4", "errors.small_star.eccentricity_um=[6,0,0],[12,3,0],[0,6,6]"];

#[test]
fn sweep_stopped_by_max_runs_then_resumed_gives_the_rows_of_an_uninterrupted_run() {
    let tmp = scratch("max-runs");
    let dir = tmp.path();
    let (reference, staged) = (dir.join("reference"), dir.join("staged"));
    sweep(&SMALL, &reference, &[]);
    let first = sweep(&SMALL, &staged, &["--max-runs", "5"]);
    assert_eq!(computed_now(&first), 5);
    assert_eq!(data_lines(&staged.join("sweep.csv")), 5);
    assert!(stdout(&first).contains("run the same command again to resume"), "{}", stdout(&first));
    let second = sweep(&SMALL, &staged, &["--max-runs", "4"]);
    assert_eq!(computed_now(&second), 4);
    assert!(stdout(&second).contains("5 from an earlier run"), "{}", stdout(&second));
    let last = sweep(&SMALL, &staged, &[]);
    // nothing is computed twice: 5 + 4 + 3 = 12 points
    assert_eq!(computed_now(&last), 3);
    assert_same_files(&reference, &staged);
    // a finished sweep run again computes nothing and changes nothing
    let again = sweep(&SMALL, &staged, &[]);
    assert_eq!(computed_now(&again), 0);
    assert_same_files(&reference, &staged);
}

#[test]
fn sweep_killed_part_way_then_resumed_gives_the_rows_of_an_uninterrupted_run() {
    // enough points that the kill lands part-way also in an optimised build
    let count = if cfg!(debug_assertions) { "15" } else { "150" };
    let angle = format!("stage1.drive_pressure_angle_deg=20:34:{count}");
    let params = [angle.as_str(), "errors.small_star.eccentricity_um=[6,0,0],[12,3,0],[0,6,6],[3,3,9]"];
    let total: usize = count.parse::<usize>().expect("count") * 4;
    let tmp = scratch("kill");
    let dir = tmp.path();
    let (reference, killed) = (dir.join("reference"), dir.join("killed"));
    sweep(&params, &reference, &[]);

    let mut args = vec!["sweep", "--threads", "1", "--out", killed.to_str().expect("utf-8")];
    for p in &params {
        args.extend(["--param", p]);
    }
    let mut child = Command::new(env!("CARGO_BIN_EXE_epicyclic"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn");
    let journal = killed.join("sweep.csv");
    let start = Instant::now();
    while data_lines(&journal) < 3 {
        assert!(child.try_wait().expect("wait").is_none(), "the sweep finished before it could be killed");
        assert!(start.elapsed() < Duration::from_secs(120), "no rows after 120 s");
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().expect("kill");
    child.wait().expect("reap");
    let kept = data_lines(&journal);
    assert!(kept >= 3 && kept < total, "{kept} of {total} rows at the kill");

    // a kill in the middle of a write leaves a partial last line: it must be tolerated
    let mut text = read(&journal);
    text.extend_from_slice(b"41,24.0,\"[6,0");
    std::fs::write(&journal, text).expect("append a partial line");

    let resumed = sweep(&params, &killed, &[]);
    assert!(stdout(&resumed).contains(&format!("{kept} from an earlier run")), "{}", stdout(&resumed));
    assert_eq!(computed_now(&resumed), total - kept);
    assert_same_files(&reference, &killed);
}

#[test]
fn one_thread_and_two_threads_give_byte_identical_files() {
    let tmp = scratch("threads");
    let dir = tmp.path();
    let (one, two) = (dir.join("one"), dir.join("two"));
    sweep(&SMALL, &one, &["--threads", "1"]);
    sweep(&SMALL, &two, &["--threads", "2"]);
    assert_same_files(&one, &two);
}

fn assert_bad_input(args: &[&str], needle: &str) {
    let o = epicyclic(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

#[test]
fn unknown_param_path_exits_with_code_2_naming_the_path() {
    let tmp = scratch("bad-path");
    let dir = tmp.path();
    let out = dir.join("out");
    let out = out.to_str().expect("utf-8");
    assert_bad_input(
        &["sweep", "--param", "stage1.pressure_angle=20,30", "--out", out],
        "stage1.pressure_angle",
    );
    assert_bad_input(&["sweep", "--param", "stage9.drive_pressure_angle_deg=20,30", "--out", out], "stage9");
}

#[test]
fn malformed_param_exits_with_code_2_quoting_it() {
    let tmp = scratch("bad-syntax");
    let dir = tmp.path();
    let out = dir.join("out");
    let out = out.to_str().expect("utf-8");
    for param in [
        "stage1.drive_pressure_angle_deg=20:34",
        "stage1.drive_pressure_angle_deg",
        "errors.small_star.eccentricity_um=[6,0,0",
    ] {
        assert_bad_input(&["sweep", "--param", param, "--out", out], param);
    }
    // a range gives floats: an integer field says to use a list
    assert_bad_input(&["sweep", "--param", "teeth.sun=40:44:3", "--out", out], "teeth.sun=40,42,44");
}

#[test]
fn resuming_a_directory_made_by_a_different_sweep_exits_with_code_2() {
    let tmp = scratch("different");
    let dir = tmp.path();
    let out = dir.join("out");
    sweep(&["stage1.drive_pressure_angle_deg=20,30"], &out, &[]);
    let before = read(&out.join("sweep.csv"));
    let out_text = out.to_str().expect("utf-8");
    let param = ["sweep", "--param", "stage1.drive_pressure_angle_deg=20,30", "--out", out_text];
    assert_bad_input(
        &["sweep", "--param", "stage1.drive_pressure_angle_deg=20,34", "--out", out_text],
        "different sweep",
    );
    assert_bad_input(&[&param[..], &["--set", "stars=4"]].concat(), "base model");
    assert_bad_input(&[&param[..], &["--method", "hht"]].concat(), "method");
    assert_bad_input(
        &["sweep", "--param", "stage2.drive_pressure_angle_deg=20,30", "--out", out_text],
        "parameters",
    );
    // the refused runs left the directory alone
    assert!(read(&out.join("sweep.csv")) == before);
    // a directory with a CSV but no definition is not a sweep directory
    let foreign = dir.join("foreign");
    std::fs::create_dir_all(&foreign).expect("dir");
    std::fs::write(foreign.join("sweep.csv"), "a,b\n1,2\n").expect("write");
    let foreign_text = foreign.to_str().expect("utf-8");
    assert_bad_input(&["sweep", "--param", "stars=3", "--out", foreign_text], "sweep.json");
}

#[test]
fn failing_point_records_its_error_and_the_sweep_finishes() {
    let tmp = scratch("failing");
    let dir = tmp.path();
    let out = dir.join("out");
    let o = sweep(&["stage2.drive_pressure_angle_deg=20,50,30"], &out, &[]);
    assert!(stdout(&o).contains("1 failed"), "{}", stdout(&o));
    let text = String::from_utf8(read(&out.join("sweep.csv"))).expect("utf-8");
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().expect("header").clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("{name}"));
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.expect("record")).collect();
    assert_eq!(rows.len(), 3);
    let statuses: Vec<&str> = rows.iter().map(|r| &r[col("status")]).collect();
    assert_eq!(statuses, vec!["ok", "failed", "ok"]);
    assert!(rows[1][col("error")].contains("stage2.drive_pressure_angle_deg"), "{:?}", &rows[1]);
    assert_eq!(&rows[1][col("stage1_lsc")], "");
    assert!(rows[2][col("stage1_lsc")].parse::<f64>().is_ok());
}

#[test]
fn o21_pressure_angle_sweep_gives_the_model_md_lsc_and_a_smooth_decrease() {
    let tmp = scratch("o21");
    let dir = tmp.path();
    let out = dir.join("out");
    let o = sweep(&["stage1.drive_pressure_angle_deg=20:34:8"], &out, &[]);
    let text = String::from_utf8(read(&out.join("sweep.csv"))).expect("utf-8");
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().expect("header").clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("{name}"));
    let (angle, lsc1) = (col("stage1.drive_pressure_angle_deg"), col("stage1_lsc"));
    let points: Vec<(f64, f64)> = reader
        .records()
        .map(|r| {
            let r = r.expect("record");
            (r[angle].parse().expect("angle"), r[lsc1].parse().expect("lsc"))
        })
        .collect();
    assert_eq!(
        points.iter().map(|p| p.0).collect::<Vec<_>>(),
        vec![20.0, 22.0, 24.0, 26.0, 28.0, 30.0, 32.0, 34.0]
    );
    // MODEL.md §11 O21 (SunAnchored), printed to 4 decimals
    for (deg, printed) in [(20.0, "1.3077"), (26.0, "1.2724"), (30.0, "1.2649"), (34.0, "1.2586")] {
        let lsc = points.iter().find(|p| p.0 == deg).map(|p| p.1).expect("point");
        assert_eq!(format!("{lsc:.4}"), printed, "{deg}°");
    }
    // smooth monotonic decrease: every 2° step lowers the LSC, by less than 0.02
    assert!(points.windows(2).all(|w| w[1].1 < w[0].1 && w[0].1 - w[1].1 < 0.02), "{points:?}");
    // the summary table shows the same numbers
    assert!(stdout(&o).contains("1.307679"), "{}", stdout(&o));
    assert!(stdout(&o).contains("sweep.csv"), "{}", stdout(&o));
}

#[cfg(feature = "parquet")]
#[test]
fn parquet_table_holds_exactly_the_csv_rows() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let tmp = scratch("parquet");
    let dir = tmp.path();
    let out = dir.join("out");
    sweep(&["stage2.drive_pressure_angle_deg=20,50", "anchor=SunAnchored,PaperCompat"], &out, &[]);
    let text = String::from_utf8(read(&out.join("sweep.csv"))).expect("utf-8");
    let mut csv_reader = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = csv_reader.headers().expect("header").iter().map(str::to_string).collect();
    let csv_rows: Vec<csv::StringRecord> = csv_reader.records().map(|r| r.expect("record")).collect();
    let file = std::fs::File::open(out.join("sweep.parquet")).expect("parquet file");
    let reader = SerializedFileReader::new(file).expect("parquet reader");
    let metadata = reader.metadata().file_metadata();
    assert_eq!(metadata.num_rows(), 4);
    let kv = metadata.key_value_metadata().expect("key-value metadata");
    assert!(kv.iter().any(|k| k.key == "epicyclic.sweep"));
    let mut n = 0;
    for (row, expected) in reader.get_row_iter(None).expect("rows").zip(&csv_rows) {
        let row = row.expect("row");
        let names: Vec<&String> = row.get_column_iter().map(|(name, _)| name).collect();
        assert_eq!(names, header.iter().collect::<Vec<_>>());
        for ((name, field), cell) in row.get_column_iter().zip(expected.iter()) {
            let as_text = match field {
                Field::Null => String::new(),
                Field::Long(v) => v.to_string(),
                Field::Double(v) => format!("{v:?}"),
                Field::Str(s) => s.clone(),
                other => panic!("{name}: unexpected {other:?}"),
            };
            assert_eq!(as_text, cell, "{name}");
        }
        n += 1;
    }
    assert_eq!(n, csv_rows.len());
}

/// Backlash + ContactLine on both stages, 16 steps per fastest mesh period, window 10…20 ms.
const NONLINEAR_SPEED: [&str; 6] = [
    "stage1.law.kind=\"Backlash\"",
    "stage2.law.kind=\"Backlash\"",
    "stage1.stiffness_model=\"ContactLine\"",
    "stage2.stiffness_model=\"ContactLine\"",
    "simulation.steps_per_mesh_period=16",
    "simulation.window_start_s=0.01",
];

/// A nonlinear speed sweep gives each point its own Δt (T_mesh,fast / 16 at its speed) and so
/// the rows of `simulate` run on each point alone. Both validate the point's model and integrate
/// with the same deterministic HHT-α code, so the stage LSCs agree bitwise (the CSV writes the
/// shortest round-trip form, JSON parses it back exactly). Had the sweep kept the base model's
/// step (the default speed), its rows would differ from the runs at 1000 and 3000 r/min.
#[test]
fn nonlinear_speed_sweep_rows_equal_simulate_runs_of_each_point() {
    let tmp = scratch("speed");
    let out = tmp.path().join("out");
    let mut base: Vec<&str> = NONLINEAR_SPEED.iter().flat_map(|s| ["--set", s]).collect();
    base.extend(["--set", "simulation.window_end_s=0.02", "--method", "hht"]);
    sweep(&["operating.input_speed_rpm=1000.0,3000.0"], &out, &base);
    let text = String::from_utf8(read(&out.join("sweep.csv"))).expect("utf-8");
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().expect("header").clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("{name}"));
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.expect("record")).collect();
    assert_eq!(rows.len(), 2);
    // Δt = 60 / (rpm × 320 × 16) s: 320 stage-2 meshes per ring revolution (teeth 160/40/80/40)
    for (row, (rpm, dt)) in rows.iter().zip([("1000", "1.171875e-5"), ("3000", "3.90625e-6")]) {
        let speed = format!("operating.input_speed_rpm={rpm}");
        let mut args = vec!["simulate", "--format", "json", "--set", &speed];
        args.extend(&base);
        let o = epicyclic(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
        let method = v["method"].as_str().expect("method");
        assert!(method.contains(&format!("Δt = {dt} s")), "{rpm} r/min: {method}");
        for k in 0..2 {
            let single = v["sharing"]["stages"][k]["lsc"].as_f64().expect("lsc");
            let swept: f64 = row[col(&format!("stage{}_lsc", k + 1))].parse().expect("lsc");
            assert_eq!(swept.to_bits(), single.to_bits(), "{rpm} r/min stage {}", k + 1);
        }
    }
    // the two speeds load the stars differently (the points are not one repeated run)
    assert_ne!(rows[0][col("stage1_lsc")], rows[1][col("stage1_lsc")]);
}
