//! Writers: the human table, the JSON summary and the time-series CSV. Units at this edge: kN for
//! forces in tables, N in files (column names carry the unit).

use anyhow::{Context, Result};
use epicyclic::assembly::System;
use std::io::Write;
use std::path::Path;

/// Machine-readable summary of one run (built by the library, shared with the Python package).
pub use epicyclic::summary::RunSummary as Summary;

/// Prints the warnings on a run's results on stderr (validation's were printed when the model
/// loaded); they are also in the summary's `warnings`.
pub fn print_result_warnings(summary: &Summary<'_>) {
    for w in summary.result_warnings() {
        eprintln!("warning: {w}");
    }
}

/// The CLI's writers of a [`Summary`]: pretty JSON and the engineer's table.
pub trait SummaryOutput {
    /// The summary as pretty JSON.
    fn to_json(&self) -> Result<String>;
    /// Prints the engineer's table.
    fn print_table(&self, out: &mut impl Write) -> Result<()>;
}

impl SummaryOutput for Summary<'_> {
    fn to_json(&self) -> Result<String> {
        serde_json::to_string_pretty(self).context("serialising the summary")
    }

    fn print_table(&self, out: &mut impl Write) -> Result<()> {
        writeln!(
            out,
            "epicyclic — {} — model `{}` (N = {}, {})",
            self.method, self.model, self.stars, self.anchor
        )?;
        let (t0, t1) = self.window_s;
        writeln!(out, "window {t0:.4}–{t1:.4} s, {} samples\n", self.samples)?;
        if let Some(outcome) = &self.solver {
            let st = &outcome.stats;
            writeln!(
                out,
                "solver: {:?} at t = {:.4} s — {} steps accepted, {} rejected, {} RHS evaluations, {} factorisations, {} Newton iterations, {:.3} s wall",
                outcome.stop,
                st.t_final_s,
                st.accepted_steps,
                st.rejected_steps,
                st.rhs_evaluations,
                st.factorizations,
                st.newton_iterations,
                st.wall_time_s
            )?;
        }
        let Some(sharing) = self.sharing else {
            writeln!(
                out,
                "load sharing UNDEFINED: {}",
                self.sharing_error.as_deref().unwrap_or("no samples")
            )?;
            return Ok(());
        };
        writeln!(
            out,
            "{:<28} {:>9}  {:>4} {:>9} {:>9} {:>12} {:>12} {:>11}",
            "stage", "LSC", "star", "max LSC", "min LSC", "mean F [kN]", "F̄ ideal [kN]", "max F [kN]"
        )?;
        for s in &sharing.stages {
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
            sharing.mean_output_torque_nm, self.ideal_output_torque_nm
        )?;
        for w in &self.warnings {
            writeln!(out, "warning: {w}")?;
        }
        Ok(())
    }
}

/// Streams `timeseries.csv`: time, every mesh force [N] and every instantaneous LSC.
pub struct TimeSeriesWriter<'a> {
    system: &'a System,
    writer: csv::Writer<std::fs::File>,
    path: std::path::PathBuf,
    row: Vec<String>,
    error: Option<anyhow::Error>,
}

impl<'a> TimeSeriesWriter<'a> {
    /// Creates the file and writes the header.
    pub fn create(path: &Path, system: &'a System) -> Result<Self> {
        let mut writer =
            csv::Writer::from_path(path).with_context(|| format!("creating {}", path.display()))?;
        let mut header = vec!["t_s".to_string()];
        for m in &system.meshes {
            header.push(format!("force_stage{}_star{}_n", m.stage + 1, m.star + 1));
        }
        for m in &system.meshes {
            header.push(format!("lsc_stage{}_star{}", m.stage + 1, m.star + 1));
        }
        writer.write_record(&header)?;
        Ok(Self { system, writer, path: path.to_path_buf(), row: Vec::new(), error: None })
    }

    /// Writes one row.
    pub fn write(&mut self, t: f64, forces: &[f64]) -> Result<()> {
        self.row.clear();
        self.row.push(format!("{t:.9e}"));
        self.row.extend(forces.iter().map(|v| format!("{v:.9e}")));
        for m in &self.system.meshes {
            let stage = &self.system.stages[m.stage];
            let total: f64 = stage.meshes.iter().map(|&j| forces[j]).sum();
            let own = forces[stage.meshes[m.star]];
            self.row.push(format!("{:.9e}", stage.meshes.len() as f64 * own / total));
        }
        self.writer.write_record(&self.row).with_context(|| format!("writing {}", self.path.display()))
    }

    /// Flushes and reports the first write error of streaming use, if any.
    pub fn finish(mut self) -> Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.writer.flush().with_context(|| format!("writing {}", self.path.display()))
    }
}

impl epicyclic::solve::Observer for TimeSeriesWriter<'_> {
    fn observe(&mut self, s: &epicyclic::solve::Sample<'_>) -> epicyclic::solve::Flow {
        match self.write(s.t_s, s.mesh_forces_n) {
            Ok(()) => epicyclic::solve::Flow::Continue,
            Err(e) => {
                self.error = Some(e);
                epicyclic::solve::Flow::Stop
            }
        }
    }
}

/// Writes a whole sampled history to `timeseries.csv`.
pub fn write_time_series(path: &Path, system: &System, times: &[f64], forces: &[Vec<f64>]) -> Result<()> {
    let mut w = TimeSeriesWriter::create(path, system)?;
    for (t, f) in times.iter().zip(forces) {
        w.write(*t, f)?;
    }
    w.finish()
}

/// A sampled mesh-force history, for the time-history plots.
pub struct History<'a> {
    /// The system the forces belong to (stage layout).
    pub system: &'a System,
    /// Plot title prefix.
    pub label: String,
    /// Sample times [s].
    pub times_s: &'a [f64],
    /// Mesh forces per sample [N].
    pub forces_n: &'a [Vec<f64>],
}

/// The common ending of `run` and `simulate`: `summary.json` (and, with `plot`, the time-history
/// plots) into `dir`, then the summary on stdout as a table or JSON.
pub fn finish(summary: &Summary, dir: Option<&Path>, plot: Option<History<'_>>, json: bool) -> Result<()> {
    let text = summary.to_json()?;
    if let Some(dir) = dir {
        std::fs::write(dir.join("summary.json"), &text).context("writing summary.json")?;
        if let Some(h) = plot {
            crate::history_plot::write_time_histories(dir, h.system, &h.label, h.times_s, h.forces_n)?;
        }
    }
    if json {
        print_stdout(&format!("{text}\n"))?;
    } else {
        summary.print_table(&mut std::io::stdout().lock())?;
    }
    Ok(())
}

/// Writes `text` to stdout; a closed pipe (`epicyclic … | head`) is an error that `main` ends
/// quietly, where `println!` would panic.
pub fn print_stdout(text: &str) -> Result<()> {
    std::io::stdout().lock().write_all(text.as_bytes())?;
    Ok(())
}

/// Creates the output directory.
pub fn ensure_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating output directory {}", dir.display()))
}
