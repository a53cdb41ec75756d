//! Assembly of the two-stage star train (MODEL.md §3.4, §3.5, §4.3–§4.6, §5.2).
//!
//! Lines of action (transverse unit vector of the push of the driver on the driven member):
//! stage 1 `d₁ = (−sin(φ+α₁), cos(φ+α₁))` (ring on small star), stage 2
//! `d₂ = (sin(φ−α₂), −cos(φ−α₂))` (large star on sun). Mesh vectors, per body in (u, x, y, z):
//! ring `(+c₁, c₁d₁, +χ₁s₁)`, small star the negative; large star `(+c₂, c₂d₂, +χ₂s₂)`, sun
//! `(+c₂, −c₂d₂, −χ₂s₂)`, with c = cos β_b and s = sin β_b of the drive flank.

use super::*;
use crate::gear::Flank;
use crate::model::{AnchorMode, BodyModel, GearTrain};

const RING: usize = 0;
const SUN: usize = 1;

struct Layout {
    n: usize,
}

impl Layout {
    fn p1(&self, i: usize) -> usize {
        2 + i
    }
    fn p2(&self, i: usize) -> usize {
        2 + self.n + i
    }
    fn dof(body: usize, local: usize) -> usize {
        4 * body + local
    }
}

/// Builds the [`System`] of a validated star train.
pub fn assemble(train: &GearTrain) -> Result<System, AssemblyError> {
    let n = train.star_count();
    let layout = Layout { n };
    let bodies = bodies(train, &layout);
    let mass = bodies.iter().flat_map(|b| [b.torsional_mass_kg, b.mass_kg, b.mass_kg, b.mass_kg]).collect();
    let mut elements = supports(train, &layout);
    elements.extend(couplings(train, &layout));
    elements.extend(anchors(train, &layout));
    let meshes = meshes(train, &layout);
    let stages = stages(train);
    let loads = loads(train);
    let (pn, pd) = train.star_speed_ratio();
    let (sn, sd) = train.sun_speed_ratio();
    let rotors = vec![
        Rotor { name: "ring".into(), ratio_num: 1, ratio_den: 1 },
        Rotor { name: "stars".into(), ratio_num: pn, ratio_den: pd },
        Rotor { name: "sun".into(), ratio_num: sn, ratio_den: sd },
    ];
    let dofs = 8 + 8 * n;
    let mut system = System {
        bodies,
        mass,
        elements,
        meshes,
        stages,
        loads,
        rotors,
        drive: Drive {
            speed_rad_per_s: train.input_speed_rad_per_s,
            speed_ramp_s: train.speed_ramp_s,
            torque_ramp_s: train.torque_ramp_s,
        },
        stiffness_structural: Matrix::zeros(dofs, dofs),
        damping_structural: Matrix::zeros(dofs, dofs),
        stiffness: Matrix::zeros(dofs, dofs),
        damping: Matrix::zeros(dofs, dofs),
        frame: None,
    };
    system.rebuild_matrices();
    crate::diagnose::check_stiffness(&system).map_err(|d| AssemblyError::Singular { hint: d.message })?;
    Ok(system)
}

fn body(name: String, role: BodyRole, index: usize, model: &BodyModel, rotor: usize) -> Body {
    Body {
        name,
        role,
        first_dof: 4 * index,
        dofs: [0, 1, 2, 3].map(|l| Some(4 * index + l)),
        mass_kg: model.mass.mass_kg,
        torsional_mass_kg: model.torsional_mass_kg(),
        base_radius_m: model.base_radius_m,
        rotor,
    }
}

fn bodies(train: &GearTrain, l: &Layout) -> Vec<Body> {
    let mut out = vec![
        body("ring".into(), BodyRole::Ring, RING, &train.ring, 0),
        body("sun".into(), BodyRole::Sun, SUN, &train.sun, 2),
    ];
    for (i, m) in train.small_stars.iter().enumerate() {
        out.push(body(format!("p1_{}", i + 1), BodyRole::SmallStar(i), l.p1(i), m, 1));
    }
    for (i, m) in train.large_stars.iter().enumerate() {
        out.push(body(format!("p2_{}", i + 1), BodyRole::LargeStar(i), l.p2(i), m, 1));
    }
    out
}

fn models(train: &GearTrain) -> Vec<&BodyModel> {
    let mut v = vec![&train.ring, &train.sun];
    v.extend(train.small_stars.iter());
    v.extend(train.large_stars.iter());
    v
}

fn spring(name: String, kind: ElementKind, g: SparseVector, k: f64, c: f64) -> Element {
    Element { name, kind, g, stiffness_n_per_m: k, damping_ns_per_m: c }
}

fn supports(train: &GearTrain, l: &Layout) -> Vec<Element> {
    let names = bodies(train, l);
    let mut out = Vec::new();
    for (b, m) in models(train).into_iter().enumerate() {
        let s = &m.support;
        for (local, axis, k, c) in [
            (1, "x", s.radial_n_per_m, s.radial_ns_per_m),
            (2, "y", s.radial_n_per_m, s.radial_ns_per_m),
            (3, "z", s.axial_n_per_m, s.axial_ns_per_m),
        ] {
            if k != 0.0 || c != 0.0 {
                let g = SparseVector::unit(Layout::dof(b, local));
                out.push(spring(format!("support {axis} {}", names[b].name), ElementKind::Support, g, k, c));
            }
        }
    }
    out
}

fn couplings(train: &GearTrain, l: &Layout) -> Vec<Element> {
    (0..l.n)
        .map(|i| {
            let rho = train.small_stars[i].base_radius_m / train.large_stars[i].base_radius_m;
            let g = SparseVector {
                entries: vec![(Layout::dof(l.p1(i), 0), -1.0), (Layout::dof(l.p2(i), 0), rho)],
            };
            let c = &train.coupling;
            spring(
                format!("coupling star {}", i + 1),
                ElementKind::Coupling,
                g,
                c.stiffness_n_per_m,
                c.damping_ns_per_m,
            )
        })
        .collect()
}

fn anchors(train: &GearTrain, l: &Layout) -> Vec<Element> {
    let s = &train.shafts;
    let shaft = |name: &str, body: usize, k: f64, c: f64| {
        spring(name.to_string(), ElementKind::Shaft, SparseVector::unit(Layout::dof(body, 0)), k, c)
    };
    match train.anchor {
        AnchorMode::SunAnchored => {
            vec![shaft("output shaft", SUN, s.output.stiffness_n_per_m, s.output.damping_ns_per_m)]
        }
        AnchorMode::RingAnchored => {
            vec![shaft("input shaft", RING, s.input.stiffness_n_per_m, s.input.damping_ns_per_m)]
        }
        AnchorMode::PaperCompat => {
            let mut v = vec![
                shaft("torsional spring ring", RING, s.input.stiffness_n_per_m, 0.0),
                shaft("torsional spring sun", SUN, s.output.stiffness_n_per_m, 0.0),
            ];
            for i in 0..l.n {
                v.push(shaft(
                    &format!("torsional spring p1_{}", i + 1),
                    l.p1(i),
                    s.star_stiffness_n_per_m,
                    0.0,
                ));
                v.push(shaft(
                    &format!("torsional spring p2_{}", i + 1),
                    l.p2(i),
                    s.star_stiffness_n_per_m,
                    0.0,
                ));
            }
            v
        }
    }
}

fn loads(train: &GearTrain) -> Vec<Load> {
    let ring = Load { dof: Layout::dof(RING, 0), force_n: train.input_torque_nm / train.ring.base_radius_m };
    let sun = Load { dof: Layout::dof(SUN, 0), force_n: train.load_torque_nm / train.sun.base_radius_m };
    match train.anchor {
        AnchorMode::SunAnchored => vec![ring],
        AnchorMode::RingAnchored => vec![sun],
        AnchorMode::PaperCompat => vec![ring, sun],
    }
}

/// Drive-flank (c_k, s_k, α_k) of a stage.
fn stage_angles(train: &GearTrain, k: usize) -> (f64, f64, f64) {
    let flank = train.stages[k].mesh.flank(Flank::Drive);
    let (s, c) = flank.base_helix_angle_rad.sin_cos();
    (c, s, flank.working_pressure_angle_rad)
}

fn meshes(train: &GearTrain, l: &Layout) -> Vec<Mesh> {
    let mut out = Vec::with_capacity(2 * l.n);
    for k in 0..2 {
        let (c, s, alpha) = stage_angles(train, k);
        let stage = &train.stages[k];
        let chi = stage.axial_sign;
        for (i, &phi) in train.star_angles_rad.iter().enumerate() {
            // (driver, driven) bodies, LOA, and the sign of each body's u entry.
            let (a, b, d, ub) = if k == 0 {
                (RING, l.p1(i), [-(phi + alpha).sin(), (phi + alpha).cos()], -c)
            } else {
                (l.p2(i), SUN, [(phi - alpha).sin(), -(phi - alpha).cos()], c)
            };
            let g = SparseVector {
                entries: vec![
                    (Layout::dof(a, 0), c),
                    (Layout::dof(a, 1), c * d[0]),
                    (Layout::dof(a, 2), c * d[1]),
                    (Layout::dof(a, 3), chi * s),
                    (Layout::dof(b, 0), ub),
                    (Layout::dof(b, 1), -c * d[0]),
                    (Layout::dof(b, 2), -c * d[1]),
                    (Layout::dof(b, 3), -chi * s),
                ],
            };
            let error = mesh_error(train, k, i, [(a, c * d[0], c * d[1]), (b, -c * d[0], -c * d[1])], c);
            let output_arm_m = if k == 1 { c * train.sun.base_radius_m } else { 0.0 };
            out.push(Mesh {
                name: format!("stage {} star {}", k + 1, i + 1),
                stage: k,
                star: i,
                g,
                stiffness_n_per_m: stage.stiffness_n_per_m,
                damping_ns_per_m: stage.damping_ns_per_m,
                error,
                output_arm_m,
                law: stage.law,
                variation: variation(train, k, phi),
            });
        }
    }
    out
}

/// §5.2: σ × the vector errors of both bodies through their (g_x, g_y), plus c_k times the
/// constant pitch and profile errors of both bodies, plus the direct offset e^add.
fn mesh_error(
    train: &GearTrain,
    stage: usize,
    star: usize,
    sides: [(usize, f64, f64); 2],
    c: f64,
) -> MeshError {
    let all = models(train);
    let rotor_of = |b: usize| match b {
        RING => 0,
        SUN => 2,
        _ => 1,
    };
    let sigma = train.error_sign;
    let mut err = MeshError::default();
    for (b, gx, gy) in sides {
        let e = &all[b].errors;
        let (gx, gy) = (sigma * gx, sigma * gy);
        err.add_rotating(rotor_of(b), e.eccentricity_m, e.eccentricity_phase_rad, gx, gy);
        err.add_rotating(rotor_of(b), e.runout_m, e.runout_phase_rad, gx, gy);
        err.add_fixed(e.installation_m, e.installation_phase_rad, gx, gy);
        err.constant_m += c * (e.base_pitch_m + e.profile_m);
    }
    err.constant_m += train.stages[stage].extra_error_m[star];
    err
}

/// Mesh clocking (§6.2): stage 1 by the ring teeth (τ grows with Θ_I), stage 2 by the sun teeth
/// (τ grows with −Θ_S).
fn variation(train: &GearTrain, k: usize, phi: f64) -> StiffnessVariation {
    let stage = &train.stages[k];
    let flank = stage.mesh.flank(Flank::Drive);
    let (rotor, teeth_factor) =
        if k == 0 { (0, f64::from(train.ring.gear.teeth)) } else { (2, -f64::from(train.sun.gear.teeth)) };
    StiffnessVariation {
        model: stage.stiffness_model,
        rotor,
        teeth_factor,
        star_angle_rad: phi,
        phase_offset: stage.phase_offset,
        contact_ratio: flank.transverse_contact_ratio,
        base_pitch_m: flank.transverse_base_pitch_m,
        face_width_m: stage.mesh.face_width_m,
        base_helix_rad: flank.base_helix_angle_rad,
    }
}

fn stages(train: &GearTrain) -> Vec<Stage> {
    let n = train.star_count();
    let (c1, _, _) = stage_angles(train, 0);
    let (c2, _, _) = stage_angles(train, 1);
    let (rb_i, rb_p1) = (train.ring.base_radius_m, train.small_stars[0].base_radius_m);
    let (rb_p2, rb_s) = (train.large_stars[0].base_radius_m, train.sun.base_radius_m);
    let nf = n as f64;
    let (f1, f2) = match train.anchor {
        AnchorMode::RingAnchored => {
            let f2 = train.load_torque_nm / (nf * rb_s * c2);
            (f2 * rb_p2 * c2 / (rb_p1 * c1), f2)
        }
        _ => {
            let f1 = train.input_torque_nm / (nf * rb_i * c1);
            (f1, f1 * rb_p1 * c1 / (rb_p2 * c2))
        }
    };
    vec![
        Stage { name: "stage 1 (ring–small stars)".into(), meshes: (0..n).collect(), nominal_force_n: f1 },
        Stage {
            name: "stage 2 (large stars–sun)".into(), meshes: (n..2 * n).collect(), nominal_force_n: f2
        },
    ]
}
