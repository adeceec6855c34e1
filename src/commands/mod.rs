//! One module per subcommand, and the mapping from errors to exit codes.

pub mod compare;
pub mod export_openfoam;
pub mod frf;
pub mod mesh;
pub mod oscillate;
pub mod run;
pub mod solve;
pub mod sweep;
pub mod validate;
pub mod verify;

use crate::case::CaseError;
use geometry::GeometryError;
use solver::SolverError;

/// Exit code of a failed command: 2 for bad input, 3 for a diverged solve, 1 otherwise.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    for cause in e.chain() {
        if cause.is::<CaseError>()
            || cause.is::<crate::output::run_set::OutputError>()
            || cause.is::<GeometryError>()
            || cause.is::<dynamics::DynamicsError>()
            || cause.is::<dynamics::DampingTableError>()
            || cause.is::<dynamics::SpringTableError>()
        {
            return 2;
        }
        if let Some(SolverError::Diverged { .. } | SolverError::NotConverged { .. }) =
            cause.downcast_ref::<SolverError>()
        {
            return 3;
        }
    }
    1
}
