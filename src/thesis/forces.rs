//! Quasi-steady aerodynamic forces on a conductor section.
//!
//! Two models:
//!
//! - [`SectionAero`] / [`QuasiSteadyCoefficients`]: the full relative-velocity
//!   force, without small-angle approximations. Axes of the section plane:
//!   y horizontal downwind, z up. The relative wind is `U_r = W - v` (air
//!   velocity minus section velocity), `phi = atan2(U_rz, U_ry)` its angle and
//!   `alpha = theta + phi` the angle of attack. Drag `1/2 rho D |U_r|^2 C_D(alpha)`
//!   acts along `U_r`, lift `1/2 rho D |U_r|^2 C_L(alpha)` along `U_r` turned by
//!   +90° (up for a horizontal relative wind).
//! - [`ThesisLinearised`]: the thesis's expansion of the same forces to first
//!   order in the velocities (eq. 2.61 and 2.63; eq. 2.34–2.35 for β = 0), in
//!   the thesis's axes X (wind) and Y (down).
//!
//! The two disagree on the sign of the drag's contribution to the vertical
//! force: the thesis takes the relative wind at angle `+Ẏ/U` below the
//! horizontal when the section moves down (eq. 2.26), so its drag pushes the
//! section along its vertical velocity; in the full model drag always opposes
//! the relative motion. `docs/thesis.md` discusses it.
//!
//! Forces are per unit length (N/m); the reference length of the coefficients
//! is the diameter `D` (m), air density `rho` in kg/m³.

use super::{check, finite, non_negative, positive, Rule, ThesisResult};

/// A quasi-steady section force model, so that tabulated coefficients (the
/// aero module's) can replace the constant ones used by the thesis.
pub trait SectionAero {
    /// N/m, force per unit length in the section plane (y downwind, z up).
    ///
    /// `u_rel` is the relative wind (m/s, air minus section velocity) and
    /// `alpha` the angle of attack (rad): the ice orientation θ plus the angle
    /// of `u_rel` above the horizontal. A zero relative wind must give zero force.
    fn force(&self, u_rel: [f64; 2], alpha: f64) -> [f64; 2];
}

/// Drag and lift coefficients that are constant or vary linearly with the angle
/// of attack about a reference angle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct QuasiSteadyCoefficients {
    /// kg/m³, air density.
    pub rho_air: f64,
    /// m, reference diameter.
    pub diameter: f64,
    /// Drag coefficient at `alpha_ref`.
    pub c_d: f64,
    /// Lift coefficient at `alpha_ref`.
    pub c_l: f64,
    /// 1/rad, slope dC_D/dα (zero: constant coefficient as in the thesis).
    pub dcd_dalpha: f64,
    /// 1/rad, slope dC_L/dα (zero: constant coefficient as in the thesis).
    pub dcl_dalpha: f64,
    /// rad, angle of attack at which `c_d`, `c_l` apply.
    pub alpha_ref: f64,
}

impl QuasiSteadyCoefficients {
    /// Constant coefficients (the thesis's choice), valid at any angle.
    ///
    /// # Errors
    /// [`super::ThesisError::Invalid`] for a non-positive density or diameter,
    /// a negative drag coefficient or a non-finite lift coefficient.
    pub fn constant(rho_air: f64, diameter: f64, c_d: f64, c_l: f64) -> ThesisResult<Self> {
        Self::new(rho_air, diameter, c_d, c_l, 0.0, 0.0, 0.0)
    }

    /// Coefficients with slopes about `alpha_ref` (rad).
    ///
    /// # Errors
    /// As [`Self::constant`], and for non-finite slopes or reference angle.
    pub fn new(
        rho_air: f64,
        diameter: f64,
        c_d: f64,
        c_l: f64,
        dcd_dalpha: f64,
        dcl_dalpha: f64,
        alpha_ref: f64,
    ) -> ThesisResult<Self> {
        Ok(Self {
            rho_air: positive("rho_air", rho_air)?,
            diameter: positive("diameter", diameter)?,
            c_d: non_negative("c_d", c_d)?,
            c_l: finite("c_l", c_l)?,
            dcd_dalpha: finite("dcd_dalpha", dcd_dalpha)?,
            dcl_dalpha: finite("dcl_dalpha", dcl_dalpha)?,
            alpha_ref: finite("alpha_ref", alpha_ref)?,
        })
    }

    /// Drag and lift coefficients at angle of attack `alpha` (rad).
    pub fn coefficients(&self, alpha: f64) -> (f64, f64) {
        let d = alpha - self.alpha_ref;
        (
            self.c_d + self.dcd_dalpha * d,
            self.c_l + self.dcl_dalpha * d,
        )
    }

    /// N·s/m², the aerodynamic damping matrix per unit length for a horizontal
    /// mean wind `u` (m/s, along +y) at angle of attack `alpha_ref`:
    /// the small-velocity force is `F ≈ F_mean - C v` with `v = (ẏ, ż)`.
    ///
    /// `C = 1/2 rho D U [[2 C_D, C_D' - C_L], [2 C_L, C_D + C_L']]`; the lower
    /// right entry is Den Hartog's: negative when `C_D + dC_L/dα < 0`.
    pub fn damping_matrix_horizontal_wind(&self, u: f64) -> [[f64; 2]; 2] {
        let k = 0.5 * self.rho_air * self.diameter * u;
        [
            [2.0 * self.c_d * k, (self.dcd_dalpha - self.c_l) * k],
            [2.0 * self.c_l * k, (self.c_d + self.dcl_dalpha) * k],
        ]
    }
}

impl SectionAero for QuasiSteadyCoefficients {
    fn force(&self, u_rel: [f64; 2], alpha: f64) -> [f64; 2] {
        let speed = u_rel[0].hypot(u_rel[1]);
        if speed == 0.0 {
            return [0.0, 0.0];
        }
        let (c_d, c_l) = self.coefficients(alpha);
        drag_lift(self.rho_air, self.diameter, u_rel, speed, c_d, c_l)
    }
}

/// The crate's tabulated coefficients ([`crate::aero::Coefficients`], the
/// finite-element model's) as a [`SectionAero`]: the same drag and lift as
/// [`crate::aero::QuasiSteady`], from the exact spline instead of its
/// resampled direction table.
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedSection {
    pub coefficients: crate::aero::Coefficients,
    /// kg/m³, air density.
    pub rho_air: f64,
    /// m, reference diameter.
    pub diameter: f64,
}

impl SectionAero for TabulatedSection {
    fn force(&self, u_rel: [f64; 2], alpha: f64) -> [f64; 2] {
        let speed = u_rel[0].hypot(u_rel[1]);
        let s = self.coefficients.exact(alpha);
        drag_lift(self.rho_air, self.diameter, u_rel, speed, s.cd, s.cl)
    }
}

/// N/m, `q D |U_r|² (C_D e_r + C_L e_l)` with `e_r = U_r/|U_r|`, `e_l` = `e_r`
/// turned +90°, for relative wind `u_rel` of magnitude `speed` (m/s): the
/// drag and lift of [`crate::aero::forces`]'s frame, written out for the
/// exact coefficients (the core's [`crate::aero::QuasiSteady`] reads a
/// resampled direction table).
fn drag_lift(
    rho_air: f64,
    diameter: f64,
    u_rel: [f64; 2],
    speed: f64,
    c_d: f64,
    c_l: f64,
) -> [f64; 2] {
    let k = 0.5 * rho_air * diameter * speed;
    [
        k * (c_d * u_rel[0] - c_l * u_rel[1]),
        k * (c_d * u_rel[1] + c_l * u_rel[0]),
    ]
}

/// The thesis's linearised forces, eq. 2.61 and 2.63 (β = 0: eq. 2.34–2.35),
/// in its axes X (wind) and Y (down). `A` of the thesis is taken as the
/// diameter per unit length, so that the forces are in N/m.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ThesisLinearised {
    /// Mean horizontal force coefficient times `1/2 rho D U^2` (N/m): `1/2 rho D U^2 C_X1`.
    pub mean_x: f64,
    /// N/m, `1/2 rho D U^2 C_Y1`.
    pub mean_y: f64,
    /// N·s/m², `C_X2`: coefficient of Ẏ in F_X.
    pub c_x2: f64,
    /// N·s/m², `2 C_X3`: coefficient of Ẋ in F_X.
    pub two_c_x3: f64,
    /// N·s/m², `C_Y2`: coefficient of Ẏ in F_Y.
    pub c_y2: f64,
    /// N·s/m², `-2 C_Y3`: coefficient of Ẋ in F_Y.
    pub minus_two_c_y3: f64,
    /// N·s²/m³, coefficient of ẊẎ in F_X (`+rho D C_L`, eq. 2.63).
    pub c_xy_x: f64,
    /// N·s²/m³, coefficient of ẊẎ in F_Y (`-rho D C_D`, eq. 2.62).
    pub c_xy_y: f64,
}

impl ThesisLinearised {
    /// The coefficients of eq. 2.61–2.64 for wind speed `u` (m/s) inclined by
    /// `beta` (rad) to the horizontal, `U_ox = U cos β`, `U_oy = U sin β`.
    ///
    /// # Errors
    /// [`super::ThesisError::Invalid`] if `|β| >= 90°` (the expansion divides
    /// by `U_ox`) or for invalid coefficients.
    pub fn new(coefficients: &QuasiSteadyCoefficients, u: f64, beta: f64) -> ThesisResult<Self> {
        non_negative("wind_speed", u)?;
        let below_vertical = beta.is_finite() && beta.cos() > 1e-6;
        check("beta", beta, Rule::BelowVertical, below_vertical)?;
        let QuasiSteadyCoefficients {
            rho_air,
            diameter,
            c_d,
            c_l,
            ..
        } = *coefficients;
        let k = 0.5 * rho_air * diameter;
        let (sin_b, cos_b) = beta.sin_cos();
        let tan_b = sin_b / cos_b;
        // U^2 / U_ox and U_oy^2 / U_ox without dividing by a zero wind.
        let u2_over_uox = u / cos_b;
        let uoy2_over_uox = u * sin_b * tan_b;
        let (uox, uoy) = (u * cos_b, u * sin_b);
        Ok(Self {
            mean_x: k * u * u * (c_d - c_l * tan_b),
            mean_y: k * u * u * (c_d * tan_b + c_l),
            c_x2: k * (2.0 * uoy * c_d - u2_over_uox * c_l - 2.0 * uoy2_over_uox * c_l),
            two_c_x3: 2.0 * k * (-uox * c_d + uoy * c_l),
            c_y2: k * (u2_over_uox * c_d + 2.0 * uoy2_over_uox * c_d + 2.0 * uoy * c_l),
            minus_two_c_y3: -2.0 * k * (uoy * c_d + uox * c_l),
            c_xy_x: 2.0 * k * c_l,
            c_xy_y: -2.0 * k * c_d,
        })
    }

    /// N/m, `(F_X, F_Y)` for section velocity `(Ẋ, Ẏ)` (m/s) in thesis axes.
    pub fn force(&self, vx: f64, vy: f64) -> [f64; 2] {
        [
            self.mean_x + self.c_x2 * vy + self.two_c_x3 * vx + self.c_xy_x * vx * vy,
            self.mean_y + self.c_y2 * vy + self.minus_two_c_y3 * vx + self.c_xy_y * vx * vy,
        ]
    }

    /// N·s/m², the linear damping matrix `C` with `F ≈ F_mean - C (Ẋ, Ẏ)`.
    pub fn damping_matrix(&self) -> [[f64; 2]; 2] {
        [
            [-self.two_c_x3, -self.c_x2],
            [-self.minus_two_c_y3, -self.c_y2],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bare() -> QuasiSteadyCoefficients {
        QuasiSteadyCoefficients::constant(1.25, 0.03556, 1.0, 0.65).unwrap()
    }

    #[test]
    fn zero_relative_wind_gives_zero_force() {
        assert_eq!(bare().force([0.0, 0.0], 0.3), [0.0, 0.0]);
    }

    #[test]
    fn horizontal_wind_gives_drag_downwind_and_lift_up() {
        let c = bare();
        let f = c.force([5.0, 0.0], 0.0);
        let q = 0.5 * 1.25 * 0.03556 * 25.0;
        assert!((f[0] - q * 1.0).abs() < 1e-12);
        assert!((f[1] - q * 0.65).abs() < 1e-12);
    }

    #[test]
    fn damping_matrix_is_the_jacobian_of_the_full_force() {
        let c = QuasiSteadyCoefficients::new(1.25, 0.03556, 1.2, 0.4, 0.3, -2.0, 0.1).unwrap();
        let u = 7.0;
        let cc = c.damping_matrix_horizontal_wind(u);
        let h = 1e-6;
        for (j, col) in [[1.0, 0.0], [0.0, 1.0]].iter().enumerate() {
            let force_at = |s: f64| {
                let v = [s * col[0], s * col[1]];
                let ur = [u - v[0], -v[1]];
                c.force(ur, c.alpha_ref + ur[1].atan2(ur[0]))
            };
            let (fp, fm) = (force_at(h), force_at(-h));
            for i in 0..2 {
                let jac = (fp[i] - fm[i]) / (2.0 * h);
                assert!((jac + cc[i][j]).abs() < 1e-6, "C[{i}][{j}]");
            }
        }
    }

    #[test]
    fn thesis_linearised_forces_reduce_to_eq_2_34_2_35_without_inclination() {
        let c = bare();
        let u = 5.0;
        let t = ThesisLinearised::new(&c, u, 0.0).unwrap();
        let (cxx, cxy) = (1.25 * 0.03556 * u * 1.0, 1.25 * 0.03556 * u * 0.65);
        let (vx, vy) = (0.01, -0.02);
        let fx = 0.5 * cxx * u - cxx * vx - 0.5 * cxy * vy + cxy / u * vx * vy;
        let fy = 0.5 * cxy * u - cxy * vx + 0.5 * cxx * vy - cxx / u * vx * vy;
        let f = t.force(vx, vy);
        assert!((f[0] - fx).abs() < 1e-14 && (f[1] - fy).abs() < 1e-14);
    }

    #[test]
    fn tabulated_constants_give_the_thesis_section_force() {
        let t = TabulatedSection {
            coefficients: crate::aero::Coefficients::constant(1.0, 0.65, 0.0).unwrap(),
            rho_air: 1.25,
            diameter: 0.03556,
        };
        for (u, a) in [([5.0, 0.3], 0.2), ([4.0, -1.0], -0.1), ([0.0, 0.0], 0.0)] {
            assert_eq!(t.force(u, a), bare().force(u, a));
        }
    }

    #[test]
    fn thesis_linearised_forces_refuse_vertical_wind() {
        assert!(ThesisLinearised::new(&bare(), 5.0, std::f64::consts::FRAC_PI_2).is_err());
    }
}
