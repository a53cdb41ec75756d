use epicyclic::assembly::assemble;
use epicyclic::model::{preset, AnchorMode};
#[test]
fn scratch() {
    for a in [AnchorMode::SunAnchored, AnchorMode::RingAnchored, AnchorMode::PaperCompat] {
        let mut spec = preset("paper").unwrap();
        spec.anchor = a;
        let s = assemble(&spec.validate().unwrap()).unwrap();
        let n = s.dof_count();
        let mut cnt = 0;
        for i in 0..n { for j in 0..n { if s.stiffness.get(i,j).to_bits()!=s.stiffness.get(j,i).to_bits() {cnt+=1; if cnt<6 {println!("{i} {j} {:e} {:e}", s.stiffness.get(i,j), s.stiffness.get(j,i));}}}}
        println!("{a:?} K asym {:e} count {cnt} max {:e}; C asym {:e}", s.stiffness.asymmetry(), s.stiffness.max_abs(), s.damping.asymmetry());
    }
}
