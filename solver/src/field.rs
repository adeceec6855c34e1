//! Cell-centred scalar fields with their boundary face values.

use crate::boundary::Condition;
use crate::fvmesh::FvMesh;

/// A scalar field: one value per cell and one per boundary face, with a condition per boundary face.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Cell-centre values.
    pub internal: Vec<f64>,
    /// Boundary face values (index `f - n_internal`).
    pub boundary: Vec<f64>,
    /// Boundary condition of each boundary face (index `f - n_internal`).
    pub conditions: Vec<Condition>,
}

impl Field {
    /// A field of `initial` everywhere with the given boundary conditions.
    pub fn new(mesh: &FvMesh, initial: f64, conditions: Vec<Condition>) -> Field {
        let nb = mesh.mesh.n_faces() - mesh.n_internal();
        assert_eq!(conditions.len(), nb, "one condition per boundary face");
        let mut field = Field {
            internal: vec![initial; mesh.n_cells()],
            boundary: vec![initial; nb],
            conditions,
        };
        field.update_boundary(mesh);
        field
    }

    /// Re-evaluates the boundary face values from the conditions and the cell values.
    pub fn update_boundary(&mut self, mesh: &FvMesh) {
        debug_assert_eq!(self.boundary.len(), mesh.boundary_cells.len());
        debug_assert_eq!(self.conditions.len(), mesh.boundary_cells.len());
        for ((value, condition), &owner) in self
            .boundary
            .iter_mut()
            .zip(&self.conditions)
            .zip(&mesh.boundary_cells)
        {
            let (vic, vbc) = condition.value_coeffs();
            *value = vic * self.internal[owner as usize] + vbc;
        }
    }

    /// Face value on face `f` (linear interpolation inside, the boundary value outside).
    #[inline]
    pub fn face_value(&self, mesh: &FvMesh, f: usize) -> f64 {
        let ni = mesh.n_internal();
        if f < ni {
            let (o, n) = mesh.cells_of(f);
            mesh.interpolate(f, self.internal[o], self.internal[n])
        } else {
            self.boundary[f - ni]
        }
    }

    /// Largest absolute cell value.
    pub fn max_abs(&self) -> f64 {
        self.internal.iter().fold(0.0, |m, v| m.max(v.abs()))
    }

    /// True when every cell and face value is finite.
    pub fn is_finite(&self) -> bool {
        self.internal
            .iter()
            .chain(&self.boundary)
            .all(|v| v.is_finite())
    }
}
