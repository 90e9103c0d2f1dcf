//! The least static clearance of a span to the ground against answers
//! found without the search: a level ground under a level span (the sag),
//! a sloping ground (where the catenary's slope dz/dx = (ws − V)/H equals
//! the ground's, Irvine 1981 §1.4), and a hill (a brute-force scan of the
//! profile against the hill's two faces, written here).

use gallop::design::clearance::ground_clearance;
use gallop::model::clearance::Ground;
use gallop::model::Section;
use gallop::statics::{self, SpanState};

/// The shipped 300 m level Drake span (supports at z = 30 m, x = 0 and 300 m).
fn drake() -> SpanState {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/single-span-300m.toml");
    let section = Section::from_file(std::path::Path::new(path)).unwrap();
    statics::solve(&section).unwrap().spans[0]
}

#[test]
fn level_ground_under_a_level_span_is_the_sag_below_the_supports() {
    let span = drake();
    let c = ground_clearance(&span, &Ground::Level(12.0));
    let want = 30.0 - span.sag() - 12.0;
    assert!((c.distance - want).abs() < 1e-9, "{} vs {want}", c.distance);
    assert!((c.at[0] - 150.0).abs() < 1e-3, "at x = {}", c.at[0]);
    assert_eq!(c.ground_z, 12.0);
}

#[test]
fn a_conductor_below_the_ground_has_a_negative_clearance() {
    let span = drake();
    let c = ground_clearance(&span, &Ground::Level(25.0));
    assert!((c.distance - (30.0 - span.sag() - 25.0)).abs() < 1e-9);
    assert!(c.distance < 0.0);
}

#[test]
fn sloping_ground_is_nearest_where_the_cable_is_parallel_to_it() {
    let span = drake();
    // Ground z = 5.5 + 0.05 x, from x = −10 to 310 m.
    let (a, b) = (5.5, 0.05);
    let ground = Ground::Profile(vec![[-10.0, a - 10.0 * b], [310.0, a + 310.0 * b]]);
    let c = ground_clearance(&span, &ground);
    // dz/dx = (w s − V)/H = b at s* = (V + b H)/w; the distance from that
    // point to the line z = a + b x is (z − a − b x)/√(1 + b²).
    let cat = span.catenary;
    let s = (cat.vertical_left + b * cat.horizontal) / cat.weight_per_length;
    let p = span.point(s);
    let want = (p.z - a - b * p.x) / (1.0 + b * b).sqrt();
    assert!((c.distance - want).abs() < 1e-8, "{} vs {want}", c.distance);
    assert!((c.at[0] - p.x).abs() < 1e-2, "x {} vs {}", c.at[0], p.x);
    // Nearer than the vertical clearance there (the ground slopes).
    assert!(c.distance < c.at[2] - c.ground_z);
}

#[test]
fn a_hill_under_the_span_matches_a_brute_force_scan() {
    let span = drake();
    // A ridge at x = 120 m, z = 18 m, falling to z = 0 at both supports.
    let hill = [[0.0, 0.0], [120.0, 18.0], [300.0, 0.0]];
    let c = ground_clearance(&span, &Ground::Profile(hill.to_vec()));
    // Every 1.5 mm of cable against both faces of the ridge.
    let face = |x: f64, z: f64, p: [f64; 2], q: [f64; 2]| {
        let (dx, dz) = (q[0] - p[0], q[1] - p[1]);
        let t = (((x - p[0]) * dx + (z - p[1]) * dz) / (dx * dx + dz * dz)).clamp(0.0, 1.0);
        (x - p[0] - t * dx).hypot(z - p[1] - t * dz)
    };
    let n = 200_000;
    let l0 = span.catenary.unstretched_length;
    let scan = (0..=n)
        .map(|k| {
            let p = span.point(l0 * k as f64 / n as f64);
            face(p.x, p.z, hill[0], hill[1]).min(face(p.x, p.z, hill[1], hill[2]))
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        c.distance <= scan + 1e-12,
        "{} above the scan's {scan}",
        c.distance
    );
    assert!(scan - c.distance < 1e-6, "{} vs scan {scan}", c.distance);
}
