//! The velocity start of a run (`[initial] kind = "velocity"`): the static
//! state with a half-sine velocity field on every span.

use crate::mesh::{DofKind, Mesh};
use crate::model::solver::{VelocityDirection, VelocityShape};

/// `amplitude · sin(n π x / l)`: the start's half sines at the point `x`
/// (m) along a chord of length `l` (m) from its left support. The one
/// formula of the velocity start, for the linear mesh ([`velocity`]) and
/// the nonlinear chain ([`crate::nonlinear::Chain::half_sine`]).
pub fn half_sines(amplitude: f64, half_waves: usize, x: f64, l: f64) -> f64 {
    let s = x / l;
    amplitude * (half_waves as f64 * std::f64::consts::PI * s).sin()
}

/// m/s per DOF: `amplitude · sin(n π s)` on the `shape.direction` DOF of
/// every interior node, s = (node − left support) · e_c / l the node's
/// static position along its span's chord as a fraction of the chord length.
/// Support nodes (s = 0 or 1) and every other DOF stay at rest.
pub fn velocity(mesh: &Mesh, amplitude: f64, shape: VelocityShape) -> Vec<f64> {
    let kind = match shape.direction {
        VelocityDirection::InPlane => DofKind::InPlane,
        VelocityDirection::OutOfPlane => DofKind::OutOfPlane,
    };
    let mut v = vec![0.0; mesh.dofs.len()];
    for span in &mesh.spans {
        let left = mesh.nodes[span.nodes.start];
        // The interior nodes only: the supports stay exactly at rest.
        for node in span.nodes.start + 1..span.nodes.end - 1 {
            let Some(d) = mesh.dofs.dof(node, kind) else {
                continue;
            };
            let p = mesh.nodes[node];
            let along = [p.x - left.x, p.y - left.y, p.z - left.z];
            let x = (along.iter().zip(&span.chord))
                .map(|(a, c)| a * c)
                .sum::<f64>();
            v[d] = half_sines(amplitude, shape.half_waves, x, span.chord_length);
        }
    }
    v
}
