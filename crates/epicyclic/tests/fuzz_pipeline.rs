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

use epicyclic::assembly::{assemble, assemble_topology};
use epicyclic::modal::{train_modes, ModalAnalysis, ModalError};
use epicyclic::model::{preset, topology_preset, ModelError, TopologySpec, TrainSpec};
use epicyclic::solve::{SolveError, StaticSolution};
use epicyclic::{Error, PeriodicRun, PlanetaryRun, RunOptions};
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
    planetary_valid: usize,
    planetary_runs: usize,
    planetary_refused: usize,
    modal_refused: usize,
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
        _ => unreachable!("a planetary input goes to drive_topology"),
    }
}

fn topology_spec_of(input: &Input) -> Result<TopologySpec, ModelError> {
    match input {
        Input::TopologyText(t) => TopologySpec::from_toml_str(t),
        Input::TopologySets { preset: p, sets } => {
            topology_preset(p).expect("a planetary preset")?.with_assignments(sets)
        }
        _ => unreachable!("a star-train input goes to drive"),
    }
}

/// Drives one planetary (topology form) input through parse → validate → model file round trip
/// → assembly (finite matrices) and, when `full`, the exact periodic run (finite LSCs) and the
/// gyroscopic modes (finite frequencies); `Err` is a finding.
fn drive_topology(input: &Input, full: bool, tally: &mut Tally) -> Result<(), String> {
    let spec = match topology_spec_of(input) {
        Ok(s) => s,
        Err(e) => return check_model_error(&e, tally),
    };
    let topo = match spec.validate() {
        Ok(t) => t,
        Err(e) => return check_model_error(&e, tally),
    };
    tally.planetary_valid += 1;
    let text = spec.to_toml_string().map_err(|e| format!("cannot write the planetary model: {e}"))?;
    let back = TopologySpec::from_toml_str(&text)
        .map_err(|e| format!("written planetary model does not parse: {e}"))?;
    if back.validate().as_ref() != Ok(&topo) {
        return Err("written planetary model validates to a different model".into());
    }
    let system = assemble_topology(&topo);
    let k = system.stiffness_at_rest();
    let n = system.dof_count();
    if let Some(i) = (0..n * n).find(|&i| !k.get(i % n, i / n).is_finite()) {
        return Err(format!("K[{}, {}] is not finite", i % n, i / n));
    }
    if !full {
        return Ok(());
    }
    match PlanetaryRun::of(topo, RunOptions::default()) {
        Ok(run) => {
            tally.planetary_runs += 1;
            if let Some(s) = run.steady.sharing.stages.iter().find(|s| !s.lsc.is_finite()) {
                return Err(format!("{}: LSC {} is not finite", s.name, s.lsc));
            }
        }
        Err(Error::Assembly(e)) if !e.to_string().is_empty() => tally.planetary_refused += 1,
        Err(Error::Solve(_) | Error::Analysis(_) | Error::NonFinite(_)) => tally.planetary_refused += 1,
        Err(e) => return Err(format!("planetary run after validation: {e}")),
    }
    match train_modes(&system) {
        Ok(m) if m.modes.iter().any(|m| !m.frequency_rad_per_s.is_finite()) => {
            Err("a natural frequency is not finite".into())
        }
        Ok(_) | Err(_) => Ok(()),
    }
}

/// Drives one input through the pipeline; `Err` is a finding.
fn drive(input: &Input, full: bool, tally: &mut Tally) -> Result<(), String> {
    if matches!(input, Input::TopologyText(_) | Input::TopologySets { .. }) {
        return drive_topology(input, full, tally);
    }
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
                // the modes behind the run's resonance and time-step warnings: finite or refused
                if let Err(e) = ModalAnalysis::new(&system) {
                    tally.modal_refused += 1;
                    if e.to_string().is_empty() {
                        return Err("modal analysis refused without a message".into());
                    }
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
/// through the periodic run; with `planetary_every = Some(p)`, every p-th input is a planetary
/// one (its own generator, seeded from `seed`). Returns the tally, panicking with every finding.
/// With `progress`, prints the count and tally every 50 000 inputs.
fn campaign(
    seed: u64,
    count: usize,
    full_every: usize,
    progress: bool,
    planetary_every: Option<usize>,
) -> Tally {
    let start = std::time::Instant::now();
    let mut generator = Generator::new(seed);
    let mut planetary = Generator::planetary(seed ^ 0x5EED_7090);
    let mut tally = Tally::default();
    let mut findings = Vec::new();
    let mut reported = 0;
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let skip = env_or("FUZZ_SKIP", 0) as usize;
    let show = env_or("FUZZ_SHOW", 0) == 1;
    for k in 0..count {
        // planetary runs are cheap (a few dozen DOFs): ten times as many of them run in full
        let (input, full) = match planetary_every {
            Some(p) if k % p == p - 1 => (planetary.next_input(), (k / p) % (full_every / 10).max(1) == 0),
            _ => (generator.next_input(), k % full_every == 0),
        };
        if k < skip {
            continue;
        }
        if show {
            eprintln!("input {k}: {input:?}");
        }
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
    let t = campaign(env_or("FUZZ_SEED", 12), 10_000, 25, false, None);
    eprintln!("{t:?}");
    // the generator reaches every stage of the pipeline, so the properties are exercised
    assert!(t.parse > 100 && t.override_ > 100 && t.invalid > 100, "{t:?}");
    assert!(t.unsolvable > 10 && t.statics > 100 && t.periodic > 10, "{t:?}");
}

#[test]
fn two_thousand_planetary_inputs_never_panic_and_every_refusal_names_its_cause() {
    let t = campaign(env_or("FUZZ_SEED", 12), 2_000, 10, false, Some(1));
    eprintln!("{t:?}");
    // the generator reaches validation, the run and its refusals of the planetary form
    assert!(t.parse > 20 && t.override_ > 20 && t.invalid > 20, "{t:?}");
    assert!(t.planetary_valid > 100 && t.planetary_runs > 5, "{t:?}");
}

/// The campaign: FUZZ_CASES inputs (10⁶ by default) from FUZZ_SEED, one in five planetary
/// (FUZZ_PLANETARY_EVERY=p: one in p, 0: none, the stream of the first campaign; FUZZ_SHOW=1
/// prints each input driven, with FUZZ_SKIP to replay one).
/// It splits into shards by seed: `FUZZ_SEED=s FUZZ_CASES=n` for s = 1..=k are k independent
/// streams of n inputs each (bench/fuzz_campaign.sh runs them one after another).
#[test]
#[ignore = "campaign of 10⁶ inputs (minutes): cargo test --release -p epicyclic --test fuzz_pipeline -- --ignored --nocapture"]
fn campaign_of_a_million_inputs() {
    let count = env_or("FUZZ_CASES", 1_000_000) as usize;
    let seed = env_or("FUZZ_SEED", 2026);
    let start = std::time::Instant::now();
    let every = env_or("FUZZ_PLANETARY_EVERY", 5) as usize;
    let t = campaign(seed, count, 250, true, (every > 0).then_some(every));
    eprintln!("seed {seed}: {count} inputs in {:.1} s: {t:?}", start.elapsed().as_secs_f64());
}

// Every input the fuzzer ever flagged, kept as a regression: a 1e300 rim (or dedendum) made the
// ring's mass infinite, which validation accepted and show-model could not write back; a 1e300 µm
// base-pitch error on a 2e22 N/m mesh (or a -1e300 µm extra error on a 1e16 N/m coupling, input
// 154379 of the first campaign, seed 2026) gave an infinite static force without an error.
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
    // 154379: refused by the statics guard on its own preset, by the periodic run's on the others
    let sets = [
        "errors.small_star.eccentricity_phase_rad=1",
        "coupling.stiffness_n_per_m=1e16",
        "stage1.extra_error_um=-1e300",
    ];
    for p in ["paper-compat", "paper", "symmetric20"] {
        let input = Input::Sets { preset: p, sets: sets.iter().map(|s| s.to_string()).collect() };
        let mut tally = Tally::default();
        assert_eq!(drive(&input, true, &mut tally), Ok(()), "{input:?}");
        assert_eq!(tally.unsolvable + tally.periodic_refused, 1, "{input:?}: {tally:?}");
        assert_eq!(tally.unsolvable, usize::from(p == "paper-compat"), "{input:?}: {tally:?}");
    }
    // seed 3001, input 195616: a 1e300 mm face width gives finite masses of 1e299 kg whose support
    // damping 2ζ√(k·m) overflowed (NaN for ζ = 0): ζ = 0 is now no damping, ζ > 0 is refused
    let sets = ["stage1.face_width_mm=1e300", "shafts.damping_ratio=-0.0"];
    let input = Input::Sets { preset: "paper", sets: sets.iter().map(|s| s.to_string()).collect() };
    let mut tally = Tally::default();
    assert_eq!(drive(&input, true, &mut tally), Ok(()), "{input:?}");
    assert_eq!(tally.invalid, 1, "{tally:?}");
    let message = spec_of(&input).and_then(|s| s.validate()).expect_err("refused").to_string();
    assert!(message.starts_with("supports.") && message.contains("damping_ratio"), "{message}");
    let spec = preset("paper").and_then(|s| s.with_assignments(&["material.rim_thickness_modules=1e300"]));
    let message = spec.and_then(|s| s.validate()).expect_err("refused").to_string();
    assert!(message.starts_with("bodies.ring.mass_kg = inf kg"), "{message}");
}

// What the planetary fuzzing flagged (seed 12 of the 2 000-input test, seed 99 of a trial
// campaign): values rounded in messages (-1e-300 was printed with 300 zeros), NaN tooth errors and
// phases accepted (the model then differed from itself), and a finite 1e300 r/min speed whose
// centrifugal stiffness m·Ω² overflowed to an infinite K. Each is now refused, the field named.
#[test]
fn planetary_inputs_the_fuzzer_found_stay_fixed() {
    let found: [(&str, &[&str], &str); 5] = [
        (
            "demo-30-30-90",
            &["member[1].role.held.torsional_stiffness_u_n_per_m=-1e-300"],
            "member[1].role.held.torsional_stiffness_u_n_per_m = -1e-300 N/m",
        ),
        (
            "lin-parker-1999",
            &["member[0].errors.base_pitch_um=nan"],
            "member[0].errors.base_pitch_um = NaN µm",
        ),
        (
            "lin-parker-1999",
            &["member[1].errors.runout_phase_deg=nan"],
            "member[1].errors.runout_phase_deg = NaN deg",
        ),
        ("lin-parker-1999", &["operating.input_speed_rpm=1e300"], "operating.input_speed_rpm = 1e300 r/min"),
        ("demo-30-30-90", &["operating.input_speed_rpm=-1e300"], "operating.input_speed_rpm = -1e300 r/min"),
    ];
    // seed 3001 of the campaign, input 95879: a 1e-300 kg torsional mass gave an infinite natural
    // frequency, now refused by the modal output guard with the quantity named
    let sets = [
        "member[0].torsional_mass_kg=0",
        "member[2].errors.profile_um=0e0",
        "member[0].torsional_mass_kg=1e-300",
    ];
    let input =
        Input::TopologySets { preset: "lin-parker-1999", sets: sets.iter().map(|s| s.to_string()).collect() };
    assert_eq!(drive(&input, true, &mut Tally::default()), Ok(()), "{input:?}");
    let topo = topology_spec_of(&input).and_then(|s| s.validate()).expect("valid");
    match train_modes(&assemble_topology(&topo)) {
        Err(ModalError::NonFinite(what)) => assert!(what.contains("natural frequency of mode"), "{what}"),
        other => panic!("expected a non-finite refusal, got {other:?}"),
    }
    for (p, sets, message) in found {
        let input = Input::TopologySets { preset: p, sets: sets.iter().map(|s| s.to_string()).collect() };
        let mut tally = Tally::default();
        assert_eq!(drive(&input, true, &mut tally), Ok(()), "{input:?}");
        assert_eq!(tally.invalid, 1, "{input:?}: {tally:?}");
        let spec = topology_spec_of(&input).expect("the override applies");
        let got = spec.validate().expect_err("refused").to_string();
        assert!(got.starts_with(message), "{got}");
    }
}
