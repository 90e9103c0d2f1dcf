//! A chain of two-node, tension-only bars with three translations per node
//! (global x, y, z) between two fixed dead-ends: one span, or several spans
//! joined at the clamps of suspension strings ([`super::strings`]).
//!
//! Element e joins nodes e and e + 1 with unstretched length L₀ (its span's
//! l₀/n). From the current positions, d = x_b − x_a, l = |d|, e = d/l, the
//! engineering strain ε = (l − L₀)/L₀ gives the tension T = EA·max(ε, 0). The
//! internal force is −T e at node a and +T e at node b; its tangent block is
//! k = (EA/L₀)·[ε > 0]·e eᵀ + (T/l)(I − e eᵀ) (material + geometric), so a slack
//! element adds nothing. A string is one more such bar, from its fixed hinge
//! to its clamp node. Mass and load are lumped: each node carries half of
//! each adjacent element's (a clamp also its string's share). For the
//! energy-conserving step the chain also gives the discrete gradient of its
//! strain energy between two displacements ([`Chain::discrete_gradient`],
//! [`super::gradient`]).

use super::aero::BarAero;
use super::gradient;
use super::strings::Hanger;
use crate::linalg::block_tridiagonal::BlockTridiagonalLdl;
use crate::statics::SpanState;
use crate::transient::initial::half_sines;
use faer::sparse::SymbolicSparseColMat;
use std::ops::Range;

type Vec3 = [f64; 3];

/// One span's stretch of a chain.
#[derive(Debug, Clone)]
pub struct SpanPart {
    /// 0-based span of the section.
    pub span: usize,
    /// The span's elements in the chain.
    pub elements: Range<usize>,
    /// Unit vector along the span's chord, left to right.
    pub along: Vec3,
    /// N (x, y, z), the dead load of one of its elements: its weight, and
    /// the mean wind force of the static state unless `aero` loads the bars
    /// instead.
    pub element_load: Vec3,
    /// The aerodynamic load in each bar's current frame, if any.
    pub aero: Option<BarAero>,
}

/// A chain: reference geometry, lumped mass and load, and the CSC pattern
/// of its tangent (3 × 3 blocks, node-major, both triangles).
#[derive(Debug, Clone)]
pub struct Chain {
    /// m, positions of the nodes at the reference (the elastic catenary of
    /// the static state) relative to the left dead-end `left` (global
    /// axes), dead-ends first and last. Relative, so that a bar vector
    /// keeps the round-off of a span's size wherever the span lies: a span
    /// 30 km from the origin would otherwise lose three digits to the
    /// coordinates and its Newton increment floor above the step's
    /// tolerance.
    pub reference: Vec<Vec3>,
    /// m, unstretched length of every element.
    pub lengths: Vec<f64>,
    /// N.
    pub ea: f64,
    /// kg, lumped mass of every free DOF (3 per interior node).
    pub mass: Vec<f64>,
    /// N, lumped dead load of every free DOF: the elements' (their
    /// [`SpanPart::element_load`]) and the strings'.
    pub load: Vec<f64>,
    /// The spans, left to right.
    pub parts: Vec<SpanPart>,
    /// The suspension strings, each on a clamp node.
    pub strings: Vec<Hanger>,
    /// Unit vectors of the first span's plane at the static state: in-plane
    /// normal to the chord ("up") and out-of-plane (`up × along`).
    pub up: Vec3,
    pub across: Vec3,
    /// Unit vector along the first span's chord, left to right, and the
    /// chain's left dead-end.
    pub along: Vec3,
    pub left: Vec3,
    pattern: SymbolicSparseColMat<usize>,
}

/// The 3 × 3 block of entries `entry(r, c)`.
fn block(entry: impl Fn(usize, usize) -> f64) -> [[f64; 3]; 3] {
    std::array::from_fn(|r| std::array::from_fn(|c| entry(r, c)))
}

/// b − a.
pub(crate) fn difference(b: Vec3, a: Vec3) -> Vec3 {
    [b[0] - a[0], b[1] - a[1], b[2] - a[2]]
}

/// Euclidean length.
pub(crate) fn norm(d: Vec3) -> f64 {
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// (a + b)/2.
fn mean(a: Vec3, b: Vec3) -> Vec3 {
    [
        0.5 * (a[0] + b[0]),
        0.5 * (a[1] + b[1]),
        0.5 * (a[2] + b[2]),
    ]
}

/// Tension (N) and strain of one bar for the node positions a, b, and
/// its unit vector and current length.
pub(crate) fn element_state(xa: Vec3, xb: Vec3, l0: f64, ea: f64) -> (f64, f64, Vec3, f64) {
    let d = difference(xb, xa);
    let l = norm(d);
    let strain = (l - l0) / l0;
    let e = [d[0] / l, d[1] / l, d[2] / l];
    (ea * strain.max(0.0), strain, e, l)
}

/// The internal force on a bar's right node and, when `tangent`, its 3 × 3
/// tangent block (material + geometric), for the end positions a, b.
fn bar_pull(xa: Vec3, xb: Vec3, l0: f64, ea: f64, tangent: bool) -> (Vec3, Option<[[f64; 3]; 3]>) {
    let (t, strain, e, l) = element_state(xa, xb, l0, ea);
    let pull = [t * e[0], t * e[1], t * e[2]];
    let stiffness = tangent.then(|| {
        let material = if strain > 0.0 { ea / l0 } else { 0.0 };
        let geometric = t / l;
        block(|r, c| {
            let eye = if r == c { 1.0 } else { 0.0 };
            material * e[r] * e[c] + geometric * (eye - e[r] * e[c])
        })
    });
    (pull, stiffness)
}

/// The discrete-gradient force on a bar's right node between the bar
/// vectors `d0` and `d1` and, when `tangent`, its symmetrised derivative in
/// d₁ ([`Chain::discrete_gradient`]).
fn bar_gradient(
    d0: Vec3,
    d1: Vec3,
    l0: f64,
    ea: f64,
    tangent: bool,
) -> (Vec3, Option<[[f64; 3]; 3]>) {
    let length1 = norm(d1);
    let (s, slope) = gradient::stress(norm(d0) / l0, length1 / l0, ea);
    let mid = mean(d0, d1);
    let pull = [s / l0 * mid[0], s / l0 * mid[1], s / l0 * mid[2]];
    let stiffness = tangent.then(|| {
        let (spring, stiffening) = (0.5 * s / l0, slope / (l0 * l0 * length1));
        block(|r, c| {
            let eye = if r == c { 1.0 } else { 0.0 };
            spring * eye + stiffening * mid[r] * mid[c]
        })
    });
    (pull, stiffness)
}

/// What [`Chain::of_spans`] takes of one span.
#[derive(Debug, Clone)]
pub struct SpanInput<'a> {
    /// 0-based span of the section.
    pub span: usize,
    pub state: &'a SpanState,
    /// The wind on its bars and the weight (N/m of unstretched length) that
    /// is then its dead load; `None`: the static state's load is.
    pub aero: Option<(BarAero, f64)>,
}

impl Chain {
    /// The chain of `elements` elements on a solved span (between dead-ends:
    /// the ends stay fixed).
    pub fn new(span: &SpanState, elements: usize, ea: f64) -> Self {
        Self::of_spans(
            &[SpanInput {
                span: 0,
                state: span,
                aero: None,
            }],
            elements,
            ea,
        )
    }

    /// The chain of the consecutive solved spans `spans`, `elements`
    /// elements each, between the first's left and the last's right
    /// support (dead-ends); the spans' shared ends are free nodes (clamps:
    /// their strings come with [`Self::with_strings`]).
    pub fn of_spans(spans: &[SpanInput], elements: usize, ea: f64) -> Self {
        let first = spans[0].state;
        let origin = first.left;
        let mut reference = Vec::with_capacity(spans.len() * elements + 1);
        let (mut lengths, mut parts) = (Vec::new(), Vec::new());
        let (mut element_mass, mut element_loads) = (Vec::new(), Vec::new());
        for (p, input) in spans.iter().enumerate() {
            let span = input.state;
            let l0 = span.catenary.unstretched_length;
            let element_length = l0 / elements as f64;
            // The catenary's own offsets from its left clamp, shifted by the
            // clamp's offset from the chain's left end (none for the first
            // span): not global positions less `left`, which would keep the
            // global round-off in every bar.
            let shift = difference(span.left, origin);
            for k in usize::from(p > 0)..=elements {
                let (along, up) = span.catenary.position(l0 * k as f64 / elements as f64);
                let q = span.plane.to_global(along, up);
                reference.push(if p == 0 {
                    q
                } else {
                    [q[0] + shift[0], q[1] + shift[1], q[2] + shift[2]]
                });
            }
            let start = lengths.len();
            lengths.extend(std::iter::repeat_n(element_length, elements));
            let chord = difference(span.right, span.left);
            let c = norm(chord);
            let (element_load, aero) = match &input.aero {
                Some((aero, weight)) => ([0.0, 0.0, -weight * element_length], Some(aero.clone())),
                None => (
                    [
                        0.0,
                        span.load[0] * element_length,
                        span.load[1] * element_length,
                    ],
                    None,
                ),
            };
            element_mass.extend(std::iter::repeat_n(
                span.mass_per_length * element_length,
                elements,
            ));
            element_loads.extend(std::iter::repeat_n(element_load, elements));
            parts.push(SpanPart {
                span: input.span,
                elements: start..start + elements,
                along: [chord[0] / c, chord[1] / c, chord[2] / c],
                element_load,
                aero,
            });
        }
        // Each free node: half of each adjacent element's mass and load.
        let free = lengths.len() - 1;
        let (mut mass, mut load) = (vec![0.0; 3 * free], vec![0.0; 3 * free]);
        for k in 0..free {
            let m = 0.5 * (element_mass[k] + element_mass[k + 1]);
            for i in 0..3 {
                mass[3 * k + i] = m;
                load[3 * k + i] = 0.5 * (element_loads[k][i] + element_loads[k + 1][i]);
            }
        }
        let (mut col_ptr, mut row_idx) = (vec![0], Vec::new());
        for node in 0..free {
            for _ in 0..3 {
                for other in node.saturating_sub(1)..(node + 2).min(free) {
                    row_idx.extend(3 * other..3 * other + 3);
                }
                col_ptr.push(row_idx.len());
            }
        }
        let n = 3 * free;
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        Self {
            reference,
            lengths,
            ea,
            mass,
            load,
            up: first.plane.up,
            across: first.plane.normal(),
            along: parts[0].along,
            left: origin,
            parts,
            strings: Vec::new(),
            pattern,
        }
    }

    /// The same chain loaded by `aero` in each bar's current frame instead
    /// of the static state's mean wind force as a dead load: the dead load
    /// becomes the weight alone, `weight` N/m of unstretched length (a
    /// chain of one span).
    pub fn with_aero(self, aero: BarAero, weight: f64) -> Self {
        let mut chain = self;
        let load = [0.0, 0.0, -weight * chain.lengths[0]];
        chain.parts[0].element_load = load;
        chain.parts[0].aero = Some(aero);
        for (i, f) in chain.load.iter_mut().enumerate() {
            *f = load[i % 3];
        }
        chain
    }

    /// The same chain hung from `strings`: each adds its share of mass and
    /// dead load to its clamp node and its bar to the internal force.
    pub fn with_strings(mut self, strings: Vec<Hanger>) -> Self {
        for s in &strings {
            for i in 0..3 {
                let dof = 3 * (s.node - 1) + i;
                self.mass[dof] += s.clamp_mass;
                self.load[dof] += s.clamp_load[i];
            }
        }
        self.strings = strings;
        self
    }

    /// m/s, node k's velocity for the free-DOF velocity `v` (zero at the
    /// dead-ends).
    fn velocity(&self, v: &[f64], k: usize) -> Vec3 {
        if k == 0 || k == self.elements() {
            return [0.0; 3];
        }
        [v[3 * k - 3], v[3 * k - 2], v[3 * k - 1]]
    }

    /// Writes into `load` the external load (N, free DOFs) at the
    /// displacement `u` and velocity `v`: the dead load, plus the
    /// aerodynamic force of every bar, half on each end.
    pub fn external(&self, u: &[f64], v: &[f64], load: &mut [f64]) {
        self.external_with(|k| self.local(u, k), |k| self.velocity(v, k), load);
    }

    /// [`Self::external`] at the midpoint of two states (u₀, v₀), (u₁, v₁):
    /// the load the energy-momentum rule balances over its step.
    pub fn external_between(
        &self,
        (u0, u1): (&[f64], &[f64]),
        (v0, v1): (&[f64], &[f64]),
        load: &mut [f64],
    ) {
        self.external_with(
            |k| mean(self.local(u0, k), self.local(u1, k)),
            |k| mean(self.velocity(v0, k), self.velocity(v1, k)),
            load,
        );
    }

    fn external_with(
        &self,
        position: impl Fn(usize) -> Vec3,
        velocity: impl Fn(usize) -> Vec3,
        load: &mut [f64],
    ) {
        load.copy_from_slice(&self.load);
        let n = self.elements();
        for part in &self.parts {
            let Some(aero) = &part.aero else {
                continue;
            };
            let start = part.elements.start;
            let (mut xa, mut va) = (position(start), velocity(start));
            for el in part.elements.clone() {
                let (xb, vb) = (position(el + 1), velocity(el + 1));
                let f = aero.bar_force(difference(xb, xa), mean(va, vb));
                for (node, free) in [(el, el > 0), (el + 1, el + 1 < n)] {
                    if free {
                        for i in 0..3 {
                            load[3 * (node - 1) + i] += 0.5 * f[i];
                        }
                    }
                }
                (xa, va) = (xb, vb);
            }
        }
    }

    /// N (global), the external load the lumping leaves on the left
    /// (`left`) or right dead-end at the displacement `u` and velocity
    /// `v` (`None`: at rest): half its end bar's dead load and aerodynamic
    /// force.
    pub fn support_load(&self, u: &[f64], v: Option<&[f64]>, left: bool) -> Vec3 {
        let n = self.elements();
        let (a, b) = if left { (0, 1) } else { (n - 1, n) };
        let part = if left {
            &self.parts[0]
        } else {
            &self.parts[self.parts.len() - 1]
        };
        let f = part.aero.as_ref().map_or([0.0; 3], |aero| {
            let velocity = |k| v.map_or([0.0; 3], |v| self.velocity(v, k));
            let d = difference(self.local(u, b), self.local(u, a));
            aero.bar_force(d, mean(velocity(a), velocity(b)))
        });
        std::array::from_fn(|i| 0.5 * (part.element_load[i] + f[i]))
    }

    /// Number of elements.
    pub fn elements(&self) -> usize {
        self.reference.len() - 1
    }

    /// Number of free DOFs (3 per interior node).
    pub fn dofs(&self) -> usize {
        3 * (self.reference.len() - 2)
    }

    /// m, the chain's whole unstretched length.
    pub fn unstretched_length(&self) -> f64 {
        self.lengths.iter().sum()
    }

    /// The tangent's pattern.
    pub fn pattern(&self) -> &SymbolicSparseColMat<usize> {
        &self.pattern
    }

    /// Number of stored tangent values.
    pub fn stored(&self) -> usize {
        self.pattern.row_idx().len()
    }

    /// m, distance of node k's reference position along the first span's
    /// chord from the left support.
    pub fn chord_coordinate(&self, k: usize) -> f64 {
        let p = self.reference[k];
        (0..3).map(|i| p[i] * self.along[i]).sum()
    }

    /// The field `amplitude` · sin(πx/l) along `direction` on the free DOFs
    /// (m or m/s) of a one-span chain: x a node's reference position along
    /// the chord from the left support, l the chord's length
    /// ([`half_sines`], the velocity start's formula, with one half sine).
    pub fn half_sine(&self, amplitude: f64, direction: Vec3) -> Vec<f64> {
        let l = self.chord_coordinate(self.elements());
        let mut field = vec![0.0; self.dofs()];
        for k in 1..self.elements() {
            let s = half_sines(amplitude, 1, self.chord_coordinate(k), l);
            for i in 0..3 {
                field[3 * (k - 1) + i] = s * direction[i];
            }
        }
        field
    }

    /// m, current global position of node k for the free-DOF displacement
    /// `u` (for reports: the chain itself works in [`Self::local`]).
    pub fn position(&self, u: &[f64], k: usize) -> Vec3 {
        let p = self.local(u, k);
        [
            self.left[0] + p[0],
            self.left[1] + p[1],
            self.left[2] + p[2],
        ]
    }

    /// m, current position of node k for the free-DOF displacement `u`
    /// relative to the left dead-end.
    pub fn local(&self, u: &[f64], k: usize) -> Vec3 {
        let p = self.reference[k];
        if k == 0 || k == self.elements() {
            return p;
        }
        let d = &u[3 * (k - 1)..3 * k];
        [p[0] + d[0], p[1] + d[1], p[2] + d[2]]
    }

    /// Tension (N) and strain of element e for the displacement `u`.
    pub fn tension(&self, u: &[f64], e: usize) -> (f64, f64) {
        let (t, strain, _, _) = element_state(
            self.local(u, e),
            self.local(u, e + 1),
            self.lengths[e],
            self.ea,
        );
        (t, strain)
    }

    /// Tension (N), strain and unit vector (hinge to clamp) of string `s`
    /// for the displacement `u`.
    pub fn string_state(&self, u: &[f64], s: usize) -> (f64, f64, Vec3) {
        let h = &self.strings[s];
        let (t, strain, e, _) = element_state(h.hinge, self.local(u, h.node), h.length, h.ea);
        (t, strain, e)
    }

    /// Moves each string's clamp in `u` along the string back to its length
    /// at `rest`: a displacement start from the linear model moves a clamp
    /// normal to its rigid string, which stretches the stiff one by the
    /// second-order rise (N k a²/(2L) for a swing a).
    pub fn hold_strings(&self, rest: &[f64], u: &mut [f64]) {
        for s in &self.strings {
            let at_rest = norm(difference(self.local(rest, s.node), s.hinge));
            let d = difference(self.local(u, s.node), s.hinge);
            let scale = at_rest / norm(d);
            let p = self.reference[s.node];
            for i in 0..3 {
                u[3 * (s.node - 1) + i] = s.hinge[i] + scale * d[i] - p[i];
            }
        }
    }

    /// Slot of entry (row DOF r of free node a, column DOF c of free node b)
    /// in the pattern's values; |a − b| ≤ 1.
    fn slot(&self, a: usize, r: usize, b: usize, c: usize) -> usize {
        self.pattern.col_ptr()[3 * b + c] + 3 * (a - b.saturating_sub(1)) + r
    }

    /// The free-node index of node k (`None` at a dead-end).
    fn free(&self, k: usize) -> Option<usize> {
        (k > 0 && k < self.elements()).then(|| k - 1)
    }

    /// Writes the internal force f_int(u) into `force` and, when given, adds
    /// the tangent ∂f_int/∂u into `tangent` (pattern values).
    pub fn internal(&self, u: &[f64], force: &mut [f64], mut tangent: Option<&mut [f64]>) {
        force.fill(0.0);
        let (ea, n, wanted) = (self.ea, self.elements(), tangent.is_some());
        for el in 0..n {
            let (xa, xb) = (self.local(u, el), self.local(u, el + 1));
            let (pull, k) = bar_pull(xa, xb, self.lengths[el], ea, wanted);
            let ends = (self.free(el), self.free(el + 1));
            self.scatter(ends, pull, force, tangent.as_deref_mut().zip(k));
        }
        for s in &self.strings {
            let (pull, k) = bar_pull(s.hinge, self.local(u, s.node), s.length, s.ea, wanted);
            let ends = (None, self.free(s.node));
            self.scatter(ends, pull, force, tangent.as_deref_mut().zip(k));
        }
    }

    /// The discrete gradient of the strain energy between the displacements
    /// `u0` and `u1` ([`super::gradient`]): writes into `force` the internal
    /// force whose work on u₁ − u₀ is exactly the change of strain energy,
    /// and, when given, adds into `tangent` its derivative in u₁, made
    /// symmetric (the bar vector d₁ replaced by the midpoint d_mid in the
    /// stress's derivative, exact as d₁ → d₀) so the Cholesky factor can take
    /// it.
    pub fn discrete_gradient(
        &self,
        (u0, u1): (&[f64], &[f64]),
        force: &mut [f64],
        mut tangent: Option<&mut [f64]>,
    ) {
        force.fill(0.0);
        let (ea, n, wanted) = (self.ea, self.elements(), tangent.is_some());
        for el in 0..n {
            let d0 = difference(self.local(u0, el + 1), self.local(u0, el));
            let d1 = difference(self.local(u1, el + 1), self.local(u1, el));
            let (pull, k) = bar_gradient(d0, d1, self.lengths[el], ea, wanted);
            let ends = (self.free(el), self.free(el + 1));
            self.scatter(ends, pull, force, tangent.as_deref_mut().zip(k));
        }
        for s in &self.strings {
            let d0 = difference(self.local(u0, s.node), s.hinge);
            let d1 = difference(self.local(u1, s.node), s.hinge);
            let (pull, k) = bar_gradient(d0, d1, s.length, s.ea, wanted);
            let ends = (None, self.free(s.node));
            self.scatter(ends, pull, force, tangent.as_deref_mut().zip(k));
        }
    }

    /// Adds a bar's pull on its right node `pull` (−pull on its left one)
    /// into `force`, and its 3 × 3 block k (k on both nodes' diagonal
    /// blocks, −k off the diagonal) into the tangent's values; `ends` are
    /// the free-node indices of its ends (`None`: fixed, takes nothing).
    fn scatter(
        &self,
        (a, b): (Option<usize>, Option<usize>),
        pull: Vec3,
        force: &mut [f64],
        tangent: Option<(&mut [f64], [[f64; 3]; 3])>,
    ) {
        for i in 0..3 {
            if let Some(a) = a {
                force[3 * a + i] -= pull[i];
            }
            if let Some(b) = b {
                force[3 * b + i] += pull[i];
            }
        }
        let Some((values, k)) = tangent else {
            return;
        };
        for (r, row) in k.iter().enumerate() {
            for (c, k) in row.iter().enumerate() {
                for (p, q, sign) in [(a, a, 1.0), (b, b, 1.0), (a, b, -1.0), (b, a, -1.0)] {
                    if let (Some(p), Some(q)) = (p, q) {
                        let s = self.slot(p, r, q, c);
                        values[s] += sign * k;
                    }
                }
            }
        }
    }

    /// J, strain energy Σ ½ EA L₀ max(ε, 0)² of the bars and strings for
    /// the displacement `u`.
    pub fn strain_energy(&self, u: &[f64]) -> f64 {
        let bars = (0..self.elements())
            .map(|e| {
                let (_, strain) = self.tension(u, e);
                0.5 * self.ea * self.lengths[e] * strain.max(0.0).powi(2)
            })
            .sum::<f64>();
        let strings = (0..self.strings.len())
            .map(|s| {
                let (_, strain, _) = self.string_state(u, s);
                let h = &self.strings[s];
                0.5 * h.ea * h.length * strain.max(0.0).powi(2)
            })
            .sum::<f64>();
        bars + strings
    }

    /// J, the kinetic energy ½ vᵀ M v of the free-DOF velocity `v`.
    pub fn kinetic_energy(&self, v: &[f64]) -> f64 {
        0.5 * (self.mass.iter().zip(v))
            .map(|(m, v)| m * v * v)
            .sum::<f64>()
    }

    /// J, the work of the dead load on the displacement `u` from the
    /// reference.
    pub fn load_work(&self, u: &[f64]) -> f64 {
        self.load.iter().zip(u).map(|(f, u)| f * u).sum()
    }

    /// Overwrites `out` with A x for the pattern values `a`.
    pub fn multiply(&self, a: &[f64], x: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        let (col_ptr, rows) = (self.pattern.col_ptr(), self.pattern.row_idx());
        for j in 0..self.dofs() {
            for p in col_ptr[j]..col_ptr[j + 1] {
                out[rows[p]] += a[p] * x[j];
            }
        }
    }

    /// Adds `scale(m)` of each free DOF's mass m to the diagonal of the
    /// pattern values `a` (the mass matrix times a factor).
    pub fn add_mass(&self, a: &mut [f64], scale: impl Fn(f64) -> f64) {
        for (i, &m) in self.mass.iter().enumerate() {
            let node = i / 3;
            a[self.slot(node, i % 3, node, i % 3)] += scale(m);
        }
    }

    /// Factorises the pattern values `a` into `factor` (allocated on the
    /// first call, reused after); false when `a` is not positive definite.
    pub fn factorise(&self, a: &[f64], factor: &mut Option<BlockTridiagonalLdl>) -> bool {
        match factor {
            Some(f) => f.refactor(a),
            None => {
                *factor = BlockTridiagonalLdl::new(&self.pattern, a);
                factor.is_some()
            }
        }
    }
}
