//! MODEL.md §11, oracle O7: the eigen-structure of equally spaced star trains, with soft,
//! distinct supports so that no accidental degeneracy hides the symmetry classes.

use epicyclic::assembly::{assemble, System};
use epicyclic::modal::{ModalAnalysis, ModeClass};
use epicyclic::model::{preset, GearTrain, TrainSpec};

/// The O7 support set: K_r = 1e9, 2e9, 3e9, 4e9 and K_z = 1.5e9, 2.5e9, 3.5e9, 4.5e9 N/m for
/// ring, small star, large star, sun. Five stars need z_p2 = z_S = 60 to fit (coaxial stars kept).
fn o7_spec(stars: u32) -> TrainSpec {
    let mut spec = preset("paper").expect("preset");
    spec.stars = stars;
    if stars == 5 {
        spec.teeth.large_star = 60;
        spec.teeth.sun = 60;
    }
    let s = &mut spec.supports;
    for (support, radial, axial) in [
        (&mut s.ring, 1e9, 1.5e9),
        (&mut s.small_star, 2e9, 2.5e9),
        (&mut s.large_star, 3e9, 3.5e9),
        (&mut s.sun, 4e9, 4.5e9),
    ] {
        support.radial_n_per_m = radial;
        support.axial_n_per_m = Some(axial);
    }
    spec
}

fn analyse(stars: u32) -> (GearTrain, System, ModalAnalysis) {
    let train = o7_spec(stars).validate().expect("valid O7 model");
    let system = assemble(&train).expect("assembles");
    let analysis = ModalAnalysis::new(&system).expect("modal analysis");
    (train, system, analysis)
}

/// (number of groups, modes per group) of one class; panics if the class mixes multiplicities.
fn class_structure(analysis: &ModalAnalysis, class: ModeClass) -> (usize, usize) {
    let groups: Vec<usize> =
        analysis.groups.iter().filter(|g| g.class == class).map(|g| g.multiplicity).collect();
    let multiplicity = groups.first().copied().unwrap_or(0);
    assert!(groups.iter().all(|&m| m == multiplicity), "{class:?} groups of mixed multiplicity: {groups:?}");
    (groups.len(), multiplicity)
}

fn check_o7(stars: u32, planet: (usize, usize)) {
    let (_, system, analysis) = analyse(stars);
    let n = stars as usize;
    assert_eq!(analysis.modes.len(), 8 + 8 * n, "total modes");
    assert_eq!(system.dof_count(), 8 + 8 * n);
    assert_eq!(
        class_structure(&analysis, ModeClass::RotationalAxial),
        (10, 1),
        "simple rotational–axial modes"
    );
    assert_eq!(
        class_structure(&analysis, ModeClass::Translational),
        (8, 2),
        "degenerate translational pairs"
    );
    assert_eq!(class_structure(&analysis, ModeClass::StarOnly), (2, n), "groups of N star-only modes");
    assert_eq!(class_structure(&analysis, ModeClass::Planet), planet, "planet modes");
    assert_eq!(class_structure(&analysis, ModeClass::Mixed), (0, 0), "no unclassified modes");
}

#[test]
fn three_stars_have_ten_rotational_eight_translational_pairs_and_no_planet_modes() {
    check_o7(3, (0, 0));
}

#[test]
fn four_stars_add_six_simple_planet_modes() {
    check_o7(4, (6, 1));
}

#[test]
fn five_stars_add_six_double_planet_modes() {
    check_o7(5, (6, 2));
}

#[test]
fn star_only_modes_sit_exactly_at_the_star_support_frequencies() {
    // Each star body moves perpendicular to its line of action and strains only its own radial
    // support: ω = √(K_r / m). The eigenvalue error of a backward-stable solver is about
    // n ε ω_max², i.e. ≈ 40 ε (ω_max/ω)² ≈ 1e-12 relative here; 1e-10 leaves a wide margin.
    for stars in [3, 4, 5] {
        let (train, _, analysis) = analyse(stars);
        let mut expected = [
            (2e9 / train.small_stars[0].mass.mass_kg).sqrt(),
            (3e9 / train.large_stars[0].mass.mass_kg).sqrt(),
        ];
        expected.sort_by(f64::total_cmp);
        let found: Vec<f64> = analysis
            .groups
            .iter()
            .filter(|g| g.class == ModeClass::StarOnly)
            .map(|g| g.natural_frequency_rad_per_s)
            .collect();
        assert_eq!(found.len(), 2);
        for (f, e) in found.iter().zip(expected) {
            assert!((f / e - 1.0).abs() < 1e-10, "N = {stars}: {f} rad/s vs √(K/m) = {e} rad/s");
        }
    }
}

#[test]
fn o7_groups_are_well_separated_from_each_other() {
    // The classification relies on grouping at 1e-9: make sure no two distinct groups lie
    // within 1e-6 of each other (so the counts above are not an accident of the tolerance), and
    // that the members of each degenerate group agree far better than 1e-9.
    for stars in [3, 4, 5] {
        let (_, _, analysis) = analyse(stars);
        for pair in analysis.groups.windows(2) {
            let (a, b) = (pair[0].natural_frequency_rad_per_s, pair[1].natural_frequency_rad_per_s);
            assert!((b - a) / b > 1e-6, "N = {stars}: groups at {a} and {b} rad/s nearly coincide");
        }
        for g in &analysis.groups {
            let members = &analysis.modes[g.first_mode..g.first_mode + g.multiplicity];
            let spread = members
                .iter()
                .map(|m| (m.natural_frequency_rad_per_s / g.natural_frequency_rad_per_s - 1.0).abs());
            assert!(spread.fold(0.0, f64::max) < 1e-11);
        }
    }
}

#[test]
fn central_members_are_still_in_planet_and_star_only_modes() {
    // By symmetry the central shares of these classes are exactly zero; what is left is
    // eigenvector round-off squared (≈ 1e-25), far below the 1e-9 classification threshold.
    for stars in [4, 5] {
        let (_, _, analysis) = analyse(stars);
        for m in analysis.modes.iter().filter(|m| matches!(m.class, ModeClass::Planet | ModeClass::StarOnly))
        {
            assert!(
                m.motion.central_rotational_axial + m.motion.central_translational < 1e-20,
                "mode {}",
                m.index
            );
        }
        for m in analysis.modes.iter().filter(|m| m.class == ModeClass::StarOnly) {
            assert!(
                m.energy.supports > 1.0 - 1e-12,
                "star-only mode {} strains more than its supports",
                m.index
            );
        }
    }
}
