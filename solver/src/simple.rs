//! The SIMPLE(C) outer loop (Patankar & Spalding 1972; Van Doormaal & Raithby 1984).
//!
//! One iteration: momentum predictor with the current pressure, Rhie-Chow fluxes, pressure
//! correction, then flux, velocity and pressure correction. The loop stops when every normalised
//! residual is below the tolerance, and stops with [`SolverError::Diverged`] (naming the iteration
//! and the equation) as soon as a residual or a field turns non-finite or exceeds the limit.

use crate::boundary::{BoundarySet, Condition, PatchCondition};
use crate::error::SolverError;
use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::gradient::{green_gauss, green_gauss_vector};
use crate::linear::{BiCgStab, CorrectionSolver, KrylovControls};
use crate::matrix::{FvMatrix, FvVectorMatrix};
use crate::momentum::{self, MomentumInputs};
use crate::monitor::{Convergence, IntegralMonitor, Sample};
use crate::pressure::{self, RhieChowInputs};
use crate::settings::{Fluid, PressureCoupling, SolverSettings};
use crate::turbulence::KEpsilon;
use geometry::{PatchKind, R, Z};

/// The flow state: velocity, pressure and face mass fluxes.
#[derive(Debug, Clone)]
pub struct Flow {
    /// Velocity components (u_z, u_r), m/s.
    pub u: [Field; 2],
    /// Static pressure (kinematic pressure times density), Pa.
    pub p: Field,
    /// Face mass flux, kg/s per radian, out of the owner.
    pub phi: Vec<f64>,
    /// Turbulence kinetic energy (m^2/s^2) after a turbulent solve. The momentum equation carries
    /// the isotropic Reynolds stress `2/3 rho k` inside `p` (as OpenFOAM's kinematic pressure
    /// does), so the mean static pressure is `p - 2/3 rho k`; see [`Flow::static_pressure_offset`].
    pub k: Option<Field>,
}

impl Flow {
    /// `2/3 rho k` on boundary face `b` (index `f - n_internal`), Pa; 0 in laminar flow.
    pub fn static_pressure_offset(&self, rho: f64, b: usize) -> f64 {
        self.k
            .as_ref()
            .map_or(0.0, |k| 2.0 / 3.0 * rho * k.boundary[b])
    }

    /// Copies `k` into `self.k`, reusing its buffers after the first call.
    pub fn sync_k(&mut self, k: &Field) {
        match &mut self.k {
            Some(own) if own.internal.len() == k.internal.len() => {
                own.internal.copy_from_slice(&k.internal);
                own.boundary.copy_from_slice(&k.boundary);
            }
            _ => self.k = Some(k.clone()),
        }
    }

    /// `2/3 rho k` in cell `c`, Pa; 0 in laminar flow.
    pub fn static_pressure_offset_cell(&self, rho: f64, c: usize) -> f64 {
        self.k
            .as_ref()
            .map_or(0.0, |k| 2.0 / 3.0 * rho * k.internal[c])
    }
}

/// Normalised residuals of one outer iteration.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Residuals {
    /// Outer iteration, from 1.
    pub iteration: usize,
    /// Axial momentum.
    pub u_z: f64,
    /// Radial momentum.
    pub u_r: f64,
    /// Continuity: sum of cell mass imbalances of the predicted fluxes over the inlet mass flux.
    pub continuity: f64,
    /// Turbulence kinetic energy (0 for laminar flow).
    pub k: f64,
    /// Dissipation rate (0 for laminar flow).
    pub epsilon: f64,
}

impl Residuals {
    /// The largest residual.
    pub fn max(&self) -> f64 {
        self.u_z
            .max(self.u_r)
            .max(self.continuity)
            .max(self.k)
            .max(self.epsilon)
    }
}

/// A finished solve.
#[derive(Debug, Clone)]
pub struct Solution {
    /// The final flow state.
    pub flow: Flow,
    /// Residuals of every iteration.
    pub history: Vec<Residuals>,
    /// Inlet pressure, dp_total, port force and elapsed time of every iteration.
    pub samples: Vec<Sample>,
    /// True when the solve converged (by residuals or by settled integrals).
    pub converged: bool,
    /// How the solve ended.
    pub convergence: Convergence,
    /// Relative variation of dp_total and port force over the last settling window, if measured.
    pub integral_variation: Option<f64>,
}

/// A SIMPLE(C) solver bound to one mesh, fluid, boundary set and settings.
#[derive(Debug)]
pub struct SimpleSolver {
    /// Mesh with finite-volume geometry.
    pub mesh: FvMesh,
    /// Fluid properties.
    pub fluid: Fluid,
    /// Loop controls.
    pub settings: SolverSettings,
    /// Boundary conditions per patch.
    pub boundaries: BoundarySet,
    /// Cell where p' = 0 when no boundary fixes the pressure level.
    pub reference_cell: Option<usize>,
    pub(crate) pressure_driven: Vec<bool>,
    mu_face: Vec<f64>,
    mu_cell: Vec<f64>,
    momentum_solver: BiCgStab,
    pub(crate) pressure_solver: CorrectionSolver,
    momentum_matrix: FvVectorMatrix,
    pub(crate) correction_matrix: FvMatrix,
    inlet_flux: f64,
    pub(crate) previous: Option<(Vec<f64>, Vec<f64>)>,
    /// Cell gradients of the velocity the last iteration left (k-epsilon reads them, and the next
    /// iteration's momentum equations): reset with `previous` when a solve starts.
    pub(crate) grad_u: Option<[Vec<[f64; 2]>; 2]>,
    /// The k-epsilon model, when the flow is turbulent.
    pub turbulence: Option<KEpsilon>,
}

impl SimpleSolver {
    /// Sets up a solver; `patches` must hold one condition per mesh patch, in mesh order.
    pub fn new(
        mesh: FvMesh,
        fluid: Fluid,
        settings: SolverSettings,
        patches: Vec<Box<dyn PatchCondition>>,
    ) -> Result<SimpleSolver, SolverError> {
        let boundaries = BoundarySet::new(&mesh, patches)?;
        let pressure_driven: Vec<bool> = boundaries
            .face_conditions(&mesh, |c, _| c.pressure())
            .iter()
            .map(|c| c.is_fixed())
            .collect();
        let reference_cell = if pressure_driven.iter().any(|&b| b) {
            None
        } else {
            // The cell nearest the outlet plane on the axis: far from the port, in quiet flow.
            let g = &mesh.mesh;
            (0..g.n_cells()).max_by(|&a, &b| {
                let key = |c: usize| g.cell_centre[c][Z] - g.cell_centre[c][R];
                key(a).total_cmp(&key(b))
            })
        };
        let mu = fluid.viscosity_pa_s;
        let n_faces = mesh.mesh.n_faces();
        let n_cells = mesh.n_cells();
        let momentum_solver = BiCgStab::new(&mesh);
        let pressure_solver = CorrectionSolver::new(&mesh, &settings);
        let momentum_matrix = FvVectorMatrix::zeros(&mesh);
        let correction_matrix = FvMatrix::zeros(&mesh);
        let mut solver = SimpleSolver {
            fluid,
            settings,
            boundaries,
            reference_cell,
            pressure_driven,
            mu_face: vec![mu; n_faces],
            mu_cell: vec![mu; n_cells],
            momentum_solver,
            pressure_solver,
            momentum_matrix,
            correction_matrix,
            inlet_flux: 0.0,
            previous: None,
            grad_u: None,
            turbulence: None,
            mesh,
        };
        let flow = solver.initial_flow(0.0);
        solver.inlet_flux = solver.inlet_mass_flux(&flow);
        Ok(solver)
    }

    /// Switches on the k-epsilon model, starting from uniform `[k, epsilon]` (m^2/s^2, m^2/s^3).
    pub fn enable_k_epsilon(&mut self, initial: [f64; 2]) {
        let ke = KEpsilon::new(&self.mesh, &self.boundaries, &self.fluid, initial);
        let (cell, face) = ke.effective_viscosity(&self.mesh, &self.fluid);
        self.mu_cell = cell;
        self.mu_face = face;
        self.turbulence = Some(ke);
    }

    /// Restarts k-epsilon from the velocity of `flow` (see [`KEpsilon::start_from_velocity`]).
    pub fn start_turbulence_from(&mut self, flow: &Flow, intensity: f64, length_scale_m: f64) {
        if let Some(ke) = self.turbulence.as_mut() {
            ke.start_from_velocity(&self.mesh, &self.fluid, &flow.u, intensity, length_scale_m);
            let (cell, face) = ke.effective_viscosity(&self.mesh, &self.fluid);
            self.mu_cell = cell;
            self.mu_face = face;
        }
    }

    /// The pressure-correction matrix of the last iteration (for benchmarks and checks).
    pub fn correction_matrix(&self) -> &FvMatrix {
        &self.correction_matrix
    }

    /// The effective viscosity per cell, Pa s.
    pub fn mu_cell(&self) -> &[f64] {
        &self.mu_cell
    }

    /// The effective viscosity per face, Pa s.
    pub fn mu_face(&self) -> &[f64] {
        &self.mu_face
    }

    /// A starting state: uniform axial velocity `u0` (m/s), zero pressure, boundary fluxes set.
    pub fn initial_flow(&self, u0: f64) -> Flow {
        let m = &self.mesh;
        let uz = Field::new(
            m,
            u0,
            self.boundaries.face_conditions(m, |c, x| c.velocity(x)[Z]),
        );
        let ur = Field::new(
            m,
            0.0,
            self.boundaries.face_conditions(m, |c, x| c.velocity(x)[R]),
        );
        let p = Field::new(
            m,
            0.0,
            self.boundaries.face_conditions(m, |c, _| c.pressure()),
        );
        let u = [uz, ur];
        let phi = pressure::interpolated_flux(m, self.fluid.density_kg_m3, &u);
        Flow { u, p, phi, k: None }
    }

    /// Solves `-laplacian(gamma, x) = -div(phi)` for `x` (0 where `p` is fixed, zero gradient
    /// elsewhere) and corrects `phi` with the same operator, so every cell balances; returns `x`.
    /// The pressure correction (gamma = rho D^c) and the potential-flow start (gamma = rho) share it;
    /// `full_accuracy` solves beyond the pressure tolerance when the linear solver is iterative.
    pub(crate) fn solve_correction(
        &mut self,
        p: &Field,
        gamma: &[f64],
        phi: &mut [f64],
        equation: &'static str,
        full_accuracy: bool,
    ) -> Result<Field, SolverError> {
        let mesh = &self.mesh;
        let conditions: Vec<Condition> = p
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
        let mut x = Field::new(mesh, 0.0, conditions);
        pressure::assemble_correction(
            mesh,
            gamma,
            &x,
            phi,
            self.reference_cell,
            &mut self.correction_matrix,
        );
        self.pressure_solver
            .solve(
                mesh,
                &self.correction_matrix,
                &mut x.internal,
                full_accuracy,
            )
            .map_err(|reason| SolverError::LinearSolve { equation, reason })?;
        x.update_boundary(mesh);
        pressure::correct_flux(mesh, gamma, &x, phi);
        Ok(x)
    }

    /// Magnitude of the mass flux through the inlet patch, kg/s per radian.
    fn inlet_mass_flux(&self, flow: &Flow) -> f64 {
        let g = &self.mesh.mesh;
        let inlet: f64 = g
            .patch(PatchKind::Inlet)
            .map_or(0.0, |p| p.faces().map(|f| flow.phi[f].abs()).sum());
        if inlet > 0.0 {
            inlet
        } else {
            flow.phi.iter().map(|v| v.abs()).sum::<f64>().max(1e-300)
        }
    }

    /// One outer iteration; returns its residuals. It continues from the state the previous
    /// iteration left (the previous fluxes for Rhie-Chow, the velocity gradients), which
    /// [`SimpleSolver::solve`] and [`SimpleSolver::potential_flow`] reset: a caller that replaces
    /// `flow` between iterations must start through one of them.
    pub fn iterate(&mut self, flow: &mut Flow, iteration: usize) -> Result<Residuals, SolverError> {
        let mesh = &self.mesh;
        let rho = self.fluid.density_kg_m3;
        let s = self.settings;
        let grad_p = green_gauss(mesh, &flow.p);
        let grad_u = match self.grad_u.take() {
            Some(g) => g,
            None => green_gauss_vector(mesh, &flow.u),
        };
        let mut res = [0.0; 2];
        let names = ["U_z", "U_r"];
        let inputs = MomentumInputs {
            phi: &flow.phi,
            u: &flow.u,
            grad_u: [&grad_u[Z], &grad_u[R]],
            grad_p: &grad_p,
            mu_face: &self.mu_face,
            mu_cell: &self.mu_cell,
            scheme: s.convection,
        };
        let m = &mut self.momentum_matrix;
        momentum::assemble(mesh, &inputs, m);
        m.relax(s.relax_u, [&flow.u[Z].internal, &flow.u[R].internal]);
        let [uz, ur] = &mut flow.u;
        let reports = self.momentum_solver.solve_vector(
            &self.mesh,
            &self.momentum_matrix,
            [&mut uz.internal, &mut ur.internal],
            &KrylovControls::default(),
        );
        for (c, rep) in [Z, R].into_iter().zip(reports) {
            // The solver's initial residual is the equation's normalised residual (OpenFOAM's).
            res[c] = rep.initial_residual;
            if !rep.final_residual.is_finite() {
                return Err(SolverError::Diverged {
                    iteration,
                    equation: names[c],
                    residual: rep.final_residual,
                });
            }
            flow.u[c].update_boundary(mesh);
            check(iteration, names[c], res[c], &s)?;
        }
        // Rhie-Chow fluxes from the predicted velocity.
        let g = &mesh.mesh;
        let a_p = &self.momentum_matrix.diag[Z];
        let rau: Vec<f64> = (0..g.n_cells())
            .map(|i| g.cell_volume[i] / a_p[i])
            .collect();
        let rau_c: Vec<f64> = match s.coupling {
            PressureCoupling::Simple => rau.clone(),
            PressureCoupling::Simplec => {
                // SIMPLEC's d^c = V / (a_P - sum |a_nb|) (Van Doormaal & Raithby 1984). After
                // relaxation a_P - sum |a_nb| >= a_P (1 - alpha_u) > 0 in a diagonally dominant
                // row; the clamp is only a guard (d^c at most 1000 d) for rows where it is not.
                let off = self.momentum_matrix.sum_abs_off_diagonal(mesh);
                (0..g.n_cells())
                    .map(|i| g.cell_volume[i] / (a_p[i] - off[i]).max(1e-3 * a_p[i]))
                    .collect()
            }
        };
        let previous = self
            .previous
            .as_ref()
            .map(|(a, b)| (a.as_slice(), b.as_slice()));
        let mut phi = pressure::rhie_chow_flux(
            mesh,
            &RhieChowInputs {
                rho,
                u: &flow.u,
                p: &flow.p,
                grad_p: &grad_p,
                rau: &rau,
                relax_u: s.relax_u,
                previous,
                pressure_driven: &self.pressure_driven,
            },
        );
        let imbalance: f64 = pressure::net_outflow(mesh, &phi)
            .iter()
            .map(|v| v.abs())
            .sum();
        let continuity = imbalance / self.inlet_flux;
        check(iteration, "p", continuity, &s)?;
        // Pressure correction.
        let gamma = pressure::correction_diffusivity(mesh, rho, &rau_c);
        let p_corr = self.solve_correction(&flow.p, &gamma, &mut phi, "p", false)?;
        let (mesh, g) = (&self.mesh, &self.mesh.mesh);
        let grad_pc = green_gauss(mesh, &p_corr);
        for c in [Z, R] {
            for i in 0..g.n_cells() {
                flow.u[c].internal[i] -= rau_c[i] * grad_pc[i][c];
            }
            flow.u[c].update_boundary(mesh);
        }
        let alpha_p = s.effective_relax_p();
        for i in 0..g.n_cells() {
            flow.p.internal[i] += alpha_p * p_corr.internal[i];
        }
        flow.p.update_boundary(mesh);
        flow.phi = phi;
        let interp = pressure::interpolated_flux(mesh, rho, &flow.u);
        self.previous = Some((flow.phi.clone(), interp));
        // The corrected velocity's gradients: for k-epsilon now and the next momentum predictor.
        let grad_u = green_gauss_vector(mesh, &flow.u);
        let mut turbulence_residuals = [0.0; 2];
        if let Some(ke) = self.turbulence.as_mut() {
            turbulence_residuals = ke.correct(
                mesh,
                &self.fluid,
                &flow.u,
                &grad_u,
                &flow.phi,
                s.turbulence_convection,
                s.relax_turbulence_at(iteration),
                iteration,
            )?;
            let (cell, face) = ke.effective_viscosity(mesh, &self.fluid);
            self.mu_cell = cell;
            self.mu_face = face;
            check(iteration, "k", turbulence_residuals[0], &s)?;
            check(iteration, "epsilon", turbulence_residuals[1], &s)?;
        }
        if !(flow.u[Z].is_finite() && flow.u[R].is_finite() && flow.p.is_finite()) {
            return Err(SolverError::Diverged {
                iteration,
                equation: "p",
                residual: f64::NAN,
            });
        }
        self.grad_u = Some(grad_u);
        Ok(Residuals {
            iteration,
            u_z: res[Z],
            u_r: res[R],
            continuity,
            k: turbulence_residuals[0],
            epsilon: turbulence_residuals[1],
        })
    }

    /// Iterates from `flow` until converged or `max_iterations`; `observe` sees every residual set.
    pub fn solve(
        &mut self,
        mut flow: Flow,
        mut observe: impl FnMut(&Residuals),
    ) -> Result<Solution, SolverError> {
        let mut history = Vec::new();
        let mut convergence = Convergence::NotConverged;
        let s = self.settings;
        let mut monitor = IntegralMonitor::new(10, s.settle_window, s.integral_tolerance);
        let mut samples = Vec::new();
        let start = std::time::Instant::now();
        let rho = self.fluid.density_kg_m3;
        self.previous = None;
        self.grad_u = None;
        for it in 1..=s.max_iterations {
            let r = self.iterate(&mut flow, it)?;
            observe(&r);
            history.push(r);
            // The plane pressures need k (2/3 rho k is inside p): copied into flow's own buffer.
            if let Some(ke) = &self.turbulence {
                flow.sync_k(&ke.k);
            }
            let seconds = start.elapsed().as_secs_f64();
            let sample = Sample::of(&self.mesh, &flow, rho, &self.mu_face, it, seconds);
            samples.push(sample);
            if r.max() < s.tolerance {
                convergence = Convergence::Residuals;
                break;
            }
            if monitor.due(it) {
                monitor.push(it, [sample.dp_total_pa, sample.force_z_n]);
                let others = r.u_z.max(r.u_r).max(r.k).max(r.epsilon);
                if others < s.plateau_tolerance && monitor.settled() {
                    convergence = Convergence::Integrals;
                    break;
                }
            }
        }
        let converged = convergence != Convergence::NotConverged;
        flow.k = self.turbulence.as_ref().map(|ke| ke.k.clone());
        let integral_variation = monitor.variation();
        if let Some(r) = self.reference_cell {
            let p_ref = flow.p.internal[r];
            flow.p.internal.iter_mut().for_each(|p| *p -= p_ref);
            flow.p.update_boundary(&self.mesh);
        }
        Ok(Solution {
            flow,
            history,
            samples,
            converged,
            convergence,
            integral_variation,
        })
    }
}

fn check(
    iteration: usize,
    equation: &'static str,
    residual: f64,
    s: &SolverSettings,
) -> Result<(), SolverError> {
    if residual.is_finite() && residual <= s.divergence_limit {
        Ok(())
    } else {
        Err(SolverError::Diverged {
            iteration,
            equation,
            residual,
        })
    }
}
