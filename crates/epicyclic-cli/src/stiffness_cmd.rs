//! `epicyclic stiffness`: mesh stiffness from geometry (STIFFNESS.md §7.2) for the model's meshes
//! or, with `--pair FILE`, for one external or internal gear pair: the ISO 6336-1 Method B
//! breakdown and the potential-energy summary per flank, the curve k(τ) as CSV and as a plot.

use crate::input::{InputError, ModelArgs};
use crate::plot::{Axis, LineChart, Series};
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use epicyclic::gear::Flank;
use epicyclic::mesh::iso6336::{method_b, InternalReading, IsoBreakdown, IsoInput};
use epicyclic::mesh::potential_energy::{CycleSummary, FlankStiffness, GearPair};
use epicyclic::model::PairSpec;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Output format on stdout.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    /// Aligned tables for people.
    Table,
    /// JSON: `meshes[]`, each with `drive` and `coast`.
    Json,
}

/// Which flanks.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum FlankChoice {
    /// Drive flank only.
    Drive,
    /// Coast flank only.
    Coast,
    /// Both flanks.
    Both,
}

/// Which stages of the model.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum StageChoice {
    /// Stage 1 (ring–small stars).
    #[value(name = "1")]
    One,
    /// Stage 2 (large stars–sun).
    #[value(name = "2")]
    Two,
    /// Both stages.
    All,
}

/// Arguments of `epicyclic stiffness`.
#[derive(Args, Debug)]
pub struct StiffnessArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// One gear pair from a TOML file instead of the model's meshes (keys: kind, teeth, module_mm,
    /// helix_angle_deg, drive/coast_pressure_angle_deg, face_width_mm, bore_radius_mm,
    /// addendum_coeff, dedendum_coeff, youngs_modulus_gpa, poisson_ratio).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["model", "preset", "set"])]
    pub pair: Option<PathBuf>,
    /// Stages of the model.
    #[arg(long, value_enum, default_value_t = StageChoice::All)]
    pub stage: StageChoice,
    /// Flanks.
    #[arg(long, value_enum, default_value_t = FlankChoice::Both)]
    pub flank: FlankChoice,
    /// Points of k(τ) over one mesh cycle in the CSV and the plot.
    #[arg(long, default_value_t = 512)]
    pub points: usize,
    /// What to print on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the curves k(τ) of every mesh and flank to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Plot k(τ) over one mesh cycle per mesh, both flanks, with the ISO means as lines
    /// (stiffness_<mesh>.png and .svg in --out).
    #[arg(long, requires = "out")]
    pub plot: bool,
    /// Directory for the plots.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// One mesh to evaluate.
struct MeshCase {
    name: String,
    slug: String,
    pair: GearPair,
    reading: InternalReading,
    line_load_n_per_mm: Option<f64>,
}

/// Results of one flank.
#[derive(Serialize)]
struct FlankReport {
    iso: IsoBreakdown,
    potential_energy: PeReport,
    #[serde(skip)]
    curve: Vec<f64>,
}

#[derive(Serialize)]
struct PeReport {
    #[serde(flatten)]
    summary: CycleSummary,
    transverse_contact_ratio: f64,
    split_at_reference_m2_per_n: [epicyclic::mesh::potential_energy::ComplianceParts; 2],
    hertz_compliance_m2_per_n: f64,
    warnings: Vec<String>,
}

#[derive(Serialize)]
struct MeshReport {
    name: String,
    kind: &'static str,
    teeth: [u32; 2],
    face_width_mm: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    drive: Option<FlankReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    coast: Option<FlankReport>,
}

#[derive(Serialize)]
struct Report {
    source: String,
    meshes: Vec<MeshReport>,
}

/// Runs `epicyclic stiffness`.
pub fn run(args: &StiffnessArgs) -> Result<()> {
    let (source, cases) = match &args.pair {
        Some(path) => (path.display().to_string(), vec![pair_case(path)?]),
        None => (args.model.label(), model_cases(args)?),
    };
    if args.points < 2 {
        return Err(InputError(format!("--points = {}: must be at least 2", args.points)).into());
    }
    let flanks: Vec<Flank> = match args.flank {
        FlankChoice::Drive => vec![Flank::Drive],
        FlankChoice::Coast => vec![Flank::Coast],
        FlankChoice::Both => vec![Flank::Drive, Flank::Coast],
    };
    let mut meshes = Vec::new();
    for case in &cases {
        let mut report = MeshReport {
            name: case.name.clone(),
            kind: if case.pair.mesh.outer.internal { "internal" } else { "external" },
            teeth: [case.pair.mesh.outer.teeth, case.pair.mesh.inner.teeth],
            face_width_mm: case.pair.mesh.face_width_m * 1e3,
            drive: None,
            coast: None,
        };
        for &flank in &flanks {
            let r = flank_report(case, flank, args.points)?;
            match flank {
                Flank::Drive => report.drive = Some(r),
                Flank::Coast => report.coast = Some(r),
            }
        }
        meshes.push(report);
    }
    let report = Report { source, meshes };
    if let Some(path) = &args.csv {
        write_csv(path, &report, args.points)?;
    }
    if args.plot {
        if let Some(dir) = &args.out {
            crate::output::ensure_dir(dir)?;
            for (case, mesh) in cases.iter().zip(&report.meshes) {
                plot_mesh(&dir.join(format!("stiffness_{}", case.slug)), mesh, args.points)?;
            }
        }
    }
    let text = match args.format {
        Format::Json => serde_json::to_string_pretty(&report).context("writing JSON")? + "\n",
        Format::Table => table(&report),
    };
    crate::output::print_stdout(&text)
}

fn model_cases(args: &StiffnessArgs) -> Result<Vec<MeshCase>> {
    let (_, train) = args.model.load()?;
    let names = [("stage 1 (ring–small star)", "stage1"), ("stage 2 (large star–sun)", "stage2")];
    let wanted: &[usize] = match args.stage {
        StageChoice::One => &[0],
        StageChoice::Two => &[1],
        StageChoice::All => &[0, 1],
    };
    Ok(wanted
        .iter()
        .map(|&k| {
            let s = &train.stages[k];
            MeshCase {
                name: names[k].0.to_string(),
                slug: names[k].1.to_string(),
                pair: s.pair,
                reading: s.iso_internal_reading,
                line_load_n_per_mm: Some(s.line_load_n_per_mm),
            }
        })
        .collect())
}

fn pair_case(path: &std::path::Path) -> Result<MeshCase> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError(format!("cannot read pair file {}: {e}", path.display())))?;
    let spec = PairSpec::from_toml_str(&text).map_err(|e| InputError(format!("{}: {e}", path.display())))?;
    let pair = spec.validate().map_err(|e| InputError(format!("{}: {e}", path.display())))?;
    let stem = path.file_stem().map_or("pair".to_string(), |s| s.to_string_lossy().into_owned());
    Ok(MeshCase {
        name: format!(
            "{} pair {}/{}",
            if pair.mesh.outer.internal { "internal" } else { "external" },
            spec.teeth[0],
            spec.teeth[1]
        ),
        slug: stem,
        pair,
        reading: InternalReading::default(),
        line_load_n_per_mm: spec.line_load_n_per_mm,
    })
}

fn flank_report(case: &MeshCase, flank: Flank, points: usize) -> Result<FlankReport> {
    let iso = method_b(&IsoInput::for_pair(&case.pair, flank, case.reading, case.line_load_n_per_mm));
    let pe = FlankStiffness::new(&case.pair, flank).map_err(|e| InputError(format!("{}: {e}", case.name)))?;
    for w in iso.notes.iter().filter(|n| n.starts_with("warning")).chain(&pe.warnings) {
        eprintln!("{} {flank:?}: {w}", case.name);
    }
    Ok(FlankReport {
        curve: pe.curve(points),
        potential_energy: PeReport {
            summary: pe.summary(),
            transverse_contact_ratio: case.pair.mesh.flank(flank).transverse_contact_ratio,
            split_at_reference_m2_per_n: pe.split_at_reference,
            hertz_compliance_m2_per_n: pe.hertz_compliance,
            warnings: pe.warnings,
        },
        iso,
    })
}

fn flank_reports(mesh: &MeshReport) -> Vec<(&'static str, &FlankReport)> {
    [("drive", &mesh.drive), ("coast", &mesh.coast)]
        .into_iter()
        .filter_map(|(n, r)| r.as_ref().map(|r| (n, r)))
        .collect()
}

fn write_csv(path: &std::path::Path, report: &Report, points: usize) -> Result<()> {
    let mut w = csv::Writer::from_path(path).with_context(|| format!("creating {}", path.display()))?;
    let mut header = vec!["tau".to_string()];
    let mut columns = Vec::new();
    for (i, mesh) in report.meshes.iter().enumerate() {
        for (flank, r) in flank_reports(mesh) {
            header.push(format!("k_mesh{}_{flank}_n_per_m", i + 1));
            columns.push(&r.curve);
        }
    }
    w.write_record(&header)?;
    for j in 0..points {
        let mut row = vec![format!("{:.10e}", j as f64 / points as f64)];
        row.extend(columns.iter().map(|c| format!("{:.10e}", c[j])));
        w.write_record(&row)?;
    }
    w.flush().with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

fn plot_mesh(stem: &std::path::Path, mesh: &MeshReport, points: usize) -> Result<()> {
    let mut chart = LineChart::new(
        &format!("mesh stiffness over one mesh cycle, {}", mesh.name),
        Axis::new("mesh cycle τ", "–"),
        Axis::new("mesh stiffness k", "1e9 N/m"),
    );
    for (flank, r) in flank_reports(mesh) {
        let pts = (0..points).map(|j| (j as f64 / points as f64, r.curve[j] / 1e9)).collect();
        chart.push(Series::line(&format!("{flank} flank, potential energy"), pts));
        chart.hline(r.iso.k_n_per_m / 1e9, &format!("{flank} flank, ISO 6336 mean"));
    }
    chart.write(stem)?;
    Ok(())
}

fn table(report: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "mesh stiffness from geometry: {}", report.source);
    for mesh in &report.meshes {
        let _ = writeln!(
            s,
            "\n{} ({}, z = {}/{}, b = {} mm)",
            mesh.name, mesh.kind, mesh.teeth[0], mesh.teeth[1], mesh.face_width_mm
        );
        let flanks = flank_reports(mesh);
        let _ = write!(s, "  {:<34}", "");
        for (f, _) in &flanks {
            let _ = write!(s, "{f:>18}");
        }
        s.push('\n');
        let row = |s: &mut String, label: &str, f: &dyn Fn(&FlankReport) -> String| {
            let _ = write!(s, "  {label:<34}");
            for (_, r) in &flanks {
                let _ = write!(s, "{:>18}", f(r));
            }
            s.push('\n');
        };
        row(&mut s, "ISO z_n1", &|r| format!("{:.4}", r.iso.z_n1));
        row(&mut s, "ISO z_n2", &|r| r.iso.z_n2.map_or("∞".into(), |z| format!("{z:.4}")));
        row(&mut s, "ISO q′ [mm·µm/N]", &|r| format!("{:.6}", r.iso.q_prime_mm_um_per_n));
        row(&mut s, "ISO c′_th [N/(mm·µm)]", &|r| format!("{:.4}", r.iso.c_prime_th_n_per_mm_um));
        row(&mut s, "ISO C_M · C_R", &|r| format!("{:.3}", r.iso.c_m * r.iso.c_r));
        row(&mut s, "ISO C_B", &|r| format!("{:.4}", r.iso.c_b));
        row(&mut s, "ISO cos β", &|r| format!("{:.6}", r.iso.cos_beta));
        row(&mut s, "ISO E/E_st · load factor", &|r| {
            format!("{:.4}", r.iso.material_factor * r.iso.load_factor)
        });
        row(&mut s, "ISO c′ [N/(mm·µm)]", &|r| format!("{:.4}", r.iso.c_prime_n_per_mm_um));
        row(&mut s, "ε_α", &|r| format!("{:.6}", r.iso.transverse_contact_ratio));
        row(&mut s, "ISO c_γα [N/(mm·µm)]", &|r| format!("{:.4}", r.iso.c_gamma_alpha_n_per_mm_um));
        row(&mut s, "ISO c_γβ [N/(mm·µm)]", &|r| format!("{:.4}", r.iso.c_gamma_beta_n_per_mm_um));
        row(&mut s, "ISO k̄ = c_γα b [N/m]", &|r| format!("{:.4e}", r.iso.k_n_per_m));
        row(&mut s, "line load [N/mm]", &|r| {
            r.iso.line_load_n_per_mm.map_or("–".into(), |w| format!("{w:.1}"))
        });
        row(&mut s, "PE mean [N/m]", &|r| format!("{:.4e}", r.potential_energy.summary.mean_n_per_m));
        row(&mut s, "PE min [N/m]", &|r| format!("{:.4e}", r.potential_energy.summary.min_n_per_m));
        row(&mut s, "PE max [N/m]", &|r| format!("{:.4e}", r.potential_energy.summary.max_n_per_m));
        row(&mut s, "PE peak-to-peak / mean [%]", &|r| {
            format!("{:.2}", 100.0 * r.potential_energy.summary.peak_to_peak_ratio)
        });
        for n in 0..3 {
            row(&mut s, &format!("PE A_{} / φ_{} [rad]", n + 1, n + 1), &|r| {
                let p = &r.potential_energy.summary;
                format!("{:.5}/{:+.3}", p.amplitudes[n], p.phases_rad[n])
            });
        }
        row(&mut s, "PE one pair max κ [N/(mm·µm)]", &|r| {
            format!("{:.3}", r.potential_energy.summary.one_pair_max_n_per_mm_um)
        });
        let mut notes: Vec<&String> = flanks.iter().flat_map(|(_, r)| r.iso.notes.iter()).collect();
        notes.sort();
        notes.dedup();
        for n in notes {
            let _ = writeln!(s, "  note: {n}");
        }
    }
    s
}
