//! `run`, `simulate` and `modes`: the library's calls with the GIL released, results as plain
//! dicts of numpy arrays (SI units; the Python layer documents shapes) plus the JSON summary the
//! CLI prints with `--format json`.

use crate::errors::{from_model, from_pipeline, model_error, solve_error};
use crate::model::{document, spec};
use epicyclic::analysis::{AnalysisError, LoadSharing};
use epicyclic::assembly::{assemble, System};
use epicyclic::modal::ModalAnalysis;
use epicyclic::model::Document;
use epicyclic::model::TrainSpec;
use epicyclic::model::{InitialState, IntegratorKind};
use epicyclic::solve::{Flow, Observer, Sample, Trajectory};
use epicyclic::summary::RunSummary;
use epicyclic::{
    PeriodicRun, RunOptions, SimulationRequest, SimulationRun, TimeVaryingRun, DEFAULT_STEPS_PER_MESH_PERIOD,
};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::time::{Duration, Instant};

/// How often a long call looks for Ctrl-C (it takes the GIL for a moment to do so).
pub const SIGNAL_INTERVAL: Duration = Duration::from_millis(100);

/// `rows × cols` array from rows of equal length (`cols` given for the empty case).
pub fn matrix<'py>(py: Python<'py>, rows: &[Vec<f64>], cols: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    let array = Array2::from_shape_vec((rows.len(), cols), flat)
        .map_err(|e| solve_error(format!("internal error: ragged result: {e}")))?;
    Ok(array.into_pyarray(py))
}

/// A numpy vector.
pub fn vector<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// Stage × star table of a per-star quantity. The star train's stages have equal star counts;
/// mesh groups of a planetary train with fewer planets than the largest group are padded with NaN.
fn per_star<'py>(
    py: Python<'py>,
    sharing: &LoadSharing,
    pick: impl Fn(&epicyclic::analysis::StageSharing) -> &Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let cols = sharing.stages.iter().map(|s| pick(s).len()).max().unwrap_or(0);
    let rows: Vec<Vec<f64>> = sharing
        .stages
        .iter()
        .map(|s| {
            let mut row = pick(s).clone();
            row.resize(cols, f64::NAN);
            row
        })
        .collect();
    matrix(py, &rows, cols)
}

/// The load-sharing arrays into `out`.
fn put_sharing(py: Python<'_>, out: &Bound<'_, PyDict>, sharing: &LoadSharing) -> PyResult<()> {
    out.set_item("lsc", vector(py, sharing.stages.iter().map(|s| s.lsc).collect()))?;
    out.set_item("peak_lsc", vector(py, sharing.stages.iter().map(|s| s.peak_lsc).collect()))?;
    out.set_item("star_max", per_star(py, sharing, |s| &s.star_max)?)?;
    out.set_item("star_min", per_star(py, sharing, |s| &s.star_min)?)?;
    out.set_item("star_max_time_s", per_star(py, sharing, |s| &s.star_max_time_s)?)?;
    out.set_item("star_min_time_s", per_star(py, sharing, |s| &s.star_min_time_s)?)?;
    out.set_item("mean_force_n", per_star(py, sharing, |s| &s.mean_force_n)?)?;
    out.set_item("max_force_n", per_star(py, sharing, |s| &s.max_force_n)?)?;
    out.set_item("nominal_force_n", vector(py, sharing.stages.iter().map(|s| s.nominal_force_n).collect()))?;
    out.set_item("mean_output_torque_nm", sharing.mean_output_torque_nm)?;
    out.set_item("window_s", sharing.window_s)?;
    Ok(())
}

/// Names of the stages and meshes (`stage1_star2`), in the order of the arrays' columns.
fn put_names(out: &Bound<'_, PyDict>, system: &System) -> PyResult<()> {
    let stages: Vec<&str> = system.stages.iter().map(|s| s.name.as_str()).collect();
    let meshes: Vec<String> =
        system.meshes.iter().map(|m| format!("stage{}_star{}", m.stage + 1, m.star + 1)).collect();
    out.set_item("stage_names", stages)?;
    out.set_item("mesh_names", meshes)?;
    Ok(())
}

/// The pretty JSON the CLI prints with `--format json`.
pub fn summary_json<S: serde::Serialize>(summary: &S) -> PyResult<String> {
    serde_json::to_string_pretty(summary).map_err(|e| solve_error(format!("serialising the summary: {e}")))
}

/// A steady-state run as the Python layer sees it, whichever solver produced it.
pub struct Steady<'a> {
    /// The assembled system (stage and mesh names).
    pub system: &'a System,
    /// Load sharing over the period.
    pub sharing: &'a LoadSharing,
    /// Sample times [s].
    pub times_s: &'a [f64],
    /// Mesh forces at the samples [N].
    pub forces_n: &'a [Vec<f64>],
    /// Common period [s].
    pub period_s: f64,
    /// Wall-clock time of the library's run [s].
    pub wall_time_s: f64,
}

/// The result dictionary of `run`: summary JSON, samples, names and load sharing.
pub fn steady_dict<'py, S: serde::Serialize>(
    py: Python<'py>,
    summary: &S,
    s: &Steady<'_>,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("summary_json", summary_json(summary)?)?;
    out.set_item("times_s", vector(py, s.times_s.to_vec()))?;
    out.set_item("mesh_forces_n", matrix(py, s.forces_n, s.system.meshes.len())?)?;
    out.set_item("period_s", s.period_s)?;
    out.set_item("wall_time_s", s.wall_time_s)?;
    put_names(&out, s.system)?;
    put_sharing(py, &out, s.sharing)?;
    Ok(out)
}

/// The exact periodic steady state of `model` (`epicyclic run`).
#[pyfunction]
#[pyo3(signature = (model, label, samples_per_fastest_period = 200))]
pub fn run<'py>(
    py: Python<'py>,
    model: &str,
    label: String,
    samples_per_fastest_period: usize,
) -> PyResult<Bound<'py, PyDict>> {
    if samples_per_fastest_period < 4 {
        return Err(model_error(
            format!("samples_per_fastest_period = {samples_per_fastest_period}: expected at least 4"),
            Some("samples_per_fastest_period".into()),
        ));
    }
    if let Document::Topology(topology) = document(model)? {
        return crate::planetary::run(py, &topology, label, RunOptions { samples_per_fastest_period });
    }
    let spec = spec(model)?;
    let train = spec.validate().map_err(from_model)?;
    if train.is_linear_time_periodic() {
        return run_time_varying(py, &spec, label);
    }
    let options = RunOptions { samples_per_fastest_period };
    let started = Instant::now();
    let run = py
        .detach(|| PeriodicRun::with_options(&spec, options))
        .map_err(|e| from_pipeline(e, "exact periodic solution"))?;
    let wall_time_s = started.elapsed().as_secs_f64();
    let summary = RunSummary::periodic(label, &run);
    let steady = Steady {
        system: &run.system,
        sharing: &run.sharing,
        times_s: &run.times_s,
        forces_n: &run.mesh_forces_n,
        period_s: run.solution.period_s,
        wall_time_s,
    };
    steady_dict(py, &summary, &steady)
}

/// The periodic steady state of a linear model with time-varying mesh stiffness (monodromy
/// shooting, as `epicyclic run` does for such a model).
fn run_time_varying<'py>(py: Python<'py>, spec: &TrainSpec, label: String) -> PyResult<Bound<'py, PyDict>> {
    let started = Instant::now();
    let run = py
        .detach(|| TimeVaryingRun::new(spec, DEFAULT_STEPS_PER_MESH_PERIOD))
        .map_err(|e| from_pipeline(e, "periodic solution with time-varying stiffness"))?;
    let wall_time_s = started.elapsed().as_secs_f64();
    let summary = RunSummary::time_varying(label, &run);
    let steady = Steady {
        system: &run.system,
        sharing: &run.sharing,
        times_s: &run.times_s,
        forces_n: &run.mesh_forces_n,
        period_s: run.solution.period_s,
        wall_time_s,
    };
    steady_dict(py, &summary, &steady)
}

/// Stops a time integration when Python has a pending signal (Ctrl-C), checked every
/// [`SIGNAL_INTERVAL`]; the signal's exception is kept to be raised after the run.
pub struct Interrupt {
    last: Instant,
    /// The exception of the signal handler (`KeyboardInterrupt`), once one ran.
    pub error: Option<PyErr>,
}

impl Interrupt {
    /// A fresh check.
    pub fn new() -> Self {
        Self { last: Instant::now(), error: None }
    }

    /// True when the call should stop (checks at most every [`SIGNAL_INTERVAL`]).
    pub fn pending(&mut self) -> bool {
        if self.error.is_none() && self.last.elapsed() >= SIGNAL_INTERVAL {
            self.last = Instant::now();
            self.error = Python::attach(|py| py.check_signals()).err();
        }
        self.error.is_some()
    }
}

impl Observer for Interrupt {
    fn observe(&mut self, _: &Sample<'_>) -> Flow {
        if self.pending() {
            Flow::Stop
        } else {
            Flow::Continue
        }
    }
}

fn integrator(name: Option<&str>) -> PyResult<Option<IntegratorKind>> {
    match name {
        None => Ok(None),
        Some("hht") => Ok(Some(IntegratorKind::Hht)),
        Some("dopri5") => Ok(Some(IntegratorKind::DormandPrince)),
        Some(other) => Err(model_error(
            format!("method = \"{other}\": expected \"hht\" or \"dopri5\""),
            Some("method".into()),
        )),
    }
}

fn initial_state(name: Option<&str>) -> PyResult<Option<InitialState>> {
    match name {
        None => Ok(None),
        Some("static") => Ok(Some(InitialState::FrozenStatic)),
        Some("zero") => Ok(Some(InitialState::Zero)),
        Some(other) => Err(model_error(
            format!("initial = \"{other}\": expected \"static\" or \"zero\""),
            Some("initial".into()),
        )),
    }
}

/// A time integration of `model` (`epicyclic simulate`), with the model's `[simulation]` settings
/// replaced by the arguments given.
#[pyfunction]
#[pyo3(signature = (model, label, method=None, t_end_s=None, dt_s=None, rtol=None, atol=None,
    fixed_step_s=None, window_s=None, output_dt_s=None, initial=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    model: &str,
    label: String,
    method: Option<&str>,
    t_end_s: Option<f64>,
    dt_s: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    fixed_step_s: Option<f64>,
    window_s: Option<(f64, f64)>,
    output_dt_s: Option<f64>,
    initial: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let request = SimulationRequest {
        method: integrator(method)?,
        t_end_s,
        dt_s,
        rtol,
        atol,
        fixed_step_s,
        window_s,
        output_dt_s,
        initial: initial_state(initial)?,
    };
    if let Document::Topology(topology) = document(model)? {
        return crate::planetary::simulate(py, &topology, label, &request);
    }
    let mut train = spec(model)?.validate().map_err(from_model)?;
    let config = request.configure(&mut train).map_err(from_model)?;
    let mut interrupt = Interrupt::new();
    let result = py.detach(|| SimulationRun::new(train, config, &mut interrupt));
    if let Some(signal) = interrupt.error {
        return Err(signal);
    }
    let run = result.map_err(|e| from_pipeline(e, "time integration"))?;
    simulation_dict(py, label, &run)
}

fn simulation_dict<'py>(py: Python<'py>, label: String, run: &SimulationRun) -> PyResult<Bound<'py, PyDict>> {
    let summary = RunSummary::simulation(label, run);
    integration_dict(py, &summary, &run.system, &run.trajectory, &run.sharing)
}

/// The result dictionary of `simulate`: summary JSON, the trajectory, names and load sharing (or
/// why it is undefined).
pub fn integration_dict<'py, S: serde::Serialize>(
    py: Python<'py>,
    summary: &S,
    system: &System,
    trajectory: &Trajectory,
    sharing: &Result<LoadSharing, AnalysisError>,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("summary_json", summary_json(summary)?)?;
    out.set_item("times_s", vector(py, trajectory.times_s.clone()))?;
    out.set_item("mesh_forces_n", matrix(py, &trajectory.mesh_forces_n, system.meshes.len())?)?;
    put_names(&out, system)?;
    match sharing {
        Ok(sharing) => put_sharing(py, &out, sharing)?,
        Err(e) => out.set_item("sharing_error", e.to_string())?,
    }
    Ok(out)
}

/// The modal analysis of `model` (`epicyclic modes`): undamped modes lowest first. A planetary
/// (topology-form) model gives its train modes with their classes instead (see
/// [`crate::planetary::modes`]).
#[pyfunction]
pub fn modes<'py>(py: Python<'py>, model: &str) -> PyResult<Bound<'py, PyDict>> {
    if let Document::Topology(topology) = document(model)? {
        return crate::planetary::modes(py, &topology);
    }
    let train = spec(model)?.validate().map_err(from_model)?;
    let (system, analysis) = py.detach(|| {
        let system = assemble(&train).map_err(|e| model_error(e.to_string(), None))?;
        let analysis =
            ModalAnalysis::new(&system).map_err(|e| solve_error(format!("modal analysis: {e}")))?;
        Ok::<_, PyErr>((system, analysis))
    })?;
    let m = &analysis.modes;
    let hz = |w: f64| w / std::f64::consts::TAU;
    let nan = f64::NAN;
    let out = PyDict::new(py);
    out.set_item(
        "frequencies_hz",
        vector(py, m.iter().map(|x| hz(x.natural_frequency_rad_per_s)).collect()),
    )?;
    let damping = |f: fn(&epicyclic::modal::ModalDamping) -> f64| -> Vec<f64> {
        m.iter().map(|x| x.damping.as_ref().map_or(nan, f)).collect()
    };
    out.set_item("damping_ratios", vector(py, damping(|d| d.damping_ratio)))?;
    out.set_item(
        "damped_frequencies_hz",
        vector(py, damping(|d| d.damped_frequency_rad_per_s / std::f64::consts::TAU)),
    )?;
    out.set_item("decay_time_constants_s", vector(py, damping(|d| d.decay_time_constant_s)))?;
    out.set_item("classes", m.iter().map(|x| x.class.label()).collect::<Vec<_>>())?;
    out.set_item("multiplicities", m.iter().map(|x| x.multiplicity).collect::<Vec<_>>())?;
    out.set_item("groups", m.iter().map(|x| x.group).collect::<Vec<_>>())?;
    let shapes: Vec<Vec<f64>> =
        (0..system.dof_count()).map(|i| m.iter().map(|x| x.shape[i]).collect()).collect();
    out.set_item("shapes", matrix(py, &shapes, m.len())?)?;
    out.set_item("dof_names", (0..system.dof_count()).map(|i| system.dof_name(i)).collect::<Vec<_>>())?;
    Ok(out)
}
