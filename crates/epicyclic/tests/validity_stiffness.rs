//! The mesh-stiffness validity warning (MONTECARLO.md §3.3, issue 12 "What to build" 2): a stage
//! whose mesh stiffness exceeds twice the ISO 6336 c_γα·b estimate of its own geometry is warned
//! about, naming the stage's field, both stiffnesses, the ratio and what to use instead.

use epicyclic::gear::Flank;
use epicyclic::model::{preset, GearTrain};
use epicyclic::validity::{stiffness_warnings, STIFFNESS_RATIO_LIMIT};

fn train(name: &str, sets: &[String]) -> GearTrain {
    preset(name).and_then(|s| s.with_assignments(sets)).and_then(|s| s.validate()).expect("valid")
}

// The paper's Table 2 (2e10 / 1e10 N/m) is 10.7× and 5.82× the ISO estimate of its 80 mm face
// width: both stages are warned about, with the ratio of the two numbers the library computes.
#[test]
fn the_paper_stiffness_is_warned_about_with_the_iso_estimate() {
    let t = train("paper", &[]);
    let w = stiffness_warnings(&t);
    assert_eq!(w.len(), 2, "{w:?}");
    for (k, text) in w.iter().enumerate() {
        let stage = &t.stages[k];
        let ratio = stage.stiffness_n_per_m / stage.iso(Flank::Drive).k_n_per_m;
        // three significant digits, as the message rounds
        let scale = 10f64.powi(2 - ratio.log10().floor() as i32);
        let shown = format!("is {}× the ISO 6336 estimate", (ratio * scale).round() / scale);
        assert!(text.starts_with(&format!("stage{}.mesh_stiffness_n_per_m = ", k + 1)), "{text}");
        assert!(text.contains(&shown), "{text} lacks {shown}");
        for advice in ["--preset realistic", "stiffness_mean = \"Iso6336\"", "epicyclic stiffness", "N/m"] {
            assert!(text.contains(advice), "{text} lacks {advice}");
        }
    }
    assert!(w[0].contains("2e10 N/m") && w[1].contains("1e10 N/m"), "{w:?}");
}

// Both sides of the threshold: a stage-1 stiffness at 1.99× its ISO estimate is not warned
// about, at 2.01× it is (stage 2 set to its ISO value, so it stays silent); the realistic preset
// (ISO means) gives no warning.
#[test]
fn the_threshold_is_twice_the_iso_estimate() {
    let iso = |t: &GearTrain, k: usize| t.stages[k].iso(Flank::Drive).k_n_per_m;
    let base = train("paper", &[]);
    let set = |f: f64| {
        vec![
            format!("stage1.mesh_stiffness_n_per_m={}", f * iso(&base, 0)),
            format!("stage2.mesh_stiffness_n_per_m={}", iso(&base, 1)),
        ]
    };
    let below = STIFFNESS_RATIO_LIMIT - 0.01;
    assert!(stiffness_warnings(&train("paper", &set(below))).is_empty());
    let above = stiffness_warnings(&train("paper", &set(STIFFNESS_RATIO_LIMIT + 0.01)));
    assert_eq!(above.len(), 1, "{above:?}");
    assert!(above[0].starts_with("stage1.") && above[0].contains("is 2.01× the ISO"), "{above:?}");
    assert!(stiffness_warnings(&train("realistic", &[])).is_empty());
}
