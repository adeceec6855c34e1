//! Element-wise assembly of a [`LinearModel`] from masses, springs, dampers and levers.
//!
//! Elements connect the nodes `Ground, Dof(0), ..., Dof(n-1)`. Each two-node spring or damper
//! stamps `[+v -v; -v +v]` into the full `(n+1) x (n+1)` matrices (node 0 is the ground), a lever
//! stamps its mass block ([`crate::lever`]); then the ground row and column are removed and the
//! ground row is kept as the model's [`GroundRow`] for the foundation force.

use nalgebra::{DMatrix, DVector};

use crate::error::DynamicsError;
use crate::lever::Lever;
use crate::model::{GroundRow, LinearModel, Node, C64};

/// Assembles a [`LinearModel`] from masses, springs, dampers and levers.
#[derive(Debug, Clone)]
pub struct ModelBuilder {
    n: usize,
    mass_kg: DMatrix<f64>,
    damping_n_s_m: DMatrix<f64>,
    stiffness_n_m: DMatrix<C64>,
}

impl ModelBuilder {
    /// An empty model of `dof_count` DOF.
    pub fn new(dof_count: usize) -> Self {
        let full = dof_count + 1;
        ModelBuilder {
            n: dof_count,
            mass_kg: DMatrix::zeros(full, full),
            damping_n_s_m: DMatrix::zeros(full, full),
            stiffness_n_m: DMatrix::zeros(full, full),
        }
    }

    /// Index in the full matrices (ground is 0).
    fn index(&self, node: Node) -> Result<usize, DynamicsError> {
        match node {
            Node::Ground => Ok(0),
            Node::Dof(d) if d < self.n => Ok(d + 1),
            Node::Dof(d) => Err(DynamicsError::DofOutOfRange {
                dof: d,
                dof_count: self.n,
            }),
        }
    }

    /// A lumped mass on a DOF; must be finite and > 0.
    pub fn mass(mut self, dof: usize, mass_kg: f64) -> Result<Self, DynamicsError> {
        let i = self.index(Node::Dof(dof))?;
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(DynamicsError::NonPositiveMass {
                index: dof,
                mass_kg,
            });
        }
        self.mass_kg[(i, i)] += mass_kg;
        Ok(self)
    }

    /// A (complex) spring between two nodes.
    pub fn spring(mut self, a: Node, b: Node, stiffness_n_m: C64) -> Result<Self, DynamicsError> {
        let (i, j) = (self.index(a)?, self.index(b)?);
        stamp(&mut self.stiffness_n_m, i, j, stiffness_n_m);
        Ok(self)
    }

    /// A viscous damper between two nodes.
    pub fn damper(mut self, a: Node, b: Node, damping_n_s_m: f64) -> Result<Self, DynamicsError> {
        let (i, j) = (self.index(a)?, self.index(b)?);
        stamp(&mut self.damping_n_s_m, i, j, damping_n_s_m);
        Ok(self)
    }

    /// A lever-mounted absorber mass between a lower and an upper node (see module docs).
    pub fn lever(mut self, lower: Node, upper: Node, lever: &Lever) -> Result<Self, DynamicsError> {
        lever.validate()?;
        let (l, u) = (self.index(lower)?, self.index(upper)?);
        self.mass_kg[(l, l)] += lever.lower_mass_kg();
        self.mass_kg[(u, u)] += lever.upper_mass_kg();
        self.mass_kg[(l, u)] += lever.coupling_kg();
        self.mass_kg[(u, l)] += lever.coupling_kg();
        Ok(self)
    }

    /// Remove the ground row/column and validate.
    pub fn build(self) -> Result<LinearModel, DynamicsError> {
        let n = self.n;
        let free = |k: usize| k + 1;
        let mass = DMatrix::from_fn(n, n, |i, j| self.mass_kg[(free(i), free(j))]);
        let damping = DMatrix::from_fn(n, n, |i, j| self.damping_n_s_m[(free(i), free(j))]);
        let stiffness = DMatrix::from_fn(n, n, |i, j| self.stiffness_n_m[(free(i), free(j))]);
        let ground = GroundRow {
            mass_kg: DVector::from_fn(n, |i, _| self.mass_kg[(0, free(i))]),
            damping_n_s_m: DVector::from_fn(n, |i, _| self.damping_n_s_m[(0, free(i))]),
            stiffness_n_m: DVector::from_fn(n, |i, _| self.stiffness_n_m[(0, free(i))]),
        };
        LinearModel::new(mass, damping, stiffness)?.with_ground_row(ground)
    }
}

/// Two-node stamp `[+v -v; -v +v]` (a no-op for an element from a node to itself).
fn stamp<T>(m: &mut DMatrix<T>, i: usize, j: usize, v: T)
where
    T: nalgebra::Scalar + Copy + std::ops::AddAssign + std::ops::SubAssign,
{
    if i == j {
        return;
    }
    m[(i, i)] += v;
    m[(j, j)] += v;
    m[(i, j)] -= v;
    m[(j, i)] -= v;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spring_to_ground_lands_on_diagonal_and_ground_row() {
        let model = ModelBuilder::new(1)
            .mass(0, 2.0)
            .unwrap()
            .spring(Node::Dof(0), Node::Ground, C64::new(3.0, 0.0))
            .unwrap()
            .build()
            .unwrap();
        assert_eq!(model.stiffness_n_m()[(0, 0)], C64::new(3.0, 0.0));
        assert_eq!(model.ground().stiffness_n_m[0], C64::new(-3.0, 0.0));
    }

    #[test]
    fn non_positive_mass_is_rejected() {
        let err = ModelBuilder::new(2).mass(1, -1.0).unwrap_err();
        assert_eq!(
            err,
            DynamicsError::NonPositiveMass {
                index: 1,
                mass_kg: -1.0
            }
        );
    }

    #[test]
    fn out_of_range_node_is_rejected() {
        let err = ModelBuilder::new(1)
            .spring(Node::Dof(3), Node::Ground, C64::new(1.0, 0.0))
            .unwrap_err();
        assert_eq!(
            err,
            DynamicsError::DofOutOfRange {
                dof: 3,
                dof_count: 1
            }
        );
    }
}
