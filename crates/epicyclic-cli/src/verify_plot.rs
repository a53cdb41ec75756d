//! Figures of `epicyclic verify --plot`: for dynamic cases the analogues of the paper's Figs 26–29
//! (mesh forces of both stages and the LSC over time, asymmetric and symmetric teeth, contact
//! model), for steady cases the LSC of star 1 over the period from both models.

use super::cases::{Comparison, DynamicCase};
use crate::plot::{Axis, LineChart, Series};
use anyhow::Result;
use epicyclic::contact::ContactSample;
use std::path::{Path, PathBuf};

/// Stars per stage of a row of mesh forces (stage 1's meshes, then stage 2's).
fn stars(row: &[f64]) -> usize {
    row.len() / 2
}

fn lsc(row: &[f64], stage: usize, star: usize) -> f64 {
    let n = stars(row);
    let s: f64 = row[n * stage..n * stage + n].iter().sum();
    n as f64 * row[n * stage + star] / s
}

fn drive_rows(samples: &[ContactSample]) -> Vec<(f64, Vec<f64>)> {
    samples.iter().map(|s| (s.t_s, s.meshes.iter().map(|m| m.drive_force_n).collect())).collect()
}

/// Figs 26/27 (mesh forces of stage 1, stage 2) and 28/29 (LSC of the symmetric and the
/// asymmetric system) as PNG and SVG in `dir`.
pub fn adams_figures(dir: &Path, cases: &[DynamicCase]) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for (stage, fig) in [(0, 26), (1, 27)] {
        let mut chart = LineChart::new(
            &format!("Fig. {fig} analogue: stage-{} mesh forces, tooth-contact model", stage + 1),
            Axis::new("time", "s"),
            Axis::new("drive-flank normal force", "kN"),
        );
        for case in cases {
            let rows = drive_rows(&case.contact_samples);
            let n = rows.first().map_or(0, |(_, r)| stars(r));
            for star in 0..n {
                let pts = rows.iter().map(|(t, r)| (*t, r[n * stage + star] / 1e3)).collect();
                let s = Series::line(&format!("{}, star {}", case.label, star + 1), pts);
                chart.push(if case.label.starts_with("sym") { s.dashed() } else { s });
            }
            chart.hline(case.nominal_force_n[stage] / 1e3, &format!("F̄ {}", case.label));
        }
        written.extend(chart.write(&dir.join(format!("fig{fig}_stage{}_mesh_forces", stage + 1)))?);
    }
    for (case, fig) in cases.iter().rev().zip([28, 29]) {
        let mut chart = LineChart::new(
            &format!("Fig. {fig} analogue: load-sharing coefficients, {}, tooth-contact model", case.label),
            Axis::new("time", "s"),
            Axis::new("load-sharing coefficient", "–"),
        );
        let rows: Vec<(f64, Vec<f64>)> =
            drive_rows(&case.contact_samples).into_iter().filter(|(t, _)| *t >= 0.02).collect();
        let n = rows.first().map_or(0, |(_, r)| stars(r));
        for stage in 0..2 {
            for star in 0..n {
                let pts = rows.iter().map(|(t, r)| (*t, lsc(r, stage, star))).collect();
                let s = Series::line(&format!("stage {}, star {}", stage + 1, star + 1), pts);
                chart.push(if stage == 1 { s.dashed() } else { s });
            }
        }
        chart.hline(1.0, "equal sharing");
        let name = if case.label.starts_with("sym") { "symmetric" } else { "asymmetric" };
        written.extend(chart.write(&dir.join(format!("fig{fig}_lsc_{name}")))?);
    }
    Ok(written)
}

/// The LSC of star 1 of stage 1 over the window from both models of a steady comparison.
pub fn comparison_figure(dir: &Path, stem: &str, c: &Comparison) -> Result<Vec<PathBuf>> {
    let mut chart = LineChart::new(
        &format!("{}: stage-1 load-sharing coefficients", c.title),
        Axis::new("time", "s"),
        Axis::new("load-sharing coefficient", "–"),
    );
    for (side, dashed) in [(&c.lumped, true), (&c.contact, false)] {
        let n = side.forces.first().map_or(0, |r| stars(r));
        for star in 0..n {
            let pts = side.times.iter().zip(&side.forces).map(|(t, r)| (*t, lsc(r, 0, star))).collect();
            let name = format!("{}, star {}", if dashed { "lumped" } else { "contact" }, star + 1);
            let s = Series::line(&name, pts);
            chart.push(if dashed { s.dashed() } else { s });
        }
    }
    Ok(chart.write(&dir.join(stem))?.to_vec())
}
