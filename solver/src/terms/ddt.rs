//! `fvm::ddt(rho, psi)`: the implicit time derivative, `rho V (c_0 psi^(n+1) + c_1 psi^n + c_2
//! psi^(n-1)) / dt` per cell, with the backward-difference coefficients of the scheme.
//!
//! The step may differ per cell: a pseudo-transient (local time stepping) solve sets it from a
//! Courant number and the cell's own exchange rate, a time-accurate one uses one `dt` everywhere.

/// Backward-difference formula of the time derivative.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeScheme {
    /// First-order implicit Euler: `(psi^(n+1) - psi^n) / dt`.
    Euler,
    /// Second-order backward differencing (BDF2, constant step):
    /// `(3/2 psi^(n+1) - 2 psi^n + 1/2 psi^(n-1)) / dt`.
    Backward,
}

impl TimeScheme {
    /// `[c_0, c_1, c_2]` of `psi^(n+1)`, `psi^n`, `psi^(n-1)`.
    pub fn coefficients(self) -> [f64; 3] {
        match self {
            TimeScheme::Euler => [1.0, -1.0, 0.0],
            TimeScheme::Backward => [1.5, -2.0, 0.5],
        }
    }
}

/// Adds the time derivative to one equation: `diag += c_0 rate`, `source -= rate (c_1 psi^n +
/// c_2 psi^(n-1))`, with `rate = rho V / dt` per cell (kg/s per radian). `old` holds `psi^n`
/// and, for the backward scheme, `psi^(n-1)`.
pub fn ddt(
    diag: &mut [f64],
    source: &mut [f64],
    rate: &[f64],
    scheme: TimeScheme,
    old: [&[f64]; 2],
) {
    let [c0, c1, c2] = scheme.coefficients();
    for i in 0..diag.len() {
        diag[i] += c0 * rate[i];
        let previous = c1 * old[0][i] + if c2 != 0.0 { c2 * old[1][i] } else { 0.0 };
        source[i] -= rate[i] * previous;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_schemes_differentiate_a_quadratic_in_time_to_their_order() {
        // psi(t) = t^2: Euler's difference is the derivative at the new time minus dt (first
        // order); BDF2's is exact for any quadratic. The equation `a psi = b` read as
        // `ddt(psi) = 0` with `rate = 1 / dt` gives `c_0 psi^(n+1) = -(c_1 psi^n + c_2 psi^(n-1))`.
        let dt = 0.1;
        let t = 1.0;
        let psi = |t: f64| t * t;
        for (scheme, expected) in [
            (TimeScheme::Euler, 2.0 * t - dt),
            (TimeScheme::Backward, 2.0 * t),
        ] {
            let (mut diag, mut source) = (vec![0.0], vec![0.0]);
            ddt(
                &mut diag,
                &mut source,
                &[1.0 / dt],
                scheme,
                [&[psi(t - dt)], &[psi(t - 2.0 * dt)]],
            );
            // The discrete derivative at t: (diag psi(t) - source).
            let derivative = diag[0] * psi(t) - source[0];
            assert!(
                (derivative - expected).abs() < 1e-12,
                "{scheme:?}: {derivative} against {expected}"
            );
        }
    }
}
