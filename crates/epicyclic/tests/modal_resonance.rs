//! The Campbell-style resonance map: excitation orders from the kinematics of MODEL.md §1.1 and
//! crossing speeds ω_r = order · Ω_I.

use epicyclic::assembly::assemble;
use epicyclic::modal::{train_excitations, ExcitationKind, ModalAnalysis, ResonanceMap};
use epicyclic::model::preset;
use std::f64::consts::TAU;

#[test]
fn excitation_frequencies_at_17_rpm_match_the_kinematics() {
    // §1.1: f_I = 0.28333, f_p = 1.13333, |f_S| = 2.26667 Hz; f_m1 = 45.333, f_m2 = 90.667 Hz.
    // The orders are exact small rationals, so only the printed rounding (5e-6 Hz) matters.
    let train = preset("paper").expect("preset").validate().expect("valid");
    let system = assemble(&train).expect("assembles");
    let excitations = train_excitations(&train, &system, 3, 3);
    let f_input = train.input_speed_rad_per_s / TAU;
    let hz = |name: &str| {
        let e = excitations.iter().find(|e| e.name == name).unwrap_or_else(|| panic!("no excitation {name}"));
        e.order * f_input
    };
    for (name, f) in [
        ("ring 1×", 0.283333),
        ("stars 1×", 1.133333),
        ("sun 1×", 2.266667),
        ("mesh 1 1×", 45.333333),
        ("mesh 2 1×", 90.666667),
    ] {
        assert!((hz(name) - f).abs() < 5e-6, "{name}: {} Hz vs {f} Hz", hz(name));
    }
    assert!((hz("mesh 2 3×") - 3.0 * 90.666667).abs() < 2e-5);
    assert_eq!(excitations.len(), 3 * 3 + 2 * 3);
    let meshes = excitations.iter().filter(|e| matches!(e.kind, ExcitationKind::Mesh { .. })).count();
    assert_eq!(meshes, 6);
}

#[test]
fn crossings_lie_on_both_lines_and_inside_the_speed_range() {
    // At a crossing the excitation line and the natural frequency coincide: order Ω = ω to
    // round-off (1e-12 relative); every crossing below the top speed is listed, none above.
    let train = preset("paper").expect("preset").validate().expect("valid");
    let system = assemble(&train).expect("assembles");
    let analysis = ModalAnalysis::new(&system).expect("modal");
    let excitations = train_excitations(&train, &system, 3, 3);
    let top = 500.0 * TAU / 60.0;
    let map = ResonanceMap::new(&analysis, excitations, train.input_speed_rad_per_s, top).expect("map");
    assert!(!map.crossings.is_empty());
    for c in &map.crossings {
        let e = &map.excitations[c.excitation];
        assert!((e.order * c.speed_rad_per_s / c.natural_frequency_rad_per_s - 1.0).abs() < 1e-12);
        assert!(c.speed_rad_per_s > 0.0 && c.speed_rad_per_s <= top);
    }
    assert!(map.crossings.windows(2).all(|p| p[0].speed_rad_per_s <= p[1].speed_rad_per_s));
    let expected: usize = map
        .excitations
        .iter()
        .map(|e| map.natural_frequencies_rad_per_s.iter().filter(|&&w| w / e.order <= top).count())
        .sum();
    assert_eq!(map.crossings.len(), expected);
    // The lowest mode (1594.47 Hz) meets the 1× stage-2 mesh line (order z_S·8 = 320) at
    // 60·1594.47/320 = 298.96 r/min.
    let first =
        map.crossings.iter().find(|c| map.excitations[c.excitation].name == "mesh 2 1×").expect("crossing");
    assert!((first.speed_rad_per_s * 60.0 / TAU - 298.96).abs() < 0.01);
}
