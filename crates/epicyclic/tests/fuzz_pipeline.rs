//! Fuzzing the library front to back on stable Rust: generated inputs (common/fuzz.rs) driven
//! through parse → validate → assemble → static solve, and one input in 25 (one in 250 in the
//! campaign), when accepted and linear, through the exact periodic run. Checked on every input:
//!
//! * no panic (each input runs under `catch_unwind`; a panic fails with the input printed);
//! * every refusal is a typed error whose message names the field (`path = value: expected`), the
//!   override or the file, or the cause (the stiffness diagnosis), with no Rust debug format and
//!   no unrounded number in the value;
//! * what validation accepts, `show-model` resolution writes as TOML that parses back to the same
//!   model, and what the assembly accepts the static solve factorises, with finite results;
//! * periodic runs give finite load-sharing coefficients.
//!
//! `cargo test --release -p epicyclic --test fuzz_pipeline` runs 10⁴ inputs (a few seconds); the
//! campaign of 10⁶ is `cargo test --release -p epicyclic --test fuzz_pipeline -- --ignored
//! --nocapture` (seed and count in FUZZ_SEED / FUZZ_CASES; FUZZ_SKIP=k generates but does not
//! drive the first k inputs, to replay a finding).

#[path = "common/fuzz.rs"]
mod fuzz;

use epicyclic::assembly::assemble;
use epicyclic::model::{preset, ModelError, TrainSpec};
use epicyclic::solve::{SolveError, StaticSolution};
use epicyclic::{Error, PeriodicRun};
use fuzz::{Generator, Input};
use std::panic::{catch_unwind, AssertUnwindSafe};

#[derive(Debug, Default)]
struct Tally {
    parse: usize,
    override_: usize,
    invalid: usize,
    unsolvable: usize,
    statics: usize,
    periodic: usize,
    periodic_refused: usize,
}

/// True when `text` shows a Rust debug format or an unrounded float (12+ decimals in a row).
fn unreadable(text: &str) -> Option<&'static str> {
    if text.contains("Some(") || text.contains("None") {
        return Some("a Rust debug format");
    }
    let mut run = 0;
    let mut after_point = false;
    for c in text.chars() {
        if c == '.' {
            after_point = true;
            run = 0;
        } else if c.is_ascii_digit() && after_point {
            run += 1;
            if run >= 12 {
                return Some("an unrounded number");
            }
        } else {
            after_point = false;
            run = 0;
        }
    }
    None
}

fn check_model_error(e: &ModelError, tally: &mut Tally) -> Result<(), String> {
    let message = e.to_string();
    match e {
        ModelError::Invalid { path, value, expected } => {
            tally.invalid += 1;
            if path.is_empty() || expected.is_empty() || !message.starts_with(path.as_str()) {
                return Err(format!("invalid without a field: {message}"));
            }
            if let Some(what) = unreadable(value).or_else(|| unreadable(expected)) {
                return Err(format!("{what} in: {message}"));
            }
        }
        ModelError::Parse(text) => {
            tally.parse += 1;
            if text.is_empty() {
                return Err("empty parse error".into());
            }
        }
        ModelError::Override { assignment, reason } => {
            tally.override_ += 1;
            if reason.is_empty() || !message.contains(assignment.as_str()) {
                return Err(format!("override error without the assignment: {message}"));
            }
        }
        ModelError::UnknownPreset { .. } => {
            return Err(format!("generator asked for a bad preset: {message}"))
        }
    }
    Ok(())
}

fn spec_of(input: &Input) -> Result<TrainSpec, ModelError> {
    match input {
        Input::Text(t) => TrainSpec::from_toml_str(t),
        Input::Sets { preset: p, sets } => preset(p)?.with_assignments(sets),
    }
}

/// Drives one input through the pipeline; `Err` is a finding.
fn drive(input: &Input, full: bool, tally: &mut Tally) -> Result<(), String> {
    let spec = match spec_of(input) {
        Ok(s) => s,
        Err(e) => return check_model_error(&e, tally),
    };
    let train = match spec.validate() {
        Ok(t) => t,
        Err(e) => return check_model_error(&e, tally),
    };
    // show-model: the resolved model parses back to the same validated train
    let resolved = spec.resolved().map_err(|e| format!("resolved() refused a valid model: {e}"))?;
    let text = resolved.to_toml_string().map_err(|e| format!("cannot write the model: {e}"))?;
    let back =
        TrainSpec::from_toml_str(&text).map_err(|e| format!("show-model output does not parse: {e}"))?;
    if back.validate().as_ref() != Ok(&train) {
        return Err("show-model output validates to a different model".into());
    }
    let system = match assemble(&train) {
        Ok(s) => s,
        Err(e) => {
            tally.unsolvable += 1;
            let m = e.to_string();
            return if m.contains("stiffness matrix") { Ok(()) } else { Err(format!("assembly: {m}")) };
        }
    };
    let statics = match StaticSolution::solve(&system) {
        Ok(s) => s,
        // the output guard: finite inputs whose product overflows are refused, the force named
        Err(SolveError::NonFinite(what)) if what.contains("mesh force") => {
            tally.unsolvable += 1;
            return Ok(());
        }
        Err(e) => return Err(format!("assembly accepted K but: {e}")),
    };
    if let Some(i) = statics.mesh_forces_n.iter().position(|f| !f.is_finite()) {
        return Err(format!("static mesh force {i} is not finite"));
    }
    tally.statics += 1;
    if full && system.meshes.iter().all(|m| m.is_linear_time_invariant()) && system.dof_count() <= 64 {
        match PeriodicRun::new(&spec) {
            Ok(run) => {
                tally.periodic += 1;
                if let Some(s) = run.sharing.stages.iter().find(|s| !s.lsc.is_finite()) {
                    return Err(format!("{}: LSC {} is not finite", s.name, s.lsc));
                }
            }
            // the output guard: a non-finite force is refused with the quantity named
            Err(Error::Solve(_) | Error::Analysis(_) | Error::NonFinite(_)) => tally.periodic_refused += 1,
            Err(e) => return Err(format!("periodic run after a good assembly: {e}")),
        }
    }
    Ok(())
}

/// Runs `count` generated inputs from `seed`, one in `full_every` of the accepted linear ones also
/// through the periodic run; returns the tally, panicking with every finding. With `progress`,
/// prints the count and tally every 50 000 inputs.
fn campaign(seed: u64, count: usize, full_every: usize, progress: bool) -> Tally {
    let start = std::time::Instant::now();
    let mut generator = Generator::new(seed);
    let mut tally = Tally::default();
    let mut findings = Vec::new();
    let mut reported = 0;
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let skip = env_or("FUZZ_SKIP", 0) as usize;
    for k in 0..count {
        let input = generator.next_input();
        if k < skip {
            continue;
        }
        let full = k % full_every == 0;
        if progress && k % 50_000 == 0 && k > 0 {
            eprintln!(
                "{k} inputs, {:.0} s, {} findings: {tally:?}",
                start.elapsed().as_secs_f64(),
                findings.len()
            );
        }
        let result = catch_unwind(AssertUnwindSafe(|| drive(&input, full, &mut tally)));
        match result {
            Ok(Ok(())) => {}
            Ok(Err(finding)) => findings.push(format!("input {k}, {input:?}: {finding}")),
            Err(p) => {
                let what = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
                findings.push(format!("input {k}, {input:?}: PANIC {}", what.unwrap_or_default()));
            }
        }
        if progress && findings.len() > reported {
            eprintln!("finding: {}", findings[reported..].join("\n"));
            reported = findings.len();
        }
        if findings.len() >= 20 {
            break;
        }
    }
    std::panic::set_hook(hook);
    assert!(findings.is_empty(), "{} findings:\n{}", findings.len(), findings.join("\n"));
    tally
}

fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

#[test]
fn ten_thousand_generated_inputs_never_panic_and_every_refusal_names_its_cause() {
    let t = campaign(env_or("FUZZ_SEED", 12), 10_000, 25, false);
    eprintln!("{t:?}");
    // the generator reaches every stage of the pipeline, so the properties are exercised
    assert!(t.parse > 100 && t.override_ > 100 && t.invalid > 100, "{t:?}");
    assert!(t.unsolvable > 10 && t.statics > 100 && t.periodic > 10, "{t:?}");
}

#[test]
#[ignore = "campaign of 10⁶ inputs (minutes): cargo test --release -p epicyclic --test fuzz_pipeline -- --ignored --nocapture"]
fn campaign_of_a_million_inputs() {
    let count = env_or("FUZZ_CASES", 1_000_000) as usize;
    let start = std::time::Instant::now();
    let t = campaign(env_or("FUZZ_SEED", 2026), count, 250, true);
    eprintln!("{count} inputs in {:.1} s: {t:?}", start.elapsed().as_secs_f64());
}

// Every input the fuzzer ever flagged, kept as a regression: a 1e300 rim (or dedendum) made the
// ring's mass infinite, which validation accepted and show-model could not write back; a 1e300 µm
// base-pitch error on a 2e22 N/m mesh gave an infinite static force without an error.
#[test]
fn inputs_the_fuzzer_found_stay_fixed() {
    let found: [&[&str]; 3] = [
        &["material.rim_thickness_modules=1e300"],
        &["errors.sun.base_pitch_um=1e300", "stage1.mesh_stiffness_n_per_m=2e22"],
        &["errors.sun.runout_phase_rad=-5e-1", "tooth.dedendum_coeff=1e300", "errors.sun.base_pitch_um=6e12"],
    ];
    for sets in found {
        for p in ["paper", "symmetric20", "adams-paper", "adams-verification", "paper-compat"] {
            let input = Input::Sets { preset: p, sets: sets.iter().map(|s| s.to_string()).collect() };
            let mut tally = Tally::default();
            assert_eq!(drive(&input, true, &mut tally), Ok(()), "{input:?}");
            assert_eq!(tally.invalid + tally.unsolvable, 1, "{input:?}: {tally:?}");
        }
    }
    let spec = preset("paper").and_then(|s| s.with_assignments(&["material.rim_thickness_modules=1e300"]));
    let message = spec.and_then(|s| s.validate()).expect_err("refused").to_string();
    assert!(message.starts_with("bodies.ring.mass_kg = inf kg"), "{message}");
}
