//! The quasi-steady aerodynamic load of a bundle on its equivalent chain
//! (issue 24, docs/bundles.md § Subconductor aerodynamics).
//!
//! At a node the chain moves at (ẏ, ż) in its span's frame (y' the plane's
//! normal, z' in-plane up), twisted by ϑ_s + ϑ (static and dynamic) and
//! turning at ϑ̇. Subconductor s sits at r_s = r (cos c_s, sin c_s) from the
//! axis, c_s = ψ_s + ϑ_s + ϑ − (the span's swing), and moves at
//! (ẏ, ż) + ϑ̇ (−r_s,z, r_s,y). Its own table gives its force F_s and own
//! moment M_s ([`QuasiSteady::section_load`], its own twist ϑ_s + ϑ and
//! rotation radius R); the node's densities are ΣF_s and
//! Σ(M_s + r_s × F_s), less their value at rest (carried by the static
//! state). Densities become consistent nodal loads l/6 (2, 1; 1, 2) per
//! element, projected on the DOF directions, as the single conductor's
//! ([`super::aero`]).
//!
//! [`Forcing::force`] runs span by span over flat arrays: the chain's
//! motion and its twist's sin/cos once per node, then per subconductor its
//! velocities and the twist path's block kernel
//! ([`QuasiSteady::section_loads_into`]), summed into the densities.

use super::aero::{consistent, dot, projection, NONE};
use super::Forcing;
use crate::aero::forces::SectionMotion;
use crate::aero::{span_aerodynamics, turn, QuasiSteady, SpanAero};
use crate::mesh::{DofKind, Mesh, NodeKind};
use crate::model::{Bundle, Section};
use crate::statics::StaticState;
use std::ops::Range;

type Vec3 = [f64; 3];

/// One node of a span as that span sees it.
#[derive(Debug, Clone)]
struct Position {
    /// The mesh node.
    node: usize,
    /// Its DOFs: in-plane (or longitudinal), out-of-plane, twist; [`NONE`]
    /// where it has none.
    dofs: [usize; 3],
    /// Components of its two translation DOF directions on the span's axes
    /// (y', z'): `projection[axis][slot]`.
    projection: [[f64; 2]; 2],
    /// rad, its static twist ϑ_s.
    statics: f64,
    /// The densities at rest (F_y', F_z' in N/m, M_x in N·m/m).
    mean: Vec3,
}

/// One span: its subconductors' force models and its positions.
#[derive(Debug, Clone)]
struct Span {
    /// Per subconductor, its force model in the span's frame.
    models: Vec<QuasiSteady>,
    /// Per subconductor, (cos, sin) of its direction in the span's frame,
    /// untwisted: ψ_s (at the span's ice angle) − swing.
    directions: Vec<[f64; 2]>,
    /// Frame axes y' and z' (global unit vectors).
    axes: [Vec3; 2],
    /// Its positions in [`BundleAero::positions`], both ends included.
    positions: Range<usize>,
}

/// The aerodynamic load of a bundle's equivalent chain.
#[derive(Debug, Clone)]
pub struct BundleAero {
    spans: Vec<Span>,
    positions: Vec<Position>,
    /// Per position, the l/6 (m) of the element to its right, 0 at a span's
    /// last position (l the element's stretched length).
    weights: Vec<f64>,
    /// m, the bundle's radius r.
    radius: f64,
    /// m, each subconductor's own rotation radius R.
    rotation_radius: f64,
    /// Per position, the densities of the latest [`Forcing::force`], mean
    /// removed.
    densities: Vec<Vec3>,
    /// The force's per-node arrays, sized for the longest span.
    work: Work,
}

/// Per node of one span: the chain's motion, then one subconductor's.
#[derive(Debug, Clone)]
struct Work {
    /// m/s, the chain's velocity on the span's axes (y', z').
    vel_y: Vec<f64>,
    vel_z: Vec<f64>,
    /// rad, ϑ_s + ϑ; rad/s, ϑ̇; and sin, cos of the twist.
    twist: Vec<f64>,
    rate: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    /// m, the subconductor's arm r_s (y', z').
    arm_y: Vec<f64>,
    arm_z: Vec<f64>,
    /// m/s, the subconductor's velocity.
    sub_y: Vec<f64>,
    sub_z: Vec<f64>,
    /// Its loads (N/m, N/m, N·m/m), and the zero load its kernel subtracts.
    load: [Vec<f64>; 3],
    zeros: Vec<Vec3>,
}

impl Work {
    fn new(len: usize) -> Self {
        let zeros = || vec![0.0; len];
        Self {
            vel_y: zeros(),
            vel_z: zeros(),
            twist: zeros(),
            rate: zeros(),
            sin: zeros(),
            cos: zeros(),
            arm_y: zeros(),
            arm_z: zeros(),
            sub_y: zeros(),
            sub_z: zeros(),
            load: [zeros(), zeros(), zeros()],
            zeros: vec![[0.0; 3]; len],
        }
    }
}

impl BundleAero {
    /// The load of the bundle of `section` on `mesh` (meshed about
    /// `state`), or `None` if the case is not a bundle or has no `[aero]`
    /// and `[wind]`.
    pub fn new(section: &Section, state: &StaticState, mesh: &Mesh) -> Option<Self> {
        let bundle = section.bundle.as_ref()?;
        let wind = section.wind.as_ref()?;
        let aero = span_aerodynamics(section)?;
        let torsion = section.torsion.as_ref()?;
        let diameter = aero.first()?.diameter;
        let (mut positions, mut weights, mut spans) = (Vec::new(), Vec::new(), Vec::new());
        for (j, (span, a)) in mesh.spans.iter().zip(&aero).enumerate() {
            let swing = state.spans[j].swing_angle();
            let axes = [span.out_of_plane, span.in_plane];
            let start = positions.len();
            let last = span.nodes.end - 1;
            for k in span.nodes.clone() {
                let dof = |kind| mesh.dofs.dof(k, kind).unwrap_or(NONE);
                let along = (mesh.dofs.dof(k, DofKind::InPlane))
                    .or(mesh.dofs.dof(k, DofKind::Longitudinal))
                    .unwrap_or(NONE);
                let dofs = [along, dof(DofKind::OutOfPlane), dof(DofKind::Twist)];
                let directions = mesh.translation_axes(k);
                let interior = mesh.nodes[k].kind == NodeKind::Interior;
                positions.push(Position {
                    node: k,
                    dofs,
                    projection: projection(&dofs, &directions, interior, axes),
                    statics: state.twist.get(k).copied().unwrap_or(0.0),
                    mean: [0.0; 3],
                });
                weights.push(if k == last {
                    0.0
                } else {
                    let (p, q) = (&mesh.nodes[k], &mesh.nodes[k + 1]);
                    let d = [q.x - p.x, q.y - p.y, q.z - p.z];
                    dot(d, d).sqrt() / 6.0
                });
            }
            spans.push(Span {
                models: subconductor_models(bundle, a, wind, swing),
                directions: (0..bundle.count)
                    .map(|i| {
                        let (sin, cos) = (bundle.direction(i, a.ice_angle) - swing).sin_cos();
                        [cos, sin]
                    })
                    .collect(),
                axes,
                positions: start..positions.len(),
            });
        }
        let longest = spans.iter().map(|s| s.positions.len()).max().unwrap_or(0);
        let mut load = Self {
            densities: vec![[0.0; 3]; positions.len()],
            spans,
            positions,
            weights,
            radius: bundle.radius,
            rotation_radius: torsion.rotation_radius.unwrap_or(0.5 * diameter),
            work: Work::new(longest),
        };
        // The load at rest, by the force's own kernel: at rest it is then
        // exactly zero.
        let (rest, n) = (vec![0.0; mesh.dof_count()], load.positions.len());
        load.span_densities(&rest, &rest);
        for p in 0..n {
            load.positions[p].mean = load.densities[p];
        }
        Some(load)
    }

    /// The exact linearisation of a node's densities (those of
    /// [`Self::span_densities`]) about rest at the static twist `twist`: `rates[row][col]` = ∂(F_y', F_z', M_x)/∂(ẏ, ż,
    /// ϑ̇) and `stiffness[row]` = ∂(F_y', F_z', M_x)/∂ϑ, from each
    /// subconductor's [`QuasiSteady::section_jacobian`]: its velocity adds
    /// ϑ̇ (−r_s,z, r_s,y), and its arm turns with ϑ, ∂(r_s × F_s)/∂ϑ =
    /// −r_s · F_s.
    fn section_jacobian(&self, span: usize, twist: f64) -> ([Vec3; 3], Vec3) {
        let span = &self.spans[span];
        let (sin, cos) = twist.sin_cos();
        let (mut rates, mut stiffness) = ([[0.0; 3]; 3], [0.0; 3]);
        for (model, &[c0, s0]) in span.models.iter().zip(&span.directions) {
            let (ry, rz) = (
                self.radius * (c0 * cos - s0 * sin),
                self.radius * (s0 * cos + c0 * sin),
            );
            let (own, own_twist) = model.section_jacobian(twist, self.rotation_radius);
            let [fy, fz, _] = model.mean_load(twist);
            // Rows F_y, F_z, M_s of subconductor s against (ẏ, ż, ϑ̇).
            let columns: [Vec3; 3] =
                own.map(|row| [row[0], row[1], row[2] - rz * row[0] + ry * row[1]]);
            for c in 0..3 {
                rates[0][c] += columns[0][c];
                rates[1][c] += columns[1][c];
                rates[2][c] += columns[2][c] + ry * columns[1][c] - rz * columns[0][c];
            }
            stiffness[0] += own_twist[0];
            stiffness[1] += own_twist[1];
            stiffness[2] +=
                own_twist[2] + ry * own_twist[1] - rz * own_twist[0] - (ry * fy + rz * fz);
        }
        (rates, stiffness)
    }

    /// The consistent nodal value at position `p` of span `span` of the
    /// per-position values `value(q)` ([`consistent`], no element beyond
    /// the span's ends).
    #[inline]
    fn consistent(&self, span: &Span, p: usize, value: impl Fn(usize) -> f64) -> f64 {
        let (first, last) = (p == span.positions.start, p + 1 == span.positions.end);
        let left = if first { 0.0 } else { self.weights[p - 1] };
        let previous = if first { 0.0 } else { value(p - 1) };
        let next = if last { 0.0 } else { value(p + 1) };
        consistent(left, self.weights[p], previous, value(p), next)
    }

    /// Calls `entry(row, col, ∂f_row/∂x_col)` for x the DOF velocities
    /// (`velocity`) or displacements, from the per-position slopes, spread
    /// as the force is.
    fn jacobian(&self, velocity: bool, entry: &mut dyn FnMut(usize, usize, f64)) {
        for (j, span) in self.spans.iter().enumerate() {
            // Per position, its columns: (DOF, ∂(f_y', f_z', m)/∂x_DOF).
            let columns: Vec<[(usize, Vec3); 3]> = (span.positions.clone())
                .map(|p| {
                    let position = &self.positions[p];
                    let (rates, stiffness) = self.section_jacobian(j, position.statics);
                    let proj = position.projection;
                    let dofs = position.dofs;
                    let slot = |t: usize| -> (usize, Vec3) {
                        let column = std::array::from_fn(|row| {
                            rates[row][0] * proj[0][t] + rates[row][1] * proj[1][t]
                        });
                        (dofs[t], column)
                    };
                    if velocity {
                        [slot(0), slot(1), (dofs[2], rates.map(|row| row[2]))]
                    } else {
                        [(NONE, [0.0; 3]), (NONE, [0.0; 3]), (dofs[2], stiffness)]
                    }
                })
                .collect();
            let first = span.positions.start;
            for e in first..span.positions.end - 1 {
                let l6 = self.weights[e];
                for (a, b, weight) in [
                    (e, e, 2.0 * l6),
                    (e, e + 1, l6),
                    (e + 1, e, l6),
                    (e + 1, e + 1, 2.0 * l6),
                ] {
                    for (row, on) in rows(&self.positions[a]) {
                        for &(col, g) in columns[b - first].iter().filter(|(d, _)| *d != NONE) {
                            entry(row, col, weight * dot(on, g));
                        }
                    }
                }
            }
        }
    }
}

/// The DOFs of `position` with the components of their directions on
/// (F_y', F_z', M_x).
fn rows(position: &Position) -> impl Iterator<Item = (usize, Vec3)> {
    let (p, d) = (position.projection, position.dofs);
    [
        (d[0], [p[0][0], p[1][0], 0.0]),
        (d[1], [p[0][1], p[1][1], 0.0]),
        (d[2], [0.0, 0.0, 1.0]),
    ]
    .into_iter()
    .filter(|(d, _)| *d != NONE)
}

/// Per subconductor of `bundle`, its force model in the frame of a span
/// whose aerodynamics is `span` (diameter and ice angle) swung by `swing`.
fn subconductor_models(
    bundle: &Bundle,
    span: &SpanAero,
    wind: &crate::aero::Wind,
    swing: f64,
) -> Vec<QuasiSteady> {
    (bundle.tables.iter())
        .map(|table| span.with_coefficients(table).in_swung_plane(wind, swing))
        .collect()
}

impl BundleAero {
    /// The densities at DOF displacements `q` and velocities `v` into
    /// [`Self::densities`], less each position's `mean`: per node
    /// ΣF_s and Σ(M_s + r_s × F_s), each subconductor's through the block
    /// kernel.
    fn span_densities(&mut self, q: &[f64], v: &[f64]) {
        let Self {
            spans,
            positions,
            densities,
            work: w,
            radius,
            rotation_radius,
            ..
        } = self;
        for span in spans.iter() {
            let range = span.positions.clone();
            let n = range.len();
            for (i, position) in positions[range.clone()].iter().enumerate() {
                let (d, proj) = (position.dofs, position.projection);
                let at = |x: &[f64], slot: usize| if d[slot] == NONE { 0.0 } else { x[d[slot]] };
                let (a, b) = (at(v, 0), at(v, 1));
                w.vel_y[i] = proj[0][0] * a + proj[0][1] * b;
                w.vel_z[i] = proj[1][0] * a + proj[1][1] * b;
                w.twist[i] = position.statics + at(q, 2);
                w.rate[i] = at(v, 2);
                // The twist path's vectorisable sin/cos: the library's
                // scalar call was 17 % of this load's time (perf, benches/bundle).
                (w.sin[i], w.cos[i]) = turn::sin_cos(w.twist[i]);
            }
            let own = &mut densities[range.clone()];
            own.fill([0.0; 3]);
            for (model, &[c0, s0]) in span.models.iter().zip(&span.directions) {
                for i in 0..n {
                    let (sin, cos) = (w.sin[i], w.cos[i]);
                    let (ry, rz) = (
                        *radius * (c0 * cos - s0 * sin),
                        *radius * (s0 * cos + c0 * sin),
                    );
                    (w.arm_y[i], w.arm_z[i]) = (ry, rz);
                    w.sub_y[i] = w.vel_y[i] - w.rate[i] * rz;
                    w.sub_z[i] = w.vel_z[i] + w.rate[i] * ry;
                }
                let motion = SectionMotion {
                    vel_y: &w.sub_y[..n],
                    vel_z: &w.sub_z[..n],
                    twist: &w.twist[..n],
                    twist_rate: &w.rate[..n],
                };
                let [fy, fz, m] = &mut w.load;
                let out = [&mut fy[..n], &mut fz[..n], &mut m[..n]];
                model.section_loads_into(*rotation_radius, motion, &w.zeros[..n], out);
                for (i, d) in own.iter_mut().enumerate() {
                    let (fy, fz) = (w.load[0][i], w.load[1][i]);
                    d[0] += fy;
                    d[1] += fz;
                    d[2] += w.load[2][i] + w.arm_y[i] * fz - w.arm_z[i] * fy;
                }
            }
            // The sum first, then its value at rest: zero at rest exactly.
            for (d, position) in own.iter_mut().zip(&positions[range]) {
                *d = std::array::from_fn(|c| d[c] - position.mean[c]);
            }
        }
    }
}

impl Forcing for BundleAero {
    fn force(&mut self, _t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        f.fill(0.0);
        self.span_densities(q, v);
        let (positions, densities, weights) = (&self.positions, &self.densities, &self.weights);
        for span in &self.spans {
            let range = span.positions.clone();
            for p in range.clone() {
                // The three densities' consistent values at once, as
                // [`Self::consistent`] gives each.
                let (first, last) = (p == range.start, p + 1 == range.end);
                let left = if first { 0.0 } else { weights[p - 1] };
                let previous = if first { [0.0; 3] } else { densities[p - 1] };
                let next = if last { [0.0; 3] } else { densities[p + 1] };
                let own = densities[p];
                let nodal: Vec3 = std::array::from_fn(|c| {
                    consistent(left, weights[p], previous[c], own[c], next[c])
                });
                let Position {
                    dofs, projection, ..
                } = &positions[p];
                for slot in 0..2 {
                    if dofs[slot] != NONE {
                        f[dofs[slot]] +=
                            projection[0][slot] * nodal[0] + projection[1][slot] * nodal[1];
                    }
                }
                if dofs[2] != NONE {
                    f[dofs[2]] += nodal[2];
                }
            }
        }
    }

    fn velocity_jacobian(&self, entry: &mut dyn FnMut(usize, usize, f64)) {
        self.jacobian(true, entry);
    }

    /// The twist moves the load with displacement: the ϑ columns (−K_a).
    fn displacement_jacobian(&self, entry: &mut dyn FnMut(usize, usize, f64)) {
        self.jacobian(false, entry);
    }

    fn add_nodal_load(&self, node: usize, load: &mut Vec3) {
        for span in &self.spans {
            for p in span
                .positions
                .clone()
                .filter(|&p| self.positions[p].node == node)
            {
                let [gy, gz] = [0, 1].map(|c| self.consistent(span, p, |q| self.densities[q][c]));
                let [ey, ez] = span.axes;
                for c in 0..3 {
                    load[c] += gy * ey[c] + gz * ez[c];
                }
            }
        }
    }
}
