//! Self-consistent steady response with the amplitude-dependent port damper.
//!
//! The absorber's damper (`c_1` in A, `c_2` in B and C; the system's own value is discarded) is
//! replaced by `c_eq(V)` of a [`PortDamper`], where `V = w |X_a - X_b|` is the velocity amplitude across it for the force
//! `F_0` on DOF 0. At each frequency the fixed point `V = g(V) = w |X_a - X_b|(c_eq(V))` is found
//! by relaxed iteration
//!
//! ```text
//! V_{k+1} = (1 - beta) V_k + beta g(V_k),     stop when |g(V_k) - V_k| <= tol max(g(V_k), V_k).
//! ```
//!
//! Near the notch a purely quadratic damper gives `g(V) ~ A / V`, so `g' = -1` at the fixed point
//! and `beta = 0.5` cancels the first-order error: the iteration converges fast exactly where an
//! unrelaxed one would oscillate forever.

use nalgebra::DVector;

use crate::absorber::AbsorberSystem;
use crate::damping::AmplitudeDamper;
use crate::error::DynamicsError;
use crate::frf::response;
use crate::interp::TableRange;
use crate::model::{Node, C64};

/// Controls of the fixed-point iteration.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct IterationSettings {
    /// Relaxation `beta` in (0, 1].
    pub relaxation: f64,
    /// Relative tolerance on the velocity amplitude.
    pub relative_tolerance: f64,
    /// Iteration cap.
    pub max_iterations: usize,
}

impl Default for IterationSettings {
    /// `beta = 0.5`, `tol = 1e-10`, 500 iterations.
    fn default() -> Self {
        IterationSettings {
            relaxation: 0.5,
            relative_tolerance: 1e-10,
            max_iterations: 500,
        }
    }
}

impl IterationSettings {
    /// Check `0 < beta <= 1`, `tol > 0`, at least one iteration.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        if !(self.relaxation > 0.0 && self.relaxation <= 1.0) {
            return Err(DynamicsError::range(
                "iteration.relaxation",
                self.relaxation,
                "must be in (0, 1]",
            ));
        }
        if !(self.relative_tolerance.is_finite() && self.relative_tolerance > 0.0) {
            return Err(DynamicsError::range(
                "iteration.relative_tolerance",
                self.relative_tolerance,
                "must be finite and > 0",
            ));
        }
        if self.max_iterations == 0 {
            return Err(DynamicsError::range(
                "iteration.max_iterations",
                0,
                "must be >= 1",
            ));
        }
        Ok(())
    }
}

/// The outcome of the iteration at one frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct DamperSolution {
    /// Excitation frequency.
    pub frequency_hz: f64,
    /// Velocity amplitude across the damper from the final response.
    pub velocity_amplitude_m_s: f64,
    /// `c_eq` used for the final response.
    pub damping_n_s_m: f64,
    /// The lever mass `m_B` used for the final response, kg.
    pub port_mass_kg: f64,
    /// The velocity amplitude against the table's range.
    pub range: TableRange,
    /// Iterations performed.
    pub iterations: usize,
    /// Last relative change `|g(V) - V| / max(g(V), V)`.
    pub relative_change: f64,
    /// Whether the tolerance was met.
    pub converged: bool,
    /// Displacement amplitudes `X` for the force `F_0` on DOF 0.
    pub response_m: DVector<C64>,
}

/// Relative displacement across the system's damper.
pub fn damper_displacement_m(system: &AbsorberSystem, x: &DVector<C64>) -> C64 {
    let at = |n: Node| match n {
        Node::Ground => C64::new(0.0, 0.0),
        Node::Dof(d) => x[d],
    };
    let (a, b) = system.system().damper_nodes();
    at(a) - at(b)
}

/// Iterate to the self-consistent damper at one frequency; a solution that missed the tolerance is
/// returned with `converged = false` (see [`solve_damper`] for an error instead).
///
/// `initial_velocity_m_s` seeds the iteration (e.g. the previous frequency of a sweep); the
/// default is the middle of the table's speed range.
pub fn iterate_damper(
    system: &AbsorberSystem,
    frequency_hz: f64,
    force_amplitude_n: f64,
    damper: &dyn AmplitudeDamper,
    settings: &IterationSettings,
    initial_velocity_m_s: Option<f64>,
) -> Result<DamperSolution, DynamicsError> {
    settings.validate()?;
    if !(frequency_hz.is_finite() && frequency_hz >= 0.0) {
        return Err(DynamicsError::range(
            "frequency_hz",
            frequency_hz,
            "must be finite and >= 0",
        ));
    }
    if !force_amplitude_n.is_finite() {
        return Err(DynamicsError::range(
            "force_amplitude_n",
            force_amplitude_n,
            "must be finite",
        ));
    }
    let omega = 2.0 * std::f64::consts::PI * frequency_hz;
    let element = system.system().absorber_element();
    let n = system.system().dof_count();
    let mut force = DVector::zeros(n);
    force[0] = C64::new(force_amplitude_n, 0.0);
    let (lo, hi) = damper.speed_range_m_s(frequency_hz);
    let mut v = initial_velocity_m_s
        .filter(|v| v.is_finite() && *v >= 0.0)
        .unwrap_or(0.5 * (lo + hi));
    let mut iterations = 0;
    loop {
        iterations += 1;
        let eq = damper.state(v, frequency_hz);
        let mut sys = system.clone().with_damping(element, eq.damping_n_s_m)?;
        if let Some(m) = eq.port_mass_kg {
            sys = sys.with_lever_mass(m)?;
        }
        let port_mass_kg = sys.lever().mass_kg;
        let model = sys.model()?;
        let x = response(&model, omega, &force)?;
        let g = omega * damper_displacement_m(system, &x).norm();
        let scale = g.max(v);
        let change = if scale > 0.0 {
            (g - v).abs() / scale
        } else {
            0.0
        };
        let converged = change <= settings.relative_tolerance || g == 0.0;
        if converged || iterations >= settings.max_iterations {
            return Ok(DamperSolution {
                frequency_hz,
                velocity_amplitude_m_s: g,
                damping_n_s_m: eq.damping_n_s_m,
                port_mass_kg,
                range: TableRange::classify(g, lo, hi),
                iterations,
                relative_change: change,
                converged,
                response_m: x,
            });
        }
        v = (1.0 - settings.relaxation) * v + settings.relaxation * g;
    }
}

/// As [`iterate_damper`], but a missed tolerance is [`DynamicsError::NotConverged`].
pub fn solve_damper(
    system: &AbsorberSystem,
    frequency_hz: f64,
    force_amplitude_n: f64,
    damper: &dyn AmplitudeDamper,
    settings: &IterationSettings,
    initial_velocity_m_s: Option<f64>,
) -> Result<DamperSolution, DynamicsError> {
    let s = iterate_damper(
        system,
        frequency_hz,
        force_amplitude_n,
        damper,
        settings,
        initial_velocity_m_s,
    )?;
    if s.converged {
        Ok(s)
    } else {
        Err(DynamicsError::NotConverged {
            frequency_hz,
            iterations: s.iterations,
            velocity_amplitude_m_s: s.velocity_amplitude_m_s,
            relative_change: s.relative_change,
        })
    }
}
