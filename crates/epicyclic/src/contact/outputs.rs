//! Outputs of the contact model (CONTACT.md §7): per mesh the drive- and coast-flank normal
//! forces (springs plus dampers, as MODEL.md's F = k δ + c δ̇), the tooth pairs and slice contacts
//! carrying force, the in-zone contact-line length and the transmission error; the system TE.
//!
//! Transmission error, a length along the transverse line of action with the drive base radii,
//! dθ_b = θ_b − θ_b⁰ − ρ_b Θ_I(t):
//! TE_1,i = r_bI dθ_I − r_b,p1 dθ_p1i,  TE_2,i = r_b,p2 dθ_p2i + r_bS dθ_S,
//! TE_S = r_bS [(θ_S − θ_S⁰) − ρ_S (θ_I − θ_I⁰)].
//!
//! The load-sharing coefficients come from the drive-flank totals through the same analysis code
//! as the lumped model ([`LoadSharing::from_samples`] with the lumped system's stage layout).

use super::evaluate::{ContactEvaluator, FlankState};
use super::model::ContactModel;
use crate::analysis::{AnalysisError, LoadSharing};
use crate::solve::{Flow, Observer, Sample};

/// One mesh at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct MeshOutput {
    /// Drive-flank normal force F^d [N].
    pub drive_force_n: f64,
    /// Coast-flank normal force F^c [N].
    pub coast_force_n: f64,
    /// Distinct tooth pairs carrying force on the drive flank.
    pub drive_pairs: u32,
    /// Distinct tooth pairs carrying force on the coast flank.
    pub coast_pairs: u32,
    /// Slice contacts carrying force on the drive flank.
    pub drive_contacts: u32,
    /// In-zone drive contact-line length Σ w Δb / cos β_b [m].
    pub drive_line_length_m: f64,
    /// Transmission error TE [m].
    pub transmission_error_m: f64,
}

/// All meshes at one instant.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ContactSample {
    /// Time [s].
    pub t_s: f64,
    /// Per mesh, in the lumped model's mesh order.
    pub meshes: Vec<MeshOutput>,
    /// System transmission error TE_S [m].
    pub system_te_m: f64,
}

impl ContactModel {
    /// Angle deviation dθ_b = θ_b − θ_b⁰ − ρ_b Θ_I(t) of body b [rad].
    fn deviation(&self, q: &[f64], b: usize, t: f64) -> f64 {
        let body = &self.bodies[b];
        q[4 * b] - body.assembly_angle_rad - body.speed_ratio * self.drive.input_angle_rad(t)
    }

    /// Transmission error of mesh m [m] (module docs).
    pub fn transmission_error_m(&self, q: &[f64], mesh: usize, t: f64) -> f64 {
        let p = &self.flanks[2 * mesh].pair;
        let (a, b) = (p.body_a, p.body_b);
        let ta = self.bodies[a].drive_base_radius_m * self.deviation(q, a, t);
        let tb = self.bodies[b].drive_base_radius_m * self.deviation(q, b, t);
        if p.internal {
            ta - tb
        } else {
            ta + tb
        }
    }

    /// System transmission error TE_S [m].
    pub fn system_transmission_error_m(&self, q: &[f64]) -> f64 {
        let (ring, sun) = (&self.bodies[0], &self.bodies[1]);
        sun.drive_base_radius_m
            * ((q[4] - sun.assembly_angle_rad) - sun.speed_ratio * (q[0] - ring.assembly_angle_rad))
    }

    /// The outputs at `q`, time t, from the flank states of an evaluation at that state.
    pub fn sample(&self, t: f64, q: &[f64], flanks: &[FlankState]) -> ContactSample {
        let meshes = (0..flanks.len() / 2)
            .map(|m| {
                let (d, c) = (&flanks[2 * m], &flanks[2 * m + 1]);
                MeshOutput {
                    drive_force_n: d.force_n,
                    coast_force_n: c.force_n,
                    drive_pairs: d.pairs_in_contact,
                    coast_pairs: c.pairs_in_contact,
                    drive_contacts: d.contacts,
                    drive_line_length_m: d.line_length_m,
                    transmission_error_m: self.transmission_error_m(q, m, t),
                }
            })
            .collect();
        ContactSample { t_s: t, meshes, system_te_m: self.system_transmission_error_m(q) }
    }
}

/// An observer that records the contact outputs of every sample from `from_s` on (it
/// re-evaluates the model at the sample's state).
pub struct ContactRecorder<'a> {
    ev: ContactEvaluator<'a>,
    work: Vec<f64>,
    /// First time kept [s].
    pub from_s: f64,
    /// The recorded samples.
    pub samples: Vec<ContactSample>,
}

impl<'a> ContactRecorder<'a> {
    /// Records the samples of `model` with t ≥ `from_s`.
    pub fn new(model: &'a ContactModel, from_s: f64) -> Self {
        Self {
            ev: ContactEvaluator::new(model),
            work: vec![0.0; model.dof_count()],
            from_s,
            samples: Vec::new(),
        }
    }
}

impl Observer for ContactRecorder<'_> {
    fn observe(&mut self, s: &Sample<'_>) -> Flow {
        if s.t_s >= self.from_s - 1e-9 * self.from_s.abs().max(1e-3) {
            self.ev.set_time(s.t_s);
            self.ev.internal_force(s.q, s.v, &mut self.work);
            self.samples.push(self.ev.model().sample(s.t_s, s.q, &self.ev.flanks));
        }
        Flow::Continue
    }
}

/// Load sharing of recorded samples with t < `end_s` (drive-flank forces), by the lumped
/// analysis code with the model's stage layout.
pub fn load_sharing(
    model: &ContactModel,
    samples: &[ContactSample],
    end_s: f64,
) -> Result<LoadSharing, AnalysisError> {
    let kept: Vec<&ContactSample> = samples.iter().filter(|s| s.t_s < end_s * (1.0 - 1e-12)).collect();
    let times: Vec<f64> = kept.iter().map(|s| s.t_s).collect();
    let forces: Vec<Vec<f64>> =
        kept.iter().map(|s| s.meshes.iter().map(|m| m.drive_force_n).collect()).collect();
    LoadSharing::from_samples(&model.layout, &times, &forces)
}
