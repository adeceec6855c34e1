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

/// A force law per flow direction: a port whose inlet and outlet differ loses differently
/// forward and back, which one odd law `c_lin v + c_quad v|v|` cannot hold.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DirectionalFit {
    /// The fit to the rows of `v > 0`.
    pub forward: ForceLawFit,
    /// The fit to the rows of `v < 0` (the same law form, so its coefficients are positive for a
    /// port that dissipates).
    pub reverse: ForceLawFit,
}

impl DirectionalFit {
    /// `F(v)`: the forward law for `v > 0`, the reverse one below.
    pub fn force_n(&self, velocity_m_s: f64) -> f64 {
        if velocity_m_s >= 0.0 {
            self.forward.law.force_n(velocity_m_s)
        } else {
            self.reverse.law.force_n(velocity_m_s)
        }
    }

    /// The describing function of the two-branch law under `v = V cos(w t)`: each half cycle
    /// runs one branch, `(1 / pi V) int F(V cos phi) cos phi dphi = (c_eq,fwd + c_eq,rev) / 2`.
    pub fn describing_function_damping_n_s_m(&self, amplitude_m_s: f64) -> f64 {
        0.5 * (self
            .forward
            .law
            .describing_function_damping_n_s_m(amplitude_m_s)
            + self
                .reverse
                .law
                .describing_function_damping_n_s_m(amplitude_m_s))
    }

    /// The cycle-mean port force under `v = V cos(w t)`, N:
    /// `(1 / 2 pi) int F dphi = [2 V (c_lin,f - c_lin,r) + (pi / 2) V^2 (c_quad,f - c_quad,r)] / 2 pi`
    /// (`int cos = 2`, `int cos^2 = pi / 2` over a half cycle). A linear FRF leaves it out: it
    /// only shifts the sleeve's mean position.
    pub fn mean_force_n(&self, amplitude_m_s: f64) -> f64 {
        let (f, r) = (self.forward.law, self.reverse.law);
        let v = amplitude_m_s.abs();
        (2.0 * v * (f.linear_n_s_m - r.linear_n_s_m)
            + 0.5 * PI * v * v * (f.quadratic_n_s2_m2 - r.quadratic_n_s2_m2))
            / (2.0 * PI)
    }
}

/// How far a table's two flow directions lie apart: the largest relative difference of `c`
/// between rows at the same `|v|`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DirectionAsymmetry {
    /// The speed where they lie furthest apart, m/s.
    pub speed_m_s: f64,
    /// `c` forward there, N s/m.
    pub forward_n_s_m: f64,
    /// `c` in reverse there, N s/m.
    pub reverse_n_s_m: f64,
    /// `|c_fwd - c_rev| / min(c_fwd, c_rev)`.
    pub relative_difference: f64,
}

/// Directions more than this far apart (relative difference of `c` at one `|v|`) make one odd
/// law a misfit (issue 34: 21-35 % misses on a coned-inlet, sudden-outlet port).
pub const ASYMMETRY_TOLERANCE: f64 = 0.10;

/// The symmetric fit's `r^2` below which it is called a misfit.
pub const SYMMETRIC_R_SQUARED_MIN: f64 = 0.99;

impl DampingTable {
    /// Least-squares [`ForceLaw`] through all rows.
    pub fn fit(&self) -> Result<ForceLawFit, DampingTableError> {
        let v: Vec<f64> = self.rows().iter().map(|r| r.velocity_m_s).collect();
        let f: Vec<f64> = self.rows().iter().map(|r| r.force_z_n).collect();
        fit_force_law(&v, &f)
    }

    /// A law per direction, when each direction has rows at two distinct speeds at least
    /// (`None` for a table of one direction, taken as odd).
    pub fn fit_directional(&self) -> Option<DirectionalFit> {
        let branch = |forward: bool| {
            let rows: Vec<_> = self
                .rows()
                .iter()
                .filter(|r| (r.velocity_m_s > 0.0) == forward)
                .collect();
            let v: Vec<f64> = rows.iter().map(|r| r.velocity_m_s).collect();
            let f: Vec<f64> = rows.iter().map(|r| r.force_z_n).collect();
            fit_force_law(&v, &f).ok()
        };
        Some(DirectionalFit {
            forward: branch(true)?,
            reverse: branch(false)?,
        })
    }

    /// The two directions' largest difference of `c` at a speed both have (relative 1e-9 apart
    /// counts as the same), or `None` when no speed is in both.
    pub fn direction_asymmetry(&self) -> Option<DirectionAsymmetry> {
        let rows = self.rows();
        rows.iter()
            .filter(|f| f.velocity_m_s > 0.0)
            .filter_map(|f| {
                let r = rows.iter().find(|r| {
                    r.velocity_m_s < 0.0 && ((-r.velocity_m_s) / f.velocity_m_s - 1.0).abs() < 1e-9
                })?;
                let (cf, cr) = (f.damping_n_s_m, r.damping_n_s_m);
                Some(DirectionAsymmetry {
                    speed_m_s: f.velocity_m_s,
                    forward_n_s_m: cf,
                    reverse_n_s_m: cr,
                    relative_difference: (cf - cr).abs() / cf.min(cr).max(f64::MIN_POSITIVE),
                })
            })
            .max_by(|a, b| a.relative_difference.total_cmp(&b.relative_difference))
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
    fn a_two_branch_law_dissipates_and_pushes_as_its_cycle_integrals_say() {
        let fit = |linear_n_s_m, quadratic_n_s2_m2| ForceLawFit {
            law: ForceLaw {
                linear_n_s_m,
                quadratic_n_s2_m2,
            },
            r_squared: 1.0,
            rms_residual_n: 0.0,
            rows: 3,
        };
        let d = DirectionalFit {
            forward: fit(40.0, 3.0e4),
            reverse: fit(25.0, 1.2e4),
        };
        // Midpoint quadrature over 20 000 phases of (1 / pi V) int F(V cos) cos and
        // (1 / 2 pi) int F(V cos).
        let v = 0.07;
        let n = 20_000;
        let (mut c, mut mean) = (0.0, 0.0);
        for k in 0..n {
            let phi = 2.0 * PI * (k as f64 + 0.5) / n as f64;
            let f = d.force_n(v * phi.cos());
            c += f * phi.cos() * 2.0 * PI / n as f64;
            mean += f / n as f64;
        }
        c /= PI * v;
        assert!(
            (d.describing_function_damping_n_s_m(v) / c - 1.0).abs() < 1e-6,
            "{c}"
        );
        assert!((d.mean_force_n(v) / mean - 1.0).abs() < 1e-6, "{mean}");
    }

    #[test]
    fn fit_needs_two_distinct_speeds() {
        let err = fit_force_law(&[0.1, -0.1], &[1.0, -1.0]).unwrap_err();
        assert_eq!(err, DampingTableError::TooFewRows { rows: 1 });
    }
}
