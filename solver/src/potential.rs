//! A starting velocity field by potential flow, as OpenFOAM's `potentialFoam`.
//!
//! SIMPLE started from a uniform reservoir velocity spends hundreds of outer iterations moving
//! the mass into the port (the port's bulk speed is the area ratio times the reservoir's). The
//! irrotational flow with the same boundary fluxes already carries it:
//!
//! ```text
//! laplacian(Phi) = div(phi_b),   phi = -rho grad(Phi) . S,   u = -grad(Phi)
//! ```
//!
//! with `phi_b` the fixed boundary fluxes (inlet, walls, end plugs) and `Phi = 0` where the
//! pressure is fixed. It is the pressure-correction equation with `D = 1`, so it reuses that
//! matrix, its linear solver (solved to full accuracy: the start is then the same whichever solver
//! runs) and its flux correction.

use crate::error::SolverError;
use crate::flow::Flow;
use crate::gradient::green_gauss;
use crate::simple::SimpleSolver;
use geometry::{R, Z};

impl SimpleSolver {
    /// Replaces the velocity and flux of `flow` by the potential flow with its boundary fluxes.
    pub fn potential_flow(&mut self, flow: &mut Flow) -> Result<(), SolverError> {
        let mesh = &self.mesh;
        let g = &mesh.mesh;
        let ni = mesh.n_internal();
        let rho = self.fluid.density_kg_m3;
        // Fixed boundary fluxes only: internal faces and pressure-driven boundaries start at 0.
        let mut phi = flow.phi.clone();
        for f in 0..g.n_faces() {
            if f < ni || self.pressure_driven[f - ni] {
                phi[f] = 0.0;
            }
        }
        let gamma = vec![rho; g.n_faces()];
        let potential = self.solve_correction(&flow.p, &gamma, &mut phi, "potential", true)?;
        let (mesh, g) = (&self.mesh, &self.mesh.mesh);
        let grad = green_gauss(mesh, &potential);
        for c in [Z, R] {
            for i in 0..g.n_cells() {
                flow.u[c].internal[i] = -grad[i][c];
            }
            flow.u[c].update_boundary(mesh);
        }
        flow.phi = phi;
        self.previous = None;
        self.grad_u = None;
        Ok(())
    }
}
