//! Frequency responses of a [`LinearModel`]: receptance, displacement and force transmissibility.
//!
//! - Receptance (C.21): `alpha(w) = [K - w^2 M + i w C]^{-1}`, `alpha_ij = X_i / F_j`, in m/N.
//! - Displacement transmissibility (C.22): `T_ij = |X_i / X_j|` for a force on one DOF;
//!   [`displacement_transmissibility`] returns the complex ratio, its modulus is `T_ij`.
//! - Force transmissibility (A.20, B.22): `F_o / F_j`, the force on the foundation
//!   `F_o = -(k_g + i w c_g - w^2 m_g) . X` (see [`crate::model`]) per unit force on DOF `j`.
//!   For the 3-DOF system this is `(k_3 + i w c_3) X_3 / F_1`; for A and B it includes the lever's
//!   inertial reaction `w^2 mu X` (A.19, B.21).
//!
//! All solves use a partially pivoted complex LU of the dynamic stiffness; an exactly singular
//! matrix (undamped resonance hit exactly) is reported, not divided by.

use nalgebra::{DMatrix, DVector};

use crate::error::DynamicsError;
use crate::model::{LinearModel, C64};

/// Modulus and argument of a complex response.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Polar {
    /// `|z|`.
    pub magnitude: f64,
    /// `arg z` in (-pi, pi].
    pub phase_rad: f64,
}

impl From<C64> for Polar {
    fn from(z: C64) -> Self {
        Polar {
            magnitude: z.norm(),
            phase_rad: z.arg(),
        }
    }
}

/// Displacements `X` for the force amplitudes `F`: solves `Z(w) X = F`.
pub fn response(
    model: &LinearModel,
    omega_rad_s: f64,
    force_n: &DVector<C64>,
) -> Result<DVector<C64>, DynamicsError> {
    let n = model.dof_count();
    if force_n.len() != n {
        return Err(DynamicsError::DimensionMismatch {
            matrix: "force vector",
            rows: force_n.len(),
            cols: 1,
            expected: n,
        });
    }
    let singular = DynamicsError::SingularDynamicStiffness { omega_rad_s };
    let x = model
        .dynamic_stiffness(omega_rad_s)
        .lu()
        .solve(force_n)
        .ok_or(singular.clone())?;
    if x.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        Ok(x)
    } else {
        Err(singular)
    }
}

/// Response to a unit force on DOF `j`: column `j` of the receptance matrix.
pub fn unit_response(
    model: &LinearModel,
    omega_rad_s: f64,
    j: usize,
) -> Result<DVector<C64>, DynamicsError> {
    model.check_dof(j)?;
    let mut f = DVector::zeros(model.dof_count());
    f[j] = C64::new(1.0, 0.0);
    response(model, omega_rad_s, &f)
}

/// The full receptance matrix `alpha(w) = Z(w)^{-1}`.
pub fn receptance_matrix(
    model: &LinearModel,
    omega_rad_s: f64,
) -> Result<DMatrix<C64>, DynamicsError> {
    let n = model.dof_count();
    response_columns(model, omega_rad_s, &DMatrix::identity(n, n))
}

fn response_columns(
    model: &LinearModel,
    omega_rad_s: f64,
    rhs: &DMatrix<C64>,
) -> Result<DMatrix<C64>, DynamicsError> {
    let singular = DynamicsError::SingularDynamicStiffness { omega_rad_s };
    let x = model
        .dynamic_stiffness(omega_rad_s)
        .lu()
        .solve(rhs)
        .ok_or(singular.clone())?;
    if x.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        Ok(x)
    } else {
        Err(singular)
    }
}

/// Receptance `alpha_ij = X_i / F_j` (m/N).
pub fn receptance(
    model: &LinearModel,
    omega_rad_s: f64,
    i: usize,
    j: usize,
) -> Result<C64, DynamicsError> {
    model.check_dof(i)?;
    Ok(unit_response(model, omega_rad_s, j)?[i])
}

/// Complex ratio `X_i / X_j` for a force on DOF `excited`; its modulus is `T_ij` (C.22).
pub fn displacement_transmissibility(
    model: &LinearModel,
    omega_rad_s: f64,
    i: usize,
    j: usize,
    excited: usize,
) -> Result<C64, DynamicsError> {
    model.check_dof(i)?;
    model.check_dof(j)?;
    let x = unit_response(model, omega_rad_s, excited)?;
    if x[j].norm() == 0.0 {
        return Err(DynamicsError::ZeroReferenceResponse {
            dof: j,
            omega_rad_s,
        });
    }
    Ok(x[i] / x[j])
}

/// Force on the foundation for displacements `X`: `F_o = -(k_g + i w c_g - w^2 m_g) . X`.
pub fn foundation_force_n(model: &LinearModel, omega_rad_s: f64, x: &DVector<C64>) -> C64 {
    -model.ground_dynamic_stiffness(omega_rad_s).dot(x)
}

/// Force transmissibility `F_o / F_excited` (A.20, B.22; through `k_3`, `c_3` in model C).
pub fn force_transmissibility(
    model: &LinearModel,
    omega_rad_s: f64,
    excited: usize,
) -> Result<C64, DynamicsError> {
    let x = unit_response(model, omega_rad_s, excited)?;
    Ok(foundation_force_n(model, omega_rad_s, &x))
}
