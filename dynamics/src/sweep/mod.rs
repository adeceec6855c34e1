//! A full FRF sweep of an absorber system, ready for the CLI to write out.
//!
//! At each frequency of a linear grid the system is solved for the force `F_0` on DOF 0:
//!
//! - with a measured spring, the absorber spring is `k(f) (1 + i eta(f))` ([`SpringTable::at`]);
//! - with a port damper, the absorber damper is the self-consistent `c_eq(V)`
//!   ([`crate::nonlinear`]), warm-started from the previous frequency; otherwise the system's own
//!   linear `c` is used.
//!
//! It records `alpha_i1 = X_i / F_0` for every DOF and the force transmissibility `F_o / F_0`
//! (magnitude, phase), and summarises: natural frequencies (with a measured spring each mode solves
//! `f = f_n(k(f))`), the isolation frequency (likewise `f = f_a(k(f))`), the notch (the interior local
//! minimum of `|F_o / F_0|` nearest `f_a`, or the deepest one) with what sets its floor, and the
//! resonance peaks (interior local maxima of each `|alpha_i1|`).
//!
//! At the notch the transmissibility numerator is `k' + w^2 mu + i (k'' + w c)`: its real part
//! vanishes at `f_a`, so the floor is set by the spring's loss `k'' = eta k'` or the port's `w c`,
//! whichever is larger ([`NotchFloor`]).
//!
//! The result types live in `result.rs`, the post-processing (modes, notch, peaks, warnings) in
//! `summary.rs`.

use std::f64::consts::PI;

use nalgebra::DVector;
use serde::Serialize;

use crate::absorber::AbsorberSystem;
use crate::damping::AmplitudeDamper;
use crate::error::DynamicsError;
use crate::frf::{foundation_force_n, response};
use crate::interp::TableRange;
use crate::model::C64;
use crate::nonlinear::{damper_displacement_m, iterate_damper, IterationSettings};
use crate::spring::SpringTable;

mod result;
mod summary;

pub use result::{
    FrfSweep, Notch, NotchFloor, OutsideTable, Peak, PointFailure, ResponseCurve, SweepWarning,
};

/// Linearly spaced frequencies `start, ..., stop` (`points >= 2`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrequencyGrid {
    /// First frequency (>= 0).
    pub start_hz: f64,
    /// Last frequency (> start).
    pub stop_hz: f64,
    /// Number of frequencies (>= 2).
    pub points: usize,
}

impl FrequencyGrid {
    /// Check the ranges, naming the `frequency.*` keys.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        if !(self.start_hz.is_finite() && self.start_hz >= 0.0) {
            return Err(DynamicsError::range(
                "frequency.start_hz",
                self.start_hz,
                "must be finite and >= 0",
            ));
        }
        if !(self.stop_hz.is_finite()
            && self.stop_hz > self.start_hz
            && self.stop_hz <= MAX_FREQUENCY_HZ)
        {
            let allowed = format!(
                "must be finite, > frequency.start_hz = {} and at most {MAX_FREQUENCY_HZ:e}",
                self.start_hz
            );
            return Err(DynamicsError::range(
                "frequency.stop_hz",
                self.stop_hz,
                &allowed,
            ));
        }
        if !(2..=MAX_FREQUENCY_POINTS).contains(&self.points) {
            return Err(DynamicsError::range(
                "frequency.points",
                self.points,
                &format!("must be in [2, {MAX_FREQUENCY_POINTS}]"),
            ));
        }
        Ok(())
    }

    /// The frequencies.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        let step = (self.stop_hz - self.start_hz) / (self.points.max(2) - 1) as f64;
        (0..self.points)
            .map(|i| self.start_hz + step * i as f64)
            .collect()
    }
}

/// Highest frequency of a sweep, Hz: an absorber's band ends far below 1 MHz.
pub const MAX_FREQUENCY_HZ: f64 = 1e6;

/// Most frequencies of one sweep: a 1 mHz step over 100 Hz, finer than any notch of a damped
/// absorber needs; the frf.csv of this many rows is about 30 MB.
pub const MAX_FREQUENCY_POINTS: usize = 100_000;

/// What to include in a sweep besides the system itself.
#[derive(Debug, Clone, Copy)]
pub struct SweepOptions<'a> {
    /// Force amplitude `F_0` on DOF 0 (N); matters only with a nonlinear damper.
    pub force_amplitude_n: f64,
    /// Measured absorber spring replacing the absorber's `k`.
    pub spring: Option<&'a SpringTable>,
    /// Port damper replacing the absorber's `c` (from oscillating flow, also the lever's `m_B`).
    pub damper: Option<&'a dyn AmplitudeDamper>,
    /// Fixed-point controls for the damper.
    pub iteration: IterationSettings,
}

impl SweepOptions<'_> {
    /// The system as given (linear, constant stiffness), force `F_0`.
    pub fn linear(force_amplitude_n: f64) -> Self {
        SweepOptions {
            force_amplitude_n,
            spring: None,
            damper: None,
            iteration: IterationSettings::default(),
        }
    }
}

/// Sweep `system` over `grid` (see module docs).
pub fn frf_sweep(
    system: &AbsorberSystem,
    grid: &FrequencyGrid,
    options: &SweepOptions,
) -> Result<FrfSweep, DynamicsError> {
    grid.validate()?;
    if !options.force_amplitude_n.is_finite() || options.force_amplitude_n <= 0.0 {
        return Err(DynamicsError::range(
            "frequency.force_amplitude_n",
            options.force_amplitude_n,
            "must be finite and > 0",
        ));
    }
    options.iteration.validate()?;
    let f0 = options.force_amplitude_n;
    let n = system.system().dof_count();
    let element = system.system().absorber_element();
    let freqs = grid.frequencies_hz();
    let mut out = FrfSweep {
        frequency_hz: freqs.clone(),
        receptance: vec![ResponseCurve::default(); n],
        force_transmissibility: ResponseCurve::default(),
        absorber_damping_n_s_m: Vec::with_capacity(freqs.len()),
        port_mass_kg: Vec::with_capacity(freqs.len()),
        absorber_stiffness_n_m: Vec::with_capacity(freqs.len()),
        absorber_loss_factor: Vec::with_capacity(freqs.len()),
        damper_velocity_amplitude_m_s: Vec::with_capacity(freqs.len()),
        damper_range: Vec::with_capacity(freqs.len()),
        spring_range: Vec::with_capacity(freqs.len()),
        spring_table_range_hz: None,
        isolation_on_extrapolated_spring: false,
        notch_on_extrapolated_spring: false,
        damper_iterations: Vec::with_capacity(freqs.len()),
        natural_frequencies_hz: Vec::new(),
        isolation_frequency_hz: None,
        notch: None,
        peaks: Vec::new(),
        failures: Vec::new(),
        warnings: Vec::new(),
    };
    let mut force = DVector::zeros(n);
    force[0] = C64::new(f0, 0.0);
    let mut warm: Option<f64> = None;
    for &f in &freqs {
        let omega = 2.0 * PI * f;
        let mut sys = system.clone();
        let mut spring_range = TableRange::Inside;
        if let Some(spring) = options.spring {
            let sample = spring.at(f);
            spring_range = sample.range;
            sys = sys.with_complex_stiffness(element, sample.complex_stiffness_n_m())?;
        }
        let k = sys.absorber_stiffness_n_m();
        let mut c = sys.absorber_damping_n_s_m();
        let mut port_mass = sys.lever().mass_kg;
        let mut range = TableRange::Inside;
        let mut iterations = 0;
        let solved: Result<DVector<C64>, DynamicsError> = match options.damper {
            Some(damper) => match iterate_damper(&sys, f, f0, damper, &options.iteration, warm) {
                Ok(s) => {
                    c = s.damping_n_s_m;
                    port_mass = s.port_mass_kg;
                    range = s.range;
                    iterations = s.iterations;
                    if s.converged {
                        warm = Some(s.velocity_amplitude_m_s);
                    } else {
                        let error = DynamicsError::NotConverged {
                            frequency_hz: f,
                            iterations: s.iterations,
                            velocity_amplitude_m_s: s.velocity_amplitude_m_s,
                            relative_change: s.relative_change,
                        };
                        out.failures.push(failure(f, error));
                    }
                    Ok(s.response_m)
                }
                Err(e) => Err(e),
            },
            None => sys.model().and_then(|m| response(&m, omega, &force)),
        };
        let x = match solved {
            Ok(x) => x,
            Err(e) => {
                out.failures.push(failure(f, e));
                DVector::from_element(n, C64::new(f64::NAN, f64::NAN))
            }
        };
        let model = sys
            .with_damping(element, c)?
            .with_lever_mass(port_mass)?
            .model()?;
        for (i, curve) in out.receptance.iter_mut().enumerate() {
            curve.push(x[i] / f0);
        }
        out.force_transmissibility
            .push(foundation_force_n(&model, omega, &x) / f0);
        out.absorber_damping_n_s_m.push(c);
        out.port_mass_kg.push(port_mass);
        out.absorber_stiffness_n_m.push(k.re);
        out.absorber_loss_factor
            .push(if k.re > 0.0 { k.im / k.re } else { 0.0 });
        out.damper_velocity_amplitude_m_s
            .push(omega * damper_displacement_m(system, &x).norm());
        out.damper_range.push(range);
        out.spring_range.push(spring_range);
        out.damper_iterations.push(iterations);
    }
    summary::summarise(system, options, &mut out)?;
    Ok(out)
}

fn failure(frequency_hz: f64, error: DynamicsError) -> PointFailure {
    PointFailure {
        frequency_hz,
        message: error.to_string(),
        error,
    }
}
