//! `epicyclic export-system`: the assembled linear system as JSON, for independent integrators
//! (the scipy baseline in bench/) and other cross-checks.
//!
//! The file holds M (diagonal), K, C, the structural K_s and C_s, each mesh's vector g, stiffness,
//! damping and error (e(t) = constant + Σ_h Im((re + i·im) e^{iΘ_rotor(t)}), Θ_r = ratio · Ω_I · t),
//! the rotors, the constant load vector F0 and the simulation window. With the linear law and
//! constant stiffness the equations are M q̈ + C q̇ + K q = F0 − Σ_m (k_m e_m + c_m ė_m) g_m.
//!
//! A planetary (topology) model is written in its carrier frame: `stiffness` and
//! `stiffness_structural` are K − Ω_c² K_Ω, `damping` and `damping_structural` C + Ω_c G, and
//! `load` includes the centrifugal load; the `frame` object says so and gives the speeds (it is
//! absent for a star train, whose frame is fixed).

use crate::input::{InputError, ModelArgs};
use anyhow::{Context, Result};
use clap::Args;
use epicyclic::assembly::System;
use epicyclic::model::SimulationSettings;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `epicyclic export-system`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Output JSON file.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Serialize)]
struct MeshOut<'a> {
    name: &'a str,
    stage: usize,
    star: usize,
    g: Vec<f64>,
    stiffness_n_per_m: f64,
    damping_ns_per_m: f64,
    error_constant_m: f64,
    error_harmonics: &'a [epicyclic::assembly::Harmonic],
}

#[derive(Serialize)]
struct RotorOut<'a> {
    name: &'a str,
    ratio: f64,
    speed_rad_per_s: f64,
}

#[derive(Serialize)]
struct SystemOut<'a> {
    dof_names: Vec<String>,
    mass: &'a [f64],
    stiffness: Vec<Vec<f64>>,
    damping: Vec<Vec<f64>>,
    stiffness_structural: Vec<Vec<f64>>,
    damping_structural: Vec<Vec<f64>>,
    load: Vec<f64>,
    meshes: Vec<MeshOut<'a>>,
    stages: &'a [epicyclic::assembly::Stage],
    rotors: Vec<RotorOut<'a>>,
    input_speed_rad_per_s: f64,
    linear_time_invariant: bool,
    common_period_s: f64,
    /// The load-sharing window [s]; null for a train at rest without `simulation.window_end_s`.
    window_s: Option<(f64, f64)>,
    hht_dt_s: f64,
    rtol: f64,
    atol: f64,
    /// Planetary (topology) models only: the rotating carrier frame.
    #[serde(skip_serializing_if = "Option::is_none")]
    frame: Option<FrameOut>,
}

/// The carrier-frame terms of a topology model (PLANETARY §4): which exported arrays hold them.
#[derive(Serialize)]
struct FrameOut {
    /// Carrier speed Ω_c of the first planet set [rad/s].
    carrier_speed_rad_per_s: f64,
    /// Frame speed Ω_f(j) of every body, in body order [rad/s] (0 for a body in the fixed frame).
    body_speed_rad_per_s: Vec<f64>,
    /// The arrays that include −Ω² K_Ω (centripetal softening, on x and y of every turning body).
    centripetal_in: [&'static str; 2],
    /// The arrays that include Ω G (Coriolis, skew: G[x][y] = −2m, G[y][x] = +2m).
    coriolis_in: [&'static str; 2],
    /// Whether `load` includes the constant centrifugal load m Ω² a on the planets.
    centrifugal_in_load: bool,
}

/// The assembled system, its simulation settings and window, and its frame, from a model in
/// either form.
type Exported = (System, SimulationSettings, Option<(f64, f64)>, Option<FrameOut>);

fn system_of(args: &ExportArgs) -> Result<Exported> {
    let Some(spec) = args.model.topology()? else {
        let (_, train) = args.model.load()?;
        let system = epicyclic::assembly::assemble(&train).context("assembling the model")?;
        return Ok((system, train.simulation, Some(train.simulation.window_s), None));
    };
    let topo = crate::planetary_cmd::validate(&spec)?;
    let system = epicyclic::assembly::assemble_topology(&topo);
    // a train at rest has no common period: its window is null unless the file gives its end
    let period = epicyclic::solve::common_period_s(&system);
    let settings = spec
        .simulation
        .settings(if period.is_finite() { period } else { 1.0 }, None)
        .map_err(|e| InputError(e.to_string()))?;
    let window = (period.is_finite() || spec.simulation.window_end_s.is_some()).then_some(settings.window_s);
    let frame = FrameOut {
        carrier_speed_rad_per_s: topo.planet_sets.first().map_or(0.0, |_| topo.carrier_speed_rad_per_s(0)),
        body_speed_rad_per_s: system.frame.as_ref().map_or_else(Vec::new, |f| f.body_speed_rad_per_s.clone()),
        centripetal_in: ["stiffness", "stiffness_structural"],
        coriolis_in: ["damping", "damping_structural"],
        centrifugal_in_load: topo.centrifugal,
    };
    Ok((system, settings, window, Some(frame)))
}

/// Runs `epicyclic export-system`.
pub fn run(args: &ExportArgs) -> Result<()> {
    let (system, simulation, window_s, frame) = system_of(args)?;
    let n = system.dof_count();
    let dense = |g: &epicyclic::assembly::SparseVector| {
        let mut v = vec![0.0; n];
        g.axpy(1.0, &mut v);
        v
    };
    let out = SystemOut {
        dof_names: (0..n).map(|i| system.dof_name(i)).collect(),
        mass: &system.mass,
        stiffness: system.stiffness.to_rows(),
        damping: system.damping.to_rows(),
        stiffness_structural: system.stiffness_structural.to_rows(),
        damping_structural: system.damping_structural.to_rows(),
        load: system.load_vector(),
        meshes: system
            .meshes
            .iter()
            .map(|m| MeshOut {
                name: &m.name,
                stage: m.stage,
                star: m.star,
                g: dense(&m.g),
                stiffness_n_per_m: m.stiffness_n_per_m,
                damping_ns_per_m: m.damping_ns_per_m,
                error_constant_m: m.error.constant_m,
                error_harmonics: &m.error.harmonics,
            })
            .collect(),
        stages: &system.stages,
        rotors: system
            .rotors
            .iter()
            .enumerate()
            .map(|(r, rotor)| RotorOut {
                name: &rotor.name,
                ratio: rotor.ratio(),
                speed_rad_per_s: system.rotor_steady_speed_rad_per_s(r),
            })
            .collect(),
        input_speed_rad_per_s: system.drive.speed_rad_per_s,
        linear_time_invariant: system.is_linear_time_invariant(),
        common_period_s: epicyclic::solve::common_period_s(&system),
        window_s,
        hht_dt_s: simulation.dt_s,
        rtol: simulation.rtol,
        atol: simulation.atol,
        frame,
    };
    let text = serde_json::to_string(&out).context("serialising the system")?;
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        crate::output::ensure_dir(dir)?;
    }
    std::fs::write(&args.out, text).with_context(|| format!("writing {}", args.out.display()))?;
    eprintln!("wrote {} ({} DOF, {} meshes)", args.out.display(), n, system.meshes.len());
    Ok(())
}
