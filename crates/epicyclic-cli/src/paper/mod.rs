//! `epicyclic paper --out DIR`: every study of the paper on our model, in both torsional modes,
//! with data (CSV), plots (PNG and SVG) and `REPORT.md` (also committed as docs/reproduction.md;
//! a test regenerates it). Points run in parallel over all cores; each is independent, so the
//! results do not depend on the thread count, and the report contains no timings.

mod report;
mod stiffness;
mod studies;

use crate::history_plot::write_time_histories;
use crate::output::ensure_dir;
use crate::plot::{Axis, LineChart, Series};
use anyhow::{Context, Result};
use clap::Args;
use epicyclic::analysis::LoadSharing;
use epicyclic::model::{preset, AnchorMode, TrainSpec};
use epicyclic::study::{evaluate, SweepMethod};
use epicyclic::PeriodicRun;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;
pub use studies::{Solver, Study};

/// Arguments of `epicyclic paper`.
#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Output directory (data, plots, REPORT.md).
    #[arg(long, default_value = "paper-report")]
    pub out: PathBuf,
}

/// The two torsional modes every study is run in.
pub const MODES: [AnchorMode; 2] = [AnchorMode::SunAnchored, AnchorMode::PaperCompat];

/// One solved point.
#[derive(Clone, Debug)]
pub struct Point {
    /// Study index.
    pub study: usize,
    /// Variant index.
    pub variant: usize,
    /// Mode index into [`MODES`].
    pub mode: usize,
    /// Index of the swept value.
    pub x: usize,
    /// Stage LSCs, or why the point failed.
    pub lsc: Result<[f64; 2], String>,
}

/// The default-model runs of Figs 16–19.
pub struct Histories {
    /// Exact periodic run in each mode.
    pub runs: Vec<PeriodicRun>,
    /// Accuracy check of the speed study's step at its slowest speed: (speed [r/min], exact stage-1
    /// LSC, HHT stage-1 LSC with constant stiffness and the study's Δt).
    pub speed_check: (f64, f64, f64),
}

/// Runs `epicyclic paper`.
pub fn run(args: &PaperArgs) -> Result<()> {
    let start = Instant::now();
    ensure_dir(&args.out)?;
    let base = preset("paper").context("the paper preset")?;
    let studies = studies::studies();
    let points = solve_all(&base, &studies)?;
    let histories = histories(&base, &studies)?;
    let data = args.out.join("data");
    let plots = args.out.join("plots");
    ensure_dir(&data)?;
    ensure_dir(&plots)?;
    for (k, study) in studies.iter().enumerate() {
        write_study_csv(&data, study, k, &points)?;
        plot_study(&plots, study, k, &points)?;
    }
    for (mode, run) in MODES.iter().zip(&histories.runs) {
        let dir = plots.join(format!("default_{mode:?}"));
        ensure_dir(&dir)?;
        let label = format!("paper model, {mode:?}");
        write_time_histories(&dir, &run.system, &label, &run.times_s, &run.mesh_forces_n)?;
    }
    let text = report::render(&studies, &points, &histories) + &stiffness::section(&studies, &data, &plots)?;
    let path = args.out.join("REPORT.md");
    std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    eprintln!(
        "wrote {} ({} study points in {:.2} s)",
        path.display(),
        points.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The spec of one point.
pub fn point_spec(
    base: &TrainSpec,
    study: &Study,
    variant: usize,
    mode: AnchorMode,
    x: f64,
) -> Result<TrainSpec> {
    let v = &study.variants[variant];
    let mut spec = base.clone();
    spec.anchor = mode;
    let mut sets: Vec<(String, String)> = v.base.clone();
    let value = format!("{:?}", x * study.to_file);
    sets.extend(v.paths.iter().map(|p| (p.clone(), value.clone())));
    if study.solver == Solver::HhtContactLine {
        let t = &base.teeth;
        let ratio = f64::from(t.ring) * f64::from(t.large_star) / f64::from(t.small_star);
        sets.extend(studies::speed_settings(x, ratio));
    }
    let assignments: Vec<String> = sets.iter().map(|(p, v)| format!("{p}={v}")).collect();
    Ok(spec.with_assignments(&assignments)?)
}

fn solve_all(base: &TrainSpec, studies: &[Study]) -> Result<Vec<Point>> {
    let mut jobs = Vec::new();
    for (s, study) in studies.iter().enumerate() {
        for v in 0..study.variants.len() {
            for m in 0..MODES.len() {
                for x in 0..study.x.len() {
                    jobs.push((s, v, m, x));
                }
            }
        }
    }
    // the slow time-integration points first, so that both cores stay busy to the end
    jobs.sort_by_key(|&(s, ..)| studies[s].solver != Solver::HhtContactLine);
    let mut points: Vec<Point> = jobs
        .par_iter()
        .map(|&(s, v, m, x)| {
            let study = &studies[s];
            let lsc = point_spec(base, study, v, MODES[m], study.x[x])
                .map_err(|e| format!("{e:#}"))
                .and_then(|spec| {
                    let method = match study.solver {
                        Solver::Exact => SweepMethod::Exact,
                        Solver::HhtContactLine => SweepMethod::Hht,
                    };
                    evaluate(&spec, method).map_err(|e| e.to_string())
                })
                .map(|sh: LoadSharing| [sh.stages[0].lsc, sh.stages[1].lsc]);
            Point { study: s, variant: v, mode: m, x, lsc }
        })
        .collect();
    points.sort_by_key(|p| (p.study, p.variant, p.mode, p.x));
    Ok(points)
}

fn histories(base: &TrainSpec, studies: &[Study]) -> Result<Histories> {
    let runs = MODES
        .par_iter()
        .map(|&mode| PeriodicRun::new(&TrainSpec { anchor: mode, ..base.clone() }))
        .collect::<Result<Vec<_>, _>>()
        .context("default-model runs")?;
    let speed_check = speed_check(base, studies)?;
    Ok(Histories { runs, speed_check })
}

/// The speed study's Δt at its slowest speed, with constant stiffness, against the exact solution.
fn speed_check(base: &TrainSpec, studies: &[Study]) -> Result<(f64, f64, f64)> {
    let study = studies.iter().find(|s| s.solver == Solver::HhtContactLine).context("speed study")?;
    let rpm = study.x[0];
    let mut spec = point_spec(base, study, 0, AnchorMode::SunAnchored, rpm)?;
    spec.stage1.stiffness_model = epicyclic::model::StiffnessModel::Constant;
    spec.stage2.stiffness_model = epicyclic::model::StiffnessModel::Constant;
    let exact = evaluate(&spec, SweepMethod::Exact).context("exact check point")?.stages[0].lsc;
    let hht = evaluate(&spec, SweepMethod::Hht).context("HHT check point")?.stages[0].lsc;
    Ok((rpm, exact, hht))
}

/// Points of one study, variant and mode, in x order.
pub fn series(points: &[Point], study: usize, variant: usize, mode: usize) -> Vec<&Point> {
    points.iter().filter(|p| p.study == study && p.variant == variant && p.mode == mode).collect()
}

fn write_study_csv(dir: &Path, study: &Study, k: usize, points: &[Point]) -> Result<()> {
    let path = dir.join(format!("{}.csv", study.id));
    let mut w = csv::Writer::from_path(&path).with_context(|| format!("creating {}", path.display()))?;
    let x_col = format!("{} [{}]", study.x_label, study.x_unit);
    w.write_record(["variant", "mode", &x_col, "stage1_lsc", "stage2_lsc", "error"])?;
    for p in points.iter().filter(|p| p.study == k) {
        let (a, b, e) = match &p.lsc {
            Ok([a, b]) => (format!("{a:.9}"), format!("{b:.9}"), String::new()),
            Err(e) => (String::new(), String::new(), e.clone()),
        };
        let mode = format!("{:?}", MODES[p.mode]);
        w.write_record([&study.variants[p.variant].name, &mode, &format!("{:e}", study.x[p.x]), &a, &b, &e])?;
    }
    w.flush().with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

fn plot_study(dir: &Path, study: &Study, k: usize, points: &[Point]) -> Result<()> {
    for (v, variant) in study.variants.iter().enumerate() {
        let title = format!("{} ({}): {}", study.title, study.source, variant.name);
        let mut chart = LineChart::new(
            &title,
            Axis::new(study.x_label, study.x_unit),
            Axis::new("stage load-sharing coefficient", "–"),
        );
        for (m, mode) in MODES.iter().enumerate() {
            for stage in 0..2 {
                let pts: Vec<(f64, f64)> = series(points, k, v, m)
                    .iter()
                    .filter_map(|p| p.lsc.as_ref().ok().map(|l| (study.x[p.x], l[stage])))
                    .collect();
                let s = Series::line(&format!("{mode:?}, stage {}", stage + 1), pts.clone());
                chart.push(if m == 0 { s } else { s.dashed() });
                chart.push(Series::markers("", pts));
            }
        }
        if let Some(paper) = &study.paper_values {
            for (stage, vals) in paper.iter().enumerate() {
                if !vals.is_empty() {
                    let pts = study.x.iter().copied().zip(vals.iter().copied()).collect();
                    chart.push(Series::markers(&format!("paper, stage {}", stage + 1), pts));
                }
            }
        }
        chart.write(&dir.join(format!("{}_{}", study.id, v + 1)))?;
    }
    if study.variants.len() > 1 {
        plot_overview(dir, study, k, points)?;
    }
    Ok(())
}

/// All variants of a study on one chart (as the paper draws them): stage-1 LSC in `SunAnchored`
/// (solid) and `PaperCompat` (dashed) for each variant.
fn plot_overview(dir: &Path, study: &Study, k: usize, points: &[Point]) -> Result<()> {
    let title = format!("{} ({}), stage 1", study.title, study.source);
    let mut chart = LineChart::new(
        &title,
        Axis::new(study.x_label, study.x_unit),
        Axis::new("stage-1 load-sharing coefficient", "–"),
    );
    for (m, mode) in MODES.iter().enumerate() {
        for (v, variant) in study.variants.iter().enumerate() {
            let pts: Vec<(f64, f64)> = series(points, k, v, m)
                .iter()
                .filter_map(|p| p.lsc.as_ref().ok().map(|l| (study.x[p.x], l[0])))
                .collect();
            let s = Series::line(&format!("{}, {mode:?}", variant.name), pts.clone());
            chart.push(if m == 0 { s } else { s.dashed() });
            chart.push(Series::markers("", pts));
        }
    }
    chart.write(&dir.join(format!("{}_all", study.id)))?;
    Ok(())
}
