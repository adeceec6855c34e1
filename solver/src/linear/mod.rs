//! Linear solvers for the equations of [`crate::matrix`].
//!
//! - [`direct`]: faer sparse Cholesky / LU on a pattern built once, with the symbolic
//!   factorisation reused: the pressure correction on small meshes, where an exact solve is cheap
//!   and makes every cell balance to round-off.
//! - [`amg`]: conjugate gradients preconditioned by aggregation multigrid: the pressure correction
//!   on large meshes, where the factorisation's n^1.5 cost per outer iteration dominates.
//! - [`krylov`]: preconditioned BiCGStab with OpenFOAM's diagonal-incomplete-LU (DILU) on the face
//!   addressing: used for momentum and turbulence, which are diagonally dominant and only need a
//!   modest residual reduction per outer iteration. Measured on the laminar port with 12k cells,
//!   the simplicial sparse LU took 63 % of the run; BiCGStab-DILU brings it to a few percent. It
//!   runs its recurrence in single precision against double-precision residuals, and solves the
//!   two momentum components side by side.

pub mod amg;
pub mod direct;
pub mod krylov;

pub use amg::{AmgError, AmgPcg, AmgReport};
pub use direct::{DirectSolver, Factorisation, SparsePattern};
pub use krylov::{BiCgStab, KrylovControls};

use crate::fvmesh::FvMesh;
use crate::matrix::FvMatrix;
use crate::settings::{PressureSolverKind, SolverSettings};

/// Makes the sparse factorisations single-threaded (for callers that run solves in parallel).
pub fn use_single_thread() {
    faer::set_global_parallelism(faer::Par::Seq);
}

/// Meshes with at least this many cells solve the pressure correction by multigrid under
/// [`PressureSolverKind::Auto`]. Measured on the seed sudden port in a developed state, one core
/// (`cargo bench --bench pressure_solvers`, BENCHMARKS.md section 2): at 3.8k cells the Cholesky
/// is as fast or faster (0.38-0.65 against 0.44-0.67 ms), at 9.8k multigrid (relTol 0.1) is
/// faster (1.3-2.1 against 2.1-2.9 ms), at 160k 35-48 against 134-176 ms.
pub const MULTIGRID_MIN_CELLS: usize = 8_000;

/// The solver of the symmetric positive-definite correction equations (pressure correction and
/// potential-flow start).
#[derive(Debug)]
pub enum CorrectionSolver {
    /// Sparse Cholesky, refactorised per solve.
    Direct(Box<DirectSolver>),
    /// Multigrid-preconditioned CG to `relative_tolerance`.
    Multigrid {
        /// The solver and its hierarchy.
        amg: Box<AmgPcg>,
        /// Target `|r| / |r_0|` of the pressure correction.
        relative_tolerance: f64,
        /// Whether a mesh the aggregation cannot coarsen falls back to the direct solver (under
        /// [`PressureSolverKind::Auto`]) instead of failing.
        fallback: bool,
    },
}

/// Most CG steps of a multigrid correction solve; a solve that has not converged by then is an
/// error (K-cycle CG reduces the residual about tenfold per step on these matrices).
const MULTIGRID_MAX_ITERATIONS: usize = 200;

/// Target `|r| / |r_0|` of a correction solved to full accuracy (the potential-flow start: once per
/// solve, so it costs little, and the start is then the same whichever solver runs).
const FULL_ACCURACY: f64 = 1e-10;

impl CorrectionSolver {
    /// The solver `settings` ask for on `mesh`.
    pub fn new(mesh: &FvMesh, settings: &SolverSettings) -> CorrectionSolver {
        let multigrid = match settings.pressure_solver {
            PressureSolverKind::Direct => false,
            PressureSolverKind::Multigrid => true,
            PressureSolverKind::Auto => mesh.n_cells() >= MULTIGRID_MIN_CELLS,
        };
        if multigrid {
            let ni = mesh.n_internal();
            let g = &mesh.mesh;
            CorrectionSolver::Multigrid {
                amg: Box::new(AmgPcg::new(
                    mesh.n_cells(),
                    &g.owner[..ni],
                    &g.neighbour[..ni],
                )),
                relative_tolerance: settings.pressure_tolerance,
                fallback: settings.pressure_solver == PressureSolverKind::Auto,
            }
        } else {
            CorrectionSolver::direct(mesh)
        }
    }

    fn direct(mesh: &FvMesh) -> CorrectionSolver {
        CorrectionSolver::Direct(Box::new(DirectSolver::new(mesh, Factorisation::Cholesky)))
    }

    /// Solves `m x = m.source` on `mesh` (x holds the initial guess for multigrid), to the
    /// pressure tolerance or, with `full_accuracy`, to 1e-10 (`FULL_ACCURACY`).
    pub fn solve(
        &mut self,
        mesh: &FvMesh,
        m: &FvMatrix,
        x: &mut [f64],
        full_accuracy: bool,
    ) -> Result<(), String> {
        match self {
            CorrectionSolver::Direct(d) => d.solve(m, x),
            CorrectionSolver::Multigrid {
                amg,
                relative_tolerance,
                fallback,
            } => {
                let target = if full_accuracy {
                    FULL_ACCURACY
                } else {
                    *relative_tolerance
                };
                match amg.solve(m, x, target, 0.0, MULTIGRID_MAX_ITERATIONS) {
                    Err(AmgError::Coarsening(_)) if *fallback => {
                        *self = CorrectionSolver::direct(mesh);
                        self.solve(mesh, m, x, full_accuracy)
                    }
                    Err(e) => Err(e.to_string()),
                    Ok(report) if report.relative_residual > target => Err(format!(
                        "multigrid CG reached |r|/|r0| = {:.2e} in {} iterations (target {:.1e})",
                        report.relative_residual, report.iterations, target
                    )),
                    Ok(_) => Ok(()),
                }
            }
        }
    }
}
