//! One span as a chain of two-node, tension-only bars with three
//! translations per node (global x, y, z), between two fixed ends.
//!
//! Element e joins nodes e and e + 1 with unstretched length L₀ = l₀/n. From
//! the current positions, d = x_b − x_a, l = |d|, e = d/l, the engineering
//! strain ε = (l − L₀)/L₀ gives the tension T = EA·max(ε, 0). The internal
//! force is −T e at node a and +T e at node b; its tangent block is
//! k = (EA/L₀)·[ε > 0]·e eᵀ + (T/l)(I − e eᵀ) (material + geometric), so a slack
//! element adds nothing. Mass and load are lumped, L₀ times the per-length
//! values at each interior node. For the energy-conserving step the chain
//! also gives the discrete gradient of its strain energy between two
//! displacements ([`Chain::discrete_gradient`], [`super::gradient`]).

use super::aero::BarAero;
use super::gradient;
use crate::linalg::block_tridiagonal::BlockTridiagonalLdl;
use crate::statics::SpanState;
use crate::transient::initial::half_sines;
use faer::sparse::SymbolicSparseColMat;

type Vec3 = [f64; 3];

/// A span's chain: reference geometry, lumped mass and load, and the CSC
/// pattern of its tangent (3 × 3 blocks, node-major, both triangles).
#[derive(Debug, Clone)]
pub struct Chain {
    /// m, positions of the n + 1 nodes at the reference (the elastic
    /// catenary of the static state) relative to the left support `left`
    /// (global axes), dead-ends first and last. Relative, so that a bar
    /// vector keeps the round-off of a span's size wherever the span lies: a
    /// span 30 km from the origin would otherwise lose three digits to the
    /// coordinates and its Newton increment floor above the step's
    /// tolerance.
    pub reference: Vec<Vec3>,
    /// m, unstretched length of every element.
    pub element_length: f64,
    /// N.
    pub ea: f64,
    /// kg, lumped mass of every interior node.
    pub node_mass: f64,
    /// N, lumped dead load (x, y, z) of every interior node: the weight,
    /// and the mean wind force of the static state unless `aero` loads the
    /// bars instead.
    pub node_load: Vec3,
    /// The aerodynamic load in each bar's current frame, if any
    /// ([`Chain::with_aero`]).
    pub aero: Option<BarAero>,
    /// Unit vectors of the span's plane at the static state: in-plane normal
    /// to the chord ("up") and out-of-plane (`up × along`).
    pub up: Vec3,
    pub across: Vec3,
    /// Unit vector along the chord, left to right, and the chord's start.
    pub along: Vec3,
    pub left: Vec3,
    pattern: SymbolicSparseColMat<usize>,
}

/// The 3 × 3 block of entries `entry(r, c)`.
fn block(entry: impl Fn(usize, usize) -> f64) -> [[f64; 3]; 3] {
    std::array::from_fn(|r| std::array::from_fn(|c| entry(r, c)))
}

/// b − a.
fn difference(b: Vec3, a: Vec3) -> Vec3 {
    [b[0] - a[0], b[1] - a[1], b[2] - a[2]]
}

/// Euclidean length.
fn norm(d: Vec3) -> f64 {
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// Tension (N) and strain of one element for the node positions a, b, and
/// its unit vector and current length.
fn element_state(xa: Vec3, xb: Vec3, l0: f64, ea: f64) -> (f64, f64, Vec3, f64) {
    let d = difference(xb, xa);
    let l = norm(d);
    let strain = (l - l0) / l0;
    let e = [d[0] / l, d[1] / l, d[2] / l];
    (ea * strain.max(0.0), strain, e, l)
}

impl Chain {
    /// The chain of `elements` elements on a solved span (between dead-ends:
    /// the ends stay fixed).
    pub fn new(span: &SpanState, elements: usize, ea: f64) -> Self {
        let l0 = span.catenary.unstretched_length;
        let element_length = l0 / elements as f64;
        // The catenary's own offsets from the left clamp, not global
        // positions less `left` (that would keep the global round-off).
        let reference = (0..=elements)
            .map(|k| {
                let (along, up) = span.catenary.position(l0 * k as f64 / elements as f64);
                span.plane.to_global(along, up)
            })
            .collect::<Vec<_>>();
        let free = elements - 1;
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
        let chord = difference(span.right, span.left);
        let c = norm(chord);
        Self {
            reference,
            element_length,
            ea,
            node_mass: span.mass_per_length * element_length,
            node_load: [
                0.0,
                span.load[0] * element_length,
                span.load[1] * element_length,
            ],
            up: span.plane.up,
            across: span.plane.normal(),
            along: [chord[0] / c, chord[1] / c, chord[2] / c],
            left: span.left,
            aero: None,
            pattern,
        }
    }

    /// The same chain loaded by `aero` in each bar's current frame instead
    /// of the static state's mean wind force as a dead load: the dead load
    /// becomes the weight alone, `weight` N/m of unstretched length.
    pub fn with_aero(self, aero: BarAero, weight: f64) -> Self {
        Self {
            node_load: [0.0, 0.0, -weight * self.element_length],
            aero: Some(aero),
            ..self
        }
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
        let mid = |a: Vec3, b: Vec3| {
            [
                0.5 * (a[0] + b[0]),
                0.5 * (a[1] + b[1]),
                0.5 * (a[2] + b[2]),
            ]
        };
        self.external_with(
            |k| mid(self.local(u0, k), self.local(u1, k)),
            |k| mid(self.velocity(v0, k), self.velocity(v1, k)),
            load,
        );
    }

    fn external_with(
        &self,
        position: impl Fn(usize) -> Vec3,
        velocity: impl Fn(usize) -> Vec3,
        load: &mut [f64],
    ) {
        for (i, f) in load.iter_mut().enumerate() {
            *f = self.node_load[i % 3];
        }
        let Some(aero) = &self.aero else {
            return;
        };
        let n = self.elements();
        let (mut xa, mut va) = (position(0), velocity(0));
        for el in 0..n {
            let (xb, vb) = (position(el + 1), velocity(el + 1));
            let mean = [
                0.5 * (va[0] + vb[0]),
                0.5 * (va[1] + vb[1]),
                0.5 * (va[2] + vb[2]),
            ];
            let f = aero.bar_force(difference(xb, xa), mean);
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

    /// N (global), the external load the lumping leaves on the left
    /// (`left`) or right support node at the displacement `u` and velocity
    /// `v` (`None`: at rest): half its end bar's dead load and aerodynamic
    /// force.
    pub fn support_load(&self, u: &[f64], v: Option<&[f64]>, left: bool) -> Vec3 {
        let n = self.elements();
        let (a, b) = if left { (0, 1) } else { (n - 1, n) };
        let f = self.aero.as_ref().map_or([0.0; 3], |aero| {
            let velocity = |k| v.map_or([0.0; 3], |v| self.velocity(v, k));
            let (va, vb) = (velocity(a), velocity(b));
            let d = difference(self.local(u, b), self.local(u, a));
            aero.bar_force(
                d,
                [
                    0.5 * (va[0] + vb[0]),
                    0.5 * (va[1] + vb[1]),
                    0.5 * (va[2] + vb[2]),
                ],
            )
        });
        std::array::from_fn(|i| 0.5 * (self.node_load[i] + f[i]))
    }

    /// Number of elements.
    pub fn elements(&self) -> usize {
        self.reference.len() - 1
    }

    /// Number of free DOFs (3 per interior node).
    pub fn dofs(&self) -> usize {
        3 * (self.reference.len() - 2)
    }

    /// The tangent's pattern.
    pub fn pattern(&self) -> &SymbolicSparseColMat<usize> {
        &self.pattern
    }

    /// Number of stored tangent values.
    pub fn stored(&self) -> usize {
        self.pattern.row_idx().len()
    }

    /// m, distance of node k's reference position along the chord from the
    /// left support.
    pub fn chord_coordinate(&self, k: usize) -> f64 {
        let p = self.reference[k];
        (0..3).map(|i| p[i] * self.along[i]).sum()
    }

    /// The field `amplitude` · sin(πx/l) along `direction` on the free DOFs
    /// (m or m/s): x a node's reference position along the chord from the
    /// left support, l the chord's length ([`half_sines`], the velocity
    /// start's formula, with one half sine).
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
    /// relative to the left support.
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
            self.element_length,
            self.ea,
        );
        (t, strain)
    }

    /// Slot of entry (row DOF r of free node a, column DOF c of free node b)
    /// in the pattern's values; |a − b| ≤ 1.
    fn slot(&self, a: usize, r: usize, b: usize, c: usize) -> usize {
        self.pattern.col_ptr()[3 * b + c] + 3 * (a - b.saturating_sub(1)) + r
    }

    /// Writes the internal force f_int(u) into `force` and, when given, adds
    /// the tangent ∂f_int/∂u into `tangent` (pattern values).
    pub fn internal(&self, u: &[f64], force: &mut [f64], mut tangent: Option<&mut [f64]>) {
        force.fill(0.0);
        let (l0, ea, n) = (self.element_length, self.ea, self.elements());
        for el in 0..n {
            let (t, strain, e, l) = element_state(self.local(u, el), self.local(u, el + 1), l0, ea);
            let pull = [t * e[0], t * e[1], t * e[2]];
            let stiffness = tangent.is_some().then(|| {
                let material = if strain > 0.0 { ea / l0 } else { 0.0 };
                let geometric = t / l;
                block(|r, c| {
                    let eye = if r == c { 1.0 } else { 0.0 };
                    material * e[r] * e[c] + geometric * (eye - e[r] * e[c])
                })
            });
            self.scatter(el, pull, force, tangent.as_deref_mut().zip(stiffness));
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
        let (l0, ea, n) = (self.element_length, self.ea, self.elements());
        for el in 0..n {
            let d0 = difference(self.local(u0, el + 1), self.local(u0, el));
            let d1 = difference(self.local(u1, el + 1), self.local(u1, el));
            let length1 = norm(d1);
            let (s, slope) = gradient::stress(norm(d0) / l0, length1 / l0, ea);
            let mid = [
                0.5 * (d0[0] + d1[0]),
                0.5 * (d0[1] + d1[1]),
                0.5 * (d0[2] + d1[2]),
            ];
            let pull = [s / l0 * mid[0], s / l0 * mid[1], s / l0 * mid[2]];
            let stiffness = tangent.is_some().then(|| {
                let (spring, stiffening) = (0.5 * s / l0, slope / (l0 * l0 * length1));
                block(|r, c| {
                    let eye = if r == c { 1.0 } else { 0.0 };
                    spring * eye + stiffening * mid[r] * mid[c]
                })
            });
            self.scatter(el, pull, force, tangent.as_deref_mut().zip(stiffness));
        }
    }

    /// Adds element `el`'s pull on its right node `pull` (−pull on its left
    /// one) into `force`, and its 3 × 3 block k (k on both nodes' diagonal
    /// blocks, −k off the diagonal) into the tangent's values; dead-end
    /// nodes take nothing.
    fn scatter(
        &self,
        el: usize,
        pull: Vec3,
        force: &mut [f64],
        tangent: Option<(&mut [f64], [[f64; 3]; 3])>,
    ) {
        let n = self.elements();
        // Free-node indices of the element's ends (None at a dead-end).
        let a = (el > 0).then(|| el - 1);
        let b = (el + 1 < n).then_some(el);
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

    /// J, strain energy Σ ½ EA L₀ max(ε, 0)² for the displacement `u`.
    pub fn strain_energy(&self, u: &[f64]) -> f64 {
        (0..self.elements())
            .map(|e| {
                let (_, strain) = self.tension(u, e);
                0.5 * self.ea * self.element_length * strain.max(0.0).powi(2)
            })
            .sum()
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

    /// Adds `scale` to the diagonal of the pattern values `a`.
    pub fn add_diagonal(&self, a: &mut [f64], scale: f64) {
        for i in 0..self.dofs() {
            let node = i / 3;
            a[self.slot(node, i % 3, node, i % 3)] += scale;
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
