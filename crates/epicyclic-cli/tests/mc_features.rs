//! `epicyclic mc` and `mc-design` features through the binary: the two-pass summary beyond the
//! memory budget, `mc missing` for both study layouts, the stiffness warning, the Sobol errors
//! and the design criterion / exchange flags (MONTECARLO.md §3.3, §3.4, §4, §5.2, §6).

mod common;
use common::{epicyclic, scratch_dir, stderr, stdout};
use std::path::Path;

fn class5() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/tolerances-class5.toml").display().to_string()
}

fn mc(extra: &[&str]) -> std::process::Output {
    let tol = class5();
    let mut args =
        vec!["mc", "--tolerances", &tol, "--samples", "9000", "--chunk-size", "2000", "--format", "json"];
    args.extend_from_slice(extra);
    let o = epicyclic(&args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    o
}

/// Beyond `--memory-budget-mb` the summary comes from two passes over the chunks (read back from
/// --out, or recomputed without it): stdout, summary.json and report.md are byte-identical to
/// the in-memory route's.
#[test]
fn a_tiny_memory_budget_gives_the_same_summary() {
    let dir = scratch_dir("epicyclic-mcfeat-budget-");
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let whole = mc(&["--out", a.to_str().expect("path"), "--records", "csv"]);
    let passes = mc(&["--out", b.to_str().expect("path"), "--records", "csv", "--memory-budget-mb", "0.01"]);
    assert_eq!(stdout(&whole), stdout(&passes));
    for f in ["summary.json", "report.md"] {
        assert_eq!(std::fs::read(a.join(f)).expect("a"), std::fs::read(b.join(f)).expect("b"), "{f}");
    }
    let recomputed = mc(&["--memory-budget-mb", "0"]);
    assert_eq!(stdout(&whole), stdout(&recomputed));
    let o = epicyclic(&["mc", "--tolerances", &class5(), "--memory-budget-mb=-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--memory-budget-mb -1"), "{}", stderr(&o));
}

fn missing(dir: &Path, format: &str) -> std::process::Output {
    epicyclic(&["mc", "missing", dir.to_str().expect("path"), "--format", format])
}

/// `mc missing` on an `mc --out` directory: 9000 samples in chunks of 2000 are chunks 0–4; with
/// chunks 1 and 3 deleted the Slurm list is `1,3`; a manifest raised to 14000 samples (an
/// interrupted extension) makes chunk 4 (1000 of 2000 rows) incomplete and adds 5 and 6.
#[test]
fn missing_chunks_of_an_mc_out_directory() {
    let dir = scratch_dir("epicyclic-mcfeat-missing-");
    let out = dir.path().join("study");
    mc(&["--out", out.to_str().expect("path"), "--records", "csv"]);
    let o = missing(&out, "slurm-array");
    assert_eq!(stdout(&o), "\n", "{}", stderr(&o));
    assert!(stdout(&missing(&out, "text")).contains("all 5 chunks present"));
    for c in [1, 3] {
        std::fs::remove_file(out.join(format!("chunks/chunk-{c:06}.csv"))).expect("remove");
    }
    assert_eq!(stdout(&missing(&out, "slurm-array")), "1,3\n");
    let v: serde_json::Value = serde_json::from_str(&stdout(&missing(&out, "json"))).expect("json");
    assert_eq!((v["chunks"].as_u64(), v["missing"].as_array().map(Vec::len)), (Some(5), Some(2)));
    let manifest = out.join("manifest.json");
    let text = std::fs::read_to_string(&manifest).expect("manifest");
    std::fs::write(&manifest, text.replace("\"samples\": 9000", "\"samples\": 14000")).expect("write");
    assert_eq!(stdout(&missing(&out, "slurm-array")), "1,3-6\n");
}

/// A Dask grid (`study.json` of `epicyclic.distributed`): 3 points × ⌈10/4⌉ = 3 chunks, id
/// p·3 + c; with every file present but point 1 chunk 2 and point 2 chunks 0–1, the ids are
/// 5,6-7 → `5-7`. A sweep directory (`point=all`) counts ⌈points/chunk⌉ chunks.
#[test]
fn missing_chunks_of_a_dask_grid_and_a_sweep() {
    let dir = scratch_dir("epicyclic-mcfeat-grid-");
    let root = dir.path();
    let definition = serde_json::json!({
        "kind": "monte_carlo_grid", "samples": 10, "seed": 1, "chunk": 4,
        "points": [{"tolerances.gears.sun": 4}, {"tolerances.gears.sun": 5}, {"tolerances.gears.sun": 6}],
        "layout": "point=P/chunk=C.parquet",
    });
    std::fs::write(root.join("study.json"), definition.to_string()).expect("write");
    for (p, c) in [(0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (2, 2)] {
        let d = root.join(format!("point={p}"));
        std::fs::create_dir_all(&d).expect("dir");
        std::fs::write(d.join(format!("chunk={c:05}.parquet")), b"x").expect("file");
    }
    assert_eq!(stdout(&missing(root, "slurm-array")), "5-7\n");
    let sweep = dir.path().join("sweep");
    std::fs::create_dir_all(sweep.join("point=all")).expect("dir");
    std::fs::write(sweep.join("study.json"), r#"{"kind": "sweep", "points": 25, "chunk": 10}"#)
        .expect("write");
    std::fs::write(sweep.join("point=all/chunk=00001.parquet"), b"x").expect("file");
    assert_eq!(stdout(&missing(&sweep, "slurm-array")), "0,2\n");
}

/// A directory that is not a study, or a study.json without its fields: exit 2 naming the cause.
#[test]
fn missing_refuses_what_is_not_a_study() {
    let dir = scratch_dir("epicyclic-mcfeat-notstudy-");
    let o = missing(dir.path(), "text");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a study directory"), "{}", stderr(&o));
    std::fs::write(dir.path().join("study.json"), r#"{"kind": "monte_carlo_grid", "chunk": 4}"#)
        .expect("write");
    let o = missing(dir.path(), "text");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("field `samples`"), "{}", stderr(&o));
    let o = missing(&dir.path().join("absent"), "text");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no such directory"), "{}", stderr(&o));
}

/// The paper's stiffness is warned about on stderr and in the JSON `warnings` of `run` (stdout
/// still prints 1.264924) and of `mc` (and in report.md); the realistic preset is not.
#[test]
fn stiffness_warning_in_run_and_mc() {
    let o = epicyclic(&["run"]);
    assert!(stdout(&o).contains("1.264924"), "{}", stdout(&o));
    assert!(
        stderr(&o).contains("warning: stage1.mesh_stiffness_n_per_m = 2e10 N/m is 10.7×"),
        "{}",
        stderr(&o)
    );
    let o = epicyclic(&["run", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    let warnings = v["warnings"].as_array().expect("warnings");
    assert_eq!(
        warnings.iter().filter(|w| w.as_str().is_some_and(|w| w.contains("ISO 6336 estimate"))).count(),
        2
    );
    let dir = scratch_dir("epicyclic-mcfeat-warn-");
    let o = mc(&["--out", dir.path().to_str().expect("path"), "--records", "csv"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    assert_eq!(v["warnings"].as_array().map(Vec::len), Some(2));
    let report = std::fs::read_to_string(dir.path().join("report.md")).expect("report");
    assert!(report.contains("## Warnings") && report.contains("--preset realistic"), "{report}");
    let o = mc(&["--preset", "realistic"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    assert_eq!(v["warnings"].as_array().map(Vec::len), Some(0));
}

/// `--sobol` reports each index with its bootstrap standard error and interval, and Σ S_1, Σ S_T.
#[test]
fn sobol_indices_carry_their_errors() {
    let o = mc(&["--sobol", "1500"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    let idx = v["sobol_stage1"].as_array().expect("sobol");
    for i in idx {
        let se = i["total_se"].as_f64().expect("total_se");
        let ci = i["total_ci"].as_array().expect("total_ci");
        assert!(se > 0.0 && ci.len() == 2 && i["first_order_se"].as_f64().is_some(), "{i}");
    }
    assert_eq!(v["sobol_stage1_sums"].as_array().map(Vec::len), Some(2));
}

/// `mc-design --criterion cvar --exchange` keeps every existing output key and adds the new ones;
/// the design meets the target in CVaR on the CRN samples.
#[test]
fn design_with_cvar_and_exchange() {
    let tol = class5();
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
        "3000",
        "--validation-samples",
        "3000",
        "--criterion",
        "cvar",
        "--exchange",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    for key in ["floor", "feasible", "common_table", "common", "design", "marginal", "validation", "trials"] {
        assert!(v.get(key).is_some(), "{key}");
    }
    for key in ["greedy", "exchanges", "cost", "monotonicity", "non_gear_shares_floor", "validation_cvar"] {
        assert!(v.get(key).is_some(), "{key}");
    }
    assert_eq!(v["request"]["criterion"], "cvar");
    assert!(v["design"]["cvar"].as_f64().expect("cvar") <= 1.10);
    assert_eq!(v["design"]["value"], v["design"]["cvar"]);
}
