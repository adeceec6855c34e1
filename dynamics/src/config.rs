//! The model file (`[model]`, `[model.absorber]`, `[frequency]`) as plain serde data.
//!
//! The binary reads the TOML and hands over a [`ModelFile`]; [`ModelFile::validate`] names the key,
//! the value and the allowed range of the first bad entry, e.g.
//! `model.masses_kg[1] = -1: must be > 0`.
//!
//! ```toml
//! [model]
//! dof = 2                        # 1, 2 or 3
//! masses_kg = [1.0, 1.0]         # m1 .. mn
//! stiffness_n_m = [1.0, 1.0]     # k1 .. kn
//! damping_n_s_m = [0.0, 0.01]    # c1 .. cn
//! [model.absorber]
//! mass_kg = 0.5                  # m_B
//! inertia_kg_m2 = 0.0            # I_G
//! ratio = 2.0                    # R/r
//! r_m = 1.0                      # r
//! [frequency]
//! start_hz = 0.01
//! stop_hz = 1.0
//! points = 2000
//! force_amplitude_n = 1.0        # F_0 on mass 1
//! ```

use serde::Deserialize;

use crate::absorber::{AbsorberSystem, SeedSystem};
use crate::error::DynamicsError;
use crate::lever::Lever;
use crate::sweep::FrequencyGrid;

/// The whole model file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// `[model]`.
    pub model: ModelConfig,
    /// `[frequency]`.
    pub frequency: FrequencyConfig,
}

/// `[model]`: the seed system's parameters.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    /// 1, 2 or 3 (appendix A, B, C).
    pub dof: usize,
    /// `m_1 .. m_n` (kg).
    pub masses_kg: Vec<f64>,
    /// `k_1 .. k_n` (N/m).
    pub stiffness_n_m: Vec<f64>,
    /// `c_1 .. c_n` (N s/m).
    pub damping_n_s_m: Vec<f64>,
    /// `[model.absorber]`.
    pub absorber: AbsorberConfig,
}

/// `[model.absorber]`: the lever-mounted absorber mass.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AbsorberConfig {
    /// `m_B` (kg).
    pub mass_kg: f64,
    /// `I_G` (kg m^2).
    pub inertia_kg_m2: f64,
    /// `R/r`.
    pub ratio: f64,
    /// `r` (m).
    pub r_m: f64,
}

/// `[frequency]`: the sweep.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrequencyConfig {
    /// First frequency (Hz, >= 0).
    pub start_hz: f64,
    /// Last frequency (Hz, > start).
    pub stop_hz: f64,
    /// Number of linearly spaced frequencies (>= 2).
    pub points: usize,
    /// `F_0` on mass 1 (N, > 0).
    pub force_amplitude_n: f64,
}

/// Largest magnitude of any model input, SI units: far beyond any absorber (a 10^12 kg mass, a
/// 10^12 N/m spring), and small enough that products of a few inputs stay finite in f64.
pub const MAX_INPUT_MAGNITUDE: f64 = 1e12;
/// Largest lever ratio `R/r`: an area ratio `(D/d)^2` of a 100:1 diameter ratio. Beyond it the
/// lever's `m_B (R/r)^2` swamps the other masses and the responses underflow.
pub const MAX_LEVER_RATIO: f64 = 1e4;
/// Smallest value of a strictly positive input (masses, stiffnesses), for the same reason.
pub const MIN_POSITIVE_INPUT: f64 = 1e-12;

impl ModelFile {
    /// Check every key; the first violation is returned as [`DynamicsError::OutOfRange`].
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let m = &self.model;
        if !(1..=3).contains(&m.dof) {
            return Err(DynamicsError::range(
                "model.dof",
                m.dof,
                "must be 1, 2 or 3",
            ));
        }
        let lists: [(&str, &[f64], bool); 3] = [
            ("model.masses_kg", &m.masses_kg, true),
            ("model.stiffness_n_m", &m.stiffness_n_m, true),
            ("model.damping_n_s_m", &m.damping_n_s_m, false),
        ];
        for (key, values, strictly_positive) in lists {
            if values.len() != m.dof {
                let allowed = format!("must have model.dof = {} entries", m.dof);
                return Err(DynamicsError::range(
                    key,
                    format!("{} entries", values.len()),
                    &allowed,
                ));
            }
            for (i, &v) in values.iter().enumerate() {
                let ok = v.is_finite()
                    && v <= MAX_INPUT_MAGNITUDE
                    && if strictly_positive {
                        v >= MIN_POSITIVE_INPUT
                    } else {
                        v >= 0.0
                    };
                if !ok {
                    let allowed = if strictly_positive {
                        format!("must be in [{MIN_POSITIVE_INPUT:e}, {MAX_INPUT_MAGNITUDE:e}]")
                    } else {
                        format!("must be in [0, {MAX_INPUT_MAGNITUDE:e}]")
                    };
                    return Err(DynamicsError::range(&format!("{key}[{i}]"), v, &allowed));
                }
            }
        }
        let a = &m.absorber;
        let checks = [
            (
                "model.absorber.mass_kg",
                a.mass_kg,
                a.mass_kg >= 0.0,
                "must be >= 0",
            ),
            (
                "model.absorber.inertia_kg_m2",
                a.inertia_kg_m2,
                a.inertia_kg_m2 >= 0.0,
                "must be >= 0",
            ),
            (
                "model.absorber.ratio",
                a.ratio,
                a.ratio.abs() <= MAX_LEVER_RATIO,
                "must be finite, of magnitude at most 1e4",
            ),
            ("model.absorber.r_m", a.r_m, a.r_m > 0.0, "must be > 0"),
            (
                "frequency.force_amplitude_n",
                self.frequency.force_amplitude_n,
                self.frequency.force_amplitude_n > 0.0,
                "must be > 0",
            ),
        ];
        for (key, value, ok, allowed) in checks {
            if !(value.is_finite() && ok) {
                return Err(DynamicsError::range(key, value, allowed));
            }
            if value.abs() > MAX_INPUT_MAGNITUDE {
                let allowed = format!("must be at most {MAX_INPUT_MAGNITUDE:e} in magnitude");
                return Err(DynamicsError::range(key, value, &allowed));
            }
        }
        self.grid().validate()
    }

    /// The validated seed system.
    pub fn system(&self) -> Result<AbsorberSystem, DynamicsError> {
        self.validate()?;
        let m = &self.model;
        AbsorberSystem::new(
            SeedSystem::from_dof_count(m.dof)?,
            &m.masses_kg,
            &m.stiffness_n_m,
            &m.damping_n_s_m,
            self.lever(),
        )
    }

    /// The absorber lever of `[model.absorber]`.
    pub fn lever(&self) -> Lever {
        let a = &self.model.absorber;
        Lever {
            mass_kg: a.mass_kg,
            inertia_kg_m2: a.inertia_kg_m2,
            ratio: a.ratio,
            r_m: a.r_m,
        }
    }

    /// The frequency grid of `[frequency]`.
    pub fn grid(&self) -> FrequencyGrid {
        FrequencyGrid {
            start_hz: self.frequency.start_hz,
            stop_hz: self.frequency.stop_hz,
            points: self.frequency.points,
        }
    }
}
