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
use epicyclic::modal::{mesh_harmonic_selection, train_modes, GroupSelection, TrainModeClass, TrainModes};
use epicyclic::model::topology::MemberKind;
use epicyclic::model::{Topology, TopologySpec};
use epicyclic::planetary_summary::PlanetarySummary;
use epicyclic::solve::{Decimate, NullObserver, Observer};
use epicyclic::{PlanetaryRun, PlanetarySimulationRun, RunOptions};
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
    let run = PlanetaryRun::of(topo, options).map_err(pipeline_error("exact periodic solution"))?;
    let report = PlanetarySummary::periodic(args.model.label(), &run);
    crate::input::print_warnings(&report.warnings);
    let text = serde_json::to_string_pretty(&report).context("serialising the report")?;
    if let Some(dir) = &args.out {
        ensure_dir(dir)?;
        write_time_series(
            &dir.join("timeseries.csv"),
            &run.system,
            &run.steady.times_s,
            &run.steady.mesh_forces_n,
        )?;
        std::fs::write(dir.join("summary.json"), &text).context("writing summary.json")?;
        if args.plot {
            let label = format!("{} (exact periodic)", args.model.label());
            crate::history_plot::write_time_histories(
                dir,
                &run.system,
                &label,
                &run.steady.times_s,
                &run.steady.mesh_forces_n,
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

/// Mesh harmonics l = 1..=this in the selection report.
const SELECTION_HARMONICS: u32 = 5;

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

/// One excitation line of the Campbell diagram: frequency = order × reference speed.
struct Line {
    name: String,
    order: f64,
}

/// §6.3 (rotation of each body relative to the carrier, the housing at −Ω_c) and §9.4 (mesh
/// harmonics l ω_m, ω_m = z_h |Ω_h − Ω_c|) per unit reference speed.
fn excitation_lines(topo: &Topology, selection: &[GroupSelection]) -> Vec<Line> {
    let k = &topo.kinematics;
    let set = &topo.planet_sets[0];
    let c = k.member_ratio[set.carrier];
    let mut out = vec![Line { name: "carrier 1×".into(), order: c.abs() }];
    for (j, m) in topo.members.iter().enumerate() {
        if m.kind == MemberKind::Carrier {
            continue;
        }
        let rel = (k.member_ratio[j] - c).abs();
        if rel > 0.0 {
            out.push(Line { name: format!("{} 1×", m.name), order: rel });
        }
        if let Some(z) = m.teeth {
            // the class each harmonic excites (§9.4), from the group of this gear
            let group = selection.iter().find(|g| g.group.starts_with(&format!("{}–", m.name)));
            for l in 1..=SELECTION_HARMONICS {
                let class = group
                    .and_then(|g| g.harmonics.iter().find(|h| h.harmonic == l))
                    .map_or(String::new(), |h| format!(" ({})", h.class.label()));
                out.push(Line {
                    name: format!("mesh {} {l}×{class}", m.name),
                    order: f64::from(l) * f64::from(z) * rel,
                });
            }
        }
    }
    let planet = (k.planet_ratio[0] - c).abs();
    if planet > 0.0 {
        out.push(Line { name: "planet 1×".into(), order: planet });
    }
    out.retain(|l| l.order > 0.0);
    out
}

fn campbell(
    dir: &Path,
    label: &str,
    topo: &Topology,
    (lo, hi, n): (f64, f64, usize),
    plot: bool,
) -> Result<()> {
    let mut rows = Vec::with_capacity(n);
    for i in 0..n {
        let speed = lo + (hi - lo) * i as f64 / (n - 1) as f64;
        let t = topo.at_speed(speed * TAU / 60.0);
        let m = train_modes(&assemble_topology(&t)).with_context(|| format!("modes at {speed} r/min"))?;
        rows.push((speed, rpm(t.carrier_speed_rad_per_s(0)), m));
    }
    let modes = rows[0].2.modes.len();
    let mut csv = String::from("speed_rpm,carrier_speed_rpm");
    for r in 0..modes {
        csv += &format!(",mode_{}_hz", r + 1);
    }
    csv.push('\n');
    for (speed, carrier, m) in &rows {
        csv += &format!("{speed},{carrier}");
        for x in &m.modes {
            csv += &format!(",{}", x.frequency_hz());
        }
        csv.push('\n');
    }
    std::fs::write(dir.join("campbell.csv"), &csv).context("writing campbell.csv")?;
    let lines =
        excitation_lines(topo, &mesh_harmonic_selection(&assemble_topology(topo), SELECTION_HARMONICS));
    let mut lcsv = String::from("excitation,order_hz_per_rpm\n");
    for l in &lines {
        lcsv += &format!("{},{}\n", l.name, l.order / 60.0);
    }
    std::fs::write(dir.join("campbell_lines.csv"), &lcsv).context("writing campbell_lines.csv")?;
    if plot {
        let reference = if topo.members.iter().any(|m| m.role == epicyclic::model::topology::RoleKind::Input)
        {
            "input speed"
        } else {
            "carrier speed"
        };
        let top =
            rows.iter().flat_map(|(_, _, m)| m.modes.iter().map(|x| x.frequency_hz())).fold(0.0, f64::max)
                * 1.05;
        let mut chart = LineChart::new(
            &format!("Campbell diagram — model `{label}`"),
            Axis::new(reference, "r/min").with_range(lo, hi),
            Axis::new("frequency", "Hz").with_range(0.0, top.max(1.0)),
        );
        for r in 0..modes {
            let pts = rows.iter().map(|(s, _, m)| (*s, m.modes[r].frequency_hz())).collect();
            let name = if r == 0 { "modes" } else { "" };
            chart.push(Series::line(name, pts).colored((31, 119, 180)));
        }
        for l in &lines {
            chart.push(
                Series::line(&l.name, vec![(lo, l.order * lo / 60.0), (hi, l.order * hi / 60.0)])
                    .dashed()
                    .colored((127, 127, 127)),
            );
        }
        chart.write(&dir.join("campbell"))?;
    }
    Ok(())
}
