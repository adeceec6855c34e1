//! Turbulence closures behind one trait. Laminar flow is the trivial closure (no model:
//! `mu_eff = mu`); a RANS model is a [`TurbulenceModel`]: its transported fields (as many as it
//! has), their equations and residuals, its eddy viscosity, its wall treatment and the values of
//! an incoming stream. What the models share (the fields, mu_t, the wall faces and values, the
//! solver; S^2 with the hoop term; the wall slip velocity) is in [`EddyViscosity`] and the
//! `equation` helpers, so a model is one file of its own equations and constants plus a line in
//! [`MODELS`], selected by its name.

pub mod eddy_viscosity;
mod equation;
pub mod k_epsilon;
pub mod k_omega_sst;
pub mod two_layer;
pub mod wall_functions;

pub use eddy_viscosity::EddyViscosity;
pub use k_epsilon::{KEpsilon, KEpsilonConstants};
pub use k_omega_sst::{KOmegaSst, SstConstants};
pub use wall_functions::{WallFace, WallFunction, WallValues};

use crate::boundary::BoundarySet;
use crate::error::SolverError;
use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::settings::{ConvectionScheme, Fluid, SteadyStart};
use crate::terms::ddt::TimeScheme;

/// What a model's correction reads of the flow.
#[derive(Debug, Clone, Copy)]
pub struct TurbulenceInputs<'a> {
    /// The mesh.
    pub mesh: &'a FvMesh,
    /// Fluid properties.
    pub fluid: &'a Fluid,
    /// Corrected velocity (u_z, u_r), m/s.
    pub u: &'a [Field; 2],
    /// Its cell gradients per component, 1/s.
    pub grad_u: &'a [Vec<[f64; 2]>; 2],
    /// Face mass fluxes, kg/s per radian.
    pub phi: &'a [f64],
    /// Convection scheme of the transported fields.
    pub scheme: ConvectionScheme,
    /// Under-relaxation of the transported fields.
    pub relax: f64,
    /// The time derivative of a time-accurate step (steady: none).
    pub time: Option<TurbulenceTime<'a>>,
    /// Outer iteration, for error messages.
    pub iteration: usize,
}

/// The time derivative of a time-accurate step: `rho V / dt` per cell and the old levels
/// (n, n-1) of each transported field.
#[derive(Debug, Clone, Copy)]
pub struct TurbulenceTime<'a> {
    /// `rho V / dt` per cell, kg/s per radian.
    pub rate: &'a [f64],
    /// Backward-difference formula.
    pub scheme: TimeScheme,
    /// Per transported field (in equation order), its cell values at levels n and n-1.
    pub old: &'a [[&'a [f64]; 2]],
}

/// A model's solved state (what a solve that goes back to an earlier iteration restores).
#[derive(Debug, Clone)]
pub struct TurbulenceState {
    pub(crate) fields: Vec<Field>,
    pub(crate) mu_t: Vec<f64>,
    pub(crate) wall_values: Vec<WallValues>,
}

impl TurbulenceState {
    /// This state carried to a bulk speed `ratio` times its own: the fields by `exponents`
    /// (see [`TurbulenceModel::velocity_exponents`]), `mu_t ~ k^2 / epsilon ~ k / omega` and
    /// `y*` by the ratio, the wall production by its cube; the wall viscosity, which the first
    /// correction recomputes, stays. The wall value a model fixes in the wall cells belongs to
    /// its last field.
    pub fn scaled(&self, exponents: &[i32], ratio: f64) -> TurbulenceState {
        let scale = |f: &Field, e: i32| {
            let s = ratio.powi(e);
            Field {
                internal: f.internal.iter().map(|v| v * s).collect(),
                boundary: f.boundary.iter().map(|v| v * s).collect(),
                conditions: f.conditions.clone(),
            }
        };
        let fixed = exponents.last().copied().unwrap_or(0);
        TurbulenceState {
            fields: self
                .fields
                .iter()
                .zip(exponents)
                .map(|(f, &e)| scale(f, e))
                .collect(),
            mu_t: self.mu_t.iter().map(|v| v * ratio).collect(),
            wall_values: self
                .wall_values
                .iter()
                .map(|w| WallValues {
                    y_star: w.y_star * ratio,
                    mu_wall: w.mu_wall,
                    production: w.production * ratio.powi(3),
                    fixed: w.fixed * ratio.powi(fixed),
                })
                .collect(),
        }
    }

    /// This state carried onto another mesh of the same outline and to a bulk speed `ratio`
    /// times its own: new cell `i` takes the (scaled, as [`TurbulenceState::scaled`]) values of
    /// old cell `source[i]`; `target` is the new mesh's model state, whose field conditions and
    /// wall values (its own faces, recomputed by the first correction) are kept.
    pub fn mapped(
        &self,
        source: &[usize],
        mesh: &FvMesh,
        exponents: &[i32],
        ratio: f64,
        target: &TurbulenceState,
    ) -> TurbulenceState {
        let scaled = self.scaled(exponents, ratio);
        let fields = target
            .fields
            .iter()
            .zip(&scaled.fields)
            .map(|(t, s)| {
                let mut f = t.clone();
                f.internal = source.iter().map(|&i| s.internal[i]).collect();
                f.update_boundary(mesh);
                f
            })
            .collect();
        TurbulenceState {
            fields,
            mu_t: source.iter().map(|&i| scaled.mu_t[i]).collect(),
            wall_values: target.wall_values.clone(),
        }
    }
}

/// A RANS eddy-viscosity model: its transported fields (the first of them k), their equations
/// and residuals, its eddy viscosity and wall treatment. The state every model holds lives in
/// its [`EddyViscosity`]; a model implements only what is its own.
pub trait TurbulenceModel: std::fmt::Debug + Send + Sync {
    /// The name a case file selects it by.
    fn name(&self) -> &'static str;
    /// The transported fields' names, in equation (and residual) order.
    fn equations(&self) -> &'static [&'static str];
    /// The power of the bulk speed each field scales with at a fixed geometry and Reynolds-number
    /// independent turbulence (k ~ U^2; epsilon ~ U^3, omega ~ U): how a state solved at one
    /// speed is carried to another as a starting guess.
    fn velocity_exponents(&self) -> &'static [i32];
    /// The shared state.
    fn base(&self) -> &EddyViscosity;
    /// The shared state, to write.
    fn base_mut(&mut self) -> &mut EddyViscosity;
    /// Eddy viscosity on every face (see [`EddyViscosity::face_mu_t`]), Pa s.
    fn face_mu_t(&self, mesh: &FvMesh, fluid: &Fluid) -> Vec<f64>;
    /// Starts the fields from the velocity `u` with intensity `i` and length scale `l` (m), never
    /// below the uniform start.
    fn start_from_velocity(&mut self, mesh: &FvMesh, fluid: &Fluid, u: &[Field; 2], i: f64, l: f64);
    /// Solves every equation once for the current flow; returns their normalised residuals in
    /// equation order and updates `mu_t`.
    fn correct(&mut self, inputs: &TurbulenceInputs) -> Result<Vec<f64>, SolverError>;
    /// The steady loop's first algorithm when the settings name none. Pseudo-transient
    /// continuation reached a steady state at all 14 SST points of the seed ports, where
    /// relaxed SIMPLEC answered 6 by the time loop's mean (BENCHMARKS.md section 1).
    fn steady_start(&self) -> SteadyStart {
        SteadyStart::PseudoTransient
    }

    /// The transported fields, in equation order.
    fn fields(&self) -> Vec<&Field> {
        self.base().fields.iter().collect()
    }
    /// The transported fields, for conditions set from outside (an outlet's backflow).
    fn fields_mut(&mut self) -> Vec<&mut Field> {
        self.base_mut().fields.iter_mut().collect()
    }
    /// Turbulence kinetic energy, m^2/s^2.
    fn k(&self) -> &Field {
        &self.base().fields[0]
    }
    /// Eddy viscosity per cell, Pa s.
    fn mu_t(&self) -> &[f64] {
        &self.base().mu_t
    }
    /// Effective viscosity `mu + mu_t` per cell and per face (wall faces: the wall treatment's
    /// `mu_w`), Pa s.
    fn effective_viscosity(&self, mesh: &FvMesh, fluid: &Fluid) -> (Vec<f64>, Vec<f64>) {
        self.base()
            .effective_viscosity(fluid, &self.face_mu_t(mesh, fluid))
    }
    /// The wall faces and the wall treatment's values of each, from the last correction.
    fn walls(&self) -> (&[WallFace], &[WallValues]) {
        let b = self.base();
        (&b.walls, &b.wall_values)
    }
    /// A copy of the solved state.
    fn state(&self) -> TurbulenceState {
        self.base().state()
    }
    /// Goes back to a state [`TurbulenceModel::state`] copied.
    fn restore(&mut self, state: &TurbulenceState) {
        self.base_mut().restore(state)
    }
    /// Wall faces and the first-cell y+ of each from the last correction (the wall treatment's
    /// `y*`: `C_mu^1/4 k^1/2 y / nu` for the log law, `y u_tau / nu` with Spalding's u_tau).
    fn wall_yplus(&self) -> (Vec<usize>, Vec<f64>) {
        let (walls, values) = self.walls();
        (
            walls.iter().map(|w| w.face).collect(),
            values.iter().map(|v| v.y_star).collect(),
        )
    }
}

/// A model of the registry.
#[derive(Debug, Clone, Copy)]
pub struct ModelEntry {
    /// The name a case file selects it by.
    pub name: &'static str,
    /// Its transported fields' names.
    pub equations: &'static [&'static str],
    /// The fields' values in a stream of bulk speed `u` (m/s), intensity `i` (fraction) and
    /// length scale `l` (m), in equation order.
    pub inlet: fn(u_m_s: f64, i: f64, l_m: f64) -> Vec<f64>,
    /// First-cell y+ ranges in which its wall treatment is valid, and the y+ to mesh for.
    pub wall_yplus: WallRange,
    /// Sets the model up with uniform initial fields on a mesh; walls are the patches that
    /// report a wall velocity.
    pub build: fn(&FvMesh, &BoundarySet, &Fluid, &[f64]) -> Box<dyn TurbulenceModel>,
}

/// Where a model's wall treatment holds, in first-cell y+.
#[derive(Debug, Clone, Copy)]
pub struct WallRange {
    /// The ranges of y+ it is valid in.
    pub valid: &'static [[f64; 2]],
    /// The y+ a mesh for it should be asked for when it is outside them.
    pub advised: f64,
    /// The y+ its walls are meshed for when the case asks for none: the resolved treatments'
    /// sublayer (a mesh graded by a fixed ratio puts their first cell in the buffer layer on most
    /// ports), the log layer for the wall functions; `None` keeps the graded mesh.
    pub mesh_default: Option<f64>,
    /// Whether a mesh study refines the wall cell with the core. A resolved treatment's wall
    /// cell is part of the discretisation; a wall function's is part of the model, whose first
    /// cell must stay in the log layer as the core is refined (Casey & Wintergerste 2000,
    /// ERCOFTAC Best Practice Guidelines, sec. 4.3), so `verify` holds its y+.
    pub wall_cell_refines: bool,
}

impl WallRange {
    /// True when `y_plus` lies in one of the valid ranges.
    pub fn contains(&self, y_plus: f64) -> bool {
        self.valid
            .iter()
            .any(|[lo, hi]| (*lo..=*hi).contains(&y_plus))
    }
}

/// Every RANS model, by name.
pub const MODELS: [ModelEntry; 3] = [
    k_epsilon::ENTRY,
    k_epsilon::ENTRY_TWO_LAYER,
    k_omega_sst::ENTRY,
];

/// The model called `name`, if any.
pub fn model(name: &str) -> Option<&'static ModelEntry> {
    MODELS.iter().find(|m| m.name == name)
}

/// The first-cell y+ the walls of model `name` are meshed for when a case asks for none.
pub fn default_first_cell_yplus(name: &str) -> Option<f64> {
    model(name).and_then(|m| m.wall_yplus.mesh_default)
}

/// Inlet turbulence from an intensity `i` (fraction) and a length scale `l` (m) at bulk speed `u`:
/// `k = 3/2 (i u)^2`, `epsilon = C_mu^(3/4) k^(3/2) / l` (m^2/s^2, m^2/s^3).
pub fn inlet_turbulence(u_m_s: f64, intensity: f64, length_scale_m: f64, c_mu: f64) -> [f64; 2] {
    let k = 1.5 * (intensity * u_m_s).powi(2);
    let eps = c_mu.powf(0.75) * k.powf(1.5) / length_scale_m;
    [k, eps]
}
