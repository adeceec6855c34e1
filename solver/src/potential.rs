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
//! with `phi_b` the fixed boundary fluxes (inlet, walls, a piston outlet) and `Phi = 0` where the
//! pressure is fixed. It is the pressure-correction equation with `D = 1`, so it reuses that
//! matrix, its symbolic factorisation and its flux correction.

use crate::boundary::Condition;
use crate::error::SolverError;
use crate::field::Field;
use crate::gradient::green_gauss;
use crate::pressure;
use crate::simple::{Flow, SimpleSolver};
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
        let conditions: Vec<Condition> = flow
            .p
            .conditions
            .iter()
            .map(|c| {
                if c.is_fixed() {
                    Condition::FixedValue(0.0)
                } else {
                    Condition::ZeroGradient
                }
            })
            .collect();
        let mut potential = Field::new(mesh, 0.0, conditions);
        let gamma = vec![rho; g.n_faces()];
        pressure::assemble_correction(
            mesh,
            &gamma,
            &potential,
            &phi,
            self.reference_cell,
            &mut self.correction_matrix,
        );
        let mut x = vec![0.0; g.n_cells()];
        self.pressure_solver
            .solve(&self.correction_matrix, &mut x)
            .map_err(|reason| SolverError::LinearSolve {
                equation: "potential",
                reason,
            })?;
        potential.internal = x;
        potential.update_boundary(mesh);
        pressure::correct_flux(mesh, &gamma, &potential, &mut phi);
        let grad = green_gauss(mesh, &potential);
        for c in [Z, R] {
            for i in 0..g.n_cells() {
                flow.u[c].internal[i] = -grad[i][c];
            }
            flow.u[c].update_boundary(mesh);
        }
        flow.phi = phi;
        self.previous = None;
        Ok(())
    }
}
