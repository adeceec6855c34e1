//! The SIMPLE(C) solver of one case and its named steps (Patankar & Spalding 1972; Van Doormaal &
//! Raithby 1984).
//!
//! One iteration is the momentum predictor with the current pressure
//! ([`SimpleSolver::momentum_predictor`]), the pressure corrector with Rhie-Chow fluxes
//! ([`SimpleSolver::pressure_corrector`]) and the turbulence update
//! ([`SimpleSolver::correct_turbulence`]); the solver's pressure-velocity algorithm
//! ([`crate::coupling`]) runs them as one outer iteration, which every loop calls with
//! relaxation, a pseudo time step or a time step. A residual or a field that turns non-finite or
//! exceeds the limit stops the iteration with [`SolverError::Diverged`], naming the iteration and
//! the equation.

use crate::boundary::{Backflow, BoundarySet, Condition, PatchCondition};
use crate::coupling::{OuterStep, PressureVelocity, Simplec};
use crate::error::SolverError;
use crate::field::Field;
use crate::flow::{Flow, Residuals};
use crate::fvmesh::FvMesh;
use crate::gradient::{green_gauss, green_gauss_vector};
use crate::linear::{BiCgStab, CorrectionSolver, KrylovControls};
use crate::matrix::FvMatrix;
use crate::momentum::MomentumInputs;
use crate::pressure;
use crate::settings::{Fluid, SolverSettings};
use crate::turbulence::{TurbulenceInputs, TurbulenceModel, TurbulenceTime};
use crate::u_eqn::{FluxInputs, Inertia, UEqn};
use geometry::{PatchKind, R, Z};
use std::sync::Arc;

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
    /// Pressure-driven boundary faces with backflow conditions: (boundary index, the outflow
    /// conditions on (u_z, u_r), the backflow's, the patch's index, whose turbulence conditions
    /// are the outflow's).
    backflow: Vec<(usize, [Condition; 2], Backflow, usize)>,
    pub(crate) mu_face: Vec<f64>,
    pub(crate) mu_cell: Vec<f64>,
    momentum_solver: BiCgStab,
    pub(crate) pressure_solver: CorrectionSolver,
    /// The momentum predictor of the last iteration.
    pub u_eqn: UEqn,
    pub(crate) correction_matrix: FvMatrix,
    inlet_flux: f64,
    pub(crate) previous: Option<(Vec<f64>, Vec<f64>)>,
    /// Cell gradients of the velocity the last iteration left (the turbulence model reads them, and the next
    /// iteration's momentum equations): reset with `previous` when a solve starts.
    pub(crate) grad_u: Option<[Vec<[f64; 2]>; 2]>,
    /// The pressure gradient the momentum predictor used, for the corrector's Rhie-Chow flux.
    grad_p: Option<Vec<[f64; 2]>>,
    /// The turbulence model, when the flow is turbulent.
    pub turbulence: Option<Box<dyn TurbulenceModel>>,
    /// The pressure-velocity algorithm every outer iteration runs ([`Simplec`] unless replaced).
    pub algorithm: Arc<dyn PressureVelocity>,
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
        let ni = mesh.n_internal();
        let mut backflow = Vec::new();
        for (p, (patch, cond)) in mesh
            .mesh
            .patches
            .iter()
            .zip(&boundaries.patches)
            .enumerate()
        {
            if let (Some(back), true) = (cond.backflow(), cond.pressure().is_fixed()) {
                for f in patch.faces() {
                    let outflow_u = cond.velocity(mesh.mesh.face_centre[f]);
                    backflow.push((f - ni, outflow_u, back.clone(), p));
                }
            }
        }
        let mu = fluid.viscosity_pa_s;
        let n_faces = mesh.mesh.n_faces();
        let n_cells = mesh.n_cells();
        let momentum_solver = BiCgStab::new(&mesh);
        let pressure_solver = CorrectionSolver::new(&mesh, &settings);
        let u_eqn = UEqn::new(&mesh);
        let correction_matrix = FvMatrix::zeros(&mesh);
        let mut solver = SimpleSolver {
            fluid,
            settings,
            boundaries,
            reference_cell,
            pressure_driven,
            backflow,
            mu_face: vec![mu; n_faces],
            mu_cell: vec![mu; n_cells],
            momentum_solver,
            pressure_solver,
            u_eqn,
            correction_matrix,
            inlet_flux: 0.0,
            previous: None,
            grad_u: None,
            grad_p: None,
            turbulence: None,
            algorithm: Arc::new(Simplec),
            mesh,
        };
        let flow = solver.initial_flow(0.0);
        solver.inlet_flux = solver.inlet_mass_flux(&flow);
        Ok(solver)
    }

    /// Replaces the patch conditions by `patches` (one per mesh patch, each of the same kind as
    /// before: a moving wall or a plug at its speed of a new time level) and sets the velocity
    /// conditions, boundary values and fixed boundary fluxes of `flow` from them. The turbulence
    /// conditions stay as they were built (a periodic drive keeps its inlet turbulence).
    pub fn set_patches(
        &mut self,
        flow: &mut Flow,
        patches: Vec<Box<dyn PatchCondition>>,
    ) -> Result<(), SolverError> {
        let boundaries = BoundarySet::new(&self.mesh, patches)?;
        let mesh = &self.mesh;
        let driven = boundaries.face_conditions(mesh, |c, _| c.pressure());
        if driven
            .iter()
            .zip(&self.pressure_driven)
            .any(|(c, &was)| c.is_fixed() != was)
        {
            return Err(SolverError::Setup(
                "new patch conditions change which faces are pressure-driven".to_string(),
            ));
        }
        let ni = mesh.n_internal();
        for (b, outflow_u, _, _) in self.backflow.iter_mut() {
            *outflow_u = boundaries
                .of_face(mesh, ni + *b)
                .velocity(mesh.mesh.face_centre[ni + *b]);
        }
        for c in [Z, R] {
            flow.u[c].conditions = boundaries.face_conditions(mesh, |p, x| p.velocity(x)[c]);
            flow.u[c].update_boundary(mesh);
        }
        let rho = self.fluid.density_kg_m3;
        let s = &mesh.mesh.face_area_vector;
        for (b, driven) in self.pressure_driven.iter().enumerate() {
            if !driven {
                let f = ni + b;
                flow.phi[f] =
                    rho * (flow.u[Z].boundary[b] * s[f][Z] + flow.u[R].boundary[b] * s[f][R]);
            }
        }
        self.boundaries = boundaries;
        Ok(())
    }

    /// Sets the mass flux (kg/s per radian) the continuity residual is normalised by: a drive
    /// whose inlet flux passes through zero normalises by its amplitude.
    pub fn set_continuity_scale(&mut self, mass_flux_kg_s_rad: f64) {
        self.inlet_flux = mass_flux_kg_s_rad.abs().max(1e-300);
    }

    /// Switches on the turbulence model `model` (its registry entry), starting from uniform
    /// initial fields (the model's units).
    pub fn enable_turbulence(&mut self, model: &crate::turbulence::ModelEntry, initial: &[f64]) {
        let m = (model.build)(&self.mesh, &self.boundaries, &self.fluid, initial);
        let (cell, face) = m.effective_viscosity(&self.mesh, &self.fluid);
        self.mu_cell = cell;
        self.mu_face = face;
        self.turbulence = Some(m);
    }

    /// Restarts the turbulence model from the velocity of `flow` (see
    /// [`TurbulenceModel::start_from_velocity`]).
    pub fn start_turbulence_from(&mut self, flow: &Flow, intensity: f64, length_scale_m: f64) {
        if let Some(ke) = self.turbulence.as_mut() {
            ke.start_from_velocity(&self.mesh, &self.fluid, &flow.u, intensity, length_scale_m);
            let (cell, face) = ke.effective_viscosity(&self.mesh, &self.fluid);
            self.mu_cell = cell;
            self.mu_face = face;
        }
    }

    /// A starting state carried from `neighbour`, a solved state on the same mesh at a bulk
    /// speed `1 / ratio` times this solver's, with its turbulence state if any: velocity and
    /// flux scaled by the ratio, pressure by its square (the dynamic pressure that dominates a
    /// port's losses), the turbulence fields by their dimensions; the boundary values are this
    /// solver's own.
    pub fn warm_start(
        &mut self,
        neighbour: &Flow,
        turbulence: Option<&crate::turbulence::TurbulenceState>,
        ratio: f64,
    ) -> Flow {
        let mut flow = self.initial_flow(0.0);
        for c in [Z, R] {
            for (v, n) in flow.u[c].internal.iter_mut().zip(&neighbour.u[c].internal) {
                *v = ratio * n;
            }
            flow.u[c].update_boundary(&self.mesh);
        }
        for (v, n) in flow.p.internal.iter_mut().zip(&neighbour.p.internal) {
            *v = ratio * ratio * n;
        }
        flow.p.update_boundary(&self.mesh);
        flow.phi = neighbour.phi.iter().map(|f| ratio * f).collect();
        if let (Some(model), Some(state)) = (self.turbulence.as_mut(), turbulence) {
            model.restore(&state.scaled(model.velocity_exponents(), ratio));
            let (cell, face) = model.effective_viscosity(&self.mesh, &self.fluid);
            self.mu_cell = cell;
            self.mu_face = face;
        }
        flow
    }

    /// A starting state from `neighbour`, solved on `old_mesh` (another mesh of the same
    /// outline: a sweep meshed for each velocity's y+) at a bulk speed `1 / ratio` times this
    /// one's: every cell takes the nearest old cell's velocity (times `ratio`), pressure (times
    /// `ratio^2`) and turbulence ([`TurbulenceState::mapped`]); the face fluxes of that velocity
    /// are then projected onto continuity (the potential start's Laplacian, to 1e-10), so the
    /// first iteration convects with a mass-conserving flux.
    ///
    /// [`TurbulenceState::mapped`]: crate::turbulence::TurbulenceState::mapped
    pub fn mapped_start(
        &mut self,
        old_mesh: &FvMesh,
        neighbour: &Flow,
        turbulence: Option<&crate::turbulence::TurbulenceState>,
        ratio: f64,
    ) -> Result<Flow, SolverError> {
        let source = old_mesh.nearest_cells(&self.mesh.mesh.cell_centre);
        let mut flow = self.initial_flow(0.0);
        for c in [Z, R] {
            for (v, &i) in flow.u[c].internal.iter_mut().zip(&source) {
                *v = ratio * neighbour.u[c].internal[i];
            }
            flow.u[c].update_boundary(&self.mesh);
        }
        for (v, &i) in flow.p.internal.iter_mut().zip(&source) {
            *v = ratio * ratio * neighbour.p.internal[i];
        }
        flow.p.update_boundary(&self.mesh);
        let rho = self.fluid.density_kg_m3;
        let (mesh, g) = (&self.mesh, &self.mesh.mesh);
        let ni = mesh.n_internal();
        let mut phi = flow.phi.clone();
        for (f, o, n) in mesh.internal_faces() {
            let w = mesh.weight[f];
            let s = g.face_area_vector[f];
            phi[f] = rho
                * [Z, R]
                    .iter()
                    .map(|&c| {
                        (w * flow.u[c].internal[o] + (1.0 - w) * flow.u[c].internal[n]) * s[c]
                    })
                    .sum::<f64>();
        }
        for f in ni..g.n_faces() {
            if self.pressure_driven[f - ni] {
                let s = g.face_area_vector[f];
                phi[f] =
                    rho * (flow.u[Z].boundary[f - ni] * s[Z] + flow.u[R].boundary[f - ni] * s[R]);
            }
        }
        let gamma = vec![rho; g.n_faces()];
        self.solve_correction(&flow.p, &gamma, &mut phi, "mapped start", true)?;
        flow.phi = phi;
        self.previous = None;
        self.grad_u = None;
        if let (Some(model), Some(state)) = (self.turbulence.as_mut(), turbulence) {
            let target = model.state();
            let exponents = model.velocity_exponents();
            model.restore(&state.mapped(&source, &self.mesh, exponents, ratio, &target));
            let (cell, face) = model.effective_viscosity(&self.mesh, &self.fluid);
            self.mu_cell = cell;
            self.mu_face = face;
        }
        Ok(flow)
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

    /// One outer iteration of `flow` by the solver's pressure-velocity algorithm
    /// ([`crate::coupling`]): the one step every loop advances the flow by. Each iteration
    /// reads the Rhie-Chow history and velocity gradients the previous one left, which a solve
    /// and [`SimpleSolver::potential_flow`] reset: a caller that replaces `flow` between
    /// iterations must start through one of them.
    pub fn outer_iteration(
        &mut self,
        flow: &mut Flow,
        step: &OuterStep,
    ) -> Result<Residuals, SolverError> {
        let algorithm = Arc::clone(&self.algorithm);
        algorithm.outer_iteration(self, flow, step)
    }

    /// One SIMPLEC iteration with the settings' relaxation (the fast path of the steady loop).
    pub fn relaxed_iteration(
        &mut self,
        flow: &mut Flow,
        iteration: usize,
    ) -> Result<Residuals, SolverError> {
        let inertia = Inertia::Relaxed {
            alpha: self.settings.relax_u,
        };
        let step = OuterStep {
            iteration,
            inertia,
            relax_turbulence: self.settings.relax_turbulence_at(iteration),
            turbulence: true,
        };
        self.outer_iteration(flow, &step)
    }

    /// The momentum predictor (OpenFOAM's `UEqn.H`): assemble with the current pressure and the
    /// iteration's inertia, solve for the predicted velocity; returns the residuals of (u_z, u_r).
    pub fn momentum_predictor(
        &mut self,
        flow: &mut Flow,
        iteration: usize,
        inertia: Inertia,
    ) -> Result<[f64; 2], SolverError> {
        self.apply_backflow(flow);
        let mesh = &self.mesh;
        let grad_p = green_gauss(mesh, &flow.p);
        let grad_u = match self.grad_u.take() {
            Some(g) => g,
            None => green_gauss_vector(mesh, &flow.u),
        };
        let inputs = MomentumInputs {
            phi: &flow.phi,
            u: &flow.u,
            grad_u: [&grad_u[Z], &grad_u[R]],
            grad_p: &grad_p,
            mu_face: &self.mu_face,
            mu_cell: &self.mu_cell,
            scheme: self.settings.convection,
        };
        self.u_eqn
            .assemble(mesh, &inputs, inertia, self.fluid.density_kg_m3);
        let [uz, ur] = &mut flow.u;
        let reports = self.momentum_solver.solve_vector(
            mesh,
            &self.u_eqn.matrix,
            [&mut uz.internal, &mut ur.internal],
            &KrylovControls::default(),
        );
        let names = ["U_z", "U_r"];
        let mut res = [0.0; 2];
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
            check(iteration, names[c], res[c], &self.settings)?;
        }
        self.grad_p = Some(grad_p);
        Ok(res)
    }

    /// Sets each pressure-driven face with backflow conditions to them while its flux enters the
    /// domain, and back to the outflow conditions while it leaves.
    fn apply_backflow(&mut self, flow: &mut Flow) {
        if self.backflow.is_empty() {
            return;
        }
        let ni = self.mesh.n_internal();
        for (b, outflow_u, back, patch) in &self.backflow {
            let b = *b;
            let inflow = flow.phi[ni + b] < 0.0;
            let u = if inflow { back.velocity } else { *outflow_u };
            for c in [Z, R] {
                flow.u[c].conditions[b] = u[c];
            }
            if let Some(model) = self.turbulence.as_mut() {
                let patch = &self.boundaries.patches[*patch];
                for (i, field) in model.fields_mut().into_iter().enumerate() {
                    field.conditions[b] = match back.turbulence.get(i) {
                        Some(&condition) if inflow => condition,
                        _ => patch.turbulence(i),
                    };
                }
            }
        }
        for c in [Z, R] {
            flow.u[c].update_boundary(&self.mesh);
        }
        if let Some(model) = self.turbulence.as_mut() {
            for field in model.fields_mut() {
                field.update_boundary(&self.mesh);
            }
        }
    }

    /// The pressure corrector (OpenFOAM's `pEqn.H`): Rhie-Chow fluxes of the predicted velocity,
    /// the correction `p'` from their imbalance, then flux, velocity and pressure corrected;
    /// returns the continuity residual of the predicted fluxes.
    pub fn pressure_corrector(
        &mut self,
        flow: &mut Flow,
        iteration: usize,
    ) -> Result<f64, SolverError> {
        let mesh = &self.mesh;
        let rho = self.fluid.density_kg_m3;
        let grad_p = match self.grad_p.take() {
            Some(g) => g,
            None => green_gauss(mesh, &flow.p),
        };
        let previous = self
            .previous
            .as_ref()
            .map(|(a, b)| (a.as_slice(), b.as_slice()));
        let mut phi = self.u_eqn.flux(
            mesh,
            &FluxInputs {
                rho,
                u: &flow.u,
                p: &flow.p,
                grad_p: &grad_p,
                previous,
                pressure_driven: &self.pressure_driven,
            },
        );
        let imbalance: f64 = pressure::net_outflow(mesh, &phi)
            .iter()
            .map(|v| v.abs())
            .sum();
        let continuity = imbalance / self.inlet_flux;
        check(iteration, "p", continuity, &self.settings)?;
        let rau_c = self.u_eqn.r_at(mesh, self.settings.coupling);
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
        let alpha_p = self.settings.effective_relax_p();
        for i in 0..g.n_cells() {
            flow.p.internal[i] += alpha_p * p_corr.internal[i];
        }
        flow.p.update_boundary(mesh);
        flow.phi = phi;
        let interp = pressure::interpolated_flux(mesh, rho, &flow.u);
        self.previous = Some((flow.phi.clone(), interp));
        Ok(continuity)
    }

    /// Corrects the turbulence model for the corrected velocity (relaxed by `relax`) and updates the
    /// effective viscosity; returns the residuals of its two equations, zero in laminar flow. The
    /// velocity gradients it computes serve the next momentum predictor too.
    pub fn correct_turbulence(
        &mut self,
        flow: &mut Flow,
        iteration: usize,
        relax: f64,
        time: Option<TurbulenceTime>,
    ) -> Result<Vec<f64>, SolverError> {
        let mesh = &self.mesh;
        let grad_u = green_gauss_vector(mesh, &flow.u);
        let mut residuals = Vec::new();
        if let Some(model) = self.turbulence.as_mut() {
            residuals = model.correct(&TurbulenceInputs {
                mesh,
                fluid: &self.fluid,
                u: &flow.u,
                grad_u: &grad_u,
                phi: &flow.phi,
                scheme: self.settings.turbulence_convection,
                relax,
                time,
                iteration,
            })?;
            let (cell, face) = model.effective_viscosity(mesh, &self.fluid);
            self.mu_cell = cell;
            self.mu_face = face;
            for (&name, &r) in model.equations().iter().zip(&residuals) {
                check(iteration, name, r, &self.settings)?;
            }
            flow.sync_k(model.k());
        }
        self.grad_u = Some(grad_u);
        Ok(residuals)
    }
}

/// A non-finite velocity or pressure is a divergence.
pub(crate) fn finite(flow: &Flow, iteration: usize) -> Result<(), SolverError> {
    if flow.u[Z].is_finite() && flow.u[R].is_finite() && flow.p.is_finite() {
        Ok(())
    } else {
        Err(SolverError::Diverged {
            iteration,
            equation: "p",
            residual: f64::NAN,
        })
    }
}

pub(crate) fn check(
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
