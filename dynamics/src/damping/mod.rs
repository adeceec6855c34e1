//! The port as the absorber's damper: the CFD table, its force law and equivalent damping.
//!
//! - [`table`]: the CSV table of CFD runs (velocity, pressure drops, force, damping, converged);
//! - [`law`]: the force law `F(v) = c_lin v + c_quad v|v|` fitted by least squares;
//! - [`equivalent`]: the amplitude-dependent equivalent damping `c_eq(V)` (describing function,
//!   energy integral of the table, or the seed's direct look-up) used by [`crate::nonlinear`].

pub mod equivalent;
pub mod law;
pub mod table;

pub use equivalent::{DampingMethod, EquivalentDamping, PortDamper};
pub use law::{fit_force_law, ForceLaw, ForceLawFit};
pub use table::{DampingRow, DampingTable, SkippedRow, DAMPING_CSV_HEADER};
