//! Output guards (issue 12, finite guards): the first non-finite quantity of a result, named, so
//! that a result whose finite inputs overflow is refused instead of printed. The inputs are
//! checked finite by validation (every field) and by the solvers' own guards (mesh forces,
//! modes, integration state); these guard what the study and contact layers hand back.

use crate::analysis::LoadSharing;
use crate::contact::ContactSample;
use crate::model::human_number;

/// The first non-finite number of a load-sharing result (`stage 1 (ring–small stars) LSC`,
/// `… star 2 mean force`), or `None`.
pub fn load_sharing(sharing: &LoadSharing) -> Option<String> {
    if !sharing.mean_output_torque_nm.is_finite() {
        return Some(format!("the mean output torque is {} N·m", sharing.mean_output_torque_nm));
    }
    sharing.stages.iter().find_map(|s| {
        let scalars = [("LSC", s.lsc), ("peak LSC", s.peak_lsc), ("nominal force", s.nominal_force_n)];
        if let Some((what, v)) = scalars.iter().find(|(_, v)| !v.is_finite()) {
            return Some(format!("the {what} of {} is {v}", s.name));
        }
        let per_star = [
            ("largest LSC", &s.star_max),
            ("smallest LSC", &s.star_min),
            ("mean force", &s.mean_force_n),
            ("largest force", &s.max_force_n),
        ];
        per_star.iter().find_map(|(what, values)| {
            values
                .iter()
                .position(|v| !v.is_finite())
                .map(|i| format!("the {what} of {} star {} is {}", s.name, i + 1, values[i]))
        })
    })
}

/// The first non-finite output of contact-model samples (`the stage 1 star 2 drive force at
/// t = 0.01 s`), or `None`.
pub fn contact_samples(samples: &[ContactSample]) -> Option<String> {
    samples.iter().find_map(|s| {
        let at = format!("at t = {} s", human_number(s.t_s));
        if !s.system_te_m.is_finite() {
            return Some(format!("the system transmission error {at} is {}", s.system_te_m));
        }
        s.meshes.iter().enumerate().find_map(|(m, out)| {
            let values = [
                ("drive force", out.drive_force_n),
                ("coast force", out.coast_force_n),
                ("contact-line length", out.drive_line_length_m),
                ("transmission error", out.transmission_error_m),
            ];
            values
                .iter()
                .find(|(_, v)| !v.is_finite())
                .map(|(what, v)| format!("the {what} of mesh {} {at} is {v}", m + 1))
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{ContactModel, ContactRun};
    use crate::model::preset;

    // A real result passes; each poisoned number is found and named by its quantity, stage or
    // mesh and star (the guard reads every field, so a missed one would pass here).
    #[test]
    fn the_first_non_finite_number_of_a_result_is_named() {
        let run = crate::PeriodicRun::new(&preset("paper").expect("preset")).expect("runs");
        assert_eq!(load_sharing(&run.sharing), None);
        let mut s = run.sharing.clone();
        s.stages[1].star_min[2] = f64::NAN;
        let what = load_sharing(&s).expect("found");
        assert!(what.starts_with("the smallest LSC of stage 2") && what.ends_with("star 3 is NaN"), "{what}");
        let mut s = run.sharing.clone();
        s.mean_output_torque_nm = f64::INFINITY;
        assert_eq!(load_sharing(&s).as_deref(), Some("the mean output torque is inf N·m"));

        let train = preset("paper").and_then(|p| p.validate()).expect("valid");
        let model = ContactModel::new(&train).expect("builds");
        let contact = ContactRun::quasi_static(&model, &[0.0, 1e-3]).expect("solves");
        assert_eq!(contact_samples(&contact.samples), None);
        let mut samples = contact.samples.clone();
        samples[1].meshes[4].coast_force_n = f64::NEG_INFINITY;
        assert_eq!(
            contact_samples(&samples).as_deref(),
            Some("the coast force of mesh 5 at t = 0.001 s is -inf")
        );
    }
}
