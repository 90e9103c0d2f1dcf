//! A suspension string as a rigid pendulum hinged at the crossarm.
//!
//! For small rotations the clamp moves perpendicular to the string:
//! longitudinally (u) when the string swings along the line and across (w)
//! when it swings about the crossarm. Both swings are restored by the string's
//! axial load N: the conductors' static pull on the clamp and half the
//! string's own weight, both resolved along the string. For a vertical string
//! N = P + m g/2 with P the vertical load the clamp carries: the moment
//! N L θ for a rotation θ gives a stiffness N/L at the clamp (N/m), the same
//! for both swings (the change of direction of the conductors' pull is the
//! cable elements' business). A uniform rod rotating about its end has inertia
//! m L²/3, an equivalent clamp mass m/3 (kg). The string is inextensible: the
//! clamp has no motion along it.

use super::{Element, Matrix};

/// The pendulum's clamp stiffness and mass, the same for both swings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pendulum {
    /// N/m.
    pub stiffness: f64,
    /// kg.
    pub mass: f64,
}

impl Pendulum {
    /// A string of `length` (m) and `mass` (kg) with axial load `axial` (N,
    /// conductor pull plus half its own weight, along the string).
    pub fn new(length: f64, mass: f64, axial: f64) -> Self {
        Self {
            stiffness: axial / length,
            mass: mass / 3.0,
        }
    }
}

/// A suspension string's pendulum at its clamp node: the [`Element`] on
/// the clamp's two swings, diagonal (each swing restored by itself).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StringPendulum {
    pub support: usize,
    pub node: usize,
    /// Global DOFs `[u, w]` of the clamp.
    pub dofs: [Option<usize>; 2],
    pub pendulum: Pendulum,
}

impl Element for StringPendulum {
    fn nodes(&self) -> &[usize] {
        std::slice::from_ref(&self.node)
    }

    fn dofs(&self) -> &[Option<usize>] {
        &self.dofs
    }

    fn couples(&self, a: usize, b: usize) -> bool {
        a == b
    }

    fn writes(&self, matrix: Matrix) -> bool {
        matrix != Matrix::Damping
    }

    fn matrix_into(&self, matrix: Matrix, out: &mut [f64]) {
        let d = match matrix {
            Matrix::Mass => self.pendulum.mass,
            _ => self.pendulum.stiffness,
        };
        out.copy_from_slice(&[d, 0.0, 0.0, d]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn massless_load_gives_the_simple_pendulum_frequency() {
        // A point load P on a massless string: ω² = g / L once the load's own
        // mass P/g is added at the clamp.
        let (l, p, g) = (3.0, 5000.0, 9.81);
        let s = Pendulum::new(l, 0.0, p);
        let omega_sq = s.stiffness / (s.mass + p / g);
        assert!((omega_sq - g / l).abs() < 1e-12);
        // A rod alone: ω² = (m g / 2) / L / (m / 3) = 3 g / (2 L).
        let rod = Pendulum::new(l, 60.0, 0.5 * 60.0 * g);
        assert!((rod.stiffness / rod.mass - 1.5 * g / l).abs() < 1e-12);
    }
}
