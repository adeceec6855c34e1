//! Turbulence closures. Laminar flow is the trivial closure (no model: `mu_eff = mu`); the
//! standard k-epsilon model with log-law wall functions is [`k_epsilon::KEpsilon`].

pub mod k_epsilon;
pub mod wall_functions;

pub use k_epsilon::{KEpsilon, KEpsilonConstants, KEpsilonState, TurbulenceTime};
pub use wall_functions::{WallFace, WallFunction};

/// Inlet turbulence from an intensity `i` (fraction) and a length scale `l` (m) at bulk speed `u`:
/// `k = 3/2 (i u)^2`, `epsilon = C_mu^(3/4) k^(3/2) / l` (m^2/s^2, m^2/s^3).
pub fn inlet_turbulence(u_m_s: f64, intensity: f64, length_scale_m: f64, c_mu: f64) -> [f64; 2] {
    let k = 1.5 * (intensity * u_m_s).powi(2);
    let eps = c_mu.powf(0.75) * k.powf(1.5) / length_scale_m;
    [k, eps]
}
