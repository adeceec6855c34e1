//! Linear solvers for [`crate::matrix::FvMatrix`] systems.
//!
//! - [`direct`]: faer sparse Cholesky / LU on a pattern built once, with the symbolic
//!   factorisation reused: used for the pressure correction, where an exact solve makes every
//!   cell balance to round-off.
//! - [`krylov`]: preconditioned BiCGStab with OpenFOAM's diagonal-incomplete-LU (DILU) on the face
//!   addressing: used for momentum and turbulence, which are diagonally dominant and only need a
//!   modest residual reduction per outer iteration. Measured on the laminar port with 12k cells,
//!   the simplicial sparse LU took 63 % of the run; BiCGStab-DILU brings it to a few percent.

pub mod direct;
pub mod krylov;

pub use direct::{DirectSolver, Factorisation, SparsePattern};
pub use krylov::{BiCgStab, KrylovControls};

/// Makes the sparse factorisations single-threaded (for callers that run solves in parallel).
pub fn use_single_thread() {
    faer::set_global_parallelism(faer::Par::Seq);
}
