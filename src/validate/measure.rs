//! Measurements on a solution used by the validation cases: profiles along the axis and across
//! face planes, straight-line fits, and the reference correlations.

use crate::pipeline::Solved;
use geometry::{PatchKind, R, Z};
use solver::report;

/// (z, r, p, u_z) of the cells next to the axis, ordered by z.
pub fn axis_cells(s: &Solved) -> Vec<(f64, f64, f64, f64)> {
    let m = &s.solver.mesh.mesh;
    let flow = &s.solution.flow;
    let Some(axis) = m.patch(PatchKind::Axis) else {
        return Vec::new();
    };
    let mut cells: Vec<_> = axis
        .faces()
        .map(|f| {
            let c = m.owner[f];
            let x = m.cell_centre[c];
            (x[Z], x[R], flow.p.internal[c], flow.u[Z].internal[c])
        })
        .collect();
    cells.sort_by(|a, b| a.0.total_cmp(&b.0));
    cells
}

/// Least-squares line `y = slope x + intercept` through `points`: (slope, intercept).
pub fn line_fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / n, sy / n);
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mx) * (p.1 - my), a.1 + (p.0 - mx).powi(2))
    });
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// Coefficient of determination of `y ~ model(x)`.
pub fn r_squared(points: &[(f64, f64)], model: impl Fn(f64) -> f64) -> f64 {
    let mean = points.iter().map(|p| p.1).sum::<f64>() / points.len() as f64;
    let ss_res: f64 = points.iter().map(|p| (p.1 - model(p.0)).powi(2)).sum();
    let ss_tot: f64 = points.iter().map(|p| (p.1 - mean).powi(2)).sum();
    1.0 - ss_res / ss_tot
}

/// Least-squares slope dp/dz (Pa/m) of the axis cells with z in [z0, z1].
pub fn axis_pressure_gradient(s: &Solved, z0: f64, z1: f64) -> anyhow::Result<f64> {
    let pts: Vec<(f64, f64)> = axis_cells(s)
        .into_iter()
        .filter(|c| c.0 >= z0 && c.0 <= z1)
        .map(|c| (c.0, c.2))
        .collect();
    if pts.len() < 3 {
        anyhow::bail!("fewer than 3 axis cells in [{z0}, {z1}] m");
    }
    Ok(line_fit(&pts).0)
}

/// Signed-flux-weighted total pressure (Pa) on every axial face plane with z in [z0, z1] (m).
pub fn total_pressure_profile(s: &Solved, rho: f64, z0: f64, z1: f64) -> Vec<(f64, f64)> {
    let m = &s.solver.mesh;
    report::axial_face_planes(m)
        .into_iter()
        .filter(|z| *z >= z0 && *z <= z1)
        .filter_map(|z| report::plane_total_pressure(m, &s.solution.flow, rho, z))
        .collect()
}

pub use crate::wall_estimate::colebrook_smooth;

/// Blasius smooth-pipe friction factor `0.316 Re^-1/4` (Re < 1e5).
pub fn blasius(re: f64) -> f64 {
    0.316 * re.powf(-0.25)
}

pub use crate::textbook::{borda_carnot, rennels_contraction};

/// Energy and momentum coefficients (alpha, beta) of the 1/n power-law pipe profile
/// `u = u_max (1 - r/R)^(1/n)`, from integrating u^3 and u^2 over the section.
pub fn power_law_profile_coefficients(n: f64) -> (f64, f64) {
    let alpha = (n + 1.0).powi(3) * (2.0 * n + 1.0).powi(3)
        / (4.0 * n.powi(4) * (n + 3.0) * (2.0 * n + 3.0));
    let beta = (n + 1.0) * (2.0 * n + 1.0).powi(2) / (4.0 * n * n * (n + 2.0));
    (alpha, beta)
}

/// Sudden-expansion loss on the small-pipe velocity with developed profiles on both sides
/// (momentum and energy balances between the step and the redeveloped flow):
/// `K = alpha - 2 beta sigma + (2 beta - alpha) sigma^2`; Borda-Carnot for alpha = beta = 1.
/// Taken with the 1/7-power-law profile (Idelchik, diagram 4-1, gives the same correction form).
pub fn developed_expansion_loss(sigma: f64) -> f64 {
    let (alpha, beta) = power_law_profile_coefficients(7.0);
    alpha - 2.0 * beta * sigma + (2.0 * beta - alpha) * sigma * sigma
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_law_coefficients_are_the_textbook_values() {
        // 1/7 power law: alpha = 1.058, beta = 1.020 (e.g. White, Fluid Mechanics, ch. 6); the
        // uniform profile (n -> infinity) has 1 and 1.
        let (a, b) = power_law_profile_coefficients(7.0);
        assert!(
            (a - 1.058).abs() < 1e-3 && (b - 1.020).abs() < 1e-3,
            "{a} {b}"
        );
        let (a, b) = power_law_profile_coefficients(1e6);
        assert!((a - 1.0).abs() < 1e-5 && (b - 1.0).abs() < 1e-5);
        assert!((developed_expansion_loss(0.25) - 0.609).abs() < 1e-3);
    }
}
