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

use super::eddy_viscosity::{wall_slip, EddyViscosity};
use super::equation::{check_finite, fix_values, solve_bounded, strain, transport};
use super::k_epsilon::MAX_VISCOSITY_RATIO;
use super::wall_functions::{WallFunction, WallValues};
use super::{ModelEntry, TurbulenceInputs, TurbulenceModel, TurbulenceState};
use crate::boundary::BoundarySet;
use crate::error::SolverError;
use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::gradient::green_gauss;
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
    equations: &["k", "omega"],
    inlet: |u, i, l| inlet_values(u, i, l).to_vec(),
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

/// Index of k among the model's fields.
const K: usize = 0;
/// Index of omega among the model's fields.
const OMEGA: usize = 1;

/// Under-relaxation of `F1` between steady iterations. `F1` reads the cross-diffusion it switches,
/// and in the tiny-k cells of the seed conical port's exit-cone wall layer the two, taken
/// explicitly, settle into a period-2 swing of omega by +-17 % that held its residual at 1.6e-6
/// (`examples/omega_probe.rs`); relaxed by half the swing dies out. The fixed point is unchanged.
const F1_RELAX: f64 = 0.5;

/// State and workspace of the k-omega SST model on one mesh.
#[derive(Debug)]
pub struct KOmegaSst {
    /// Coefficients.
    pub constants: SstConstants,
    /// Wall-law constants (kappa, E, C_mu = beta*).
    pub wall: WallFunction,
    /// The fields k (m^2/s^2) and omega (1/s), mu_t, the walls and the solver.
    pub base: EddyViscosity,
    /// Distance of each cell centre from the nearest wall, m.
    pub wall_distance: Vec<f64>,
    /// `F2` per cell from the last update of `mu_t`.
    f2: Vec<f64>,
    /// `F1` per cell from the last correction (empty before the first).
    f1: Vec<f64>,
    /// `sqrt(S2)` per cell from the last correction, 1/s.
    strain: Vec<f64>,
}

impl KOmegaSst {
    /// Sets up the model with uniform initial `[k, omega]`; walls are the patches that report a
    /// wall velocity.
    pub fn new(
        mesh: &FvMesh,
        boundaries: &BoundarySet,
        fluid: &Fluid,
        initial: &[f64],
    ) -> KOmegaSst {
        let constants = SstConstants::DEFAULT;
        let rho = fluid.density_kg_m3;
        let mu_t = limited(rho * initial[K] / initial[OMEGA], fluid);
        let base = EddyViscosity::new(mesh, boundaries, initial, mu_t);
        let n = mesh.n_cells();
        KOmegaSst {
            constants,
            wall: WallFunction {
                c_mu: constants.beta_star,
                ..WallFunction::default()
            },
            wall_distance: mesh.nearest_face_distance(&base.wall_faces()),
            base,
            f2: vec![0.0; n],
            f1: Vec::new(),
            strain: vec![0.0; n],
        }
    }

    /// `F1` per cell (cross-diffusion `cd` per cell, 1/s^2).
    fn f1(&self, nu: f64, cd: &[f64]) -> Vec<f64> {
        let c = &self.constants;
        (0..cd.len())
            .map(|i| {
                let (k, w, y) = (
                    self.base.fields[K].internal[i],
                    self.base.fields[OMEGA].internal[i],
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
        (0..self.base.fields[K].internal.len())
            .map(|i| {
                let (k, w, y) = (
                    self.base.fields[K].internal[i],
                    self.base.fields[OMEGA].internal[i],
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
        for i in 0..self.base.mu_t.len() {
            let (k, w) = (
                self.base.fields[K].internal[i],
                self.base.fields[OMEGA].internal[i],
            );
            let nu_t = c.a1 * k / (c.a1 * w).max(c.b1 * self.f2[i] * self.strain[i]);
            self.base.mu_t[i] = limited(fluid.density_kg_m3 * nu_t, fluid);
        }
    }

    /// Spalding's wall viscosity, the blended omega and the production of each wall face.
    fn update_wall_values(&mut self, mesh: &FvMesh, fluid: &Fluid, u: &[Field; 2]) {
        let (rho, nu) = (fluid.density_kg_m3, fluid.nu());
        let w = self.wall;
        let c_mu_4 = w.c_mu.powf(0.25);
        let beta_1 = self.constants.beta[0];
        self.base.wall_values = self
            .base
            .walls
            .iter()
            .map(|face| {
                // |u_P - u_w| over the normal distance: OpenFOAM's mag(snGrad(U)).
                let [du_z, du_r] = wall_slip(mesh, u, face);
                let du = du_z.hypot(du_r);
                let y = face.y_m;
                let u_tau = w.spalding_u_tau(du, y, nu);
                let nu_w = if du > 0.0 {
                    (u_tau * u_tau * y / du).max(nu)
                } else {
                    nu
                };
                let k = self.base.fields[K].internal[face.cell].max(0.0);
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

    fn equations(&self) -> &'static [&'static str] {
        ENTRY.equations
    }

    fn velocity_exponents(&self) -> &'static [i32] {
        &[2, 1]
    }

    fn base(&self) -> &EddyViscosity {
        &self.base
    }

    fn base_mut(&mut self) -> &mut EddyViscosity {
        &mut self.base
    }

    /// Eddy viscosity on every face, Pa s: interpolated inside; on boundary faces that of the
    /// boundary values of k and omega with the owner cell's limiter; `mu_w - mu` on walls.
    fn restore(&mut self, state: &TurbulenceState) {
        self.base.restore(state);
        // F1 is relaxed towards the restored state's own from the next correction on.
        self.f1.clear();
    }

    fn face_mu_t(&self, mesh: &FvMesh, fluid: &Fluid) -> Vec<f64> {
        let c = &self.constants;
        let rho = fluid.density_kg_m3;
        let [k, w] = [K, OMEGA].map(|f| &self.base.fields[f].boundary);
        let floor = self.base.floors[OMEGA];
        self.base.face_mu_t(mesh, fluid, |b, o| {
            let (k, w) = (k[b], w[b].max(floor));
            let nu_t = c.a1 * k / (c.a1 * w).max(c.b1 * self.f2[o] * self.strain[o]);
            limited(rho * nu_t, fluid)
        })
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
            if k > self.base.fields[K].internal[c] {
                self.base.fields[K].internal[c] = k;
                self.base.fields[OMEGA].internal[c] = w;
            }
            let (k, w) = (
                self.base.fields[K].internal[c],
                self.base.fields[OMEGA].internal[c],
            );
            self.base.mu_t[c] = limited(fluid.density_kg_m3 * k / w, fluid);
        }
        self.base.fields[K].update_boundary(mesh);
        self.base.fields[OMEGA].update_boundary(mesh);
    }

    /// Solves the omega and k equations once (OpenFOAM's order: omega first, with the wall
    /// cells fixed; k with the new omega); returns their residuals `[k, omega]`.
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
        let mut production: Vec<f64> = (0..n).map(|i| self.base.mu_t[i] * g_by_nu0[i]).collect();
        // The wall: omega and G in the wall cells.
        self.update_wall_values(mesh, fluid, u);
        let wall_cells =
            super::wall_functions::wall_cells(mesh, &self.base.walls, &self.base.wall_values);
        for &(cell, gw, w) in &wall_cells {
            production[cell] = gw;
            self.base.fields[OMEGA].internal[cell] = w;
        }
        self.base.fields[OMEGA].update_boundary(mesh);
        // Blending and cross-diffusion with the current k and omega.
        let grad_k = green_gauss(mesh, &self.base.fields[K]);
        let grad_w = green_gauss(mesh, &self.base.fields[OMEGA]);
        let cd: Vec<f64> = (0..n)
            .map(|i| {
                let dot = grad_k[i][Z] * grad_w[i][Z] + grad_k[i][R] * grad_w[i][R];
                2.0 * c.alpha_omega[1] * dot / self.base.fields[OMEGA].internal[i]
            })
            .collect();
        let mut f1 = self.f1(nu, &cd);
        // A time step takes F1 as it is: its outer iterations follow the flow, not a fixed point.
        if time.is_none() && self.f1.len() == n {
            for (new, old) in f1.iter_mut().zip(&self.f1) {
                *new = old + F1_RELAX * (*new - old);
            }
        }
        self.f1.clone_from(&f1);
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
        let m = &mut self.base.matrix;
        transport(
            mesh,
            phi,
            &self.base.fields[OMEGA],
            &diffusivity(c.alpha_omega),
            scheme,
            m,
        );
        let w = &self.base.fields[OMEGA].internal;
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
            ddt(&mut m.diag, &mut m.source, t.rate, t.scheme, t.old[OMEGA]);
        }
        m.relax(relax, w);
        fix_values(mesh, m, wall_cells.iter().map(|&(cell, _, w)| (cell, w)));
        let res_w = solve_bounded(
            mesh,
            &mut self.base.solver,
            m,
            &mut self.base.fields[OMEGA],
            self.base.floors[OMEGA],
        );
        // Turbulence kinetic energy, with the new omega.
        let m = &mut self.base.matrix;
        transport(
            mesh,
            phi,
            &self.base.fields[K],
            &diffusivity(c.alpha_k),
            scheme,
            m,
        );
        let (k, w) = (
            &self.base.fields[K].internal,
            &self.base.fields[OMEGA].internal,
        );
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
                ("omega", res_w, &self.base.fields[OMEGA]),
            ],
        )?;
        self.update_mu_t(fluid);
        Ok(vec![res_k, res_w])
    }
}
