//! The port as the absorber's damper *and* tuning mass from oscillating-flow CFD.
//!
//! A periodic solve at frequency `F` and relative displacement amplitude `X` gives the
//! equivalent damping `c_eq(X, F)` and the port fluid's equivalent length `L_eq(X, F)` (the part
//! of the port force in phase with the relative acceleration, as the lever's `m_B = rho A_d L_eq`).
//! A rectangular grid of such points (every frequency at every amplitude) is interpolated
//! bilinearly in `(ln F, ln X)`: `ln c_eq` (a quadratic damper's `c_eq ~ X F` and a laminar one's
//! constant are both exact; a grid holding `c_eq = 0` is interpolated in `c_eq` itself) and
//! `L_eq` (which varies by a few per cent); outside the grid the nearest edge value is used and
//! flagged, never extrapolated. At a sweep
//! frequency `f` and velocity amplitude `V` across the damper the amplitude is `X = V / (2 pi f)`.

use std::f64::consts::PI;

use crate::damping::{AmplitudeDamper, DamperState};
use crate::error::DynamicsError;
use crate::hydraulic::HydraulicPort;
use crate::interp::TableRange;

/// One periodic solve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OscillationPoint {
    /// Drive frequency, Hz.
    pub frequency_hz: f64,
    /// Relative displacement amplitude, m.
    pub amplitude_m: f64,
    /// Equivalent damping, N s/m.
    pub c_eq_n_s_m: f64,
    /// Equivalent length of the port fluid, m.
    pub equivalent_length_m: f64,
}

/// The map `c_eq(X, F)`, `L_eq(X, F)` on a rectangular grid, with the port it belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct OscillationMap {
    frequencies_hz: Vec<f64>,
    amplitudes_m: Vec<f64>,
    /// `c[i][j]` at frequency `i`, amplitude `j` (its logarithm when `log_c`).
    c_eq: Vec<Vec<f64>>,
    log_c: bool,
    l_eq: Vec<Vec<f64>>,
    port: HydraulicPort,
}

fn distinct(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs());
    v
}

impl OscillationMap {
    /// A map from `points` covering every (frequency, amplitude) pair of their distinct values
    /// once, all positive and finite, with `L_eq > 0` and `c_eq >= 0`.
    pub fn new(points: &[OscillationPoint], port: HydraulicPort) -> Result<Self, DynamicsError> {
        port.validate()?;
        for (i, p) in points.iter().enumerate() {
            let ok = p.frequency_hz.is_finite()
                && p.frequency_hz > 0.0
                && p.amplitude_m.is_finite()
                && p.amplitude_m > 0.0
                && p.c_eq_n_s_m.is_finite()
                && p.c_eq_n_s_m >= 0.0
                && p.equivalent_length_m.is_finite()
                && p.equivalent_length_m > 0.0;
            if !ok {
                return Err(DynamicsError::range(
                    &format!("points[{i}]"),
                    format!("{p:?}"),
                    "frequency, amplitude and L_eq must be finite and > 0, c_eq finite and >= 0",
                ));
            }
        }
        let frequencies_hz = distinct(points.iter().map(|p| p.frequency_hz).collect());
        let amplitudes_m = distinct(points.iter().map(|p| p.amplitude_m).collect());
        let mut c_eq = vec![vec![f64::NAN; amplitudes_m.len()]; frequencies_hz.len()];
        let mut l_eq = c_eq.clone();
        let index = |v: &[f64], x: f64| v.iter().position(|&y| (y - x).abs() <= 1e-9 * x.abs());
        for p in points {
            let (Some(i), Some(j)) = (
                index(&frequencies_hz, p.frequency_hz),
                index(&amplitudes_m, p.amplitude_m),
            ) else {
                unreachable!("every point's values are among the distinct ones");
            };
            if !c_eq[i][j].is_nan() {
                return Err(DynamicsError::range(
                    "points",
                    format!("{} Hz, {} m twice", p.frequency_hz, p.amplitude_m),
                    "must hold each (frequency, amplitude) once",
                ));
            }
            c_eq[i][j] = p.c_eq_n_s_m;
            l_eq[i][j] = p.equivalent_length_m;
        }
        for (i, row) in c_eq.iter().enumerate() {
            if let Some(j) = row.iter().position(|c| c.is_nan()) {
                return Err(DynamicsError::range(
                    "points",
                    format!(
                        "no point at {} Hz, {} m",
                        frequencies_hz[i], amplitudes_m[j]
                    ),
                    "must cover every frequency at every amplitude (a rectangular grid)",
                ));
            }
        }
        let log_c = c_eq.iter().flatten().all(|&c| c > 0.0);
        if log_c {
            c_eq.iter_mut().flatten().for_each(|c| *c = c.ln());
        }
        Ok(OscillationMap {
            frequencies_hz,
            amplitudes_m,
            c_eq,
            log_c,
            l_eq,
            port,
        })
    }

    /// The port the map belongs to.
    pub fn port(&self) -> &HydraulicPort {
        &self.port
    }

    /// `(c_eq, L_eq, range)` at frequency `f` (Hz) and amplitude `x` (m): bilinear in
    /// `(ln F, ln X)`, clamped to the grid; the range flags the amplitude (or, inside it in
    /// amplitude, the frequency) outside the grid.
    pub fn at(&self, frequency_hz: f64, amplitude_m: f64) -> (f64, f64, TableRange) {
        let (i, s, rf) = bracket(&self.frequencies_hz, frequency_hz);
        let (j, t, rx) = bracket(&self.amplitudes_m, amplitude_m);
        let blend = |m: &[Vec<f64>]| {
            let row = |i: usize| m[i][j] + t * (m[i][(j + 1).min(m[i].len() - 1)] - m[i][j]);
            let a = row(i);
            let b = row((i + 1).min(m.len() - 1));
            a + s * (b - a)
        };
        let range = if rx.is_outside() { rx } else { rf };
        let c = blend(&self.c_eq);
        let c = if self.log_c { c.exp() } else { c };
        (c, blend(&self.l_eq), range)
    }
}

/// Index `i`, weight `s` in `[0, 1]` towards `i + 1` in `ln` of the sorted `v`, and the range.
fn bracket(v: &[f64], x: f64) -> (usize, f64, TableRange) {
    let n = v.len();
    let range = TableRange::classify(x, v[0], v[n - 1]);
    if n == 1 || x <= v[0] {
        return (0, 0.0, range);
    }
    if x >= v[n - 1] {
        return (n - 2, 1.0, range);
    }
    let i = v.partition_point(|&y| y <= x).clamp(1, n - 1) - 1;
    let s = (x / v[i]).ln() / (v[i + 1] / v[i]).ln();
    (i, s, range)
}

impl AmplitudeDamper for OscillationMap {
    fn state(&self, velocity_amplitude_m_s: f64, frequency_hz: f64) -> DamperState {
        let x = velocity_amplitude_m_s.abs() / (2.0 * PI * frequency_hz.max(1e-300));
        let (c, l, range) = self.at(frequency_hz, x);
        DamperState {
            damping_n_s_m: c.max(0.0),
            range,
            port_mass_kg: Some(self.port.density_kg_m3 * self.port.port_area_m2() * l),
        }
    }

    fn speed_range_m_s(&self, frequency_hz: f64) -> (f64, f64) {
        let w = 2.0 * PI * frequency_hz;
        (
            w * self.amplitudes_m[0],
            w * self.amplitudes_m[self.amplitudes_m.len() - 1],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn port() -> HydraulicPort {
        HydraulicPort {
            reservoir_diameter_m: 0.16,
            port_diameter_m: 0.022,
            port_length_m: 0.205,
            density_kg_m3: 1000.0,
        }
    }

    /// c = 3 F^0.5 X^0.25, L = 0.2 + 0.01 ln(X / 1e-4): the interpolation of ln c and L in
    /// (ln F, ln X) reproduces both exactly between the grid lines.
    fn map() -> OscillationMap {
        let mut points = Vec::new();
        for f in [5.0, 10.0, 20.0, 40.0] {
            for x in [1e-4, 1e-3, 1e-2] {
                points.push(OscillationPoint {
                    frequency_hz: f,
                    amplitude_m: x,
                    c_eq_n_s_m: 3.0 * f64::sqrt(f) * x.powf(0.25),
                    equivalent_length_m: 0.2 + 0.01 * (x / 1e-4).ln(),
                });
            }
        }
        OscillationMap::new(&points, port()).unwrap()
    }

    #[test]
    fn interpolation_in_logarithms_reproduces_power_laws_between_the_grid_lines() {
        let m = map();
        let (f, x) = (14.0, 3.7e-4);
        let (c, l, range) = m.at(f, x);
        assert_eq!(range, TableRange::Inside);
        assert!((c / (3.0 * f.sqrt() * x.powf(0.25)) - 1.0).abs() < 1e-12);
        assert!((l - (0.2 + 0.01 * (x / 1e-4).ln())).abs() < 1e-12);
    }

    #[test]
    fn outside_the_grid_the_edge_value_is_used_and_flagged() {
        let m = map();
        let (c, _, range) = m.at(20.0, 1e-1);
        assert_eq!(range, TableRange::Above);
        assert!((c - 3.0 * 20f64.sqrt() * 1e-2f64.powf(0.25)).abs() < 1e-12);
        let (_, _, range) = m.at(2.0, 1e-3);
        assert_eq!(range, TableRange::Below);
    }

    #[test]
    fn the_damper_state_is_the_map_at_the_displacement_amplitude() {
        let m = map();
        let (f, x) = (10.0, 1e-3);
        let s = m.state(2.0 * PI * f * x, f);
        assert!((s.damping_n_s_m - 3.0 * f.sqrt() * x.powf(0.25)).abs() < 1e-9);
        let l = 0.2 + 0.01 * 10f64.ln();
        let mass = 1000.0 * port().port_area_m2() * l;
        assert!((s.port_mass_kg.unwrap() / mass - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_grid_with_a_hole_is_refused() {
        let mut points = Vec::new();
        for f in [5.0, 10.0] {
            for x in [1e-4, 1e-3] {
                points.push(OscillationPoint {
                    frequency_hz: f,
                    amplitude_m: x,
                    c_eq_n_s_m: 1.0,
                    equivalent_length_m: 0.2,
                });
            }
        }
        points.pop();
        assert!(OscillationMap::new(&points, port()).is_err());
    }
}
