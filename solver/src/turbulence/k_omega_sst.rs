//! Menter's k-omega SST model (Menter, Kuntz & Langtry 2003) in axisymmetric form, with the
//! constants, limiters and wall treatment of OpenFOAM v1912's `kOmegaSST`:
//!
//! ```text
//! div(phi, k) - laplacian(mu + alpha_k mu_t, k)         == min(G, c1 rho beta* k omega) - rho beta* omega k
//! div(phi, w) - laplacian(mu + alpha_w mu_t, w)         == rho gamma min(G/nu_t, (c1/a1) beta* omega max(a1 omega, b1 F2 S))
//!                                                          - rho beta omega^2 + rho (1 - F1) CD_kw
//! mu_t = rho a1 k / max(a1 omega, b1 F2 S),  S = sqrt(2 S_ij S_ij),  CD_kw = 2 alpha_w2 grad k . grad omega / omega
//! ```
//!
//! (each coefficient `phi = F1 phi_1 + (1 - F1) phi_2`), plus OpenFOAM's `-(2/3) div(u)` terms,
//! linearised by sign. `G = mu_t (grad u : dev(grad u + grad u^T))` holds the hoop strain of
//! axisymmetric flow. At walls omega in the wall cell is `sqrt(omega_vis^2 + omega_log^2)` with
//! `omega_vis = 6 nu / (beta_1 y^2)` and `omega_log = sqrt(k) / (C_mu^1/4 kappa y)` (v1912's
//! `omegaWallFunction`, `blended`), the production there is `(nu_w + nu_t,w) |du/dn| C_mu^1/4
//! sqrt(k) / (kappa y)`, and the wall viscosity follows Spalding's law
//! (`nutUSpaldingWallFunction`): a first cell anywhere from the viscous sublayer to the log layer.

use super::equation::{check_finite, fix_values, solve_bounded, strain, transport};
use super::k_epsilon::MAX_VISCOSITY_RATIO;
use super::wall_functions::{WallFace, WallFunction, WallValues};
use super::{ModelEntry, TurbulenceInputs, TurbulenceModel};
use crate::boundary::BoundarySet;
use crate::error::SolverError;
use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::gradient::green_gauss;
use crate::linear::BiCgStab;
use crate::matrix::FvMatrix;
use crate::pressure::net_outflow;
use crate::settings::Fluid;
use crate::terms::ddt::ddt;
use crate::terms::{explicit_source, implicit_source};
use geometry::{R, Z};

/// Model coefficients (OpenFOAM v1912 `kOmegaSSTBase` defaults; Menter et al. 2003).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SstConstants {
    /// `1 / sigma_k` of the inner (1) and outer (2) sets.
    pub alpha_k: [f64; 2],
    /// `1 / sigma_omega` of the two sets.
    pub alpha_omega: [f64; 2],
    /// Production coefficients of omega.
    pub gamma: [f64; 2],
    /// Destruction coefficients of omega.
    pub beta: [f64; 2],
    /// Destruction coefficient of k (C_mu).
    pub beta_star: f64,
    /// Bradshaw's structural constant of the eddy-viscosity limiter.
    pub a1: f64,
    /// Coefficient of the strain rate in the eddy-viscosity limiter.
    pub b1: f64,
    /// Production limiter: `G <= c1 beta* k omega`.
    pub c1: f64,
}

impl SstConstants {
    /// OpenFOAM v1912's values.
    pub const DEFAULT: SstConstants = SstConstants {
        alpha_k: [0.85, 1.0],
        alpha_omega: [0.5, 0.856],
        gamma: [5.0 / 9.0, 0.44],
        beta: [0.075, 0.0828],
        beta_star: 0.09,
        a1: 0.31,
        b1: 1.0,
        c1: 10.0,
    };
}

/// `F1 p1 + (1 - F1) p2`.
fn blend(f1: f64, p: [f64; 2]) -> f64 {
    f1 * (p[0] - p[1]) + p[1]
}

/// The registry's k-omega SST.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "k-omega-sst",
    equations: ["k", "omega"],
    inlet: inlet_values,
    // omega and nut are blended between the sublayer and the log layer; between them (the buffer
    // layer) the pipe friction moved by up to 12 % (BENCHMARKS.md section 7), so the first cell
    // belongs in the sublayer (y+ <= 2, Menter 1994 asks for about 1) or in the log layer.
    // Meshed for 0.5 on the bore's estimate: the wall jet along a plug or port face runs at up to
    // 4.6 times the bore's y+, and on the D 60 / d 20 mm sudden port dp_total fell by 4.1 % from
    // y+ 1 to 0.5 and by 1.1 % more to 0.25 on the same core mesh (BENCHMARKS.md section 7).
    wall_yplus: super::WallRange {
        valid: &[[0.0, 2.0], [30.0, 300.0]],
        advised: 0.5,
        mesh_default: Some(0.5),
        wall_cell_refines: true,
    },
    build: |mesh, boundaries, fluid, initial| {
        Box::new(KOmegaSst::new(mesh, boundaries, fluid, initial))
    },
};

/// `[k, omega]` of a stream of speed `u` (m/s), intensity `i` and mixing length `l` (m):
/// `k = 3/2 (i u)^2`, `omega = sqrt(k) / (C_mu^1/4 l)` (OpenFOAM's
/// `turbulentMixingLengthFrequencyInlet`), the same turbulence as k-epsilon's inlet.
pub fn inlet_values(u_m_s: f64, i: f64, l_m: f64) -> [f64; 2] {
    let k = 1.5 * (i * u_m_s).powi(2);
    let c_mu = SstConstants::DEFAULT.beta_star;
    [k, k.sqrt() / (c_mu.powf(0.25) * l_m)]
}

/// State and workspace of the k-omega SST model on one mesh.
#[derive(Debug)]
pub struct KOmegaSst {
    /// Coefficients.
    pub constants: SstConstants,
    /// Wall-law constants (kappa, E, C_mu = beta*).
    pub wall: WallFunction,
    /// Turbulence kinetic energy, m^2/s^2.
    pub k: Field,
    /// Specific dissipation rate, 1/s.
    pub omega: Field,
    /// Eddy viscosity per cell, Pa s.
    pub mu_t: Vec<f64>,
    /// All wall faces (stationary and moving).
    pub walls: Vec<WallFace>,
    /// Wall values per entry of `walls`, from the last correction.
    pub wall_values: Vec<WallValues>,
    /// Distance of each cell centre from the nearest wall, m.
    pub wall_distance: Vec<f64>,
    /// `F2` per cell from the last update of `mu_t`.
    f2: Vec<f64>,
    /// `sqrt(S2)` per cell from the last correction, 1/s.
    strain: Vec<f64>,
    /// Lower bounds on k and omega: ten decades below the initial values.
    floors: [f64; 2],
    solver: BiCgStab,
    matrix: FvMatrix,
}

impl KOmegaSst {
    /// Sets up the model with uniform initial `[k, omega]`; walls are the patches that report a
    /// wall velocity.
    pub fn new(
        mesh: &FvMesh,
        boundaries: &BoundarySet,
        fluid: &Fluid,
        initial: [f64; 2],
    ) -> KOmegaSst {
        let constants = SstConstants::DEFAULT;
        let field = |i: usize| {
            Field::new(
                mesh,
                initial[i],
                boundaries.face_conditions(mesh, |c, _| c.turbulence()[i]),
            )
        };
        let g = &mesh.mesh;
        let ni = mesh.n_internal();
        let mut walls = Vec::new();
        for (patch, cond) in g.patches.iter().zip(&boundaries.patches) {
            if cond.wall_velocity().is_some() {
                for f in patch.faces() {
                    walls.push(WallFace {
                        face: f,
                        cell: g.owner[f],
                        y_m: mesh.wall_distance[f - ni],
                    });
                }
            }
        }
        let wall_faces: Vec<usize> = walls.iter().map(|w| w.face).collect();
        let n = g.n_cells();
        let rho = fluid.density_kg_m3;
        let mu_t = vec![limited(rho * initial[0] / initial[1], fluid); n];
        KOmegaSst {
            constants,
            wall: WallFunction {
                c_mu: constants.beta_star,
                ..WallFunction::default()
            },
            k: field(0),
            omega: field(1),
            mu_t,
            walls,
            wall_values: Vec::new(),
            wall_distance: mesh.nearest_face_distance(&wall_faces),
            f2: vec![0.0; n],
            strain: vec![0.0; n],
            floors: [1e-10 * initial[0], 1e-10 * initial[1]],
            solver: BiCgStab::new(mesh),
            matrix: FvMatrix::zeros(mesh),
        }
    }

    /// `F1` per cell (cross-diffusion `cd` per cell, 1/s^2).
    fn f1(&self, nu: f64, cd: &[f64]) -> Vec<f64> {
        let c = &self.constants;
        (0..cd.len())
            .map(|i| {
                let (k, w, y) = (
                    self.k.internal[i],
                    self.omega.internal[i],
                    self.wall_distance[i],
                );
                let cd_plus = cd[i].max(1e-10);
                let arg = ((k.sqrt() / (c.beta_star * w * y)).max(500.0 * nu / (y * y * w)))
                    .min(4.0 * c.alpha_omega[1] * k / (cd_plus * y * y))
                    .min(10.0);
                arg.powi(4).tanh()
            })
            .collect()
    }

    /// `F2` per cell.
    fn f2(&self, nu: f64) -> Vec<f64> {
        let c = &self.constants;
        (0..self.k.internal.len())
            .map(|i| {
                let (k, w, y) = (
                    self.k.internal[i],
                    self.omega.internal[i],
                    self.wall_distance[i],
                );
                let arg = ((2.0 / c.beta_star) * k.sqrt() / (w * y))
                    .max(500.0 * nu / (y * y * w))
                    .min(100.0);
                (arg * arg).tanh()
            })
            .collect()
    }

    /// `rho a1 k / max(a1 omega, b1 F2 S)` per cell, capped at [`MAX_VISCOSITY_RATIO`] `mu`.
    fn update_mu_t(&mut self, fluid: &Fluid) {
        let c = self.constants;
        self.f2 = self.f2(fluid.nu());
        for i in 0..self.mu_t.len() {
            let (k, w) = (self.k.internal[i], self.omega.internal[i]);
            let nu_t = c.a1 * k / (c.a1 * w).max(c.b1 * self.f2[i] * self.strain[i]);
            self.mu_t[i] = limited(fluid.density_kg_m3 * nu_t, fluid);
        }
    }

    /// Eddy viscosity on every face, Pa s: interpolated inside; on boundary faces that of the
    /// boundary values of k and omega with the owner cell's limiter; `mu_w - mu` on walls.
    fn face_mu_t(&self, mesh: &FvMesh, fluid: &Fluid) -> Vec<f64> {
        let c = &self.constants;
        let rho = fluid.density_kg_m3;
        let internal = mesh
            .internal_faces()
            .map(|(f, o, n)| mesh.interpolate(f, self.mu_t[o], self.mu_t[n]));
        let boundary = mesh.boundary_faces().map(|(b, o)| {
            let (k, w) = (
                self.k.boundary[b],
                self.omega.boundary[b].max(self.floors[1]),
            );
            let nu_t = c.a1 * k / (c.a1 * w).max(c.b1 * self.f2[o] * self.strain[o]);
            limited(rho * nu_t, fluid)
        });
        let mut face: Vec<f64> = internal.chain(boundary).collect();
        for (w, v) in self.walls.iter().zip(&self.wall_values) {
            face[w.face] = v.mu_wall - fluid.viscosity_pa_s;
        }
        face
    }

    /// Spalding's wall viscosity, the blended omega and the production of each wall face.
    fn update_wall_values(&mut self, mesh: &FvMesh, fluid: &Fluid, u: &[Field; 2]) {
        let ni = mesh.n_internal();
        let (rho, nu) = (fluid.density_kg_m3, fluid.nu());
        let w = self.wall;
        let c_mu_4 = w.c_mu.powf(0.25);
        let beta_1 = self.constants.beta[0];
        self.wall_values = self
            .walls
            .iter()
            .map(|face| {
                let b = face.face - ni;
                // |u_P - u_w| over the normal distance: OpenFOAM's mag(snGrad(U)).
                let du = (u[Z].internal[face.cell] - u[Z].boundary[b])
                    .hypot(u[R].internal[face.cell] - u[R].boundary[b]);
                let y = face.y_m;
                let u_tau = w.spalding_u_tau(du, y, nu);
                let nu_w = if du > 0.0 {
                    (u_tau * u_tau * y / du).max(nu)
                } else {
                    nu
                };
                let k = self.k.internal[face.cell].max(0.0);
                let omega_vis = 6.0 * nu / (beta_1 * y * y);
                let omega_log = k.sqrt() / (c_mu_4 * w.kappa * y);
                WallValues {
                    y_star: y * u_tau / nu,
                    mu_wall: rho * nu_w,
                    production: rho * nu_w * (du / y) * c_mu_4 * k.sqrt() / (w.kappa * y),
                    fixed: omega_vis.hypot(omega_log),
                }
            })
            .collect();
    }
}

/// An eddy viscosity capped at [`MAX_VISCOSITY_RATIO`] times the molecular one (Pa s).
fn limited(mu_t: f64, fluid: &Fluid) -> f64 {
    mu_t.min(MAX_VISCOSITY_RATIO * fluid.viscosity_pa_s)
}

impl TurbulenceModel for KOmegaSst {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn equations(&self) -> [&'static str; 2] {
        ENTRY.equations
    }

    fn fields(&self) -> [&Field; 2] {
        [&self.k, &self.omega]
    }

    fn velocity_exponents(&self) -> [i32; 2] {
        [2, 1]
    }

    fn fields_mut(&mut self) -> [&mut Field; 2] {
        [&mut self.k, &mut self.omega]
    }

    fn mu_t(&self) -> &[f64] {
        &self.mu_t
    }

    fn effective_viscosity(&self, mesh: &FvMesh, fluid: &Fluid) -> (Vec<f64>, Vec<f64>) {
        let mu = fluid.viscosity_pa_s;
        let cell = self.mu_t.iter().map(|t| mu + t).collect();
        let face = self.face_mu_t(mesh, fluid).iter().map(|t| mu + t).collect();
        (cell, face)
    }

    /// `k = 3/2 (i |u|)^2`, `omega = sqrt(k) / (C_mu^1/4 l)` per cell where that k exceeds the
    /// uniform start; then `mu_t = rho k / omega`.
    fn start_from_velocity(
        &mut self,
        mesh: &FvMesh,
        fluid: &Fluid,
        u: &[Field; 2],
        i: f64,
        l: f64,
    ) {
        for c in 0..mesh.n_cells() {
            let speed = u[Z].internal[c].hypot(u[R].internal[c]);
            let [k, w] = inlet_values(speed, i, l);
            if k > self.k.internal[c] {
                self.k.internal[c] = k;
                self.omega.internal[c] = w;
            }
            let (k, w) = (self.k.internal[c], self.omega.internal[c]);
            self.mu_t[c] = limited(fluid.density_kg_m3 * k / w, fluid);
        }
        self.k.update_boundary(mesh);
        self.omega.update_boundary(mesh);
    }

    /// Solves the omega and k equations once (OpenFOAM's order: omega first, with the wall
    /// cells fixed; k with the new omega); returns their residuals `[k, omega]`.
    fn correct(&mut self, inputs: &TurbulenceInputs) -> Result<[f64; 2], SolverError> {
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
        let (rho, mu, nu) = (fluid.density_kg_m3, fluid.viscosity_pa_s, fluid.nu());
        let c = self.constants;
        let n = g.n_cells();
        let volume = &g.cell_volume;
        // div(u) of the fluxes, grad u : dev(2 symm grad u) and S2 = 2 |symm grad u|^2.
        let div_u: Vec<f64> = net_outflow(mesh, phi)
            .iter()
            .zip(volume)
            .map(|(out, v)| out / (rho * v))
            .collect();
        let mut g_by_nu0 = vec![0.0; n];
        for (i, (s2, trace)) in strain(mesh, u, gu).enumerate() {
            self.strain[i] = s2.sqrt();
            g_by_nu0[i] = s2 - 2.0 / 3.0 * trace * trace;
        }
        let mut production: Vec<f64> = (0..n).map(|i| self.mu_t[i] * g_by_nu0[i]).collect();
        // The wall: omega and G in the wall cells.
        self.update_wall_values(mesh, fluid, u);
        let wall_cells = super::wall_functions::wall_cells(mesh, &self.walls, &self.wall_values);
        for &(cell, gw, w) in &wall_cells {
            production[cell] = gw;
            self.omega.internal[cell] = w;
        }
        self.omega.update_boundary(mesh);
        // Blending and cross-diffusion with the current k and omega.
        let grad_k = green_gauss(mesh, &self.k);
        let grad_w = green_gauss(mesh, &self.omega);
        let cd: Vec<f64> = (0..n)
            .map(|i| {
                let dot = grad_k[i][Z] * grad_w[i][Z] + grad_k[i][R] * grad_w[i][R];
                2.0 * c.alpha_omega[1] * dot / self.omega.internal[i]
            })
            .collect();
        let f1 = self.f1(nu, &cd);
        self.f2 = self.f2(nu);
        let mu_t_face = self.face_mu_t(mesh, fluid);
        let f1_face: Vec<f64> = mesh
            .internal_faces()
            .map(|(f, o, nb)| mesh.interpolate(f, f1[o], f1[nb]))
            .chain(mesh.boundary_faces().map(|(_, o)| f1[o]))
            .collect();
        let diffusivity = |alpha: [f64; 2]| -> Vec<f64> {
            mu_t_face
                .iter()
                .zip(&f1_face)
                .map(|(t, f)| mu + blend(*f, alpha) * t)
                .collect()
        };
        // Specific dissipation.
        let m = &mut self.matrix;
        transport(
            mesh,
            phi,
            &self.omega,
            &diffusivity(c.alpha_omega),
            scheme,
            m,
        );
        let w = &self.omega.internal;
        let limit = |i: usize| {
            (c.c1 / c.a1)
                * c.beta_star
                * w[i]
                * (c.a1 * w[i]).max(c.b1 * self.f2[i] * self.strain[i])
        };
        explicit_source(
            &mut m.source,
            (0..n).map(|i| {
                let gamma = blend(f1[i], c.gamma);
                let cross = (1.0 - f1[i]) * cd[i];
                let explicit_cross = if cross > 0.0 { cross } else { 0.0 };
                let div = 2.0 / 3.0 * gamma * div_u[i];
                let explicit_div = if div < 0.0 { -div * w[i] } else { 0.0 };
                rho * (gamma * g_by_nu0[i].min(limit(i)) + explicit_cross + explicit_div)
                    * volume[i]
            }),
        );
        implicit_source(
            &mut m.diag,
            (0..n).map(|i| {
                let beta = blend(f1[i], c.beta);
                let cross = (1.0 - f1[i]) * cd[i];
                let implicit_cross = if cross < 0.0 { -cross / w[i] } else { 0.0 };
                let div = 2.0 / 3.0 * blend(f1[i], c.gamma) * div_u[i];
                rho * (beta * w[i] + implicit_cross + div.max(0.0)) * volume[i]
            }),
        );
        if let Some(t) = time {
            ddt(&mut m.diag, &mut m.source, t.rate, t.scheme, t.old[1]);
        }
        m.relax(relax, w);
        fix_values(mesh, m, wall_cells.iter().map(|&(cell, _, w)| (cell, w)));
        let res_w = solve_bounded(mesh, &mut self.solver, m, &mut self.omega, self.floors[1]);
        // Turbulence kinetic energy, with the new omega.
        let m = &mut self.matrix;
        transport(mesh, phi, &self.k, &diffusivity(c.alpha_k), scheme, m);
        let (k, w) = (&self.k.internal, &self.omega.internal);
        explicit_source(
            &mut m.source,
            (0..n).map(|i| {
                let pk = production[i].min(c.c1 * c.beta_star * rho * k[i] * w[i]);
                let div = 2.0 / 3.0 * rho * div_u[i];
                let explicit_div = if div < 0.0 { -div * k[i] } else { 0.0 };
                (pk + explicit_div) * volume[i]
            }),
        );
        implicit_source(
            &mut m.diag,
            (0..n).map(|i| {
                let div = 2.0 / 3.0 * rho * div_u[i];
                (rho * c.beta_star * w[i] + div.max(0.0)) * volume[i]
            }),
        );
        if let Some(t) = time {
            ddt(&mut m.diag, &mut m.source, t.rate, t.scheme, t.old[0]);
        }
        m.relax(relax, k);
        let res_k = solve_bounded(mesh, &mut self.solver, m, &mut self.k, self.floors[0]);
        check_finite(
            iteration,
            [("k", res_k, &self.k), ("omega", res_w, &self.omega)],
        )?;
        self.update_mu_t(fluid);
        Ok([res_k, res_w])
    }

    fn walls(&self) -> (&[WallFace], &[WallValues]) {
        (&self.walls, &self.wall_values)
    }

    fn state_mut(&mut self) -> ([&mut Field; 2], &mut Vec<f64>, &mut Vec<WallValues>) {
        (
            [&mut self.k, &mut self.omega],
            &mut self.mu_t,
            &mut self.wall_values,
        )
    }
}
