//! Validation of a topology model (PLANETARY.md §1.5): [`TopologySpec`] → [`Topology`] (SI).
//!
//! Every error names the field path (`planet_set[0].count`), the value with its unit and what
//! was expected. Geometric checks apply to members with tooth data (standard, zero-shift gears):
//! centre distance against the pin radius, the assembly condition and planet overlap. Lumped data
//! (base radii and pressure angles given directly, as `lin-parker-1999`) skip them (B11).

use super::stiffness::ToothMesh;
use super::*;
use crate::model::kinematics::{self, KinematicsError, MemberKin, MeshKin};
use crate::model::number::human_number;
use crate::model::ModelError;
use std::f64::consts::{PI, TAU};

const UM: f64 = 1e-6;
const MM: f64 = 1e-3;

fn invalid(
    path: impl Into<String>,
    value: impl std::fmt::Display,
    expected: impl Into<String>,
) -> ModelError {
    ModelError::Invalid { path: path.into(), value: value.to_string(), expected: expected.into() }
}

/// `v` if finite and above `lo` (or at `lo` when `inclusive`), else an error with its unit.
fn bounded(path: &str, v: f64, unit: &str, lo: f64, inclusive: bool) -> Result<f64, ModelError> {
    let ok = v.is_finite() && (v > lo || (inclusive && v == lo));
    let rel = if inclusive { "≥" } else { ">" };
    ok.then_some(v).ok_or_else(|| {
        invalid(path, format!("{} {unit}", human_number(v)), format!("must be a finite number {rel} {lo}"))
    })
}

/// `v` if finite (a signed quantity: a phase, a tooth error, a torque), else an error.
fn finite(path: &str, v: f64, unit: &str) -> Result<f64, ModelError> {
    v.is_finite()
        .then_some(v)
        .ok_or_else(|| invalid(path, format!("{} {unit}", human_number(v)), "must be a finite number"))
}

fn pos(path: &str, v: f64, unit: &str) -> Result<f64, ModelError> {
    bounded(path, v, unit, 0.0, false)
}

fn nonneg(path: &str, v: f64, unit: &str) -> Result<f64, ModelError> {
    bounded(path, v, unit, 0.0, true)
}

/// The carrier-frame terms (centrifugal m·Ω², gyroscopic 2·m·Ω) of the fastest body must be
/// finite numbers: a finite speed whose square overflows is refused, naming the speed.
fn check_inertia_terms(
    rpm: f64,
    speed: f64,
    members: &[Member],
    sets: &[PlanetSet],
    kinematics: &kinematics::Kinematics,
) -> Result<(), ModelError> {
    let ratios = kinematics.member_ratio.iter().chain(&kinematics.planet_ratio);
    let fastest = ratios.fold(1.0_f64, |a, r| a.max(r.abs())) * speed.abs();
    let planets = sets.iter().flat_map(|s| &s.steps).flat_map(|st| &st.planets);
    let inertia = members.iter().map(|m| m.mass_kg + m.torsional_mass_kg).sum::<f64>()
        + planets.map(|p| p.mass_kg + p.torsional_mass_kg).sum::<f64>();
    if (inertia * fastest * fastest).is_finite() {
        return Ok(());
    }
    Err(invalid(
        "operating.input_speed_rpm",
        format!("{} r/min", human_number(rpm)),
        "a speed whose centrifugal terms m·Ω² are finite numbers",
    ))
}

/// Tooth data of a gear (standard rack, zero shift): module, pressure and helix angles [SI].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Rack {
    pub(super) module_m: f64,
    pub(super) alpha_n: f64,
    pub(super) beta: f64,
}

impl Rack {
    pub(super) fn alpha_t(&self) -> f64 {
        (self.alpha_n.tan() / self.beta.cos()).atan()
    }
    pub(super) fn pitch_radius(&self, z: u32) -> f64 {
        f64::from(z) * self.module_m / self.beta.cos() / 2.0
    }
    fn base_helix(&self) -> f64 {
        (self.beta.tan() * self.alpha_t().cos()).atan()
    }
}

/// A member as validated so far, with its rack (tooth data) if any.
struct Central {
    member: Member,
    rack: Option<Rack>,
}

impl TopologySpec {
    /// Checks the model and converts it to SI.
    pub fn validate(&self) -> Result<Topology, ModelError> {
        let error_sign = match self.operating.error_sign {
            1 | -1 => f64::from(self.operating.error_sign),
            v => return Err(invalid("operating.error_sign", v, "must be +1 or -1")),
        };
        let speed =
            bounded("operating.input_speed_rpm", self.operating.input_speed_rpm, "r/min", f64::MIN, true)?
                * TAU
                / 60.0;
        let centrals =
            self.member.iter().enumerate().map(|(i, m)| central(i, m)).collect::<Result<Vec<_>, _>>()?;
        unique_names(&self.member)?;
        if self.planet_set.is_empty() {
            return Err(invalid("planet_set", "none", "at least one [[planet_set]]"));
        }
        let sets = self
            .planet_set
            .iter()
            .enumerate()
            .map(|(s, p)| planet_set(s, p, &centrals))
            .collect::<Result<Vec<_>, _>>()?;
        check_frames(&sets, &centrals)?;
        if sets.len() > 1 {
            return Err(invalid(
                "planet_set",
                format!("{} sets", sets.len()),
                "one planet set (several carriers are not supported yet)",
            ));
        }
        let racks: Vec<Option<Rack>> = centrals.iter().map(|c| c.rack).collect();
        let members: Vec<Member> = centrals.into_iter().map(|c| c.member).collect();
        let kinematics = solve_kinematics(&members, &sets, speed)?;
        check_inertia_terms(self.operating.input_speed_rpm, speed, &members, &sets, &kinematics)?;
        let mut warnings = Vec::new();
        let references = members.iter().filter(|m| m.reference.is_some() || m.held != Held::No).count();
        if references > kinematics.mobility {
            warnings.push(format!(
                "{references} torsional references for mobility {}: over-anchored, torque leaks to ground",
                kinematics.mobility
            ));
        }
        let mut topo = Topology {
            members,
            planet_sets: sets,
            axial: !self.planar,
            error_sign,
            centrifugal: self.operating.centrifugal,
            input_speed_rad_per_s: speed,
            speed_ramp_s: None,
            torque_ramp_s: None,
            kinematics,
            warnings,
        };
        super::phasing::apply_sun_ring_phase(&mut topo, &racks)?;
        Ok(topo)
    }
}

fn unique_names(members: &[MemberSpec]) -> Result<(), ModelError> {
    for (i, m) in members.iter().enumerate() {
        if members[..i].iter().any(|o| o.name == m.name) {
            return Err(invalid(
                format!("member[{i}].name"),
                format!("\"{}\"", m.name),
                "a name not used by another member",
            ));
        }
    }
    Ok(())
}

fn rack(path: &str, m: &MemberSpec) -> Result<Option<Rack>, ModelError> {
    match (m.teeth, m.module_mm, m.pressure_angle_deg) {
        (None, None, None) => Ok(None),
        (Some(_), Some(module), Some(alpha)) => Ok(Some(Rack {
            module_m: pos(&format!("{path}.module_mm"), module, "mm")? * MM,
            alpha_n: bounded(&format!("{path}.pressure_angle_deg"), alpha, "deg", 0.0, false)?.to_radians(),
            beta: nonneg(&format!("{path}.helix_angle_deg"), m.helix_angle_deg.unwrap_or(0.0), "deg")?
                .to_radians(),
        })),
        _ => Err(invalid(
            path,
            "partial tooth data",
            "teeth, module_mm and pressure_angle_deg together (tooth data), or base_radius_mm alone (lumped)",
        )),
    }
}

fn central(i: usize, m: &MemberSpec) -> Result<Central, ModelError> {
    let path = format!("member[{i}]");
    let p = |f: &str| format!("{path}.{f}");
    let mass_kg = pos(&p("mass_kg"), m.mass_kg, "kg")?;
    let torsional_mass_kg = pos(&p("torsional_mass_kg"), m.torsional_mass_kg, "kg")?;
    let (rack, r_ref_m) = match m.kind {
        MemberKind::Carrier => {
            let r = m.pin_radius_mm.ok_or_else(|| {
                invalid(p("pin_radius_mm"), "missing", "the pin-circle radius of the carrier")
            })?;
            (None, pos(&p("pin_radius_mm"), r, "mm")? * MM)
        }
        _ => {
            let rack = rack(&path, m)?;
            let r = match (rack, m.base_radius_mm, m.teeth) {
                (Some(r), None, Some(z)) => r.pitch_radius(z) * r.alpha_t().cos(),
                (None, Some(rb), None) => pos(&p("base_radius_mm"), rb, "mm")? * MM,
                _ => {
                    return Err(invalid(
                        p("base_radius_mm"),
                        "given with tooth data or missing",
                        "either tooth data or base_radius_mm",
                    ))
                }
            };
            (rack, r)
        }
    };
    let s = &m.support;
    let spring = |k: f64, c: f64, f: &str| -> Result<SpringDamper, ModelError> {
        Ok(SpringDamper {
            stiffness_n_per_m: nonneg(&p(&format!("{f}_n_per_m")), k, "N/m")?,
            damping_ns_per_m: nonneg(&p(&format!("{f}_ns_per_m")), c, "N·s/m")?,
        })
    };
    let radial = spring(s.radial_n_per_m, s.radial_ns_per_m, "support.radial")?;
    let axial = spring(s.axial_n_per_m, s.axial_ns_per_m, "support.axial")?;
    let support = Support {
        radial_n_per_m: radial.stiffness_n_per_m,
        axial_n_per_m: axial.stiffness_n_per_m,
        radial_ns_per_m: radial.damping_ns_per_m,
        axial_ns_per_m: axial.damping_ns_per_m,
    };
    let (role, held, torque_nm, reference) = role(&p("role"), &m.role)?;
    let e = &m.errors;
    let errors = BodyErrors {
        eccentricity_m: nonneg(&p("errors.eccentricity_um"), e.eccentricity_um, "µm")? * UM,
        eccentricity_phase_rad: finite(&p("errors.eccentricity_phase_deg"), e.eccentricity_phase_deg, "deg")?
            .to_radians(),
        runout_m: nonneg(&p("errors.runout_um"), e.runout_um, "µm")? * UM,
        runout_phase_rad: finite(&p("errors.runout_phase_deg"), e.runout_phase_deg, "deg")?.to_radians(),
        installation_m: nonneg(&p("errors.installation_um"), e.installation_um, "µm")? * UM,
        installation_phase_rad: finite(&p("errors.installation_phase_deg"), e.installation_phase_deg, "deg")?
            .to_radians(),
        base_pitch_m: finite(&p("errors.base_pitch_um"), e.base_pitch_um, "µm")? * UM,
        profile_m: finite(&p("errors.profile_um"), e.profile_um, "µm")? * UM,
    };
    let member = Member {
        name: m.name.clone(),
        kind: m.kind,
        teeth: m.teeth,
        r_ref_m,
        base_radius_m: r_ref_m,
        mass_kg,
        torsional_mass_kg,
        support,
        role,
        held,
        torque_nm,
        reference,
        errors,
    };
    Ok(Central { member, rack })
}

type Role = (RoleKind, Held, f64, Option<SpringDamper>);

fn role(path: &str, r: &RoleSpec) -> Result<Role, ModelError> {
    let shaft = |k: f64, c: f64, f: &str| -> Result<SpringDamper, ModelError> {
        Ok(SpringDamper {
            stiffness_n_per_m: pos(&format!("{path}.{f}_stiffness_u_n_per_m"), k, "N/m")?,
            damping_ns_per_m: nonneg(&format!("{path}.{f}_damping_u_ns_per_m"), c, "N·s/m")?,
        })
    };
    Ok(match r {
        RoleSpec::Free => (RoleKind::Free, Held::No, 0.0, None),
        RoleSpec::Held(h) => match (h.torsional_stiffness_u_n_per_m, h.all_dofs) {
            (None, false) => (RoleKind::Held, Held::Rotation, 0.0, None),
            (None, true) => (RoleKind::Held, Held::All, 0.0, None),
            (Some(k), false) => {
                let p = format!("{path}.held");
                let s = SpringDamper {
                    stiffness_n_per_m: pos(&format!("{p}.torsional_stiffness_u_n_per_m"), k, "N/m")?,
                    damping_ns_per_m: nonneg(
                        &format!("{p}.torsional_damping_u_ns_per_m"),
                        h.torsional_damping_u_ns_per_m,
                        "N·s/m",
                    )?,
                };
                (RoleKind::Held, Held::No, 0.0, Some(s))
            }
            (Some(k), true) => {
                return Err(invalid(
                    format!("{path}.held.all_dofs"),
                    format!("true with a torsional spring of {k} N/m"),
                    "either a spring or all DOFs held",
                ))
            }
        },
        RoleSpec::Input(e) | RoleSpec::Output(e) => {
            let (kind, name) = if matches!(r, RoleSpec::Input(_)) {
                (RoleKind::Input, "input")
            } else {
                (RoleKind::Output, "output")
            };
            let p = format!("{path}.{name}");
            match (e.torque_n_m, e.shaft_stiffness_u_n_per_m) {
                (Some(t), None) => {
                    let t = finite(&format!("{p}.torque_n_m"), t, "N·m")?;
                    (kind, Held::No, t, None)
                }
                (None, Some(k)) => (
                    kind,
                    Held::No,
                    0.0,
                    Some(shaft(k, e.shaft_damping_u_ns_per_m, &format!("{name}.shaft"))?),
                ),
                (t, _) => {
                    return Err(invalid(
                        &p,
                        if t.is_some() { "both given" } else { "neither given" },
                        "exactly one of torque_n_m (a torque) and shaft_stiffness_u_n_per_m (a shaft)",
                    ))
                }
            }
        }
    })
}

fn planet_angles(path: &str, p: &PlanetSetSpec) -> Result<Vec<f64>, ModelError> {
    match (p.count, &p.angles_deg) {
        (Some(n), None) => {
            if n == 0 || n > 64 {
                return Err(invalid(format!("{path}.count"), n, "between 1 and 64 planets"));
            }
            Ok((0..n).map(|i| TAU * f64::from(i) / f64::from(n)).collect())
        }
        (None, Some(a)) if !a.is_empty() => a
            .iter()
            .enumerate()
            .map(|(i, &d)| {
                let v = bounded(&format!("{path}.angles_deg[{i}]"), d, "deg", 0.0, true)?;
                if v >= 360.0 || (i > 0 && v <= a[i - 1]) {
                    return Err(invalid(
                        format!("{path}.angles_deg[{i}]"),
                        format!("{}°", human_number(d)),
                        "ascending angles in [0°, 360°)",
                    ));
                }
                Ok(v.to_radians())
            })
            .collect(),
        _ => Err(invalid(path, "count and angles_deg", "exactly one of count and angles_deg")),
    }
}

/// Validated planet set plus the racks of its steps (for the assembly and overlap checks).
struct SetCheck<'a> {
    path: String,
    spec: &'a PlanetSetSpec,
    angles: Vec<f64>,
    pin_radius: f64,
}

fn planet_set(s: usize, p: &PlanetSetSpec, centrals: &[Central]) -> Result<PlanetSet, ModelError> {
    let path = format!("planet_set[{s}]");
    let carrier = centrals
        .iter()
        .position(|c| c.member.name == p.carrier && c.member.kind == MemberKind::Carrier)
        .ok_or_else(|| {
            invalid(
                format!("{path}.carrier"),
                format!("\"{}\"", p.carrier),
                "the name of a member of kind carrier",
            )
        })?;
    let angles = planet_angles(&path, p)?;
    let n = angles.len();
    let pin_radius = centrals[carrier].member.r_ref_m;
    if !(1..=2).contains(&p.steps.len()) {
        return Err(invalid(
            format!("{path}.steps"),
            format!("{} steps", p.steps.len()),
            "one step (simple planet) or two (compound)",
        ));
    }
    let check = SetCheck { path: path.clone(), spec: p, angles: angles.clone(), pin_radius };
    let bearing = bearing(&format!("{path}.bearing"), &p.bearing)?;
    let mut thickness = vec![0.0; n];
    let mut ecc = vec![(0.0, 0.0); n];
    for (i, e) in p.planet_errors.iter().enumerate() {
        let k = planet_index(&format!("{path}.planet_errors[{i}].planet"), e.planet, n)?;
        let q = format!("{path}.planet_errors[{i}]");
        thickness[k] += finite(&format!("{q}.tooth_thickness_um"), e.tooth_thickness_um, "µm")? * UM;
        ecc[k] = (
            nonneg(&format!("{q}.eccentricity_um"), e.eccentricity_um, "µm")? * UM,
            finite(&format!("{q}.eccentricity_phase_deg"), e.eccentricity_phase_deg, "deg")?.to_radians(),
        );
    }
    let steps = p
        .steps
        .iter()
        .enumerate()
        .map(|(k, st)| step(&check, k, st, centrals, &bearing, &thickness, &ecc))
        .collect::<Result<Vec<_>, _>>()?;
    let joint = joint(&path, p, &steps)?;
    let mut pin_errors_m = vec![(0.0, 0.0); n];
    for (i, e) in p.pin_errors_um.iter().enumerate() {
        let k = planet_index(&format!("{path}.pin_errors_um[{i}].planet"), e.planet, n)?;
        let q = format!("{path}.pin_errors_um[{i}]");
        pin_errors_m[k].0 += finite(&format!("{q}.radial"), e.radial, "µm")? * UM;
        pin_errors_m[k].1 += finite(&format!("{q}.tangential"), e.tangential, "µm")? * UM;
    }
    geometry_checks(&check, &steps, centrals)?;
    Ok(PlanetSet {
        carrier,
        angles_rad: angles,
        pin_radius_m: vec![pin_radius; n],
        steps,
        joint,
        pin_errors_m,
    })
}

fn planet_index(path: &str, planet: u32, n: usize) -> Result<usize, ModelError> {
    if planet == 0 || planet as usize > n {
        return Err(invalid(path, planet, format!("a planet number from 1 to {n}")));
    }
    Ok(planet as usize - 1)
}

fn bearing(path: &str, b: &BearingSpec) -> Result<Bearing, ModelError> {
    let sd = |k: f64, c: f64, f: &str| -> Result<SpringDamper, ModelError> {
        Ok(SpringDamper {
            stiffness_n_per_m: nonneg(&format!("{path}.{f}_n_per_m"), k, "N/m")?,
            damping_ns_per_m: nonneg(&format!("{path}.{f}_ns_per_m"), c, "N·s/m")?,
        })
    };
    Ok(Bearing {
        radial: sd(b.radial_n_per_m, b.radial_ns_per_m, "radial")?,
        tangential: sd(b.tangential_n_per_m, b.tangential_ns_per_m, "tangential")?,
        axial: sd(b.axial_n_per_m, b.axial_ns_per_m, "axial")?,
    })
}

fn step(
    set: &SetCheck,
    k: usize,
    st: &StepSpec,
    centrals: &[Central],
    bearing: &Bearing,
    thickness: &[f64],
    ecc: &[(f64, f64)],
) -> Result<PlanetStep, ModelError> {
    let path = format!("{}.steps[{k}]", set.path);
    let p = |f: &str| format!("{path}.{f}");
    let n = set.angles.len();
    let mass_kg = pos(&p("mass_kg"), st.mass_kg, "kg")?;
    let torsional_mass_kg = pos(&p("torsional_mass_kg"), st.torsional_mass_kg, "kg")?;
    if st.meshes.is_empty() {
        return Err(invalid(p("meshes"), "none", "at least one mesh with a central gear"));
    }
    let mut racks = Vec::new();
    let mut meshes = Vec::new();
    for (j, m) in st.meshes.iter().enumerate() {
        let mp = format!("{path}.meshes[{j}]");
        let gear = centrals.iter().position(|c| c.member.name == m.gear).ok_or_else(|| {
            invalid(format!("{mp}.gear"), format!("\"{}\"", m.gear), "the name of a central gear")
        })?;
        if centrals[gear].member.kind == MemberKind::Carrier {
            return Err(invalid(
                format!("{mp}.gear"),
                format!("\"{}\"", m.gear),
                "a gear (external_gear or internal_gear), not a carrier",
            ));
        }
        let rack = centrals[gear].rack;
        racks.push(rack);
        let alpha = match (rack, m.pressure_angle_deg) {
            (Some(r), None) => r.alpha_t(),
            (None, Some(a)) => {
                bounded(&format!("{mp}.pressure_angle_deg"), a, "deg", 0.0, false)?.to_radians()
            }
            (Some(_), Some(a)) => {
                return Err(invalid(
                    format!("{mp}.pressure_angle_deg"),
                    format!("{a}°"),
                    "no pressure angle when the gear has tooth data (it follows from the rack)",
                ))
            }
            (None, None) => {
                return Err(invalid(
                    format!("{mp}.pressure_angle_deg"),
                    "missing",
                    "the operating pressure angle of a lumped mesh",
                ))
            }
        };
        let beta_b = base_helix(&mp, rack, m.base_helix_angle_deg)?;
        let hand = if st.hand == Hand::Right { 1.0 } else { -1.0 };
        let internal = centrals[gear].member.kind == MemberKind::InternalGear;
        // χ = h sgn(g[u_q]): the planet's u entry is +ς c_b (sun) or −ς c_b (ring); ς is applied
        // in the assembly, so store the hand times the mesh-kind sign here.
        let axial_sign = if internal { -hand } else { hand };
        let extra: Vec<f64> = (0..n).map(|i| 0.5 * thickness[i] * alpha.cos() * beta_b.cos()).collect();
        let teeth = ToothMesh {
            rack,
            gear_teeth: centrals[gear].member.teeth,
            planet_teeth: st.teeth,
            internal,
            centre_distance_m: set.pin_radius,
        };
        let shape = super::stiffness::shape(&mp, m, &teeth)?;
        meshes.push(StepMesh {
            gear,
            stiffness_n_per_m: pos(&format!("{mp}.stiffness_n_per_m"), m.stiffness_n_per_m, "N/m")?,
            damping_ns_per_m: nonneg(&format!("{mp}.damping_ns_per_m"), m.damping_ns_per_m, "N·s/m")?,
            pressure_angle_rad: alpha,
            cos_base_helix: beta_b.cos(),
            sin_base_helix: beta_b.sin(),
            axial_sign,
            extra_error_m: extra,
            law: crate::mesh::MeshLaw::Linear,
            stiffness_model: shape.model,
            contact_ratio: shape.contact_ratio,
            base_pitch_m: shape.base_pitch_m,
            face_width_m: shape.face_width_m,
            base_helix_rad: beta_b,
            phase_offset: shape.phase_offset,
        });
    }
    let (base_radius_m, tip) = match (st.teeth, st.base_radius_mm, racks[0]) {
        (Some(z), None, Some(r)) => {
            if let Some(j) = racks.iter().position(|o| *o != Some(r)) {
                return Err(invalid(
                    format!("{path}.meshes[{j}].gear"),
                    format!("\"{}\"", st.meshes[j].gear),
                    "gears of one step with the same module, pressure and helix angle",
                ));
            }
            (r.pitch_radius(z) * r.alpha_t().cos(), Some(r.pitch_radius(z) + r.module_m))
        }
        (None, Some(rb), None) => (pos(&p("base_radius_mm"), rb, "mm")? * MM, None),
        _ => {
            return Err(invalid(
                path.clone(),
                "tooth data mismatch",
                "teeth when the meshed gears have tooth data, base_radius_mm when they are lumped",
            ))
        }
    };
    let planets = (0..n)
        .map(|i| PlanetBody {
            mass_kg,
            torsional_mass_kg,
            errors: BodyErrors {
                eccentricity_m: ecc[i].0,
                eccentricity_phase_rad: ecc[i].1,
                ..BodyErrors::NONE
            },
            bearing: *bearing,
            reference_n_per_m: 0.0,
        })
        .collect();
    Ok(PlanetStep {
        name: st.name.clone(),
        teeth: st.teeth,
        base_radius_m,
        tip_radius_m: tip,
        planets,
        meshes,
    })
}

/// β_b of a mesh: from the rack with tooth data, as given (default 0) for a lumped mesh.
fn base_helix(path: &str, rack: Option<Rack>, lumped_deg: Option<f64>) -> Result<f64, ModelError> {
    match (rack, lumped_deg) {
        (Some(r), None) => Ok(r.base_helix()),
        (None, None) => Ok(0.0),
        (None, Some(b)) => {
            let field = format!("{path}.base_helix_angle_deg");
            let v = nonneg(&field, b, "deg")?;
            if v >= 90.0 {
                return Err(invalid(field, format!("{b}°"), "an angle in [0°, 90°)"));
            }
            Ok(v.to_radians())
        }
        (Some(_), Some(b)) => Err(invalid(
            format!("{path}.base_helix_angle_deg"),
            format!("{b}°"),
            "no base helix angle when the gear has tooth data (it follows from the rack)",
        )),
    }
}

fn joint(path: &str, p: &PlanetSetSpec, steps: &[PlanetStep]) -> Result<Joint, ModelError> {
    match (&p.compound, steps.len()) {
        (None, 1) => Ok(Joint::Simple),
        (Some(CompoundSpec::Coupling { stiffness_u_n_per_m, damping_u_ns_per_m, reference }), 2) => {
            let r = steps.iter().position(|s| &s.name == reference).ok_or_else(|| {
                invalid(
                    format!("{path}.compound.coupling.reference"),
                    format!("\"{reference}\""),
                    "the name of one of the two steps",
                )
            })?;
            Ok(Joint::Coupling {
                spring: SpringDamper {
                    stiffness_n_per_m: pos(
                        &format!("{path}.compound.coupling.stiffness_u_n_per_m"),
                        *stiffness_u_n_per_m,
                        "N/m",
                    )?,
                    damping_ns_per_m: nonneg(
                        &format!("{path}.compound.coupling.damping_u_ns_per_m"),
                        *damping_u_ns_per_m,
                        "N·s/m",
                    )?,
                },
                reference: r,
            })
        }
        (None, _) => Err(invalid(
            format!("{path}.compound"),
            "missing",
            "a coupling joining the two steps of a compound planet",
        )),
        (Some(_), _) => Err(invalid(
            format!("{path}.compound"),
            "given for a simple planet",
            "no compound joint for a one-step planet",
        )),
    }
}

/// Centre distance, assembly condition and overlap (tooth data only).
fn geometry_checks(set: &SetCheck, steps: &[PlanetStep], centrals: &[Central]) -> Result<(), ModelError> {
    let mut pairs = Vec::new(); // (step teeth, λ z of the gear)
    for (k, st) in steps.iter().enumerate() {
        for (j, m) in st.meshes.iter().enumerate() {
            let c = &centrals[m.gear];
            let (Some(r), Some(zg), Some(zq)) = (c.rack, c.member.teeth, st.teeth) else { return Ok(()) };
            let internal = c.member.kind == MemberKind::InternalGear;
            let a = if internal {
                r.pitch_radius(zg) - r.pitch_radius(zq)
            } else {
                r.pitch_radius(zg) + r.pitch_radius(zq)
            };
            if (a - set.pin_radius).abs() > 1e-9 {
                return Err(invalid(
                    format!("{}.steps[{k}].meshes[{j}]", set.path),
                    format!("centre distance {:.4} mm", a / MM),
                    format!(
                        "the carrier pin radius {:.4} mm (zero-shift gears: z_r = z_s + 2 z_p)",
                        set.pin_radius / MM
                    ),
                ));
            }
            let lambda = if internal { -1 } else { 1 };
            pairs.push((i64::from(zq), lambda * i64::from(zg)));
        }
    }
    if pairs.len() == 2 {
        assembly_condition(set, pairs[0], pairs[1])?;
    }
    let tip = steps.iter().filter_map(|s| s.tip_radius_m).fold(0.0, f64::max);
    overlap(set, tip)
}

/// Residual of the assembly condition for a planet at ψ: `(z_b λ_A z_A − z_a λ_B z_B) ψ / 2π`
/// divided by gcd(z_a, z_b) must be an integer (§1.5); 0 when it is.
pub fn assembly_residual(a: (i64, i64), b: (i64, i64), psi_rad: f64) -> f64 {
    let (za, la) = a;
    let (zb, lb) = b;
    let g = gcd(za, zb).max(1) as f64;
    let x = (zb * la - za * lb) as f64 * psi_rad / TAU / g;
    (x - x.round()).abs()
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a.abs()
    } else {
        gcd(b, a % b)
    }
}

fn assembly_condition(set: &SetCheck, a: (i64, i64), b: (i64, i64)) -> Result<(), ModelError> {
    for (i, &psi) in set.angles.iter().enumerate() {
        if assembly_residual(a, b, psi - set.angles[0]) > 1e-9 {
            let (field, value) = match set.spec.count {
                Some(n) => (format!("{}.count", set.path), format!("{n} planets")),
                None => (format!("{}.angles_deg[{i}]", set.path), format!("{:.4}°", psi.to_degrees())),
            };
            let sum = (a.1 - b.1).abs();
            return Err(invalid(
                field,
                value,
                format!("angles that satisfy the assembly condition: ({sum}) ψ / 360° an integer for identical planets"),
            ));
        }
    }
    Ok(())
}

fn overlap(set: &SetCheck, tip: f64) -> Result<(), ModelError> {
    let n = set.angles.len();
    if n < 2 || tip == 0.0 {
        return Ok(());
    }
    for i in 0..n {
        let next = if i + 1 == n { set.angles[0] + TAU } else { set.angles[i + 1] };
        let gap = 2.0 * set.pin_radius * ((next - set.angles[i]).abs().min(TAU) / 2.0).sin();
        if gap <= 2.0 * tip {
            let field = match set.spec.count {
                Some(_) => format!("{}.count", set.path),
                None => format!("{}.angles_deg", set.path),
            };
            return Err(invalid(
                field,
                format!("{n} planets"),
                format!(
                    "planets that clear each other: 2a sin(Δψ/2) = {:.1} mm must exceed the tip diameter 2 r_a = {:.1} mm",
                    gap / MM,
                    2.0 * tip / MM
                ),
            ));
        }
    }
    let _ = PI;
    Ok(())
}

/// A mesh joins bodies measured in one frame only (§4.5): a central gear meshes planets of one
/// carrier.
fn check_frames(sets: &[PlanetSet], centrals: &[Central]) -> Result<(), ModelError> {
    let mut owner: Vec<Option<usize>> = vec![None; centrals.len()];
    for (s, set) in sets.iter().enumerate() {
        for (k, st) in set.steps.iter().enumerate() {
            for (j, m) in st.meshes.iter().enumerate() {
                match owner[m.gear] {
                    Some(o) if sets[o].carrier != set.carrier => {
                        return Err(invalid(
                            format!("planet_set[{s}].steps[{k}].meshes[{j}].gear"),
                            format!("\"{}\"", centrals[m.gear].member.name),
                            format!(
                                "a gear meshing planets of one carrier only (it already meshes the planets of \"{}\")",
                                centrals[sets[o].carrier].member.name
                            ),
                        ))
                    }
                    _ => owner[m.gear] = Some(s),
                }
            }
        }
    }
    Ok(())
}

/// Willis speeds, ideal torques and mobility of validated members and planet sets.
///
/// A train at rest (reference speed 0) may leave speeds undetermined, as a modal model with no
/// member held does; its speeds are then all zero.
pub(crate) fn solve_kinematics(
    members: &[Member],
    sets: &[PlanetSet],
    speed_rad_per_s: f64,
) -> Result<kinematics::Kinematics, ModelError> {
    let size = |teeth: Option<u32>, r: f64| teeth.map_or(r, f64::from);
    let kin: Vec<MemberKin> = members
        .iter()
        .map(|m| MemberKin {
            name: m.name.clone(),
            iota: match m.kind {
                MemberKind::ExternalGear => -1.0,
                MemberKind::InternalGear => 1.0,
                MemberKind::Carrier => 0.0,
            },
            size: size(m.teeth, m.base_radius_m),
            held: m.role == RoleKind::Held,
            torque_nm: m.torque_nm,
        })
        .collect();
    let meshes: Vec<MeshKin> = sets
        .iter()
        .enumerate()
        .flat_map(|(s, set)| {
            set.steps.iter().flat_map(move |st| {
                st.meshes.iter().map(move |m| MeshKin {
                    gear: m.gear,
                    set: s,
                    carrier: set.carrier,
                    step_size: size(st.teeth, st.base_radius_m),
                })
            })
        })
        .collect();
    let reference = members.iter().position(|m| m.role == RoleKind::Input).or(Some(sets[0].carrier));
    if let Some(i) = members.iter().position(|m| m.role == RoleKind::Input) {
        if let Some(j) = members.iter().skip(i + 1).position(|m| m.role == RoleKind::Input) {
            return Err(invalid(
                format!("member[{}].role", i + 1 + j),
                "input",
                "one input member (another member is already the input)",
            ));
        }
    }
    let solved = kinematics::solve(&kin, sets.len(), &meshes, reference);
    if let (Err(KinematicsError::UnderConstrained(_)), true) = (&solved, speed_rad_per_s == 0.0) {
        return Ok(kinematics::at_rest(&kin, sets.len(), &meshes));
    }
    solved.map_err(|e| match e {
        KinematicsError::UnderConstrained(names) => invalid(
            "member[].role",
            format!("free members {}", names.join(", ")),
            "roles that fix every speed: one input and enough held members (the train is under-constrained)",
        ),
        KinematicsError::OverConstrained(names) => invalid(
            "member[].role",
            format!("held/input members {}", names.join(", ")),
            "speed conditions that do not conflict (the train is over-constrained)",
        ),
    })
}
