//! The computations of `epicyclic verify`: the lumped model and the tooth-contact model on the
//! same case (CONTACT.md §8 CO9, §9).
//!
//! * Steady cases (no ramps): quasi-static over one common period, 1200 samples, every extreme
//!   refined on a 1e-4 s grid over ± one sample spacing. (a) constant stiffness, CO9a: the lumped
//!   exact periodic solution (the model's own stiffness model) against the contact model with
//!   `Normalised` slice weights; (b) time-varying stiffness, CO9b: the lumped model with MODEL.md
//!   §6.4's contact-line stiffness at the §3.6 mesh phases (frozen-time statics) against the
//!   contact model with its geometric stiffness (`Linear` weights).
//! * Dynamic cases (ramps, e.g. the ADAMS presets): time integration of both models from rest over
//!   the model's window (`[simulation]`), the lumped model with the §3.6 phases.

use anyhow::{Context, Result};
use epicyclic::analysis::LoadSharing;
use epicyclic::assembly::{assemble, System};
use epicyclic::contact::{
    contact_sim_config, refine_extremes, ContactModel, ContactRun, ContactSample, LumpedQuasiStatic,
    QuasiStatic,
};
use epicyclic::model::{SliceWeighting, StiffnessModel, TrainSpec};
use epicyclic::solve::NullObserver;
use epicyclic::{sim_config, PeriodicRun, SimulationRun};
use serde::Serialize;
use std::cell::RefCell;

/// Samples per common period of the quasi-static comparison.
pub const PERIOD_SAMPLES: usize = 1200;
/// Grid of the refinement of the extremes [s].
pub const FINE_DT_S: f64 = 1e-4;

/// What CONTACT.md expects of a comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Expectation {
    /// The oracle it comes from.
    pub source: &'static str,
    /// Largest stage-LSC difference admitted.
    pub lsc_tolerance: f64,
    /// Largest pointwise |ΔΩ| (and |ΔF|/F̄) admitted.
    pub pointwise_tolerance: f64,
    /// The expected difference and its cause, in words.
    pub cause: &'static str,
}

/// One model's side of a comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Side {
    /// How it was computed.
    pub label: String,
    /// Load sharing over the window (extremes refined for quasi-static cases).
    pub sharing: LoadSharing,
    /// Sample times [s].
    #[serde(skip)]
    pub times: Vec<f64>,
    /// Drive-flank (contact) or law (lumped) mesh forces per sample [N].
    #[serde(skip)]
    pub forces: Vec<Vec<f64>>,
}

/// The two models on one case.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// Short title.
    pub title: String,
    /// The lumped model.
    pub lumped: Side,
    /// The contact model.
    pub contact: Side,
    /// Largest pointwise |ΔΩ| over the common samples.
    pub max_lsc_difference: f64,
    /// Largest pointwise |ΔF| over the common samples, relative to F̄ of the stage.
    pub max_force_difference: f64,
    /// Largest coast-flank force of the contact model [N].
    pub max_coast_force_n: f64,
    /// The pointwise (|ΔΩ|, |ΔF|/F̄) the expectation is checked on (the same as above unless the
    /// lumped side shown is in another regime than the oracle's).
    pub checked_pointwise: (f64, f64),
    /// What CONTACT.md expects.
    pub expected: Expectation,
    /// Further measured facts, in words.
    pub notes: Vec<String>,
}

impl Comparison {
    /// Largest |ΔΩ_k| of the stage LSCs.
    pub fn lsc_difference(&self) -> f64 {
        self.lumped
            .sharing
            .stages
            .iter()
            .zip(&self.contact.sharing.stages)
            .map(|(a, b)| (a.lsc - b.lsc).abs())
            .fold(0.0, f64::max)
    }

    /// True when both differences are within the expectation.
    pub fn agrees(&self) -> bool {
        let (dl, df) = self.checked_pointwise;
        self.lsc_difference() <= self.expected.lsc_tolerance
            && dl <= self.expected.pointwise_tolerance
            && df <= self.expected.pointwise_tolerance
    }
}

fn period_times(system: &System) -> Vec<f64> {
    let period = epicyclic::solve::common_period_s(system);
    (0..PERIOD_SAMPLES).map(|k| period * k as f64 / PERIOD_SAMPLES as f64).collect()
}

fn contact_model(spec: &TrainSpec, weighting: SliceWeighting) -> Result<ContactModel> {
    let mut spec = spec.clone();
    spec.contact.weighting = weighting;
    let train = spec.validate()?;
    ContactModel::new(&train).context("building the tooth-contact model")
}

fn rows(samples: &[ContactSample]) -> Vec<Vec<f64>> {
    samples.iter().map(|s| s.meshes.iter().map(|m| m.drive_force_n).collect()).collect()
}

fn max_coast(samples: &[ContactSample]) -> f64 {
    samples.iter().flat_map(|s| s.meshes.iter().map(|m| m.coast_force_n)).fold(0.0, f64::max)
}

/// Quasi-static contact run over `times`, extremes refined.
fn contact_side(model: &ContactModel, times: &[f64], label: &str) -> Result<(Side, f64)> {
    let run = ContactRun::quasi_static(model, times)?;
    let mut sharing = run.sharing.clone()?;
    let qs = RefCell::new(QuasiStatic::new(model));
    refine_extremes(&mut sharing, &model.layout, times[1] - times[0], FINE_DT_S, |t, out| {
        let mut q = qs.borrow_mut();
        q.solve(t)?;
        for (o, f) in out.iter_mut().zip(q.flanks().chunks(2)) {
            *o = f[0].force_n;
        }
        Ok(())
    })?;
    let side = Side { label: label.to_string(), sharing, times: times.to_vec(), forces: rows(&run.samples) };
    Ok((side, max_coast(&run.samples)))
}

/// Lumped frozen-time forces over `times`, extremes refined.
fn lumped_quasi_static(system: &System, times: &[f64], label: &str) -> Result<Side> {
    let mut lq = LumpedQuasiStatic::new(system)?;
    let mut forces = Vec::with_capacity(times.len());
    for &t in times {
        let mut f = vec![0.0; system.meshes.len()];
        lq.forces_into(t, &mut f)?;
        forces.push(f);
    }
    let mut sharing = LoadSharing::from_samples(system, times, &forces)?;
    refine_extremes(&mut sharing, system, times[1] - times[0], FINE_DT_S, |t, out| lq.forces_into(t, out))?;
    Ok(Side { label: label.to_string(), sharing, times: times.to_vec(), forces })
}

/// Largest pointwise |ΔΩ| and |ΔF|/F̄ of two force histories on the same samples.
fn pointwise(system: &System, a: &[Vec<f64>], b: &[Vec<f64>]) -> (f64, f64) {
    let (mut dl, mut df) = (0.0_f64, 0.0_f64);
    for (x, y) in a.iter().zip(b) {
        for stage in &system.stages {
            let (sx, sy): (f64, f64) =
                stage.meshes.iter().map(|&m| (x[m], y[m])).fold((0.0, 0.0), |s, v| (s.0 + v.0, s.1 + v.1));
            let n = stage.meshes.len() as f64;
            for &m in &stage.meshes {
                dl = dl.max((n * x[m] / sx - n * y[m] / sy).abs());
                df = df.max((x[m] - y[m]).abs() / stage.nominal_force_n);
            }
        }
    }
    (dl, df)
}

fn compare(
    title: &str,
    system: &System,
    lumped: Side,
    contact: Side,
    coast: f64,
    expected: Expectation,
) -> Comparison {
    let (dl, df) = pointwise(system, &lumped.forces, &contact.forces);
    Comparison {
        title: title.to_string(),
        lumped,
        contact,
        max_lsc_difference: dl,
        max_force_difference: df,
        max_coast_force_n: coast,
        checked_pointwise: (dl, df),
        expected,
        notes: Vec::new(),
    }
}

/// CO9a: constant stiffness.
pub fn constant_stiffness(spec: &TrainSpec) -> Result<Comparison> {
    let train = spec.validate()?;
    let system = assemble(&train)?;
    let times = period_times(&system);
    let lumped = if train.is_linear_time_invariant() {
        let run = PeriodicRun::new(spec).context("exact periodic solution")?;
        let forces = times
            .iter()
            .map(|&t| {
                let mut f = vec![0.0; system.meshes.len()];
                run.solution.mesh_forces_into(t, &mut f);
                f
            })
            .collect();
        Side {
            label: "lumped model, exact periodic solution".into(),
            sharing: run.sharing,
            times: times.clone(),
            forces,
        }
    } else {
        lumped_quasi_static(&system, &times, "lumped model, frozen-time statics")?
    };
    let model = contact_model(spec, SliceWeighting::Normalised)?;
    let (contact, coast) = contact_side(&model, &times, "contact model, Normalised weights, quasi-static")?;
    let statics = lumped_quasi_static(&system, &times, "lumped model, frozen-time statics")?;
    let regime = pointwise(&system, &statics.forces, &contact.forces);
    let expected = Expectation {
        source: "CONTACT.md CO9a",
        lsc_tolerance: 4e-4,
        pointwise_tolerance: 5.1e-4,
        cause: "exact kinematics: the eccentricities turn with the actual (deflected) angle, and the \
                eccentric moment arms split the two stage LSCs",
    };
    let mut c = compare("constant mesh stiffness (CO9a)", &system, lumped, contact, coast, expected);
    c.checked_pointwise = regime;
    c.notes.push(format!(
        "pointwise against the lumped frozen-time statics (the contact model's regime, checked): |ΔΩ| = {:.2e}, \
         |ΔF|/F̄ = {:.2e}; the exact periodic solution above also damps the response velocity (c gᵀq̇ ≈ 1e-4 F̄)",
        regime.0, regime.1
    ));
    Ok(c)
}

/// The lumped spec with §6.4 contact-line stiffness in phase with `model` (§3.6).
pub fn in_phase_contact_line(spec: &TrainSpec, model: &ContactModel) -> TrainSpec {
    let mut lumped = spec.clone();
    let phases = model.lumped_phase_offsets();
    for (stage, phase) in [(&mut lumped.stage1, phases[0]), (&mut lumped.stage2, phases[1])] {
        stage.stiffness_model = StiffnessModel::ContactLine;
        stage.mesh_phase_offset = phase;
    }
    lumped
}

/// CO9b: time-varying stiffness.
pub fn contact_line_stiffness(spec: &TrainSpec) -> Result<Comparison> {
    let model = contact_model(spec, SliceWeighting::Linear)?;
    let lumped_train = in_phase_contact_line(spec, &model).validate()?;
    let system = assemble(&lumped_train)?;
    let times = period_times(&system);
    let lumped = lumped_quasi_static(
        &system,
        &times,
        "lumped model, §6.4 stiffness at the §3.6 phases, frozen-time statics",
    )?;
    let (contact, coast) = contact_side(&model, &times, "contact model, Linear weights, quasi-static")?;
    let default_lsc = if spec.validate()?.is_linear_time_invariant() {
        PeriodicRun::new(spec).ok().map(|r| r.sharing.stages[0].lsc)
    } else {
        None
    };
    let expected = Expectation {
        source: "CONTACT.md CO9b",
        lsc_tolerance: 4e-4,
        pointwise_tolerance: 3e-3,
        cause: "the contact positions and mesh phases follow the deflected angles (pointwise |ΔΩ| ≈ \
                2e-3); against the lumped default with constant stiffness the LSC rises by about \
                +0.0175 (+1.4 %): the time-varying stiffness of the geometry",
    };
    let mut c = compare(
        "time-varying mesh stiffness from the geometry (CO9b)",
        &system,
        lumped,
        contact,
        coast,
        expected,
    );
    if let Some(base) = default_lsc {
        let effect = c.contact.sharing.stages[0].lsc - base;
        c.notes.push(format!(
            "the contact model's stage-1 LSC exceeds the lumped default with constant stiffness ({base:.6}) by \
             {effect:+.4} ({:+.2} %; CONTACT.md: +0.0175, +1.4 %)",
            100.0 * effect / base
        ));
    }
    Ok(c)
}

/// Both models of a dynamic case, full histories from t = 0 and sharing over the window.
#[derive(Debug, Clone, Serialize)]
pub struct DynamicCase {
    /// Case label (e.g. `asymmetric 30°/20°`).
    pub label: String,
    /// The comparison over the window.
    pub comparison: Comparison,
    /// Contact-model samples from t = 0 (1 per output interval).
    #[serde(skip)]
    pub contact_samples: Vec<ContactSample>,
    /// Analytic mean force F̄ of each stage [N].
    pub nominal_force_n: [f64; 2],
    /// Time from which every mesh carries at least 95 % of F̄ for good [s].
    pub settled_s: f64,
    /// Largest drive force in the first 20 ms over the largest after [–] (1 = no overshoot).
    pub overshoot_ratio: f64,
}

fn window_side(
    label: &str,
    system: &System,
    times: &[f64],
    forces: &[Vec<f64>],
    window: (f64, f64),
) -> Result<Side> {
    let keep: Vec<usize> = (0..times.len())
        .filter(|&i| times[i] >= window.0 - 1e-9 && times[i] < window.1 * (1.0 - 1e-12))
        .collect();
    let t: Vec<f64> = keep.iter().map(|&i| times[i]).collect();
    let f: Vec<Vec<f64>> = keep.iter().map(|&i| forces[i].clone()).collect();
    Ok(Side {
        label: label.to_string(),
        sharing: LoadSharing::from_samples(system, &t, &f)?,
        times: t,
        forces: f,
    })
}

/// A dynamic case: both models integrated from rest over the model's window.
pub fn dynamic(spec: &TrainSpec, label: &str) -> Result<DynamicCase> {
    let model = contact_model(spec, spec.contact.weighting)?;
    let lumped_train = in_phase_contact_line(spec, &model).validate()?;
    let config = sim_config(&lumped_train);
    let window = lumped_train.simulation.window_s;
    let lumped =
        SimulationRun::new(lumped_train, config, &mut NullObserver).context("lumped time integration")?;
    let mut cconfig = contact_sim_config(&model);
    cconfig.output_dt_s = config.output_dt_s;
    let run =
        ContactRun::dynamic(&model, &cconfig, 0.0, (0.0, window.1)).context("contact time integration")?;
    let (lt, lf) = (&lumped.trajectory.times_s, &lumped.trajectory.mesh_forces_n);
    let lside = window_side("lumped model, HHT", &lumped.system, lt, lf, window)?;
    let times: Vec<f64> = run.samples.iter().map(|s| s.t_s).collect();
    let cside = window_side("contact model, HHT", &model.layout, &times, &rows(&run.samples), window)?;
    let expected = Expectation {
        source: "CONTACT.md §9.4 (LSC, estimate) and this implementation (pointwise, estimate)",
        lsc_tolerance: 1e-3,
        pointwise_tolerance: 3e-2,
        cause: "the mechanisms of CO9b with the IMPACT law per slice contact: the contact positions \
                follow half the 0.6 mm penetration, which shifts the contact model's mesh phase by \
                about 0.04 of a cycle against the lumped one and, on a 4–8 % p-p ripple, gives a \
                pointwise difference of a few per cent; the mesh damping varies with the contact-line \
                length",
    };
    let comparison = compare(
        &format!("dynamic case, {label}"),
        &lumped.system,
        lside,
        cside,
        max_coast(&run.samples),
        expected,
    );
    let nominal = [lumped.system.stages[0].nominal_force_n, lumped.system.stages[1].nominal_force_n];
    let per_mesh: Vec<f64> =
        lumped.system.meshes.iter().map(|m| lumped.system.stages[m.stage].nominal_force_n).collect();
    let (settled_s, overshoot_ratio) = start_up(&run.samples, &per_mesh);
    Ok(DynamicCase {
        label: label.to_string(),
        comparison,
        contact_samples: run.samples,
        nominal_force_n: nominal,
        settled_s,
        overshoot_ratio,
    })
}

/// §9.3 start-up measures: the time after which every mesh stays at ≥ 95 % of F̄, and the largest
/// drive force of the first 20 ms over the largest after it. `nominal` holds F̄ of each mesh's
/// stage, in mesh order (any number of stars).
fn start_up(samples: &[ContactSample], nominal: &[f64]) -> (f64, f64) {
    let below = |s: &ContactSample| s.meshes.iter().zip(nominal).any(|(o, &f)| o.drive_force_n < 0.95 * f);
    let settled =
        samples.iter().rposition(below).and_then(|i| samples.get(i + 1)).map_or(f64::INFINITY, |s| s.t_s);
    let peak = |early: bool| {
        samples
            .iter()
            .filter(|s| (s.t_s < 0.02) == early)
            .flat_map(|s| s.meshes.iter().map(|m| m.drive_force_n))
            .fold(0.0, f64::max)
    };
    (settled, peak(true) / peak(false))
}
