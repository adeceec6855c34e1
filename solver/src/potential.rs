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
    /// The potential flow of [`SimpleSolver::potential_flow`] with `correctors` deferred
    /// non-orthogonal corrections (Jasak 1996, sec. 3.3.1.3): the explicit part
    /// `-rho grad(Phi)_f . T_f` of each non-orthogonal face's flux is added and the imbalance
    /// it leaves is removed by a further solve, so the potential converges to that of the full
    /// Laplacian. The orthogonal operator alone, enough for a starting field, leaves an error on
    /// a skewed (coned) mesh that does not fall with refinement; a reference needs the full one.
    pub fn potential_flow_corrected(
        &mut self,
        flow: &mut Flow,
        correctors: usize,
    ) -> Result<(), SolverError> {
        let ni = self.mesh.n_internal();
        let n_faces = self.mesh.mesh.n_faces();
        let rho = self.fluid.density_kg_m3;
        let mut phi = flow.phi.clone();
        for f in 0..n_faces {
            if f < ni || self.pressure_driven[f - ni] {
                phi[f] = 0.0;
            }
        }
        let gamma = vec![rho; n_faces];
        let mut total: Option<crate::field::Field> = None;
        let mut explicit = vec![0.0; n_faces];
        for k in 0..=correctors {
            let x = self.solve_correction(&flow.p, &gamma, &mut phi, "potential", true)?;
            let t = match total.as_mut() {
                None => total.insert(x),
                Some(t) => {
                    for (a, b) in t.internal.iter_mut().zip(&x.internal) {
                        *a += b;
                    }
                    t.update_boundary(&self.mesh);
                    t
                }
            };
            if k == correctors {
                break;
            }
            let mesh = &self.mesh;
            let grad = green_gauss(mesh, t);
            for &f in &mesh.non_orthogonal_faces {
                let (p, n) = mesh.cells_of(f);
                let tf = mesh.non_orthogonal[f];
                let gz = mesh.interpolate(f, grad[p][Z], grad[n][Z]);
                let gr = mesh.interpolate(f, grad[p][R], grad[n][R]);
                let now = -rho * (gz * tf[Z] + gr * tf[R]);
                phi[f] += now - explicit[f];
                explicit[f] = now;
            }
        }
        let (mesh, g) = (&self.mesh, &self.mesh.mesh);
        let potential = total.expect("at least one solve");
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

    /// Replaces the velocity and flux of `flow` by the potential flow with its boundary fluxes
    /// (the orthogonal Laplacian only: a starting field).
    pub fn potential_flow(&mut self, flow: &mut Flow) -> Result<(), SolverError> {
        self.potential_flow_corrected(flow, 0)
    }
}
