//! Quasi-steady aerodynamics of a conductor section: coefficient tables, the
//! mean wind, drag/lift/moment per unit length, and Den Hartog's criterion.
//!
//! - [`table`]: the `[aero]` and `[wind]` case tables and coefficient files;
//! - [`coefficients`]: C_D, C_L, C_M against the angle of attack;
//! - [`spline`]: the periodic cubic spline;
//! - [`linear`]: the periodic piecewise-linear interpolant;
//! - [`knots`]: the knots both interpolants share;
//! - [`direction`]: the coefficients tabulated against the relative-wind
//!   direction, read by the force kernel;
//! - [`turn`]: sin and cos of the twist, vectorised, for the twist path;
//! - [`wind`]: the steady mean wind;
//! - [`forces`]: forces, moment and their velocity Jacobian;
//! - [`den_hartog`]: the 1-DOF instability criterion and onset speed;
//! - [`section`]: which coefficients, diameter and ice angle each span takes.
//!
//! Units are SI, angles radians (degrees only in `_deg` keys and table files).
//! Axes and sign conventions are stated in [`forces`] and `docs/aerodynamics.md`.

pub mod coefficients;
pub mod den_hartog;
pub mod direction;
pub mod forces;
pub mod knots;
pub mod linear;
pub mod section;
pub mod spline;
pub mod table;
pub mod turn;
pub mod wind;

pub use coefficients::{Coefficients, Curve, Interpolation};
pub use den_hartog::{
    den_hartog_coefficient, negative_intervals, onset_speed, unstable_ranges, AngleRange,
};
pub use forces::QuasiSteady;
pub use section::{span_aerodynamics, SpanAero};
pub use table::{AeroTable, WindTable};
pub use wind::Wind;
