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

use gallop::modal::{self, ModalOptions};
use gallop::model::Section;
use gallop::statics;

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
        assert!(relative(cat.horizontal, h) < 1e-6, "{what}: H {} vs {h}", cat.horizontal);
        assert!(
            (cat.vertical_left - v).abs() < 1e-6 * v.abs().max(1e-6 * h),
            "{what}: V {} vs {v}",
            cat.vertical_left
        );
        assert!(relative(state.spans[0].sag(), sag) < 1e-6, "{what}: sag {} vs {sag}", state.spans[0].sag());
        // A taut span is stretched beyond its chord: H L0 / EA exceeds the
        // shortfall.
        assert!(cat.stretched_length() > chord, "{what}");
    }
}
