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

/// True when stderr is validation warnings (`warning: ` lines, each possibly continued) followed
/// by an `error: ` message with some text: the model's warnings are printed before it fails.
fn names_an_error(err: &str) -> bool {
    let mut lines = err.lines().skip_while(|l| !l.starts_with("error: "));
    let first = lines.next().unwrap_or("");
    first.len() > 10
        && err.lines().take_while(|l| !l.starts_with("error: ")).all(|l| l.starts_with("warning: "))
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
        Some(2) if names_an_error(&err) => Ok(code),
        other => Err(format!("exit {other:?}: {err}")),
    }
}

/// The newer subcommands, kept short: `mc` on the class-5 tolerance file with 20 samples, and
/// `stiffness` of the model's meshes.
fn newer_command(k: usize) -> Vec<String> {
    let tolerances = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/tolerances-class5.toml");
    let args: &[&str] = match k % 2 {
        0 => &["mc", "--tolerances", tolerances, "--samples", "20", "--threads", "1"],
        _ => &["stiffness"],
    };
    args.iter().map(|s| s.to_string()).collect()
}

/// Appends the model arguments of `input` to `args` (a model file written in `dir`, or a preset
/// and its `--set` list); `verify` gets a steady star preset, which it compares quasi-statically.
fn push_model(dir: &std::path::Path, k: usize, verify: bool, input: &Input, args: &mut Vec<String>) {
    let (text, preset, sets) = match input {
        Input::Text(t) | Input::TopologyText(t) => (Some(t), None, &[][..]),
        Input::Sets { preset, sets } | Input::TopologySets { preset, sets } => {
            (None, Some(*preset), &sets[..])
        }
    };
    if let Some(text) = text {
        let path = dir.join(format!("{k}.toml"));
        std::fs::write(&path, text).expect("write");
        args.push(path.to_str().expect("path").to_string());
    }
    if let Some(preset) = preset {
        let steady = matches!(preset, "paper" | "symmetric20" | "paper-compat");
        let preset = if verify && !steady && matches!(input, Input::Sets { .. }) { "paper" } else { preset };
        args.extend(["--preset".to_string(), preset.to_string()]);
    }
    for s in sets {
        args.extend(["--set".to_string(), s.clone()]);
    }
}

/// Runs `cases` generated inputs from `seed` through the subcommands; with `newer`, one in nine
/// is `mc` or `stiffness` and one in four a planetary model (topology form) for any subcommand
/// (run and modes solve it; the others must refuse it with exit 2). Returns the exit-code counts
/// 0/1/2, panicking with every finding.
fn cli_fuzz(seed: u64, cases: usize, newer: bool) -> [usize; 3] {
    let dir = scratch_dir("epicyclic-fuzz-cli-");
    let mut generator = Generator::new(seed);
    let mut planetary = Generator::planetary(seed);
    let mut findings = Vec::new();
    let mut codes = [0usize; 3];
    for k in 0..cases {
        let out = dir.path().join(k.to_string());
        let (mut args, verify) = match newer && k % 9 >= 7 {
            true => (newer_command(k), false),
            false => (command(k, &out), k % 7 == 6),
        };
        let input = if newer && k % 4 == 3 { planetary.next_input() } else { generator.next_input() };
        push_model(dir.path(), k, verify, &input, &mut args);
        // a process argument cannot hold a NUL byte
        let args: Vec<String> = args.into_iter().map(|a| a.replace('\0', "")).collect();
        match check(&args) {
            Ok(code) => codes[code.unwrap_or(1) as usize] += 1,
            Err(f) => findings.push(format!("{args:?}: {f}")),
        }
        if newer && k % 500 == 499 {
            eprintln!("{} inputs, exit codes 0/1/2: {codes:?}, {} findings", k + 1, findings.len());
        }
    }
    assert!(findings.is_empty(), "{}", findings.join("\n"));
    codes
}

// 140 generated inputs, 20 per subcommand (run, simulate, sweep, modes, export-system,
// show-model, verify); verify only on steady presets, which it compares quasi-statically.
#[test]
fn every_subcommand_survives_generated_inputs() {
    let codes = cli_fuzz(7, 140, false);
    eprintln!("exit codes 0/1/2: {codes:?}");
    assert!(codes[0] > 5 && codes[2] > 50, "{codes:?}");
}

/// The CLI share of the fuzz campaign (bench/fuzz_campaign.sh): FUZZ_CASES inputs (2 000 by
/// default) from FUZZ_SEED over every subcommand, `mc` and `stiffness` included, one in four a
/// planetary model (`--preset lin-parker-1999` / `demo-30-30-90` or a `[[member]]` file).
#[test]
#[ignore = "CLI fuzz campaign (minutes): FUZZ_CASES=2000 cargo test --release -p epicyclic-cli --test fuzz_cli cli_campaign -- --ignored --nocapture"]
fn cli_campaign() {
    let env =
        |name: &str, default: u64| std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default);
    let cases = env("FUZZ_CASES", 2000) as usize;
    let start = Instant::now();
    let codes = cli_fuzz(env("FUZZ_SEED", 2026), cases, true);
    eprintln!("{cases} CLI inputs in {:.1} s, exit codes 0/1/2: {codes:?}", start.elapsed().as_secs_f64());
    assert!(codes[0] > cases / 50 && codes[2] > cases / 3, "{codes:?}");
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
