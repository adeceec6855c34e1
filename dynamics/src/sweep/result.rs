//! The result of [`super::frf_sweep`]: columnar curves and the summary found on them.

use serde::Serialize;

use crate::error::DynamicsError;
use crate::interp::TableRange;
use crate::model::C64;

/// Magnitude and phase along the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct ResponseCurve {
    /// `|H(f)|`.
    pub magnitude: Vec<f64>,
    /// `arg H(f)`, rad.
    pub phase_rad: Vec<f64>,
}

impl ResponseCurve {
    pub(crate) fn push(&mut self, z: C64) {
        self.magnitude.push(z.norm());
        self.phase_rad.push(z.arg());
    }
}

/// Which loss sets the notch floor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum NotchFloor {
    /// The spring's hysteretic loss `eta k`.
    Spring,
    /// The port's viscous `w c`.
    Damper,
}

/// The isolation notch found on the grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Notch {
    /// Grid index.
    pub index: usize,
    /// Its frequency.
    pub frequency_hz: f64,
    /// `|F_o / F_0|` there: the notch depth (floor).
    pub force_transmissibility: f64,
    /// `|alpha_11|` there.
    pub receptance_11_m_n: f64,
    /// Imaginary part of the absorber spring `eta k` (N/m).
    pub spring_loss_n_m: f64,
    /// The absorber damper's `w c` (N/m).
    pub damper_loss_n_m: f64,
    /// The larger of the two.
    pub floor: NotchFloor,
}

/// A local maximum of `|alpha_i1|`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// DOF `i` (0-based).
    pub dof: usize,
    /// Its frequency.
    pub frequency_hz: f64,
    /// `|alpha_i1|` (m/N).
    pub magnitude_m_n: f64,
}

/// A frequency at which no (converged) response was obtained.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointFailure {
    /// The frequency.
    pub frequency_hz: f64,
    /// What went wrong, in words.
    pub message: String,
    /// The typed error.
    #[serde(skip)]
    pub error: DynamicsError,
}

/// A damper velocity amplitude outside the damping table, with the table's end it passed (an
/// oscillating map's speed range moves with the frequency).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OutsideTable {
    /// The amplitude, m/s.
    pub amplitude_m_s: f64,
    /// Its frequency, Hz.
    pub frequency_hz: f64,
    /// The table's lowest (below) or highest (above) speed at that frequency, m/s.
    pub table_end_m_s: f64,
}

/// Conditions the caller should report.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub enum SweepWarning {
    /// The isolation frequency or the notch lies outside the measured spring's table, where its
    /// end values stand in for a stiffness nobody measured.
    ExtrapolatedSpring {
        /// "isolation frequency" or "notch".
        what: String,
        /// Its frequency, Hz.
        frequency_hz: f64,
        /// The spring table's frequency range, Hz.
        table_range_hz: (f64, f64),
    },
    /// Some frequencies lay outside the spring table (its end values were used).
    SpringOutOfRange {
        /// Number of such frequencies.
        points: usize,
        /// Lowest such frequency.
        first_hz: f64,
        /// Highest such frequency.
        last_hz: f64,
    },
    /// Some damper velocity amplitudes lay outside the damping table.
    DamperVelocityOutOfRange {
        /// Number of such frequencies.
        points: usize,
        /// Lowest such frequency.
        first_hz: f64,
        /// Highest such frequency.
        last_hz: f64,
        /// The smallest amplitude below the table's lowest speed, if any.
        below: Option<OutsideTable>,
        /// The largest amplitude above the table's highest speed, if any.
        above: Option<OutsideTable>,
        /// The table's covered speed range (at `last_hz` when it moves with the frequency).
        table_range_m_s: (f64, f64),
        /// Whether the table's speed range moves with the frequency (an oscillating map's).
        range_moves: bool,
    },
    /// The isolation frequency has no real root.
    NoIsolationFrequency {
        /// Why.
        message: String,
    },
    /// A frequency-dependent fixed point (mode or isolation with a measured spring) did not settle.
    FixedPointNotConverged {
        /// Which quantity.
        what: String,
    },
    /// The isolation frequency lies outside the swept frequencies.
    IsolationOutsideRange {
        /// The isolation frequency, Hz.
        isolation_hz: f64,
        /// First and last swept frequency, Hz.
        range_hz: (f64, f64),
    },
    /// The force transmissibility has no interior minimum in the swept range: no notch.
    NoNotch {
        /// First and last swept frequency, Hz.
        range_hz: (f64, f64),
    },
}

/// Everything a sweep computes, columnar over `frequency_hz`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrfSweep {
    /// The frequencies.
    pub frequency_hz: Vec<f64>,
    /// `alpha_i1 = X_i / F_0` for each DOF `i` (m/N).
    pub receptance: Vec<ResponseCurve>,
    /// `F_o / F_0`.
    pub force_transmissibility: ResponseCurve,
    /// The absorber damper used at each frequency.
    pub absorber_damping_n_s_m: Vec<f64>,
    /// The lever's mass `m_B` (the port fluid's) used at each frequency: the system's own, or
    /// `rho A_d L_eq` of an oscillating-flow map.
    pub port_mass_kg: Vec<f64>,
    /// The absorber's storage stiffness at each frequency.
    pub absorber_stiffness_n_m: Vec<f64>,
    /// The absorber's loss factor at each frequency.
    pub absorber_loss_factor: Vec<f64>,
    /// Velocity amplitude across the absorber damper for `F_0`.
    pub damper_velocity_amplitude_m_s: Vec<f64>,
    /// Damper amplitude against the damping table (Inside without a port damper).
    pub damper_range: Vec<TableRange>,
    /// Frequency against the spring table (Inside without a measured spring).
    pub spring_range: Vec<TableRange>,
    /// The measured spring's frequency range, Hz (`None` without a spring table).
    pub spring_table_range_hz: Option<(f64, f64)>,
    /// True when the isolation frequency lies outside the spring table.
    pub isolation_on_extrapolated_spring: bool,
    /// True when the notch lies outside the spring table.
    pub notch_on_extrapolated_spring: bool,
    /// Damper iterations per frequency (0 without a port damper).
    pub damper_iterations: Vec<usize>,
    /// Undamped natural frequencies, ascending.
    pub natural_frequencies_hz: Vec<f64>,
    /// Undamped isolation frequency `f_a`, if real.
    pub isolation_frequency_hz: Option<f64>,
    /// The isolation notch on the grid.
    pub notch: Option<Notch>,
    /// Resonance peaks of every `|alpha_i1|`.
    pub peaks: Vec<Peak>,
    /// Frequencies without a (converged) response; their values are the last iterate or NaN.
    pub failures: Vec<PointFailure>,
    /// Conditions to report.
    pub warnings: Vec<SweepWarning>,
}

impl std::fmt::Display for SweepWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SweepWarning::ExtrapolatedSpring {
                what,
                frequency_hz,
                table_range_hz: (lo, hi),
            } => write!(
                f,
                "the {what} ({frequency_hz:.3} Hz) rests on extrapolated spring data: it lies \
                 outside the spring table's {lo}-{hi} Hz, where the table's end values were \
                 used; measure the spring there"
            ),
            SweepWarning::SpringOutOfRange {
                points,
                first_hz,
                last_hz,
            } => write!(
                f,
                "{points} frequencies between {first_hz:.3} and {last_hz:.3} Hz lie outside the spring \
                 table: its end values were used"
            ),
            SweepWarning::DamperVelocityOutOfRange {
                points,
                first_hz,
                last_hz,
                below,
                above,
                table_range_m_s: (lo, hi),
                range_moves,
            } => {
                let at = if *range_moves {
                    format!(" at {last_hz:.3} Hz")
                } else {
                    String::new()
                };
                // Name the values outside, not the range's other end.
                let name = |o: &OutsideTable, side: &str| {
                    format!(
                        "{side} {:.3e} m/s at {:.3} Hz, where the range's {} is {:.3e}",
                        o.amplitude_m_s,
                        o.frequency_hz,
                        if side == "down to" { "lowest" } else { "highest" },
                        o.table_end_m_s
                    )
                };
                let offenders: Vec<String> = below
                    .iter()
                    .map(|o| name(o, "down to"))
                    .chain(above.iter().map(|o| name(o, "up to")))
                    .collect();
                write!(
                    f,
                    "at {points} frequencies between {first_hz:.3} and {last_hz:.3} Hz the damper \
                     velocity amplitude lies outside the speeds both flow directions of the damping \
                     table cover, {lo:.3e}..{hi:.3e} m/s{at} ({}): \
                     the table's end values were extrapolated",
                    offenders.join("; ")
                )
            }
            SweepWarning::NoIsolationFrequency { message } => write!(f, "{message}"),
            SweepWarning::FixedPointNotConverged { what } => {
                write!(f, "the frequency-dependent {what} did not settle")
            }
            SweepWarning::IsolationOutsideRange {
                isolation_hz,
                range_hz: (a, b),
            } => write!(
                f,
                "the isolation frequency {isolation_hz:.3} Hz lies outside the swept {a:.3}-{b:.3} Hz: \
                 widen frequency.start_hz / frequency.stop_hz to see the notch"
            ),
            SweepWarning::NoNotch { range_hz: (a, b) } => write!(
                f,
                "the force transmissibility has no minimum inside the swept {a:.3}-{b:.3} Hz: no notch \
                 reported; widen frequency.start_hz / frequency.stop_hz"
            ),
        }
    }
}
