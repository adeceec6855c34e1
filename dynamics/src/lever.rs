//! The seed's lever-mounted absorber mass (appendix D, figure D.2).
//!
//! A [`Lever`] carries the absorber mass `m_B` (inertia `I_G`) on a lever of ratio `R/r` between a
//! lower node `x_l` and an upper node `x_u`: `x_B = (1 - R/r) x_l + (R/r) x_u`,
//! `theta = (x_u - x_l) / r` (A.2-A.3, B.2-B.3, C.2-C.3). Its kinetic energy
//! `T = (m_B x_B'^2 + I_G theta'^2) / 2` gives the mass block
//!
//! ```text
//! [ m_B (1 - R/r)^2 + I_G/r^2      m_B (1 - R/r) R/r - I_G/r^2 ]
//! [ m_B (1 - R/r) R/r - I_G/r^2    m_B (R/r)^2 + I_G/r^2       ]
//! ```
//!
//! which is the 2x2 block of C.16 and, with the upper node on the ground, the diagonal terms of A.11
//! and B.13 plus the ground reaction `mu x''` of D.8.

use crate::error::DynamicsError;

/// The seed's lever-mounted absorber mass (appendix D, figure D.2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Lever {
    /// Absorber mass `m_B`.
    pub mass_kg: f64,
    /// Moment of inertia `I_G` of `m_B` about its mass centre.
    pub inertia_kg_m2: f64,
    /// Lever ratio `R/r` (for a hydraulic absorber the area ratio `A_D / A_d`).
    pub ratio: f64,
    /// Lever arm `r` (enters only through `I_G / r^2`).
    pub r_m: f64,
}

impl Lever {
    /// Check `m_B >= 0`, `I_G >= 0`, `r > 0` and a finite ratio.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let finite_non_negative = |key: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(DynamicsError::range(key, v, "must be finite and >= 0"))
            }
        };
        finite_non_negative("absorber.mass_kg", self.mass_kg)?;
        finite_non_negative("absorber.inertia_kg_m2", self.inertia_kg_m2)?;
        if !self.ratio.is_finite() {
            return Err(DynamicsError::range(
                "absorber.ratio",
                self.ratio,
                "must be finite",
            ));
        }
        if !(self.r_m.is_finite() && self.r_m > 0.0) {
            return Err(DynamicsError::range(
                "absorber.r_m",
                self.r_m,
                "must be finite and > 0",
            ));
        }
        Ok(())
    }

    /// `I_G / r^2`, the rotary inertia seen at the lever end.
    pub fn rotary_mass_kg(&self) -> f64 {
        self.inertia_kg_m2 / (self.r_m * self.r_m)
    }

    /// Inertial coupling `mu = m_B (1 - R/r) R/r - I_G / r^2` (off-diagonal of C.16, D.8).
    pub fn coupling_kg(&self) -> f64 {
        self.mass_kg * (1.0 - self.ratio) * self.ratio - self.rotary_mass_kg()
    }

    /// Mass added to the lower node, `m_B (1 - R/r)^2 + I_G / r^2`.
    pub fn lower_mass_kg(&self) -> f64 {
        self.mass_kg * (1.0 - self.ratio).powi(2) + self.rotary_mass_kg()
    }

    /// Mass added to the upper node, `m_B (R/r)^2 + I_G / r^2`.
    pub fn upper_mass_kg(&self) -> f64 {
        self.mass_kg * self.ratio * self.ratio + self.rotary_mass_kg()
    }

    /// Effective tuning mass `-mu` (for a hydraulic port `m_B q (q - 1)`).
    pub fn effective_mass_kg(&self) -> f64 {
        -self.coupling_kg()
    }
}
