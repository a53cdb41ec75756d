//! The right-hand side of the contact model (CONTACT.md §6.1–§6.3) and its analytic tangent.
//!
//! M q̈ = F0(t) − f(q, q̇, t) with the internal force
//! f = K_s q + C_s q̇ − Σ_springs g (k r(t) + c ṙ(t)) + Σ_{mesh flanks} F g,
//! where F = Σ_c F_c is the total normal force of a mesh flank (sum over its slices and candidate
//! pairs) and g = cos β_b ∇δ_t its exact gap gradient (§4.4): the virtual-work form of the
//! Newton–Euler equations (forces at the contact point, torques about the rotation axes).
//! δ̇_n = g·q̇. The tangent is K_T = K_s + Σ (∂F/∂δ_n) g gᵀ and C_T = C_s + Σ (∂F/∂δ̇_n) g gᵀ; the
//! geometric stiffness (the turn of d with the centres, ≈ F/a′) and the change of the slice
//! weights with the state are left out, which makes Newton's method a modified one (§6.4).
//! `Normalised` weighting rescales each flank's weights so that they sum to n_s ε_α.
//! Nothing allocates after [`ContactEvaluator::new`].

use super::line::{rot90, LineOfAction};
use super::model::{ContactModel, MeshFlank};
use super::slice::Candidate;
use crate::assembly::SparseVector;
use crate::math::Matrix;
use crate::mesh::MeshForce;
use crate::model::SliceWeighting;

/// Penetration range [m] within which an open contact already counts in the quasi-static Newton
/// matrix, so that a chain that just touches is not singular (§6.5).
const REACH_M: f64 = 5e-5;
/// The force of an open contact.
const NO_FORCE: MeshForce = MeshForce { force_n: 0.0, d_delta: 0.0, d_rate: 0.0 };
/// Most distinct teeth tracked per mesh flank (the helical default has at most 4 or 5).
const MAX_TEETH: usize = 12;

/// Position of one body at the current state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyPose {
    /// Total angle θ [rad].
    pub theta_rad: f64,
    /// Rotation axis X [m].
    pub axis_m: [f64; 2],
    /// Tooth-set offset ε (eccentricity and runout) [m].
    pub offset_m: [f64; 2],
    /// Tooth-set centre C = X + ε [m].
    pub centre_m: [f64; 2],
    /// Axial displacement z [m].
    pub z_m: f64,
}

/// The state of one mesh flank at the last evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlankState {
    /// Current line of action.
    pub line: LineOfAction,
    /// Normal-gap gradient g over `dofs` [m per coordinate unit].
    pub gradient: [f64; 8],
    /// Global coordinates of `gradient`.
    pub dofs: [usize; 8],
    /// Normal gap rate δ̇_n = g·q̇ [m/s].
    pub rate_m_per_s: f64,
    /// Total normal force F [N].
    pub force_n: f64,
    /// ∂F/∂δ_n [N/m].
    pub d_force_d_gap: f64,
    /// ∂F/∂δ̇_n [N·s/m].
    pub d_force_d_rate: f64,
    /// Quasi-static Newton stiffness (∂F/∂δ_n with a floor for touching contacts) [N/m].
    pub static_tangent: f64,
    /// Elastic energy Σ w k δ^{e+1}/(e+1) [J].
    pub energy_j: f64,
    /// Slice contacts carrying force (w > 0, δ_n > 0).
    pub contacts: u32,
    /// Distinct tooth pairs carrying force.
    pub pairs_in_contact: u32,
    /// Distinct tooth pairs whose contact line lies on the active flanks (w > 0), loaded or not.
    pub pairs_in_zone: u32,
    /// Sum of the slice weights in the zone (before any `Normalised` rescaling).
    pub weight_sum: f64,
    /// In-zone contact-line length Σ w Δb / cos β_b [m].
    pub line_length_m: f64,
    /// Smallest and largest transverse gap δ_t of the in-zone candidates [m] (+∞, −∞ if none).
    pub gap_range_t_m: (f64, f64),
    /// A contact point on the line (the first loaded one, else the first in the zone) [m].
    pub contact_point_m: [f64; 2],
    /// False when the centres moved so far that no line of action exists.
    pub geometry_ok: bool,
}

/// Reusable evaluator of one contact model.
pub struct ContactEvaluator<'a> {
    model: &'a ContactModel,
    time_s: f64,
    torque_factor: f64,
    reference: Vec<f64>,
    poses: Vec<BodyPose>,
    /// Mesh-flank states of the last [`ContactEvaluator::internal_force`] call (index 2m drive,
    /// 2m + 1 coast of mesh m).
    pub flanks: Vec<FlankState>,
    work: Vec<f64>,
    /// The flank gradients g as sparse columns of the low-rank tangent (8 entries each).
    columns: Vec<SparseVector>,
    /// Tangent weights of [`ContactEvaluator::state_tangent`].
    weights: Vec<f64>,
}

impl<'a> ContactEvaluator<'a> {
    /// Evaluator with buffers sized for `model`, at t = 0.
    pub fn new(model: &'a ContactModel) -> Self {
        let n = model.dof_count();
        let mut ev = Self {
            model,
            time_s: 0.0,
            torque_factor: 1.0,
            reference: vec![0.0; n],
            poses: vec![BodyPose::default(); model.bodies.len()],
            flanks: vec![FlankState::default(); model.flanks.len()],
            work: vec![0.0; n],
            columns: vec![SparseVector { entries: vec![(0, 0.0); 8] }; model.flanks.len()],
            weights: vec![0.0; model.flanks.len()],
        };
        ev.set_time(0.0);
        ev
    }

    /// The model.
    pub fn model(&self) -> &'a ContactModel {
        self.model
    }

    /// Time of the evaluations [s].
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Sets the time of the next evaluations: nominal input angle and speed, torque ramp and the
    /// spring references r(t) = r₀ + ρ Θ_I(t).
    pub fn set_time(&mut self, t: f64) {
        let d = &self.model.drive;
        let (theta, omega) = (d.input_angle_rad(t), d.input_speed_rad_per_s(t));
        self.time_s = t;
        self.torque_factor = d.torque_factor(t);
        self.reference.iter_mut().for_each(|r| *r = 0.0);
        for s in &self.model.springs {
            let r = s.offset + s.ratio * theta;
            s.g.axpy(s.stiffness * r + s.damping * s.ratio * omega, &mut self.reference);
        }
    }

    /// `out = F0(t)`: the applied torques with the ramp.
    pub fn loads(&self, out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        for &(dof, torque) in &self.model.loads {
            out[dof] += self.torque_factor * torque;
        }
    }

    /// Body positions at `q` (§1.3), also kept for the next [`ContactEvaluator::internal_force`].
    pub fn poses(&mut self, q: &[f64]) -> &[BodyPose] {
        for (b, (body, pose)) in self.model.bodies.iter().zip(self.poses.iter_mut()).enumerate() {
            let theta = q[4 * b];
            let axis = [
                body.nominal_axis_m[0] + body.installation_m[0] + q[4 * b + 1],
                body.nominal_axis_m[1] + body.installation_m[1] + q[4 * b + 2],
            ];
            let mut eps = [0.0; 2];
            for &(amp, phase) in &body.rotating_offsets {
                let (s, c) = (theta - body.assembly_angle_rad + phase).sin_cos();
                eps[0] += amp * c;
                eps[1] += amp * s;
            }
            *pose = BodyPose {
                theta_rad: theta,
                axis_m: axis,
                offset_m: eps,
                centre_m: [axis[0] + eps[0], axis[1] + eps[1]],
                z_m: q[4 * b + 3],
            };
        }
        &self.poses
    }

    /// `out = f(q, q̇, t)` (module docs); fills [`ContactEvaluator::flanks`].
    pub fn internal_force(&mut self, q: &[f64], v: &[f64], out: &mut [f64]) {
        let m = self.model;
        m.stiffness_structural.mul_vec_into(q, out);
        m.damping_structural.mul_vec_into(v, &mut self.work);
        for ((o, w), r) in out.iter_mut().zip(&self.work).zip(&self.reference) {
            *o += w - r;
        }
        self.poses(q);
        for (k, flank) in m.flanks.iter().enumerate() {
            let state = evaluate_flank(flank, &self.poses, v, m.train.contact.weighting);
            for ((&dof, &g), e) in state.dofs.iter().zip(&state.gradient).zip(&mut self.columns[k].entries) {
                out[dof] += state.force_n * g;
                *e = (dof, g);
            }
            self.flanks[k] = state;
        }
    }

    /// `out += a K_state + b C_state` = Σ (a ∂F/∂δ_n + b ∂F/∂δ̇_n) g gᵀ of the last evaluation.
    pub fn add_state_tangent(&self, a: f64, b: f64, out: &mut Matrix) {
        for f in &self.flanks {
            add_outer(f, a * f.d_force_d_gap + b * f.d_force_d_rate, out);
        }
    }

    /// The state tangent in low-rank form: the flank gradients g and the weights
    /// a ∂F/∂δ_n + b ∂F/∂δ̇_n of the last evaluation (what [`ContactEvaluator::add_state_tangent`]
    /// adds as Σ w g gᵀ).
    pub fn state_tangent(&mut self, a: f64, b: f64) -> (&[SparseVector], &[f64]) {
        for (w, f) in self.weights.iter_mut().zip(&self.flanks) {
            *w = a * f.d_force_d_gap + b * f.d_force_d_rate;
        }
        (&self.columns, &self.weights)
    }

    /// `out += Σ k̃ g gᵀ` with the quasi-static Newton stiffness k̃ of each flank.
    pub fn add_static_tangent(&self, out: &mut Matrix) {
        for f in &self.flanks {
            add_outer(f, f.static_tangent, out);
        }
    }

    /// Largest |dq_i| times its length scale (r_b for angles) [m].
    pub fn correction_m(&self, dq: &[f64]) -> f64 {
        dq.iter().zip(&self.model.scales).fold(0.0_f64, |m, (d, s)| m.max((d * s).abs()))
    }

    /// Step limit while a coast flank touches (a backlash impact lasting t_c = π √(m_e/k_t)):
    /// t_c/20 (§6.4); `None` otherwise.
    pub fn step_limit_s(&self) -> Option<f64> {
        let mut limit: Option<f64> = None;
        for (k, f) in self.flanks.iter().enumerate() {
            if k % 2 == 1 && f.force_n > 0.0 && f.d_force_d_gap > 0.0 {
                let tc =
                    std::f64::consts::PI * (self.model.flanks[k].effective_mass_kg / f.d_force_d_gap).sqrt();
                limit = Some(limit.map_or(tc / 20.0, |l: f64| l.min(tc / 20.0)));
            }
        }
        limit
    }

    /// Elastic energy of the structural springs, ½ Σ k (g·q − r(t))² [J] at the current time.
    pub fn structural_energy_j(&self, q: &[f64]) -> f64 {
        let theta = self.model.drive.input_angle_rad(self.time_s);
        self.model
            .springs
            .iter()
            .map(|s| 0.5 * s.stiffness * (s.g.dot(q) - s.offset - s.ratio * theta).powi(2))
            .sum()
    }

    /// Kinetic energy ½ q̇ᵀ M q̇ [J].
    pub fn kinetic_energy_j(&self, v: &[f64]) -> f64 {
        v.iter().zip(&self.model.mass).map(|(vi, m)| 0.5 * m * vi * vi).sum()
    }
}

fn add_outer(f: &FlankState, s: f64, out: &mut Matrix) {
    if s == 0.0 {
        return;
    }
    for (&i, &gi) in f.dofs.iter().zip(&f.gradient) {
        for (&j, &gj) in f.dofs.iter().zip(&f.gradient) {
            out.add(i, j, s * (gi * gj));
        }
    }
}

/// Distinct tooth indices, without allocation.
struct ToothSet {
    seen: [i64; MAX_TEETH],
    len: usize,
}

impl ToothSet {
    fn new() -> Self {
        Self { seen: [0; MAX_TEETH], len: 0 }
    }
    fn insert(&mut self, k: i64) {
        if !self.seen[..self.len].contains(&k) && self.len < MAX_TEETH {
            self.seen[self.len] = k;
            self.len += 1;
        }
    }
}

/// What one slice contributes to its flank: its gap, the law's response and the slice width.
struct SliceLoad {
    gap_t: f64,
    gap_n: f64,
    phi: MeshForce,
    width_m: f64,
}

/// The running sums of one mesh flank over its slices and candidates.
struct Accumulator {
    st: FlankState,
    loaded: ToothSet,
    zoned: ToothSet,
    first_point: Option<f64>,
    loaded_point: Option<f64>,
}

impl Accumulator {
    /// Adds candidate `c` of a slice (§4.2: active iff w > 0 and δ_n > 0).
    fn add(&mut self, c: &Candidate, s: &SliceLoad, flank: &MeshFlank, floor: f64) {
        if c.weight <= 0.0 {
            return;
        }
        let (w, st) = (c.weight, &mut self.st);
        st.weight_sum += w;
        st.line_length_m += w * s.width_m / flank.pair.cos_base_helix;
        st.gap_range_t_m = (st.gap_range_t_m.0.min(s.gap_t), st.gap_range_t_m.1.max(s.gap_t));
        self.zoned.insert(c.tooth_a);
        self.first_point.get_or_insert(c.contact_roll_m);
        if s.gap_n > -REACH_M {
            st.static_tangent += w * s.phi.d_delta.max(floor);
        }
        if s.gap_n > 0.0 && s.phi.force_n > 0.0 {
            st.force_n += w * s.phi.force_n;
            st.d_force_d_gap += w * s.phi.d_delta;
            st.d_force_d_rate += w * s.phi.d_rate;
            st.energy_j += w * flank.law.energy_j(s.gap_n);
            st.contacts += 1;
            self.loaded.insert(c.tooth_a);
            self.loaded_point.get_or_insert(c.contact_roll_m);
        }
    }

    /// `Normalised` rescaling, the tooth counts and a contact point.
    fn finish(mut self, flank: &MeshFlank, weighting: SliceWeighting) -> FlankState {
        let st = &mut self.st;
        if weighting == SliceWeighting::Normalised && st.weight_sum > 0.0 {
            let nu = flank.slice_planes_m.len() as f64 * flank.contact_ratio / st.weight_sum;
            for x in [
                &mut st.force_n,
                &mut st.d_force_d_gap,
                &mut st.d_force_d_rate,
                &mut st.static_tangent,
                &mut st.energy_j,
            ] {
                *x *= nu;
            }
        }
        st.pairs_in_contact = self.loaded.len as u32;
        st.pairs_in_zone = self.zoned.len as u32;
        let roll = self.loaded_point.or(self.first_point).unwrap_or(0.0);
        let p = &flank.pair;
        let (o, line) = (p.teeth_a.sides[p.side_a].orientation, &st.line);
        let t = rot90(line.normal_a);
        st.contact_point_m = [line.tangency_a_m[0] + roll * o * t[0], line.tangency_a_m[1] + roll * o * t[1]];
        self.st
    }
}

/// Evaluates one mesh flank at the body poses and rates `v` (§6.3): the line of action and the
/// gradient, then every slice's gap and every candidate pair's weight and force.
pub(crate) fn evaluate_flank(
    flank: &MeshFlank,
    poses: &[BodyPose],
    v: &[f64],
    weighting: SliceWeighting,
) -> FlankState {
    let p = &flank.pair;
    let (a, b) = (p.body_a, p.body_b);
    let (pa, pb) = (&poses[a], &poses[b]);
    let dofs = [4 * a, 4 * a + 1, 4 * a + 2, 4 * a + 3, 4 * b, 4 * b + 1, 4 * b + 2, 4 * b + 3];
    let mut st =
        FlankState { dofs, gap_range_t_m: (f64::INFINITY, f64::NEG_INFINITY), ..FlankState::default() };
    let Some(line) = p.line(pa.centre_m, pb.centre_m) else {
        return st;
    };
    st.line = line;
    st.geometry_ok = true;
    st.gradient = p.normal_gradient(&line, pa.offset_m, pb.offset_m);
    st.rate_m_per_s = dofs.iter().zip(&st.gradient).map(|(&i, g)| g * v[i]).sum();
    if !flank.enabled {
        return st;
    }
    let zone = p.zone_m(line.length_m);
    let floor = flank.law.tangent_floor();
    let width_m = flank.face_width_m / flank.slice_planes_m.len() as f64;
    let rate = st.rate_m_per_s;
    let mut acc = Accumulator {
        st,
        loaded: ToothSet::new(),
        zoned: ToothSet::new(),
        first_point: None,
        loaded_point: None,
    };
    for &z in &flank.slice_planes_m {
        let sg = p.slice_gap(&line, [pa.theta_rad, pb.theta_rad], [z - pa.z_m, z - pb.z_m]);
        let gap_t = sg.gap_t_m + flank.offset_t_m;
        let gap_n = p.cos_base_helix * gap_t;
        let phi = if gap_n > 0.0 { flank.law.force(gap_n, rate) } else { NO_FORCE };
        let load = SliceLoad { gap_t, gap_n, phi, width_m };
        let s_c = p.contact_roll_m(sg.roll_a_m, gap_t);
        p.for_each_candidate(zone, s_c, sg.tooth_a, flank.half_spread_m, weighting, |c| {
            acc.add(&c, &load, flank, floor)
        });
    }
    acc.finish(flank, weighting)
}
