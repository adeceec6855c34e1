//! The port as the absorber's damper: the CFD table, its force law and equivalent damping.
//!
//! - [`table`]: the CSV table of CFD runs (velocity, pressure drops, force, damping, converged);
//! - [`law`]: the force law `F(v) = c_lin v + c_quad v|v|` fitted by least squares;
//! - [`equivalent`]: the amplitude-dependent equivalent damping `c_eq(V)` (describing function,
//!   energy integral of the table, or the seed's direct look-up) used by [`crate::nonlinear`];
//! - [`oscillating`]: `c_eq(X, F)` and the port fluid's `L_eq(X, F)` from oscillating-flow CFD.
//!
//! Either kind is an [`AmplitudeDamper`]: at a velocity amplitude and frequency it gives the
//! linear damping and, from oscillating flow, the port fluid's mass that the lever carries.

pub mod equivalent;
pub mod law;
pub mod oscillating;
pub mod table;

use crate::interp::TableRange;

/// The damper at one velocity amplitude and frequency.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DamperState {
    /// `c_eq` (>= 0), N s/m.
    pub damping_n_s_m: f64,
    /// The amplitude against the data's range.
    pub range: TableRange,
    /// The port fluid's mass `m_B` the lever carries, kg, when the data give it (`None`: the
    /// system's own lever).
    pub port_mass_kg: Option<f64>,
}

/// An amplitude- (and frequency-) dependent port damper.
pub trait AmplitudeDamper: std::fmt::Debug + Sync {
    /// The damper at velocity amplitude `V` (m/s) and frequency (Hz).
    fn state(&self, velocity_amplitude_m_s: f64, frequency_hz: f64) -> DamperState;
    /// The velocity amplitudes the data cover at a frequency, m/s.
    fn speed_range_m_s(&self, frequency_hz: f64) -> (f64, f64);
}

impl AmplitudeDamper for PortDamper {
    fn state(&self, velocity_amplitude_m_s: f64, _frequency_hz: f64) -> DamperState {
        let eq = self.equivalent(velocity_amplitude_m_s);
        DamperState {
            damping_n_s_m: eq.damping_n_s_m,
            range: eq.range,
            port_mass_kg: None,
        }
    }

    fn speed_range_m_s(&self, _frequency_hz: f64) -> (f64, f64) {
        self.table().speed_range_m_s()
    }
}

pub use equivalent::{DampingMethod, EquivalentDamping, PortDamper};
pub use law::{
    fit_force_law, DirectionAsymmetry, DirectionalFit, ForceLaw, ForceLawFit, ASYMMETRY_TOLERANCE,
    SYMMETRIC_R_SQUARED_MIN,
};
pub use oscillating::{OscillationMap, OscillationPoint};
pub use table::{DampingRow, DampingTable, SkippedRow, DAMPING_CSV_HEADER};
