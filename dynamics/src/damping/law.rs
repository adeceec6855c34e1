//! The port force law `F(v) = c_lin v + c_quad v |v|` and its least-squares fit to a table.
//!
//! The fit minimises `sum_i (F_i - c_lin v_i - c_quad v_i |v_i|)^2` over all rows (both flow
//! directions) by an SVD solve of the `n x 2` design matrix, and reports
//! `r^2 = 1 - SS_res / SS_tot` with `SS_tot = sum_i (F_i - mean F)^2`.
//!
//! Under harmonic motion `v = V cos(w t)` the first-harmonic (describing-function) equivalent
//! linear damping, which dissipates the same energy per cycle, is
//!
//! ```text
//! c_eq(V) = c_lin + (8 / 3 pi) c_quad V,
//! ```
//!
//! from `(1 / pi V) int_0^{2 pi} F(V cos phi) cos phi dphi` with `int_0^{2 pi} cos^2 |cos| = 8/3`.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use crate::damping::table::DampingTable;
use crate::error::DampingTableError;

/// `F(v) = c_lin v + c_quad v |v|`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ForceLaw {
    /// `c_lin` (N s/m).
    pub linear_n_s_m: f64,
    /// `c_quad` (N s^2/m^2).
    pub quadratic_n_s2_m2: f64,
}

impl ForceLaw {
    /// `F(v)`.
    pub fn force_n(&self, velocity_m_s: f64) -> f64 {
        let v = velocity_m_s;
        self.linear_n_s_m * v + self.quadratic_n_s2_m2 * v * v.abs()
    }

    /// Describing-function damping `c_lin + (8 / 3 pi) c_quad V` at velocity amplitude `V`.
    pub fn describing_function_damping_n_s_m(&self, amplitude_m_s: f64) -> f64 {
        self.linear_n_s_m + 8.0 / (3.0 * PI) * self.quadratic_n_s2_m2 * amplitude_m_s.abs()
    }
}

/// A least-squares fit of [`ForceLaw`] and its quality.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ForceLawFit {
    /// The fitted law.
    pub law: ForceLaw,
    /// Coefficient of determination `1 - SS_res / SS_tot` (1 when `SS_tot = 0 = SS_res`).
    pub r_squared: f64,
    /// Root-mean-square residual force.
    pub rms_residual_n: f64,
    /// Rows used.
    pub rows: usize,
}

/// Fit `F = c_lin v + c_quad v |v|` to paired samples (the shorter slice sets the count).
pub fn fit_force_law(
    velocity_m_s: &[f64],
    force_n: &[f64],
) -> Result<ForceLawFit, DampingTableError> {
    let n = velocity_m_s.len().min(force_n.len());
    for i in 0..n {
        for (column, value) in [("velocity_m_s", velocity_m_s[i]), ("force_z_n", force_n[i])] {
            if !value.is_finite() {
                return Err(DampingTableError::NotFinite {
                    row: i + 1,
                    column,
                    value,
                });
            }
        }
    }
    let speeds = crate::damping::table::distinct_speeds(velocity_m_s[..n].iter().copied());
    if speeds.len() < 2 {
        return Err(DampingTableError::TooFewRows { rows: speeds.len() });
    }
    // Scale the columns to O(1) so that the SVD rank test is scale-free.
    let s1 = speeds[speeds.len() - 1];
    let s2 = s1 * s1;
    let a = DMatrix::from_fn(n, 2, |i, j| {
        let v = velocity_m_s[i];
        if j == 0 {
            v / s1
        } else {
            v * v.abs() / s2
        }
    });
    let b = DVector::from_column_slice(&force_n[..n]);
    let svd = a.clone().svd(true, true);
    let smax = svd.singular_values.max();
    let x = svd
        .solve(&b, 1e-12 * smax)
        .map_err(|_| DampingTableError::TooFewRows { rows: speeds.len() })?;
    let law = ForceLaw {
        linear_n_s_m: x[0] / s1,
        quadratic_n_s2_m2: x[1] / s2,
    };
    let mean = b.mean();
    let ss_res: f64 = (0..n)
        .map(|i| (force_n[i] - law.force_n(velocity_m_s[i])).powi(2))
        .sum();
    let ss_tot: f64 = b.iter().map(|f| (f - mean).powi(2)).sum();
    let r_squared = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else if ss_res == 0.0 {
        1.0
    } else {
        0.0
    };
    Ok(ForceLawFit {
        law,
        r_squared,
        rms_residual_n: (ss_res / n as f64).sqrt(),
        rows: n,
    })
}

impl DampingTable {
    /// Least-squares [`ForceLaw`] through all rows.
    pub fn fit(&self) -> Result<ForceLawFit, DampingTableError> {
        let v: Vec<f64> = self.rows().iter().map(|r| r.velocity_m_s).collect();
        let f: Vec<f64> = self.rows().iter().map(|r| r.force_z_n).collect();
        fit_force_law(&v, &f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_recovers_exact_law_with_reverse_flow() {
        let law = ForceLaw {
            linear_n_s_m: 3.0,
            quadratic_n_s2_m2: 250.0,
        };
        let v = [-0.1, -0.02, 0.005, 0.01, 0.05, 0.1];
        let f: Vec<f64> = v.iter().map(|&v| law.force_n(v)).collect();
        let fit = fit_force_law(&v, &f).unwrap();
        assert!((fit.law.linear_n_s_m - 3.0).abs() < 1e-9);
        assert!((fit.law.quadratic_n_s2_m2 - 250.0).abs() < 1e-7);
        assert!((fit.r_squared - 1.0).abs() < 1e-12);
    }

    #[test]
    fn fit_needs_two_distinct_speeds() {
        let err = fit_force_law(&[0.1, -0.1], &[1.0, -1.0]).unwrap_err();
        assert_eq!(err, DampingTableError::TooFewRows { rows: 1 });
    }
}
