//! Coefficients tabulated against the direction of the relative wind, for a
//! force kernel without trigonometry.
//!
//! The angle of attack is α = θ + φ with φ = atan2(U_rz, U_ry). Evaluating
//! atan2 per node costs more than the rest of the force, so for a fixed ice
//! angle θ the coefficients are tabulated against a cheaper monotone measure
//! of the direction, the *pseudo-angle* p ∈ [0, 4): the position of U_r/‖U_r‖₁
//! along the unit diamond |y| + |z| = 1, counter-clockwise from +y
//! (p = 0, 1, 2, 3 at +y, +z, −y, −z). It needs one division. Along the
//! diamond dφ/dp = 1/(y² + z²) lies in [1, 2], so the table's
//! [`CELLS_PER_QUADRANT`] = 512 cells per quadrant are 0.11° to 0.22° wide in
//! α (about the 0.25° of the design brief, finer where the diamond bends).
//!
//! Each cell holds the cubic Hermite interpolant of C_D and C_L in p, built
//! from the exact spline's values and slopes (dC/dp = C'(α)·dφ/dp) at the
//! cell ends, stored in power form for a four-term Horner evaluation. The
//! quadrant corners, where φ(p) is only C¹, fall on cell ends. The
//! resampling error is measured in `tests/aero_spline.rs`.

use super::coefficients::Coefficients;

/// Cells of the table in each quarter turn of the relative wind.
pub const CELLS_PER_QUADRANT: usize = 512;
const CELLS: usize = 4 * CELLS_PER_QUADRANT;

/// Pseudo-angle in [0, 4) of the direction (y, z): the arc position along
/// the diamond |y| + |z| = 1, counter-clockwise from +y. Monotone in
/// atan2(z, y) taken in [0, 2π); 0 at the origin.
#[inline(always)]
pub fn pseudo_angle(y: f64, z: f64) -> f64 {
    let (ay, az) = (y.abs(), z.abs());
    // MIN_POSITIVE keeps 0/0 out at the origin and changes nothing else.
    let f = az / (ay + az + f64::MIN_POSITIVE);
    let (neg_y, neg_z) = (y < 0.0, z < 0.0);
    let base = if neg_y {
        2.0
    } else if neg_z {
        4.0
    } else {
        0.0
    };
    if neg_y == neg_z {
        base + f
    } else {
        base - f
    }
}

/// The point of the unit diamond at pseudo-angle `p` ∈ [0, 4].
fn diamond_point(p: f64) -> (f64, f64) {
    if p <= 1.0 {
        (1.0 - p, p)
    } else if p <= 2.0 {
        (1.0 - p, 2.0 - p)
    } else if p <= 3.0 {
        (p - 3.0, 2.0 - p)
    } else {
        (p - 3.0, p - 4.0)
    }
}

/// C_D and C_L of one section at a fixed ice angle, against the pseudo-angle
/// of the relative wind.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionTable {
    /// A fixed-size array: an index masked to it needs no bounds check.
    cells: Box<[Cell; CELLS]>,
}

/// The cubic coefficients c0..c3 in t ∈ [0, 1] of C_D and C_L over one
/// cell, as (C_D, C_L) pairs: the evaluation runs on both at once in one
/// two-lane register, and one cache line holds the cell.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(align(64))]
struct Cell([[f64; 2]; 4]);

impl DirectionTable {
    /// Tabulates `coefficients` at α = `ice_angle` + φ for every relative-wind
    /// direction φ.
    pub fn new(coefficients: &Coefficients, ice_angle: f64) -> Self {
        let cells = hermite_cells(ice_angle, |alpha| {
            let s = coefficients.exact(alpha);
            [(s.cd, s.cd_slope), (s.cl, s.cl_slope)]
        });
        let cells: Vec<Cell> = (cells.into_iter())
            .map(|[d, l]| Cell(std::array::from_fn(|power| [d[power], l[power]])))
            .collect();
        let cells = cells.into_boxed_slice().try_into().expect("CELLS cells");
        Self { cells }
    }

    /// Table position of pseudo-angle `p`: the table abscissa p·cells, which
    /// [`Self::drag_lift_at`] splits into cell and offset.
    #[inline(always)]
    pub fn position(p: f64) -> f64 {
        p * CELLS_PER_QUADRANT as f64
    }

    /// The cell and the offset t ∈ [0, 1] in it of table position `u`
    /// (from [`Self::position`]), in arithmetic that vectorises: u − ½ is
    /// rounded to an integer by adding 1.5·2⁵² (where the doubles are the
    /// integers) and the cell read from the bits, with no float-to-integer
    /// conversion. At an integer u the rounding may take the cell to the
    /// left with t = 1, the same value to round-off (the cubics join);
    /// u = 4·cells (a rounded p = 4) is clamped into the last cell, and a
    /// NaN u gives the last cell with a NaN offset (the result stays NaN).
    #[inline(always)]
    pub fn locate(u: f64) -> (usize, f64) {
        const ROUND: f64 = 6755399441055744.0; // 1.5 · 2⁵²
        let rounded = (u - 0.5 + ROUND).min(ROUND + (CELLS - 1) as f64);
        let cell = rounded.to_bits().wrapping_sub(ROUND.to_bits());
        (cell as usize, u - (rounded - ROUND))
    }

    /// C_D and C_L at offset `t` ∈ [0, 1] of cell `cell` (from
    /// [`Self::locate`]).
    #[inline(always)]
    pub fn drag_lift_in(&self, cell: usize, t: f64) -> (f64, f64) {
        let [c0, c1, c2, c3] = self.cells[cell & (CELLS - 1)].0;
        let horner = |lane: usize| ((c3[lane] * t + c2[lane]) * t + c1[lane]) * t + c0[lane];
        (horner(0), horner(1))
    }

    /// C_D and C_L at table position `u` (from [`Self::position`]).
    #[inline(always)]
    pub fn drag_lift_at(&self, u: f64) -> (f64, f64) {
        let (cell, t) = Self::locate(u);
        self.drag_lift_in(cell, t)
    }

    /// C_D and C_L for the relative wind (U_ry, U_rz) (any positive scale).
    #[inline(always)]
    pub fn drag_lift(&self, ry: f64, rz: f64) -> (f64, f64) {
        self.drag_lift_at(Self::position(pseudo_angle(ry, rz)))
    }
}

/// Per cell, the cubic coefficients c0..c3 in t ∈ [0, 1] of the `V`
/// curves `curves(α)` (value and slope per rad each) at α = `ice_angle` +
/// φ: the Hermite interpolant in p of the values and slopes
/// dC/dp = C'(α)·dφ/dp at the cell ends.
fn hermite_cells<const V: usize>(
    ice_angle: f64,
    curves: impl Fn(f64) -> [(f64, f64); V],
) -> Vec<[[f64; 4]; V]> {
    let dp = 1.0 / CELLS_PER_QUADRANT as f64;
    // Value and slope per cell width at each cell end.
    let node = |j: usize| {
        let p = j as f64 * dp;
        let (y, z) = diamond_point(p);
        let dphi_dp = 1.0 / (y * y + z * z);
        curves(ice_angle + z.atan2(y)).map(|(value, slope)| [value, slope * dphi_dp * dp])
    };
    let mut cells = Vec::with_capacity(CELLS);
    let mut left = node(0);
    for j in 0..CELLS {
        let right = node(j + 1);
        cells.push(std::array::from_fn(|k| {
            let ([y0, m0], [y1, m1]) = (left[k], right[k]);
            [
                y0,
                m0,
                3.0 * (y1 - y0) - 2.0 * m0 - m1,
                2.0 * (y0 - y1) + m0 + m1,
            ]
        }));
        left = right;
    }
    cells
}

/// C_D, C_L and C_M of one section at a fixed ice angle against the
/// pseudo-angle of the relative wind, on the cells of [`DirectionTable`]
/// (the same [`DirectionTable::locate`] finds them): the twist path reads
/// its force and moment at one cell, without the angle of attack, hence
/// without atan2. C_D and C_L are the [`DirectionTable`]'s cubics (the same
/// coefficients, so the same values bit for bit), C_M is resampled as they
/// are, to the same error.
#[derive(Debug, Clone, PartialEq)]
pub struct TwistTable {
    cells: Box<[TwistCell; CELLS]>,
}

/// The cubic coefficients c0..c3 of (C_D, C_L, C_M, 0) over one cell: the
/// evaluation runs on the three at once in one four-lane register, and two
/// cache lines hold the cell.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(align(64))]
struct TwistCell([[f64; 4]; 4]);

impl TwistTable {
    /// Tabulates the coefficients of `coefficients` at α = `ice_angle` + φ
    /// for every relative-wind direction φ.
    pub fn new(coefficients: &Coefficients, ice_angle: f64) -> Self {
        let moment = coefficients.moment();
        let cells = hermite_cells(ice_angle, |alpha| {
            let s = coefficients.exact(alpha);
            [(s.cd, s.cd_slope), (s.cl, s.cl_slope), moment.eval(alpha)]
        });
        let cells: Vec<TwistCell> = (cells.into_iter())
            .map(|[d, l, m]| {
                TwistCell(std::array::from_fn(|power| {
                    [d[power], l[power], m[power], 0.0]
                }))
            })
            .collect();
        let cells = cells.into_boxed_slice().try_into().expect("CELLS cells");
        Self { cells }
    }

    /// (C_D, C_L, C_M) at offset `t` ∈ [0, 1] of cell `cell` (from
    /// [`DirectionTable::locate`]).
    #[inline(always)]
    pub fn coefficients_in(&self, cell: usize, t: f64) -> [f64; 3] {
        let [c0, c1, c2, c3] = self.cells[cell & (CELLS - 1)].0;
        let horner: [f64; 4] =
            std::array::from_fn(|lane| ((c3[lane] * t + c2[lane]) * t + c1[lane]) * t + c0[lane]);
        [horner[0], horner[1], horner[2]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn pseudo_angle_is_monotone_in_the_angle_and_exact_on_the_axes() {
        let mut last = -1.0;
        for k in 0..10_000 {
            let phi = TAU * k as f64 / 10_000.0;
            let p = pseudo_angle(3.0 * phi.cos(), 3.0 * phi.sin());
            assert!((0.0..4.0).contains(&p) && p > last, "φ = {phi}: p = {p}");
            last = p;
            let (y, z) = diamond_point(p);
            assert!((z.atan2(y).rem_euclid(TAU) - phi).abs() < 1e-12);
        }
        assert_eq!(pseudo_angle(2.0, 0.0), 0.0);
        assert_eq!(pseudo_angle(0.0, 2.0), 1.0);
        assert_eq!(pseudo_angle(-2.0, 0.0), 2.0);
        assert_eq!(pseudo_angle(0.0, -2.0), 3.0);
        assert_eq!(pseudo_angle(0.0, 0.0), 0.0);
    }

    #[test]
    fn table_position_stays_inside_for_extreme_inputs() {
        let c = Coefficients::constant(1.0, 0.5, 0.0).unwrap();
        let table = DirectionTable::new(&c, 0.0);
        for (y, z) in [(1.0, -1e-300), (1e300, -1.0), (0.0, 0.0), (-0.0, -0.0)] {
            let (cd, cl) = table.drag_lift(y, z);
            assert!(
                (cd - 1.0).abs() < 1e-14 && (cl - 0.5).abs() < 1e-14,
                "({y}, {z})"
            );
        }
        // A NaN position reads the last cell without panicking and stays NaN, so the
        // caller's finiteness checks see it.
        let (cd, cl) = table.drag_lift_at(f64::NAN);
        assert!(cd.is_nan() && cl.is_nan());
    }

    #[test]
    fn locate_splits_every_position_into_a_cell_and_an_offset() {
        // Integer positions (the quadrant corners among them) may land at
        // t = 1 of the cell to their left; every position is recovered
        // exactly and stays inside the table, the end u = 4·cells included.
        let halves = (0..=2 * CELLS).map(|k| k as f64 / 2.0);
        let inside = (0..10_000).map(|k| CELLS as f64 * k as f64 / 10_000.0 + 1e-9);
        for u in halves.chain(inside) {
            let (cell, t) = DirectionTable::locate(u);
            assert!(
                cell < CELLS && (0.0..=1.0).contains(&t),
                "u = {u}: {cell}, {t}"
            );
            assert_eq!(cell as f64 + t, u, "u = {u}");
        }
        let (cell, t) = DirectionTable::locate(f64::NAN);
        assert!(cell < CELLS && t.is_nan());
    }
}
