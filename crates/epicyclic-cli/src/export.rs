//! `epicyclic export-system`: the assembled linear system as JSON, for independent integrators
//! (the scipy baseline in bench/) and other cross-checks.
//!
//! The file holds M (diagonal), K, C, the structural K_s and C_s, each mesh's vector g, stiffness,
//! damping and error (e(t) = constant + Σ_h Im((re + i·im) e^{iΘ_rotor(t)}), Θ_r = ratio · Ω_I · t),
//! the rotors, the constant load vector F0 and the simulation window. With the linear law and
//! constant stiffness the equations are M q̈ + C q̇ + K q = F0 − Σ_m (k_m e_m + c_m ė_m) g_m.

use crate::input::ModelArgs;
use anyhow::{Context, Result};
use clap::Args;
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
    window_s: (f64, f64),
    hht_dt_s: f64,
    rtol: f64,
    atol: f64,
}

/// Runs `epicyclic export-system`.
pub fn run(args: &ExportArgs) -> Result<()> {
    let (_, train) = args.model.load()?;
    let system = epicyclic::assembly::assemble(&train).context("assembling the model")?;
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
        window_s: train.simulation.window_s,
        hht_dt_s: train.simulation.dt_s,
        rtol: train.simulation.rtol,
        atol: train.simulation.atol,
    };
    let text = serde_json::to_string(&out).context("serialising the system")?;
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        crate::output::ensure_dir(dir)?;
    }
    std::fs::write(&args.out, text).with_context(|| format!("writing {}", args.out.display()))?;
    eprintln!("wrote {} ({} DOF, {} meshes)", args.out.display(), n, system.meshes.len());
    Ok(())
}
