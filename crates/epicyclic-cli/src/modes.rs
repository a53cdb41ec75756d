//! `epicyclic modes`: natural frequencies, multiplicities and classes of the modes, their damping
//! and strain-energy shares, and the Campbell-style resonance map (MODEL.md §8.4, §1.1).
//!
//! Units at this edge: Hz for frequencies, r/min for speeds, ms for decay times in the table,
//! percent for energy shares in the table; files keep SI fractions except the `*_hz` and `*_rpm`
//! fields. Modes are numbered from 1 here (the library counts from 0).

use crate::input::{InputError, ModelArgs};
use crate::output::ensure_dir;
use crate::plot::{Axis, LineChart, Series};
use crate::run_cmd::Format;
use anyhow::{Context, Result};
use clap::Args;
use epicyclic::assembly::{assemble, System};
use epicyclic::modal::{
    train_excitations, EnergyShares, ExcitationKind, ModalAnalysis, MotionShares, ResonanceMap,
};
use epicyclic::model::GearTrain;
use serde::Serialize;
use std::f64::consts::TAU;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Harmonics of the rotation and mesh frequencies drawn on the resonance map.
const HARMONICS: u32 = 3;

/// Mesh lines: stage 1 in blues, stage 2 in reds/oranges (1×, 2×, 3×).
const MESH_COLORS: [(u8, u8, u8); 6] =
    [(31, 119, 180), (23, 190, 207), (44, 160, 44), (214, 39, 40), (255, 127, 14), (148, 103, 189)];
/// Rotation lines (dashed, all harmonics of one rotor in one colour): ring, stars, sun.
const ROTOR_COLORS: [(u8, u8, u8); 3] = [(127, 127, 127), (140, 86, 75), (227, 119, 194)];

/// Arguments of `epicyclic modes`.
#[derive(Args, Debug)]
pub struct ModesArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Number of modes to list and write, lowest first (default: all).
    #[arg(long, value_name = "K")]
    count: Option<usize>,
    /// What to print on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Directory for modes.csv, mode_shapes.csv, crossings.csv and modes.json.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Also draw the resonance map as resonance_map.png and resonance_map.svg in --out.
    #[arg(long, requires = "out")]
    plot: bool,
    /// Top of the resonance map [r/min]. Default: where the fastest 1× mesh line reaches 1.5 times
    /// the lowest natural frequency (and at least 1.2 times the operating speed).
    #[arg(long, value_name = "X")]
    speed_max_rpm: Option<f64>,
    /// Campbell diagram of a planetary (topology) model: MIN:MAX:COUNT speeds in r/min of the
    /// input (of the carrier when no member is an input); writes campbell.csv (and campbell.png /
    /// .svg with --plot) into --out.
    #[arg(long, value_name = "MIN:MAX:COUNT")]
    campbell: Option<String>,
}

/// What the planetary path needs of the `modes` arguments.
pub struct ModesOptions<'a> {
    /// Number of modes to list.
    pub count: Option<usize>,
    /// Output directory.
    pub out: Option<&'a Path>,
    /// Draw plots.
    pub plot: bool,
    /// JSON on stdout.
    pub json: bool,
    /// Campbell request.
    pub campbell: Option<&'a str>,
}

/// Runs `epicyclic modes`.
pub fn run(args: &ModesArgs) -> Result<()> {
    if let Some(spec) = args.model.topology()? {
        if args.count == Some(0) {
            return Err(InputError("--count must be at least 1".into()).into());
        }
        let opts = ModesOptions {
            count: args.count,
            out: args.out.as_deref(),
            plot: args.plot,
            json: args.format == Format::Json,
            campbell: args.campbell.as_deref(),
        };
        return crate::planetary_cmd::modes(&args.model, &spec, &opts);
    }
    if args.campbell.is_some() {
        return Err(InputError(
            "--campbell needs a planetary (topology) model; star models use the resonance map (--plot)"
                .into(),
        )
        .into());
    }
    let (_, train) = args.model.load()?;
    let system = assemble(&train).map_err(|e| InputError(e.to_string()))?;
    let analysis = ModalAnalysis::new(&system).context("modal analysis")?;
    let map = resonance_map(args, &train, &system, &analysis)?;
    let count = match args.count {
        Some(0) => return Err(InputError("--count must be at least 1".into()).into()),
        Some(k) => k.min(analysis.modes.len()),
        None => analysis.modes.len(),
    };
    let report = Report::new(args.model.label(), &train, &analysis, &map, count);
    if let Some(dir) = &args.out {
        ensure_dir(dir)?;
        write_files(dir, &report, &system, &analysis)?;
        if args.plot {
            plot_map(&dir.join("resonance_map"), &report)?;
        }
    }
    match args.format {
        Format::Json => crate::output::print_stdout(&format!(
            "{}\n",
            serde_json::to_string_pretty(&report).context("serialising the report")?
        ))?,
        Format::Table => report.print_table(&mut std::io::stdout().lock())?,
    }
    Ok(())
}

fn resonance_map(
    args: &ModesArgs,
    train: &GearTrain,
    system: &System,
    analysis: &ModalAnalysis,
) -> Result<ResonanceMap> {
    let excitations = train_excitations(train, system, HARMONICS, HARMONICS);
    let operating = train.input_speed_rad_per_s.abs();
    let top = match args.speed_max_rpm {
        Some(rpm) if rpm > 0.0 && rpm.is_finite() => rpm * TAU / 60.0,
        Some(rpm) => {
            return Err(InputError(format!("--speed-max-rpm = {rpm} r/min: must be > 0 and finite")).into())
        }
        None => {
            let lowest = analysis.groups.first().map_or(0.0, |g| g.natural_frequency_rad_per_s);
            ResonanceMap::speed_reaching(&excitations, 1.5 * lowest).unwrap_or(0.0).max(1.2 * operating)
        }
    };
    ResonanceMap::new(analysis, excitations, operating, top).map_err(|e| InputError(e.to_string()).into())
}

fn rpm(rad_per_s: f64) -> f64 {
    rad_per_s * 60.0 / TAU
}

fn hz(rad_per_s: f64) -> f64 {
    rad_per_s / TAU
}

/// The machine-readable result (stdout JSON and modes.json).
#[derive(Serialize)]
struct Report {
    model: String,
    stars: usize,
    anchor: String,
    dofs: usize,
    /// Slowest decay time constant of all state-space eigenvalues [s].
    slowest_decay_time_constant_s: Option<f64>,
    min_damping_ratio: Option<f64>,
    classes: Vec<ClassCount>,
    modes: Vec<ModeRow>,
    resonance: MapReport,
    warnings: Vec<String>,
}

#[derive(Serialize)]
struct ClassCount {
    class: &'static str,
    groups: usize,
    modes: usize,
}

#[derive(Serialize)]
struct ModeRow {
    mode: usize,
    frequency_hz: f64,
    multiplicity: usize,
    group: usize,
    class: &'static str,
    damping_ratio: Option<f64>,
    damped_frequency_hz: Option<f64>,
    decay_time_constant_s: Option<f64>,
    /// Fraction of the matched damped eigenvector in this mode's group (1 = clean match).
    damping_overlap: Option<f64>,
    energy: EnergyShares,
    motion: MotionShares,
}

#[derive(Serialize)]
struct MapReport {
    speed_max_rpm: f64,
    operating_speed_rpm: f64,
    excitations: Vec<ExcitationRow>,
    crossings: Vec<CrossingRow>,
}

#[derive(Serialize)]
struct ExcitationRow {
    name: String,
    source: String,
    harmonic: u32,
    /// Excitation frequency per input speed (ω_e / Ω_I).
    order: f64,
    frequency_at_operating_speed_hz: f64,
}

#[derive(Serialize)]
struct CrossingRow {
    speed_rpm: f64,
    mode: usize,
    multiplicity: usize,
    frequency_hz: f64,
    excitation: String,
}

impl Report {
    fn new(
        model: String,
        train: &GearTrain,
        analysis: &ModalAnalysis,
        map: &ResonanceMap,
        count: usize,
    ) -> Self {
        let classes = analysis
            .class_counts()
            .into_iter()
            .map(|(class, groups, modes)| ClassCount { class: class.label(), groups, modes })
            .collect();
        let modes = analysis.modes.iter().take(count).map(mode_row).collect();
        Self {
            model,
            stars: train.star_count(),
            anchor: format!("{:?}", train.anchor),
            dofs: analysis.modes.len(),
            slowest_decay_time_constant_s: analysis.slowest_decay_time_constant_s(),
            min_damping_ratio: analysis.min_damping_ratio(),
            classes,
            modes,
            resonance: map_report(map),
            warnings: train.warnings.clone(),
        }
    }

    fn print_table(&self, out: &mut impl Write) -> Result<()> {
        writeln!(
            out,
            "epicyclic — modal analysis — model `{}` (N = {}, {}, {} DOF)\n",
            self.model, self.stars, self.anchor, self.dofs
        )?;
        writeln!(
            out,
            "{:>4} {:>12} {:>2}  {:<16} {:>7} {:>8}  {:>6} {:>6} {:>6} {:>6} {:>6}",
            "mode", "f [Hz]", "×", "class", "ζ", "τ [ms]", "mesh1", "mesh2", "supp", "coupl", "shaft"
        )?;
        let mut weak = false;
        for m in &self.modes {
            weak |= m.damping_overlap.is_some_and(|o| o < 0.9);
            print_mode_row(out, m)?;
        }
        writeln!(out, "{:>58}strain energy [%]", "")?;
        if weak {
            writeln!(out, "* heavily damped: damping couples this mode with others (overlap < 0.9); ζ and τ belong to the damped mode matched to it")?;
        }
        let classes: Vec<String> =
            self.classes.iter().map(|c| format!("{} {} ({} modes)", c.groups, c.class, c.modes)).collect();
        writeln!(out, "\ngroups: {}", classes.join(", "))?;
        if let (Some(tau), Some(zeta)) = (self.slowest_decay_time_constant_s, self.min_damping_ratio) {
            writeln!(
                out,
                "slowest decay time constant {:.3} ms, smallest damping ratio {:.4}",
                tau * 1e3,
                zeta
            )?;
        }
        self.print_crossings(out)?;
        for w in &self.warnings {
            writeln!(out, "warning: {w}")?;
        }
        Ok(())
    }

    fn print_crossings(&self, out: &mut impl Write) -> Result<()> {
        let r = &self.resonance;
        writeln!(
            out,
            "\nresonance map 0–{:.1} r/min (operating {:.1} r/min): {} crossings",
            r.speed_max_rpm,
            r.operating_speed_rpm,
            r.crossings.len()
        )?;
        if r.crossings.is_empty() {
            return Ok(());
        }
        writeln!(out, "{:>12} {:>7} {:>12}  excitation", "speed [r/min]", "mode", "f [Hz]")?;
        for c in &r.crossings {
            let modes = mode_span(c.mode, c.multiplicity);
            writeln!(out, "{:>12.2} {:>8} {:>12.2}  {}", c.speed_rpm, modes, c.frequency_hz, c.excitation)?;
        }
        Ok(())
    }
}

fn print_mode_row(out: &mut impl Write, m: &ModeRow) -> Result<()> {
    let pct = |v: f64| format!("{:.1}", 100.0 * v);
    let stage = |s: usize| pct(m.energy.mesh_by_stage.get(s).copied().unwrap_or(0.0));
    let zeta = m.damping_ratio.map_or("–".to_string(), |z| format!("{z:.4}"));
    let tau = m.decay_time_constant_s.map_or("–".to_string(), |t| format!("{:.4}", t * 1e3));
    let mark = if m.damping_overlap.is_some_and(|o| o < 0.9) { "*" } else { " " };
    writeln!(
        out,
        "{:>4} {:>12.3} {:>2}  {:<16} {:>7}{mark}{:>8}  {:>6} {:>6} {:>6} {:>6} {:>6}",
        m.mode,
        m.frequency_hz,
        m.multiplicity,
        m.class,
        zeta,
        tau,
        stage(0),
        stage(1),
        pct(m.energy.supports),
        pct(m.energy.couplings),
        pct(m.energy.shafts)
    )?;
    Ok(())
}

/// `4` or `2–3` (1-based mode numbers of a group).
fn mode_span(first: usize, multiplicity: usize) -> String {
    if multiplicity > 1 {
        format!("{}–{}", first, first + multiplicity - 1)
    } else {
        first.to_string()
    }
}

fn mode_row(m: &epicyclic::modal::Mode) -> ModeRow {
    ModeRow {
        mode: m.index + 1,
        frequency_hz: hz(m.natural_frequency_rad_per_s),
        multiplicity: m.multiplicity,
        group: m.group + 1,
        class: m.class.label(),
        damping_ratio: m.damping.map(|d| d.damping_ratio),
        damped_frequency_hz: m.damping.map(|d| hz(d.damped_frequency_rad_per_s)),
        decay_time_constant_s: m.damping.map(|d| d.decay_time_constant_s),
        damping_overlap: m.damping.map(|d| d.overlap),
        energy: m.energy.clone(),
        motion: m.motion.clone(),
    }
}

fn map_report(map: &ResonanceMap) -> MapReport {
    let excitations = map
        .excitations
        .iter()
        .map(|e| ExcitationRow {
            name: e.name.clone(),
            source: match e.kind {
                ExcitationKind::Rotation { .. } => "rotation".into(),
                ExcitationKind::Mesh { stage } => format!("mesh stage {}", stage + 1),
            },
            harmonic: e.harmonic,
            order: e.order,
            frequency_at_operating_speed_hz: hz(e.order * map.operating_speed_rad_per_s),
        })
        .collect();
    let crossings = map
        .crossings
        .iter()
        .map(|c| CrossingRow {
            speed_rpm: rpm(c.speed_rad_per_s),
            mode: c.mode + 1,
            multiplicity: c.multiplicity,
            frequency_hz: hz(c.natural_frequency_rad_per_s),
            excitation: map.excitations[c.excitation].name.clone(),
        })
        .collect();
    MapReport {
        speed_max_rpm: rpm(map.speed_max_rad_per_s),
        operating_speed_rpm: rpm(map.operating_speed_rad_per_s),
        excitations,
        crossings,
    }
}

/// modes.json: the report plus every listed mode shape in DOF order.
#[derive(Serialize)]
struct ShapesFile<'a> {
    #[serde(flatten)]
    report: &'a Report,
    dofs: Vec<String>,
    masses_kg: &'a [f64],
    /// Mass-normalised shapes (φᵀMφ = 1) [kg^-1/2], one list per listed mode.
    shapes: Vec<&'a [f64]>,
}

fn write_files(dir: &Path, report: &Report, system: &System, analysis: &ModalAnalysis) -> Result<()> {
    let listed = &analysis.modes[..report.modes.len()];
    let dofs: Vec<String> = (0..system.dof_count()).map(|i| system.dof_name(i)).collect();
    let file = ShapesFile {
        report,
        dofs: dofs.clone(),
        masses_kg: &system.mass,
        shapes: listed.iter().map(|m| m.shape.as_slice()).collect(),
    };
    let json = serde_json::to_string_pretty(&file).context("serialising modes.json")?;
    std::fs::write(dir.join("modes.json"), json).context("writing modes.json")?;
    write_shapes_csv(&dir.join("mode_shapes.csv"), &dofs, system, listed)?;
    write_modes_csv(&dir.join("modes.csv"), report)?;
    write_crossings_csv(&dir.join("crossings.csv"), report)
}

fn csv_writer(path: &Path) -> Result<csv::Writer<std::fs::File>> {
    csv::Writer::from_path(path).with_context(|| format!("creating {}", path.display()))
}

/// One row per DOF: name, mass, then one column per mode (`mode_1`, …).
fn write_shapes_csv(
    path: &Path,
    dofs: &[String],
    system: &System,
    modes: &[epicyclic::modal::Mode],
) -> Result<()> {
    let mut w = csv_writer(path)?;
    let mut header = vec!["dof".to_string(), "mass_kg".to_string()];
    header.extend(modes.iter().map(|m| format!("mode_{}", m.index + 1)));
    w.write_record(&header)?;
    for (i, name) in dofs.iter().enumerate() {
        let mut row = vec![name.clone(), format!("{:.9e}", system.mass[i])];
        row.extend(modes.iter().map(|m| format!("{:.12e}", m.shape[i])));
        w.write_record(&row)?;
    }
    w.flush().with_context(|| format!("writing {}", path.display()))
}

fn write_modes_csv(path: &Path, report: &Report) -> Result<()> {
    let mut w = csv_writer(path)?;
    w.write_record([
        "mode",
        "frequency_hz",
        "multiplicity",
        "class",
        "damping_ratio",
        "decay_time_constant_s",
        "damping_overlap",
        "mesh_stage1_share",
        "mesh_stage2_share",
        "support_share",
        "coupling_share",
        "shaft_share",
    ])?;
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.9e}"));
    for m in &report.modes {
        let stage = |s: usize| format!("{:.9e}", m.energy.mesh_by_stage.get(s).copied().unwrap_or(0.0));
        w.write_record([
            m.mode.to_string(),
            format!("{:.9e}", m.frequency_hz),
            m.multiplicity.to_string(),
            m.class.to_string(),
            opt(m.damping_ratio),
            opt(m.decay_time_constant_s),
            opt(m.damping_overlap),
            stage(0),
            stage(1),
            format!("{:.9e}", m.energy.supports),
            format!("{:.9e}", m.energy.couplings),
            format!("{:.9e}", m.energy.shafts),
        ])?;
    }
    w.flush().with_context(|| format!("writing {}", path.display()))
}

fn write_crossings_csv(path: &Path, report: &Report) -> Result<()> {
    let mut w = csv_writer(path)?;
    w.write_record(["speed_rpm", "mode", "multiplicity", "frequency_hz", "excitation"])?;
    for c in &report.resonance.crossings {
        w.write_record([
            format!("{:.6}", c.speed_rpm),
            c.mode.to_string(),
            c.multiplicity.to_string(),
            format!("{:.6}", c.frequency_hz),
            c.excitation.clone(),
        ])?;
    }
    w.flush().with_context(|| format!("writing {}", path.display()))
}

/// The Campbell chart: excitation lines through the origin, natural frequencies as horizontal
/// reference lines, crossings as markers, the operating speed as a vertical line.
fn plot_map(stem: &Path, report: &Report) -> Result<()> {
    let r = &report.resonance;
    let x_max = r.speed_max_rpm;
    let line_top = r.excitations.iter().map(|e| e.order * x_max / 60.0).fold(0.0, f64::max);
    let lowest = report.modes.first().map_or(0.0, |m| m.frequency_hz);
    let y_max = line_top.max(1.1 * lowest).max(1.0);
    let title = format!("Resonance map — model `{}`", report.model);
    let mut chart = LineChart::new(
        &title,
        Axis::new("input speed", "r/min").with_range(0.0, x_max),
        Axis::new("frequency", "Hz").with_range(0.0, y_max),
    );
    let meshes: Vec<&ExcitationRow> = r.excitations.iter().filter(|e| e.source != "rotation").collect();
    for (i, e) in meshes.iter().enumerate() {
        // Coincident lines (e.g. mesh 1 2× = mesh 2 1× when z_I = 2 z_S |ρ_S|) share one entry.
        let same = |o: &&&ExcitationRow| (o.order - e.order).abs() <= 1e-12 * e.order;
        if meshes[..i].iter().any(|o| same(&o)) {
            continue;
        }
        let names: Vec<&str> = meshes[i..].iter().filter(|o| same(o)).map(|o| o.name.as_str()).collect();
        let color = MESH_COLORS[i % MESH_COLORS.len()];
        chart.push(
            Series::line(&names.join(" = "), vec![(0.0, 0.0), (x_max, e.order * x_max / 60.0)])
                .colored(color),
        );
    }
    for (rotor, color) in ["ring", "stars", "sun"].into_iter().zip(ROTOR_COLORS) {
        let lines = r
            .excitations
            .iter()
            .filter(|e| e.source == "rotation" && e.name.starts_with(&format!("{rotor} ")));
        for (h, e) in lines.enumerate() {
            let name = if h == 0 { format!("{rotor} 1×–{HARMONICS}×") } else { String::new() };
            chart.push(
                Series::line(&name, vec![(0.0, 0.0), (x_max, e.order * x_max / 60.0)])
                    .dashed()
                    .colored(color),
            );
        }
    }
    let points = r.crossings.iter().map(|c| (c.speed_rpm, c.frequency_hz)).collect();
    chart.push(Series::markers("crossings", points).colored((0, 0, 0)));
    for m in
        report.modes.iter().filter(|m| m.frequency_hz <= y_max && m.mode == first_of_group(report, m.group))
    {
        let label = if m.multiplicity > 1 { "modes" } else { "mode" };
        chart.hline(
            m.frequency_hz,
            &format!("{label} {}: {:.1} Hz", mode_span(m.mode, m.multiplicity), m.frequency_hz),
        );
    }
    chart.vline(r.operating_speed_rpm, &format!("operating {:.1} r/min", r.operating_speed_rpm));
    chart.write(stem)?;
    Ok(())
}

fn first_of_group(report: &Report, group: usize) -> usize {
    report.modes.iter().find(|m| m.group == group).map_or(0, |m| m.mode)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(out: Option<PathBuf>, count: Option<usize>, speed_max_rpm: Option<f64>) -> ModesArgs {
        let model = ModelArgs { model: None, preset: None, set: Vec::new() };
        ModesArgs { model, count, format: Format::Json, out, plot: true, speed_max_rpm, campbell: None }
    }

    #[test]
    fn modes_command_writes_shapes_crossings_and_the_resonance_map() {
        let tmp = tempfile::Builder::new().prefix("epicyclic-modes-test-").tempdir().expect("temp dir");
        let dir = tmp.path();
        run(&args(Some(dir.to_path_buf()), Some(8), None)).expect("modes runs");
        for file in [
            "modes.json",
            "modes.csv",
            "mode_shapes.csv",
            "crossings.csv",
            "resonance_map.png",
            "resonance_map.svg",
        ] {
            assert!(dir.join(file).is_file(), "{file} not written");
        }
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("modes.json")).expect("read"))
                .expect("valid JSON");
        assert_eq!(json["shapes"].as_array().map(Vec::len), Some(8));
        assert_eq!(json["dofs"].as_array().map(Vec::len), Some(32));
        assert!((json["modes"][0]["frequency_hz"].as_f64().unwrap_or(0.0) - 1594.47).abs() < 0.01);
        let shapes = std::fs::read_to_string(dir.join("mode_shapes.csv")).expect("read");
        assert_eq!(shapes.lines().count(), 33, "header + one row per DOF");
    }

    #[test]
    fn bad_count_and_speed_are_input_errors() {
        for a in [args(None, Some(0), None), args(None, None, Some(-1.0)), args(None, None, Some(f64::NAN))] {
            let err = run(&a).expect_err("refused");
            assert!(err.chain().any(|c| c.is::<InputError>()), "{err:#}");
        }
    }

    #[test]
    fn degenerate_groups_are_shown_as_a_span_of_mode_numbers() {
        assert_eq!(mode_span(4, 1), "4");
        assert_eq!(mode_span(2, 2), "2–3");
    }
}
