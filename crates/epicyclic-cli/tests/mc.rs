//! End to end: `epicyclic mc` and `epicyclic mc-design` through the binary (MONTECARLO.md §5.3,
//! §8): the documented command, resume after SIGKILL, extension n → 2n, manifest mismatch.

mod common;
use common::{epicyclic, stderr, stdout};
use std::path::{Path, PathBuf};
use std::process::Command;

fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name).display().to_string()
}

/// A self-removing scratch directory (gone when the guard drops, also when a test fails) and
/// the path of an `--out` directory inside it, not yet created.
fn tmp(name: &str) -> (tempfile::TempDir, PathBuf) {
    let guard = common::scratch_dir("epicyclic-mc-");
    let d = guard.path().join(name);
    (guard, d)
}

/// Every file under `dir` (relative path, bytes), sorted.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("readable").flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).expect("inside").display().to_string();
                out.push((rel, std::fs::read(&p).expect("readable")));
            }
        }
    }
    out.sort();
    out
}

/// The command works as written and prints per stage mean, std, p50, p95, p99; with the
/// MC4 setting they are the spec's values (6 decimals, same RNG layout).
#[test]
fn documented_command_prints_the_stage_statistics() {
    let tol = example("tolerances-fixed-6um.toml");
    let o =
        epicyclic(&["mc", "--tolerances", &tol, "--samples", "100000", "--seed", "2026", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let st = &v["stages"][0];
    for (key, e) in
        [("mean", 1.274625), ("std", 0.067478), ("p50", 1.273964), ("p95", 1.387785), ("p99", 1.436546)]
    {
        let x = st[key].as_f64().expect(key);
        assert!((x - e).abs() < 5e-7, "{key}: {x} against {e}");
    }
    assert_eq!(v["stages"].as_array().map(Vec::len), Some(2));
}

/// `--set` acts on the model as for `run`: four stars give four per-star columns.
#[test]
fn set_changes_the_model() {
    let tol = example("tolerances-class5.toml");
    let o =
        epicyclic(&["mc", "--tolerances", &tol, "--samples", "2000", "--set", "stars=4", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["stars"], 4);
    assert_eq!(v["stages"][0]["star_means"].as_array().map(Vec::len), Some(4));
}

/// SIGKILL in the middle of a run, then the same command again: every file of the output
/// directory (manifest, chunks, summary.json, report.md) is byte-identical to an uninterrupted run.
#[test]
fn killed_and_resumed_run_is_byte_identical() {
    let tol = example("tolerances-class5.toml");
    let ((_ga, a), (_gb, b)) = (tmp("killed"), tmp("whole"));
    let args = |d: &Path| {
        vec![
            "mc".to_string(),
            "--tolerances".into(),
            tol.clone(),
            "--samples".into(),
            "120000".into(),
            "--chunk-size".into(),
            "2048".into(),
            "--threads".into(),
            "2".into(),
            "--out".into(),
            d.display().to_string(),
        ]
    };
    let mut child = Command::new(env!("CARGO_BIN_EXE_epicyclic"))
        .args(args(&a))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("starts");
    let chunks = a.join("chunks");
    let start = std::time::Instant::now();
    while start.elapsed().as_secs() < 60 {
        let n = std::fs::read_dir(&chunks).map(|d| d.count()).unwrap_or(0);
        if n >= 3 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().expect("SIGKILL");
    let _ = child.wait();
    let partial = std::fs::read_dir(&chunks).map(|d| d.count()).unwrap_or(0);
    assert!(partial < 59, "the run was not interrupted ({partial} chunk files)");
    let argv: Vec<String> = args(&a);
    let o = epicyclic(&argv.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    let argv: Vec<String> = args(&b);
    let o = epicyclic(&argv.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    let (fa, fb) = (files(&a), files(&b));
    assert_eq!(fa.len(), fb.len());
    for ((na, ba), (nb, bb)) in fa.iter().zip(&fb) {
        assert_eq!(na, nb);
        assert!(ba == bb, "{na} differs after resume");
    }
    let _ = (std::fs::remove_dir_all(&a), std::fs::remove_dir_all(&b));
}

/// Extending n → 2n keeps every complete chunk byte-for-byte, and a changed seed is refused with
/// exit code 2 naming the field.
#[test]
fn extension_keeps_chunks_and_a_changed_seed_is_refused() {
    let tol = example("tolerances-class5.toml");
    let (_guard, d) = tmp("extend");
    let dir = d.display().to_string();
    let run = |n: &str, seed: &str| {
        epicyclic(&[
            "mc",
            "--tolerances",
            &tol,
            "--samples",
            n,
            "--seed",
            seed,
            "--records",
            "csv",
            "--out",
            &dir,
        ])
    };
    assert!(run("10000", "1").status.success());
    let first = std::fs::read(d.join("chunks/chunk-000001.csv")).expect("chunk 1");
    assert!(run("20000", "1").status.success());
    assert_eq!(std::fs::read(d.join("chunks/chunk-000001.csv")).expect("chunk 1"), first);
    let rows = std::fs::read_to_string(d.join("chunks/chunk-000002.csv")).expect("chunk 2").lines().count();
    assert_eq!(rows, 4097, "the partial chunk was recomputed in full");
    let o = run("20000", "2");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("`seed`"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

/// A nonlinear model is bad input: exit 2 and the message names the field.
#[test]
fn nonlinear_model_is_refused() {
    let tol = example("tolerances-class5.toml");
    let o = epicyclic(&[
        "mc",
        "--tolerances",
        &tol,
        "--samples",
        "10",
        "--set",
        "stage1.law={kind=\"ContactLoss\"}",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("stage1.law"), "{}", stderr(&o));
}

/// `mc-design` finds a design for the ISO-stiffness example of §4.3 that meets its target on the
/// CRN samples, and validates it on an independent stream.
#[test]
fn design_meets_the_target() {
    let tol = example("tolerances-class5.toml");
    let o = epicyclic(&[
        "mc-design",
        "--tolerances",
        &tol,
        "--set",
        "stage1.mesh_stiffness_n_per_m=1.45e9",
        "--set",
        "stage2.mesh_stiffness_n_per_m=1.45e9",
        "--target",
        "1.10",
        "--samples",
        "4000",
        "--validation-samples",
        "8000",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["feasible"], true);
    let q = v["design"]["quantile"].as_f64().expect("quantile");
    assert!(q <= 1.10, "{q}");
    let classes: Vec<u64> =
        v["design"]["classes"].as_array().expect("classes").iter().filter_map(|c| c.as_u64()).collect();
    let common = v["common"]["classes"][0].as_u64().expect("common");
    assert!(classes.iter().all(|&c| c >= common), "greedy never tightens: {classes:?} from {common}");
}
