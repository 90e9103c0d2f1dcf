//! The static clearance of a span to the ground: the least distance from
//! the conductor's static profile to the ground surface z = g(x) (the same
//! across the line, so the distance is measured in the (x, z) plane), and
//! where it occurs.

use crate::model::clearance::Ground;
use crate::statics::SpanState;

/// Profile points sampled per span before the least one is refined.
const SAMPLES: usize = 2000;
/// Golden-section steps of the refinement (each shrinks the bracket by 0.618).
const REFINE_STEPS: usize = 80;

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
fn segment_distance(x: f64, z: f64, [a, b]: [[f64; 2]; 2]) -> f64 {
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
    let l0 = span.catenary.unstretched_length;
    let step = l0 / SAMPLES as f64;
    let k = (0..=SAMPLES)
        .map(|k| (k, signed(k as f64 * step)))
        .fold(
            (0, f64::INFINITY),
            |best, (k, d)| {
                if d < best.1 {
                    (k, d)
                } else {
                    best
                }
            },
        )
        .0;
    // The least sample brackets the least point between its neighbours.
    let (mut lo, mut hi) = (
        (k as f64 - 1.0).max(0.0) * step,
        ((k + 1) as f64 * step).min(l0),
    );
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..REFINE_STEPS {
        let (a, b) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        if signed(a) <= signed(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    let s = 0.5 * (lo + hi);
    let p = span.point(s);
    GroundClearance {
        distance: signed(s),
        at: [p.x, p.y, p.z],
        ground_z: ground.height_at(p.x),
    }
}
