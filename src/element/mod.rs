//! Element kernels: small dense matrices in element-local DOF order, written
//! into caller-owned arrays. Elements know nothing of global numbering; the
//! assembler scatters them.

pub mod attachment;
pub mod cable;
pub mod damper;
pub mod insulator;
pub mod point_mass;

pub use cable::Cable;
pub use insulator::Pendulum;
