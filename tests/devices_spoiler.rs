//! Airflow spoilers (`[[spoiler]]`, issue 24, docs/bundles.md § Airflow
//! spoilers): a stretch of span whose nodes read their own coefficient
//! table.
//!
//! References: a spoiler over the whole span is, by definition, the case
//! with its table (the same static state to round-off, the same load);
//! for a partial one, Den Hartog's criterion (Den Hartog 1932; Blevins,
//! *Flow-Induced Vibration*, 2nd ed. 1990, ch. 4) with a coefficient
//! H(x) = dC_L/dα + C_D that varies along the span: an in-plane mode φ
//! carries the aerodynamic damping ½ρDU ∫ H φ_z² ds, so its onset scales
//! as 1 / ∫ H φ_z² ds. Both tables share C_D and C_L(0) = 0, so the static
//! state is the same with and without the spoiler, and
//! U_c(spoiler) / U_c(none) = H_b / (H_b + (H_s − H_b) w),
//! w = ∫_stretch φ_z² ds / ∫ φ_z² ds, from the mode shape of the span
//! without the spoiler.

mod stability_support;

use gallop::assemble::LinearModel;
use gallop::error::CaseError;
use gallop::load::{AeroLoad, Forcing};
use gallop::mesh::{DofKind, Family};
use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};
use stability_support::{level_span, sine_lift};

/// H_b = dC_L/dα + C_D of the span's table (C_D = 1, dC_L/dα = −2).
const BASE: (f64, f64) = (1.0, -2.0);
/// The spoiler's: dC_L/dα = −1.4, H_s = −0.4.
const SPOILED: (f64, f64) = (1.0, -1.4);
const ELEMENTS: usize = 60;

fn span_case(table: (f64, f64), spoilers: &[(f64, f64)]) -> String {
    let mut text = level_span(&sine_lift(table.0, table.1), ELEMENTS, 0.005, 0.0, 1.0);
    for (from, to) in spoilers {
        text += &format!(
            "[[spoiler]]\nspan = 1\nfrom = {from}\nto = {to}\n[spoiler.aero]\n{}\n",
            sine_lift(SPOILED.0, SPOILED.1)
        );
    }
    text
}

fn section(text: &str) -> Section {
    Section::from_toml(text, "spoiler test").expect("valid case")
}

/// Per branch (mode order), its onset (m/s) and damping ratios over
/// 0 … 40 m/s.
fn scan(text: &str) -> Vec<(Family, Option<f64>, Vec<f64>)> {
    let analysis = Stability::prepare(section(text), 0.0, StabilityOptions::default()).unwrap();
    let speeds: Vec<f64> = (0..=80).map(|i| 0.5 * i as f64).collect();
    let scan = analysis.scan(&speeds).unwrap();
    (scan.branches.into_iter())
        .map(|b| (b.mode.family, b.onset_speed, b.damping_ratio))
        .collect()
}

fn first_in_plane_onset(text: &str) -> f64 {
    let branches = scan(text);
    let (_, onset, _) = (branches.iter())
        .find(|(family, ..)| *family == Family::InPlane)
        .expect("an in-plane branch");
    onset.expect("the in-plane mode gallops")
}

/// Goal: the whole-span spoiler reproduces the case with its table: every
/// branch's damping ratio at every speed to 1e-12 and its onset to 1e-9
/// (the static states differ by the round-off of base + (spoiler − base)),
/// and the transient load at a velocity field to 1e-12 of its largest
/// entry.
#[test]
fn a_spoiler_over_the_whole_span_is_the_case_with_its_table() {
    let (spoiled, table) = (span_case(BASE, &[(0.0, 1.0)]), span_case(SPOILED, &[]));
    for ((fa, oa, za), (fb, ob, zb)) in scan(&spoiled).iter().zip(&scan(&table)) {
        assert_eq!(fa, fb);
        for (a, b) in za.iter().zip(zb) {
            assert!((a - b).abs() < 1e-12, "damping {a} vs {b}");
        }
        match (oa, ob) {
            (Some(a), Some(b)) => assert!(((a - b) / b).abs() < 1e-9, "onset {a} vs {b}"),
            (a, b) => assert_eq!(a, b),
        }
    }
    let loads = [spoiled, table].map(|text| {
        let mut s = section(&text);
        s.wind.as_mut().unwrap().speed = 12.0;
        let state = gallop::statics::solve(&s).unwrap();
        let model = LinearModel::new(&s, &state);
        let mut load = AeroLoad::new(&s, &state, &model.mesh).unwrap();
        let n = model.dof_count();
        let v: Vec<f64> = (0..n).map(|i| 0.3 * (0.37 * i as f64).sin()).collect();
        let mut f = vec![0.0; n];
        load.force(0.0, &vec![0.0; n], &v, &mut f);
        f
    });
    let scale = loads[1].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let error = (loads[0].iter().zip(&loads[1])).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        scale > 0.1 && error < 1e-12 * scale,
        "{error:e} of {scale:e}"
    );
}

/// w = ∫_stretches φ_z² ds / ∫ φ_z² ds of the first in-plane mode of the
/// span without spoilers, the stretches cut exactly at their fractions of
/// the span (φ linear between nodes, 64 points per element).
fn modal_weight(stretches: &[(f64, f64)]) -> f64 {
    let s = section(&span_case(BASE, &[]));
    let state = gallop::statics::solve(&s).unwrap();
    let model = LinearModel::new(&s, &state);
    let modes = gallop::modal::solve(&model, &gallop::modal::ModalOptions::new(6)).unwrap();
    let i = (modes.modes.iter())
        .position(|m| m.family == Family::InPlane)
        .unwrap();
    let mesh = &model.mesh;
    let phi = |k: usize| (mesh.dofs.dof(k, DofKind::InPlane)).map_or(0.0, |d| modes.shapes[(d, i)]);
    let (x0, x1) = (mesh.nodes[0].x, mesh.nodes[mesh.nodes.len() - 1].x);
    let (mut inside, mut all) = (0.0, 0.0);
    for k in 0..mesh.nodes.len() - 1 {
        let (a, b) = (&mesh.nodes[k], &mesh.nodes[k + 1]);
        let ds = ((b.x - a.x).powi(2) + (b.z - a.z).powi(2)).sqrt() / 64.0;
        for p in 0..64 {
            let t = (p as f64 + 0.5) / 64.0;
            let value = ((1.0 - t) * phi(k) + t * phi(k + 1)).powi(2) * ds;
            let fraction = ((1.0 - t) * a.x + t * b.x - x0) / (x1 - x0);
            all += value;
            if stretches
                .iter()
                .any(|(f, to)| (*f..*to).contains(&fraction))
            {
                inside += value;
            }
        }
    }
    inside / all
}

/// Goal: the onset with a stretch at mid-span and with two stretches at the
/// ends (half the span each way) against Den Hartog's modal weighting,
/// within 1 % (the closed form's own tolerance in
/// `stability_den_hartog.rs`; what the FE adds is the coupling of the
/// in-plane modes through the non-uniform damping and the edge nodes'
/// blend). Both lie between the bare table's onset and the whole-span
/// spoiler's, and the stretch at the mode's antinode moves it more.
#[test]
fn a_partial_spoiler_moves_the_onset_by_its_modal_weight() {
    let bare = first_in_plane_onset(&span_case(BASE, &[]));
    let whole = first_in_plane_onset(&span_case(BASE, &[(0.0, 1.0)]));
    let (hb, hs) = (BASE.0 + BASE.1, SPOILED.0 + SPOILED.1);
    let mut onsets = Vec::new();
    for stretches in [vec![(0.25, 0.75)], vec![(0.0, 0.25), (0.75, 1.0)]] {
        let w = modal_weight(&stretches);
        let expected = bare * hb / (hb + (hs - hb) * w);
        let fe = first_in_plane_onset(&span_case(BASE, &stretches));
        eprintln!(
            "stretches {stretches:?}: w = {w:.4}, onset {fe:.4} m/s, Den Hartog {expected:.4} \
             m/s ({:+.2e}); bare {bare:.4}, whole span {whole:.4}",
            fe / expected - 1.0
        );
        assert!(
            ((fe - expected) / expected).abs() < 0.01,
            "{fe} vs {expected}"
        );
        assert!(bare < fe && fe < whole, "{bare} < {fe} < {whole}");
        onsets.push(fe);
    }
    assert!(onsets[0] > onsets[1], "mid-span {onsets:?}");
}

fn key(text: &str) -> String {
    match Section::from_toml(text, "spoiler test") {
        Err(CaseError::Invalid { key, .. }) | Err(CaseError::Parse { key: Some(key), .. }) => key,
        other => panic!("{other:?}"),
    }
}

/// Bad `[[spoiler]]` tables name their key.
#[test]
fn bad_spoilers_name_their_key() {
    let one = |from: f64, to: f64, aero: &str| {
        level_span(&sine_lift(1.0, -2.0), ELEMENTS, 0.005, 0.0, 1.0)
            + &format!("[[spoiler]]\nspan = 1\nfrom = {from}\nto = {to}\naero = {aero}\n")
    };
    let table = "{ cd = 1.0, cl = 0.0 }";
    assert_eq!(key(&one(0.5, 0.505, table)), "spoiler[1].to");
    assert_eq!(key(&one(-0.1, 0.5, table)), "spoiler[1].from");
    assert_eq!(key(&one(0.2, 0.5, "{ cd = 1.0 }")), "spoiler[1].aero.cl");
    assert_eq!(
        key(&one(0.2, 0.5, "\"no-such-table.toml\"")),
        "spoiler[1].aero"
    );
    let two = one(0.2, 0.5, table)
        + "[[spoiler]]\nspan = 1\nfrom = 0.5\nto = 0.8\naero = { cd = 1.0, cl = 0.0 }\n";
    assert_eq!(key(&two), "spoiler[2].from");
    let twisted =
        one(0.2, 0.5, table).replacen("ea = 3.28e7", "ea = 3.28e7\ntorsional_stiffness = 100.0", 1);
    assert_eq!(key(&twisted), "spoiler[1]");
    let wrong_span = one(0.2, 0.5, table).replacen("span = 1\nfrom", "span = 2\nfrom", 1);
    assert_eq!(key(&wrong_span), "spoiler[1].span");
}
