//! Static clearances: the least distance from a conductor's static
//! profile to the ground surface z = g(x) (the same across the line, so
//! that distance is measured in the (x, z) plane), and the least 3-D
//! distance between two wires' profiles in the same span; each with where
//! it occurs.

use crate::model::clearance::Ground;
use crate::statics::SpanState;

/// Profile points sampled per span before the least one is refined.
const SAMPLES: usize = 2000;
/// Golden-section steps of the refinement (each shrinks the bracket by 0.618).
const REFINE_STEPS: usize = 80;
/// Samples of each profile in the wire-to-wire search: the outer search
/// along the first wire and, for each of its points, the inner search for
/// the nearest point of the second.
const PAIR_SAMPLES: usize = 400;

/// The least value of `f` on [0, `length`] and where: `samples` + 1
/// equally spaced samples, the least one's neighbours bracket the minimum,
/// golden-section search refines it (f unimodal in that bracket).
pub fn least(f: impl Fn(f64) -> f64, length: f64, samples: usize) -> (f64, f64) {
    let step = length / samples as f64;
    let k = (0..=samples)
        .map(|k| (k, f(k as f64 * step)))
        .fold(
            (0, f64::INFINITY),
            |best, (k, d)| if d < best.1 { (k, d) } else { best },
        )
        .0;
    let (mut lo, mut hi) = (
        (k as f64 - 1.0).max(0.0) * step,
        ((k + 1) as f64 * step).min(length),
    );
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..REFINE_STEPS {
        let (a, b) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        if f(a) <= f(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    let t = 0.5 * (lo + hi);
    (t, f(t))
}

/// The least distance between two wires' static profiles in one span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WireClearance {
    /// m, the least 3-D distance between the two profiles.
    pub distance: f64,
    /// m, global (x, y, z) of the first wire's closest point.
    pub at_a: [f64; 3],
    /// m, global (x, y, z) of the second wire's closest point.
    pub at_b: [f64; 3],
}

/// The least 3-D distance between the profiles of spans `a` and `b` (two
/// wires' spans between the same towers), over both curves: not only at
/// equal x, so it is never larger than the distance across the line at
/// any x.
pub fn wire_clearance(a: &SpanState, b: &SpanState) -> WireClearance {
    let point = |span: &SpanState, s: f64| {
        let p = span.point(s);
        [p.x, p.y, p.z]
    };
    let distance = |p: [f64; 3], q: [f64; 3]| {
        let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
    };
    let (la, lb) = (a.catenary.unstretched_length, b.catenary.unstretched_length);
    let nearest_on_b = |p: [f64; 3]| least(|s| distance(p, point(b, s)), lb, PAIR_SAMPLES);
    let (sa, d) = least(|s| nearest_on_b(point(a, s)).1, la, PAIR_SAMPLES);
    let at_a = point(a, sa);
    let (sb, _) = nearest_on_b(at_a);
    WireClearance {
        distance: d,
        at_a,
        at_b: point(b, sb),
    }
}

/// The least clearance of one span to the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundClearance {
    /// m, the distance from the conductor to the ground, negative where
    /// the conductor is below it.
    pub distance: f64,
    /// m, global (x, y, z) of the conductor's point closest to the ground.
    pub at: [f64; 3],
    /// m, the ground's height below that point.
    pub ground_z: f64,
}

/// m, the distance from (x, z) to the segment a–b of the (x, z) plane.
pub fn segment_distance(x: f64, z: f64, [a, b]: [[f64; 2]; 2]) -> f64 {
    let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
    let t = (((x - a[0]) * dx + (z - a[1]) * dz) / (dx * dx + dz * dz)).clamp(0.0, 1.0);
    (x - a[0] - t * dx).hypot(z - a[1] - t * dz)
}

/// The least clearance of `span` to `ground`.
pub fn ground_clearance(span: &SpanState, ground: &Ground) -> GroundClearance {
    let segments = ground.segments(span.left[0], span.right[0]);
    let signed = |s: f64| {
        let p = span.point(s);
        let d = segments
            .iter()
            .map(|&seg| segment_distance(p.x, p.z, seg))
            .fold(f64::INFINITY, f64::min);
        if p.z >= ground.height_at(p.x) {
            d
        } else {
            -d
        }
    };
    let (s, _) = least(signed, span.catenary.unstretched_length, SAMPLES);
    let p = span.point(s);
    GroundClearance {
        distance: signed(s),
        at: [p.x, p.y, p.z],
        ground_z: ground.height_at(p.x),
    }
}
