//! The quasi-steady aerodynamic load on the finite-element model: the
//! [`Forcing`] that drives a galloping transient.
//!
//! Per node, the velocity of its DOFs is projected on the frame of its span's
//! plane (y' its normal, z' the chord normal in the plane; the static state
//! already swung the plane by the mean wind), the span's force model
//! ([`crate::aero::SpanAero::in_swung_plane`]) gives the force per unit length
//! there, and the mean force at rest, already carried by the static state, is
//! subtracted. The force densities, linear between nodes, become consistent
//! nodal loads l/6 (2 F_a + F_b), l/6 (F_a + 2 F_b) per element (l the
//! element's stretched length), projected on the DOF directions. Each
//! element takes both end densities from its own span's model and frame: a
//! support node between two spans has one density for each (its velocity
//! projected on either frame), so every element's load lies in its span's
//! plane. Dead-end nodes do not move but still load their neighbours.
//!
//! Each span is a *segment*: its nodes (`mesh.spans[j].nodes`), both ends
//! included, at consecutive positions of flat arrays (a support between two
//! spans has a position in each). Inside a segment everything stays in the
//! span's frame, where an interior node's in-plane and out-of-plane DOFs are
//! the frame's own axes: velocities and loads move between the DOF vector
//! and the segment's arrays without projection, through index arrays taken
//! once from the mesh's DOF map, and the consistent loads are a three-point
//! stencil. Only the span ends project (`benches/README.md`, issue 4).
//! Every array is sized once; [`AeroLoad::force`] allocates nothing.
//!
//! With the twist DOF (issue 21) a separate path runs instead
//! (`TwistLoad`): per node the twist changes the angle of attack, the
//! relative wind is taken R upwind, and the moment loads the twist DOFs
//! (docs/torsion.md § Aerodynamic moment and linearisation). Without it the
//! 2-DOF kernel above runs unchanged.

use super::Forcing;
use crate::aero::forces::SectionMotion;
use crate::aero::{span_aerodynamics, QuasiSteady};
use crate::mesh::{DofKind, Mesh, NodeKind};
use crate::model::Section;
use crate::statics::StaticState;
use std::ops::Range;

type Vec3 = [f64; 3];

/// Marks a DOF slot that a node does not have.
pub(super) const NONE: usize = usize::MAX;

pub(super) fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The consistent load at a node from the force densities of its own
/// (`own`) and neighbouring positions, with `left` and `right` the l/6 of
/// its elements (0 where it has none).
#[inline(always)]
pub(super) fn consistent(left: f64, right: f64, previous: f64, own: f64, next: f64) -> f64 {
    left * (previous + 2.0 * own) + right * (2.0 * own + next)
}

/// A span's end node as that span sees it.
#[derive(Debug, Clone)]
struct End {
    /// Its DOFs (in-plane or longitudinal, out-of-plane), [`NONE`] where it
    /// has none.
    dofs: [usize; 2],
    /// The DOF indices its velocity is gathered from: its own, or 0 with a
    /// zero projection where it has none.
    gather: [usize; 2],
    /// Components of its DOF directions on the span's axes (y', z'):
    /// `projection[axis][slot]`.
    projection: [[f64; 2]; 2],
}

impl End {
    /// m/s, its velocity on the span's axes (y', z').
    #[inline(always)]
    fn velocity(&self, v: &[f64]) -> (f64, f64) {
        let (p, [a, b]) = (&self.projection, self.gather);
        (
            p[0][0] * v[a] + p[0][1] * v[b],
            p[1][0] * v[a] + p[1][1] * v[b],
        )
    }
}

/// The DOFs of a span's interior nodes as the mesh numbers them (node by
/// node, the same kinds at every node): interior node i owns DOFs
/// `first + stride·i ..` `first + stride·(i + 1)`, its in-plane one (along
/// z') at offset `along`, its out-of-plane one (along y') at `across`. The
/// hot loop walks them as blocks of `stride`, which a third DOF per node
/// (torsion) widens without changing the code.
#[derive(Debug, Clone)]
struct InteriorDofs {
    first: usize,
    stride: usize,
    along: usize,
    across: usize,
    count: usize,
}

impl InteriorDofs {
    /// Of the interior nodes whose [in-plane, out-of-plane] DOFs are
    /// `dofs`, in order.
    ///
    /// # Panics
    /// If the numbering is not node by node with one stride.
    fn new(dofs: &[[usize; 2]]) -> Self {
        let Some(&[a, b]) = dofs.first() else {
            return Self {
                first: 0,
                stride: 1,
                along: 0,
                across: 0,
                count: 0,
            };
        };
        let first = a.min(b);
        let (along, across) = (a - first, b - first);
        let stride = dofs
            .get(1)
            .map_or(along.max(across) + 1, |next| next[0] - a);
        let layout = Self {
            first,
            stride,
            along,
            across,
            count: dofs.len(),
        };
        for (i, node) in dofs.iter().enumerate() {
            let start = first + stride * i;
            assert!(
                stride > along.max(across) && *node == [start + along, start + across],
                "interior DOFs numbered node by node with one stride"
            );
        }
        layout
    }

    /// [stride, along, across].
    fn layout(&self) -> [usize; 3] {
        [self.stride, self.along, self.across]
    }

    /// The DOF range the interior nodes own.
    fn range(&self) -> Range<usize> {
        self.first..self.first + self.stride * self.count
    }
}

/// m/s, the interior nodes' velocities on the span's axes (`vel_y`,
/// `vel_z`) from their DOFs' `block` laid out as `[stride, along, across]`.
#[inline(always)]
fn gather(block: &[f64], layout: [usize; 3], vel_y: &mut [f64], vel_z: &mut [f64]) {
    let [stride, along, across] = layout;
    let nodes = block.chunks_exact(stride);
    for ((y, z), node) in vel_y.iter_mut().zip(vel_z.iter_mut()).zip(nodes) {
        (*z, *y) = (node[along], node[across]);
    }
}

/// N, the interior nodes' consistent loads from the segment's densities
/// (`fy`, `fz`, N/m) and element weights `w` (m) into their DOFs' `block`
/// laid out as `[stride, along, across]`; a node's other DOFs (none with
/// two per node) take no load.
#[inline(always)]
fn scatter(w: &[f64], fy: &[f64], fz: &[f64], layout: [usize; 3], block: &mut [f64]) {
    let [stride, along, across] = layout;
    let stencils = fz.windows(3).zip(fy.windows(3)).zip(w.windows(2));
    for (((z, y), w), node) in stencils.zip(block.chunks_exact_mut(stride)) {
        if stride > 2 {
            node.fill(0.0);
        }
        node[along] = consistent(w[0], w[1], z[0], z[1], z[2]);
        node[across] = consistent(w[0], w[1], y[0], y[1], y[2]);
    }
}

/// N and N·m, the interior nodes' consistent loads from the segment's
/// force densities (`fy`, `fz`, N/m), moment densities `m` (N·m/m) and
/// element weights `w` (m) into their DOFs' `block` laid out as `[stride,
/// along, across, twist]`, in one pass; a node's other DOFs (none with
/// three per node) take no load.
#[inline(always)]
fn scatter_twist(w: &[f64], [fy, fz, m]: [&[f64]; 3], layout: [usize; 4], block: &mut [f64]) {
    let [stride, along, across, twist] = layout;
    let densities = fz.windows(3).zip(fy.windows(3)).zip(m.windows(3));
    for (((z, y), m), (w, node)) in densities.zip(w.windows(2).zip(block.chunks_exact_mut(stride)))
    {
        if stride > 3 {
            node.fill(0.0);
        }
        node[along] = consistent(w[0], w[1], z[0], z[1], z[2]);
        node[across] = consistent(w[0], w[1], y[0], y[1], y[2]);
        node[twist] = consistent(w[0], w[1], m[0], m[1], m[2]);
    }
}

/// The interior nodes' velocities on the span's axes (`vel_y`, `vel_z`,
/// m/s), twists ϑ_s + ϑ (`angle`, rad, `statics` their static ϑ_s) and
/// twist rates (`rate`, rad/s) from their DOFs' displacement and velocity
/// blocks `[q, v]` laid out as `[stride, along, across, twist]`, in one
/// pass.
#[inline(always)]
fn gather_twist(
    [q, v]: [&[f64]; 2],
    layout: [usize; 4],
    statics: &[f64],
    [vel_y, vel_z, angle, rate]: [&mut [f64]; 4],
) {
    let [stride, along, across, twist] = layout;
    let nodes = q.chunks_exact(stride).zip(v.chunks_exact(stride));
    let velocities = vel_y.iter_mut().zip(vel_z.iter_mut());
    let twists = angle.iter_mut().zip(rate.iter_mut()).zip(statics);
    for (((y, z), ((angle, rate), statics)), (q, v)) in velocities.zip(twists).zip(nodes) {
        (*z, *y) = (v[along], v[across]);
        (*angle, *rate) = (statics + q[twist], v[twist]);
    }
}

/// One span's force model and its segment.
#[derive(Debug, Clone)]
struct SpanKernel {
    model: QuasiSteady,
    /// N/m, mean force at rest in the span's frame (y', z').
    mean: [f64; 2],
    /// Its airflow spoilers' stretches, in order along the span; empty
    /// without (the span's one model then loads every node).
    spoilers: Vec<Stretch>,
    /// Frame axes y' and z' (global unit vectors).
    axes: [Vec3; 2],
    /// The span's mesh nodes, both ends included.
    nodes: Range<usize>,
    /// The segment's first position; its nodes take positions
    /// `start..start + nodes.len()`.
    start: usize,
    /// Where the interior nodes' DOFs lie in the DOF vector.
    interior: InteriorDofs,
    /// The first and the last node.
    ends: [End; 2],
}

/// An airflow spoiler's stretch of a span (`[[spoiler]]`,
/// docs/bundles.md § Airflow spoilers): its nodes read its own table. The
/// densities are linear between nodes, so an edge node inside the span
/// takes the mean of both tables' densities: the table then changes over
/// the elements on either side of it, and the stretch's load integrates as
/// if the change were at the edge node.
#[derive(Debug, Clone)]
struct Stretch {
    model: QuasiSteady,
    /// N/m, its mean force at rest in the span's frame (y', z').
    mean: [f64; 2],
    /// Its nodes, local to the segment, edges included.
    nodes: Range<usize>,
    /// The edge nodes that blend with the span's table: not a span end.
    edges: [Option<usize>; 2],
}

impl SpanKernel {
    /// The force densities (N/m, y', z', mean removed) of the segment's
    /// nodes moving at `vel_y`, `vel_z` (m/s) into `fy`, `fz`: the span's
    /// model between its spoilers' stretches, each stretch's own on it.
    /// Without spoilers, one call over the segment.
    #[inline(always)]
    fn densities_into(&self, vel_y: &[f64], vel_z: &[f64], fy: &mut [f64], fz: &mut [f64]) {
        let mut from = 0;
        for s in &self.spoilers {
            let (base, own) = (from..s.nodes.start, s.nodes.clone());
            (self.model).densities_into(
                &vel_y[base.clone()],
                &vel_z[base.clone()],
                self.mean,
                &mut fy[base.clone()],
                &mut fz[base],
            );
            (s.model).densities_into(
                &vel_y[own.clone()],
                &vel_z[own.clone()],
                s.mean,
                &mut fy[own.clone()],
                &mut fz[own],
            );
            from = s.nodes.end;
        }
        let rest = from..fy.len();
        (self.model).densities_into(
            &vel_y[rest.clone()],
            &vel_z[rest.clone()],
            self.mean,
            &mut fy[rest.clone()],
            &mut fz[rest],
        );
        for i in self
            .spoilers
            .iter()
            .flat_map(|s| s.edges.into_iter().flatten())
        {
            let [gy, gz] = self.model.force(vel_y[i], vel_z[i]);
            fy[i] = 0.5 * (fy[i] + (gy - self.mean[0]));
            fz[i] = 0.5 * (fz[i] + (gz - self.mean[1]));
        }
    }

    /// The stretch holding local node `local`, and whether it is a
    /// blending edge of it.
    fn stretch_at(&self, local: usize) -> Option<(&Stretch, bool)> {
        (self.spoilers.iter())
            .find(|s| s.nodes.contains(&local))
            .map(|s| (s, s.edges.contains(&Some(local))))
    }

    /// N/m, the force density (y', z', mean removed) of local node `local`
    /// moving at (`vel_y`, `vel_z`) (m/s), as [`Self::densities_into`]
    /// gives it.
    fn density_at(&self, local: usize, vel_y: f64, vel_z: f64) -> [f64; 2] {
        let own = |model: &QuasiSteady, mean: [f64; 2]| {
            let [fy, fz] = model.force(vel_y, vel_z);
            [fy - mean[0], fz - mean[1]]
        };
        let base = own(&self.model, self.mean);
        match self.stretch_at(local) {
            None => base,
            Some((s, false)) => own(&s.model, s.mean),
            Some((s, true)) => {
                let spoiler = own(&s.model, s.mean);
                [0, 1].map(|c| 0.5 * (spoiler[c] + base[c]))
            }
        }
    }

    /// ∂(f_y', f_z')/∂(ẏ, ż) at rest of local node `local`
    /// ([`QuasiSteady::jacobian`]), blended as [`Self::densities_into`]
    /// blends the densities.
    fn jacobian_at(&self, local: usize) -> [[f64; 2]; 2] {
        let base = self.model.jacobian(0.0, 0.0);
        match self.stretch_at(local) {
            None => base,
            Some((s, false)) => s.model.jacobian(0.0, 0.0),
            Some((s, true)) => {
                let spoiler = s.model.jacobian(0.0, 0.0);
                [0, 1].map(|r| [0, 1].map(|c| 0.5 * (spoiler[r][c] + base[r][c])))
            }
        }
    }

    /// Positions of the segment.
    fn positions(&self) -> Range<usize> {
        self.start..self.start + self.nodes.len()
    }

    /// The segment's last local index (its number of elements).
    fn last(&self) -> usize {
        self.nodes.len() - 1
    }
}

/// The aerodynamic load of a section's mesh.
#[derive(Debug, Clone)]
pub struct AeroLoad {
    /// One kernel per span, in span (and node) order.
    spans: Vec<SpanKernel>,
    /// Per node, its two DOFs (in-plane or longitudinal, out-of-plane).
    dofs: Vec<[usize; 2]>,
    /// Per node, its two DOF directions (global).
    directions: Vec<[Vec3; 2]>,
    /// Per node, whether it is inside a span (its DOFs are the frame's axes).
    interior: Vec<bool>,
    /// Per position, the l/6 (m) of the element to its right, 0 at a
    /// segment's last position (l the element's stretched length).
    weights: Vec<f64>,
    /// Per node of one segment, the velocity (m/s) on the span's axes.
    vel_y: Vec<f64>,
    vel_z: Vec<f64>,
    /// Per position, the force density (N/m) on the span's axes, mean
    /// removed.
    force_y: Vec<f64>,
    force_z: Vec<f64>,
    /// The DOFs neither an interior block nor a span end covers (a clamp's
    /// twist): the load writes zero there before the twist path adds the
    /// moment.
    unloaded: Vec<usize>,
    /// The twist path, `None` on a mesh without twist DOFs (the 2-DOF load
    /// then runs as it did before the twist existed).
    twist: Option<TwistLoad>,
    /// Per position, the moment density (N·m/m), mean removed; empty
    /// without twist.
    moment: Vec<f64>,
    /// Per node of one segment, its twist from the untwisted state ϑ_s + ϑ
    /// (rad) and twist rate (rad/s); empty without twist.
    twist_angle: Vec<f64>,
    twist_rate: Vec<f64>,
}

/// What the twist path (issue 21, docs/torsion.md) adds to the load: per
/// node the twist ϑ changes the angle of attack, α = θ + φ − (ϑ_s + ϑ), the
/// relative wind is taken at the point R upwind, and the moment M_x loads
/// the twist DOFs with the same consistent weights as the force.
#[derive(Debug, Clone)]
struct TwistLoad {
    /// Per span, m, the rotation radius R.
    radius: Vec<f64>,
    /// Per position, its node's twist DOF, [`NONE`] where the twist is held.
    dofs: Vec<usize>,
    /// Per span, the offset of the twist in its interior nodes' DOF blocks
    /// ([`InteriorDofs`]).
    slot: Vec<usize>,
    /// Per position, rad, its node's static twist ϑ_s.
    statics: Vec<f64>,
    /// Per position, the load at rest (F_y', F_z' in N/m, M_x in N·m/m),
    /// which the static state carries: the force from the exact curves, as
    /// the 2-DOF load takes it, the moment from the C_M table the load
    /// reads, so that the moment's increments come from one curve.
    mean: Vec<[f64; 3]>,
}

impl AeroLoad {
    /// The load of `mesh` (meshed about `state`), or `None` if the case has
    /// no `[aero]` and `[wind]` tables.
    ///
    /// # Panics
    /// If an interior node's DOFs are not its span's axes, numbered node by
    /// node with one stride (the mesh guarantees it).
    pub fn new(section: &Section, state: &StaticState, mesh: &Mesh) -> Option<Self> {
        let aero = span_aerodynamics(section)?;
        let wind = section.wind.as_ref()?;
        let n = mesh.nodes.len();
        let dofs: Vec<[usize; 2]> = (0..n)
            .map(|k| {
                let along = (mesh.dofs.dof(k, DofKind::InPlane))
                    .or(mesh.dofs.dof(k, DofKind::Longitudinal));
                let across = mesh.dofs.dof(k, DofKind::OutOfPlane);
                [along, across].map(|d| d.unwrap_or(NONE))
            })
            .collect();
        let directions: Vec<[Vec3; 2]> = (0..mesh.nodes.len())
            .map(|k| mesh.translation_axes(k))
            .collect();
        let interior: Vec<bool> = mesh
            .nodes
            .iter()
            .map(|node| node.kind == NodeKind::Interior)
            .collect();
        let mut weights = Vec::with_capacity(n + mesh.spans.len());
        let mut spans = Vec::with_capacity(mesh.spans.len());
        for (j, (span, a)) in mesh.spans.iter().zip(&aero).enumerate() {
            let model = a.in_swung_plane(wind, state.spans[j].swing_angle());
            let axes = [span.out_of_plane, span.in_plane];
            let (first, last) = (span.nodes.start, span.nodes.end - 1);
            let end = |k: usize| End {
                dofs: dofs[k],
                gather: dofs[k].map(|d| if d == NONE { 0 } else { d }),
                projection: projection(&dofs[k], &directions[k], false, axes),
            };
            for k in first + 1..last {
                assert!(
                    interior[k] && !dofs[k].contains(&NONE) && directions[k] == [axes[1], axes[0]],
                    "node {k} inside span {j} moves along its span's axes"
                );
            }
            let start = weights.len();
            weights.extend(span.nodes.clone().map(|k| {
                if k == last {
                    return 0.0;
                }
                let (p, q) = (&mesh.nodes[k], &mesh.nodes[k + 1]);
                let length =
                    ((q.x - p.x).powi(2) + (q.y - p.y).powi(2) + (q.z - p.z).powi(2)).sqrt();
                length / 6.0
            }));
            let spoilers = stretches(section, j, a, (wind, state.spans[j].swing_angle()), mesh);
            spans.push(SpanKernel {
                mean: model.mean_force(),
                model,
                spoilers,
                axes,
                nodes: span.nodes.clone(),
                start,
                interior: InteriorDofs::new(&dofs[first + 1..last]),
                ends: [end(first), end(last)],
            });
        }
        let mut covered = vec![false; mesh.dof_count()];
        for span in &spans {
            covered[span.interior.range()].fill(true);
            for &d in span.ends.iter().flat_map(|e| &e.dofs) {
                if d != NONE {
                    covered[d] = true;
                }
            }
        }
        let unloaded = (0..covered.len()).filter(|&d| !covered[d]).collect();
        let positions = weights.len();
        let twist = section.torsion.as_ref().map(|torsion| {
            let radius: Vec<f64> = (aero.iter())
                .map(|a| torsion.rotation_radius.unwrap_or(0.5 * a.diameter))
                .collect();
            TwistLoad::new(&spans, &radius, state, mesh)
        });
        let longest = mesh.spans.iter().map(|s| s.nodes.len()).max().unwrap_or(0);
        let zeros = |len: usize| vec![0.0; len];
        let twisted = |len: usize| zeros(if twist.is_some() { len } else { 0 });
        let (moment, twist_angle, twist_rate) =
            (twisted(positions), twisted(longest), twisted(longest));
        Some(Self {
            spans,
            dofs,
            directions,
            interior,
            weights,
            vel_y: zeros(longest),
            vel_z: zeros(longest),
            force_y: zeros(positions),
            force_z: zeros(positions),
            unloaded,
            twist,
            moment,
            twist_angle,
            twist_rate,
        })
    }

    /// Components on `axes` (y', z') of node `k`'s DOF directions.
    fn node_projection(&self, k: usize, axes: [Vec3; 2]) -> [[f64; 2]; 2] {
        projection(&self.dofs[k], &self.directions[k], self.interior[k], axes)
    }

    /// N/m, the force density (y', z') of span `span`'s model on its node
    /// `k` moving at DOF velocities `v` (projected on that span's frame),
    /// mean force removed; for tests and reports.
    pub fn density(&self, span: usize, k: usize, v: &[f64]) -> [f64; 2] {
        let kernel = &self.spans[span];
        let p = self.node_projection(k, kernel.axes);
        let mut velocity = [0.0; 2];
        for (axis, row) in p.iter().enumerate() {
            for (&d, &c) in self.dofs[k].iter().zip(row) {
                if d != NONE {
                    velocity[axis] += c * v[d];
                }
            }
        }
        kernel.density_at(k - kernel.nodes.start, velocity[0], velocity[1])
    }

    /// The exact linearisation of [`Forcing::force`] about zero velocity:
    /// calls `entry(row, col, ∂f_row/∂v_col)` (N·s/m) for every contribution
    /// (repeated pairs add up). Minus the aerodynamic damping matrix C_a. The
    /// per-node slopes are [`QuasiSteady::jacobian`] (exact spline) projected
    /// like the force, then spread by the same consistent element weights
    /// l/6 (2, 1; 1, 2), so C_a couples the two nodes of every element and
    /// lies within the pattern of M and K.
    /// With the twist, [`Self::twist_jacobian`] gives it instead.
    pub fn velocity_jacobian(&self, entry: &mut dyn FnMut(usize, usize, f64)) {
        if let Some(twist) = &self.twist {
            return self.twist_jacobian(twist, Slopes::Velocity, entry);
        }
        for span in &self.spans {
            // Per node of the segment, ∂g_k/∂v_(k, slot): the global force
            // density per unit velocity of each of its DOFs (N·s/m² per m/s).
            let first = span.nodes.start;
            let slope: Vec<[Vec3; 2]> = (span.nodes.clone())
                .map(|k| {
                    let jac = span.jacobian_at(k - first);
                    frame_slopes(&jac, span.axes, &self.node_projection(k, span.axes))
                })
                .collect();
            for e in 0..span.last() {
                let (a, b, l6) = (first + e, first + e + 1, self.weights[span.start + e]);
                for (i, k, weight) in [(a, a, 2.0 * l6), (a, b, l6), (b, a, l6), (b, b, 2.0 * l6)] {
                    for (s, &row) in self.dofs[i].iter().enumerate() {
                        if row == NONE {
                            continue;
                        }
                        let direction = self.directions[i][s];
                        for (t, &col) in self.dofs[k].iter().enumerate() {
                            if col != NONE {
                                entry(row, col, weight * dot(direction, slope[k - first][t]));
                            }
                        }
                    }
                }
            }
        }
    }

    /// N, the consistent nodal load (global x, y, z) on node `k` from the
    /// force densities of the latest [`Forcing::force`] call, whether or not
    /// the node has DOFs: at a support it is the share the support carries
    /// directly.
    pub fn nodal_load(&self, k: usize) -> Vec3 {
        let mut load = [0.0; 3];
        // The spans whose segments hold node k: one, or two at a support.
        let from = self.spans.partition_point(|s| s.nodes.end <= k);
        for span in self.spans[from..].iter().take_while(|s| s.nodes.start <= k) {
            let [gy, gz] = self.frame_load(span, k - span.nodes.start);
            let [ey, ez] = span.axes;
            for c in 0..3 {
                load[c] += gy * ey[c] + gz * ez[c];
            }
        }
        load
    }

    /// N, the consistent load (y', z') of node `local` of span `span`'s
    /// segment from that span's elements.
    #[inline(always)]
    fn frame_load(&self, span: &SpanKernel, local: usize) -> [f64; 2] {
        [&self.force_y, &self.force_z].map(|f| self.stencil(f, span, local))
    }

    /// The consistent nodal value at node `local` of span `span`'s segment
    /// of the per-position densities `f` (N for N/m, N·m for N·m/m).
    #[inline(always)]
    fn stencil(&self, f: &[f64], span: &SpanKernel, local: usize) -> f64 {
        let p = span.start + local;
        let last = local == span.last();
        let (left, right) = (
            if local == 0 { 0.0 } else { self.weights[p - 1] },
            self.weights[p],
        );
        let previous = if local == 0 { 0.0 } else { f[p - 1] };
        let next = if last { 0.0 } else { f[p + 1] };
        consistent(left, right, previous, f[p], next)
    }
}

/// The stretches of span `j`'s `[[spoiler]]`s on `mesh`, their models those
/// of the span's aerodynamics `span` with the spoiler's table, in the frame
/// of the span's plane swung by `swing` (rad) under `wind`. Each stretch's
/// edges are its nodes nearest to `from` and `to` along x.
fn stretches(
    section: &Section,
    j: usize,
    span: &crate::aero::SpanAero,
    (wind, swing): (&crate::aero::Wind, f64),
    mesh: &Mesh,
) -> Vec<Stretch> {
    let nodes = &mesh.nodes[mesh.spans[j].nodes.clone()];
    let (x0, x1) = (nodes[0].x, nodes[nodes.len() - 1].x);
    let nearest = |fraction: f64| {
        let x = x0 + fraction * (x1 - x0);
        (0..nodes.len())
            .min_by(|&a, &b| (nodes[a].x - x).abs().total_cmp(&(nodes[b].x - x).abs()))
            .expect("a span has nodes")
    };
    let last = nodes.len() - 1;
    let mut stretches: Vec<Stretch> = (section.spoilers.iter())
        .filter(|s| s.span == j)
        .map(|s| {
            let (start, end) = (nearest(s.from), nearest(s.to));
            let model = span
                .with_coefficients(&s.coefficients)
                .in_swung_plane(wind, swing);
            Stretch {
                mean: model.mean_force(),
                model,
                nodes: start..end + 1,
                edges: [(start > 0).then_some(start), (end < last).then_some(end)],
            }
        })
        .collect();
    stretches.sort_by_key(|s| s.nodes.start);
    stretches
}

/// Components on `axes` (y', z') of the translation DOF directions of a
/// node with `dofs` (its first two slots: in-plane or longitudinal, then
/// out-of-plane) along `directions`; exactly the identity (in-plane on z',
/// out-of-plane on y') for an interior node, as in the mesh's element
/// matrices, where dot products would leave round-off.
pub(super) fn projection(
    dofs: &[usize],
    directions: &[Vec3; 2],
    interior: bool,
    axes: [Vec3; 2],
) -> [[f64; 2]; 2] {
    if interior {
        return [[0.0, 1.0], [1.0, 0.0]];
    }
    std::array::from_fn(|axis| {
        std::array::from_fn(|slot| {
            if dofs[slot] == NONE {
                0.0
            } else {
                dot(directions[slot], axes[axis])
            }
        })
    })
}

/// Per DOF slot, the global force density per unit DOF velocity of a node
/// whose DOF directions have components `p` on `axes` (y', z'), for the
/// frame Jacobian `jac`: (J P[:, slot]) on the axes.
fn frame_slopes(jac: &[[f64; 2]; 2], axes: [Vec3; 2], p: &[[f64; 2]; 2]) -> [Vec3; 2] {
    let [ey, ez] = axes;
    std::array::from_fn(|slot| {
        let fy = jac[0][0] * p[0][slot] + jac[0][1] * p[1][slot];
        let fz = jac[1][0] * p[0][slot] + jac[1][1] * p[1][slot];
        std::array::from_fn(|c| fy * ey[c] + fz * ez[c])
    })
}

impl Forcing for AeroLoad {
    fn force(&mut self, _t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        // AVX2 where the CPU has it: the kernel and the stencil take 8 %
        // less time (`benches/README.md`); the twist path's sin/cos
        // polynomial and table reads run in its four lanes too.
        if self.twist.is_some() {
            return crate::linalg::wide(
                #[inline(always)]
                || self.load_twist_into(q, v, f),
            );
        }
        crate::linalg::wide(
            #[inline(always)]
            || self.load_into(v, f),
        );
    }

    fn velocity_jacobian(&self, entry: &mut dyn FnMut(usize, usize, f64)) {
        AeroLoad::velocity_jacobian(self, entry);
    }

    /// Only the twist moves the load with displacement: the ϑ columns
    /// (−K_a), none without twist.
    fn displacement_jacobian(&self, entry: &mut dyn FnMut(usize, usize, f64)) {
        if let Some(twist) = &self.twist {
            self.twist_jacobian(twist, Slopes::Displacement, entry);
        }
    }

    fn add_nodal_load(&self, node: usize, load: &mut Vec3) {
        let own = self.nodal_load(node);
        for (l, o) in load.iter_mut().zip(own) {
            *l += o;
        }
    }
}

impl AeroLoad {
    /// The consistent nodal loads at DOF velocities `v` into `f`, span by
    /// span: each span's densities go through its stencil while they are in
    /// cache, and its velocities live only in the span-sized scratch.
    #[inline(always)]
    fn load_into(&mut self, v: &[f64], f: &mut [f64]) {
        if v.is_empty() {
            return;
        }
        self.clear_shared(f);
        for span in &self.spans {
            let r = span.positions();
            let (vel_y, vel_z) = (&mut self.vel_y[..r.len()], &mut self.vel_z[..r.len()]);
            span_velocities(span, v, vel_y, vel_z);
            let (fy, fz) = (&mut self.force_y[r.clone()], &mut self.force_z[r.clone()]);
            span.densities_into(vel_y, vel_z, fy, fz);
            self.spread_force(span, f);
        }
    }

    /// Zeroes the DOFs that gather loads from more than one span (the span
    /// ends) or from none (`unloaded`), before the spans add into them.
    #[inline(always)]
    fn clear_shared(&self, f: &mut [f64]) {
        for &d in &self.unloaded {
            f[d] = 0.0;
        }
        // A support's DOFs gather the loads of both spans' end elements.
        for end in self.spans.iter().flat_map(|s| &s.ends) {
            for &d in &end.dofs {
                if d != NONE {
                    f[d] = 0.0;
                }
            }
        }
    }

    /// The consistent loads of span `span`'s force densities (already in
    /// `force_y`, `force_z`) into `f`: written on its interior DOFs (their
    /// other DOFs zeroed), added on its ends'.
    #[inline(always)]
    fn spread_force(&self, span: &SpanKernel, f: &mut [f64]) {
        let r = span.positions();
        let (fy, fz) = (&self.force_y[r.clone()], &self.force_z[r.clone()]);
        let w = &self.weights[r];
        let interior = &span.interior;
        let block = &mut f[interior.range()];
        match interior.layout() {
            [2, 0, 1] => scatter(w, fy, fz, [2, 0, 1], block),
            [3, 0, 1] => scatter(w, fy, fz, [3, 0, 1], block),
            layout => scatter(w, fy, fz, layout, block),
        }
        self.spread_end_forces(span, f);
    }

    /// The consistent loads of span `span`'s force densities added on its
    /// end nodes' DOFs, projected on their directions.
    #[inline(always)]
    fn spread_end_forces(&self, span: &SpanKernel, f: &mut [f64]) {
        for (end, local) in span.ends.iter().zip([0, span.last()]) {
            let [gy, gz] = self.frame_load(span, local);
            for (slot, &d) in end.dofs.iter().enumerate() {
                if d != NONE {
                    f[d] += gy * end.projection[0][slot] + gz * end.projection[1][slot];
                }
            }
        }
    }

    /// The twist path of [`Forcing::force`]: per node the section's force
    /// and moment at its twist and twist rate
    /// ([`QuasiSteady::section_loads_into`]), less the load at rest, spread
    /// like the 2-DOF force; the moment goes onto the twist DOFs. The
    /// interior nodes' motion is read, and their loads written, in one pass
    /// over their DOF blocks each.
    #[inline(always)]
    fn load_twist_into(&mut self, q: &[f64], v: &[f64], f: &mut [f64]) {
        let Some(twist) = &self.twist else {
            return;
        };
        if v.is_empty() {
            return;
        }
        self.clear_shared(f);
        for (j, span) in self.spans.iter().enumerate() {
            let r = span.positions();
            let len = r.len();
            let (vel_y, vel_z) = (&mut self.vel_y[..len], &mut self.vel_z[..len]);
            end_velocities(span, v, vel_y, vel_z);
            let (angle, rate) = (&mut self.twist_angle[..len], &mut self.twist_rate[..len]);
            twist.end_motion_into(span, [q, v], angle, rate);
            let [stride, along, across] = span.interior.layout();
            let layout = [stride, along, across, twist.slot[j]];
            let dofs = span.interior.range();
            let blocks = [&q[dofs.clone()], &v[dofs.clone()]];
            let statics = &twist.statics[r.start + 1..r.end];
            let own = [
                &mut vel_y[1..],
                &mut vel_z[1..],
                &mut angle[1..],
                &mut rate[1..],
            ];
            // The mesh's [v, w, ϑ] as constants, as in `span_velocities`.
            match layout {
                [3, 0, 1, 2] => gather_twist(blocks, [3, 0, 1, 2], statics, own),
                layout => gather_twist(blocks, layout, statics, own),
            }
            let motion = SectionMotion {
                vel_y,
                vel_z,
                twist: angle,
                twist_rate: rate,
            };
            let out = [&mut self.force_y, &mut self.force_z, &mut self.moment];
            (span.model).section_loads_into(
                twist.radius[j],
                motion,
                &twist.mean[r.clone()],
                out.map(|o| &mut o[r.clone()]),
            );
            let w = &self.weights[r.clone()];
            let densities = [&self.force_y, &self.force_z, &self.moment].map(|d| &d[r.clone()]);
            let block = &mut f[dofs];
            match layout {
                [3, 0, 1, 2] => scatter_twist(w, densities, [3, 0, 1, 2], block),
                layout => scatter_twist(w, densities, layout, block),
            }
            self.spread_end_forces(span, f);
            // A clamp's twist DOF was zeroed by `clear_shared`, and both of
            // its spans add.
            for local in [0, span.last()] {
                let d = twist.dofs[span.start + local];
                if d != NONE {
                    f[d] += self.stencil(&self.moment, span, local);
                }
            }
        }
    }

    /// The exact linearisation of the twist path about rest at the static
    /// twist: calls `entry(row, col, ∂f_row/∂x_col)` with x the DOF
    /// velocities (N·s/m, N·s, N·m·s: minus C_a) or displacements (N/m, N·m:
    /// minus K_a; only the twist columns are not zero). The per-node slopes
    /// are [`QuasiSteady::section_jacobian`] in the span's frame, projected
    /// on the DOF directions like the force and spread by the consistent
    /// weights l/6 (2, 1; 1, 2).
    fn twist_jacobian(
        &self,
        twist: &TwistLoad,
        slopes: Slopes,
        entry: &mut dyn FnMut(usize, usize, f64),
    ) {
        for (j, span) in self.spans.iter().enumerate() {
            // Per position, its columns: (DOF, ∂(f_y', f_z', m)/∂x_DOF).
            let columns: Vec<[(usize, Vec3); 3]> = (span.nodes.clone().zip(span.positions()))
                .map(|(k, p)| {
                    let (rates, stiffness) =
                        (span.model).section_jacobian(twist.statics[p], twist.radius[j]);
                    let proj = self.node_projection(k, span.axes);
                    let dofs = self.dofs[k];
                    let slot = |t: usize| -> (usize, Vec3) {
                        let column = std::array::from_fn(|row| {
                            rates[row][0] * proj[0][t] + rates[row][1] * proj[1][t]
                        });
                        (dofs[t], column)
                    };
                    match slopes {
                        Slopes::Velocity => {
                            [slot(0), slot(1), (twist.dofs[p], rates.map(|row| row[2]))]
                        }
                        Slopes::Displacement => [
                            (NONE, [0.0; 3]),
                            (NONE, [0.0; 3]),
                            (twist.dofs[p], stiffness),
                        ],
                    }
                })
                .collect();
            let first = span.nodes.start;
            for e in 0..span.last() {
                let l6 = self.weights[span.start + e];
                for (a, b, weight) in [
                    (e, e, 2.0 * l6),
                    (e, e + 1, l6),
                    (e + 1, e, l6),
                    (e + 1, e + 1, 2.0 * l6),
                ] {
                    let k = first + a;
                    let proj = self.node_projection(k, span.axes);
                    let rows = [
                        (self.dofs[k][0], [proj[0][0], proj[1][0], 0.0]),
                        (self.dofs[k][1], [proj[0][1], proj[1][1], 0.0]),
                        (twist.dofs[span.start + a], [0.0, 0.0, 1.0]),
                    ];
                    for (row, on) in rows.into_iter().filter(|(d, _)| *d != NONE) {
                        for &(col, g) in columns[b].iter().filter(|(d, _)| *d != NONE) {
                            entry(row, col, weight * dot(on, g));
                        }
                    }
                }
            }
        }
    }
}

/// Which linearisation [`AeroLoad::twist_jacobian`] gives.
#[derive(Debug, Clone, Copy)]
enum Slopes {
    /// ∂f/∂v.
    Velocity,
    /// ∂f/∂q.
    Displacement,
}

impl TwistLoad {
    /// The twist data of the kernels `spans` (one rotation radius per span,
    /// m) on `mesh`, about the static twist of `state`.
    ///
    /// # Panics
    /// If a span's interior node lacks a twist DOF at one offset of its
    /// DOF block (the mesh gives every interior node the same kinds).
    fn new(spans: &[SpanKernel], radius: &[f64], state: &StaticState, mesh: &Mesh) -> Self {
        let nodes = spans.iter().flat_map(|s| s.nodes.clone());
        let dofs: Vec<usize> = (nodes.clone())
            .map(|k| mesh.dofs.dof(k, DofKind::Twist).unwrap_or(NONE))
            .collect();
        let slot = (spans.iter())
            .map(|span| {
                let interior = &span.interior;
                let twists = &dofs[span.start + 1..span.start + span.last()];
                let slot = twists
                    .first()
                    .map_or(0, |&d| d.wrapping_sub(interior.first));
                for (i, &d) in twists.iter().enumerate() {
                    assert!(
                        slot < interior.stride && d == interior.first + interior.stride * i + slot,
                        "interior twist DOFs at one offset of each node's block"
                    );
                }
                slot
            })
            .collect();
        let statics: Vec<f64> = nodes
            .map(|k| state.twist.get(k).copied().unwrap_or(0.0))
            .collect();
        let mean = (spans.iter().zip(radius))
            .flat_map(|(span, &radius)| {
                let statics = &statics[span.positions()];
                statics.iter().map(move |&t| {
                    let [f_y, f_z, _] = span.model.mean_load(t);
                    let [.., m_x] = span.model.section_load(0.0, 0.0, t, 0.0, radius);
                    [f_y, f_z, m_x]
                })
            })
            .collect();
        Self {
            radius: radius.to_vec(),
            dofs,
            slot,
            statics,
            mean,
        }
    }

    /// The twist ϑ_s + ϑ (rad) and rate ϑ̇ (rad/s) of span `span`'s end
    /// nodes at the DOF displacements and velocities `[q, v]` into the
    /// first and last entries of `angle`, `rate`; a held end's at its
    /// static twist and at rest.
    #[inline(always)]
    fn end_motion_into(
        &self,
        span: &SpanKernel,
        [q, v]: [&[f64]; 2],
        angle: &mut [f64],
        rate: &mut [f64],
    ) {
        for local in [0, span.last()] {
            let p = span.start + local;
            let d = self.dofs[p];
            (angle[local], rate[local]) = if d == NONE {
                (self.statics[p], 0.0)
            } else {
                (self.statics[p] + q[d], v[d])
            };
        }
    }
}

/// m/s, the velocities on span `span`'s axes (y', z') of its segment's
/// positions, from the DOF velocities `v`, into `vel_y`, `vel_z`.
#[inline(always)]
fn span_velocities(span: &SpanKernel, v: &[f64], vel_y: &mut [f64], vel_z: &mut [f64]) {
    end_velocities(span, v, vel_y, vel_z);
    let interior = &span.interior;
    let block = &v[interior.range()];
    let (vy, vz) = (&mut vel_y[1..], &mut vel_z[1..]);
    // The mesh's two DOFs per node [v, w] as constants, so that the walk
    // compiles to the contiguous pair loop; any other layout takes the same
    // code with its own.
    match interior.layout() {
        [2, 0, 1] => gather(block, [2, 0, 1], vy, vz),
        [3, 0, 1] => gather(block, [3, 0, 1], vy, vz),
        layout => gather(block, layout, vy, vz),
    }
}

/// m/s, the velocities on span `span`'s axes (y', z') of its end nodes,
/// from the DOF velocities `v`, into the first and last entries of
/// `vel_y`, `vel_z`.
#[inline(always)]
fn end_velocities(span: &SpanKernel, v: &[f64], vel_y: &mut [f64], vel_z: &mut [f64]) {
    for (end, p) in span.ends.iter().zip([0, span.last()]) {
        (vel_y[p], vel_z[p]) = end.velocity(v);
    }
}
