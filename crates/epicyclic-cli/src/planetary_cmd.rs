//! `run` and `modes` for models in the topology form (PLANETARY.md): load sharing per mesh group,
//! modes with their classes (rigid-body modes at 0 Hz), and the Campbell diagram against speed
//! with the excitation lines of §6.3 and §9.4.
//!
//! Units at this edge: r/min for speeds, Hz for frequencies; JSON keys carry the unit.

use crate::input::{InputError, ModelArgs};
use crate::output::{ensure_dir, print_stdout, write_time_series, TimeSeriesWriter};
use crate::plot::{Axis, LineChart, Series};
use anyhow::{Context, Result};
use epicyclic::assembly::{assemble_topology, System};
use epicyclic::modal::{
    mesh_harmonic_selection, train_modes, CampbellLine, GroupSelection, TrainModeClass, TrainModes,
};
use epicyclic::model::{Topology, TopologySpec};
use epicyclic::planetary_summary::PlanetarySummary;
use epicyclic::solve::{Decimate, NullObserver, Observer};
use epicyclic::{PlanetaryPeriodic, PlanetarySimulationRun, RunOptions};
use serde::Serialize;
use std::f64::consts::TAU;
use std::path::Path;

fn rpm(w: f64) -> f64 {
    w * 60.0 / TAU
}

/// Validates with exit code 2 on bad input, printing warnings.
pub fn validate(spec: &TopologySpec) -> Result<Topology> {
    let topo = spec.validate().map_err(|e| InputError(e.to_string()))?;
    for w in &topo.warnings {
        eprintln!("warning: {w}");
    }
    Ok(topo)
}

/// `epicyclic run` of a topology model.
pub fn run(args: &crate::run_cmd::RunArgs, spec: &TopologySpec) -> Result<()> {
    let topo = validate(spec)?;
    let options = RunOptions { samples_per_fastest_period: args.samples_per_fastest_period };
    let run = PlanetaryPeriodic::of(topo, options).map_err(pipeline_error("periodic steady state"))?;
    let report = PlanetarySummary::of_periodic(args.model.label(), &run);
    crate::input::print_warnings(&report.warnings);
    let text = serde_json::to_string_pretty(&report).context("serialising the report")?;
    if let Some(dir) = &args.out {
        ensure_dir(dir)?;
        write_time_series(&dir.join("timeseries.csv"), run.system(), run.times_s(), run.mesh_forces_n())?;
        std::fs::write(dir.join("summary.json"), &text).context("writing summary.json")?;
        if args.plot {
            let kind = match run {
                PlanetaryPeriodic::Exact(_) => "exact periodic",
                PlanetaryPeriodic::TimeVarying(_) => "periodic, time-varying stiffness",
            };
            let label = format!("{} ({kind})", args.model.label());
            crate::history_plot::write_time_histories(
                dir,
                run.system(),
                &label,
                run.times_s(),
                run.mesh_forces_n(),
            )?;
        }
    }
    if args.format == crate::run_cmd::Format::Json {
        return print_stdout(&format!("{text}\n"));
    }
    print_stdout(&run_table(&report))
}

/// A library error as the CLI reports it: bad input (an invalid model, a train that is not
/// anchored) exits 2, anything else is a failure of `what`.
fn pipeline_error(what: &'static str) -> impl Fn(epicyclic::Error) -> anyhow::Error {
    move |e| match e {
        epicyclic::Error::Assembly(a) => anyhow::Error::new(InputError(a.to_string())),
        epicyclic::Error::Model(m) => anyhow::Error::new(InputError(m.to_string())),
        other => anyhow::Error::new(other).context(what),
    }
}

fn run_table(r: &PlanetarySummary) -> String {
    let mut s = format!(
        "model {} — {} ({} DOFs), carrier {:.2} r/min\n",
        r.model, r.method, r.dofs, r.carrier_speed_rpm
    );
    if let (Some((t0, t1)), Some(n)) = (r.window_s, r.samples) {
        s += &format!("window {t0:.4}–{t1:.4} s, {n} samples\n");
    }
    if let Some(outcome) = &r.solver {
        let st = &outcome.stats;
        s += &format!(
            "solver: {:?} at t = {:.4} s — {} steps accepted, {} rejected, {} factorisations, {:.3} s wall\n",
            outcome.stop,
            st.t_final_s,
            st.accepted_steps,
            st.rejected_steps,
            st.factorizations,
            st.wall_time_s
        );
    }
    let Some(sharing) = r.sharing else {
        return s + &format!(
            "load sharing UNDEFINED: {}\n",
            r.sharing_error.as_deref().unwrap_or("no samples")
        );
    };
    for g in &sharing.stages {
        let per: Vec<String> = g.star_max.iter().map(|v| format!("{v:.6}")).collect();
        s += &format!("  group {:<12} LSC {:.7}   planets (max) {}\n", g.name, g.lsc, per.join(" "));
    }
    for p in r.pin_loads.unwrap_or_default() {
        let per: Vec<String> = p.planet_max.iter().map(|v| format!("{v:.6}")).collect();
        let label = format!("set {}", p.set);
        s += &format!("  pins  {label:<12} LSC {:.7}   planets (max) {}\n", p.lsc, per.join(" "));
    }
    s
}

/// `epicyclic simulate` of a topology model: HHT-α or Dormand–Prince on the System with the
/// carrier-frame terms, the time series streamed to `--out DIR/timeseries.csv`, load sharing per
/// mesh group over the window.
pub fn simulate(
    args: &crate::simulate_cmd::SimulateArgs,
    spec: &TopologySpec,
    request: &epicyclic::SimulationRequest,
) -> Result<()> {
    let (topo, system, settings, config) =
        PlanetarySimulationRun::prepare(spec, request).map_err(|e| match e {
            epicyclic::Error::Model(m) => anyhow::Error::new(InputError(m.to_string())),
            other => anyhow::Error::new(other).context("preparing the time integration"),
        })?;
    crate::input::print_warnings(&topo.warnings);
    if let Some(dir) = &args.out {
        ensure_dir(dir)?;
    }
    let result = {
        let mut writer = match &args.out {
            Some(dir) => Some(Decimate::new(
                TimeSeriesWriter::create(&dir.join("timeseries.csv"), &system)?,
                args.decimate as usize,
            )),
            None => None,
        };
        let mut progress = crate::simulate_cmd::Progress::new(config.t_end_s);
        let result = {
            let mut observer: (&mut dyn Observer, &mut crate::simulate_cmd::Progress) = match writer.as_mut()
            {
                Some(w) => (w, &mut progress),
                None => (&mut NullObserver, &mut progress),
            };
            PlanetarySimulationRun::of(topo, system.clone(), settings, config, &mut observer)
        };
        progress.finish();
        if let Some(w) = writer {
            w.inner.finish()?;
        }
        result
    };
    let run = result.map_err(pipeline_error("time integration"))?;
    let report = PlanetarySummary::simulation(args.model.label(), &run);
    for w in report.warnings.iter().skip(run.topology.warnings.len()) {
        eprintln!("warning: {w}");
    }
    let text = serde_json::to_string_pretty(&report).context("serialising the report")?;
    if let Some(dir) = &args.out {
        std::fs::write(dir.join("summary.json"), &text).context("writing summary.json")?;
        if args.plot {
            let label = format!("{} ({})", args.model.label(), report.method);
            crate::history_plot::write_time_histories(
                dir,
                &run.system,
                &label,
                &run.trajectory.times_s,
                &run.trajectory.mesh_forces_n,
            )?;
        }
    }
    if args.format == crate::run_cmd::Format::Json {
        return print_stdout(&format!("{text}\n"));
    }
    print_stdout(&run_table(&report))
}

#[derive(Serialize)]
struct ModeRow {
    mode: usize,
    frequency_hz: f64,
    multiplicity: usize,
    class: TrainModeClass,
    #[serde(skip_serializing_if = "Option::is_none")]
    whirl: Option<epicyclic::modal::Whirl>,
}

#[derive(Serialize)]
struct ClassRow {
    class: TrainModeClass,
    groups: usize,
    modes: usize,
}

#[derive(Serialize)]
struct ModesReport {
    model: String,
    dofs: usize,
    carrier_speed_rpm: f64,
    rigid_body_modes: usize,
    classes: Vec<ClassRow>,
    modes: Vec<ModeRow>,
    /// PLANETARY §9.4: which mode class each mesh harmonic of each toothed group excites
    /// (absent for lumped meshes, which have no mesh cycle).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    mesh_harmonics: Vec<GroupSelection>,
}

/// Mesh harmonics l = 1..=this in the selection report (the library's).
const SELECTION_HARMONICS: u32 = epicyclic::modal::REPORTED_MESH_HARMONICS;

fn modes_report(label: String, system: &System, m: &TrainModes, count: usize) -> ModesReport {
    let mut classes: Vec<ClassRow> = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for mode in &m.modes {
        let first = seen.insert(mode.group);
        match classes.iter_mut().find(|c| c.class == mode.class) {
            Some(c) => {
                c.modes += 1;
                c.groups += usize::from(first);
            }
            None => classes.push(ClassRow { class: mode.class, groups: 1, modes: 1 }),
        }
    }
    ModesReport {
        model: label,
        dofs: system.dof_count(),
        carrier_speed_rpm: rpm(m.carrier_speed_rad_per_s),
        rigid_body_modes: m.rigid_body,
        classes,
        modes: m
            .modes
            .iter()
            .take(count)
            .map(|x| ModeRow {
                mode: x.index + 1,
                frequency_hz: x.frequency_hz(),
                multiplicity: x.multiplicity,
                class: x.class,
                whirl: x.whirl,
            })
            .collect(),
        mesh_harmonics: mesh_harmonic_selection(system, SELECTION_HARMONICS),
    }
}

/// The selection report as text lines: one per group, the class of each harmonic.
fn selection_table(groups: &[GroupSelection]) -> String {
    let mut s = String::new();
    if !groups.is_empty() {
        s += "  mesh harmonics excite (PLANETARY §9.4):\n";
    }
    for g in groups {
        let row: Vec<String> =
            g.harmonics.iter().map(|h| format!("{}× {}", h.harmonic, h.class.label())).collect();
        s += &format!("    {:<12} {}\n", g.group, row.join(", "));
    }
    s
}

/// The Campbell request MIN:MAX:COUNT [r/min of the input, or of the carrier without input].
pub fn parse_campbell(text: &str) -> Result<(f64, f64, usize)> {
    let bad = || {
        InputError(format!("--campbell = {text}: expected MIN:MAX:COUNT in r/min with MIN < MAX and COUNT ≥ 2, e.g. 0:3000:31"))
    };
    let parts: Vec<&str> = text.split(':').collect();
    let [lo, hi, n] = parts.as_slice() else { return Err(bad().into()) };
    let (lo, hi, n): (f64, f64, usize) =
        (lo.parse().map_err(|_| bad())?, hi.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
    if !(lo.is_finite() && hi.is_finite() && lo < hi && n >= 2) {
        return Err(bad().into());
    }
    Ok((lo, hi, n))
}

/// `epicyclic modes` of a topology model.
pub fn modes(model: &ModelArgs, spec: &TopologySpec, opts: &crate::modes::ModesOptions) -> Result<()> {
    let topo = validate(spec)?;
    let system = assemble_topology(&topo);
    let m = train_modes(&system).context("modal analysis")?;
    let count = opts.count.unwrap_or(m.modes.len()).min(m.modes.len());
    let report = modes_report(model.label(), &system, &m, count);
    let text = serde_json::to_string_pretty(&report).context("serialising the report")?;
    if let Some(dir) = opts.out {
        ensure_dir(dir)?;
        std::fs::write(dir.join("modes.json"), &text).context("writing modes.json")?;
    }
    if let Some(c) = opts.campbell {
        let (lo, hi, n) = parse_campbell(c)?;
        let dir = opts
            .out
            .ok_or_else(|| InputError("--campbell needs --out DIR for the CSV (and the plot)".into()))?;
        campbell(dir, &model.label(), &topo, (lo, hi, n), opts.plot)?;
    }
    if opts.json {
        return print_stdout(&format!("{text}\n"));
    }
    let mut s = format!(
        "model {} — {} DOFs, carrier {:.2} r/min, {} rigid-body mode(s)\n",
        report.model, report.dofs, report.carrier_speed_rpm, report.rigid_body_modes
    );
    s += "  mode  frequency [Hz]  mult  class\n";
    for r in &report.modes {
        let class = serde_json::to_string(&r.class).unwrap_or_default();
        s += &format!(
            "  {:>4}  {:>14.3}  {:>4}  {}\n",
            r.mode,
            r.frequency_hz,
            r.multiplicity,
            class.trim_matches('"')
        );
    }
    s += &selection_table(&report.mesh_harmonics);
    print_stdout(&s)
}

/// The colour of a mesh line by the mode class it excites (§9.4), lighter for higher harmonics;
/// of a body line by its place.
fn line_color(line: &CampbellLine, body: usize) -> (u8, u8, u8) {
    use epicyclic::gear::phasing::ExcitedClass::*;
    const BODIES: [(u8, u8, u8); 4] = [(255, 127, 14), (23, 190, 207), (188, 189, 34), (127, 127, 127)];
    let base = match (line.harmonic, line.class) {
        (0, _) => return BODIES[body % BODIES.len()],
        (_, Some(Rotational)) => (214, 39, 40),
        (_, Some(Translational)) => (44, 160, 44),
        (_, Some(Planet)) => (148, 103, 189),
        (_, Some(Mixed)) => (140, 86, 75),
        (_, None) => (90, 90, 90),
    };
    // mix with white: 0 % for l = 1 up to 48 % for l = 5
    let white = 0.12 * f64::from(line.harmonic.saturating_sub(1).min(4));
    let mix = |c: u8| (f64::from(c) + (255.0 - f64::from(c)) * white).round() as u8;
    (mix(base.0), mix(base.1), mix(base.2))
}

/// The dash of a line by its harmonic: long dashes for l = 1 down to dots for l = 5; body lines
/// dash-gap evenly.
fn line_dash(harmonic: u32) -> (u32, u32) {
    match harmonic {
        0 => (6, 6),
        1 => (18, 5),
        2 => (11, 5),
        3 => (7, 5),
        4 => (4, 5),
        _ => (2, 5),
    }
}

fn campbell(
    dir: &Path,
    label: &str,
    topo: &Topology,
    (lo, hi, n): (f64, f64, usize),
    plot: bool,
) -> Result<()> {
    let speeds_rpm = epicyclic::modal::speed_grid(lo, hi, n);
    let speeds: Vec<f64> = speeds_rpm.iter().map(|s| s * TAU / 60.0).collect();
    let d = epicyclic::modal::campbell(topo, &speeds)
        .map_err(|e| anyhow::anyhow!("modes at {} r/min: {}", rpm(e.speed_rad_per_s), e.source))?;
    let modes = d.frequencies_hz.first().map_or(0, Vec::len);
    let mut csv = String::from("speed_rpm,carrier_speed_rpm");
    for r in 0..modes {
        csv += &format!(",mode_{}_hz", r + 1);
    }
    csv.push('\n');
    for ((speed, carrier), row) in speeds_rpm.iter().zip(&d.carrier_speeds_rad_per_s).zip(&d.frequencies_hz) {
        csv += &format!("{speed},{}", rpm(*carrier));
        for f in row {
            csv += &format!(",{f}");
        }
        csv.push('\n');
    }
    std::fs::write(dir.join("campbell.csv"), &csv).context("writing campbell.csv")?;
    let mut lcsv = String::from("excitation,order_hz_per_rpm\n");
    for l in &d.lines {
        lcsv += &format!("{},{}\n", l.name, l.order / 60.0);
    }
    std::fs::write(dir.join("campbell_lines.csv"), &lcsv).context("writing campbell_lines.csv")?;
    if plot {
        let reference = if d.reference_is_input { "input speed" } else { "carrier speed" };
        let top = d.frequencies_hz.iter().flatten().copied().fold(0.0, f64::max) * 1.05;
        let mut chart = LineChart::new(
            &format!("Campbell diagram — model `{label}`"),
            Axis::new(reference, "r/min").with_range(lo, hi),
            Axis::new("frequency", "Hz").with_range(0.0, top.max(1.0)),
        );
        for r in 0..modes {
            let pts = speeds_rpm.iter().zip(&d.frequencies_hz).map(|(s, row)| (*s, row[r])).collect();
            let name = if r == 0 { "modes" } else { "" };
            chart.push(Series::line(name, pts).colored((31, 119, 180)));
        }
        let mut bodies = 0;
        for l in &d.lines {
            let color = line_color(l, bodies);
            bodies += usize::from(l.harmonic == 0);
            let (dash, gap) = line_dash(l.harmonic);
            chart.push(
                Series::line(&l.name, vec![(lo, l.order * lo / 60.0), (hi, l.order * hi / 60.0)])
                    .dashed_as(dash, gap)
                    .colored(color),
            );
        }
        chart.write(&dir.join("campbell"))?;
    }
    Ok(())
}
