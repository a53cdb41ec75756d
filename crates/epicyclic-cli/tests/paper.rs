//! `epicyclic paper`: the committed reproduction report is what the code produces now, and the
//! pressure-angle study reproduces O21 of MODEL.md §11.

use std::process::Command;

fn run_paper(dir: &std::path::Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_epicyclic"))
        .args(["paper", "--out", dir.to_str().expect("utf-8 path")])
        .output()
        .expect("the binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn committed_reproduction_report_matches_the_code_and_o21_holds() {
    let tmp = tempfile::Builder::new().prefix("epicyclic-paper-").tempdir().expect("a temp dir");
    let dir = tmp.path();
    run_paper(dir);
    let fresh = std::fs::read_to_string(dir.join("REPORT.md")).expect("REPORT.md written");
    let committed_path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/reproduction.md");
    let committed = std::fs::read_to_string(committed_path).expect("docs/reproduction.md exists");
    assert!(
        fresh == committed,
        "docs/reproduction.md is stale: regenerate it with `epicyclic paper --out DIR` and copy DIR/REPORT.md"
    );
    // O21 (SunAnchored, stage 1 drive angle): 1.3077 (20°), 1.2724 (26°), 1.2649 (30°), 1.2586 (34°),
    // printed to four decimals, so ±5e-5
    let csv = std::fs::read_to_string(dir.join("data/table3_pressure_angle_stage1.csv")).expect("data");
    let rows: Vec<Vec<String>> =
        csv.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect();
    for (angle, expected) in [(20.0, 1.3077), (26.0, 1.2724), (30.0, 1.2649), (34.0, 1.2586)] {
        let row = rows
            .iter()
            .find(|r| r[1] == "SunAnchored" && r[2].parse::<f64>().ok() == Some(angle))
            .expect("row of that angle");
        let lsc: f64 = row[3].parse().expect("number");
        assert!((lsc - expected).abs() < 5e-5, "{angle}°: {lsc} vs {expected}");
    }
    // every plot of the report exists as PNG and SVG
    for entry in std::fs::read_dir(dir.join("plots")).expect("plots") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "png") {
            assert!(path.with_extension("svg").exists(), "{}", path.display());
        }
    }
}
