use epicyclic::model::{preset, ErrorsSpec};
#[test]
fn scratch() {
    for (e, eb, a) in [(6.0, 6.0, 6.0), (6.0,0.0,0.0), (0.0,0.0,6.0), (12.0,3.0,6.0)] {
        let mut spec = preset("paper").unwrap();
        spec.errors = ErrorsSpec::zero();
        spec.supports.sun.radial_n_per_m = 0.0;
        spec.supports.sun.axial_n_per_m = Some(2e13);
        spec.errors.sun.eccentricity_um = e; spec.errors.sun.runout_um = eb; spec.errors.sun.installation_um = a;
        spec.errors.sun.eccentricity_phase_rad = 0.5; spec.errors.sun.installation_phase_rad = 0.5;
        let run = epicyclic::PeriodicRun::new(&spec).unwrap();
        for s in &run.sharing.stages { println!("sun {e} {eb} {a}: {:e} {:e}", s.lsc-1.0, s.star_min.iter().cloned().fold(9.0,f64::min)-1.0); }
        let mut spec = preset("paper").unwrap();
        spec.errors = ErrorsSpec::zero();
        spec.supports.ring.radial_n_per_m = 0.0;
        spec.supports.ring.axial_n_per_m = Some(1e13);
        spec.errors.ring.eccentricity_um = e; spec.errors.ring.runout_um = eb; spec.errors.ring.installation_um = a;
        spec.errors.ring.eccentricity_phase_rad = 0.5; spec.errors.ring.installation_phase_rad = 0.5;
        let run = epicyclic::PeriodicRun::new(&spec).unwrap();
        for s in &run.sharing.stages { println!("ring {e} {eb} {a}: {:e} {:e}", s.lsc-1.0, s.star_min.iter().cloned().fold(9.0,f64::min)-1.0); }
    }
}
