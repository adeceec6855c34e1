//! # solver: axisymmetric collocated finite-volume SIMPLE
//!
//! Knows a [`geometry::Mesh`], not a port. The pieces read like the textbook (Moukalled, Mangani &
//! Darwish, *The Finite Volume Method in CFD*, 2016; OpenFOAM's simpleFoam):
//!
//! - [`fvmesh`]: interpolation weights, owner-neighbour vectors and the over-relaxed split of each
//!   face area vector into an orthogonal part `E_f` and a non-orthogonal part `T_f`;
//! - [`field`] and [`boundary`]: cell fields with boundary face values, and boundary conditions as
//!   patch objects behind one trait;
//! - [`matrix`] and [`terms`]: the `FvMatrix` on face addressing (a_P, a_N, source) and the
//!   momentum's `FvVectorMatrix` (shared a_N, a_P and source per component), built from named
//!   terms (`convection`, `diffusion`, `source`), solved by [`linear`];
//! - [`gradient`]: Green-Gauss gradients with the axisymmetric wedge side-face term;
//! - [`momentum`], [`pressure`], [`simple`]: the two halves of SIMPLE(C) and the outer loop;
//! - [`report`]: the integrals a user reads (pressure drops, port force, damping).
//!
//! All quantities are SI; areas and volumes are per radian of revolution, so a mass flux `phi` is
//! in kg/s per radian and totals over the full circle carry a factor `2 pi`.

// Face- and cell-addressed loops index several parallel arrays (owner, neighbour, area vectors,
// coefficients) by the same face or cell id, as the textbook writes them; iterator zips would hide that.
#![allow(clippy::needless_range_loop)]

pub mod boundary;
pub mod error;
pub mod field;
pub mod fvmesh;
pub mod gradient;
pub mod linear;
pub mod matrix;
pub mod momentum;
pub mod monitor;
pub mod potential;
pub mod pressure;
pub mod report;
pub mod settings;
pub mod simple;
pub mod terms;
pub mod turbulence;

pub use error::SolverError;
pub use settings::{ConvectionScheme, Fluid, PressureCoupling, SolverSettings};

pub use simple::{Flow, Residuals, SimpleSolver, Solution};
