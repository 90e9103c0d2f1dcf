//! The design galloping ellipses against values computed by hand for three
//! spans (the arithmetic is written beside each value), and the geometry of
//! an ellipse's outline. Rules: issue 23's table, as Matt Pewsey's galloping
//! module (2019) and the EPRI Orange Book's eq. 4.5-16 (via
//! Jon-Knapp/EE522 `reference.py`) state them; docs/ellipses.md.

use gallop::design::ellipses::{cigre_amplitude, ellipse, Ellipse, Method, SpanData, FOOT};

const TOL: f64 = 1e-8;

fn close(what: &str, got: f64, want: f64) {
    assert!(
        (got - want).abs() <= TOL * want.abs().max(1.0),
        "{what}: got {got}, hand value {want}"
    );
}

/// The hand values of one span: (major, minor, offset B, tilt in degrees)
/// per rule, in the order cigre, aeso, rea, toye.
struct Hand {
    span: SpanData,
    rules: [(f64, f64, f64, f64); 4],
}

fn check(h: &Hand) {
    for (m, &(major, minor, offset, tilt_deg)) in Method::ALL.iter().zip(&h.rules) {
        let e = ellipse(*m, &h.span);
        let name = m.name();
        close(&format!("{name} major"), e.major, major);
        close(&format!("{name} amplitude"), e.amplitude, major);
        close(&format!("{name} minor"), e.minor, minor);
        close(&format!("{name} offset"), e.offset, offset);
        close(&format!("{name} tilt"), e.tilt.to_degrees(), tilt_deg);
        assert_eq!(e.mirrored, *m == Method::Aeso, "{name} mirrored");
    }
}

#[test]
fn span_a_300_m_level_calm() {
    // L = 300 m, f = 6.0 m, D = 0.03 m, no wind (swing 0).
    // CIGRE: 8f/(50D) = 48/1.5 = 32; ln 32 = 3.465735903;
    //   A = 80 · 0.03 · 3.465735903 = 8.317766167; minor 0.4 A = 3.327106467;
    //   B = 0.3 A = 2.495329850.
    // AESO: minor 0.2 A = 1.663553233; B = 0.25 A = 2.079441542; tilt ±5°.
    // REA: major 1.25 · 6 + 0.3048 = 7.8048; minor 0.4 · 7.8048 = 3.12192;
    //   B = 0.25 · 6 = 1.5; tilt −0/2 = 0.
    // Toye: a = √(150² + 6²) = √22536 = 150.119952038;
    //   L + 8f²/(3L) − 2a = 300 + 288/900 − 300.239904076 = 0.080095923;
    //   (3a/8) · 0.080095923 = 56.294982014 · 0.080095923 = 4.508998560;
    //   major = √4.508998560 + 0.3048 = 2.123440265 + 0.3048 = 2.428240265;
    //   minor = 1.104 · √(2.428240265 − 0.3048) = 1.104 · 1.457202789 = 1.608751992;
    //   B = 0.2 · 2.428240265 = 0.485648053.
    check(&Hand {
        span: SpanData {
            sag: 6.0,
            diameter: 0.03,
            bundle: false,
            length: 300.0,
            swing: 0.0,
        },
        rules: [
            (8.317766167, 3.327106467, 2.495329850, 0.0),
            (8.317766167, 1.663553233, 2.079441542, 5.0),
            (7.8048, 3.12192, 1.5, 0.0),
            (2.428240265, 1.608751992, 0.4856480531, 0.0),
        ],
    });
}

#[test]
fn span_b_400_m_drake_blown_20_deg() {
    // L = 400 m, f = 12.0 m, D = 0.02814 m (Drake), swing 20° downwind.
    // CIGRE: 8f/(50D) = 96/1.407 = 68.23027719; ln = 4.222888413;
    //   A = 80 · 0.02814 · 4.222888413 = 2.2512 · 4.222888413 = 9.506566396;
    //   minor 3.802626558; B = 2.851969919.
    // AESO: minor 1.901313279; B = 2.376641599.
    // REA: major 15 + 0.3048 = 15.3048; minor 6.12192; B = 3; tilt −20/2 = −10°
    //   (upper end upwind: the in-plane "up" of the blown span leans upwind).
    // Toye: a = √(200² + 144) = 200.359676582; slack = 400 + 1152/1200 − 400.719353164
    //   = 0.240646836; (3a/8) · slack = 75.134878718 · 0.240646836 = 18.080970850;
    //   major = 4.252172486 + 0.3048 = 4.556972486; minor = 1.104 · √4.252172486
    //   = 1.104 · 2.062079650 = 2.276535934; B = 0.911394497.
    check(&Hand {
        span: SpanData {
            sag: 12.0,
            diameter: 0.02814,
            bundle: false,
            length: 400.0,
            swing: 20f64.to_radians(),
        },
        rules: [
            (9.506566396, 3.802626558, 2.851969919, 0.0),
            (9.506566396, 1.901313279, 2.376641599, 5.0),
            (15.3048, 6.12192, 3.0, -10.0),
            (4.556972486, 2.276535934, 0.9113944973, -10.0),
        ],
    });
}

#[test]
fn span_c_150_m_blown_upwind() {
    // L = 150 m, f = 2.5 m, D = 0.035 m, swing −10° (wind toward −y).
    // CIGRE: 8f/(50D) = 20/1.75 = 11.42857143; ln = 2.436116486;
    //   A = 2.8 · 2.436116486 = 6.821126160; minor 2.728450464; B = 2.046337848.
    // AESO: minor 1.364225232; B = 1.705281540.
    // REA: major 3.125 + 0.3048 = 3.4298; minor 1.37192; B = 0.625; tilt +5°.
    // Toye: a = √(75² + 6.25) = 75.041655099; slack = 150 + 50/450 − 150.083310198
    //   = 0.027800913; (3a/8) · slack = 28.140620662 · 0.027800913 = 0.782334949;
    //   major = 0.884497003 + 0.3048 = 1.189297003; minor = 1.104 · √0.884497003
    //   = 1.104 · 0.940477008 = 1.038286617; B = 0.237859401.
    check(&Hand {
        span: SpanData {
            sag: 2.5,
            diameter: 0.035,
            bundle: false,
            length: 150.0,
            swing: (-10f64).to_radians(),
        },
        rules: [
            (6.82112616, 2.728450464, 2.046337848, 0.0),
            (6.82112616, 1.364225232, 1.70528154, 5.0),
            (3.4298, 1.37192, 0.625, 5.0),
            (1.189297003, 1.038286617, 0.2378594007, 5.0),
        ],
    });
}

#[test]
fn cigre_amplitude_is_zero_below_the_fit() {
    // f = 0.1 m, D = 0.03 m: 8f/(50D) = 0.8/1.5 < 1, ln < 0: outside the data.
    assert_eq!(cigre_amplitude(0.1, 0.03), 0.0);
    // At 8f = 50D exactly the fit is zero; just above it, positive.
    assert!(cigre_amplitude(50.0 * 0.03 / 8.0 * 1.01, 0.03) > 0.0);
}

#[test]
fn rules_in_feet_give_the_metric_constants() {
    // REA in feet: major = 1.25 f + 1 ft; Toye: minor = 2 √(major − 1) in
    // feet. The metric 1.104 is 2 √0.3048 = 1.10418 to 0.02 %.
    assert_eq!(FOOT, 0.3048);
    assert!((2.0 * FOOT.sqrt() - 1.104).abs() / 1.104 < 2e-4);
}

#[test]
fn the_outline_reaches_b_below_the_conductor() {
    // An untilted ellipse: its lowest point is B below the conductor, its
    // highest major − B above; its widest ±minor/2 at the centre's height.
    let e = Ellipse {
        method: Method::Cigre,
        amplitude: 10.0,
        major: 10.0,
        minor: 4.0,
        offset: 3.0,
        tilt: 0.0,
        mirrored: false,
    };
    let pts = e.outline([1.0, 20.0], 1.0, 720);
    let lowest = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let highest = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let widest = pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    close("lowest", lowest, 17.0);
    close("highest", highest, 27.0);
    close("widest", widest, 3.0);
    assert_eq!(e.centre(1.0), [0.0, 2.0]);
    // Tilted by +30°, the centre moves downwind (+y) along the major axis.
    let t = Ellipse {
        tilt: 30f64.to_radians(),
        ..e
    };
    let [cy, cz] = t.centre(1.0);
    close("tilted centre y", cy, 2.0 * 0.5);
    close("tilted centre z", cz, 2.0 * 3f64.sqrt() / 2.0);
    let [my, _] = t.centre(-1.0);
    close("mirrored centre y", my, -1.0);
}
