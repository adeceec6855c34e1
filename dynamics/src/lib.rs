//! # dynamics: the absorber driven by the CFD damping table
//!
//! Linear vibration models of the seed's inertial vibration absorber (appendices A-D) and the
//! numerics that let the CFD port table and the measured elastomer spring enter them:
//!
//! - [`model`]: the general N-DOF `M x'' + C x' + K x = f` (complex `K`) with its ground row;
//! - [`assembly`]: building a model from masses, springs, dampers and levers;
//! - [`lever`]: the seed's lever-mounted absorber mass (`m_B`, `I_G`, `R/r`);
//! - [`absorber`]: builders for the seed's 1-, 2- and 3-DOF systems (A.11, B.13-B.15, C.16-C.18);
//! - [`hydraulic`]: a hydraulic port's geometry mapped onto the lever (`R/r = A_D/A_d`,
//!   `m_B = rho A_d L`, `I_G = 0`);
//! - [`frf`]: receptance, displacement and force transmissibility;
//! - [`modal`]: undamped normal modes (`K v = w^2 M v`) and the isolation frequency `f_a`;
//! - [`damping`]: the CFD table, its force law `c_lin v + c_quad v|v|` and equivalent damping,
//!   and the oscillating-flow map `c_eq(X, F)`, `L_eq(X, F)`;
//! - [`nonlinear`]: the self-consistent amplitude-dependent damper at one frequency;
//! - [`spring`]: the measured `k(f)`, `eta(f)` table (appendix G built in);
//! - [`sweep`]: a full FRF sweep with its summary (natural frequencies, notch, peaks);
//! - [`config`]: the model-file schema (serde data, no file I/O);
//! - [`interp`]: clamped, flagged linear interpolation shared by the tables;
//! - [`error`]: typed errors.
//!
//! Units are SI throughout and named in identifiers (`mass_kg`, `omega_rad_s`, ...).

#![warn(missing_docs)]

pub mod absorber;
pub mod assembly;
pub mod config;
mod csv_rows;
pub mod damping;
pub mod error;
pub mod frf;
pub mod hydraulic;
pub mod interp;
pub mod lever;
pub mod modal;
pub mod model;
pub mod nonlinear;
pub mod spring;
pub mod sweep;

pub use absorber::{AbsorberSystem, SeedSystem};
pub use assembly::ModelBuilder;
pub use config::ModelFile;
pub use damping::{
    AmplitudeDamper, DamperState, DampingMethod, DampingTable, DirectionAsymmetry, DirectionalFit,
    ForceLaw, ForceLawFit, OscillationMap, OscillationPoint, PortDamper,
};
pub use error::{DampingTableError, DynamicsError, SpringTableError};
pub use hydraulic::HydraulicPort;
pub use interp::TableRange;
pub use lever::Lever;
pub use modal::{normal_modes, NormalModes};
pub use model::{LinearModel, Node, C64};
pub use nonlinear::{solve_damper, DamperSolution, IterationSettings};
pub use spring::{SpringTable, APPENDIX_G_55_SHORE_A};
pub use sweep::{frf_sweep, FrequencyGrid, FrfSweep, SweepOptions};
