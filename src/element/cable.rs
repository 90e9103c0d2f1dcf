//! Linear two-node cable element about the static sag (Irvine, *Cable
//! Structures*, MIT Press 1981, ch. 3; Irvine & Caughey 1974).
//!
//! Local DOFs, in order: `[p_a, w_a, p_b, w_b]`, with p the node's in-plane DOF
//! (m) and w its out-of-plane DOF (m). The element works in two transverse
//! components of the span: along the chord normal e_n (in the span's plane)
//! and along the plane's normal e_y; each node's DOF directions are projected
//! on them ([`Projection`]: the identity for interior nodes, whose v and w are
//! e_n and e_y themselves; the swing directions' components at a suspension
//! clamp).
//!
//! Transverse (geometric) stiffness: the element's static tension T over its
//! chord length l acts on the jump of each component, energy ½ (T/l) (Δv² +
//! Δw²). For the chain of straight elements through the catenary's nodes,
//! T/l = H/Δx exactly (the tension of every element has the same component H
//! along the span plane's horizontal): Irvine's shallow form ∫ H (v')² dx, in
//! the chord-based coordinates of the inclined cable.
//!
//! Mass: element mass m·ΔL0 (kg; mass per unstretched length times the
//! unstretched element length), distributed by the average of the consistent
//! (linear shape functions, (mΔL0/6)[2 1; 1 2]) and the lumped
//! ((mΔL0/2)[1 0; 0 1]) matrices, (mΔL0/12)[5 1; 1 5]. For the linear string
//! element the consistent mass overestimates a mode of wavenumber k by
//! (kh)²/24 in frequency and the lumped mass underestimates it by the same
//! amount, so the average is accurate to O((kh)⁴): the fifth harmonic at 100
//! elements per span is within 1e-6 instead of 1e-3. Stretching is
//! condensed into one additional tension per span, as in Irvine's theory
//! (see [`Cable::coupling`]); the conductor's longitudinal inertia is added
//! per span, not per element ([`super::LongitudinalInertia`]).

use super::{Element, Matrix, Vec3};

/// Components of a node's two DOF directions on the span's chord normal
/// e_n and plane normal e_y: `[dof][component]`, dof 0 the in-plane DOF,
/// 1 the out-of-plane DOF. The identity for interior nodes.
pub type Projection = [[f64; 2]; 2];

/// One cable element, ready for its matrices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cable {
    /// N/m, T/l = H/Δx.
    pub stiffness: f64,
    /// kg, m·ΔL0.
    pub mass: f64,
    /// Per end node, its DOFs' components on (e_n, e_y).
    pub projection: [Projection; 2],
    /// Slope of the element relative to the span's chord, Δz*/Δx*.
    pub slope: f64,
    /// Lumped mass (mΔL0/2)[1 0; 0 1] instead of the averaged one.
    pub lumped: bool,
}

/// Component-space pattern of the stiffness, per unit T/l.
const STIFFNESS: [[f64; 2]; 2] = [[1.0, -1.0], [-1.0, 1.0]];
/// Component-space pattern of the averaged mass, per unit m·ΔL0/12.
const MASS: [[f64; 2]; 2] = [[5.0, 1.0], [1.0, 5.0]];
/// The same of the lumped mass.
const LUMPED_MASS: [[f64; 2]; 2] = [[6.0, 0.0], [0.0, 6.0]];

/// The two-node mass pattern per unit (mass)/12, lumped or averaged: entry
/// `[a][b]` couples the element's nodes a and b (the twist's polar inertia
/// uses it too, [`super::torsion`]).
pub fn mass_pattern(lumped: bool) -> [[f64; 2]; 2] {
    if lumped {
        LUMPED_MASS
    } else {
        MASS
    }
}

impl Cable {
    /// The 4 × 4 stiffness in local DOF order (N/m).
    pub fn stiffness_into(&self, k: &mut [[f64; 4]; 4]) {
        self.fill(self.stiffness, STIFFNESS, k);
    }

    /// The 4 × 4 mass (consistent and lumped averaged, or lumped) in local
    /// DOF order (kg).
    pub fn mass_into(&self, m: &mut [[f64; 4]; 4]) {
        self.fill(self.mass / 12.0, self.mass_pattern(), m);
    }

    /// The mass's component-space pattern, per unit m·ΔL0/12: entry `[a][b]`
    /// couples the element's nodes a and b.
    pub fn mass_pattern(&self) -> [[f64; 2]; 2] {
        mass_pattern(self.lumped)
    }

    /// `scale · pattern` on each of the components (e_n, e_y), pulled back to
    /// the DOFs: entry (a i, b j) = scale · pattern[a][b] · Σ_c P_a[i][c] P_b[j][c].
    /// The sum is formed in the same order for (a i, b j) and (b j, a i), so
    /// the result is exactly symmetric.
    fn fill(&self, scale: f64, pattern: [[f64; 2]; 2], out: &mut [[f64; 4]; 4]) {
        let p = &self.projection;
        for a in 0..2 {
            for b in 0..2 {
                for i in 0..2 {
                    for j in 0..2 {
                        let overlap = p[a][i][0] * p[b][j][0] + p[a][i][1] * p[b][j][1];
                        out[2 * a + i][2 * b + j] = scale * pattern[a][b] * overlap;
                    }
                }
            }
        }
    }

    /// The element's share of its span's stretch, in local DOF order (m per m).
    ///
    /// Irvine's condensation in chord coordinates: the chord component h* of
    /// the additional tension is uniform along the span (quasi-static
    /// stretching), and compatibility summed over the elements reads
    /// h* L_e / EA = u*_b − u*_a + Σ_e s_e (v_b − v_a)_e, with s_e the element
    /// slope relative to the chord, v the chord-normal displacement and u* the
    /// chord-wise displacement of the span's ends. This returns the element's
    /// term s_e (v_b − v_a) as coefficients on its DOFs; v up makes an upward
    /// motion of a sagging span (s_e increasing along it) slacken it.
    pub fn coupling(&self) -> [f64; 4] {
        let p = &self.projection;
        let s = self.slope;
        [
            -s * p[0][0][0],
            -s * p[0][1][0],
            s * p[1][0][0],
            s * p[1][1][0],
        ]
    }

    /// Kinetic energy measure qᵀ M q (kg·m²) of local DOF values `q`, split
    /// into the chord-normal (in-plane) and the plane-normal (out-of-plane)
    /// component.
    pub fn energy_by_component(&self, q: [f64; 4]) -> [f64; 2] {
        let p = &self.projection;
        let component = |a: usize, c: usize| p[a][0][c] * q[2 * a] + p[a][1][c] * q[2 * a + 1];
        let (scale, pattern) = (self.mass / 12.0, self.mass_pattern());
        [0, 1].map(|c| {
            let x = [component(0, c), component(1, c)];
            scale
                * (x[0] * (pattern[0][0] * x[0] + pattern[0][1] * x[1])
                    + x[1] * (pattern[1][0] * x[0] + pattern[1][1] * x[1]))
        })
    }
}

/// A cable element of a span, with its DOFs: the [`Element`] the
/// assembler sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableElement {
    pub span: usize,
    /// Global nodes a and b.
    pub nodes: [usize; 2],
    /// Global DOFs in local order `[p_a, w_a, p_b, w_b]`, `None` where a
    /// dead-end holds the node.
    pub dofs: [Option<usize>; 4],
    pub cable: Cable,
    /// Unit e_n and e_y of the span (global x, y, z).
    pub axes: [Vec3; 2],
    /// Per end node and DOF, which of the components (e_n, e_y) its
    /// direction can have in any state: one each at an interior node
    /// (its DOFs are e_n and e_y themselves), both at a suspension clamp
    /// (its swing directions follow the string).
    pub reach: [[[bool; 2]; 2]; 2],
}

impl CableElement {
    /// The components (e_n, e_y) of end `end` (0 or 1) for the global
    /// field `x`.
    fn components(&self, end: usize, x: &[f64]) -> [f64; 2] {
        let p = &self.cable.projection[end];
        let mut c = [0.0; 2];
        for (i, dof) in self.dofs[2 * end..2 * end + 2].iter().enumerate() {
            if let Some(d) = dof {
                c[0] += p[i][0] * x[*d];
                c[1] += p[i][1] * x[*d];
            }
        }
        c
    }
}

impl Element for CableElement {
    fn nodes(&self) -> &[usize] {
        &self.nodes
    }

    fn dofs(&self) -> &[Option<usize>] {
        &self.dofs
    }

    fn couples(&self, a: usize, b: usize) -> bool {
        let (ra, rb) = (self.reach[a / 2][a % 2], self.reach[b / 2][b % 2]);
        (ra[0] && rb[0]) || (ra[1] && rb[1])
    }

    fn writes(&self, matrix: Matrix) -> bool {
        matrix != Matrix::Damping
    }

    fn matrix_into(&self, matrix: Matrix, out: &mut [f64]) {
        let mut block = [[0.0; 4]; 4];
        match matrix {
            Matrix::Mass => self.cable.mass_into(&mut block),
            _ => self.cable.stiffness_into(&mut block),
        }
        out.copy_from_slice(block.as_flattened());
    }

    fn node_force(&self, matrix: Matrix, node: usize, x: &[f64]) -> Option<Vec3> {
        let s = self.nodes.iter().position(|&n| n == node)?;
        let o = 1 - s;
        let (xs, xo) = (self.components(s, x), self.components(o, x));
        let (own, other) = match matrix {
            Matrix::Stiffness => (self.cable.stiffness, -self.cable.stiffness),
            Matrix::Mass => {
                let (m, pattern) = (self.cable.mass / 12.0, self.cable.mass_pattern());
                (m * pattern[s][s], m * pattern[s][o])
            }
            Matrix::Damping => return None,
        };
        let g = [0, 1].map(|c| own * xs[c] + other * xo[c]);
        let [en, ey] = self.axes;
        Some([0, 1, 2].map(|i| -(g[0] * en[i] + g[1] * ey[i])))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Node a a suspension clamp whose in-plane DOF has chord-normal
    /// component 0.8, node b interior.
    fn element() -> Cable {
        Cable {
            stiffness: 250.0,
            mass: 3.0,
            projection: [[[0.8, 0.0], [0.0, 1.0]], [[1.0, 0.0], [0.0, 1.0]]],
            slope: -0.05,
            lumped: false,
        }
    }

    #[test]
    fn rigid_out_of_plane_translation_is_free_and_mass_is_total() {
        let e = element();
        let (mut k, mut m) = ([[0.0; 4]; 4], [[0.0; 4]; 4]);
        e.stiffness_into(&mut k);
        e.mass_into(&mut m);
        let w = [0.0, 1.0, 0.0, 1.0];
        let kw: f64 = (0..4)
            .map(|i| (0..4).map(|j| k[i][j] * w[j]).sum::<f64>().abs())
            .sum();
        let mw: f64 = (0..4)
            .map(|i| (0..4).map(|j| w[i] * m[i][j] * w[j]).sum::<f64>())
            .sum();
        assert_eq!(kw, 0.0);
        assert!((mw - 3.0).abs() < 1e-15);
        for i in 0..4 {
            for j in 0..4 {
                assert_eq!(k[i][j], k[j][i]);
                assert_eq!(m[i][j], m[j][i]);
            }
        }
    }

    #[test]
    fn chord_normal_jump_carries_the_tension_stiffness() {
        let e = element();
        let mut k = [[0.0; 4]; 4];
        e.stiffness_into(&mut k);
        // Unit chord-normal displacement of node a only: p_a = 1 / 0.8.
        let q = [1.0 / 0.8, 0.0, 0.0, 0.0];
        let energy: f64 = (0..4)
            .map(|i| (0..4).map(|j| q[i] * k[i][j] * q[j]).sum::<f64>())
            .sum();
        assert!((energy - 250.0).abs() < 1e-12);
        let b = e.coupling();
        assert!((b[0] * q[0] - 0.05).abs() < 1e-15);
    }

    #[test]
    fn a_tilted_dof_shares_its_energy_between_the_components() {
        let mut e = element();
        let (c, s) = (0.6, 0.8);
        e.projection[0] = [[c, s], [-s, c]];
        let mut m = [[0.0; 4]; 4];
        e.mass_into(&mut m);
        let q = [1.0, 0.5, -0.2, 0.3];
        let total: f64 = (0..4)
            .map(|i| (0..4).map(|j| q[i] * m[i][j] * q[j]).sum::<f64>())
            .sum();
        let [n, y] = e.energy_by_component(q);
        assert!((n + y - total).abs() < 1e-14 * total);
        assert!(n > 0.0 && y > 0.0);
    }
}
