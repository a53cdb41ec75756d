//! The influence map of a planetary (topology) train (MONTECARLO.md §2 on PLANETARY.md's model):
//! every source's mesh-force influence H_mj comes from the exact periodic solve that
//! [`PlanetaryRun`](crate::PlanetaryRun) uses ([`PeriodicSolution`] on the assembled system with
//! the carrier-frame terms C + Ω_c G and K − Ω_c² K_Ω), run on the error-free, unloaded train with
//! that one source at unit value. The response is linear in the source, so
//! `F_m(θ) = F̄_m + Σ_j Re(H_mj w_j e^{i n_j θ})` is exact for the linear model.
//!
//! Frequencies are those of PLANETARY.md §6.3 in the carrier frame: each rotor's speed relative
//! to the carrier is an integer multiple n of the common base frequency Ω₀ of MODEL.md §9
//! (gcd/lcm of the reduced speed ratios), so every mesh force is a trigonometric polynomial in
//! θ = Ω₀ t and the certified maximum of §2.4 applies. With the source at w = 1, a rotating
//! response `Im(F̂ e^{iωt})` gives `H = −i F̂`; a constant one gives `Re H` = the static force, and
//! for a vector a second solve at w = i gives `Im H` = −its static force.

use super::influence::{InfluenceError, InfluenceMap, Solved};
use super::sources::{Source, SourceType, TopologyPart};
use super::ErrorModel;
use crate::assembly::{assemble_topology, System};
use crate::model::{BodyErrors, Topology};
use crate::solve::{fundamental_ratio, PeriodicSolution};

/// Largest harmonic n of Ω₀ a planetary study accepts: the grid has n_t = max(32, 8 n_max)
/// points, a power of two, so at most 2048 points per period (each sample's cost grows with
/// n_t × the number of harmonics). A model whose speed ratios have large denominators (tooth
/// counts without common factors) has a small Ω₀ and high harmonics; it is refused naming them.
pub const MAX_HARMONIC: u32 = 256;

/// The model fields of a topology that must be linear, time-invariant and turning.
fn check_linear(topo: &Topology) -> Result<(), InfluenceError> {
    let not_linear = |field: String, value: String, expected: &str| InfluenceError::NotLinear {
        field,
        value,
        expected: expected.into(),
    };
    for (s, set) in topo.planet_sets.iter().enumerate() {
        for (k, st) in set.steps.iter().enumerate() {
            for (m, mesh) in st.meshes.iter().enumerate() {
                let path = format!("planet_set[{s}].steps[{k}].meshes[{m}]");
                if !mesh.law.is_linear() {
                    let value =
                        format!("{:?}", mesh.law).split([' ', '{', '(']).next().unwrap_or("").to_string();
                    return Err(not_linear(
                        format!("{path}.law"),
                        value,
                        "the linear mesh law (superposition of error influences)",
                    ));
                }
                if mesh.stiffness_model != crate::mesh::StiffnessModel::Constant {
                    return Err(not_linear(
                        format!("{path}.stiffness_model"),
                        format!("\"{:?}\"", mesh.stiffness_model),
                        "constant stiffness (\"Constant\")",
                    ));
                }
            }
        }
    }
    for (field, v) in
        [("operating.speed_ramp_s", topo.speed_ramp_s), ("operating.torque_ramp_s", topo.torque_ramp_s)]
    {
        if let Some(v) = v {
            return Err(not_linear(
                field.into(),
                format!("{v} s"),
                "constant speed and torque (omit the ramp)",
            ));
        }
    }
    if topo.input_speed_rad_per_s == 0.0 {
        return Err(not_linear(
            "operating.input_speed_rpm".into(),
            "0 r/min".into(),
            "a turning train (the window of the maximum is its common period)",
        ));
    }
    Ok(())
}

/// The train with every deterministic error zero.
fn error_free(topo: &Topology) -> Topology {
    let mut t = topo.clone();
    t.members.iter_mut().for_each(|m| m.errors = BodyErrors::NONE);
    for set in &mut t.planet_sets {
        set.pin_errors_m.iter_mut().for_each(|e| *e = (0.0, 0.0));
        for st in &mut set.steps {
            st.planets.iter_mut().for_each(|p| p.errors = BodyErrors::NONE);
            st.meshes.iter_mut().for_each(|m| m.extra_error_m.iter_mut().for_each(|e| *e = 0.0));
        }
    }
    t
}

/// Adds the value (x, y) of source `s` (a vector in the carrier frame at t = 0, or the scalar x)
/// to the deterministic errors of `topo` (PLANETARY.md B7: phases in the carrier frame; pin-hole
/// errors in the local radial/tangential components of the planet's pin).
pub(super) fn add_source(topo: &mut Topology, s: &Source, (x, y): (f64, f64)) {
    let Some(body) = s.body.topology else { return };
    let i = s.body.star;
    let gear = |e: &mut BodyErrors| {
        let (r, p) = (x.hypot(y), y.atan2(x));
        match s.kind {
            SourceType::Eccentricity => (e.eccentricity_m, e.eccentricity_phase_rad) = (r, p),
            SourceType::Runout => (e.runout_m, e.runout_phase_rad) = (r, p),
            SourceType::Installation => (e.installation_m, e.installation_phase_rad) = (r, p),
            SourceType::BasePitch => e.base_pitch_m += x,
            SourceType::Profile => e.profile_m += x,
            _ => {}
        }
    };
    match body.part {
        TopologyPart::Member { member } => gear(&mut topo.members[member].errors),
        TopologyPart::Planet { set, step } => gear(&mut topo.planet_sets[set].steps[step].planets[i].errors),
        TopologyPart::Pin { set } => {
            let set = &mut topo.planet_sets[set];
            let (sn, cs) = set.angles_rad[i].sin_cos();
            let pin = &mut set.pin_errors_m[i];
            match s.kind {
                SourceType::PinRadial => pin.0 += x,
                SourceType::PinTangential => pin.1 += x,
                SourceType::Installation => {
                    pin.0 += x * cs + y * sn;
                    pin.1 += -x * sn + y * cs;
                }
                _ => {}
            }
        }
    }
}

/// The system and exact periodic response of `clean` with source `s` at the value `w` and no
/// loads (so the response is the source's alone).
fn unit_response(
    clean: &Topology,
    s: &Source,
    w: (f64, f64),
) -> Result<(System, PeriodicSolution), InfluenceError> {
    let mut t = clean.clone();
    add_source(&mut t, s, w);
    let mut system = assemble_topology(&t);
    system.loads.clear();
    let solution = PeriodicSolution::solve(&system).map_err(|e| InfluenceError::Solve(e.to_string()))?;
    Ok((system, solution))
}

/// H_mj, ψ_mj and the harmonic of one source from its unit responses.
fn solve_source(clean: &Topology, s: &Source, rotor_n: &[i64]) -> Result<Solved, InfluenceError> {
    let (system, x) = unit_response(clean, s, (1.0, 0.0))?;
    if let Some(h) = x.harmonics.first() {
        if x.harmonics.len() > 1 {
            return Err(InfluenceError::Solve(format!(
                "source {} excites more than one frequency",
                s.label()
            )));
        }
        // e_m = Im(P e^{iΘ}) = Re(−iP e^{iΘ}), F_m = Im(F̂ e^{iΘ}) = Re(−iF̂ e^{iΘ})
        let influence = h.force_re.iter().zip(&h.force_im).map(|(&re, &im)| (im, -re)).collect();
        let projection = system
            .meshes
            .iter()
            .map(|m| {
                m.error
                    .harmonics
                    .iter()
                    .filter(|p| p.rotor == h.rotor)
                    .fold((0.0, 0.0), |a, p| (a.0 + p.im, a.1 - p.re))
            })
            .collect();
        return Ok(Solved { source: s.clone(), harmonic: rotor_n[h.rotor], projection, influence });
    }
    let constant = |sys: &System| sys.meshes.iter().map(|m| m.error.constant_m).collect::<Vec<f64>>();
    let (fx, ex) = (x.mean.mesh_forces_n.clone(), constant(&system));
    let (fy, ey) = if s.kind.is_vector() {
        let (sys_y, y) = unit_response(clean, s, (0.0, 1.0))?;
        (y.mean.mesh_forces_n.clone(), constant(&sys_y))
    } else {
        (vec![0.0; fx.len()], vec![0.0; ex.len()])
    };
    // Re(H (x + iy)) = H_re x − H_im y: the response to y = 1 is −H_im
    let influence = fx.iter().zip(&fy).map(|(&a, &b)| (a, -b)).collect();
    let projection = ex.iter().zip(&ey).map(|(&a, &b)| (a, -b)).collect();
    Ok(Solved { source: s.clone(), harmonic: 0, projection, influence })
}

/// Signed harmonic number of every rotor of `system` (its speed relative to the carrier over
/// Ω₀), the fundamental Ω₀ [rad/s], refusing harmonics above [`MAX_HARMONIC`].
fn harmonics(system: &System) -> Result<(Vec<i64>, f64), InfluenceError> {
    let ratios: Vec<(i64, i64)> = system.rotors.iter().map(|r| (r.ratio_num, r.ratio_den)).collect();
    let f = fundamental_ratio(&ratios);
    let n: Vec<i64> = system.rotors.iter().map(|r| (r.ratio() / f).round() as i64).collect();
    for (r, &k) in system.rotors.iter().zip(&n) {
        let exact = (r.ratio() / f - k as f64).abs() <= 1e-9 * (k.abs() as f64).max(1.0);
        if !exact || k.unsigned_abs() > u64::from(MAX_HARMONIC) {
            return Err(InfluenceError::Harmonics {
                rotor: r.name.clone(),
                ratio: format!("{}/{}", r.ratio_num, r.ratio_den),
                harmonic: k,
                limit: MAX_HARMONIC,
            });
        }
    }
    Ok((n, system.drive.speed_rad_per_s * f))
}

impl InfluenceMap {
    /// The precompute of §2.2 for a planetary (topology) train and the sources of `model`:
    /// stages are the mesh groups, their meshes in planet order. Refuses (naming the field) a
    /// nonlinear, time-varying or resting train, an unanchored one (free rotations or centripetal
    /// softening), and one whose harmonics exceed [`MAX_HARMONIC`].
    pub fn from_topology(topo: &Topology, model: &ErrorModel) -> Result<Self, InfluenceError> {
        check_linear(topo)?;
        let clean = error_free(topo);
        let system = assemble_topology(&clean);
        let carrier = topo.planet_sets.first().map_or(0.0, |_| topo.carrier_speed_rad_per_s(0));
        crate::planetary::check_anchored(&system, carrier)
            .map_err(|e| InfluenceError::Assembly(e.to_string()))?;
        let (rotor_n, fundamental) = harmonics(&system)?;
        let mean = PeriodicSolution::solve(&system).map_err(|e| InfluenceError::Solve(e.to_string()))?;
        let solved =
            model.sources.iter().map(|s| solve_source(&clean, s, &rotor_n)).collect::<Result<Vec<_>, _>>()?;
        Ok(Self::from_solved(mean.mean.mesh_forces_n, &system, solved, fundamental))
    }

    /// The topology with the source values `w` (one per column, as a sample draws them) as its
    /// deterministic errors, every other error zero: the model a direct [`PlanetaryRun`]
    /// (crate::PlanetaryRun) of that sample solves.
    pub fn topology_with(&self, topo: &Topology, w: &[(f64, f64)]) -> Topology {
        let mut t = error_free(topo);
        for (c, &v) in self.columns.iter().zip(w) {
            add_source(&mut t, &c.source, v);
        }
        t
    }
}
