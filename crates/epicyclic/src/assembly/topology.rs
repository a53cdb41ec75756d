//! Assembly of a general epicyclic train (PLANETARY.md §1.3, §3, §4) into the same [`System`] the
//! star train builds: bodies in the order central members, then per planet set and step the N
//! planets; held DOFs eliminated by the DOF map (entries on them dropped there and nowhere else);
//! every element a vector g with K += k g gᵀ.
//!
//! Mesh vectors (§3.2), with the load sense ς of the group, c_b, s_b of the loaded flank and the
//! normal n (the direction of the mesh force on the planet):
//! sun–planet `n = ς(−sin(ψ−ςα), cos(ψ−ςα))`, entries sun `(+ςc_b, +c_b n, +χ s_b)`, planet
//! `(+ςc_b, −c_b n, −χ s_b)`; ring–planet `n = ς(−sin(ψ+ςα), cos(ψ+ςα))`, ring
//! `(+ςc_b, +c_b n, +χ s_b)`, planet `(−ςc_b, −c_b n, −χ s_b)`. Planet bearings (§3.3): radial
//! `carrier +e_r, planet −e_r`, tangential `carrier +e_t and u_c a/r_c, planet −e_t`, axial
//! `carrier +1, planet −1` on z.

use super::*;
use crate::model::topology::{Held, Joint, MemberKind, PlanetSet, RoleKind, StepMesh, Topology};
use crate::model::BodyErrors;

/// Rotor indices: one per central member, one per planet set, then the housing.
struct Rotors {
    members: usize,
    sets: usize,
}

impl Rotors {
    fn member(&self, j: usize) -> usize {
        j
    }
    fn set(&self, s: usize) -> usize {
        self.members + s
    }
    fn housing(&self) -> usize {
        self.members + self.sets
    }
}

struct Builder<'a> {
    topo: &'a Topology,
    bodies: Vec<Body>,
    /// Body index of each central member (None when it has no DOFs).
    member_body: Vec<Option<usize>>,
    /// Body index of planet (set, step, planet).
    planet_body: Vec<Vec<Vec<usize>>>,
    rotors: Rotors,
    /// The rotating frames, computed once.
    rotor_frames: Vec<Rotor>,
    n: usize,
}

/// Builds the [`System`] of a validated topology. K may be singular (a free mechanism): modal
/// analysis removes the rigid modes; response solvers check definiteness themselves.
pub fn assemble_topology(topo: &Topology) -> System {
    let mut b = Builder::new(topo);
    b.add_bodies();
    let mass = b.mass_vector();
    let mut elements = b.supports();
    elements.extend(b.bearings());
    elements.extend(b.couplings());
    elements.extend(b.references());
    let (meshes, stages) = b.meshes();
    let loads = b.loads();
    let rotors = b.rotor_frames.clone();
    let frame_speed = topo.planet_sets.first().map_or(0.0, |_| topo.carrier_speed_rad_per_s(0));
    let n = b.n;
    let mut system = System {
        bodies: b.bodies,
        mass,
        elements,
        meshes,
        stages,
        loads,
        rotors,
        drive: Drive {
            speed_rad_per_s: topo.input_speed_rad_per_s,
            speed_ramp_s: topo.speed_ramp_s,
            torque_ramp_s: topo.torque_ramp_s,
        },
        stiffness_structural: Matrix::zeros(n, n),
        damping_structural: Matrix::zeros(n, n),
        stiffness: Matrix::zeros(n, n),
        damping: Matrix::zeros(n, n),
        frame: None,
    };
    if frame_speed != 0.0 {
        system.frame = Some(CarrierFrame { body_speed_rad_per_s: vec![frame_speed; system.bodies.len()] });
    }
    system.rebuild_matrices();
    system
}

impl<'a> Builder<'a> {
    fn new(topo: &'a Topology) -> Self {
        let rotors = Rotors { members: topo.members.len(), sets: topo.planet_sets.len() };
        let mut b = Self {
            topo,
            bodies: Vec::new(),
            member_body: Vec::new(),
            planet_body: Vec::new(),
            rotors,
            rotor_frames: Vec::new(),
            n: 0,
        };
        b.rotor_frames = b.rotor_list();
        b
    }

    fn push(
        &mut self,
        name: String,
        role: BodyRole,
        keep: [bool; 4],
        mass: (f64, f64),
        r_ref: f64,
        rotor: usize,
    ) -> usize {
        let mut dofs = [None; 4];
        for (l, k) in keep.iter().enumerate() {
            if *k {
                dofs[l] = Some(self.n);
                self.n += 1;
            }
        }
        let first_dof = dofs.iter().flatten().next().copied().unwrap_or(self.n);
        self.bodies.push(Body {
            name,
            role,
            first_dof,
            dofs,
            mass_kg: mass.0,
            torsional_mass_kg: mass.1,
            base_radius_m: r_ref,
            rotor,
        });
        self.bodies.len() - 1
    }

    fn add_bodies(&mut self) {
        let z = self.topo.axial;
        for (j, m) in self.topo.members.iter().enumerate() {
            let keep = match m.held {
                Held::All => None,
                Held::Rotation => Some([false, true, true, z]),
                Held::No => Some([true, true, true, z]),
            };
            let body = keep.map(|k| {
                self.push(
                    m.name.clone(),
                    BodyRole::Member(j),
                    k,
                    (m.mass_kg, m.torsional_mass_kg),
                    m.r_ref_m,
                    self.rotors.member(j),
                )
            });
            self.member_body.push(body);
        }
        for (s, set) in self.topo.planet_sets.iter().enumerate() {
            let mut steps = Vec::new();
            for (k, st) in set.steps.iter().enumerate() {
                let mut ids = Vec::new();
                for (i, p) in st.planets.iter().enumerate() {
                    let role = BodyRole::Planet { set: s, step: k, planet: i };
                    let name = format!("{}_{}", st.name, i + 1);
                    let rotor = self.rotors.set(s);
                    ids.push(self.push(
                        name,
                        role,
                        [true, true, true, z],
                        (p.mass_kg, p.torsional_mass_kg),
                        st.base_radius_m,
                        rotor,
                    ));
                }
                steps.push(ids);
            }
            self.planet_body.push(steps);
        }
    }

    fn mass_vector(&self) -> Vec<f64> {
        let mut m = vec![0.0; self.n];
        for b in &self.bodies {
            for (l, d) in b.dofs.iter().enumerate() {
                if let Some(i) = d {
                    m[*i] = if l == 0 { b.torsional_mass_kg } else { b.mass_kg };
                }
            }
        }
        m
    }

    /// g from (body, local, coefficient) triples; entries on eliminated DOFs are dropped here.
    fn vector(&self, entries: &[(Option<usize>, usize, f64)]) -> SparseVector {
        SparseVector {
            entries: entries
                .iter()
                .filter_map(|&(b, l, c)| b.and_then(|b| self.bodies[b].dofs[l]).map(|i| (i, c)))
                .collect(),
        }
    }

    fn spring(name: String, kind: ElementKind, g: SparseVector, k: f64, c: f64) -> Option<Element> {
        (!g.entries.is_empty() && (k != 0.0 || c != 0.0)).then_some(Element {
            name,
            kind,
            g,
            stiffness_n_per_m: k,
            damping_ns_per_m: c,
        })
    }

    fn supports(&self) -> Vec<Element> {
        let mut out = Vec::new();
        for (j, m) in self.topo.members.iter().enumerate() {
            let s = &m.support;
            for (local, axis, k, c) in [
                (1, "x", s.radial_n_per_m, s.radial_ns_per_m),
                (2, "y", s.radial_n_per_m, s.radial_ns_per_m),
                (3, "z", s.axial_n_per_m, s.axial_ns_per_m),
            ] {
                let g = self.vector(&[(self.member_body[j], local, 1.0)]);
                out.extend(Self::spring(format!("support {axis} {}", m.name), ElementKind::Support, g, k, c));
            }
        }
        out
    }

    fn bearings(&self) -> Vec<Element> {
        let mut out = Vec::new();
        for (s, set) in self.topo.planet_sets.iter().enumerate() {
            let carrier = self.member_body[set.carrier];
            let rc = self.topo.members[set.carrier].r_ref_m;
            for (k, st) in set.steps.iter().enumerate() {
                for (i, p) in st.planets.iter().enumerate() {
                    let q = Some(self.planet_body[s][k][i]);
                    let (sn, cs) = set.angles_rad[i].sin_cos();
                    let a = set.pin_radius_m[i];
                    let body = &self.bodies[self.planet_body[s][k][i]].name;
                    let name = |dir: &str| bearing_name(dir, body);
                    let radial = self.vector(&[(carrier, 1, cs), (carrier, 2, sn), (q, 1, -cs), (q, 2, -sn)]);
                    let tangential = self.vector(&[
                        (carrier, 1, -sn),
                        (carrier, 2, cs),
                        (carrier, 0, a / rc),
                        (q, 1, sn),
                        (q, 2, -cs),
                    ]);
                    let axial = self.vector(&[(carrier, 3, 1.0), (q, 3, -1.0)]);
                    let b = &p.bearing;
                    out.extend(Self::spring(
                        name("radial"),
                        ElementKind::Bearing,
                        radial,
                        b.radial.stiffness_n_per_m,
                        b.radial.damping_ns_per_m,
                    ));
                    out.extend(Self::spring(
                        tangential_bearing_name(body),
                        ElementKind::Bearing,
                        tangential,
                        b.tangential.stiffness_n_per_m,
                        b.tangential.damping_ns_per_m,
                    ));
                    out.extend(Self::spring(
                        name("axial"),
                        ElementKind::Bearing,
                        axial,
                        b.axial.stiffness_n_per_m,
                        b.axial.damping_ns_per_m,
                    ));
                }
            }
        }
        out
    }

    fn couplings(&self) -> Vec<Element> {
        let mut out = Vec::new();
        for (s, set) in self.topo.planet_sets.iter().enumerate() {
            if let Joint::Coupling { spring, reference } = set.joint {
                let other = 1 - reference;
                let rk = set.steps[reference].base_radius_m;
                for i in 0..set.angles_rad.len() {
                    let (a, b) = (self.planet_body[s][reference][i], self.planet_body[s][other][i]);
                    let ga = -rk / self.bodies[a].base_radius_m;
                    let gb = rk / self.bodies[b].base_radius_m;
                    let g = self.vector(&[(Some(a), 0, ga), (Some(b), 0, gb)]);
                    out.extend(Self::spring(
                        format!("coupling planet {}", i + 1),
                        ElementKind::Coupling,
                        g,
                        spring.stiffness_n_per_m,
                        spring.damping_ns_per_m,
                    ));
                }
            }
        }
        out
    }

    fn references(&self) -> Vec<Element> {
        let mut out = Vec::new();
        for (j, m) in self.topo.members.iter().enumerate() {
            if let Some(r) = m.reference {
                let g = self.vector(&[(self.member_body[j], 0, 1.0)]);
                let name = match m.role {
                    RoleKind::Output => "output shaft".to_string(),
                    RoleKind::Input => "input shaft".to_string(),
                    _ => format!("torsional reference {}", m.name),
                };
                out.extend(Self::spring(
                    name,
                    ElementKind::Shaft,
                    g,
                    r.stiffness_n_per_m,
                    r.damping_ns_per_m,
                ));
            }
        }
        for (s, set) in self.topo.planet_sets.iter().enumerate() {
            for i in 0..set.angles_rad.len() {
                for (k, st) in set.steps.iter().enumerate() {
                    let b = self.planet_body[s][k][i];
                    let g = self.vector(&[(Some(b), 0, 1.0)]);
                    let name = format!("torsional spring {}", self.bodies[b].name);
                    out.extend(Self::spring(
                        name,
                        ElementKind::Shaft,
                        g,
                        st.planets[i].reference_n_per_m,
                        0.0,
                    ));
                }
            }
        }
        out
    }

    fn loads(&self) -> Vec<Load> {
        let mut out = Vec::new();
        for (j, m) in self.topo.members.iter().enumerate() {
            if let Some(dof) = self.member_body[j].and_then(|b| self.bodies[b].dofs[0]) {
                if m.torque_nm != 0.0 {
                    out.push(Load { dof, force_n: m.torque_nm / m.r_ref_m });
                }
            }
        }
        if self.topo.centrifugal {
            for (s, set) in self.topo.planet_sets.iter().enumerate() {
                let w = self.topo.carrier_speed_rad_per_s(s);
                if w == 0.0 {
                    continue;
                }
                for (k, st) in set.steps.iter().enumerate() {
                    for (i, p) in st.planets.iter().enumerate() {
                        let body = &self.bodies[self.planet_body[s][k][i]];
                        let f = p.mass_kg * w * w * set.pin_radius_m[i];
                        let (sn, cs) = set.angles_rad[i].sin_cos();
                        for (l, c) in [(1, cs), (2, sn)] {
                            if let Some(dof) = body.dofs[l] {
                                out.push(Load { dof, force_n: f * c });
                            }
                        }
                    }
                }
            }
        }
        out
    }

    /// Relative speed ratios (Ω_j − Ω_c)/Ω_ref as reduced fractions; the housing turns at −Ω_c.
    fn rotor_list(&self) -> Vec<Rotor> {
        let kin = &self.topo.kinematics;
        let fraction = |x: f64| crate::model::kinematics::fraction(x);
        let exact = |i: usize| kin.rational.as_ref().map(|r| r[i]);
        let carrier = self.topo.planet_sets.first().map(|s| s.carrier);
        let minus = |a: (i64, i64), b: (i64, i64)| reduce(a.0 * b.1 - b.0 * a.1, a.1 * b.1);
        let nm = self.topo.members.len();
        let rel = |i: usize, x: f64| -> (i64, i64) {
            let c = carrier.map_or(0.0, |c| kin.member_ratio[c]);
            match (exact(i), carrier.and_then(exact)) {
                (Some(a), Some(b)) => minus(a, b),
                _ => fraction(x - c),
            }
        };
        let mut out = Vec::new();
        for (j, m) in self.topo.members.iter().enumerate() {
            let (ratio_num, ratio_den) = rel(j, kin.member_ratio[j]);
            out.push(Rotor { name: m.name.clone(), ratio_num, ratio_den });
        }
        for s in 0..self.topo.planet_sets.len() {
            let (ratio_num, ratio_den) = rel(nm + s, kin.planet_ratio[s]);
            out.push(Rotor { name: format!("planets {}", s + 1), ratio_num, ratio_den });
        }
        let (ratio_num, ratio_den) = carrier.map_or((0, 1), |c| {
            let (a, b) = exact(c).unwrap_or_else(|| fraction(kin.member_ratio[c]));
            reduce(-a, b)
        });
        out.push(Rotor { name: "housing".into(), ratio_num, ratio_den });
        out
    }

    fn meshes(&self) -> (Vec<Mesh>, Vec<Stage>) {
        let mut meshes = Vec::new();
        let mut stages = Vec::new();
        for (s, set) in self.topo.planet_sets.iter().enumerate() {
            for (k, st) in set.steps.iter().enumerate() {
                for sm in &st.meshes {
                    let group = stages.len();
                    let sense = self.topo.load_sense(sm.gear);
                    let first = meshes.len();
                    for i in 0..set.angles_rad.len() {
                        meshes.push(self.mesh(s, set, k, sm, i, group, sense));
                    }
                    let h = &self.topo.members[sm.gear];
                    let nf = set.angles_rad.len() as f64;
                    let torque = self.topo.kinematics.ideal_torque_nm[sm.gear];
                    stages.push(Stage {
                        name: format!("{}–{}", h.name, st.name),
                        meshes: (first..meshes.len()).collect(),
                        nominal_force_n: sense * torque / (nf * h.base_radius_m * sm.cos_base_helix),
                    });
                }
            }
        }
        (meshes, stages)
    }

    #[allow(clippy::too_many_arguments)]
    fn mesh(
        &self,
        s: usize,
        set: &PlanetSet,
        k: usize,
        sm: &StepMesh,
        i: usize,
        group: usize,
        sense: f64,
    ) -> Mesh {
        let topo = self.topo;
        let h = &topo.members[sm.gear];
        let st = &set.steps[k];
        let internal = h.kind == MemberKind::InternalGear;
        let psi = set.angles_rad[i];
        let (c, sb, alpha) = (sm.cos_base_helix, sm.sin_base_helix, sm.pressure_angle_rad);
        let chi = sense * sm.axial_sign;
        let arg = if internal { psi + sense * alpha } else { psi - sense * alpha };
        let n = [sense * -arg.sin(), sense * arg.cos()];
        let rho_h = h.base_radius_m / h.r_ref_m;
        let qb = self.planet_body[s][k][i];
        let rho_q = st.base_radius_m / self.bodies[qb].base_radius_m;
        let uq = if internal { -sense * c * rho_q } else { sense * c * rho_q };
        let hb = self.member_body[sm.gear];
        let central = [(hb, 0, sense * c * rho_h), (hb, 1, c * n[0]), (hb, 2, c * n[1]), (hb, 3, chi * sb)];
        let planet =
            [(Some(qb), 0, uq), (Some(qb), 1, -c * n[0]), (Some(qb), 2, -c * n[1]), (Some(qb), 3, -chi * sb)];
        let entries: Vec<_> = if internal {
            central.iter().chain(&planet).copied().collect()
        } else {
            planet.iter().chain(&central).copied().collect()
        };
        let g = self.vector(&entries);
        let error = self.mesh_error(s, set, k, sm, i, (c * n[0], c * n[1]), internal);
        let out = topo.members.iter().position(|m| m.role == RoleKind::Output);
        let output_arm_m = match out {
            Some(o) if o == sm.gear => sense * c * h.base_radius_m,
            Some(o) if o == set.carrier => sense * c * set.pin_radius_m[i] * alpha.cos(),
            _ => 0.0,
        };
        let teeth = h.teeth.map_or(0.0, f64::from);
        Mesh {
            name: format!("{}–{} planet {}", h.name, st.name, i + 1),
            stage: group,
            star: i,
            g,
            stiffness_n_per_m: sm.stiffness_n_per_m,
            damping_ns_per_m: sm.damping_ns_per_m,
            error,
            output_arm_m,
            law: sm.law,
            variation: StiffnessVariation {
                model: sm.stiffness_model,
                rotor: self.rotors.member(sm.gear),
                // s_h z_h of PLANETARY §9.1, the spin relative to the carrier
                teeth_factor: topo.relative_spin(sm.gear, s) * teeth,
                star_angle_rad: psi,
                phase_offset: sm.phase_offset,
                contact_ratio: sm.contact_ratio,
                base_pitch_m: sm.base_pitch_m,
                face_width_m: sm.face_width_m,
                base_helix_rad: sm.base_helix_rad,
            },
        }
    }

    fn rotor_ratio(&self, r: usize) -> f64 {
        self.rotor_frames[r].ratio()
    }

    /// §6.1: σ × the vector errors of both bodies through the (g_x, g_y) of each, the constant
    /// pitch and profile errors, the pin-hole error of the planet (carrier-attached, constant) and
    /// the direct offset (tooth thickness).
    #[allow(clippy::too_many_arguments)]
    fn mesh_error(
        &self,
        s: usize,
        set: &PlanetSet,
        k: usize,
        sm: &StepMesh,
        i: usize,
        gh: (f64, f64),
        internal: bool,
    ) -> MeshError {
        let topo = self.topo;
        let sigma = topo.error_sign;
        let central = (&topo.members[sm.gear].errors, self.rotors.member(sm.gear), gh);
        let planet = (&set.steps[k].planets[i].errors, self.rotors.set(s), (-gh.0, -gh.1));
        let sides = if internal { [central, planet] } else { [planet, central] };
        let housing = self.rotors.housing();
        let housing_turns = self.rotor_ratio(housing) != 0.0;
        let mut err = MeshError::default();
        for (e, rotor, (gx, gy)) in sides {
            let (gx, gy) = (sigma * gx, sigma * gy);
            add_body_errors(&mut err, e, rotor, gx, gy, housing_turns.then_some(housing));
            err.constant_m += sm.cos_base_helix * (e.base_pitch_m + e.profile_m);
        }
        let (er, et) = set.pin_errors_m[i];
        if er != 0.0 || et != 0.0 {
            let (sn, cs) = set.angles_rad[i].sin_cos();
            let v = [er * cs - et * sn, er * sn + et * cs];
            err.constant_m += sigma * (-gh.0 * v[0] - gh.1 * v[1]);
        }
        err.constant_m += sm.extra_error_m[i];
        err
    }
}

fn add_body_errors(
    err: &mut MeshError,
    e: &BodyErrors,
    rotor: usize,
    gx: f64,
    gy: f64,
    housing: Option<usize>,
) {
    err.add_rotating(rotor, e.eccentricity_m, e.eccentricity_phase_rad, gx, gy);
    err.add_rotating(rotor, e.runout_m, e.runout_phase_rad, gx, gy);
    match housing {
        Some(h) => err.add_rotating(h, e.installation_m, e.installation_phase_rad, gx, gy),
        None => err.add_fixed(e.installation_m, e.installation_phase_rad, gx, gy),
    }
}

fn reduce(n: i64, d: i64) -> (i64, i64) {
    let g = gcd(n, d).max(1);
    let s = if d < 0 { -1 } else { 1 };
    (s * n / g, s * d / g)
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a.abs()
    } else {
        gcd(b, a % b)
    }
}

fn bearing_name(direction: &str, planet_body: &str) -> String {
    format!("bearing {direction} {planet_body}")
}

/// Name of the tangential bearing element of a planet body (what the pin-load analysis reads).
pub fn tangential_bearing_name(planet_body: &str) -> String {
    bearing_name("tangential", planet_body)
}
