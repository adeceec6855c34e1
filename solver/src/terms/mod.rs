//! Implicit finite-volume terms (`fvm::`) that add their contributions to an equation.
//!
//! Convection and diffusion serve a scalar transported quantity (k, epsilon, p') in an
//! [`crate::matrix::FvMatrix`] and the velocity (u_z, u_r) in an
//! [`crate::matrix::FvVectorMatrix`], one implementation for both: the coefficients the
//! components share are computed once, each component's diagonal, source and boundary terms in
//! turn. The sources add to one equation's diagonal or right-hand side. The momentum and
//! turbulence equations are sums of these calls.

pub mod convection;
pub mod ddt;
pub mod diffusion;
pub mod source;

pub use convection::{convection, vector_convection};
pub use diffusion::{diffusion, orthogonal_diffusion, vector_diffusion};
pub use source::{explicit_source, implicit_source};
