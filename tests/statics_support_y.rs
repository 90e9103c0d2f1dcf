//! `support.y`: a line whose supports all stand at y = Y is the line at
//! y = 0 moved by Y across (the equations do not depend on where the line
//! stands): the same tensions, swings and modes, every point moved by Y.
//! Reference: translation invariance of the section's equilibrium.

use gallop::assemble::LinearModel;
use gallop::mesh::Mesh;
use gallop::modal::{self, ModalOptions};
use gallop::model::Section;
use gallop::statics;

const GOOD: &str = include_str!("../meshes/three-span-section.toml");
/// m.
const Y: f64 = 7.5;

fn section(text: &str) -> Section {
    let mut s = Section::from_toml(text, "meshes/three-span-section.toml").expect("valid case");
    s.elements_per_span = 20;
    s
}

#[test]
fn a_line_moved_across_keeps_its_statics_and_modes() {
    let at_zero = section(GOOD);
    let moved = section(&GOOD.replace("\nz = ", &format!("\ny = {Y}\nz = ")));
    assert!(moved.supports.iter().all(|s| s.y == Y));
    let (a, b) = (
        statics::solve(&at_zero).unwrap(),
        statics::solve(&moved).unwrap(),
    );
    for (sa, sb) in a.supports.iter().zip(&b.supports) {
        assert!(
            (sb.clamp[1] - sa.clamp[1] - Y).abs() < 1e-9,
            "{sa:?} {sb:?}"
        );
        assert!((sb.clamp[0] - sa.clamp[0]).abs() < 1e-9);
        assert!((sb.clamp[2] - sa.clamp[2]).abs() < 1e-9);
        assert!((sb.swing_transverse - sa.swing_transverse).abs() < 1e-9);
    }
    for (pa, pb) in a.spans.iter().zip(&b.spans) {
        let (ha, hb) = (pa.catenary.horizontal, pb.catenary.horizontal);
        assert!((hb / ha - 1.0).abs() < 1e-10, "H {ha} vs {hb}");
        let (qa, qb) = (pa.point(100.0), pb.point(100.0));
        assert!((qb.y - qa.y - Y).abs() < 1e-9 && (qb.z - qa.z).abs() < 1e-9);
    }
    let (ma, mb) = (Mesh::new(&at_zero, &a), Mesh::new(&moved, &b));
    for (na, nb) in ma.nodes.iter().zip(&mb.nodes) {
        assert!((nb.y - na.y - Y).abs() < 1e-9);
    }
    let options = ModalOptions::new(8);
    let modes = |s: &Section, st| modal::solve(&LinearModel::new(s, st), &options).unwrap();
    for (fa, fb) in modes(&at_zero, &a)
        .modes
        .iter()
        .zip(&modes(&moved, &b).modes)
    {
        assert!(
            (fb.omega / fa.omega - 1.0).abs() < 1e-9,
            "{} vs {}",
            fa.omega,
            fb.omega
        );
        assert_eq!(fa.family, fb.family);
    }
}
