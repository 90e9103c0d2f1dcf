//! Quasi-steady aerodynamic forces per unit length on a conductor section.
//!
//! # Frame and angles
//! The section plane is (y, z): y horizontal across the line, downwind
//! positive; z up. Looking along −x (x points at the reader, y right, z up):
//!
//! ```text
//!        z (up)
//!        ^            ^ lift: U_r turned +90°
//!        |            |
//!        |   U_r ---> o ---> drag: along U_r
//!        |             \
//!        |              \  ice axis, at α clockwise from U_r
//!        +-------------------> y (across the line, downwind)
//!      x (along the line) points out of the page
//! ```
//!
//! - Mean wind `W = U (cos β, sin β)`; β > 0 blows upward (comes from below).
//! - Relative wind `U_r = W − (ẏ, ż)`, its inclination `φ = atan2(U_rz, U_ry)`
//!   (exact, no small-angle approximation).
//! - Angle of attack `α = θ + φ`, θ the ice angle (`[ice] angle_deg`). Both
//!   are measured clockwise in the figure to the ice reference axis (a
//!   direction fixed in the section): θ from +y, the horizontal downwind
//!   axis, α from the relative wind. At rest in a horizontal wind α = θ (in a
//!   wind inclined by β, α = θ + β); α grows when the conductor moves down
//!   through the air. A rotation ϑ of the section about +x (counter-clockwise
//!   in the figure) changes α by −ϑ.
//! - With `q = ½ ρ |U_r|²`: drag `q D C_D(α)` along U_r, lift `q D C_L(α)`
//!   along U_r turned +90° (upward for a horizontal U_r), so
//!   `F_y = ½ρD|U_r| (C_D U_ry − C_L U_rz)` and
//!   `F_z = ½ρD|U_r| (C_D U_rz + C_L U_ry)`, in N/m.
//! - Moment about +x (right-handed, counter-clockwise in the figure)
//!   `M_x = −q D² C_M(α)` in N·m/m: a positive C_M tends to increase α.
//!
//! With these conventions the vertical aerodynamic damping of a conductor at
//! rest in a horizontal wind is `½ρDU (dC_L/dα + C_D)` (α in radians), and
//! Den Hartog's criterion for instability is `dC_L/dα + C_D < 0`.

use super::coefficients::{Coefficients, Sample};
use super::direction::{pseudo_angle, DirectionTable, TwistTable};
use super::turn;
use super::wind::Wind;
use std::sync::OnceLock;

/// Nodes per block of [`QuasiSteady::forces_into`]: speeds and table cells
/// and offsets of a block are computed first (a loop the compiler
/// vectorises), then the table is read; the split cuts the cost per node by
/// about a third against one fused loop, and finding the cells in the first
/// pass by another 23 % (`benches/README.md`).
const BLOCK: usize = 64;

/// Quasi-steady aerodynamics of one conductor section in a steady mean wind.
#[derive(Debug, Clone)]
pub struct QuasiSteady {
    coefficients: Coefficients,
    /// C_D, C_L against the relative-wind direction at this ice angle.
    table: DirectionTable,
    /// C_D, C_L and C_M on the same cells, built on the twist path's first
    /// use (the 2-DOF path never reads it, and a section of many spans
    /// would carry one per span).
    twist_table: OnceLock<TwistTable>,
    /// m/s, mean wind components (y, z).
    wind_y: f64,
    wind_z: f64,
    /// The mean wind's unit direction (cos β, sin β) in (y, z), defined in
    /// still air too: the rotation radius R lies upwind along it.
    wind_direction: [f64; 2],
    /// rad, ice angle θ.
    ice_angle: f64,
    /// kg/m², ½ ρ D.
    half_rho_d: f64,
    /// m, reference diameter D.
    diameter: f64,
}

/// The motion of a segment's nodes as the twist path reads it, per node:
/// the velocity (ẏ, ż) in m/s, the twist ϑ from the untwisted static state
/// (rad) and its rate ϑ̇ (rad/s).
#[derive(Debug, Clone, Copy)]
pub struct SectionMotion<'a> {
    pub vel_y: &'a [f64],
    pub vel_z: &'a [f64],
    pub twist: &'a [f64],
    pub twist_rate: &'a [f64],
}

impl QuasiSteady {
    /// `diameter` (m) is the aerodynamic reference diameter (iced if iced),
    /// `ice_angle` (rad) the ice angle θ.
    ///
    /// # Panics
    /// If `diameter` is not positive and finite or `ice_angle` is not finite
    /// (the case validation guarantees both).
    pub fn new(coefficients: Coefficients, wind: &Wind, diameter: f64, ice_angle: f64) -> Self {
        assert!(
            diameter.is_finite() && diameter > 0.0,
            "diameter must be positive"
        );
        assert!(ice_angle.is_finite(), "ice angle must be finite");
        let [wind_y, wind_z] = wind.velocity();
        Self {
            table: DirectionTable::new(&coefficients, ice_angle),
            twist_table: OnceLock::new(),
            coefficients,
            wind_y,
            wind_z,
            wind_direction: [wind.incidence.cos(), wind.incidence.sin()],
            ice_angle,
            half_rho_d: 0.5 * wind.air_density * diameter,
            diameter,
        }
    }

    /// The coefficients in use.
    pub fn coefficients(&self) -> &Coefficients {
        &self.coefficients
    }

    /// Relative wind (m/s) seen by a conductor moving at (ẏ, ż) (m/s).
    #[inline(always)]
    pub fn relative_wind(&self, vel_y: f64, vel_z: f64) -> [f64; 2] {
        [self.wind_y - vel_y, self.wind_z - vel_z]
    }

    /// Angle of attack α = θ + φ (rad, not wrapped) of a conductor moving at
    /// (ẏ, ż) (m/s).
    pub fn angle_of_attack(&self, vel_y: f64, vel_z: f64) -> f64 {
        let [ry, rz] = self.relative_wind(vel_y, vel_z);
        self.ice_angle + rz.atan2(ry)
    }

    /// Force per unit length (N/m), (F_y, F_z), on a conductor moving at
    /// (ẏ, ż) (m/s). Zero in zero relative wind. Reads the direction table,
    /// and gives bit for bit what [`Self::forces_into`] gives.
    #[inline(always)]
    pub fn force(&self, vel_y: f64, vel_z: f64) -> [f64; 2] {
        let [ry, rz] = self.relative_wind(vel_y, vel_z);
        let speed = (ry * ry + rz * rz).sqrt();
        let (cell, t) = DirectionTable::locate(DirectionTable::position(pseudo_angle(ry, rz)));
        self.force_at(ry, rz, speed, cell, t)
    }

    /// The force for relative wind (ry, rz) of magnitude `speed` at offset
    /// `t` of direction-table cell `cell`.
    #[inline(always)]
    fn force_at(&self, ry: f64, rz: f64, speed: f64, cell: usize, t: f64) -> [f64; 2] {
        let (cd, cl) = self.table.drag_lift_in(cell, t);
        self.force_of(cd, cl, ry, rz, speed)
    }

    /// The drag C_D and lift C_L of relative wind (ry, rz) of magnitude
    /// `speed` as a force (N/m, y and z).
    #[inline(always)]
    fn force_of(&self, cd: f64, cl: f64, ry: f64, rz: f64, speed: f64) -> [f64; 2] {
        let k = self.half_rho_d * speed;
        [k * (cd * ry - cl * rz), k * (cd * rz + cl * ry)]
    }

    /// Nodal forces over flat arrays: `out[i] = weights[i] · F(vel[i])`, N
    /// when `weights` are tributary lengths in m (a weight may also carry a
    /// diameter ratio). No allocation; each node is independent, so callers
    /// may split the slices between threads.
    ///
    /// # Panics
    /// If the five slices do not have the same length.
    pub fn forces_into(
        &self,
        vel_y: &[f64],
        vel_z: &[f64],
        weights: &[f64],
        out_y: &mut [f64],
        out_z: &mut [f64],
    ) {
        assert_eq!(weights.len(), vel_y.len(), "forces_into: weights");
        self.forces_then(vel_y, vel_z, out_y, out_z, |i, [f_y, f_z]| {
            [weights[i] * f_y, weights[i] * f_z]
        });
    }

    /// Force densities (N/m) over flat arrays less a fixed force `minus`:
    /// `out[i] = F(vel[i]) − minus`, as [`Self::forces_into`] computes F.
    ///
    /// # Panics
    /// If the four slices do not have the same length.
    #[inline(always)]
    pub fn densities_into(
        &self,
        vel_y: &[f64],
        vel_z: &[f64],
        minus: [f64; 2],
        out_y: &mut [f64],
        out_z: &mut [f64],
    ) {
        self.forces_then(vel_y, vel_z, out_y, out_z, |_, [f_y, f_z]| {
            [f_y - minus[0], f_z - minus[1]]
        });
    }

    /// `out[i] = finish(i, F(vel[i]))`, in blocks.
    #[inline(always)]
    fn forces_then(
        &self,
        vel_y: &[f64],
        vel_z: &[f64],
        out_y: &mut [f64],
        out_z: &mut [f64],
        finish: impl Fn(usize, [f64; 2]) -> [f64; 2],
    ) {
        let n = vel_y.len();
        assert!(
            vel_z.len() == n && out_y.len() == n && out_z.len() == n,
            "forces: all slices must have the same length"
        );
        let (mut cell, mut offset, mut speed) = ([0usize; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
        let blocks = vel_y
            .chunks(BLOCK)
            .zip(vel_z.chunks(BLOCK))
            .zip(out_y.chunks_mut(BLOCK).zip(out_z.chunks_mut(BLOCK)));
        for (b, ((vy, vz), (fy, fz))) in blocks.enumerate() {
            let first = cell.iter_mut().zip(offset.iter_mut()).zip(speed.iter_mut());
            for (((j, t), s), (&vy, &vz)) in first.zip(vy.iter().zip(vz)) {
                let [ry, rz] = self.relative_wind(vy, vz);
                *s = (ry * ry + rz * rz).sqrt();
                (*j, *t) = DirectionTable::locate(DirectionTable::position(pseudo_angle(ry, rz)));
            }
            for i in 0..vy.len() {
                let [ry, rz] = self.relative_wind(vy[i], vz[i]);
                [fy[i], fz[i]] = finish(
                    b * BLOCK + i,
                    self.force_at(ry, rz, speed[i], cell[i], offset[i]),
                );
            }
        }
    }

    /// Mean (static) force per unit length (N/m) on the conductor at rest,
    /// from the exact spline: the drag and lift of the mean wind.
    pub fn mean_force(&self) -> [f64; 2] {
        let [f_y, f_z, _] = self.mean_load(0.0);
        [f_y, f_z]
    }

    /// Moment per unit length about +x (N·m/m) on a conductor moving at
    /// (ẏ, ż), untwisted: `−½ρD²|U_r|² C_M(α)`, C_M from its direction
    /// table ([`TwistTable`]), as [`Self::section_load`] reads it.
    pub fn moment(&self, vel_y: f64, vel_z: f64) -> f64 {
        self.section_load(vel_y, vel_z, 0.0, 0.0, 0.0)[2]
    }

    /// m/s, the relative wind (y, z) at the point `radius` (m) upwind of the
    /// axis along the mean wind, on a section moving at (ẏ, ż) (m/s) and
    /// turning at ϑ̇ (rad/s) about +x: that point moves at
    /// (ẏ, ż) + R ϑ̇ (sin β, −cos β), (ẏ, ż − Rϑ̇) in a horizontal wind.
    #[inline(always)]
    fn relative_wind_at(&self, vel_y: f64, vel_z: f64, twist_rate: f64, radius: f64) -> [f64; 2] {
        let [cos, sin] = self.wind_direction;
        let spin = radius * twist_rate;
        self.relative_wind(vel_y + spin * sin, vel_z - spin * cos)
    }

    /// The direction-table cell and offset of the relative wind (ry, rz)
    /// turned by −ϑ (`twist`, rad): the tables hold C(θ + direction), and
    /// α = θ + φ − ϑ. Exact trigonometry ([`turn::sin_cos`]), no atan2.
    #[inline(always)]
    fn twisted_cell(ry: f64, rz: f64, twist: f64) -> (usize, f64) {
        let (sin, cos) = turn::sin_cos(twist);
        let (turned_y, turned_z) = (ry * cos + rz * sin, rz * cos - ry * sin);
        DirectionTable::locate(DirectionTable::position(pseudo_angle(turned_y, turned_z)))
    }

    /// The C_D, C_L, C_M table, built on first use.
    #[inline(always)]
    fn twist_table(&self) -> &TwistTable {
        (self.twist_table).get_or_init(|| TwistTable::new(&self.coefficients, self.ice_angle))
    }

    /// The force and moment for relative wind (ry, rz) of magnitude `speed`
    /// at offset `t` of table cell `cell` of `table`: the force as
    /// [`Self::force`] computes it.
    #[inline(always)]
    fn section_load_at(
        &self,
        [ry, rz]: [f64; 2],
        speed: f64,
        (cell, t): (usize, f64),
        table: &TwistTable,
    ) -> [f64; 3] {
        let [cd, cl, cm] = table.coefficients_in(cell, t);
        let [f_y, f_z] = self.force_of(cd, cl, ry, rz, speed);
        [
            f_y,
            f_z,
            -self.half_rho_d * self.diameter * (speed * speed) * cm,
        ]
    }

    /// The force and moment per unit length (F_y, F_z in N/m, M_x in N·m/m)
    /// on a section moving at (ẏ, ż) (m/s), twisted by ϑ (rad, from the
    /// untwisted static state) and turning at ϑ̇ (rad/s), the relative wind
    /// taken at the point `radius` (m) upwind (docs/torsion.md): α = θ + φ −
    /// ϑ. The twist path of the aerodynamic load, bit for bit what
    /// [`Self::section_loads_into`] gives. C_D, C_L and C_M come from the
    /// direction tables, read at the relative wind turned by −ϑ (the tables
    /// hold C(θ + direction)), so that an untwisted section gets bit for bit
    /// the force of [`Self::force`].
    #[inline(always)]
    pub fn section_load(
        &self,
        vel_y: f64,
        vel_z: f64,
        twist: f64,
        twist_rate: f64,
        radius: f64,
    ) -> [f64; 3] {
        let r = self.relative_wind_at(vel_y, vel_z, twist_rate, radius);
        let speed = (r[0] * r[0] + r[1] * r[1]).sqrt();
        let cell = Self::twisted_cell(r[0], r[1], twist);
        self.section_load_at(r, speed, cell, self.twist_table())
    }

    /// The twist path's loads over flat arrays, less a load per node:
    /// `out[i] = section_load(motion[i]) − minus[i]` (N/m, N/m, N·m/m), for
    /// rotation radius `radius` (m). In blocks, as [`Self::forces_into`]:
    /// the turned wind's table cells first (trigonometry included, a loop
    /// that vectorises), then the tables. No allocation.
    ///
    /// # Panics
    /// If the slices do not all have the same length.
    #[inline(always)]
    pub fn section_loads_into(
        &self,
        radius: f64,
        motion: SectionMotion<'_>,
        minus: &[[f64; 3]],
        out: [&mut [f64]; 3],
    ) {
        let SectionMotion {
            vel_y,
            vel_z,
            twist,
            twist_rate,
        } = motion;
        let n = vel_y.len();
        assert!(
            vel_z.len() == n
                && twist.len() == n
                && twist_rate.len() == n
                && minus.len() == n
                && out.iter().all(|o| o.len() == n),
            "section loads: all slices must have the same length"
        );
        let table = self.twist_table();
        let [out_y, out_z, out_m] = out;
        let (mut cell, mut offset, mut speed) = ([0usize; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
        let inputs = (vel_y.chunks(BLOCK).zip(vel_z.chunks(BLOCK)))
            .zip(twist.chunks(BLOCK).zip(twist_rate.chunks(BLOCK)));
        let outputs = (out_y.chunks_mut(BLOCK).zip(out_z.chunks_mut(BLOCK)))
            .zip(out_m.chunks_mut(BLOCK).zip(minus.chunks(BLOCK)));
        for (((vy, vz), (tw, tr)), ((oy, oz), (om, minus))) in inputs.zip(outputs) {
            let first = cell.iter_mut().zip(offset.iter_mut()).zip(speed.iter_mut());
            let motion = vy.iter().zip(vz).zip(tw.iter().zip(tr));
            for (((j, t), s), ((&vy, &vz), (&twist, &rate))) in first.zip(motion) {
                let [ry, rz] = self.relative_wind_at(vy, vz, rate, radius);
                *s = (ry * ry + rz * rz).sqrt();
                (*j, *t) = Self::twisted_cell(ry, rz, twist);
            }
            for i in 0..vy.len() {
                let r = self.relative_wind_at(vy[i], vz[i], tr[i], radius);
                let load = self.section_load_at(r, speed[i], (cell[i], offset[i]), table);
                let m = minus[i];
                (oy[i], oz[i], om[i]) = (load[0] - m[0], load[1] - m[1], load[2] - m[2]);
            }
        }
    }

    /// The force and moment per unit length (N/m, N/m, N·m/m) at rest on a
    /// section twisted by ϑ (rad), from the exact curves: the load the
    /// static state carries.
    pub fn mean_load(&self, twist: f64) -> [f64; 3] {
        let [ry, rz] = self.relative_wind(0.0, 0.0);
        let squared = ry * ry + rz * rz;
        let speed = squared.sqrt();
        let alpha = self.ice_angle + rz.atan2(ry) - twist;
        let s = self.coefficients.exact(alpha);
        let (cm, _) = self.coefficients.moment().eval(alpha);
        let k = self.half_rho_d * speed;
        [
            k * (s.cd * ry - s.cl * rz),
            k * (s.cd * rz + s.cl * ry),
            -self.half_rho_d * self.diameter * squared * cm,
        ]
    }

    /// The exact linearisation of [`Self::section_load`] about rest at the
    /// twist ϑ (rad): `rates[row][col]` = ∂(F_y, F_z, M_x)/∂(ẏ, ż, ϑ̇) (N·s/m²,
    /// N·s/m per rad/s; N·s/m, N·s per rad/s on the moment row) and
    /// `twist[row]` = ∂(F_y, F_z, M_x)/∂ϑ (N/m, N·m/m per rad): minus the
    /// aerodynamic damping and stiffness blocks per unit length C_a and K_a
    /// of docs/torsion.md § Section model. Zero in still air.
    pub fn section_jacobian(&self, twist: f64, radius: f64) -> ([[f64; 3]; 3], [f64; 3]) {
        let r = self.relative_wind(0.0, 0.0);
        let speed = (r[0] * r[0] + r[1] * r[1]).sqrt();
        if speed == 0.0 {
            return ([[0.0; 3]; 3], [0.0; 3]);
        }
        let alpha = self.ice_angle + r[1].atan2(r[0]) - twist;
        let (force, force_alpha) = self.force_slopes(r, speed, &self.coefficients.exact(alpha));
        let (cm, cm_slope) = self.coefficients.moment().eval(alpha);
        let h = self.half_rho_d;
        // ∂M/∂U_r and ∂M/∂α; ∂α/∂U_r = (R U_r)ᵀ / |U_r|², ∂α/∂ϑ = −1.
        let moment = [
            -h * self.diameter * (2.0 * r[0] * cm - cm_slope * r[1]),
            -h * self.diameter * (2.0 * r[1] * cm + cm_slope * r[0]),
        ];
        let moment_alpha = h * self.diameter * speed * speed * -cm_slope;
        // ∂U_r/∂(ẏ, ż, ϑ̇): −I, and −R (sin β, −cos β).
        let [cos, sin] = self.wind_direction;
        let columns = [[-1.0, 0.0], [0.0, -1.0], [-radius * sin, radius * cos]];
        let rows = [force[0], force[1], moment];
        let rates = rows.map(|row| columns.map(|c| row[0] * c[0] + row[1] * c[1]));
        (rates, [-force_alpha[0], -force_alpha[1], -moment_alpha])
    }

    /// ∂(F_y, F_z)/∂U_r (rows force components, columns relative-wind
    /// components; N·s/m²) and ∂(F_y, F_z)/∂α (N/m per rad) at the relative
    /// wind `r` of magnitude `speed` > 0 with the coefficients `s`.
    #[inline(always)]
    fn force_slopes(&self, r: [f64; 2], speed: f64, s: &Sample) -> ([[f64; 2]; 2], [f64; 2]) {
        // U_r turned +90°, and ∂α/∂U_r = (R U_r)ᵀ / |U_r|².
        let rr = [-r[1], r[0]];
        // G = C_D U_r + C_L R U_r, P = C_D' U_r + C_L' R U_r.
        let g = [s.cd * r[0] + s.cl * rr[0], s.cd * r[1] + s.cl * rr[1]];
        let p = [
            s.cd_slope * r[0] + s.cl_slope * rr[0],
            s.cd_slope * r[1] + s.cl_slope * rr[1],
        ];
        // R as a matrix: [[0, -1], [1, 0]].
        let rot = [[0.0, -1.0], [1.0, 0.0]];
        let mut slopes = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                let identity = if i == j { 1.0 } else { 0.0 };
                let d_f_d_r = (g[i] * r[j] + p[i] * rr[j]) / speed
                    + speed * (s.cd * identity + s.cl * rot[i][j]);
                slopes[i][j] = self.half_rho_d * d_f_d_r;
            }
        }
        let k = self.half_rho_d * speed;
        (slopes, [k * p[0], k * p[1]])
    }

    /// Jacobian `∂(F_y, F_z)/∂(ẏ, ż)` (N·s/m²) of [`Self::force`] at the
    /// conductor velocity (ẏ, ż), with exact-spline slopes: rows are force
    /// components, columns velocity components. It is minus the aerodynamic
    /// damping block per unit length, `C_a = −J`. Zero in zero relative wind,
    /// where the force vanishes quadratically. The spline slopes are exact;
    /// [`Self::force`] reads the resampled table, so finite differences of it
    /// agree to the resampling error.
    pub fn jacobian(&self, vel_y: f64, vel_z: f64) -> [[f64; 2]; 2] {
        let r = self.relative_wind(vel_y, vel_z);
        let speed = (r[0] * r[0] + r[1] * r[1]).sqrt();
        if speed == 0.0 {
            return [[0.0; 2]; 2];
        }
        let s = self.coefficients.exact(self.ice_angle + r[1].atan2(r[0]));
        // dU_r / d(velocity) = −I.
        self.force_slopes(r, speed, &s).0.map(|row| row.map(|d| -d))
    }
}
