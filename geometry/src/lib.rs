//! # geometry: what the port is and how it is meshed
//!
//! The flow domain of an axisymmetric port is the half plane `r >= 0` of the (z, r) meridian plane
//! bounded by the inlet plane (z = 0), the outlet plane (z = z_max), the axis (r = 0) and a top wall
//! polyline (sleeve, port faces, port bore, cones). This crate knows nothing of flow:
//!
//! - [`shape`]: the domain outline built from port parameters (pipe, sudden or conical port, a
//!   user-drawn profile), validated so that every later stage can trust it;
//! - [`blocks`]: the structured multi-block decomposition of that outline and the wall grading;
//! - [`mesh`]: the face-based mesh (cells, faces with owner/neighbour, named patches) with
//!   axisymmetric metrics per radian, which is all the solver sees;
//! - [`quality`]: the mesh invariants (closed cells, positive volumes, exact outline cover) and
//!   quality figures (non-orthogonality, aspect ratio).

pub mod blocks;
pub mod error;
pub mod grading;
pub mod mesh;
pub mod quality;
pub mod shape;

pub use blocks::MeshControls;
pub use error::GeometryError;
pub use mesh::{Mesh, Patch, PatchKind, R, Z};
pub use shape::{Outline, PortEnd};
