//! Pressure-velocity algorithms behind one trait. An outer iteration assembles and solves the
//! momentum predictor, corrects pressure, velocity and fluxes, corrects the turbulence and
//! reports the residuals; how it couples pressure to velocity is the algorithm's. Every loop
//! (the relaxed and pseudo-transient steady loops, the time loop and, through it, the periodic
//! loop) advances the flow only through [`SimpleSolver::outer_iteration`], which hands the step
//! to the solver's algorithm, so a different pressure-velocity treatment plugs in beside
//! [`simplec::Simplec`] as one more file.

pub mod simplec;

pub use simplec::Simplec;

use crate::error::SolverError;
use crate::flow::{Flow, Residuals};
use crate::simple::SimpleSolver;
use crate::u_eqn::Inertia;

/// What a loop asks of one outer iteration.
#[derive(Debug, Clone, Copy)]
pub struct OuterStep<'a> {
    /// The outer iteration's number (from 1), for relaxation ramps and error messages.
    pub iteration: usize,
    /// The inertia of the momentum predictor: relaxation, a pseudo time step or a time step.
    pub inertia: Inertia<'a>,
    /// Under-relaxation of the transported turbulence fields in (0, 1].
    pub relax_turbulence: f64,
    /// False leaves the turbulence update out (a time step's correctors before its last one);
    /// its residuals are then zero: nothing was solved.
    pub turbulence: bool,
}

/// A pressure-velocity algorithm: one outer iteration of `flow` on the solver's mesh and
/// equations.
pub trait PressureVelocity: std::fmt::Debug + Send + Sync {
    /// Its name in notes and `fallbacks`.
    fn name(&self) -> &'static str;
    /// Advances `flow` by one outer iteration; a non-finite or too large residual is
    /// [`SolverError::Diverged`].
    fn outer_iteration(
        &self,
        solver: &mut SimpleSolver,
        flow: &mut Flow,
        step: &OuterStep,
    ) -> Result<Residuals, SolverError>;
}
