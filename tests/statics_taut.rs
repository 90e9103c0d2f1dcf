//! Taut spans: an unstretched length at most the chord, the cable hanging by
//! its elastic stretch alone (as in Code_Aster's SSNL114 test).
//!
//! Reference: the elastic catenary of Irvine, *Cable Structures*, MIT Press
//! 1981, §1.4, eqs. (1.14)–(1.15) for the end of a cable of unstretched
//! length L0 hanging between supports l apart horizontally and h apart
//! vertically, written here in their textbook form and solved independently
//! of `gallop::statics` by nested bisection: for a trial H, V from the
//! height equation (h falls as V grows), then H from the span equation (l
//! grows with H).

use gallop::assemble::LinearModel;
use gallop::mesh::Family;
use gallop::modal::{self, ModalOptions, Symmetry};
use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};
use gallop::statics;
use gallop::transient::{Discard, Transient};

/// Drake ACSR (as meshes/single-span-300m.toml): kg/m, N.
const MASS: f64 = 1.628;
const EA: f64 = 3.28e7;
const G: f64 = 9.80665;

/// Irvine's end equations: (l, h) of the right end for (H, V, L0).
fn ends(h: f64, v: f64, l0: f64) -> (f64, f64) {
    let w = MASS * G;
    let weight = w * l0;
    let l = h * l0 / EA + (h / w) * ((v / h).asinh() - ((v - weight) / h).asinh());
    let rise = (weight * l0 / (2.0 * EA)) * (1.0 - 2.0 * v / weight)
        + (1.0 / w) * (h.hypot(weight - v) - h.hypot(v));
    (l, rise)
}

/// Root of a function increasing (`rising`) or falling on [lo, hi].
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, rising: bool) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == rising {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// (H, V_left) of the cable of length `l0` between supports `span` apart
/// horizontally and `rise` apart vertically.
fn closed_form(span: f64, rise: f64, l0: f64) -> (f64, f64) {
    let weight = MASS * G * l0;
    let v_of = |h: f64| {
        bisect(
            |v| ends(h, v, l0).1 - rise,
            -10.0 * weight - h,
            10.0 * weight + h,
            false,
        )
    };
    let h = bisect(|h| ends(h, v_of(h), l0).0 - span, 1.0, 0.05 * EA, true);
    (h, v_of(h))
}

/// Mid-chord sag below the chord, measured vertically, of the closed form.
fn closed_form_sag(span: f64, rise: f64, l0: f64) -> f64 {
    let (h, v) = closed_form(span, rise, l0);
    let w = MASS * G;
    // The point at s: the ends' formulas for a cable of length s.
    let at = |s: f64| {
        let x = h * s / EA + (h / w) * ((v / h).asinh() - ((v - w * s) / h).asinh());
        let z = (w * s * s / 2.0 - v * s) / EA + (h.hypot(w * s - v) - h.hypot(v)) / w;
        (x, z)
    };
    let s = bisect(|s| at(s).0 - 0.5 * span, 0.0, l0, true);
    0.5 * rise - at(s).1
}

fn case(span: f64, rise: f64, l0: f64) -> String {
    format!(
        r#"title = "taut span"
[conductor]
diameter = 0.02814
mass_per_length = {MASS}
ea = {EA}
[[support]]
x = 0.0
z = 30.0
kind = "dead-end"
[[support]]
x = {span}
z = {}
kind = "dead-end"
[tension]
unstretched_length = [{l0}]
[mesh]
elements_per_span = 100
"#,
        30.0 + rise
    )
}

fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// The first root above π of Irvine's equation for the symmetric in-plane
/// modes of a level span, tan(ω̄/2) = ω̄/2 − (4/λ²)(ω̄/2)³ with
/// ω̄ = ω l / √(H/m) (Irvine 1981, §3.3), by bisection on (π, 3π).
fn irvine_symmetric(lambda_sq: f64) -> f64 {
    let f = |w: f64| {
        let x = 0.5 * w;
        // sin − cos · (x − 4x³/λ²), free of tan's poles.
        x.sin() - x.cos() * (x - 4.0 * x * x * x / lambda_sq)
    };
    // f changes sign once on (π, 3π) for λ² > 0 (Irvine's Fig. 3.5).
    let (lo, hi) = (
        std::f64::consts::PI + 1e-9,
        3.0 * std::f64::consts::PI - 1e-9,
    );
    let rising = f(hi) > f(lo);
    bisect(f, lo, hi, rising)
}

/// Goal: on a level span 0.1 m shorter than its chord (H = 35.6 kN,
/// λ² = 16.6), the computed first out-of-plane mode is the taut string's
/// (1/2l)√(H/m) and the first in-plane symmetric mode Irvine's root for the
/// span's λ², each within 1e-3 (100 elements, the flat-sag theory;
/// measured 4.0e-4 and 1.3e-5); a stability scan
/// of the bare conductor (C_D = 1, no lift: aerodynamic damping only) finds
/// every mode stable; a free-vibration run with the step left out (RK4)
/// completes and swings at mid-span.
#[test]
fn a_taut_span_has_the_taut_string_modes_and_runs() {
    let (span, l0) = (300.0, 299.9);
    let text = case(span, 0.0, l0);
    let section = Section::from_toml(&text, "taut").unwrap();
    let state = statics::solve(&section).unwrap();
    let cat = state.spans[0].catenary;
    let model = LinearModel::new(&section, &state);
    let modes = modal::solve(&model, &ModalOptions::new(10)).unwrap();
    let first = |family: Family, symmetry: Symmetry| {
        (modes.modes.iter())
            .find(|m| (m.family, m.symmetry) == (family, symmetry))
            .unwrap()
    };
    let celerity = (cat.horizontal / MASS).sqrt();
    let string = celerity / (2.0 * span);
    let out = first(Family::OutOfPlane, Symmetry::Symmetric).frequency;
    let lambda_sq = cat.lambda_sq();
    let irvine = irvine_symmetric(lambda_sq) * celerity / span / std::f64::consts::TAU;
    let sym = first(Family::InPlane, Symmetry::Symmetric).frequency;
    println!(
        "H {:.1} N, λ² {lambda_sq:.4}: out-of-plane {out:.6} Hz vs {string:.6}; in-plane \
         symmetric {sym:.6} Hz vs {irvine:.6}",
        cat.horizontal
    );
    assert!(relative(out, string) < 1e-3);
    assert!(relative(sym, irvine) < 1e-3);

    let windy = format!("{text}[aero]\ncd = 1.0\ncl = 0.0\n[wind]\nspeed = 10.0\n");
    let windy = Section::from_toml(&windy, "taut, bare in wind").unwrap();
    let scan = Stability::prepare(windy, 0.0, StabilityOptions::default())
        .unwrap()
        .scan(&[0.0, 10.0, 20.0])
        .unwrap();
    for b in &scan.branches {
        assert!(
            b.onset_speed.is_none() && b.min_damping_ratio > 0.0,
            "mode {}",
            b.mode.index
        );
    }

    let run = format!("{text}[solver]\nscheme = \"rk4\"\nduration = 10.0\n");
    let mut t = Transient::prepare(Section::from_toml(&run, "taut run").unwrap()).unwrap();
    assert!(t.step_choice.is_some());
    let outcome = t.run(&mut Discard, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    let swing = (outcome.monitors[0].vertical.iter()).fold(0.0f64, |a, z| a.max(z.abs()));
    assert!(
        swing > 1e-3,
        "the half-sine start moves the mid-span ({swing} m)"
    );
}

/// Goal: H, V and the mid-chord sag of a level span exactly at its chord,
/// a level span 0.1 m shorter than its chord and an inclined span (30 m
/// rise) 0.05 m shorter than its chord all match the independently solved
/// elastic catenary to 1e-6 (relative; to 1e-6 of H for V of the level
/// spans, whose V is W/2 exactly).
#[test]
fn taut_spans_match_the_elastic_catenary() {
    for (span, rise, shortfall) in [(300.0, 0.0, 0.0), (300.0, 0.0, 0.1), (300.0, 30.0, 0.05)] {
        let chord = f64::hypot(span, rise);
        let l0 = chord - shortfall;
        let section = Section::from_toml(&case(span, rise, l0), "taut").unwrap();
        let state = statics::solve(&section).unwrap();
        let cat = state.spans[0].catenary;
        let (h, v) = closed_form(span, rise, l0);
        let sag = closed_form_sag(span, rise, l0);
        let what = format!("span {span} m, rise {rise} m, L0 = chord − {shortfall} m");
        assert!(
            relative(cat.horizontal, h) < 1e-6,
            "{what}: H {} vs {h}",
            cat.horizontal
        );
        assert!(
            (cat.vertical_left - v).abs() < 1e-6 * v.abs().max(1e-6 * h),
            "{what}: V {} vs {v}",
            cat.vertical_left
        );
        assert!(
            relative(state.spans[0].sag(), sag) < 1e-6,
            "{what}: sag {} vs {sag}",
            state.spans[0].sag()
        );
        // A taut span is stretched beyond its chord: H L0 / EA exceeds the
        // shortfall.
        assert!(cat.stretched_length() > chord, "{what}");
    }
}
