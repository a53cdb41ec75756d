//! `epicyclic verify`: the lumped model against the independent tooth-contact multibody model
//! (CONTACT.md) on the same case, side by side.
//!
//! * A steady model (no ramps; the default `paper` model) is compared quasi-statically over one
//!   common period: with constant mesh stiffness (CONTACT.md CO9a) and with the stiffness the
//!   contact geometry produces against the lumped contact-line model in phase (CO9b).
//! * A model with ramps (the ADAMS presets) is integrated in time by both models over its window.
//!   `--preset adams-paper` runs the CONTACT.md §9 case for asymmetric (30°/20°) and symmetric
//!   (20°/20°) teeth; `--plot` writes the analogues of the paper's Figs 26–29.
//! * `--report FILE` writes the verification report (docs/verification.md): both of the above on
//!   the standard cases and the paper's §VII claims against them.
//!
//! The table is Markdown. `--out DIR` also writes `verify.json` and `verify.md`.

#[path = "verify_cases.rs"]
mod cases;
#[path = "verify_plot.rs"]
mod figures;
#[path = "verify_report.rs"]
mod report;

use crate::input::{InputError, ModelArgs};
use crate::output::ensure_dir;
use crate::run_cmd::Format;
use anyhow::{Context, Result};
use cases::{Comparison, DynamicCase};
use clap::Args;
use epicyclic::model::{preset, TrainSpec};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `epicyclic verify`.
#[derive(Args, Debug)]
pub struct VerifyArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Directory for verify.json, verify.md and (with --plot) the figures.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write figures (PNG and SVG) into --out.
    #[arg(long, requires = "out")]
    plot: bool,
    /// Write the verification report (the standard cases) to this file instead.
    #[arg(long, value_name = "FILE")]
    report: Option<PathBuf>,
    /// What to print on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
}

/// Everything one `verify` run computed.
#[derive(Serialize)]
struct Verification {
    model: String,
    steady: Vec<Comparison>,
    dynamic: Vec<DynamicCase>,
}

/// Runs `epicyclic verify`.
pub fn run(args: &VerifyArgs) -> Result<()> {
    if let Some(path) = &args.report {
        if args.model.model.is_some() || args.model.preset.is_some() || !args.model.set.is_empty() {
            return Err(InputError(
                "--report runs the standard cases; it takes no model, --preset or --set".into(),
            )
            .into());
        }
        return write_report(path, args);
    }
    let (spec, train) = args.model.load()?;
    let label = args.model.label();
    let v = if train.speed_ramp_s.is_some() || train.torque_ramp_s.is_some() {
        let mut cases = vec![cases::dynamic(&spec, &geometry_label(&spec))?];
        if label == "adams-paper" {
            cases.push(cases::dynamic(&symmetric(&spec), "symmetric 20°/20°")?);
        }
        Verification { model: label, steady: Vec::new(), dynamic: cases }
    } else {
        let steady = vec![cases::constant_stiffness(&spec)?, cases::contact_line_stiffness(&spec)?];
        Verification { model: label, steady, dynamic: Vec::new() }
    };
    let text = tables(&v);
    if let Some(dir) = &args.out {
        ensure_dir(dir)?;
        std::fs::write(dir.join("verify.json"), json(&v)?).context("writing verify.json")?;
        std::fs::write(dir.join("verify.md"), &text).context("writing verify.md")?;
        if args.plot {
            for p in plots(dir, &v)? {
                eprintln!("wrote {}", p.display());
            }
        }
    }
    match args.format {
        Format::Json => crate::output::print_stdout(&format!("{}\n", json(&v)?))?,
        Format::Table => crate::output::print_stdout(&text)?,
    }
    Ok(())
}

fn json(v: &Verification) -> Result<String> {
    serde_json::to_string_pretty(v).context("serialising the verification")
}

fn geometry_label(spec: &TrainSpec) -> String {
    let (d, c) = (spec.stage1.drive_pressure_angle_deg, spec.stage1.coast_pressure_angle_deg);
    if d == c {
        format!("symmetric {d}°/{c}°")
    } else {
        format!("asymmetric {d}°/{c}°")
    }
}

/// The same model with symmetric teeth: drive angle = coast angle in both stages.
fn symmetric(spec: &TrainSpec) -> TrainSpec {
    let mut s = spec.clone();
    s.stage1.drive_pressure_angle_deg = s.stage1.coast_pressure_angle_deg;
    s.stage2.drive_pressure_angle_deg = s.stage2.coast_pressure_angle_deg;
    s
}

fn tables(v: &Verification) -> String {
    let mut out = format!(
        "## epicyclic verify — model `{}`: lumped model against the tooth-contact model\n\n",
        v.model
    );
    for c in &v.steady {
        report::comparison(&mut out, c, true);
    }
    for case in &v.dynamic {
        report::comparison(&mut out, &case.comparison, false);
    }
    if !v.dynamic.is_empty() {
        let _ = writeln!(out, "### start-up and fluctuation (CONTACT.md §9.3)\n");
        report::adams_table(&mut out, &v.dynamic);
    }
    out
}

fn plots(dir: &Path, v: &Verification) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    if !v.dynamic.is_empty() {
        written.extend(figures::adams_figures(dir, &v.dynamic)?);
    }
    for (c, stem) in v.steady.iter().zip(["lsc_constant_stiffness", "lsc_contact_line_stiffness"]) {
        written.extend(figures::comparison_figure(dir, stem, c)?);
    }
    Ok(written)
}

const REPORT_HEAD: &str = "# Verification: the lumped model against the tooth-contact model

Generated by `epicyclic verify --report docs/verification.md`; a test regenerates it and fails when
this copy is stale. The tooth-contact model (CONTACT.md) is independent of the lumped model
(MODEL.md) in mechanism: total rotation angles, exact involutes of both flanks of every
asymmetric tooth, tooth pairs found by geometry in 20 helical slices per face, backlash and coast
contact from the tooth thickness, the line of action recomputed from the current centres. It
plays the part of the paper's ADAMS virtual prototype (§VII). Where the two models agree, the
lumped model is right; where they differ, the table says by how much and why.

";

/// The standard report: the default model quasi-statically (CO9a, CO9b) and the ADAMS case
/// dynamically for both tooth forms, with the paper's §VII claims.
fn write_report(path: &Path, args: &VerifyArgs) -> Result<()> {
    let paper = preset("paper").context("the paper preset")?;
    let adams = preset("adams-paper").context("the adams-paper preset")?;
    let steady = vec![cases::constant_stiffness(&paper)?, cases::contact_line_stiffness(&paper)?];
    let asym = cases::dynamic(&adams, &geometry_label(&adams))?;
    let sym = cases::dynamic(&symmetric(&adams), "symmetric 20°/20°")?;
    let mut out = REPORT_HEAD.to_string();
    let _ = writeln!(out, "## 1. The default model (`paper`, Table 2 data and errors, SunAnchored)\n");
    let _ = writeln!(out, "Quasi-static over one common period (3.53 s, 1200 samples, every extreme refined on a 1e-4 s grid). First with constant mesh stiffness in both models (the contact model's slice weights normalised, CONTACT.md CO9a), then with the stiffness the contact geometry produces against the lumped contact-line model (MODEL.md §6.4) in phase (CO9b). The verdicts compare the differences with CONTACT.md's tolerances.\n");
    for c in &steady {
        report::comparison(&mut out, c, true);
    }
    let _ = writeln!(out, "## 2. The ADAMS case (`adams-paper`, CONTACT.md §9)\n");
    let _ = writeln!(out, "Motion-driven ring (STEP to 17 r/min in 0.01 s), load torque STEP to 3.5e4 N·m on the sun, the paper's IMPACT law per slice contact (k = 2.85e10 / 3.10e10 N/m^1.5 at mesh level, e = 1.5, c_max = 1e6 N·s/m, d_max = 0.1 mm), perfect geometry, from rest, 0.5 s (HHT-α: Δt = 2e-5 s for the contact model, 1e-5 s for the lumped model), output every 1 ms. The LSC window [0.1, 0.5] s is a partial-period statistic (0.5 s < T_c = 3.53 s). The lumped model runs its `adams-paper` preset with MODEL.md §6.4's contact-line stiffness at the §3.6 phases.\n");
    for case in [&asym, &sym] {
        report::comparison(&mut out, &case.comparison, false);
    }
    let _ = writeln!(out, "### start-up and fluctuation (CONTACT.md §9.3)\n");
    report::adams_table(&mut out, &[asym.clone(), sym.clone()]);
    let _ = writeln!(out, "## 3. The paper's §VII claims\n");
    report::claims(&mut out, &asym, &sym);
    out.push_str(REPORT_TAIL);
    std::fs::write(path, &out).with_context(|| format!("writing {}", path.display()))?;
    if let (Some(dir), true) = (&args.out, args.plot) {
        ensure_dir(dir)?;
        for p in figures::adams_figures(dir, &[asym, sym])? {
            eprintln!("wrote {}", p.display());
        }
    }
    eprintln!("wrote {}", path.display());
    Ok(())
}

const REPORT_TAIL: &str = "## 4. Where this implementation departs from CONTACT.md's printed numbers

- CO9b: the contact model's stage LSCs are 2e-4 above the prototype's 1.28237 / 1.28265; the
  refined sampling here finds the mesh-ripple peak (a 40 ms window at 1e-4 s around every
  extreme does not change it further). The agreement with the lumped model in phase is within
  the stated tolerance.
- CO3b: the transmission error scales exactly with T/k (ratio 1.000e-6 at T_in = 0.3 N·m); the
  prototype printed 0.995e-6. The shift of the contact points by half the deflection moves all
  slice weights alike and leaves the cycle mean of the stiffness unchanged.
- CO9e: Σ F₂ c₂ r_bS deviates from 37 500 N·m by up to 2.9e-5 at an instant (the prototype: 1.2e-5);
  the ring's sum stays within 7.7e-6 of T_in (7.5e-6); both period means are exact to 1e-7.
- The lumped comparison of CO9a/CO9b is in the quasi-static regime (frozen-time statics); the exact
  periodic solution of the lumped model also damps the response velocity, which adds about 1e-4 F̄
  to the pointwise difference of CO9a.
- Not provided: the ring motion constraint (a1) of CONTACT.md §1.5 (the stiff driver (a2) is used),
  user-given form radii, per-tooth pitch deviations, the `AdamsPerPair` reading, and event location
  for `Sharp` weights.
";
