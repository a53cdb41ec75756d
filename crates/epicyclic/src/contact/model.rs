//! Construction of the tooth-contact model from a validated [`GearTrain`] (CONTACT.md §1, §3.6).
//!
//! Bodies and coordinates: body b = 0 ring, 1 sun, 2 + i small star i, 2 + N + i large star i,
//! each with q_b = (θ_b, x_b, y_b, z_b): the total CCW rotation angle [rad] and the elastic
//! displacement of the rotation axis from its bearing seat [m]; global index 4b + k. The mass
//! matrix is diag(J_b, m_b, m_b, m_b). Rotation axis X_b = X_b⁰ + A_b + (x_b, y_b) with the fixed
//! installation offset A_b; tooth-set centre C_b = X_b + ε_b(θ_b) with the offsets that turn with
//! the body, ε_b = E_b e(θ_b − θ_b⁰ + γ_b) + E_b^br e(θ_b − θ_b⁰ + γ_b^br). MODEL.md's σ = −1 adds
//! π to every γ, γ^br and η.
//!
//! Structural elements (§1.4, §1.5) are springs on g·q against a reference r(t) = r₀ + ρ Θ_I(t):
//! bearings (r = 0), the compound-star coupling k_ct(θ_p2 − θ_p1 − κ_i) with k_ct = K_c r_b,p1²,
//! and the torsional shafts of the anchor mode to the nominal angle θ_b⁰ + Θ_b(t), with
//! u-unit stiffness K and damping C of the lumped model scaled by r_b² (drive base radius):
//! `SunAnchored` the sun's output shaft, `RingAnchored` the ring driver (the (a2) motion driver of
//! §1.5 with K_drv = the input-shaft stiffness), `PaperCompat` every body. Loads: T_in on the ring
//! (`SunAnchored`, `PaperCompat`), the load torque CCW on the sun (`RingAnchored`, `PaperCompat`),
//! both with the torque ramp.
//!
//! Assembly (§3.6): θ_I⁰ and θ_S⁰ as set; each star is clocked to zero drive gap at ζ = 0 with
//! nominal centres and no errors (θ ← θ − δ_t/κ, the gap being linear in θ); κ_i = θ_p2⁰ − θ_p1⁰.

use super::geometry::{ToothSet, CCW, CW};
use super::law::ContactLaw;
use super::line::FlankPair;
use super::ContactError;
use crate::assembly::{assemble, Drive, SparseVector, System};
use crate::gear::Flank;
use crate::math::Matrix;
use crate::model::{AnchorMode, BodyErrors, BodyModel, GearTrain};
use std::f64::consts::PI;

/// One rigid gear body of the contact model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ContactBody {
    /// Short name (`ring`, `sun`, `p1_1`, `p2_3`).
    pub name: String,
    /// Its tooth set.
    pub teeth: ToothSet,
    /// Mass m [kg].
    pub mass_kg: f64,
    /// Polar moment J [kg·m²].
    pub inertia_kg_m2: f64,
    /// Drive-flank base radius [m] (for transmission errors and step sizes).
    pub drive_base_radius_m: f64,
    /// Nominal axis position X_b⁰ [m].
    pub nominal_axis_m: [f64; 2],
    /// Installation offset A_b (fixed in space) [m].
    pub installation_m: [f64; 2],
    /// Offsets turning with the body, (amplitude [m], phase [rad]): eccentricity and runout.
    pub rotating_offsets: [(f64, f64); 2],
    /// Assembly clocking θ_b⁰ [rad].
    pub assembly_angle_rad: f64,
    /// Nominal speed ratio ρ_b = Ω_b/Ω_I.
    pub speed_ratio: f64,
    /// Material added on the drive flank, e_p + ξ [m].
    pub drive_flank_offset_m: f64,
}

/// One mesh flank with its law and slicing.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshFlank {
    /// Kinematics of the flank pair.
    pub pair: FlankPair,
    /// Slice contact law (per unit weight).
    pub law: ContactLaw,
    /// Transverse contact ratio ε_α measured from the nominal geometry.
    pub contact_ratio: f64,
    /// Face width b [m].
    pub face_width_m: f64,
    /// Slice planes Z_s [m] from the common mid-plane.
    pub slice_planes_m: Vec<f64>,
    /// Slice half-spread h_w = ½ Δb tan β_b [m].
    pub half_spread_m: f64,
    /// Transverse offset added to the gap (drive flank: ε_A + ε_B + e^add/cos β_b) [m].
    pub offset_t_m: f64,
    /// False when the flank is switched off (coast contact disabled).
    pub enabled: bool,
    /// Effective mass (1/m_uA + 1/m_uB)⁻¹ along the line, m_u = J/r_b² [kg].
    pub effective_mass_kg: f64,
}

/// A spring–damper on g·q against the reference r(t) = r₀ + ρ Θ_I(t).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Spring {
    /// Description.
    pub name: String,
    /// Element vector.
    pub g: SparseVector,
    /// Stiffness [N/m or N·m/rad].
    pub stiffness: f64,
    /// Damping [N·s/m or N·m·s/rad].
    pub damping: f64,
    /// Constant part r₀ of the reference.
    pub offset: f64,
    /// Factor ρ of the nominal input angle in the reference.
    pub ratio: f64,
}

/// The tooth-contact multibody model of a star train.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ContactModel {
    /// The validated train it was built from.
    pub train: GearTrain,
    /// The lumped system of the same train: its stage layout (meshes per stage, nominal forces,
    /// output arms) serves the load-sharing analysis, so both models use the same analysis code.
    pub layout: System,
    /// Bodies in coordinate order.
    pub bodies: Vec<ContactBody>,
    /// Mesh flanks: index 2m for the drive flank of mesh m (lumped mesh order), 2m + 1 coast.
    pub flanks: Vec<MeshFlank>,
    /// Structural springs and drivers.
    pub springs: Vec<Spring>,
    /// Applied torques (coordinate, torque at full load [N·m]), scaled by the torque ramp.
    pub loads: Vec<(usize, f64)>,
    /// Diagonal of M.
    pub mass: Vec<f64>,
    /// Length per unit of each coordinate (r_b for angles, 1 for translations) [m].
    pub scales: Vec<f64>,
    /// Structural stiffness K_s.
    pub stiffness_structural: Matrix,
    /// Structural damping C_s.
    pub damping_structural: Matrix,
    /// Input speed and torque histories.
    pub drive: Drive,
    /// Compound-star timing κ_i = θ_p2⁰ − θ_p1⁰ [rad].
    pub star_timing_rad: Vec<f64>,
}

fn body_models(train: &GearTrain) -> Vec<&BodyModel> {
    let mut v = vec![&train.ring, &train.sun];
    v.extend(train.small_stars.iter());
    v.extend(train.large_stars.iter());
    v
}

/// Where a body sits and how it is cut: name, drive side, axis position and speed ratio.
struct Placement {
    name: String,
    drive_side: usize,
    axis: [f64; 2],
    ratio: f64,
}

fn body(m: &BodyModel, at: Placement, helix_sign: f64, train: &GearTrain) -> ContactBody {
    let e: &BodyErrors = &m.errors;
    let turn = if train.error_sign < 0.0 { PI } else { 0.0 };
    let (s, c) = (e.installation_phase_rad + turn).sin_cos();
    ContactBody {
        name: at.name,
        teeth: ToothSet::new(&m.gear, at.drive_side, train.contact.thinning_m, helix_sign),
        mass_kg: m.mass.mass_kg,
        inertia_kg_m2: m.mass.inertia_kg_m2,
        drive_base_radius_m: m.base_radius_m,
        nominal_axis_m: at.axis,
        installation_m: [e.installation_m * c, e.installation_m * s],
        rotating_offsets: [
            (e.eccentricity_m, e.eccentricity_phase_rad + turn),
            (e.runout_m, e.runout_phase_rad + turn),
        ],
        assembly_angle_rad: 0.0,
        speed_ratio: at.ratio,
        drive_flank_offset_m: e.base_pitch_m + e.profile_m,
    }
}

fn bodies(train: &GearTrain) -> Vec<ContactBody> {
    let h = train.contact.helix_signs;
    let a = train.stages[0].mesh.centre_distance_m;
    let (pn, pd) = train.star_speed_ratio();
    let (sn, sd) = train.sun_speed_ratio();
    let (rho_p, rho_s) = (pn as f64 / pd as f64, sn as f64 / sd as f64);
    let at = |name: String, drive_side, axis, ratio| Placement { name, drive_side, axis, ratio };
    let mut out = vec![
        body(&train.ring, at("ring".into(), CCW, [0.0, 0.0], 1.0), h[0], train),
        body(&train.sun, at("sun".into(), CCW, [0.0, 0.0], rho_s), h[3], train),
    ];
    let axis = |phi: f64| [a * phi.cos(), a * phi.sin()];
    for (i, (m, &phi)) in train.small_stars.iter().zip(&train.star_angles_rad).enumerate() {
        out.push(body(m, at(format!("p1_{}", i + 1), CW, axis(phi), rho_p), h[1], train));
    }
    for (i, (m, &phi)) in train.large_stars.iter().zip(&train.star_angles_rad).enumerate() {
        out.push(body(m, at(format!("p2_{}", i + 1), CCW, axis(phi), rho_p), h[2], train));
    }
    out[0].assembly_angle_rad = train.contact.ring_clocking_rad;
    out[1].assembly_angle_rad = train.contact.sun_clocking_rad;
    out
}

/// Flank sign σ of §3.2: +1 for stage-1 drive and stage-2 coast.
fn flank_sign(stage: usize, flank: Flank) -> f64 {
    match (stage, flank) {
        (0, Flank::Drive) | (1, Flank::Coast) => 1.0,
        _ => -1.0,
    }
}

fn pair(train: &GearTrain, bodies: &[ContactBody], stage: usize, star: usize, flank: Flank) -> FlankPair {
    let n = train.star_count();
    let (a, b) = if stage == 0 { (0, 2 + star) } else { (2 + n + star, 1) };
    let (ta, tb) = (bodies[a].teeth, bodies[b].teeth);
    let fm = train.stages[stage].mesh.flank(flank);
    let (s, c) = fm.base_helix_angle_rad.sin_cos();
    FlankPair {
        stage,
        star,
        flank,
        internal: stage == 0,
        body_a: a,
        body_b: b,
        teeth_a: ta,
        teeth_b: tb,
        side_a: ta.side_of(flank),
        side_b: tb.side_of(flank),
        sigma: flank_sign(stage, flank),
        base_pitch_m: fm.transverse_base_pitch_m,
        cos_base_helix: c,
        sin_base_helix: s,
    }
}

fn mesh_flank(
    train: &GearTrain,
    bodies: &[ContactBody],
    stage: usize,
    star: usize,
    flank: Flank,
) -> Result<MeshFlank, ContactError> {
    let p = pair(train, bodies, stage, star, flank);
    let (ba, bb) = (&bodies[p.body_a], &bodies[p.body_b]);
    let line = p.line(ba.nominal_axis_m, bb.nominal_axis_m).ok_or_else(|| ContactError::Geometry {
        mesh: format!("stage {} star {} {:?} flank", stage + 1, star + 1, flank),
        detail: "no working pressure angle at the nominal centre distance".into(),
    })?;
    let (lo, hi) = p.zone_m(line.length_m);
    let contact_ratio = (hi - lo) / p.base_pitch_m;
    let st = &train.stages[stage];
    let slices = train.contact.slices;
    let b = st.mesh.face_width_m;
    let db = b / slices as f64;
    let offset_t_m = match flank {
        Flank::Drive => {
            ba.drive_flank_offset_m + bb.drive_flank_offset_m + st.extra_error_m[star] / p.cos_base_helix
        }
        Flank::Coast => 0.0,
    };
    let mu = |body: &ContactBody, rb: f64| body.inertia_kg_m2 / (rb * rb);
    let (ma, mb) = (mu(ba, p.base_radius_a_m()), mu(bb, p.base_radius_b_m()));
    Ok(MeshFlank {
        law: ContactLaw::calibrated(
            &st.law,
            st.stiffness_n_per_m,
            st.damping_ns_per_m,
            slices,
            contact_ratio,
        ),
        contact_ratio,
        face_width_m: b,
        slice_planes_m: (0..slices).map(|s| -0.5 * b + (s as f64 + 0.5) * db).collect(),
        half_spread_m: 0.5 * db * p.sin_base_helix / p.cos_base_helix,
        offset_t_m,
        enabled: flank == Flank::Drive || train.contact.coast_contact,
        effective_mass_kg: ma * mb / (ma + mb),
        pair: p,
    })
}

/// Clocks every star to zero drive gap at ζ = 0 with nominal centres and no errors (§3.6);
/// returns the compound timings κ_i.
fn clock_stars(train: &GearTrain, bodies: &mut [ContactBody]) -> Result<Vec<f64>, ContactError> {
    let n = train.star_count();
    let mut timing = Vec::with_capacity(n);
    for star in 0..n {
        for stage in 0..2 {
            let p = pair(train, bodies, stage, star, Flank::Drive);
            let (a, b) = (p.body_a, p.body_b);
            let line = p.line(bodies[a].nominal_axis_m, bodies[b].nominal_axis_m).ok_or_else(|| {
                ContactError::Geometry {
                    mesh: format!("stage {} star {}", stage + 1, star + 1),
                    detail: "no line of action".into(),
                }
            })?;
            let (moving, kappa) = if stage == 0 { (b, line.kappa_b_m) } else { (a, line.kappa_a_m) };
            for _ in 0..3 {
                let theta = [bodies[a].assembly_angle_rad, bodies[b].assembly_angle_rad];
                let gap = p.slice_gap(&line, theta, [0.0, 0.0]).gap_t_m;
                bodies[moving].assembly_angle_rad -= gap / kappa;
            }
        }
        timing.push(bodies[2 + n + star].assembly_angle_rad - bodies[2 + star].assembly_angle_rad);
    }
    Ok(timing)
}

/// Bearing springs and dampers on x, y, z of every body (§1.4).
fn supports(train: &GearTrain, bodies: &[ContactBody]) -> Vec<Spring> {
    let mut out = Vec::new();
    for (b, m) in body_models(train).iter().enumerate() {
        let s = &m.support;
        for (k, axis, stiffness, damping) in [
            (1, "x", s.radial_n_per_m, s.radial_ns_per_m),
            (2, "y", s.radial_n_per_m, s.radial_ns_per_m),
            (3, "z", s.axial_n_per_m, s.axial_ns_per_m),
        ] {
            if stiffness != 0.0 || damping != 0.0 {
                let name = format!("support {axis} {}", bodies[b].name);
                out.push(Spring {
                    name,
                    g: SparseVector::unit(4 * b + k),
                    stiffness,
                    damping,
                    offset: 0.0,
                    ratio: 0.0,
                });
            }
        }
    }
    out
}

/// Compound-star couplings k_ct(θ_p2 − θ_p1 − κ_i), k_ct = K_c r_b,p1² (§1.4).
fn couplings(train: &GearTrain, timing: &[f64]) -> Vec<Spring> {
    let n = train.star_count();
    let r2 = train.small_stars[0].base_radius_m.powi(2);
    let c = &train.coupling;
    timing
        .iter()
        .enumerate()
        .map(|(i, &kappa)| Spring {
            name: format!("coupling star {}", i + 1),
            g: SparseVector { entries: vec![(4 * (2 + i), -1.0), (4 * (2 + n + i), 1.0)] },
            stiffness: c.stiffness_n_per_m * r2,
            damping: c.damping_ns_per_m * r2,
            offset: kappa,
            ratio: 0.0,
        })
        .collect()
}

/// Torsional shafts of the anchor mode to the nominal angles θ_b⁰ + ρ_b Θ_I(t) (§1.5).
fn shafts(train: &GearTrain, bodies: &[ContactBody]) -> Vec<Spring> {
    let shaft = |name: &str, b: usize, k: f64, c: f64| {
        let body = &bodies[b];
        let r2 = body.drive_base_radius_m.powi(2);
        Spring {
            name: name.to_string(),
            g: SparseVector::unit(4 * b),
            stiffness: k * r2,
            damping: c * r2,
            offset: body.assembly_angle_rad,
            ratio: body.speed_ratio,
        }
    };
    let sh = &train.shafts;
    match train.anchor {
        AnchorMode::SunAnchored => {
            vec![shaft("output shaft", 1, sh.output.stiffness_n_per_m, sh.output.damping_ns_per_m)]
        }
        AnchorMode::RingAnchored => {
            vec![shaft("ring driver", 0, sh.input.stiffness_n_per_m, sh.input.damping_ns_per_m)]
        }
        AnchorMode::PaperCompat => {
            let mut out = vec![
                shaft("torsional spring ring", 0, sh.input.stiffness_n_per_m, 0.0),
                shaft("torsional spring sun", 1, sh.output.stiffness_n_per_m, 0.0),
            ];
            for (b, body) in bodies.iter().enumerate().skip(2) {
                out.push(shaft(
                    &format!("torsional spring {}", body.name),
                    b,
                    sh.star_stiffness_n_per_m,
                    0.0,
                ));
            }
            out
        }
    }
}

fn springs(train: &GearTrain, bodies: &[ContactBody], timing: &[f64]) -> Vec<Spring> {
    let mut out = supports(train, bodies);
    out.extend(couplings(train, timing));
    out.extend(shafts(train, bodies));
    out
}

fn loads(train: &GearTrain) -> Vec<(usize, f64)> {
    match train.anchor {
        AnchorMode::SunAnchored => vec![(0, train.input_torque_nm)],
        AnchorMode::RingAnchored => vec![(4, train.load_torque_nm)],
        AnchorMode::PaperCompat => vec![(0, train.input_torque_nm), (4, train.load_torque_nm)],
    }
}

impl ContactModel {
    /// Builds the contact model of a validated train (its `contact` settings included).
    pub fn new(train: &GearTrain) -> Result<Self, ContactError> {
        let layout = assemble(train)?;
        let mut bodies = bodies(train);
        let star_timing_rad = clock_stars(train, &mut bodies)?;
        let mut flanks = Vec::with_capacity(4 * train.star_count());
        for m in &layout.meshes {
            for flank in [Flank::Drive, Flank::Coast] {
                flanks.push(mesh_flank(train, &bodies, m.stage, m.star, flank)?);
            }
        }
        let springs = springs(train, &bodies, &star_timing_rad);
        let n = 4 * bodies.len();
        let (mut ks, mut cs) = (Matrix::zeros(n, n), Matrix::zeros(n, n));
        for s in &springs {
            s.g.add_outer(s.stiffness, &mut ks);
            s.g.add_outer(s.damping, &mut cs);
        }
        let mass = bodies.iter().flat_map(|b| [b.inertia_kg_m2, b.mass_kg, b.mass_kg, b.mass_kg]).collect();
        let scales = bodies.iter().flat_map(|b| [b.drive_base_radius_m, 1.0, 1.0, 1.0]).collect();
        Ok(Self {
            train: train.clone(),
            drive: layout.drive,
            layout,
            bodies,
            flanks,
            springs,
            loads: loads(train),
            mass,
            scales,
            stiffness_structural: ks,
            damping_structural: cs,
            star_timing_rad,
        })
    }

    /// Number of coordinates 4(2 + 2N).
    pub fn dof_count(&self) -> usize {
        self.mass.len()
    }

    /// Name of coordinate i, e.g. `theta_ring`, `x_p1_2`.
    pub fn dof_name(&self, i: usize) -> String {
        const LOCAL: [&str; 4] = ["theta", "x", "y", "z"];
        format!("{}_{}", LOCAL[i % 4], self.bodies[i / 4].name)
    }

    /// Number of stars N.
    pub fn star_count(&self) -> usize {
        self.train.star_count()
    }

    /// The rigid nominal motion at time t: θ_b = θ_b⁰ + ρ_b Θ_I(t), θ̇_b = ρ_b Ω_I(t), no
    /// translation (the state of perfect, unloaded gears turning at the nominal speeds).
    pub fn nominal_state(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let (theta, omega) = (self.drive.input_angle_rad(t), self.drive.input_speed_rad_per_s(t));
        let mut q = vec![0.0; self.dof_count()];
        let mut v = vec![0.0; self.dof_count()];
        for (b, body) in self.bodies.iter().enumerate() {
            q[4 * b] = body.assembly_angle_rad + body.speed_ratio * theta;
            v[4 * b] = body.speed_ratio * omega;
        }
        (q, v)
    }
}
