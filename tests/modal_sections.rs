//! Multi-span sections: how the suspension strings couple the spans.
//!
//! Reference: Irvine, *Cable Structures*, MIT Press 1981, ch. 3 (single-span
//! frequencies; the condensed additional tension h of each span) and Irvine &
//! Caughey (1974), Proc. R. Soc. Lond. A 341, 299–315. A string's
//! longitudinal swing moves the ends of the two spans it joins, so it couples
//! their h; its stiffness (P + m g/2)/L decides how strongly:
//! - L → 0: the clamps are fixed and every span vibrates as a single span
//!   between dead-ends;
//! - L → ∞: the clamps move freely along the line, so h must be equal on
//!   both sides of every string; two equal spans moving in opposite phase
//!   then keep h = 0 and vibrate at the taut-string value π/l · √(H/m);
//! - equal spans: each single-span symmetric in-plane frequency becomes a
//!   cluster of N in-plane symmetric modes (one of them, all spans in phase,
//!   exactly the single-span value); the antisymmetric ones, which do not
//!   stretch the span, repeat N times exactly.
//!
//! Level spans, conductor 1.6 kg/m, EA 1e8 N, H 25 kN (sag/span ≈ 1/50).

mod modal_support;

use gallop::assemble::LinearModel;
use gallop::mesh::Family;
use gallop::modal::{self, Method, ModalOptions, Modes, Symmetry};
use gallop::model::damping::DampingModel;
use modal_support::*;

const MASS: f64 = 1.6;
const EA: f64 = 1e8;
const H: f64 = 25_000.0;

fn solve(model: &LinearModel, count: usize, method: Method) -> Modes {
    let mut options = ModalOptions::new(count);
    options.method = method;
    modal::solve(model, &options).expect("modes")
}

fn section(spans: &[f64], string: (f64, f64), elements: usize) -> LinearModel {
    build(&level_case(spans, string, MASS, EA, H, elements)).2
}

fn omegas(modes: &Modes) -> Vec<f64> {
    modes.modes.iter().map(|m| m.omega).collect()
}

#[test]
fn very_short_strings_make_the_spans_independent() {
    let spans = [200.0, 250.0, 300.0];
    // 1 µm strings: about 4e9 N/m against EA/L_e = 4e5 N/m.
    let coupled = omegas(&solve(&section(&spans, (1e-6, 1.0), 50), 12, Method::Dense));
    let mut single: Vec<f64> = spans
        .iter()
        .flat_map(|&l| omegas(&solve(&section(&[l], (0.0, 0.0), 50), 12, Method::Dense)))
        .collect();
    single.sort_by(f64::total_cmp);
    for (i, (c, s)) in coupled.iter().zip(&single).enumerate() {
        assert!(
            (c / s - 1.0).abs() < 1e-4,
            "mode {}: section {c} vs single span {s}",
            i + 1
        );
    }
}

/// The lowest in-plane symmetric frequency of two equal 250 m spans joined by
/// a string of length `l` (m) and 1 kg.
fn opposite_phase_symmetric(l: f64) -> f64 {
    let modes = solve(&section(&[250.0, 250.0], (l, 1.0), 50), 8, Method::Dense);
    modes
        .modes
        .iter()
        .find(|m| m.family == Family::InPlane && m.symmetry == Symmetry::Symmetric)
        .expect("an in-plane symmetric mode")
        .omega
}

#[test]
fn very_long_strings_free_the_longitudinal_coupling() {
    // The taut-string value of the same discretisation: the lowest
    // out-of-plane frequency of one span between dead-ends.
    let single = solve(&section(&[250.0], (0.0, 0.0), 50), 8, Method::Dense);
    let string = single.modes[0].omega;
    assert_eq!(single.modes[0].family, Family::OutOfPlane);
    let irvine = single
        .modes
        .iter()
        .find(|m| m.family == Family::InPlane && m.symmetry == Symmetry::Symmetric)
        .unwrap()
        .omega;
    assert!(
        irvine > 2.5 * string,
        "λ² is large: the symmetric mode is stiffened"
    );
    let gaps: Vec<f64> = [10.0, 100.0, 1000.0]
        .iter()
        .map(|&l| opposite_phase_symmetric(l) / string - 1.0)
        .collect();
    // The pendulum stiffness falls as 1/L, and so does its share of the
    // gap: gap(L) = g∞ + c/L gives (g₁₀ − g₁₀₀₀)/(g₁₀₀ − g₁₀₀₀) = 11. What
    // is left, g∞, is the conductor's longitudinal inertia that a free
    // clamp still has to move (the stretch relieved by the clamp's swing,
    // of order the sag ratio times the transverse motion): a fraction of a
    // percent below the taut-string value. Measured: gaps −1.34e-3,
    // −3.12e-3, −3.30e-3, ratio 11.0 (without the longitudinal inertia the
    // gaps fell to 0 as 1/L).
    let ratio = (gaps[0] - gaps[2]) / (gaps[1] - gaps[2]);
    assert!((ratio - 11.0).abs() < 0.5, "{gaps:?}: ratio {ratio}");
    assert!(gaps[2] < 0.0 && gaps[2] > -5e-3, "{gaps:?}");
    // The in-phase mode keeps u = 0 by symmetry: the single-span value.
    let modes = solve(
        &section(&[250.0, 250.0], (1000.0, 1.0), 50),
        16,
        Method::Dense,
    );
    assert!(modes
        .modes
        .iter()
        .any(|m| m.family == Family::InPlane && (m.omega / irvine - 1.0).abs() < 1e-9));
}

#[test]
fn equal_spans_cluster_symmetric_and_repeat_antisymmetric_modes() {
    let n = 4;
    let single = solve(&section(&[250.0], (0.0, 0.0), 50), 8, Method::Dense);
    let find = |family, symmetry| {
        single
            .modes
            .iter()
            .find(|m| m.family == family && m.symmetry == symmetry)
            .unwrap()
            .omega
    };
    let string = find(Family::OutOfPlane, Symmetry::Symmetric);
    let symmetric = find(Family::InPlane, Symmetry::Symmetric);
    let antisymmetric = find(Family::InPlane, Symmetry::Antisymmetric);

    let model = section(&vec![250.0; n], (3.0, 80.0), 50);
    assert!(model.dof_count() > modal::DENSE_LIMIT);
    let sparse = solve(&model, 24, Method::Auto);
    let dense = solve(&model, 24, Method::Dense);
    let info = sparse.info.expect("the sparse solver ran");
    println!("block Lanczos: {info:?}");
    for (s, d) in sparse.eigenvalues.iter().zip(&dense.eigenvalues) {
        assert!((s / d - 1.0).abs() < 1e-8, "sparse {s} vs dense {d}");
    }
    let cluster: Vec<f64> = sparse
        .modes
        .iter()
        .filter(|m| m.family == Family::InPlane && m.symmetry == Symmetry::Symmetric)
        .map(|m| m.omega)
        .filter(|&w| w > 0.999 * string && w < 1.000_001 * symmetric)
        .collect();
    assert_eq!(cluster.len(), n, "{cluster:?}");
    assert!(
        (cluster[n - 1] / symmetric - 1.0).abs() < 1e-9,
        "in-phase mode {} vs {symmetric}",
        cluster[n - 1]
    );
    // At the antisymmetric frequency: the n in-plane copies (no stretch, the
    // clamps at rest) and the one out-of-plane combination whose end forces
    // cancel at every clamp (n unknowns, n − 1 clamps), the same taut-string
    // frequency. In that degenerate space the solver's basis is arbitrary,
    // so each vector's family is not; the sum of their in-plane energy
    // shares is basis-invariant, and it is n.
    let copies: Vec<_> = sparse
        .modes
        .iter()
        .filter(|m| (m.omega / antisymmetric - 1.0).abs() < 1e-9)
        .collect();
    assert_eq!(copies.len(), n + 1, "antisymmetric copies");
    let in_plane: f64 = copies.iter().map(|m| m.in_plane_share).sum();
    assert!(
        (in_plane - n as f64).abs() < 1e-6,
        "in-plane share of the copies {in_plane}"
    );
}

const SHIPPED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/meshes/three-span-section.toml"
);

/// The shipped three-span case (inclined, unequal spans, ice on span 2, a
/// mean wind swinging the spans) at `elements` per span, with the wind speed
/// replaced by `wind` (m/s) if given.
fn shipped(
    elements: usize,
    wind: Option<f64>,
) -> (
    gallop::model::Section,
    gallop::statics::StaticState,
    LinearModel,
) {
    let mut text = std::fs::read_to_string(SHIPPED).unwrap();
    assert!(text.contains("elements_per_span = 100") && text.contains("speed = 15.0"));
    text = text.replace(
        "elements_per_span = 100",
        &format!("elements_per_span = {elements}"),
    );
    if let Some(speed) = wind {
        text = text.replace("speed = 15.0", &format!("speed = {speed:?}"));
    }
    build_at(&text, SHIPPED)
}

fn shipped_three_span(elements: usize) -> LinearModel {
    shipped(elements, None).2
}

/// ‖A‖ of the largest absolute entry.
fn max_abs(a: faer::MatRef<'_, f64>) -> f64 {
    a.col_iter()
        .flat_map(|c| c.iter().copied())
        .fold(0.0, |m, x| m.max(x.abs()))
}

#[test]
fn sparse_modes_agree_with_dense_and_are_m_orthonormal() {
    let model = shipped_three_span(60);
    let sparse = solve(&model, 20, Method::Lanczos);
    let dense = solve(&model, 20, Method::Dense);
    for (s, d) in sparse.eigenvalues.iter().zip(&dense.eigenvalues) {
        assert!((s / d - 1.0).abs() < 1e-8, "sparse {s} vs dense {d}");
    }
    let (k, m) = modal::dense::dense_matrices(&model);
    let phi = &sparse.shapes;
    let gram = phi.transpose() * &m * phi;
    let identity = faer::Mat::<f64>::identity(20, 20);
    let n = model.dof_count() as f64;
    let orthogonality = max_abs((&gram - &identity).as_ref());
    assert!(
        orthogonality < 100.0 * f64::EPSILON * n.sqrt(),
        "ΦᵀMΦ − I: {orthogonality:e}"
    );
    let stiffness = phi.transpose() * &k * phi;
    for (i, lambda) in sparse.eigenvalues.iter().enumerate() {
        let rayleigh = stiffness[(i, i)];
        assert!(
            (rayleigh / lambda - 1.0).abs() < 1e-10,
            "mode {}: Rayleigh {rayleigh} vs {lambda}",
            i + 1
        );
        for j in 0..i {
            assert!(
                stiffness[(i, j)].abs() < 1e-10 * lambda,
                "K-orthogonality {i} {j}"
            );
        }
    }
}

#[test]
fn matrices_are_symmetric_with_one_span_term_per_span() {
    // Without wind, so that the out-of-plane modes keep all their stiffness
    // in K_sparse (a leaning string gives its w a chord-wise component).
    let model = shipped(20, Some(0.0)).2;
    let (k, m) = (model.stiffness.to_dense(), model.mass.to_dense());
    assert_eq!(max_abs((&k - k.transpose()).as_ref()), 0.0);
    assert_eq!(max_abs((&m - m.transpose()).as_ref()), 0.0);
    // Column j of U touches only DOFs of span j's nodes.
    let mesh = &model.mesh;
    for j in 0..mesh.spans.len() {
        for i in 0..model.dof_count() {
            if model.lowrank[(i, j)] != 0.0 {
                assert!(mesh.spans[j].nodes.contains(&mesh.dofs.node(i)));
            }
        }
    }
    // Damping (modal model, the default): every one of the lowest 20 modes,
    // in-plane symmetric ones (stiffness partly in U Uᵀ) included, gets
    // exactly the case's ratio, φᵀCφ / 2ω with the whole dense C.
    let mut model = model;
    let modes = solve(&model, 20, Method::Auto);
    damp_modally(&mut model, &modes);
    let c = modal::dense::dense_damping(&model);
    for (k, mode) in modes.modes.iter().enumerate() {
        let phi = modes.shapes.col(k);
        let zeta = (phi.transpose() * &c * phi) / (2.0 * mode.omega);
        assert!((zeta / 0.005 - 1.0).abs() < 1e-9, "ζ{} = {zeta}", k + 1);
    }
}

#[test]
fn refill_for_a_new_static_state_matches_a_fresh_assembly() {
    let (section, iced, mut model) = shipped(30, None);
    // The same section with every span heavier than the iced span 2 and
    // blown across: other tensions, swings (both ways) and span planes.
    let lengths: Vec<f64> = iced
        .spans
        .iter()
        .map(|s| s.catenary.unstretched_length)
        .collect();
    let heavier: Vec<[f64; 2]> = (0..section.span_count())
        .map(|_| {
            let w = section.weight_per_length(1, true);
            [0.3 * w, -1.2 * w]
        })
        .collect();
    let state = gallop::statics::solve_with(&section, &lengths, &heavier).unwrap();
    let before = model.stiffness.val().to_vec();
    model.refill(&section, &state);
    let fresh = LinearModel::new(&section, &state);
    assert_ne!(before, model.stiffness.val());
    assert_eq!(model.stiffness.val(), fresh.stiffness.val());
    assert_eq!(model.mass.val(), fresh.mass.val());
    assert_eq!(
        max_abs((model.lowrank.to_dense() - fresh.lowrank.to_dense()).as_ref()),
        0.0
    );
}

#[test]
fn sturm_count_matches_the_dense_spectrum_and_guards_multiplicities() {
    // Six equal spans: the antisymmetric in-plane frequency repeats six
    // times, more than the default block of four.
    let model = section(&[250.0; 6], (3.0, 80.0), 40);
    let dense = solve(&model, 40, Method::Dense);
    let lambda = &dense.eigenvalues;
    for i in [0, 5, 17, 30] {
        let between = 0.5 * (lambda[i] + lambda[i + 1]);
        if lambda[i + 1] > lambda[i] * (1.0 + 1e-6) {
            let below = modal::operator::count_below(&model, between).unwrap();
            assert_eq!(below, i + 1, "eigenvalues below {between}");
        }
    }
    let sparse = solve(&model, 40, Method::Lanczos);
    println!("block Lanczos: {:?}", sparse.info);
    for (s, d) in sparse.eigenvalues.iter().zip(lambda) {
        assert!((s / d - 1.0).abs() < 1e-8, "sparse {s} vs dense {d}");
    }
}

#[test]
fn single_vector_lanczos_still_resolves_exact_pairs() {
    // One span: the antisymmetric in-plane and out-of-plane modes coincide
    // exactly (v and w are uncoupled with identical matrices), so a Krylov
    // space of one vector holds one direction of each pair in exact
    // arithmetic. With full reorthogonalisation round-off brings in the other
    // one; were it missed, the Sturm check would double the block. Either
    // way every copy must be there.
    let model = section(&[250.0], (0.0, 0.0), 300);
    let dense = solve(&model, 10, Method::Dense);
    let pairs = dense
        .eigenvalues
        .windows(2)
        .filter(|w| (w[1] / w[0] - 1.0).abs() < 1e-9)
        .count();
    assert!(pairs >= 2, "the spectrum has exact pairs");
    let mut options = ModalOptions::new(10);
    options.method = Method::Lanczos;
    options.lanczos.block = 1;
    let sparse = modal::solve(&model, &options).unwrap();
    println!("{:?}", sparse.info);
    for (s, d) in sparse.eigenvalues.iter().zip(&dense.eigenvalues) {
        assert!((s / d - 1.0).abs() < 1e-8, "sparse {s} vs dense {d}");
    }
}

#[test]
fn a_blown_span_vibrates_as_its_windless_twin_turned_about_the_chord() {
    // A level span between dead-ends under a uniform load q = (q_y, q_z)
    // hangs in the plane of its chord and q; turned about the chord it is the
    // span under a vertical load |q|. Same lengths, same mass: same modes.
    let (section, state, _) = build(&level_case(&[250.0], (0.0, 0.0), MASS, EA, H, 60));
    let lengths = [state.spans[0].catenary.unstretched_length];
    let w = section.weight_per_length(0, false);
    let (qy, qz) = (0.6 * w, -0.8 * w);
    let q = qy.hypot(qz);
    let solve_for = |load: [f64; 2]| {
        let state = gallop::statics::solve_with(&section, &lengths, &[load]).unwrap();
        solve(&LinearModel::new(&section, &state), 12, Method::Dense)
    };
    let (blown, upright) = (solve_for([qy, qz]), solve_for([0.0, -q]));
    for (b, u) in blown.modes.iter().zip(&upright.modes) {
        assert!(
            (b.omega / u.omega - 1.0).abs() < 1e-10,
            "{} vs {}",
            b.omega,
            u.omega
        );
        // Exact pairs (in-plane and out-of-plane antisymmetric) come in
        // either order: match the class among equal frequencies.
        let twin = upright.modes.iter().any(|t| {
            (t.family, t.symmetry) == (b.family, b.symmetry)
                && (t.omega / b.omega - 1.0).abs() < 1e-10
        });
        assert!(
            twin,
            "mode {} ({:?} {:?}) has no twin",
            b.index, b.family, b.symmetry
        );
    }
}

#[test]
fn the_integrators_structure_applies_the_full_stiffness_and_damping() {
    let mut model = shipped_three_span(20);
    let modes = solve(&model, 10, Method::Auto);
    damp_modally(&mut model, &modes);
    let structure = model.structure();
    let n = model.dof_count();
    let q: Vec<f64> = (0..n).map(|i| ((i * 7 % 11) as f64 - 5.0) * 1e-3).collect();
    let v: Vec<f64> = (0..n).map(|i| ((i * 3 % 5) as f64 - 2.0) * 1e-2).collect();
    let mut out = vec![0.0; n];
    let mut scratch = vec![0.0; structure.scratch_len()];
    structure.internal_force(&q, &v, &mut scratch, &mut out);
    let (k, _) = modal::dense::dense_matrices(&model);
    let c = modal::dense::dense_damping(&model);
    let qm = faer::Mat::from_fn(n, 1, |i, _| q[i]);
    let vm = faer::Mat::from_fn(n, 1, |i, _| v[i]);
    let expected = &k * &qm + &c * &vm;
    let scale = max_abs(expected.as_ref());
    for (i, f) in out.iter().enumerate() {
        assert!((f - expected[(i, 0)]).abs() < 1e-12 * scale, "DOF {i}");
    }
}

#[test]
fn a_section_in_mean_wind_keeps_orthonormal_frames_and_sparse_dense_agreement() {
    let (section, state, model) = shipped(60, Some(25.0));
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    for (j, span) in model.mesh.spans.iter().enumerate() {
        // Blown towards +y, each plane turns about the line: its normal,
        // +y without wind, tilts up.
        assert!(
            span.out_of_plane[2] > 0.05,
            "span {j} plane not swung: {:?}",
            span.out_of_plane
        );
        let e = [span.chord, span.in_plane, span.out_of_plane];
        for a in 0..3 {
            for b in 0..3 {
                let expected = if a == b { 1.0 } else { 0.0 };
                assert!((dot(e[a], e[b]) - expected).abs() < 1e-12, "span {j} frame");
            }
        }
    }
    for p in &model.mesh.pendulums {
        let support = &section.supports[p.support];
        let clamp = state.supports[p.support].clamp;
        let string = [clamp[0] - support.x, clamp[1], clamp[2] - support.z];
        // The clamp's DOF directions: its swings u and w.
        let [u, w] = model.mesh.translation_axes(p.node);
        assert!(clamp[1] > 0.0, "the string leans downwind");
        for direction in [u, w] {
            assert!(dot(direction, string).abs() < 1e-12 * dot(string, string).sqrt());
        }
        assert!(dot(u, w).abs() < 1e-12);
    }
    let sparse = solve(&model, 20, Method::Lanczos);
    let dense = solve(&model, 20, Method::Dense);
    for (s, d) in sparse.eigenvalues.iter().zip(&dense.eigenvalues) {
        assert!((s / d - 1.0).abs() < 1e-8, "sparse {s} vs dense {d}");
    }
}

/// Gives `model` the default modal damping, 0.005 on each of `modes`.
fn damp_modally(model: &mut LinearModel, modes: &Modes) {
    let damping = modal::damping_for(
        model,
        modes,
        0.005,
        &DampingModel::default(),
        modes.modes.len(),
    );
    model.set_damping(damping);
}
