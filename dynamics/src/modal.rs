//! Undamped normal modes and the absorber's isolation (anti-resonance) frequency.
//!
//! Natural frequencies solve the generalised symmetric eigenproblem `K' v = w^2 M v` with `K'` the
//! storage (real) part of `K`. With the Cholesky factor `M = L L^T` it becomes the standard symmetric
//! problem `A y = w^2 y`, `A = L^{-1} K' L^{-T}`, `v = L^{-T} y`, so the shapes are mass-normalised:
//! `v^T M v = 1`. Modes are sorted by ascending frequency; a rigid-body mode gives `w = 0`.
//!
//! The isolation frequency is the real root of the undamped numerator of the transmissibility,
//! `k + w^2 mu = 0` with `mu = m_B (1 - R/r) R/r - I_G / r^2` (A.21-A.22, B.23-B.24, C.24-C.25):
//!
//! ```text
//! f_a = sqrt(-k / mu) / 2 pi,     real only when -k / mu > 0 (for k > 0: mu < 0, i.e. R/r > 1
//!                                  or R/r < 0 with I_G small).
//! ```

use std::f64::consts::PI;

use nalgebra::{Cholesky, DMatrix, SymmetricEigen};

use crate::error::DynamicsError;
use crate::model::LinearModel;

/// Undamped normal modes of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalModes {
    /// Natural circular frequencies, ascending.
    pub omega_rad_s: Vec<f64>,
    /// Natural frequencies `w / 2 pi`, ascending.
    pub frequency_hz: Vec<f64>,
    /// Mass-normalised mode shapes, one column per mode.
    pub shapes: DMatrix<f64>,
}

/// Solve `K' v = w^2 M v` by Cholesky reduction and a symmetric eigensolver.
pub fn normal_modes(model: &LinearModel) -> Result<NormalModes, DynamicsError> {
    let n = model.dof_count();
    let chol = Cholesky::new(model.mass_kg().clone())
        .ok_or(DynamicsError::MassNotPositiveDefinite { dof_count: n })?;
    let l = chol.l();
    let k = model.stiffness_n_m().map(|z| z.re);
    // B = L^{-1} K', then A^T = L^{-1} B^T.
    let b = l
        .solve_lower_triangular(&k)
        .ok_or(DynamicsError::MassNotPositiveDefinite { dof_count: n })?;
    let at = l
        .solve_lower_triangular(&b.transpose())
        .ok_or(DynamicsError::MassNotPositiveDefinite { dof_count: n })?;
    let a = (&at + at.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let scale = eig.eigenvalues.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
    let lt = l.transpose();
    let mut omega_rad_s = Vec::with_capacity(n);
    let mut shapes = DMatrix::zeros(n, n);
    for (mode, &idx) in order.iter().enumerate() {
        let lambda = eig.eigenvalues[idx];
        if lambda < -1e-12 * scale {
            return Err(DynamicsError::NegativeModalStiffness {
                mode,
                omega_squared_rad2_s2: lambda,
            });
        }
        omega_rad_s.push(lambda.max(0.0).sqrt());
        let v = lt
            .solve_upper_triangular(&eig.eigenvectors.column(idx).into_owned())
            .ok_or(DynamicsError::MassNotPositiveDefinite { dof_count: n })?;
        shapes.set_column(mode, &v);
    }
    let frequency_hz = omega_rad_s.iter().map(|w| w / (2.0 * PI)).collect();
    Ok(NormalModes {
        omega_rad_s,
        frequency_hz,
        shapes,
    })
}

/// `f_a = sqrt(-k / mu) / 2 pi` (A.22, B.24, C.25), or why it has no real root.
pub fn isolation_frequency_hz(stiffness_n_m: f64, coupling_kg: f64) -> Result<f64, DynamicsError> {
    let ratio = -stiffness_n_m / coupling_kg;
    if ratio.is_finite() && ratio > 0.0 {
        Ok(ratio.sqrt() / (2.0 * PI))
    } else {
        Err(DynamicsError::NoRealIsolationFrequency {
            stiffness_n_m,
            coupling_kg,
        })
    }
}

/// Fixed point `f = g(f)` of a frequency-dependent natural or isolation frequency, e.g.
/// `g(f) = sqrt(k(f) / m_eff) / 2 pi` for a measured spring. Returns the last iterate and whether
/// successive iterates agreed to `1e-12` relative within 200 steps.
pub fn frequency_fixed_point(
    start_hz: f64,
    mut g: impl FnMut(f64) -> Result<f64, DynamicsError>,
) -> Result<(f64, bool), DynamicsError> {
    let mut f = start_hz;
    for _ in 0..200 {
        let next = g(f)?;
        if (next - f).abs() <= 1e-12 * next.abs().max(f.abs()) {
            return Ok((next, true));
        }
        f = next;
    }
    Ok((f, false))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isolation_frequency_needs_negative_coupling() {
        let f = isolation_frequency_hz(4.0 * PI * PI, -1.0).unwrap();
        assert!((f - 1.0).abs() < 1e-14);
        assert_eq!(
            isolation_frequency_hz(1.0, 0.5),
            Err(DynamicsError::NoRealIsolationFrequency {
                stiffness_n_m: 1.0,
                coupling_kg: 0.5
            })
        );
        assert!(isolation_frequency_hz(1.0, 0.0).is_err());
    }
}
