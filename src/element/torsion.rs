//! The conductor's twist ϑ about the line (issue 21, docs/torsion.md
//! "Structure"): a two-node element on the twist of an element's nodes and,
//! through the eccentric ice, on their translations; and the spring of a
//! suspension clamp that restrains the twist.
//!
//! Local DOFs, in order: `[p_a, w_a, ϑ_a, p_b, w_b, ϑ_b]` (m, m, rad), p and
//! w the nodes' translations as in [`super::cable`]. Per unit length, with
//! linear shape functions over the element's unstretched length l:
//! - stiffness: GJ ϑ′² (GJ/l [1 −1; −1 1]), plus the gravity term of the
//!   eccentric ice: its mass centre sits at e (cos ψ, sin ψ) in (y, z),
//!   ψ = ψ₀ + ϑ, so its weight has potential m_ice g e sin ψ per length and a
//!   stiffness k_g = −m_ice g e sin ψ about the static twist (positive, a
//!   pendulum, when the ice hangs below the axis);
//! - mass: the polar inertia I ϑ̇², and the first moment S = m_ice e coupling
//!   the twist with the translations: the ice's mass centre moves by
//!   e (−sin ψ, cos ψ) ϑ, so a translation DOF of direction d couples with
//!   S d · (0, −sin ψ, cos ψ) (the issue's −S sin ψ on y and S cos ψ on z,
//!   projected on the DOF directions, which tilt with the swing).
//!
//! Both are distributed on the nodes by the cable's mass pattern
//! ([`super::cable::mass_pattern`]: averaged consistent/lumped, or lumped per
//! `[mesh] mass`), the same O((kh)⁴) accuracy for the twist's string
//! equation. ψ is the element's mean static ψ₀ + (ϑ_a + ϑ_b)/2.

use super::cable::mass_pattern;
use super::{Element, Matrix, Vec3};

/// Local indices of the twist DOFs.
const TWISTS: [usize; 2] = [2, 5];

/// One element's torsion data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Twist {
    /// N·m/rad, GJ / l.
    pub stiffness: f64,
    /// m, l (unstretched).
    pub length: f64,
    /// kg·m²/m, I = I_conductor + I_ice + m_ice e² about the axis.
    pub inertia: f64,
    /// kg·m/m, S = m_ice e.
    pub first_moment: f64,
    /// N·m/m per rad, k_g = −m_ice g e sin ψ.
    pub gravity_stiffness: f64,
    /// Lumped mass pattern instead of the averaged one.
    pub lumped: bool,
}

/// The twist element between two nodes of a span: the [`Element`] the
/// assembler sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionElement {
    pub span: usize,
    pub nodes: [usize; 2],
    /// Global DOFs in local order `[p_a, w_a, ϑ_a, p_b, w_b, ϑ_b]`, `None`
    /// where a support holds them.
    pub dofs: [Option<usize>; 6],
    /// Per end and translation DOF, d · o: the component of its direction on
    /// o = (0, −sin ψ, cos ψ), the direction in which a twist moves the
    /// ice's mass centre.
    pub lever: [[f64; 2]; 2],
    /// o (global x, y, z).
    pub offset_direction: Vec3,
    pub twist: Twist,
}

impl TorsionElement {
    /// m, the mass weight of nodes a, b: pattern[a][b] l / 12.
    fn weight(&self, a: usize, b: usize) -> f64 {
        mass_pattern(self.twist.lumped)[a][b] * self.twist.length / 12.0
    }

    /// kg·m², ϑᵀ M_ϑϑ ϑ of the element's twists in the global field `x`
    /// (its torsional share of a shape's kinetic-energy measure).
    pub fn twist_energy(&self, x: faer::ColRef<'_, f64>) -> f64 {
        let t = [2, 5].map(|i| self.dofs[i].map_or(0.0, |d| x[d]));
        let mut energy = 0.0;
        for p in 0..2 {
            for q in 0..2 {
                energy += self.twist.inertia * self.weight(p, q) * t[p] * t[q];
            }
        }
        energy
    }
}

impl Element for TorsionElement {
    fn nodes(&self) -> &[usize] {
        &self.nodes
    }

    fn dofs(&self) -> &[Option<usize>] {
        &self.dofs
    }

    fn couples(&self, a: usize, b: usize) -> bool {
        match (TWISTS.contains(&a), TWISTS.contains(&b)) {
            (true, true) => true,
            (false, false) => false,
            _ => self.twist.first_moment != 0.0,
        }
    }

    fn writes(&self, matrix: Matrix) -> bool {
        matrix != Matrix::Damping
    }

    fn matrix_into(&self, matrix: Matrix, out: &mut [f64]) {
        out.fill(0.0);
        let t = &self.twist;
        for (p, &i) in TWISTS.iter().enumerate() {
            for (q, &j) in TWISTS.iter().enumerate() {
                let w = self.weight(p, q);
                out[i * 6 + j] = match matrix {
                    Matrix::Mass => t.inertia * w,
                    _ => {
                        let sign = if p == q { 1.0 } else { -1.0 };
                        sign * t.stiffness + t.gravity_stiffness * w
                    }
                };
            }
        }
        if matrix == Matrix::Mass && t.first_moment != 0.0 {
            for p in 0..2 {
                for (c, lever) in self.lever[p].iter().enumerate() {
                    let i = 3 * p + c;
                    for (q, &j) in TWISTS.iter().enumerate() {
                        let m = t.first_moment * self.weight(p, q) * lever;
                        out[i * 6 + j] = m;
                        out[j * 6 + i] = m;
                    }
                }
            }
        }
    }

    fn node_force(&self, matrix: Matrix, node: usize, x: &[f64]) -> Option<Vec3> {
        let s = self.nodes.iter().position(|&n| n == node)?;
        if matrix != Matrix::Mass {
            return Some([0.0; 3]);
        }
        // The ice's first moment: −S Σ_q w_sq ϑ̈_q along o.
        let moment: f64 = (0..2)
            .filter_map(|q| self.dofs[TWISTS[q]].map(|d| self.weight(s, q) * x[d]))
            .sum();
        let f = -self.twist.first_moment * moment;
        Some(self.offset_direction.map(|o| f * o))
    }
}

/// A suspension clamp's spring on the twist (`[[support]] twist = k`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwistSpring {
    pub support: usize,
    pub node: usize,
    /// The clamp's twist DOF.
    pub dofs: [Option<usize>; 1],
    /// N·m/rad.
    pub stiffness: f64,
}

impl Element for TwistSpring {
    fn nodes(&self) -> &[usize] {
        std::slice::from_ref(&self.node)
    }

    fn dofs(&self) -> &[Option<usize>] {
        &self.dofs
    }

    fn writes(&self, matrix: Matrix) -> bool {
        matrix == Matrix::Stiffness
    }

    fn matrix_into(&self, _: Matrix, out: &mut [f64]) {
        out[0] = self.stiffness;
    }

    fn node_force(&self, _: Matrix, node: usize, _: &[f64]) -> Option<Vec3> {
        (node == self.node).then_some([0.0; 3])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn element(first_moment: f64) -> TorsionElement {
        TorsionElement {
            span: 0,
            nodes: [1, 2],
            dofs: [Some(0), Some(1), Some(2), Some(3), Some(4), Some(5)],
            lever: [[0.6, 0.8], [0.6, 0.8]],
            offset_direction: [0.0, 0.8, 0.6],
            twist: Twist {
                stiffness: 50.0,
                length: 2.0,
                inertia: 1e-3,
                first_moment,
                gravity_stiffness: 0.3,
                lumped: false,
            },
        }
    }

    #[test]
    fn blocks_are_symmetric_and_a_rigid_twist_feels_only_gravity() {
        let e = element(4e-3);
        let (mut k, mut m) = ([0.0; 36], [0.0; 36]);
        e.matrix_into(Matrix::Stiffness, &mut k);
        e.matrix_into(Matrix::Mass, &mut m);
        for i in 0..6 {
            for j in 0..6 {
                assert_eq!(k[i * 6 + j], k[j * 6 + i]);
                assert_eq!(m[i * 6 + j], m[j * 6 + i]);
                if !e.couples(i, j) {
                    assert_eq!((k[i * 6 + j], m[i * 6 + j]), (0.0, 0.0));
                }
            }
        }
        // A uniform twist: no GJ energy, k_g l and I l of the whole element.
        let q = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0];
        let quad = |a: &[f64; 36]| -> f64 { (0..36).map(|k| q[k / 6] * a[k] * q[k % 6]).sum() };
        assert!((quad(&k) - 0.3 * 2.0).abs() < 1e-14);
        assert!((quad(&m) - 1e-3 * 2.0).abs() < 1e-17);
        // A uniform twist with a uniform translation along o = the lever:
        // the cross energy is 2 S l (d·o).
        let r = [0.6, 0.8, 1.0, 0.6, 0.8, 1.0];
        let cross: f64 = (0..36)
            .filter(|k| TWISTS.contains(&(k % 6)) && !TWISTS.contains(&(k / 6)))
            .map(|k| r[k / 6] * m[k] * r[k % 6])
            .sum();
        assert!((cross - 4e-3 * 2.0 * (0.6 * 0.6 + 0.8 * 0.8)).abs() < 1e-15);
    }
}
