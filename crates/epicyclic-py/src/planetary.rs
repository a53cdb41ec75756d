//! `run`, `simulate` and `modes` of a planetary model (the topology form, PLANETARY.md): the
//! library's `PlanetaryRun`, `PlanetarySimulationRun` and `modal::train_modes`, called as
//! `epicyclic run` / `simulate` / `modes` call them,
//! with the GIL released. The run's dictionary has the same keys as a star train's (one "stage" per
//! mesh group); its summary is the `PlanetarySummary` the CLI prints with `--format json`.

use crate::errors::{from_model, model_error, solve_error};
use crate::results::{integration_dict, steady_dict, summary_json, vector, Interrupt, Steady};
use epicyclic::assembly::assemble_topology;
use epicyclic::modal::{mesh_harmonic_selection, train_modes};
use epicyclic::model::TopologySpec;
use epicyclic::planetary_summary::PlanetarySummary;
use epicyclic::{PlanetaryRun, PlanetarySimulationRun, RunOptions, SimulationRequest};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::f64::consts::TAU;
use std::time::Instant;

/// Mesh harmonics l = 1..=this in the selection report (as `epicyclic modes`).
const SELECTION_HARMONICS: u32 = 5;

/// A library error as the CLI reports it for a planetary model: an invalid model or a train that
/// is not anchored is bad input (`ModelError`), anything else a failure of `context`.
fn pipeline_error(e: epicyclic::Error, context: &str) -> PyErr {
    match e {
        epicyclic::Error::Model(m) => from_model(m),
        epicyclic::Error::Assembly(a) => model_error(a.to_string(), None),
        other => solve_error(format!("{context}: {other}")),
    }
}

/// The exact periodic steady state of a topology model and its load sharing per mesh group.
pub fn run<'py>(
    py: Python<'py>,
    spec: &TopologySpec,
    label: String,
    options: RunOptions,
) -> PyResult<Bound<'py, PyDict>> {
    let topology = spec.validate().map_err(from_model)?;
    let started = Instant::now();
    let run = py
        .detach(|| PlanetaryRun::of(topology, options))
        .map_err(|e| pipeline_error(e, "exact periodic solution"))?;
    let wall_time_s = started.elapsed().as_secs_f64();
    let summary = PlanetarySummary::periodic(label, &run);
    let steady = Steady {
        system: &run.system,
        sharing: &run.steady.sharing,
        times_s: &run.steady.times_s,
        forces_n: &run.steady.mesh_forces_n,
        period_s: run.steady.solution.period_s,
        wall_time_s,
    };
    steady_dict(py, &summary, &steady)
}

/// A time integration of a topology model (`epicyclic simulate`): the `[simulation]` settings
/// replaced by `request`, Ctrl-C checked as for a star train.
pub fn simulate<'py>(
    py: Python<'py>,
    spec: &TopologySpec,
    label: String,
    request: &SimulationRequest,
) -> PyResult<Bound<'py, PyDict>> {
    let mut interrupt = Interrupt::new();
    let result = py.detach(|| PlanetarySimulationRun::new(spec, request, &mut interrupt));
    if let Some(signal) = interrupt.error {
        return Err(signal);
    }
    let run = result.map_err(|e| pipeline_error(e, "time integration"))?;
    let summary = PlanetarySummary::simulation(label, &run);
    integration_dict(py, &summary, &run.system, &run.trajectory, &run.sharing)
}

/// The train modes of a topology model (rigid-body modes first, at 0 Hz), their classes,
/// multiplicities and whirl, and the mesh-harmonic selection of PLANETARY §9.4.
pub fn modes<'py>(py: Python<'py>, spec: &TopologySpec) -> PyResult<Bound<'py, PyDict>> {
    let topology = spec.validate().map_err(from_model)?;
    let (system, m) = py.detach(|| {
        let system = assemble_topology(&topology);
        let m = train_modes(&system).map_err(|e| solve_error(format!("modal analysis: {e}")))?;
        Ok::<_, PyErr>((system, m))
    })?;
    let label = |v: serde_json::Value| v.as_str().map(str::to_string).unwrap_or_default();
    let classes: Vec<String> =
        m.modes.iter().map(|x| label(serde_json::to_value(x.class).unwrap_or_default())).collect();
    let whirls: Vec<Option<String>> =
        m.modes.iter().map(|x| x.whirl.map(|w| label(serde_json::to_value(w).unwrap_or_default()))).collect();
    let out = PyDict::new(py);
    out.set_item("frequencies_hz", vector(py, m.modes.iter().map(|x| x.frequency_hz()).collect()))?;
    out.set_item("classes", classes)?;
    out.set_item("multiplicities", m.modes.iter().map(|x| x.multiplicity).collect::<Vec<_>>())?;
    out.set_item("groups", m.modes.iter().map(|x| x.group).collect::<Vec<_>>())?;
    out.set_item("whirls", whirls)?;
    out.set_item("rigid_body_modes", m.rigid_body)?;
    out.set_item("carrier_speed_rpm", m.carrier_speed_rad_per_s * 60.0 / TAU)?;
    out.set_item("max_real_part_ratio", m.max_real_part_ratio)?;
    out.set_item("dof_names", (0..system.dof_count()).map(|i| system.dof_name(i)).collect::<Vec<_>>())?;
    out.set_item(
        "mesh_harmonics_json",
        summary_json(&mesh_harmonic_selection(&system, SELECTION_HARMONICS))?,
    )?;
    Ok(out)
}
