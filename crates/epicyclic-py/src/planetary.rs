//! `run`, `simulate` and `modes` of a planetary model (the topology form, PLANETARY.md): the
//! library's `PlanetaryRun`, `PlanetarySimulationRun` and `modal::train_modes`, called as
//! `epicyclic run` / `simulate` / `modes` call them,
//! with the GIL released. The run's dictionary has the same keys as a star train's (one "stage" per
//! mesh group); its summary is the `PlanetarySummary` the CLI prints with `--format json`.

use crate::errors::{from_model, model_error, solve_error};
use crate::results::{integration_dict, matrix, steady_dict, summary_json, vector, Interrupt, Steady};
use epicyclic::assembly::assemble_topology;
use epicyclic::modal::{mesh_harmonic_selection, train_modes};
use epicyclic::model::TopologySpec;
use epicyclic::planetary_summary::PlanetarySummary;
use epicyclic::{PlanetaryPeriodic, PlanetarySimulationRun, RunOptions, SimulationRequest};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::f64::consts::TAU;
use std::time::Instant;

/// Mesh harmonics l = 1..=this in the selection report (the library's, as `epicyclic modes`).
const SELECTION_HARMONICS: u32 = epicyclic::modal::REPORTED_MESH_HARMONICS;

/// A library error as the CLI reports it for a planetary model: an invalid model or a train that
/// is not anchored is bad input (`ModelError`), anything else a failure of `context`.
fn pipeline_error(e: epicyclic::Error, context: &str) -> PyErr {
    match e {
        epicyclic::Error::Model(m) => from_model(m),
        epicyclic::Error::Assembly(a) => model_error(a.to_string(), None),
        other => solve_error(format!("{context}: {other}")),
    }
}

/// The periodic steady state of a topology model (exact, or by shooting for a time-varying mesh
/// stiffness) and its load sharing per mesh group.
pub fn run<'py>(
    py: Python<'py>,
    spec: &TopologySpec,
    label: String,
    options: RunOptions,
) -> PyResult<Bound<'py, PyDict>> {
    let topology = spec.validate().map_err(from_model)?;
    let started = Instant::now();
    let run = py
        .detach(|| PlanetaryPeriodic::of(topology, options))
        .map_err(|e| pipeline_error(e, "periodic steady state"))?;
    let wall_time_s = started.elapsed().as_secs_f64();
    let summary = PlanetarySummary::of_periodic(label, &run);
    let steady = Steady {
        system: run.system(),
        sharing: run.sharing(),
        times_s: run.times_s(),
        forces_n: run.mesh_forces_n(),
        period_s: run.period_s(),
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
        "damping_ratios",
        vector(py, m.modes.iter().map(|x| x.damping_ratio.unwrap_or(f64::NAN)).collect()),
    )?;
    // shapes as DOF × mode tables of the real and imaginary parts (columns are modes)
    let part = |f: fn(&epicyclic::math::Complex) -> f64| -> Vec<Vec<f64>> {
        (0..system.dof_count()).map(|i| m.modes.iter().map(|x| f(&x.shape[i])).collect()).collect()
    };
    out.set_item("shapes_re", matrix(py, &part(|z| z.re), m.modes.len())?)?;
    out.set_item("shapes_im", matrix(py, &part(|z| z.im), m.modes.len())?)?;
    out.set_item(
        "mesh_harmonics_json",
        summary_json(&mesh_harmonic_selection(&system, SELECTION_HARMONICS))?,
    )?;
    Ok(out)
}

/// The Campbell diagram of a topology model (`epicyclic modes --campbell MIN:MAX:COUNT`): the
/// library's `modal::campbell` at `count` reference speeds from `min_rpm` to `max_rpm` (both
/// included, the CLI's grid), with the GIL released.
#[pyfunction]
pub fn campbell<'py>(
    py: Python<'py>,
    model: &str,
    min_rpm: f64,
    max_rpm: f64,
    count: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let epicyclic::model::Document::Topology(spec) = crate::model::document(model)? else {
        return Err(model_error(
            "the Campbell diagram takes a planetary (topology-form) model; a star train's modes do not depend on speed in this model".into(),
            None,
        ));
    };
    if !(min_rpm.is_finite() && max_rpm.is_finite() && min_rpm < max_rpm && count >= 2) {
        return Err(model_error(
            format!("rpm_range = ({min_rpm}, {max_rpm}, {count}): expected (MIN, MAX, COUNT) in r/min with MIN < MAX and COUNT ≥ 2, e.g. (0, 3000, 31)"),
            Some("rpm_range".into()),
        ));
    }
    let topology = spec.validate().map_err(from_model)?;
    let speeds_rpm = epicyclic::modal::speed_grid(min_rpm, max_rpm, count);
    let speeds: Vec<f64> = speeds_rpm.iter().map(|s| s * TAU / 60.0).collect();
    let d = py.detach(|| epicyclic::modal::campbell(&topology, &speeds)).map_err(|e| {
        solve_error(format!("modes at {} r/min: {}", e.speed_rad_per_s * 60.0 / TAU, e.source))
    })?;
    let modes = d.frequencies_hz.first().map_or(0, Vec::len);
    let out = PyDict::new(py);
    out.set_item("speeds_rpm", vector(py, speeds_rpm))?;
    out.set_item(
        "carrier_speeds_rpm",
        vector(py, d.carrier_speeds_rad_per_s.iter().map(|w| w * 60.0 / TAU).collect()),
    )?;
    out.set_item("frequencies_hz", matrix(py, &d.frequencies_hz, modes)?)?;
    out.set_item("reference", if d.reference_is_input { "input speed" } else { "carrier speed" })?;
    out.set_item("line_names", d.lines.iter().map(|l| l.name.clone()).collect::<Vec<_>>())?;
    out.set_item("line_orders_hz_per_rpm", vector(py, d.lines.iter().map(|l| l.order / 60.0).collect()))?;
    out.set_item("line_harmonics", d.lines.iter().map(|l| l.harmonic).collect::<Vec<_>>())?;
    out.set_item("line_classes", d.lines.iter().map(|l| l.class.map(|c| c.label())).collect::<Vec<_>>())?;
    Ok(out)
}
