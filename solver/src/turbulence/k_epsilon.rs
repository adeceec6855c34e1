//! The standard k-epsilon model (Launder & Spalding 1974) in axisymmetric form, with the log-law
//! wall functions (the registry's `k-epsilon`) or the two-layer all-y+ near-wall treatment
//! ([`super::two_layer`], `k-epsilon-two-layer`).
//!
//! ```text
//! div(phi, k)   - laplacian(mu + mu_t/sigma_k,   k)   == G - rho epsilon
//! div(phi, eps) - laplacian(mu + mu_t/sigma_eps, eps) == C1 G eps/k - C2 rho eps^2/k
//! mu_t = rho C_mu k^2 / eps
//! G = mu_t [ 2 (du_z/dz)^2 + 2 (du_r/dr)^2 + 2 (u_r/r)^2 + (du_z/dr + du_r/dz)^2 ]
//! ```
//!
//! The `2 (u_r / r)^2` term is the hoop strain of axisymmetric flow. Sinks are linearised into
//! the diagonal (`rho eps/k` and `C2 rho eps/k`), production is explicit and non-negative, and
//! convection is upwind by default, so both matrices are M-matrices with non-negative sources
//! and k, epsilon stay positive; a floor guards against round-off. In wall-adjacent cells the
//! wall treatment replaces G and fixes epsilon (not just a face value), see
//! [`super::wall_functions`] and [`super::two_layer`].
//!
//! The eddy viscosity is capped at [`MAX_VISCOSITY_RATIO`] times the molecular one: where an
//! iterate drives epsilon to its floor with k finite, `k^2 / eps` would otherwise make a cell's
//! `a_P` so large that the pressure correction loses it (its `D = V / a_P` tends to 0).

use super::eddy_viscosity::{tangential, wall_slip, EddyViscosity};
use super::equation::{blend_values, check_finite, fix_values, solve_bounded, strain, transport};
use super::two_layer::TwoLayer;
use super::wall_functions::WallFunction;
use super::{ModelEntry, TurbulenceInputs, TurbulenceModel};
use crate::boundary::BoundarySet;
use crate::error::SolverError;
use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::settings::{Fluid, SteadyStart};
use crate::terms::ddt::ddt;
use crate::terms::{explicit_source, implicit_source};
use geometry::{R, Z};

/// Model coefficients (Launder & Spalding 1974).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KEpsilonConstants {
    /// Eddy-viscosity coefficient.
    pub c_mu: f64,
    /// Production coefficient of epsilon.
    pub c1: f64,
    /// Destruction coefficient of epsilon.
    pub c2: f64,
    /// Turbulent Prandtl number of k.
    pub sigma_k: f64,
    /// Turbulent Prandtl number of epsilon.
    pub sigma_eps: f64,
}

impl KEpsilonConstants {
    /// Launder & Spalding's (1974) values, as OpenFOAM's `kEpsilon`.
    pub const DEFAULT: KEpsilonConstants = KEpsilonConstants {
        c_mu: 0.09,
        c1: 1.44,
        c2: 1.92,
        sigma_k: 1.0,
        sigma_eps: 1.3,
    };
}

impl Default for KEpsilonConstants {
    fn default() -> Self {
        KEpsilonConstants::DEFAULT
    }
}

/// Largest `mu_t / mu`: ANSYS Fluent's default solution limit on the turbulent viscosity ratio
/// (Fluent User's Guide, "Solution Limits"). Ports at Re_port up to 1e5 converge to ratios of a
/// few hundred, so the cap acts only on a diverging iterate.
pub const MAX_VISCOSITY_RATIO: f64 = 1e5;

/// `rho C_mu k^2 / eps`, capped at [`MAX_VISCOSITY_RATIO`] `mu` (Pa s).
fn eddy_viscosity(rho: f64, mu: f64, c_mu: f64, k: f64, epsilon: f64) -> f64 {
    (rho * c_mu * k * k / epsilon).min(MAX_VISCOSITY_RATIO * mu)
}

/// A cell whose blend is within this of 1 solves the plain epsilon equation.
const INNER_LAYER_EDGE: f64 = 1e-4;

/// k-epsilon with the two-layer all-y+ near-wall treatment ([`super::two_layer`]).
pub const ENTRY_TWO_LAYER: ModelEntry = ModelEntry {
    name: "k-epsilon-two-layer",
    equations: &["k", "epsilon"],
    inlet: |u, i, l| super::inlet_turbulence(u, i, l, KEpsilonConstants::DEFAULT.c_mu).to_vec(),
    // Developed pipe friction against Colebrook (BENCHMARKS.md section 7): within 1 % at a
    // first-cell y+ up to 1, 3 % at 2, 7-15 % too high from 3 to 30 (the buffer layer, which one
    // cell cannot resolve), 2 % from 40.
    wall_yplus: super::WallRange {
        valid: &[[0.0, 1.5], [40.0, 300.0]],
        advised: 1.0,
        mesh_default: Some(1.0),
        wall_cell_refines: true,
    },
    build: |mesh, boundaries, fluid, initial| {
        let mut model = KEpsilon::new(mesh, boundaries, fluid, initial);
        model.use_two_layer(mesh);
        Box::new(model)
    },
};

/// The registry's k-epsilon: Launder & Spalding's log-law wall functions, OpenFOAM's `kEpsilon`
/// with `epsilonWallFunction` and `nutkWallFunction` (the cross-check of `export-openfoam`).
pub const ENTRY: ModelEntry = ModelEntry {
    name: "k-epsilon",
    equations: &["k", "epsilon"],
    inlet: |u, i, l| super::inlet_turbulence(u, i, l, KEpsilonConstants::DEFAULT.c_mu).to_vec(),
    // The log law the wall functions assume holds from y+ of about 30 (Pope 2000, sec. 7.1.4);
    // 100 keeps the wall cell well inside the inner layer of a port bore at Re 1e4-1e5. Below 10
    // the pipe friction rises by 5-76 % (BENCHMARKS.md section 7).
    wall_yplus: super::WallRange {
        valid: &[[30.0, 100.0]],
        advised: 50.0,
        mesh_default: Some(50.0),
        wall_cell_refines: false,
    },
    build: |mesh, boundaries, fluid, initial| {
        Box::new(KEpsilon::new(mesh, boundaries, fluid, initial))
    },
};

/// How the model treats the layer next to a wall.
#[derive(Debug, Clone, PartialEq)]
pub enum NearWall {
    /// Launder & Spalding's log-law wall functions in the wall cell.
    LogLaw,
    /// The two-layer all-y+ treatment with the cells' wall distances, m.
    TwoLayer(TwoLayer, Vec<f64>),
}

/// Index of k among the model's fields.
const K: usize = 0;
/// Index of epsilon among the model's fields.
const EPSILON: usize = 1;

/// State and workspace of the k-epsilon model on one mesh.
#[derive(Debug)]
pub struct KEpsilon {
    /// Coefficients.
    pub constants: KEpsilonConstants,
    /// Log-law wall function.
    pub wall: WallFunction,
    /// Near-wall treatment.
    pub near_wall: NearWall,
    /// The fields k (m^2/s^2) and epsilon (m^2/s^3), mu_t, the walls and the solver.
    pub base: EddyViscosity,
}

impl KEpsilon {
    /// Sets up the model with uniform initial `[k, epsilon]`; walls are the patches that report a
    /// wall velocity.
    pub fn new(
        mesh: &FvMesh,
        boundaries: &BoundarySet,
        fluid: &Fluid,
        initial: &[f64],
    ) -> KEpsilon {
        let constants = KEpsilonConstants::default();
        let mu_t = eddy_viscosity(
            fluid.density_kg_m3,
            fluid.viscosity_pa_s,
            constants.c_mu,
            initial[K],
            initial[EPSILON],
        );
        KEpsilon {
            constants,
            wall: WallFunction {
                c_mu: constants.c_mu,
                ..WallFunction::default()
            },
            near_wall: NearWall::LogLaw,
            base: EddyViscosity::new(mesh, boundaries, initial, mu_t),
        }
    }

    /// Switches to the two-layer all-y+ near-wall treatment.
    pub fn use_two_layer(&mut self, mesh: &FvMesh) {
        let faces = self.base.wall_faces();
        self.near_wall = NearWall::TwoLayer(
            TwoLayer::new(&self.wall),
            mesh.nearest_face_distance(&faces),
        );
    }

    /// `mu_t` of cell `i` from its k and epsilon (blended with Wolfshtein's near a wall), Pa s.
    fn cell_mu_t(&self, i: usize, rho: f64, mu: f64) -> f64 {
        let (k, e) = (
            self.base.fields[K].internal[i],
            self.base.fields[EPSILON].internal[i],
        );
        let outer = eddy_viscosity(rho, mu, self.constants.c_mu, k, e);
        match &self.near_wall {
            NearWall::LogLaw => outer,
            NearWall::TwoLayer(t, y) => {
                let lambda = TwoLayer::lambda(TwoLayer::re_y(k, y[i], mu / rho));
                lambda * outer + (1.0 - lambda) * t.mu_t(rho, k, y[i], mu / rho)
            }
        }
    }

    fn update_wall_functions(&mut self, mesh: &FvMesh, fluid: &Fluid, u: &[Field; 2]) {
        let y_lam = self.wall.y_star_laminar();
        self.base.wall_values = self
            .base
            .walls
            .iter()
            .map(|w| {
                let du_t = tangential(mesh, w.face, wall_slip(mesh, u, w));
                let (k, rho, mu) = (
                    self.base.fields[K].internal[w.cell],
                    fluid.density_kg_m3,
                    fluid.viscosity_pa_s,
                );
                match &self.near_wall {
                    NearWall::LogLaw => {
                        self.wall.evaluate_with_edge(y_lam, k, du_t, w.y_m, rho, mu)
                    }
                    NearWall::TwoLayer(t, _) => t.wall_values(&self.wall, k, du_t, w.y_m, rho, mu),
                }
            })
            .collect();
    }
}

impl TurbulenceModel for KEpsilon {
    fn name(&self) -> &'static str {
        match self.near_wall {
            NearWall::LogLaw => ENTRY.name,
            NearWall::TwoLayer(..) => ENTRY_TWO_LAYER.name,
        }
    }

    fn equations(&self) -> &'static [&'static str] {
        ENTRY.equations
    }

    fn velocity_exponents(&self) -> &'static [i32] {
        &[2, 3]
    }

    fn base(&self) -> &EddyViscosity {
        &self.base
    }

    /// Relaxed SIMPLEC: on the default k-epsilon battery (BENCHMARKS.md section 1) the
    /// pseudo-transient start took 16 % more outer iterations (196 786 against 170 355) and
    /// answered no point more.
    fn steady_start(&self) -> SteadyStart {
        SteadyStart::Relaxed
    }

    fn base_mut(&mut self) -> &mut EddyViscosity {
        &mut self.base
    }

    /// Turbulent viscosity on every face, Pa s: interpolated inside, `rho C_mu k^2 / eps` of the
    /// boundary values on boundary faces (at a fixed-value inlet that is the incoming stream's,
    /// not the first cell's, as OpenFOAM's `calculated` nut), `mu_w - mu` on wall-function faces.
    fn face_mu_t(&self, mesh: &FvMesh, fluid: &Fluid) -> Vec<f64> {
        let (rho, mu, c_mu) = (
            fluid.density_kg_m3,
            fluid.viscosity_pa_s,
            self.constants.c_mu,
        );
        let [k, e] = [K, EPSILON].map(|f| &self.base.fields[f].boundary);
        let floor = self.base.floors[EPSILON];
        self.base.face_mu_t(mesh, fluid, |b, _| {
            eddy_viscosity(rho, mu, c_mu, k[b], e[b].max(floor))
        })
    }

    /// Starts k and epsilon from the velocity field `u` with the inlet's intensity `i` and length
    /// scale `l` (m): `k = 3/2 (i |u|)^2`, `eps = C_mu^(3/4) k^(3/2) / l` per cell, never below the
    /// uniform start; then `mu_t` follows.
    fn start_from_velocity(
        &mut self,
        mesh: &FvMesh,
        fluid: &Fluid,
        u: &[Field; 2],
        i: f64,
        l: f64,
    ) {
        let c_mu = self.constants.c_mu;
        for c in 0..mesh.n_cells() {
            let speed = u[Z].internal[c].hypot(u[R].internal[c]);
            let [k, e] = super::inlet_turbulence(speed, i, l, c_mu);
            if k > self.base.fields[K].internal[c] {
                self.base.fields[K].internal[c] = k;
                self.base.fields[EPSILON].internal[c] = e;
            }
            self.base.mu_t[c] = eddy_viscosity(
                fluid.density_kg_m3,
                fluid.viscosity_pa_s,
                c_mu,
                self.base.fields[K].internal[c],
                self.base.fields[EPSILON].internal[c],
            );
        }
        self.base.fields[K].update_boundary(mesh);
        self.base.fields[EPSILON].update_boundary(mesh);
    }

    /// Solves the epsilon and k equations once for the current flow; returns their normalised
    /// residuals `[k, epsilon]` and updates `mu_t`.
    fn correct(&mut self, inputs: &TurbulenceInputs) -> Result<Vec<f64>, SolverError> {
        let TurbulenceInputs {
            mesh,
            fluid,
            u,
            grad_u: gu,
            phi,
            scheme,
            relax,
            time,
            iteration,
        } = *inputs;
        let g = &mesh.mesh;
        let rho = fluid.density_kg_m3;
        let mu = fluid.viscosity_pa_s;
        let c = self.constants;
        let n = g.n_cells();
        let mut production: Vec<f64> = strain(mesh, u, gu)
            .zip(&self.base.mu_t)
            .map(|((s2, _), mu_t)| mu_t * s2)
            .collect();
        self.update_wall_functions(mesh, fluid, u);
        let wall_cells =
            super::wall_functions::wall_cells(mesh, &self.base.walls, &self.base.wall_values);
        for &(cell, gw, _) in &wall_cells {
            production[cell] = gw;
        }
        // Diffusivity mu + mu_t / sigma on faces, with the same face mu_t as the momentum equation.
        let mu_t_face = self.face_mu_t(mesh, fluid);
        let face_visc =
            |sigma: f64| -> Vec<f64> { mu_t_face.iter().map(|t| mu + t / sigma).collect() };
        // Dissipation.
        let m = &mut self.base.matrix;
        transport(
            mesh,
            phi,
            &self.base.fields[EPSILON],
            &face_visc(c.sigma_eps),
            scheme,
            m,
        );
        let (k, e) = (
            &self.base.fields[K].internal,
            &self.base.fields[EPSILON].internal,
        );
        explicit_source(
            &mut m.source,
            (0..n).map(|i| c.c1 * production[i] * e[i] / k[i] * g.cell_volume[i]),
        );
        implicit_source(
            &mut m.diag,
            (0..n).map(|i| c.c2 * rho * e[i] / k[i] * g.cell_volume[i]),
        );
        if let Some(t) = time {
            ddt(&mut m.diag, &mut m.source, t.rate, t.scheme, t.old[EPSILON]);
        }
        m.relax(relax, e);
        // The two-layer treatment: near a wall the epsilon equation is blended with Wolfshtein's
        // algebraic epsilon (fixed to it where the blend is 0); the wall cells are then fixed,
        // which overwrites their rows whole, blended or not.
        let nu = mu / rho;
        if let NearWall::TwoLayer(t, y) = &self.near_wall {
            let inner = (0..n).filter_map(|i| {
                let lambda = TwoLayer::lambda(TwoLayer::re_y(k[i], y[i], nu));
                (lambda < 1.0 - INNER_LAYER_EDGE).then(|| (i, lambda, t.epsilon(k[i], y[i], nu)))
            });
            blend_values(mesh, m, inner);
        }
        fix_values(
            mesh,
            m,
            wall_cells.iter().map(|&(cell, _, eps)| (cell, eps)),
        );
        let res_e = solve_bounded(
            mesh,
            &mut self.base.solver,
            m,
            &mut self.base.fields[EPSILON],
            self.base.floors[EPSILON],
        );
        // Turbulence kinetic energy.
        let m = &mut self.base.matrix;
        transport(
            mesh,
            phi,
            &self.base.fields[K],
            &face_visc(c.sigma_k),
            scheme,
            m,
        );
        let (k, e) = (
            &self.base.fields[K].internal,
            &self.base.fields[EPSILON].internal,
        );
        explicit_source(
            &mut m.source,
            (0..n).map(|i| production[i] * g.cell_volume[i]),
        );
        implicit_source(
            &mut m.diag,
            (0..n).map(|i| rho * e[i] / k[i] * g.cell_volume[i]),
        );
        if let Some(t) = time {
            ddt(&mut m.diag, &mut m.source, t.rate, t.scheme, t.old[K]);
        }
        m.relax(relax, k);
        let res_k = solve_bounded(
            mesh,
            &mut self.base.solver,
            m,
            &mut self.base.fields[K],
            self.base.floors[K],
        );
        check_finite(
            iteration,
            [
                ("k", res_k, &self.base.fields[K]),
                ("epsilon", res_e, &self.base.fields[EPSILON]),
            ],
        )?;
        for i in 0..n {
            self.base.mu_t[i] = self.cell_mu_t(i, rho, mu);
        }
        Ok(vec![res_k, res_e])
    }
}
