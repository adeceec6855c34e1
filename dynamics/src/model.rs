//! The general N-DOF linear model `M x'' + C x' + K x = f`.
//!
//! `M` (kg) and `C` (N s/m) are real symmetric, `K` (N/m) is complex symmetric so that a hysteretic
//! spring enters as `k (1 + i eta)`. At circular frequency `w` the dynamic stiffness is
//!
//! ```text
//! Z(w) = K - w^2 M + i w C,        Z(w) X = F   (harmonic x = X e^{i w t}).
//! ```
//!
//! Besides the free-DOF matrices the model keeps the ground row of the full matrices
//! ([`GroundRow`], filled by [`crate::assembly::ModelBuilder`]). The force the system transmits to
//! the foundation is `F_o = -(k_g + i w c_g - w^2 m_g) . X`: a spring `k` to ground gives `k X_i`
//! (A.17), a damper `i w c X_i` (A.18), and a lever pivoted on the ground gives the inertial
//! reaction `w^2 mu X_i` of appendix D (A.19, D.8).

use nalgebra::{Cholesky, Complex, DMatrix, DVector};

use crate::error::DynamicsError;

/// Complex double, the scalar of dynamic stiffness and responses.
pub type C64 = Complex<f64>;

/// A node an element attaches to: the fixed foundation or a DOF.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Node {
    /// The foundation (displacement zero).
    Ground,
    /// A free DOF, 0-based.
    Dof(usize),
}

/// The ground row of the full matrices: couplings of each DOF to the foundation.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundRow {
    /// `M_{0i}`: inertial coupling to ground (kg).
    pub mass_kg: DVector<f64>,
    /// `C_{0i}` (N s/m).
    pub damping_n_s_m: DVector<f64>,
    /// `K_{0i}` (N/m), complex.
    pub stiffness_n_m: DVector<C64>,
}

impl GroundRow {
    /// No coupling to the foundation.
    pub fn zeros(dof_count: usize) -> Self {
        GroundRow {
            mass_kg: DVector::zeros(dof_count),
            damping_n_s_m: DVector::zeros(dof_count),
            stiffness_n_m: DVector::zeros(dof_count),
        }
    }
}

/// A validated linear model `M x'' + C x' + K x = f`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    mass_kg: DMatrix<f64>,
    damping_n_s_m: DMatrix<f64>,
    stiffness_n_m: DMatrix<C64>,
    ground: GroundRow,
}

impl LinearModel {
    /// Build from matrices; checks shapes, symmetry, positive diagonal and positive-definite `M`.
    /// The ground row is zero (no foundation force) unless set by [`LinearModel::with_ground_row`].
    pub fn new(
        mass_kg: DMatrix<f64>,
        damping_n_s_m: DMatrix<f64>,
        stiffness_n_m: DMatrix<C64>,
    ) -> Result<Self, DynamicsError> {
        let n = mass_kg.nrows();
        check_shape("mass", mass_kg.shape(), n)?;
        check_shape("damping", damping_n_s_m.shape(), n)?;
        check_shape("stiffness", stiffness_n_m.shape(), n)?;
        check_symmetric("mass", n, |i, j| mass_kg[(i, j)])?;
        check_symmetric("damping", n, |i, j| damping_n_s_m[(i, j)])?;
        check_symmetric("stiffness (real part)", n, |i, j| stiffness_n_m[(i, j)].re)?;
        check_symmetric("stiffness (imaginary part)", n, |i, j| {
            stiffness_n_m[(i, j)].im
        })?;
        for i in 0..n {
            let m = mass_kg[(i, i)];
            if !(m.is_finite() && m > 0.0) {
                return Err(DynamicsError::NonPositiveMass {
                    index: i,
                    mass_kg: m,
                });
            }
        }
        if n == 0 || Cholesky::new(mass_kg.clone()).is_none() {
            return Err(DynamicsError::MassNotPositiveDefinite { dof_count: n });
        }
        Ok(LinearModel {
            mass_kg,
            damping_n_s_m,
            stiffness_n_m,
            ground: GroundRow::zeros(n),
        })
    }

    /// Replace the ground row (the foundation couplings used by the force transmissibility).
    pub fn with_ground_row(mut self, ground: GroundRow) -> Result<Self, DynamicsError> {
        let n = self.dof_count();
        check_shape("ground row mass", (ground.mass_kg.len(), n), n)?;
        check_shape("ground row damping", (ground.damping_n_s_m.len(), n), n)?;
        check_shape("ground row stiffness", (ground.stiffness_n_m.len(), n), n)?;
        self.ground = ground;
        Ok(self)
    }

    /// Number of DOF `n`.
    pub fn dof_count(&self) -> usize {
        self.mass_kg.nrows()
    }

    /// Mass matrix `M`.
    pub fn mass_kg(&self) -> &DMatrix<f64> {
        &self.mass_kg
    }

    /// Viscous damping matrix `C`.
    pub fn damping_n_s_m(&self) -> &DMatrix<f64> {
        &self.damping_n_s_m
    }

    /// Complex stiffness matrix `K` (storage + i loss).
    pub fn stiffness_n_m(&self) -> &DMatrix<C64> {
        &self.stiffness_n_m
    }

    /// Couplings to the foundation.
    pub fn ground(&self) -> &GroundRow {
        &self.ground
    }

    /// `Z(w) = K - w^2 M + i w C`.
    pub fn dynamic_stiffness(&self, omega_rad_s: f64) -> DMatrix<C64> {
        let w = omega_rad_s;
        let n = self.dof_count();
        DMatrix::from_fn(n, n, |i, j| {
            self.stiffness_n_m[(i, j)]
                + C64::new(
                    -w * w * self.mass_kg[(i, j)],
                    w * self.damping_n_s_m[(i, j)],
                )
        })
    }

    /// Ground row of the dynamic stiffness, `k_g + i w c_g - w^2 m_g`.
    pub fn ground_dynamic_stiffness(&self, omega_rad_s: f64) -> DVector<C64> {
        let w = omega_rad_s;
        DVector::from_fn(self.dof_count(), |i, _| {
            self.ground.stiffness_n_m[i]
                + C64::new(
                    -w * w * self.ground.mass_kg[i],
                    w * self.ground.damping_n_s_m[i],
                )
        })
    }

    /// Error unless `dof < n`.
    pub fn check_dof(&self, dof: usize) -> Result<(), DynamicsError> {
        if dof < self.dof_count() {
            Ok(())
        } else {
            Err(DynamicsError::DofOutOfRange {
                dof,
                dof_count: self.dof_count(),
            })
        }
    }
}

fn check_shape(
    matrix: &'static str,
    (rows, cols): (usize, usize),
    n: usize,
) -> Result<(), DynamicsError> {
    if rows == n && cols == n {
        Ok(())
    } else {
        Err(DynamicsError::DimensionMismatch {
            matrix,
            rows,
            cols,
            expected: n,
        })
    }
}

/// Symmetric to a relative 1e-12 and finite everywhere.
fn check_symmetric(
    matrix: &'static str,
    n: usize,
    a: impl Fn(usize, usize) -> f64,
) -> Result<(), DynamicsError> {
    for i in 0..n {
        for j in i..n {
            let (x, y) = (a(i, j), a(j, i));
            let ok =
                x.is_finite() && y.is_finite() && (x - y).abs() <= 1e-12 * x.abs().max(y.abs());
            if !ok {
                return Err(DynamicsError::NotSymmetric {
                    matrix,
                    row: i,
                    col: j,
                    value: x,
                    transpose: y,
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indefinite_mass_matrix_is_rejected() {
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let z = DMatrix::zeros(2, 2);
        let err = LinearModel::new(m, z.clone(), z.map(|x: f64| C64::new(x, 0.0))).unwrap_err();
        assert_eq!(err, DynamicsError::MassNotPositiveDefinite { dof_count: 2 });
    }

    #[test]
    fn asymmetric_stiffness_is_rejected() {
        let m = DMatrix::identity(2, 2);
        let k = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]).map(|x| C64::new(x, 0.0));
        let err = LinearModel::new(m, DMatrix::zeros(2, 2), k).unwrap_err();
        assert!(matches!(
            err,
            DynamicsError::NotSymmetric { row: 0, col: 1, .. }
        ));
    }
}
