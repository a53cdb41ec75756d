//! Fuzzing every subcommand of the binary with generated models and `--set` lists (the library's
//! generator, crates/epicyclic/tests/common/fuzz.rs). Each process must end with exit code 0, 1
//! or 2 (never a panic, 101, or a signal) within a time limit; exit 2 must carry an `error:`
//! message, and no message may show a panic. Short windows keep every command cheap.

mod common;
#[path = "../../epicyclic/tests/common/fuzz.rs"]
mod fuzz;

use common::scratch_dir;
use fuzz::{Generator, Input};
use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A subcommand with the arguments that keep it short; the model arguments follow.
fn command(k: usize, out: &std::path::Path) -> Vec<String> {
    let out = out.to_str().expect("utf-8 path").to_string();
    let args: &[&str] = match k % 7 {
        0 => &["run"],
        1 => &["simulate", "--t-end", "0.002", "--window", "0:0.002"],
        2 => &[
            "sweep",
            "--param",
            "stage1.mesh_damping_ns_per_m=0,500",
            "--threads",
            "1",
            "--progress",
            "never",
            "--out",
        ],
        3 => &["modes"],
        4 => &["export-system", "--out"],
        5 => &["show-model"],
        _ => &["verify"],
    };
    let mut v: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    match k % 7 {
        2 => v.push(out.clone()),
        4 => v.push(format!("{out}/system.json")),
        _ => {}
    }
    v
}

/// Runs the binary with a time limit; returns (exit code, stderr) or a finding.
fn run_limited(args: &[String], limit: Duration) -> Result<(Option<i32>, String), String> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_epicyclic"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())?;
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().map_err(|e| e.to_string())? {
            let mut err = String::new();
            if let Some(mut s) = child.stderr.take() {
                let _ = s.read_to_string(&mut err);
            }
            return Ok((status.code(), err));
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("still running after {limit:?}"));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn check(args: &[String]) -> Result<Option<i32>, String> {
    let (code, err) = run_limited(args, Duration::from_secs(60))?;
    if code == Some(1) {
        eprintln!("exit 1: {args:?}: {err}");
    }
    if err.contains("panicked") {
        return Err(format!("panic: {err}"));
    }
    match code {
        Some(0) | Some(1) => Ok(code),
        Some(2) if err.starts_with("error: ") && err.len() > 10 => Ok(code),
        other => Err(format!("exit {other:?}: {err}")),
    }
}

// 140 generated inputs, 20 per subcommand (run, simulate, sweep, modes, export-system,
// show-model, verify); verify only on steady presets, which it compares quasi-statically.
#[test]
fn every_subcommand_survives_generated_inputs() {
    let dir = scratch_dir("epicyclic-fuzz-cli-");
    let mut generator = Generator::new(7);
    let mut findings = Vec::new();
    let mut codes = [0usize; 3];
    for k in 0..140 {
        let out = dir.path().join(k.to_string());
        let mut args = command(k, &out);
        let input = generator.next_input();
        match &input {
            Input::Text(text) => {
                let path = dir.path().join(format!("{k}.toml"));
                std::fs::write(&path, text).expect("write");
                args.push(path.to_str().expect("path").to_string());
            }
            Input::Sets { preset, sets } => {
                let steady = matches!(*preset, "paper" | "symmetric20" | "paper-compat");
                let preset = if k % 7 == 6 && !steady { "paper" } else { preset };
                args.extend(["--preset".to_string(), preset.to_string()]);
                for s in sets {
                    args.extend(["--set".to_string(), s.clone()]);
                }
            }
        }
        // a process argument cannot hold a NUL byte
        let args: Vec<String> = args.into_iter().map(|a| a.replace('\0', "")).collect();
        match check(&args) {
            Ok(code) => codes[code.unwrap_or(1) as usize] += 1,
            Err(f) => findings.push(format!("{args:?}: {f}")),
        }
    }
    eprintln!("exit codes 0/1/2: {codes:?}");
    assert!(findings.is_empty(), "{}", findings.join("\n"));
    assert!(codes[0] > 5 && codes[2] > 50, "{codes:?}");
}

// What the CLI fuzzing flagged: `run` on a nonlinear model is a request the model cannot meet
// (exit 2, naming `simulate`), and export-system creates the directory of its output file.
#[test]
fn cli_inputs_the_fuzzer_found_stay_fixed() {
    let o = common::epicyclic(&["run", "--preset", "adams-paper"]);
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    assert!(common::stderr(&o).contains("simulate"));
    let dir = scratch_dir("epicyclic-fuzz-export-");
    let path = dir.path().join("new").join("system.json");
    let o = common::epicyclic(&["export-system", "--out", path.to_str().expect("path")]);
    assert!(o.status.success() && path.is_file(), "{}", common::stderr(&o));
}
