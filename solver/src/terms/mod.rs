//! Implicit finite-volume terms (`fvm::`) that add their contributions to an [`crate::matrix::FvMatrix`].
//!
//! Each term serves any scalar transported quantity (u_z, u_r, k, epsilon): the momentum and
//! turbulence equations are sums of these calls.

pub mod convection;
pub mod diffusion;
pub mod source;

pub use convection::{convection, vector_convection};
pub use diffusion::{diffusion, orthogonal_diffusion, vector_diffusion};
pub use source::{explicit_source, implicit_source};
