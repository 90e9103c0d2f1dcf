//! A detuning pendulum (`[[pendulum]]`, issue 24): a mass m on a rigid,
//! massless arm of length a clamped to the conductor at a point, the arm at
//! γ counter-clockwise from +y at the static state.
//!
//! The mass sits at a (cos γ, sin γ) in (y, z) from the axis; a twist ϑ
//! moves it by a (−sin γ, cos γ) ϑ = a o ϑ. So, at the point (the linear
//! shape functions N_a, N_b of [`super::attachment`] on the translations
//! and the twists alike):
//! - mass: m in every direction (the point mass's m I), the polar inertia
//!   J = m a² on the twist, and the first moment S = m a coupling a
//!   translation DOF of direction d with the twist by S (d · o), the terms
//!   of eccentric ice ([`super::torsion`]) concentrated at a point;
//! - stiffness: the weight's potential m g a sin(γ + ϑ) gives
//!   k_g = −m g a sin γ on the twist (a pendulum, m g a, when it hangs
//!   straight down).
//!
//! The weight itself is not in the statics (as a point mass's), nor is its
//! torque m g a cos γ on the static twist: a hanging arm (γ = −90°) has none.

use super::attachment::{Attachment, Tensor};
use super::{Element, Matrix, Vec3};
use crate::mesh::Mesh;
use crate::model::Section;
use std::sync::Arc;

/// The most translation DOFs at a point: two nodes of two.
const MAX_TRANSLATIONS: usize = 4;

/// A detuning pendulum on its mesh: the [`Element`] the assembler sees.
#[derive(Debug, Clone, PartialEq)]
pub struct DetuningPendulum {
    pub at: Attachment,
    /// The attachment's translations, then the twists `[ϑ_a, ϑ_b]`.
    dofs: Vec<Option<usize>>,
    /// kg.
    pub mass: f64,
    /// kg·m², J = m a².
    pub polar_inertia: f64,
    /// kg·m, S = m a.
    pub first_moment: f64,
    /// N·m/rad, k_g = −m g a sin γ.
    pub gravity_stiffness: f64,
    /// o = (0, −sin γ, cos γ) (global x, y, z): where a twist moves the mass.
    pub offset_direction: Vec3,
}

/// The builder registered in [`super::ATTACHMENTS`].
pub fn build(section: &Section, mesh: &Mesh) -> Vec<Arc<dyn Element>> {
    (section.pendulums.iter())
        .map(|p| {
            let at = Attachment::locate(mesh, p.span, p.position);
            let dofs = at.dofs().iter().copied().chain(at.twists(mesh)).collect();
            let (m, a) = (p.mass, p.arm);
            Arc::new(DetuningPendulum {
                at,
                dofs,
                mass: m,
                polar_inertia: m * a * a,
                first_moment: m * a,
                gravity_stiffness: -m * section.gravity * a * p.angle.sin(),
                offset_direction: [0.0, -p.angle.sin(), p.angle.cos()],
            }) as Arc<dyn Element>
        })
        .collect()
}

impl DetuningPendulum {
    /// The number of translation DOFs (the twists follow them).
    fn translation_count(&self) -> usize {
        self.at.dofs().len()
    }

    fn mass_tensor(&self) -> Tensor {
        let m = self.mass;
        [[m, 0.0, 0.0], [0.0, m, 0.0], [0.0, 0.0, m]]
    }
}

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Element for DetuningPendulum {
    fn nodes(&self) -> &[usize] {
        &self.at.nodes
    }

    fn dofs(&self) -> &[Option<usize>] {
        &self.dofs
    }

    fn couples(&self, a: usize, b: usize) -> bool {
        let nt = self.translation_count();
        if a < nt && b < nt {
            self.at.couples(a, b)
        } else {
            true
        }
    }

    fn writes(&self, matrix: Matrix) -> bool {
        matrix != Matrix::Damping
    }

    fn matrix_into(&self, matrix: Matrix, out: &mut [f64]) {
        out.fill(0.0);
        let (nt, n) = (self.translation_count(), self.dofs.len());
        let w = self.at.weights;
        let twist = match matrix {
            Matrix::Mass => self.polar_inertia,
            _ => self.gravity_stiffness,
        };
        // w_p w_q first, so that the block is exactly symmetric.
        for p in 0..2 {
            for q in 0..2 {
                out[(nt + p) * n + nt + q] = twist * (w[p] * w[q]);
            }
        }
        if matrix != Matrix::Mass {
            return;
        }
        let mut block = [0.0; MAX_TRANSLATIONS * MAX_TRANSLATIONS];
        self.at
            .block_into(&self.mass_tensor(), &mut block[..nt * nt]);
        for i in 0..nt {
            out[i * n..i * n + nt].copy_from_slice(&block[i * nt..(i + 1) * nt]);
        }
        for (i, (p, d)) in self.at.translations().enumerate() {
            let lever = self.first_moment * dot(d, self.offset_direction);
            for q in 0..2 {
                let m = lever * (w[p] * w[q]);
                out[i * n + nt + q] = m;
                out[(nt + q) * n + i] = m;
            }
        }
    }

    /// The node's share of the mass's inertia force, −N_s (m r̈ + S o ϑ̈)
    /// at the point, for M; nothing for K (the gravity stiffness is a torque).
    fn node_force(&self, matrix: Matrix, node: usize, x: &[f64]) -> Option<Vec3> {
        let s = self.at.nodes.iter().position(|&k| k == node)?;
        if matrix != Matrix::Mass {
            return Some([0.0; 3]);
        }
        let translation = self.at.node_force(&self.mass_tensor(), node, x)?;
        let nt = self.translation_count();
        let twist: f64 = (0..2)
            .filter_map(|q| self.dofs[nt + q].map(|d| self.at.weights[q] * x[d]))
            .sum();
        let f = -self.at.weights[s] * self.first_moment * twist;
        Some([0, 1, 2].map(|c| translation[c] + f * self.offset_direction[c]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::DofKind;

    /// A level 200 m span with the twist on and a pendulum at `position`,
    /// its arm at −60°; the pendulum's element.
    fn pendulum(position: f64) -> (Mesh, Arc<dyn Element>) {
        let text = format!(
            "title = \"t\"\n[conductor]\ndiameter = 0.03\nmass_per_length = 1.5\nea = 3e7\n\
             torsional_stiffness = 100.0\n[tension]\nhorizontal = 20000.0\n[mesh]\n\
             elements_per_span = 10\n[[support]]\nx = 0.0\nz = 30.0\nkind = \"dead-end\"\n\
             [[support]]\nx = 200.0\nz = 30.0\nkind = \"dead-end\"\n[[pendulum]]\nspan = 1\n\
             position = {position}\nmass = 3.0\narm = 0.25\nangle_deg = -60.0\n"
        );
        let section = Section::from_toml(&text, "t").unwrap();
        let state = crate::statics::solve(&section).unwrap();
        let mesh = Mesh::new(&section, &state);
        let element = build(&section, &mesh).pop().unwrap();
        (mesh, element)
    }

    /// A uniform motion of the section, a translation (0, u_y, u_z) and a
    /// twist ϑ, moves the mass by U + a ϑ o: the element's kinetic form is
    /// M |U + a ϑ o|², its potential k_g ϑ², and its nodes' inertia forces
    /// sum to −M (U + a ϑ o), wherever the point falls.
    #[test]
    fn a_uniform_motion_carries_the_mass_on_its_arm() {
        let (m, a, gamma) = (3.0, 0.25, f64::to_radians(-60.0));
        let o = [0.0, -gamma.sin(), gamma.cos()];
        let (u, twist) = ([0.0, 0.3, -0.7], 0.9);
        for position in [0.5, 0.234] {
            let (mesh, element) = pendulum(position);
            let dofs = element.dofs();
            let n = dofs.len();
            assert_eq!(n, 6);
            let mut x = vec![0.0; mesh.dofs.len()];
            for d in dofs.iter().flatten() {
                x[*d] = match mesh.dofs.kind(*d) {
                    DofKind::Twist => twist,
                    _ => dot(mesh.dofs.direction(*d), u),
                };
            }
            let local: Vec<f64> = dofs.iter().map(|d| d.map_or(0.0, |d| x[d])).collect();
            let form = |matrix| {
                let mut block = vec![0.0; n * n];
                element.matrix_into(matrix, &mut block);
                for i in 0..n {
                    for j in 0..n {
                        assert_eq!(block[i * n + j], block[j * n + i]);
                        if !element.couples(i, j) {
                            assert_eq!(block[i * n + j], 0.0);
                        }
                    }
                }
                (0..n * n)
                    .map(|k| local[k / n] * block[k] * local[k % n])
                    .sum::<f64>()
            };
            let moved: Vec3 = [0, 1, 2].map(|c| u[c] + a * twist * o[c]);
            assert!((form(Matrix::Mass) - m * dot(moved, moved)).abs() < 1e-12);
            let k_g = -m * 9.80665 * a * gamma.sin();
            assert!((form(Matrix::Stiffness) - k_g * twist * twist).abs() < 1e-12);
            let mut force = [0.0; 3];
            for &node in element.nodes() {
                let f = element.node_force(Matrix::Mass, node, &x).unwrap();
                (0..3).for_each(|c| force[c] += f[c]);
            }
            for c in 0..3 {
                assert!((force[c] + m * moved[c]).abs() < 1e-12, "{force:?}");
            }
        }
    }
}
