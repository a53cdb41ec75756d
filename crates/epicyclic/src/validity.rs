//! Validity warnings on results: outputs that a model computes faithfully but that its physics
//! does not cover. They go to the user (stderr and `warnings: [...]` in the JSON), never silently.

use crate::analysis::LoadSharing;
use crate::assembly::System;
use crate::gear::Flank;
use crate::modal::{train_excitations, ExcitationKind, ModalAnalysis};
use crate::model::{human_number, GearTrain};
use std::f64::consts::TAU;

/// A stage whose mesh stiffness exceeds its ISO 6336 c_γα·b estimate by more than this factor is
/// warned about (MONTECARLO.md §3.3, issue 12): LSC − 1 scales nearly with the series stiffness
/// of each star's path, so a stiffness far above what the face width can carry overstates the
/// load-sharing spread (the paper's Table 2 values correspond to about 1 m of face width).
pub const STIFFNESS_RATIO_LIMIT: f64 = 2.0;

/// A warning for every stage whose mean mesh stiffness k̄ [N/m] exceeds [`STIFFNESS_RATIO_LIMIT`]
/// times the ISO 6336-1 Method B estimate c_γα·b of its drive flank (the model's own geometry,
/// material and line load, as `epicyclic stiffness` computes it), naming the stage, both
/// stiffnesses, the ratio, the face width the value corresponds to, and what to use instead.
pub fn stiffness_warnings(train: &GearTrain) -> Vec<String> {
    let mut out = Vec::new();
    for (k, stage) in train.stages.iter().enumerate() {
        let iso = stage.iso(Flank::Drive);
        let (given, estimate) = (stage.stiffness_n_per_m, iso.k_n_per_m);
        if !(estimate > 0.0 && given > STIFFNESS_RATIO_LIMIT * estimate) {
            continue;
        }
        let b_mm = stage.mesh.face_width_m * 1e3;
        let equivalent_mm = given / (iso.c_gamma_alpha_n_per_mm_um * 1e6);
        out.push(format!(
            "stage{n}.mesh_stiffness_n_per_m = {} N/m is {}× the ISO 6336 estimate c_γα·b = {} N/m for its {} mm face width (c_γα = {} N/(mm·µm); the value corresponds to about {} mm of face width): the load-sharing spread is overstated; use the ISO stiffness (`--preset realistic`, or stage{n}.stiffness_mean = \"Iso6336\" in the model), see `epicyclic stiffness`",
            scientific(given),
            human_number(round3(given / estimate)),
            scientific(estimate),
            human_number(round3(b_mm)),
            human_number(round3(iso.c_gamma_alpha_n_per_mm_um)),
            human_number(round3(equivalent_mm)),
            n = k + 1,
        ));
    }
    out
}

/// A warning for every star of a stage with a linear mesh law whose mesh force falls to zero or
/// below (minimum LSC ≤ 0): the linear law then carries tension, which real teeth cannot, so the
/// load sharing there is not physical. Stages with a contact law (their force stops at zero) are
/// not reported.
pub fn tension_warnings(system: &System, sharing: &LoadSharing) -> Vec<String> {
    let mut out = Vec::new();
    for (s, stage) in sharing.stages.iter().enumerate() {
        let linear = system
            .stages
            .get(s)
            .is_some_and(|st| st.meshes.iter().all(|&m| system.meshes[m].law.is_linear()));
        if !linear {
            continue;
        }
        let tense: Vec<String> = stage
            .star_min
            .iter()
            .enumerate()
            .filter(|(_, &lsc)| lsc <= 0.0)
            .map(|(i, &lsc)| format!("star {} (min LSC {})", i + 1, human_number(lsc)))
            .collect();
        if !tense.is_empty() {
            out.push(format!(
                "{}: the mesh force falls to zero or below at {}: the linear law carries tension there, which teeth cannot, so this load sharing is not physical; run `simulate` with stage{}.law = {{ kind = \"ContactLoss\" }} (or Backlash)",
                stage.name,
                tense.join(", "),
                s + 1
            ));
        }
    }
    out
}

/// The first non-finite mesh force of a sampled history, named (`stage 1 star 2 mesh force at
/// t = 0.0125 s`), or `None` when every force is finite: the output guard of the user-level runs.
pub fn first_non_finite_force(system: &System, times_s: &[f64], forces_n: &[Vec<f64>]) -> Option<String> {
    times_s.iter().zip(forces_n).find_map(|(t, row)| {
        row.iter().position(|f| !f.is_finite()).map(|m| {
            let name = system.meshes.get(m).map_or_else(|| format!("mesh {m}"), |mesh| mesh.name.clone());
            format!("the {name} mesh force at t = {} s is {}", human_number(*t), row[m])
        })
    })
}

/// An excitation within this fraction of a natural frequency is warned about as resonant
/// ("within a few per cent"): at 5 % off resonance the dynamic amplification of a lightly damped
/// mode is already 1 / (1 − 0.95²) ≈ 10, so the response there depends on the damping.
pub const RESONANCE_BAND: f64 = 0.05;

/// Fewest fixed time steps per period of the fastest motion the integrator must follow: with
/// 20 steps (ω Δt ≈ 0.31) HHT's period error (ω Δt)² / 12 is below 1 % and its numerical damping
/// negligible.
pub const STEPS_PER_PERIOD: f64 = 20.0;

/// Modes up to this multiple of the highest excitation frequency respond dynamically and must be
/// followed (a mode at three times the forcing still amplifies it by 1 / (1 − 1/9) ≈ 1.125);
/// stiffer modes respond quasi-statically, and HHT may damp them.
pub const FOLLOWED_MODE_FACTOR: f64 = 3.0;

/// The excitations present in the response at the operating speed, as (label, ω [rad/s]): every
/// rotor's once-per-revolution (eccentricity, runout) and, for a stage whose meshes vary over
/// the mesh cycle or follow a contact law, mesh harmonics 1–3. A linear constant-stiffness mesh
/// does not excite at its mesh frequency, so that line is left out.
pub fn present_excitations(train: &GearTrain, system: &System) -> Vec<(String, f64)> {
    let speed = train.input_speed_rad_per_s.abs();
    let mesh_varies = |stage: usize| {
        system
            .stages
            .get(stage)
            .is_some_and(|st| st.meshes.iter().any(|&m| !system.meshes[m].is_linear_time_invariant()))
    };
    train_excitations(train, system, 1, 3)
        .into_iter()
        .filter(|e| match e.kind {
            ExcitationKind::Rotation { .. } => true,
            ExcitationKind::Mesh { stage } => mesh_varies(stage),
        })
        .map(|e| (e.name, e.order * speed))
        .filter(|(_, w)| *w > 0.0)
        .collect()
}

/// A warning for every excitation at the operating speed within [`RESONANCE_BAND`] of a natural
/// frequency, naming both frequencies, the mode, its damping ratio and the peak amplification
/// 1 / (2ζ) it implies: the response there is resonant and as uncertain as the damping.
pub fn resonance_warnings(train: &GearTrain, system: &System, modes: &ModalAnalysis) -> Vec<String> {
    let mut out = Vec::new();
    for (name, w) in present_excitations(train, system) {
        let near = modes.groups.iter().find(|g| {
            let wn = g.natural_frequency_rad_per_s;
            wn > 0.0 && (w - wn).abs() <= RESONANCE_BAND * wn
        });
        let Some(group) = near else { continue };
        let mode = &modes.modes[group.first_mode];
        let damping = match mode.damping.map(|d| d.damping_ratio) {
            Some(z) if z > 0.0 => format!(
                "damping ratio {} % (peak amplification about {})",
                human_number(round3(100.0 * z)),
                human_number(round3(1.0 / (2.0 * z)))
            ),
            Some(_) => "no damping (the resonant response is unbounded)".to_string(),
            None => "damping unknown".to_string(),
        };
        let wn = group.natural_frequency_rad_per_s;
        out.push(format!(
            "resonance: the {name} excitation at {} Hz lies {} % from mode {} ({}) at {} Hz, {damping}: the response there depends on the damping; check it, or move the speed (operating.input_speed_rpm) away",
            human_number(round3(w / TAU)),
            human_number(round3(100.0 * (w - wn).abs() / wn)),
            group.first_mode + 1,
            group.class.label(),
            human_number(round3(wn / TAU)),
        ));
    }
    out
}

/// A warning when a fixed time step `dt_s` [s] gives fewer than [`STEPS_PER_PERIOD`] steps per
/// period of the fastest motion the integrator must follow: the highest excitation present, every
/// mode up to [`FOLLOWED_MODE_FACTOR`] times it and, with a contact law (contact loss rings the
/// meshes), the lowest mode whose strain energy lies mostly in the meshes.
pub fn time_step_warning(
    train: &GearTrain,
    system: &System,
    modes: &ModalAnalysis,
    dt_s: f64,
) -> Option<String> {
    let excitations = present_excitations(train, system);
    let (exc_name, exc_w) = excitations.iter().max_by(|a, b| a.1.total_cmp(&b.1))?.clone();
    let mut fastest = (format!("the {exc_name} excitation"), exc_w);
    // modes ascend: the highest one followed is the last at or below the factor
    let followed =
        modes.modes.iter().rev().find(|m| m.natural_frequency_rad_per_s <= FOLLOWED_MODE_FACTOR * exc_w);
    if let Some(m) = followed {
        fastest = (format!("mode {} ({})", m.index + 1, m.class.label()), m.natural_frequency_rad_per_s);
    }
    let contact = system.meshes.iter().any(|m| !m.law.is_linear());
    let mesh_mode = modes.modes.iter().find(|m| m.energy.meshes > 0.5 && m.natural_frequency_rad_per_s > 0.0);
    if let Some(m) = mesh_mode.filter(|m| contact && m.natural_frequency_rad_per_s > fastest.1) {
        fastest = (
            format!("mesh mode {} ({}, rung by contact loss)", m.index + 1, m.class.label()),
            m.natural_frequency_rad_per_s,
        );
    }
    let steps = TAU / (fastest.1 * dt_s);
    (steps < STEPS_PER_PERIOD).then(|| {
        format!(
            "time step: simulation.dt_s = {} s gives {} steps per period of {} at {} Hz, fewer than {}: the integrator does not resolve it; use simulation.dt_s ≤ {} s",
            human_number(dt_s),
            human_number(round3(steps)),
            fastest.0,
            human_number(round3(fastest.1 / TAU)),
            STEPS_PER_PERIOD,
            human_number(round3(TAU / (fastest.1 * STEPS_PER_PERIOD)))
        )
    })
}

/// `v` to three significant digits in scientific notation, as stiffnesses are written
/// (`2e10`, `1.86e9`).
fn scientific(v: f64) -> String {
    let text = format!("{v:.2e}");
    match text.split_once('e') {
        Some((mantissa, exponent)) if mantissa.contains('.') => {
            format!("{}e{exponent}", mantissa.trim_end_matches('0').trim_end_matches('.'))
        }
        _ => text,
    }
}

/// `v` to three significant digits (for frequencies and ratios in warnings).
fn round3(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(2 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
}
