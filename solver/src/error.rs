//! Solver errors; each carries what a user needs to act on it.

use thiserror::Error;

/// Why a solve stopped without an answer.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SolverError {
    /// A residual or field became non-finite or grew past the divergence limit.
    #[error("solve diverged at iteration {iteration} in the {equation} equation (residual {residual:e})")]
    Diverged {
        /// Outer (SIMPLE) iteration, from 1.
        iteration: usize,
        /// Equation name: `U_z`, `U_r`, `p`, `k`, `epsilon`.
        equation: &'static str,
        /// The offending normalised residual (may be NaN or infinite).
        residual: f64,
    },
    /// The iteration budget was spent without an answer of any kind.
    #[error("no converged answer: every solve ran out of its budget ({iterations} iterations) without converging")]
    NotConverged {
        /// Iterations run.
        iterations: usize,
    },
    /// The sparse factorisation failed (singular or indefinite matrix).
    #[error("linear solve of the {equation} equation failed: {reason}")]
    LinearSolve {
        /// Equation name.
        equation: &'static str,
        /// Factorisation error text.
        reason: String,
    },
    /// The problem set-up is inconsistent (a patch without a condition, say).
    #[error("invalid set-up: {0}")]
    Setup(String),
}
