//! Wall functions: the standard log law (Launder & Spalding 1974) with `y*` based on k, and
//! Spalding's (1961) single law of the wall, valid from the viscous sublayer to the log layer.
//!
//! For the wall-adjacent cell P at normal distance `y` from the wall:
//! `u* = C_mu^(1/4) k_P^(1/2)`, `y* = u* y / nu`. Above the laminar-sublayer edge `y*_lam`
//! (the intersection of `u+ = y+` and `u+ = ln(E y+)/kappa`, 11.53 for kappa 0.41, E 9.8), the wall
//! shear is `tau_w = mu_w (u_P - u_w)_t / y` with the wall viscosity `mu_w = mu y* kappa / ln(E y*)`,
//! below it the shear is laminar, `mu_w = mu` (both branches meet at `y*_lam`, where
//! `kappa y* = ln(E y*)`). The production in P is `tau_w u* / (kappa y)` and epsilon in P is fixed to
//! `C_mu^(3/4) k_P^(3/2) / (kappa y)` on both branches (Launder & Spalding; Versteeg &
//! Malalasekera 3.12), so every wall value is continuous in y*: switching to `2 nu k / y^2` below
//! `y*_lam` would jump epsilon by a factor `C_mu^(1/2) y*_lam / (2 kappa)` = 4.2 and make SIMPLE
//! cycle between the branches at low port velocities. Moving walls use the velocity relative to
//! the wall.

/// Log-law constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallFunction {
    /// von Karman constant.
    pub kappa: f64,
    /// Log-law roughness constant of a smooth wall.
    pub e: f64,
    /// C_mu of the k-epsilon model.
    pub c_mu: f64,
}

impl Default for WallFunction {
    fn default() -> Self {
        // OpenFOAM's wall-function defaults (kappa 0.41, E 9.8); Launder & Spalding (1974) give
        // 0.4187 and 9.793, which put u+ 2.1 % lower at y+ 30-100.
        WallFunction {
            kappa: 0.41,
            e: 9.8,
            c_mu: 0.09,
        }
    }
}

/// A wall boundary face and its owner cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallFace {
    /// Face index.
    pub face: usize,
    /// Owner (wall-adjacent) cell.
    pub cell: usize,
    /// Normal distance from the cell centre to the wall, m.
    pub y_m: f64,
}

/// What a wall function gives for one wall face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallValues {
    /// `y* = C_mu^(1/4) sqrt(k) y / nu`.
    pub y_star: f64,
    /// Effective wall viscosity for the momentum flux, Pa s.
    pub mu_wall: f64,
    /// Production of k in the wall cell per unit volume, W/m^3 (per unit density: times rho).
    pub production: f64,
    /// The value the model's last field (its length-scale one) is fixed to in the wall cell
    /// (k-epsilon: epsilon, m^2/s^3; k-omega SST: omega, 1/s).
    pub fixed: f64,
}

/// Length-weighted wall production and fixed value of each wall cell, `(cell, G, fixed)`: a
/// cell with several wall faces (a corner) takes their mean weighted by face length.
pub fn wall_cells(
    mesh: &crate::fvmesh::FvMesh,
    walls: &[WallFace],
    values: &[WallValues],
) -> Vec<(usize, f64, f64)> {
    let mut acc: std::collections::BTreeMap<usize, (f64, f64, f64)> = Default::default();
    for (w, v) in walls.iter().zip(values) {
        let a = mesh.mesh.face_length[w.face];
        let e = acc.entry(w.cell).or_insert((0.0, 0.0, 0.0));
        e.0 += a * v.production;
        e.1 += a * v.fixed;
        e.2 += a;
    }
    acc.into_iter()
        .map(|(c, (g, x, a))| (c, g / a, x / a))
        .collect()
}

impl WallFunction {
    /// The laminar-sublayer edge `y*_lam`: the root of `y = ln(E y) / kappa` (fixed-point).
    pub fn y_star_laminar(&self) -> f64 {
        let mut y = 11.0;
        for _ in 0..50 {
            y = (self.e * y).ln() / self.kappa;
        }
        y
    }

    /// Wall values for a cell with turbulence energy `k` (m^2/s^2) and tangential speed relative
    /// to the wall `du_t` (m/s), at distance `y` (m), density `rho` and viscosity `mu`.
    pub fn evaluate(&self, k: f64, du_t: f64, y: f64, rho: f64, mu: f64) -> WallValues {
        self.evaluate_with_edge(self.y_star_laminar(), k, du_t, y, rho, mu)
    }

    /// [`WallFunction::evaluate`] with the sublayer edge `y_star_lam` computed once by the caller
    /// (it is a 50-step fixed point: per wall face and iteration it cost 7 % of a k-epsilon run).
    pub fn evaluate_with_edge(
        &self,
        y_star_lam: f64,
        k: f64,
        du_t: f64,
        y: f64,
        rho: f64,
        mu: f64,
    ) -> WallValues {
        let nu = mu / rho;
        let u_star = self.c_mu.powf(0.25) * k.max(0.0).sqrt();
        let y_star = u_star * y / nu;
        let mu_wall = if y_star > y_star_lam {
            mu * y_star * self.kappa / (self.e * y_star).ln()
        } else {
            mu
        };
        let tau_w = mu_wall * du_t.abs() / y;
        WallValues {
            y_star,
            mu_wall,
            production: tau_w * u_star / (self.kappa * y),
            fixed: self.c_mu.powf(0.75) * k.max(0.0).powf(1.5) / (self.kappa * y),
        }
    }

    /// `y+` of Spalding's law at `u+`:
    /// `y+ = u+ + (1/E) [exp(kappa u+) - 1 - kappa u+ - (kappa u+)^2/2 - (kappa u+)^3/6]`.
    pub fn spalding_y_plus(&self, u_plus: f64) -> f64 {
        let ku = self.kappa * u_plus;
        u_plus + (ku.exp() - 1.0 - ku - ku * ku / 2.0 - ku * ku * ku / 6.0) / self.e
    }

    /// The friction velocity (m/s) at which Spalding's law holds for a cell at distance `y` (m)
    /// from the wall moving at `du` (m/s) relative to it, kinematic viscosity `nu` (m^2/s).
    /// Newton's method on `F(u_tau) = y+(u+) - y u_tau / nu` with `u+ = du / u_tau`, as
    /// OpenFOAM's `nutUSpaldingWallFunction` (`kappa u+` capped at 50), kept inside a bracket
    /// that starts from the laminar `u_tau = sqrt(nu du / y)` (where `F >= 0`), to 1e-12.
    pub fn spalding_u_tau(&self, du: f64, y: f64, nu: f64) -> f64 {
        let du = du.abs();
        if du == 0.0 {
            return 0.0;
        }
        let cap = 50.0 / self.kappa;
        // F and dF/du_tau: dy+/du+ = 1 + (exp(kappa u+) - 1 - kappa u+ - (kappa u+)^2/2) / E.
        let f = |u_tau: f64| {
            let u_plus = du / u_tau;
            if u_plus >= cap {
                return (self.spalding_y_plus(cap) - y * u_tau / nu, -y / nu);
            }
            let ku = self.kappa * u_plus;
            let dy_du = 1.0 + self.kappa * (ku.exp_m1() - ku - 0.5 * ku * ku) / self.e;
            (
                self.spalding_y_plus(u_plus) - y * u_tau / nu,
                -dy_du * u_plus / u_tau - y / nu,
            )
        };
        // F falls with u_tau (u+ falls, y+ rises): the root is bracketed by the laminar value
        // and the first value where F < 0, found by doubling.
        let mut lo = (nu * du / y).sqrt();
        let mut hi = 2.0 * lo;
        while f(hi).0 > 0.0 {
            lo = hi;
            hi *= 2.0;
        }
        let mut u = 0.5 * (lo + hi);
        for _ in 0..100 {
            let (fu, slope) = f(u);
            if fu > 0.0 {
                lo = u;
            } else {
                hi = u;
            }
            let newton = u - fu / slope;
            let next = if newton > lo && newton < hi && slope < 0.0 {
                newton
            } else {
                0.5 * (lo + hi)
            };
            // Newton's step or the bracket below the tolerance: Newton alone moves one bracket
            // end only, so the bracket need not close where Newton has converged.
            let converged = (next - u).abs() <= 1e-12 * u || hi - lo <= 1e-12 * u;
            u = next;
            if converged {
                break;
            }
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laminar_edge_is_where_the_linear_and_log_laws_meet() {
        let w = WallFunction::default();
        let y = w.y_star_laminar();
        assert!((y - (w.e * y).ln() / w.kappa).abs() < 1e-10);
        assert!((y - 11.53).abs() < 0.01, "{y}");
    }

    #[test]
    fn wall_values_are_continuous_across_the_sublayer_edge() {
        let w = WallFunction::default();
        let (rho, mu, k, du) = (1000.0, 1e-3, 0.01f64, 1.0);
        let u_star = w.c_mu.powf(0.25) * k.sqrt();
        let y_edge = w.y_star_laminar() * mu / (rho * u_star);
        let below = w.evaluate(k, du, y_edge * (1.0 - 1e-9), rho, mu);
        let above = w.evaluate(k, du, y_edge * (1.0 + 1e-9), rho, mu);
        for (a, b) in [
            (below.mu_wall, above.mu_wall),
            (below.production, above.production),
            (below.fixed, above.fixed),
        ] {
            assert!((a / b - 1.0).abs() < 1e-6, "{a} vs {b}");
        }
    }

    #[test]
    fn wall_shear_reproduces_the_log_law_in_equilibrium() {
        // In equilibrium u_tau = C_mu^(1/4) sqrt(k); a cell at y+ = 50 moving at the log-law speed
        // u = u_tau ln(E y+)/kappa must see tau_w = rho u_tau^2.
        let w = WallFunction::default();
        let (rho, mu, u_tau) = (1000.0, 1e-3, 0.05);
        let k = u_tau * u_tau / w.c_mu.sqrt();
        let y = 50.0 * mu / (rho * u_tau);
        let u = u_tau * (w.e * 50.0).ln() / w.kappa;
        let v = w.evaluate(k, u, y, rho, mu);
        let tau = v.mu_wall * u / y;
        assert!((tau / (rho * u_tau * u_tau) - 1.0).abs() < 1e-12, "{tau}");
        assert!((v.y_star - 50.0).abs() < 1e-9);
        // Local equilibrium: production equals dissipation, rho epsilon = P.
        assert!((v.production / (rho * v.fixed) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn spaldings_law_is_the_linear_law_near_the_wall_and_the_log_law_far_from_it() {
        let w = WallFunction::default();
        // Viscous sublayer: y+ = u+ to within the series' (kappa u+)^4 / 24 E.
        for u_plus in [0.1f64, 1.0, 2.0] {
            let y = w.spalding_y_plus(u_plus);
            let fourth = (w.kappa * u_plus).powi(4) / 24.0 / w.e;
            assert!((y - u_plus - fourth).abs() <= 0.2 * fourth, "{u_plus}: {y}");
        }
        // Log layer: u+ within 1.5 % of ln(E y+) / kappa at y+ = 100-1000 (the series' terms
        // fall behind the exponential: 1.1 % at y+ = 100 by hand, 0.3 % at 300).
        for y_plus in [100.0f64, 300.0, 1000.0] {
            let log = (w.e * y_plus).ln() / w.kappa;
            let u = u_plus_at(&w, y_plus);
            assert!((u / log - 1.0).abs() < 0.015, "{y_plus}: {u} vs {log}");
        }
    }

    /// u+ at `y_plus` on Spalding's law, by bisection on the (monotone) law itself.
    fn u_plus_at(w: &WallFunction, y_plus: f64) -> f64 {
        let (mut a, mut b) = (0.0, 60.0);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if w.spalding_y_plus(m) < y_plus {
                a = m
            } else {
                b = m
            }
        }
        0.5 * (a + b)
    }

    #[test]
    fn the_friction_velocity_inverts_spaldings_law() {
        // Put a cell at a chosen y+ on Spalding's law and recover u_tau from (u, y).
        let w = WallFunction::default();
        let (nu, u_tau) = (1e-6, 0.05);
        for y_plus in [0.5f64, 3.0, 11.0, 40.0, 300.0] {
            let (y, u) = (y_plus * nu / u_tau, u_plus_at(&w, y_plus) * u_tau);
            let found = w.spalding_u_tau(u, y, nu);
            assert!((found / u_tau - 1.0).abs() < 1e-9, "y+ {y_plus}: {found}");
        }
        assert_eq!(w.spalding_u_tau(0.0, 1e-3, nu), 0.0);
    }
}
