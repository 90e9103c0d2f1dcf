//! The per-half-wave 3-DOF section model of `tests/torsion_support/section.rs`
//! (issue 21, validation 3's independent reference) against analytic answers:
//!
//! - without the moment (C_M = C_M' = 0) and without sway coupling, the
//!   plunge onset is Den Hartog's U_c = 4mζω / (−ρDH), H = C_D + C_L'
//!   (J. P. Den Hartog, AIEE Trans. 51, 1932; docs/aerodynamics.md), and the
//!   plunge growth rate is −c/(2m) with c = 2mζω + ½ρDU·H;
//! - a twist alone with C_M' > 0 and R = 0 diverges where its stiffness
//!   GJk² − ½ρD²U²C_M' vanishes: U_d = √(2GJk² / (ρD²C_M')) (static
//!   torsional divergence, e.g. Blevins, Flow-Induced Vibration, 1990, ch. 4:
//!   the aerodynamic stiffness cancels the structural one);
//! - a twist alone with C_M' < 0 and R > 0 gallops in torsion where its
//!   damping 2ζIω_ϑ + ½ρD²U·R·C_M' vanishes: U_t = 4ζIω_ϑ / (−ρD²RC_M');
//! - a coupled plunge–twist case, Den Hartog-stable (C_D + C_L' > 0) with
//!   C_M' > 0 and no structural damping (issue 21, validation 3): its onset
//!   from the dense eigenvalues equals the one from the Routh–Hurwitz
//!   conditions of the quartic det(Mλ² + Cλ + K), written out by hand below,
//!   and lies below the divergence speed; without C_M' it has no onset.

mod torsion_support;

use torsion_support::section::{growth_rate, onset_speed, Aero, Structure};

/// A 200 m span of an iced conductor at 25 kN, first half-wave
/// (illustrative numbers of the size of issue 21's LGJ-400 example).
fn structure(damping: f64) -> Structure {
    Structure {
        mass: 2.0,
        polar_inertia: 5.0e-4,
        tension: 25_000.0,
        torsional_stiffness: 101.0,
        span: 200.0,
        half_waves: 1,
        damping_ratio: [damping; 3],
    }
}

fn aero() -> Aero {
    Aero {
        diameter: 0.05,
        rotation_radius: 0.025,
        air_density: 1.25,
        ..Aero::default()
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn without_the_moment_the_plunge_onset_is_den_hartogs() {
    let s = structure(0.005);
    let a = Aero {
        cd: 1.0,
        cl_slope: -3.0, // H = C_D + C_L' = −2
        ..aero()
    };
    let h = a.cd + a.cl_slope;
    let omega = s.frequencies()[1];
    let expected = 4.0 * s.mass * 0.005 * omega / (-a.air_density * a.diameter * h);
    let onset = onset_speed(&s, &a, 20.0, 400).expect("H < 0 gallops");
    assert!(relative(onset, expected) < 1e-8, "{onset} vs {expected}");
    // Above the onset, the plunge root's real part is −c/(2m).
    let u = 1.5 * expected;
    let c = 2.0 * s.mass * 0.005 * omega + 0.5 * a.air_density * a.diameter * u * h;
    let rate = growth_rate(&s, &a, u);
    assert!(relative(rate, -c / (2.0 * s.mass)) < 1e-9, "{rate}");
}

#[test]
fn a_twist_with_positive_moment_slope_diverges_at_the_analytic_speed() {
    let s = structure(0.005);
    let a = Aero {
        cd: 1.0,
        cm_slope: 0.3,
        rotation_radius: 0.0,
        ..aero()
    };
    let k2 = s.wavenumber().powi(2);
    let expected = (2.0 * s.torsional_stiffness * k2
        / (a.air_density * a.diameter.powi(2) * a.cm_slope))
        .sqrt();
    let onset = onset_speed(&s, &a, 40.0, 400).expect("C_M' > 0 diverges");
    assert!(relative(onset, expected) < 1e-8, "{onset} vs {expected}");
}

#[test]
fn a_twist_with_negative_moment_slope_gallops_at_the_analytic_speed() {
    let s = structure(0.005);
    let a = Aero {
        cm_slope: -0.5,
        ..aero()
    };
    let omega = s.frequencies()[2];
    let expected = 4.0 * 0.005 * s.polar_inertia * omega
        / (-a.air_density * a.diameter.powi(2) * a.rotation_radius * a.cm_slope);
    let onset = onset_speed(&s, &a, 400.0, 400).expect("C_M' < 0 with R > 0 gallops");
    assert!(relative(onset, expected) < 1e-8, "{onset} vs {expected}");
}

/// Whether det(Mλ² + Cλ + K) of the plunge–twist pair (rows z, ϑ) has all
/// roots in the open left half-plane, by the Routh–Hurwitz conditions of
/// the quartic a4λ⁴ + a3λ³ + a2λ² + a1λ + a0. Written from the equations
/// of docs/torsion.md, not from the section module.
fn hurwitz_stable(s: &Structure, a: &Aero, u: f64) -> bool {
    let k2 = s.wavenumber().powi(2);
    let (m, i) = (s.mass, s.polar_inertia);
    let (d, r) = (a.diameter, a.rotation_radius);
    let q = 0.5 * a.air_density * d * u;
    let plunge = a.cl_slope + a.cd;
    let (czz, czt) = (q * plunge, -q * r * plunge);
    let (ctz, ctt) = (-q * d * a.cm_slope, q * r * d * a.cm_slope);
    let (kzz, kzt) = (s.tension * k2, q * u * a.cl_slope);
    let ktt = s.torsional_stiffness * k2 - q * u * d * a.cm_slope;
    let a4 = m * i;
    let a3 = m * ctt + i * czz;
    let a2 = m * ktt + czz * ctt + i * kzz - czt * ctz;
    let a1 = czz * ktt + kzz * ctt - czt * 0.0 - kzt * ctz;
    let a0 = kzz * ktt;
    let d2 = a3 * a2 - a4 * a1;
    let d3 = a1 * d2 - a3 * a3 * a0;
    a3 > 0.0 && a1 > 0.0 && a0 > 0.0 && d2 > 0.0 && d3 > 0.0
}

#[test]
fn twist_driven_onset_of_a_den_hartog_stable_section_matches_routh_hurwitz() {
    let s = structure(0.0);
    // C_L = C_D' = C_M = 0 keep sway out of the plunge–twist pair.
    let a = Aero {
        cd: 1.2,
        cl_slope: -0.5, // H = 0.7 > 0: Den Hartog-stable
        cm_slope: 0.3,
        ..aero()
    };
    assert!(a.cd + a.cl_slope > 0.0);
    let onset = onset_speed(&s, &a, 40.0, 800).expect("the twist makes it gallop");
    // Routh–Hurwitz: scan and bisect on the hand-written criterion.
    let (mut lo, mut hi) = (0.0, 0.0);
    for k in 1..=4000 {
        let u = 0.01 * k as f64;
        if !hurwitz_stable(&s, &a, u) {
            hi = u;
            break;
        }
        lo = u;
    }
    assert!(hi > 0.0, "Routh–Hurwitz finds no onset below 40 m/s");
    while hi - lo > 1e-11 * hi {
        let mid = 0.5 * (lo + hi);
        if hurwitz_stable(&s, &a, mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!(relative(onset, hi) < 1e-6, "{onset} vs Routh–Hurwitz {hi}");
    // A flutter, below the static divergence of the twist alone.
    let k2 = s.wavenumber().powi(2);
    let divergence = (2.0 * s.torsional_stiffness * k2
        / (a.air_density * a.diameter.powi(2) * a.cm_slope))
        .sqrt();
    assert!(
        onset < 0.99 * divergence,
        "{onset} vs divergence {divergence}"
    );
    // The same section without the moment (the 2-DOF model) never gallops.
    let no_moment = Aero { cm_slope: 0.0, ..a };
    assert_eq!(onset_speed(&s, &no_moment, 40.0, 800), None);
}
