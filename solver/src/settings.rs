//! Fluid properties, discretisation schemes and SIMPLE controls, with their defaults.

use serde::Deserialize;

/// A Newtonian, incompressible fluid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fluid {
    /// Density, kg/m^3.
    pub density_kg_m3: f64,
    /// Dynamic viscosity, Pa s.
    pub viscosity_pa_s: f64,
}

impl Fluid {
    /// Kinematic viscosity, m^2/s.
    pub fn nu(&self) -> f64 {
        self.viscosity_pa_s / self.density_kg_m3
    }
}

/// Face interpolation of convected quantities, applied by deferred correction on first-order upwind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConvectionScheme {
    /// First-order upwind (bounded, diffusive).
    Upwind,
    /// Second-order linear upwind: `phi_f = phi_U + grad(phi)_U . (x_f - x_U)`.
    LinearUpwind,
    /// Linear upwind with the Barth-Jespersen cell limiter on the gradient (OpenFOAM's
    /// `linearUpwind` with `cellLimited Gauss linear 1`): no new extrema, second order where smooth.
    LimitedLinearUpwind,
    /// TVD van Leer on unstructured meshes (Darwish & Moukalled 2003), in OpenFOAM's limited-scheme
    /// form: `phi_f = phi_U + Psi(r) (phi_lin - phi_U)` with `phi_lin` the linear interpolation
    /// (so `Psi = 1` is central differencing on graded meshes too), `r = 2 grad(phi)_U . d /
    /// (phi_D - phi_U) - 1`, `Psi = (r + |r|) / (1 + |r|)`: bounded, second order where smooth,
    /// and smooth enough in r not to stall SIMPLE the way a cell limiter can. The velocity takes
    /// one limiter per face from the vector's change (OpenFOAM's `vanLeerV`), not one per component.
    VanLeer,
    /// Second-order central differencing (unbounded at high cell Peclet number).
    Central,
}

impl ConvectionScheme {
    /// True when the scheme reads the cell gradient of the convected quantity.
    pub fn reads_gradient(self) -> bool {
        matches!(
            self,
            ConvectionScheme::LinearUpwind
                | ConvectionScheme::LimitedLinearUpwind
                | ConvectionScheme::VanLeer
        )
    }
}

/// Pressure-velocity coupling variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum PressureCoupling {
    /// SIMPLE (Patankar): `D = V / a_P`, pressure under-relaxed.
    Simple,
    /// SIMPLEC (Van Doormaal & Raithby): `D = V / (a_P - sum |a_N|)`, pressure relaxation 1.
    Simplec,
}

/// How the steady loop starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SteadyStart {
    /// Pseudo-transient continuation from the local Courant number of `relax_u`, growing as
    /// the residuals fall (switched evolution relaxation); the time loop when it gives no answer.
    PseudoTransient,
    /// SIMPLEC at the fixed relaxation `relax_u` (Anderson-accelerated with `anderson_depth`),
    /// then pseudo-transient continuation, then the time loop.
    Relaxed,
}

/// The linear solver of the pressure correction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PressureSolverKind {
    /// Direct below [`crate::linear::MULTIGRID_MIN_CELLS`] cells, multigrid from there on.
    Auto,
    /// Sparse Cholesky, exact (every cell balances to round-off).
    Direct,
    /// Multigrid-preconditioned CG to `pressure_tolerance`.
    Multigrid,
}

/// Controls of the outer SIMPLE loop; serde defaults make every key optional in a case file.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolverSettings {
    /// Largest number of outer iterations.
    pub max_iterations: usize,
    /// Converged when every normalised residual is below this.
    pub tolerance: f64,
    /// Momentum under-relaxation factor in (0, 1].
    pub relax_u: f64,
    /// Pressure under-relaxation factor in (0, 1] (SIMPLE; SIMPLEC uses 1).
    pub relax_p: f64,
    /// Turbulence (k, epsilon) under-relaxation factor in (0, 1], reached after the ramp.
    pub relax_turbulence: f64,
    /// Turbulence under-relaxation of the first iteration, raised linearly to `relax_turbulence`
    /// over `relax_ramp_iterations`: the first outer iterations, far from the answer, need the
    /// damping; later ones converge faster without it.
    pub relax_turbulence_start: f64,
    /// Iterations over which the turbulence relaxation ramps up (0: no ramp).
    pub relax_ramp_iterations: usize,
    /// Pressure-velocity coupling.
    pub coupling: PressureCoupling,
    /// Linear solver of the pressure correction.
    pub pressure_solver: PressureSolverKind,
    /// Relative residual `|r| / |r_0|` the multigrid pressure-correction solve reaches, in (0, 1).
    pub pressure_tolerance: f64,
    /// Convection scheme for velocity.
    pub convection: ConvectionScheme,
    /// Convection scheme for k and epsilon.
    pub turbulence_convection: ConvectionScheme,
    /// A residual above this (or non-finite) stops the solve as diverged.
    pub divergence_limit: f64,
    /// Momentum and turbulence residuals below which a continuity plateau may end the solve, if the
    /// integrals have settled (4 orders below the cold start).
    pub plateau_tolerance: f64,
    /// Relative variation of dp_total and port force over `settle_window` iterations that counts
    /// as settled.
    pub integral_tolerance: f64,
    /// Iterations over which the integrals must have settled.
    pub settle_window: usize,
    /// Differences the Anderson acceleration of SIMPLEC's outer iteration keeps (0: none); only
    /// with the relaxed start.
    pub anderson_depth: usize,
    /// The steady loop's first algorithm; `None` takes the turbulence model's
    /// ([`crate::turbulence::TurbulenceModel::steady_start`]; laminar flow: pseudo-transient).
    pub steady_start: Option<SteadyStart>,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            max_iterations: 2000,
            tolerance: 1e-6,
            // 0.7 -> 0.8 (SIMPLEC): all 14 seed points converge, the answer moves < 1e-5, the
            // inlet pressure settles after 109-128 instead of 132-148 iterations (sudden) and
            // instructions to the answer fall 10 % (callgrind); simpleFoam with the same factor
            // settles as before (194 against 191 iterations).
            relax_u: 0.8,
            // Read only with coupling = SIMPLE (SIMPLEC corrects p unrelaxed, see
            // `effective_relax_p`): the customary SIMPLE pairing of OpenFOAM cases (p 0.3 with
            // U 0.7).
            relax_p: 0.3,
            // Measured on both seed ports at all seven velocities (one core): 0.7 throughout
            // took 440-460 (sudden) and 640-960 (conical) iterations; 0.5 ramped to 0.9 over 100
            // iterations 300-320 and 550-800, over 50 iterations 274-297 and 490-520 (inlet
            // pressure within 0.5 % of its final value after 131-148 and 80-98). 0.9 from the
            // first iteration diverged at 4 of 14.
            relax_turbulence: 0.9,
            relax_turbulence_start: 0.5,
            relax_ramp_iterations: 50,
            coupling: PressureCoupling::Simplec,
            pressure_solver: PressureSolverKind::Auto,
            // OpenFOAM's usual relTol for p. On the sudden port at 35k cells (before the epsilon
            // start length changed), 0.1 and 0.01 both converged in the same outer iterations as
            // the exact solve (886, 885, 885) to the same dp_total (within 1e-6) and cell mass
            // balance 4e-10.
            pressure_tolerance: 0.1,
            convection: ConvectionScheme::VanLeer,
            turbulence_convection: ConvectionScheme::Upwind,
            // Normalised residuals start at O(1-10) (the first continuity residual) and fall from
            // there in a converging solve; 1e8 is far above any of them and far below overflow.
            divergence_limit: 1e8,
            plateau_tolerance: 1e-4,
            integral_tolerance: 1e-3,
            settle_window: 300,
            anderson_depth: 0,
            steady_start: None,
        }
    }
}

impl SolverSettings {
    /// The turbulence relaxation of outer iteration `it` (from 1), along the ramp.
    pub fn relax_turbulence_at(&self, it: usize) -> f64 {
        if it >= self.relax_ramp_iterations {
            return self.relax_turbulence;
        }
        let t = it as f64 / self.relax_ramp_iterations as f64;
        self.relax_turbulence_start + (self.relax_turbulence - self.relax_turbulence_start) * t
    }

    /// The pressure relaxation actually applied: 1 for SIMPLEC.
    pub fn effective_relax_p(&self) -> f64 {
        match self.coupling {
            PressureCoupling::Simple => self.relax_p,
            PressureCoupling::Simplec => 1.0,
        }
    }
}
