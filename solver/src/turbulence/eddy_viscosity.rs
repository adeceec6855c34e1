//! What every eddy-viscosity model holds, so that a model file holds only its own equations and
//! constants: the transported fields (any number of them, k first), the eddy viscosity, the wall
//! faces with the wall treatment's values from the last correction, the floors that keep the
//! fields positive, and the linear solver and matrix its equations take in turn. Also the wall
//! slip velocity every wall treatment reads.

use super::wall_functions::{WallFace, WallValues};
use super::TurbulenceState;
use crate::boundary::BoundarySet;
use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::linear::BiCgStab;
use crate::matrix::FvMatrix;
use crate::settings::Fluid;
use geometry::{R, Z};

/// How far below its uniform start a transported field may fall: ten decades, only to keep it
/// positive (mu_t = rho C_mu k^2 / epsilon, rho k / omega) where a bounded solve would round it
/// to zero.
const FLOOR_BELOW_START: f64 = 1e-10;

/// The shared state of an eddy-viscosity model on one mesh.
#[derive(Debug)]
pub struct EddyViscosity {
    /// The transported fields, in the model's equation order (k first).
    pub fields: Vec<Field>,
    /// Eddy viscosity per cell, Pa s.
    pub mu_t: Vec<f64>,
    /// All wall faces (stationary and moving).
    pub walls: Vec<WallFace>,
    /// The wall treatment's values per entry of `walls`, from the last correction.
    pub wall_values: Vec<WallValues>,
    /// Lower bound of each transported field.
    pub floors: Vec<f64>,
    pub(crate) solver: BiCgStab,
    pub(crate) matrix: FvMatrix,
}

impl EddyViscosity {
    /// Uniform fields `initial` (one per transported field) under the patches' turbulence
    /// conditions, a uniform eddy viscosity `mu_t` (Pa s), and the wall faces: those of the
    /// patches that report a wall velocity.
    pub fn new(
        mesh: &FvMesh,
        boundaries: &BoundarySet,
        initial: &[f64],
        mu_t: f64,
    ) -> EddyViscosity {
        let fields = initial
            .iter()
            .enumerate()
            .map(|(i, &v)| {
                Field::new(
                    mesh,
                    v,
                    boundaries.face_conditions(mesh, |c, _| c.turbulence(i)),
                )
            })
            .collect();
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
        EddyViscosity {
            fields,
            mu_t: vec![mu_t; g.n_cells()],
            walls,
            wall_values: Vec::new(),
            floors: initial.iter().map(|v| FLOOR_BELOW_START * v).collect(),
            solver: BiCgStab::new(mesh),
            matrix: FvMatrix::zeros(mesh),
        }
    }

    /// The wall faces' indices.
    pub fn wall_faces(&self) -> Vec<usize> {
        self.walls.iter().map(|w| w.face).collect()
    }

    /// Eddy viscosity on every face, Pa s: interpolated between the cells inside, `boundary(b,
    /// owner)` on boundary face `b` (the model's value of its fields' boundary values), `mu_w -
    /// mu` on the walls, so that the face viscosity is the wall treatment's `mu_w` there.
    pub fn face_mu_t(
        &self,
        mesh: &FvMesh,
        fluid: &Fluid,
        boundary: impl Fn(usize, usize) -> f64,
    ) -> Vec<f64> {
        let internal = mesh
            .internal_faces()
            .map(|(f, o, n)| mesh.interpolate(f, self.mu_t[o], self.mu_t[n]));
        let boundary = mesh.boundary_faces().map(|(b, o)| boundary(b, o));
        let mut face: Vec<f64> = internal.chain(boundary).collect();
        for (w, v) in self.walls.iter().zip(&self.wall_values) {
            face[w.face] = v.mu_wall - fluid.viscosity_pa_s;
        }
        face
    }

    /// `mu + mu_t` per cell and `mu + face_mu_t` per face, Pa s.
    pub fn effective_viscosity(&self, fluid: &Fluid, face_mu_t: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let mu = fluid.viscosity_pa_s;
        let cell = self.mu_t.iter().map(|t| mu + t).collect();
        let face = face_mu_t.iter().map(|t| mu + t).collect();
        (cell, face)
    }

    /// A copy of the solved state.
    pub fn state(&self) -> TurbulenceState {
        TurbulenceState {
            fields: self.fields.clone(),
            mu_t: self.mu_t.clone(),
            wall_values: self.wall_values.clone(),
        }
    }

    /// Goes back to a state [`EddyViscosity::state`] copied.
    pub fn restore(&mut self, state: &TurbulenceState) {
        for (f, s) in self.fields.iter_mut().zip(&state.fields) {
            f.clone_from(s);
        }
        self.mu_t.clone_from(&state.mu_t);
        self.wall_values.clone_from(&state.wall_values);
    }
}

/// The first cell's velocity relative to the wall at wall face `w`, `u_P - u_w` as (z, r), m/s.
pub fn wall_slip(mesh: &FvMesh, u: &[Field; 2], w: &WallFace) -> [f64; 2] {
    let b = w.face - mesh.n_internal();
    [
        u[Z].internal[w.cell] - u[Z].boundary[b],
        u[R].internal[w.cell] - u[R].boundary[b],
    ]
}

/// The part of `slip` along the wall face `face` (its normal part removed), m/s.
pub fn tangential(mesh: &FvMesh, face: usize, slip: [f64; 2]) -> f64 {
    let n = mesh.mesh.face_normal[face];
    let dn = slip[Z] * n[Z] + slip[R] * n[R];
    (slip[Z] - dn * n[Z]).hypot(slip[R] - dn * n[R])
}
