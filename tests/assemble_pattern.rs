//! The assembled pattern is the union of what the elements declare: no
//! stored entry of M, K_sparse and C is zero in all three (issue 18: the
//! old pattern added every 4 × 4 pair of a cable element and stored 1,770
//! zeros of 3,588 entries of the shipped case's M).

mod modal_support;

use gallop::assemble::LinearModel;
use gallop::mesh::NodeKind;
use gallop::model::Section;
use gallop::statics::StaticState;
use modal_support::*;

const SHIPPED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/meshes/three-span-section.toml"
);

/// The stored entries (CSC positions) that are exactly zero in M, K_sparse
/// and C alike.
fn zero_entries(model: &LinearModel) -> Vec<usize> {
    let (m, k, c) = (model.mass.val(), model.stiffness.val(), model.damping.val());
    (0..m.len())
        .filter(|&i| m[i] == 0.0 && k[i] == 0.0 && c[i] == 0.0)
        .collect()
}

/// The shipped case (inclined unequal spans, ice on span 2) at mean wind
/// `wind` (m/s) with `mass` ("averaged" or "lumped").
fn shipped(wind: f64, mass: &str) -> (Section, StaticState, LinearModel) {
    let text = std::fs::read_to_string(SHIPPED).unwrap();
    assert!(text.contains("speed = 15.0") && text.contains("[mesh]"));
    let text = text
        .replace("speed = 15.0", &format!("speed = {wind:?}"))
        .replace("[mesh]", &format!("[mesh]\nmass = \"{mass}\""));
    build_at(&text, SHIPPED)
}

#[test]
fn the_shipped_case_in_wind_stores_no_structural_zero() {
    for mass in ["averaged", "lumped"] {
        let (_, _, model) = shipped(15.0, mass);
        let zeros = zero_entries(&model).len();
        assert_eq!(zeros, 0, "{mass} mass: {zeros} zeros");
        // A chain of two-DOF nodes whose in-plane and out-of-plane motions
        // the interior elements do not couple: about 3 entries per row (the
        // DOF and its two neighbours of the same family), not 6.
        let per_row = model.pattern.nnz() as f64 / model.dof_count() as f64;
        assert!(per_row < 3.2, "{per_row} entries per row");
    }
}

#[test]
fn an_entry_zero_without_wind_is_filled_by_the_strings_swing() {
    // Calm, the strings hang in the spans' vertical planes and a clamp's
    // swing across the line has no component along an inclined chord: the
    // pattern still holds those couplings, because the same model is
    // refilled at every wind speed of a stability scan.
    let (_, _, mut model) = shipped(0.0, "averaged");
    let calm = zero_entries(&model);
    assert!(!calm.is_empty(), "the calm state has geometric zeros");
    let clamp = |d: usize| {
        matches!(
            model.mesh.nodes[model.mesh.dofs.node(d)].kind,
            NodeKind::Clamp { .. }
        )
    };
    let symbolic = model.pattern.symbolic().clone();
    let column = |p: usize| symbolic.col_ptr().partition_point(|&s| s <= p) - 1;
    for &p in &calm {
        let (i, j) = (symbolic.row_idx()[p], column(p));
        assert!(clamp(i) || clamp(j), "zero ({i}, {j}) away from the clamps");
    }
    let (windy_section, windy_state, _) = shipped(15.0, "averaged");
    model.refill(&windy_section, &windy_state);
    let (m, k) = (model.mass.val(), model.stiffness.val());
    for p in calm {
        assert!(
            m[p] != 0.0 || k[p] != 0.0,
            "entry {p} zero in calm and wind"
        );
    }
}
