//! Writers: the human table, the JSON summary and the time-series CSV. Units at this edge: kN for
//! forces in tables, N in files (column names carry the unit).

use anyhow::{Context, Result};
use epicyclic::analysis::LoadSharing;
use epicyclic::assembly::System;
use epicyclic::model::GearTrain;
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// Machine-readable summary of one run.
#[derive(Serialize)]
pub struct Summary<'a> {
    /// Model file or preset name.
    pub model: String,
    /// How the response was computed.
    pub method: String,
    /// Number of stars.
    pub stars: usize,
    /// Anchor mode.
    pub anchor: String,
    /// Window [s].
    pub window_s: (f64, f64),
    /// Samples in the window.
    pub samples: usize,
    /// Load sharing.
    pub sharing: &'a LoadSharing,
    /// Ideal output torque T_in z_p1 z_S / (z_I z_p2) [N·m].
    pub ideal_output_torque_nm: f64,
    /// Validation warnings.
    pub warnings: &'a [String],
}

impl<'a> Summary<'a> {
    /// Builds the summary of a run.
    pub fn new(
        model: String,
        method: &str,
        train: &'a GearTrain,
        sharing: &'a LoadSharing,
        samples: usize,
    ) -> Self {
        Self {
            model,
            method: method.to_string(),
            stars: train.star_count(),
            anchor: format!("{:?}", train.anchor),
            window_s: sharing.window_s,
            samples,
            sharing,
            ideal_output_torque_nm: train.ideal_output_torque_nm(),
            warnings: &train.warnings,
        }
    }

    /// The summary as pretty JSON.
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string_pretty(self).context("serialising the summary")
    }

    /// Prints the engineer's table.
    pub fn print_table(&self, out: &mut impl Write) -> Result<()> {
        writeln!(
            out,
            "epicyclic — {} — model `{}` (N = {}, {})",
            self.method, self.model, self.stars, self.anchor
        )?;
        let (t0, t1) = self.window_s;
        writeln!(out, "window {t0:.4}–{t1:.4} s, {} samples\n", self.samples)?;
        writeln!(
            out,
            "{:<28} {:>9}  {:>4} {:>9} {:>9} {:>12} {:>12} {:>11}",
            "stage", "LSC", "star", "max LSC", "min LSC", "mean F [kN]", "F̄ ideal [kN]", "max F [kN]"
        )?;
        for s in &self.sharing.stages {
            for i in 0..s.star_max.len() {
                let (name, lsc) =
                    if i == 0 { (s.name.as_str(), format!("{:.6}", s.lsc)) } else { ("", String::new()) };
                writeln!(
                    out,
                    "{:<28} {:>9}  {:>4} {:>9.6} {:>9.6} {:>12.3} {:>12.3} {:>11.3}",
                    name,
                    lsc,
                    i + 1,
                    s.star_max[i],
                    s.star_min[i],
                    s.mean_force_n[i] / 1e3,
                    s.nominal_force_n / 1e3,
                    s.max_force_n[i] / 1e3
                )?;
            }
        }
        writeln!(
            out,
            "\noutput torque (mean, from the sun meshes): {:.3} N·m   ideal T_in·z_p1·z_S/(z_I·z_p2): {:.3} N·m",
            self.sharing.mean_output_torque_nm, self.ideal_output_torque_nm
        )?;
        for w in self.warnings {
            writeln!(out, "warning: {w}")?;
        }
        Ok(())
    }
}

/// Writes `timeseries.csv`: time, every mesh force and every instantaneous LSC.
pub fn write_time_series(path: &Path, system: &System, times: &[f64], forces: &[Vec<f64>]) -> Result<()> {
    let mut w = csv::Writer::from_path(path).with_context(|| format!("creating {}", path.display()))?;
    let mut header = vec!["t_s".to_string()];
    for m in &system.meshes {
        header.push(format!("force_stage{}_star{}_n", m.stage + 1, m.star + 1));
    }
    for m in &system.meshes {
        header.push(format!("lsc_stage{}_star{}", m.stage + 1, m.star + 1));
    }
    w.write_record(&header)?;
    for (t, f) in times.iter().zip(forces) {
        let mut row = vec![format!("{t:.9e}")];
        row.extend(f.iter().map(|v| format!("{v:.9e}")));
        row.extend(system.meshes.iter().map(|m| {
            let stage = &system.stages[m.stage];
            let total: f64 = stage.meshes.iter().map(|&j| f[j]).sum();
            format!("{:.9e}", stage.meshes.len() as f64 * f[m.star + stage.meshes[0]] / total)
        }));
        w.write_record(&row)?;
    }
    w.flush().with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

/// Creates the output directory.
pub fn ensure_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating output directory {}", dir.display()))
}
