//! Boundary conditions: patch objects behind one trait, reduced to per-face [`Condition`]s.
//!
//! A [`PatchCondition`] says what a patch *is* (velocity inlet, pressure outlet, wall, axis,
//! end plug); it answers for each solved variable with a mathematical [`Condition`], whose
//! coefficients (OpenFOAM's `valueInternalCoeffs`/`valueBoundaryCoeffs` and
//! `gradientInternalCoeffs`/`gradientBoundaryCoeffs`) are all the discretisation ever sees.
//! Whether a boundary face's mass flux is fixed (by the velocity) or driven by the pressure
//! follows from the pressure condition: a fixed pressure lets the flux float. Where such a flux
//! turns inwards (a jet's backflow at an open outlet), a [`Backflow`] may replace the face's
//! conditions while it does.

mod axis;
mod inlet;
mod outlet;
mod plug;
mod wall;

pub use axis::Axis;
pub use inlet::{InletProfile, VelocityInlet};
pub use outlet::PressureOutlet;
pub use plug::EndPlug;
pub use wall::Wall;

use crate::fvmesh::FvMesh;
use crate::SolverError;

/// The mathematical condition on one boundary face for one scalar variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Condition {
    /// Dirichlet: the face value is given.
    FixedValue(f64),
    /// Homogeneous Neumann: the face value equals the owner cell value.
    ZeroGradient,
}

impl Condition {
    /// `(a, b)` with face value `phi_b = a phi_P + b`.
    #[inline]
    pub fn value_coeffs(self) -> (f64, f64) {
        match self {
            Condition::FixedValue(v) => (0.0, v),
            Condition::ZeroGradient => (1.0, 0.0),
        }
    }

    /// `(a, b)` with the owner-to-face difference `phi_b - phi_P = a phi_P + b`.
    #[inline]
    pub fn gradient_coeffs(self) -> (f64, f64) {
        match self {
            Condition::FixedValue(v) => (-1.0, v),
            Condition::ZeroGradient => (0.0, 0.0),
        }
    }

    /// True for a Dirichlet condition.
    pub fn is_fixed(self) -> bool {
        matches!(self, Condition::FixedValue(_))
    }
}

/// What a patch is, answered per variable. One implementation per file in this module.
pub trait PatchCondition: std::fmt::Debug + Send + Sync {
    /// Short description for messages.
    fn describe(&self) -> String;
    /// Conditions on (u_z, u_r) at a face centred at `centre` = (z, r), m.
    fn velocity(&self, centre: [f64; 2]) -> [Condition; 2];
    /// Condition on the static pressure.
    fn pressure(&self) -> Condition;
    /// Condition on the turbulence model's transported field number `field` (in its equation
    /// order); walls leave every field to the wall treatment.
    fn turbulence(&self, _field: usize) -> Condition {
        Condition::ZeroGradient
    }
    /// The wall velocity (z, r) in m/s when the patch is a no-slip wall.
    fn wall_velocity(&self) -> Option<[f64; 2]> {
        None
    }
    /// Where the flux floats with a fixed pressure and turns into the domain, the conditions that
    /// replace those above on such a face (OpenFOAM's `inletOutlet`); `None` keeps them.
    fn backflow(&self) -> Option<Backflow> {
        None
    }
}

/// The conditions of a pressure-driven face while flow enters through it.
#[derive(Debug, Clone, PartialEq)]
pub struct Backflow {
    /// On (u_z, u_r).
    pub velocity: [Condition; 2],
    /// On each transported turbulence field, in the model's equation order.
    pub turbulence: Vec<Condition>,
}

/// One condition per mesh patch, in mesh patch order.
#[derive(Debug)]
pub struct BoundarySet {
    /// Conditions aligned with `mesh.patches`.
    pub patches: Vec<Box<dyn PatchCondition>>,
}

impl BoundarySet {
    /// Pairs conditions with the mesh's patches; one per patch is required.
    pub fn new(mesh: &FvMesh, patches: Vec<Box<dyn PatchCondition>>) -> Result<Self, SolverError> {
        if patches.len() != mesh.mesh.patches.len() {
            return Err(SolverError::Setup(format!(
                "{} patch conditions for {} mesh patches",
                patches.len(),
                mesh.mesh.patches.len()
            )));
        }
        Ok(BoundarySet { patches })
    }

    /// Per boundary face conditions chosen by `pick` from each face's patch condition.
    pub fn face_conditions(
        &self,
        mesh: &FvMesh,
        pick: impl Fn(&dyn PatchCondition, [f64; 2]) -> Condition,
    ) -> Vec<Condition> {
        let ni = mesh.n_internal();
        let mut out = vec![Condition::ZeroGradient; mesh.mesh.n_faces() - ni];
        for (patch, cond) in mesh.mesh.patches.iter().zip(&self.patches) {
            for f in patch.faces() {
                out[f - ni] = pick(cond.as_ref(), mesh.mesh.face_centre[f]);
            }
        }
        out
    }

    /// The patch condition of boundary face `f`.
    pub fn of_face(&self, mesh: &FvMesh, f: usize) -> &dyn PatchCondition {
        let i = mesh
            .mesh
            .patches
            .iter()
            .position(|p| p.faces().contains(&f))
            .expect("boundary face belongs to a patch");
        self.patches[i].as_ref()
    }
}
