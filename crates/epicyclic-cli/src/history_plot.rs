//! Time-history plots of a run (the analogues of the paper's Figs 16–19): the dynamic mesh force
//! and the instantaneous load-sharing coefficient of every star, one chart per stage and quantity.

use crate::plot::{Axis, LineChart, Series};
use anyhow::Result;
use epicyclic::assembly::System;
use std::path::{Path, PathBuf};

/// At most this many points per series (uniform decimation; plots only).
const MAX_POINTS: usize = 4000;

/// Writes `forces_stage{k}.{png,svg}` and `lsc_stage{k}.{png,svg}` into `dir`; returns the paths.
pub fn write_time_histories(
    dir: &Path,
    system: &System,
    label: &str,
    times: &[f64],
    forces: &[Vec<f64>],
) -> Result<Vec<PathBuf>> {
    let stride = times.len().div_ceil(MAX_POINTS).max(1);
    let mut written = Vec::new();
    for (k, stage) in system.stages.iter().enumerate() {
        let n = stage.meshes.len() as f64;
        let mut force_chart = LineChart::new(
            &format!("{label}: dynamic mesh forces, {}", stage.name),
            Axis::new("time", "s"),
            Axis::new("mesh force", "kN"),
        );
        let mut lsc_chart = LineChart::new(
            &format!("{label}: load-sharing coefficients, {}", stage.name),
            Axis::new("time", "s"),
            Axis::new("load-sharing coefficient", "–"),
        );
        for (i, &m) in stage.meshes.iter().enumerate() {
            let rows = times.iter().zip(forces).step_by(stride);
            let f: Vec<(f64, f64)> = rows.clone().map(|(t, row)| (*t, row[m] / 1e3)).collect();
            let lsc: Vec<(f64, f64)> = rows
                .map(|(t, row)| (*t, n * row[m] / stage.meshes.iter().map(|&j| row[j]).sum::<f64>()))
                .collect();
            force_chart.push(Series::line(&format!("star {}", i + 1), f));
            lsc_chart.push(Series::line(&format!("star {}", i + 1), lsc));
        }
        force_chart.hline(stage.nominal_force_n / 1e3, "F̄ (error-free mean)");
        lsc_chart.hline(1.0, "equal sharing");
        written.extend(force_chart.write(&dir.join(format!("forces_stage{}", k + 1)))?);
        written.extend(lsc_chart.write(&dir.join(format!("lsc_stage{}", k + 1)))?);
    }
    Ok(written)
}
