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
//! - [`flow`]: the flow state a loop carries;
//! - [`momentum`] and [`u_eqn`]: the momentum equation's terms and the predictor's matrix with
//!   `a()`, `h()` and the Rhie-Chow `flux()`; [`pressure`]: the correction's kernels;
//! - [`simple`]: the solver of one case and its named steps (momentum predictor, pressure
//!   corrector, turbulence update); [`coupling`]: the pressure-velocity algorithm that runs those
//!   steps as one outer iteration, SIMPLEC its first; [`steady`]: the steady loop, SIMPLEC with pseudo-transient
//!   continuation as its fallback; [`transient`]: the time loop; [`periodic`]: the time loop
//!   under a periodic boundary drive until its cycles repeat; [`stop`] and [`monitor`]: when a
//!   loop stops; [`statistics`]: the mean of a time loop's series and its confidence interval;
//! - [`report`]: the integrals a user reads (pressure drops, port force, damping).
//!
//! All quantities are SI; areas and volumes are per radian of revolution, so a mass flux `phi` is
//! in kg/s per radian and totals over the full circle carry a factor `2 pi`.

// Face- and cell-addressed loops index several parallel arrays (owner, neighbour, area vectors,
// coefficients) by the same face or cell id, as the textbook writes them; iterator zips would hide that.
#![allow(clippy::needless_range_loop)]

pub mod anderson;
pub mod boundary;
pub mod coupling;
pub mod cycle;
pub mod error;
pub mod field;
pub mod flow;
pub mod fvmesh;
pub mod gradient;
pub mod linear;
pub mod matrix;
pub mod momentum;
pub mod monitor;
pub mod periodic;
pub mod potential;
pub mod pressure;
pub mod report;
pub mod settings;
pub mod simple;
pub mod statistics;
pub mod steady;
pub mod stop;
pub mod terms;
pub mod transient;
pub mod turbulence;
pub mod u_eqn;
pub mod verification;

pub use error::SolverError;
pub use settings::{ConvectionScheme, Fluid, PressureCoupling, SolverSettings, SteadyStart};

pub use flow::{Flow, Residuals};
pub use simple::SimpleSolver;
pub use steady::{Fallback, Solution};
pub use stop::StopCriterion;
