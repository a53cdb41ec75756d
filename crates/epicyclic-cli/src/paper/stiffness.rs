//! The report's section on the mesh stiffness from geometry (STIFFNESS.md): the paper's Table 2
//! stiffness against ISO 6336-1 Method B and the potential-energy method on the default model and
//! on the stage-1 pressure-angle study, with data, a plot and verdicts (`SunAnchored`).

use super::studies::Study;
use crate::plot::{Axis, LineChart, Series};
use anyhow::{Context, Result};
use epicyclic::gear::Flank;
use epicyclic::model::{preset, StiffnessMean, StiffnessModel, TrainSpec};
use epicyclic::{PeriodicRun, TimeVaryingRun, DEFAULT_STEPS_PER_MESH_PERIOD};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// Stage LSCs of the exact periodic solution.
fn lsc(spec: &TrainSpec) -> Result<[f64; 2]> {
    let run = PeriodicRun::new(spec).context("exact periodic run")?;
    Ok([run.sharing.stages[0].lsc, run.sharing.stages[1].lsc])
}

fn means(spec: &TrainSpec) -> Result<[f64; 2]> {
    let t = spec.validate().context("model")?;
    Ok([t.stages[0].stiffness_n_per_m, t.stages[1].stiffness_n_per_m])
}

/// One row of the default-model table: label, means, LSCs.
type Row = (String, [f64; 2], [f64; 2]);

fn default_rows() -> Result<Vec<Row>> {
    let paper = preset("paper")?;
    let realistic = preset("realistic")?;
    let mut pe = realistic.clone();
    pe.stage1.stiffness_mean = StiffnessMean::PotentialEnergy;
    pe.stage2.stiffness_mean = StiffnessMean::PotentialEnergy;
    let mut contact_line = realistic.clone();
    contact_line.stage1.stiffness_model = StiffnessModel::ContactLine;
    contact_line.stage2.stiffness_model = StiffnessModel::ContactLine;
    let tv = preset("realistic-tv")?;
    let tv_lsc = |spec: &TrainSpec| -> Result<[f64; 2]> {
        let run = TimeVaryingRun::new(spec, DEFAULT_STEPS_PER_MESH_PERIOD).context("time-varying run")?;
        Ok([run.sharing.stages[0].lsc, run.sharing.stages[1].lsc])
    };
    Ok(vec![
        ("Table 2 (`paper`), constant".into(), means(&paper)?, lsc(&paper)?),
        ("ISO 6336-1 Method B (`realistic`), constant".into(), means(&realistic)?, lsc(&realistic)?),
        ("potential-energy means, constant".into(), means(&pe)?, lsc(&pe)?),
        ("ISO means × potential-energy shape (`realistic-tv`)".into(), means(&tv)?, tv_lsc(&tv)?),
        ("ISO means × contact-line shape (MODEL §6.4)".into(), means(&contact_line)?, tv_lsc(&contact_line)?),
    ])
}

/// (angle, Table 2 Ω₁, ISO k̄₁, realistic Ω₁, PE k̄₁).
type AngleRow = (f64, f64, f64, f64, f64);

fn angle_rows(angles: &[f64]) -> Result<Vec<AngleRow>> {
    angles
        .par_iter()
        .map(|&a| {
            let set = |mut s: TrainSpec| {
                s.stage1.drive_pressure_angle_deg = a;
                s
            };
            let paper = set(preset("paper")?);
            let realistic = set(preset("realistic")?);
            let pe = realistic.validate()?.stages[0]
                .potential_energy(Flank::Drive)
                .map_err(|e| anyhow::anyhow!("{e}"))?
                .table
                .exact_mean_n_per_m();
            Ok((a, lsc(&paper)?[0], means(&realistic)?[0], lsc(&realistic)?[0], pe))
        })
        .collect()
}

/// Writes `data/stiffness_pressure_angle.csv` and `plots/stiffness_pressure_angle.{png,svg}` and
/// returns the section's Markdown.
pub fn section(studies: &[Study], data: &Path, plots: &Path) -> Result<String> {
    let angles = studies
        .iter()
        .find(|s| s.id == "table3_pressure_angle_stage1")
        .map(|s| s.x.clone())
        .context("the stage-1 pressure-angle study")?;
    let rows = default_rows()?;
    let angle = angle_rows(&angles)?;
    let mut csv =
        String::from("drive_pressure_angle_deg,lsc1_table2,k1_iso_n_per_m,lsc1_iso,k1_pe_mean_n_per_m\n");
    for (a, p, k, r, pe) in &angle {
        let _ = writeln!(csv, "{a},{p:.9},{k:.6e},{r:.9},{pe:.6e}");
    }
    let path = data.join("stiffness_pressure_angle.csv");
    std::fs::write(&path, csv).with_context(|| format!("writing {}", path.display()))?;
    let mut chart = LineChart::new(
        "Stage 1 LSC against the drive pressure angle: Table 2 and ISO 6336 stiffness (SunAnchored)",
        Axis::new("drive-flank normal pressure angle, stage 1", "°"),
        Axis::new("stage-1 load-sharing coefficient Ω₁", "–"),
    );
    chart.push(Series::line(
        "Table 2 stiffness (2e10 / 1e10 N/m)",
        angle.iter().map(|r| (r.0, r.1)).collect(),
    ));
    chart.push(Series::line(
        "ISO 6336-1 Method B stiffness (80 mm)",
        angle.iter().map(|r| (r.0, r.3)).collect(),
    ));
    chart.write(&plots.join("stiffness_pressure_angle"))?;
    Ok(render(&rows, &angle))
}

fn render(rows: &[Row], angle: &[AngleRow]) -> String {
    let mut out = String::new();
    // the face width at which the ISO stiffness per unit width gives Table 2's value
    let width = |k: usize| rows[0].1[k] / rows[1].1[k] * 0.08;
    let _ = writeln!(out, "## Mesh stiffness from geometry (STIFFNESS.md)\n");
    let _ = writeln!(
        out,
        "Table 2's mesh stiffness corresponds to {:.2} m (stage 1) and {:.2} m (stage 2) of face width at the ISO stiffness per unit width. The same default train (`SunAnchored`, MODEL.md errors) with the stiffness the gear geometry gives for the real 80 mm faces: ISO 6336-1 Method B on the drive flanks (`epicyclic stiffness` prints the breakdown), the potential-energy (PE) method of STIFFNESS.md §3, and the PE shape of k(τ) as time-varying stiffness (periodic steady state by monodromy shooting over the mesh period, {DEFAULT_STEPS_PER_MESH_PERIOD} steps per mesh period).\n",
        width(0),
        width(1)
    );
    let _ = writeln!(out, "| stiffness | k̄₁ [N/m] | k̄₂ [N/m] | Ω₁ | Ω₂ |\n|---|---|---|---|---|");
    for (label, k, l) in rows {
        let _ = writeln!(out, "| {label} | {:.4e} | {:.4e} | {:.6} | {:.6} |", k[0], k[1], l[0], l[1]);
    }
    let (table2, iso, tv) = (rows[0].2[0], rows[1].2[0], rows[3].2[0]);
    let _ = writeln!(
        out,
        "\n- The realistic stiffness is {:.1}× (stage 1) and {:.1}× (stage 2) softer than Table 2, and the error-driven part Ω − 1 {} to **{:.4}** of its Table 2 value ({iso:.6} against {table2:.6}).",
        rows[0].1[0] / rows[1].1[0],
        rows[0].1[1] / rows[1].1[1],
        if iso < table2 { "shrinks" } else { "grows" },
        (iso - 1.0) / (table2 - 1.0)
    );
    let _ = writeln!(
        out,
        "- With the PE shape the stiffness fluctuation changes Ω₁ by {:+.4} ({tv:.6}; STIFFNESS.md's frozen-time estimate is 1.080135).",
        tv - iso
    );
    let _ = writeln!(out, "\n| stage-1 drive angle [°] | Ω₁, Table 2 | k̄₁ ISO [N/m] | Ω₁, ISO | k̄₁ PE mean [N/m] |\n|---|---|---|---|---|");
    for (a, p, k, r, pe) in angle {
        let _ = writeln!(out, "| {a} | {p:.6} | {k:.4e} | {r:.6} | {pe:.4e} |");
    }
    let spread = |f: fn(&AngleRow) -> f64| {
        let v: Vec<f64> = angle.iter().map(f).collect();
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    let (sp_paper, sp_iso) = (spread(|r| r.1), spread(|r| r.3));
    let k_mean = angle.iter().map(|r| r.2).sum::<f64>() / angle.len() as f64;
    let iso_min = angle.iter().min_by(|a, b| a.2.total_cmp(&b.2)).map_or(f64::NAN, |r| r.0);
    let pe_falls = angle.windows(2).all(|w| w[1].4 < w[0].4);
    let _ = writeln!(
        out,
        "\n- Pressure-angle study: over the study's angles Ω₁ spans {sp_paper:.4} with Table 2 stiffness and {sp_iso:.4} with the ISO stiffness ({}). ISO's k̄₁ varies by {:.1} % (smallest at {iso_min}°); the PE mean {}.",
        if sp_iso < sp_paper { "the angle matters even less once the stiffness is realistic" } else { "the angle matters more once the stiffness is realistic" },
        100.0 * spread(|r| r.2) / k_mean,
        if pe_falls { "falls monotonically: a larger drive angle gives a smaller contact ratio, which outweighs the stiffer tooth pair" } else { "is not monotonic in the angle" }
    );
    let _ = writeln!(
        out,
        "\nData: `data/stiffness_pressure_angle.csv`; plot: `plots/stiffness_pressure_angle.png`.\n"
    );
    out
}
