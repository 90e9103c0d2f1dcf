//! The quasi-steady aerodynamic load of a chain in each bar's current frame
//! (issue 22): the drag and lift of the relative wind normal to the bar's
//! present axis, from the coefficient tables the linear path reads
//! ([`QuasiSteady::force`], the direction table).
//!
//! For a bar with current vector d (length l, unit e = d/l) and velocity v
//! (the mean of its end nodes'), the relative wind is r = W − v, W = (0,
//! U cos β, U sin β) the mean wind (global; the line runs along x). Its part
//! normal to the bar, r_n = r − (r·e) e, is what the section sees (the
//! independence principle: the wind along the bar loads nothing). The
//! section frame turns with the bar: z″ the global vertical made normal to
//! e, y″ = z″ × e (the global (y, z) when the bar lies along x), so the ice
//! angle θ keeps its meaning, measured from the horizontal downwind axis
//! y″. The force per unit length (F_y″, F_z″) of r_n in that frame, times
//! the current length l, acts on the bar, half on each end node (lumped, as
//! the mass is).
//!
//! What it neglects: the twist (no rotation DOF, so the angle of attack is
//! θ + φ in the bar's frame), skin friction along the bar, and the
//! aerodynamic terms of the Newton matrix (the step's Newton uses the
//! structural tangent only: the aerodynamic damping and stiffness per node,
//! ~½ρDU, are 10⁻³ of the iteration matrix at the steps in use, so Newton
//! converges at that rate instead of quadratically).

use crate::aero::{span_aerodynamics, QuasiSteady};
use crate::model::Section;

type Vec3 = [f64; 3];

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The aerodynamic force model of one span's bars.
#[derive(Debug, Clone)]
pub struct BarAero {
    /// The span's section model in the global section plane (y across the
    /// line downwind, z up): coefficients, diameter, ice angle, mean wind.
    model: QuasiSteady,
    /// m/s, the mean wind (global x, y, z).
    wind: Vec3,
}

impl BarAero {
    /// Span `j`'s model, or `None` if the case has no `[aero]` and `[wind]`
    /// tables.
    pub fn of_span(section: &Section, j: usize) -> Option<Self> {
        let wind = section.wind.as_ref()?;
        let aero = span_aerodynamics(section)?;
        let model = aero.get(j)?.global(wind);
        let [wind_y, wind_z] = wind.velocity();
        Some(Self {
            model,
            wind: [0.0, wind_y, wind_z],
        })
    }

    /// N (global x, y, z), the force on a whole bar of current vector `d`
    /// (m, left to right) moving at `velocity` (m/s): the section force of
    /// the relative wind normal to the bar, in the bar's frame, times its
    /// length.
    #[inline]
    pub fn bar_force(&self, d: Vec3, velocity: Vec3) -> Vec3 {
        let l = dot(d, d).sqrt();
        let e = [d[0] / l, d[1] / l, d[2] / l];
        // z″: the vertical less its part along the bar; y″ = z″ × e.
        let tilt = e[2];
        let up = [-tilt * e[0], -tilt * e[1], 1.0 - tilt * e[2]];
        let norm = dot(up, up).sqrt();
        let z = [up[0] / norm, up[1] / norm, up[2] / norm];
        let y = [
            z[1] * e[2] - z[2] * e[1],
            z[2] * e[0] - z[0] * e[2],
            z[0] * e[1] - z[1] * e[0],
        ];
        let r = [
            self.wind[0] - velocity[0],
            self.wind[1] - velocity[1],
            self.wind[2] - velocity[2],
        ];
        // r·y″ and r·z″ are already the normal part's components.
        let (ry, rz) = (dot(r, y), dot(r, z));
        // The model's relative wind is its mean wind less the velocity it
        // is given: the velocity that makes it (ry, rz).
        let [wy, wz] = self.model.relative_wind(0.0, 0.0);
        let [fy, fz] = self.model.force(wy - ry, wz - rz);
        [
            l * (fy * y[0] + fz * z[0]),
            l * (fy * y[1] + fz * z[1]),
            l * (fy * y[2] + fz * z[2]),
        ]
    }
}
