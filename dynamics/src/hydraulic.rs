//! A hydraulic absorber described by its geometry, mapped onto the seed's lever.
//!
//! The port (bore `d`, length `L`) is fixed to one body, the sleeve (bore `D`) with its end plugs to
//! the other. In the port's frame the reservoir fluid moves with the sleeve at the relative speed
//! `U = x_s' - x_p'`; continuity of the incompressible fluid through the rigid reservoir carries the
//! flux `A_D U` through the port bore `A_d`, so the port fluid moves at `q U` relative to the port,
//! with `q = A_D / A_d = (D / d)^2`. Its absolute velocity is
//!
//! ```text
//! x_B' = x_p' + q (x_s' - x_p') = (1 - q) x_p' + q x_s',
//! ```
//!
//! exactly the seed's lever relation (C.2) with lower node the port body, upper node the sleeve and
//! `R/r = q`. The tuning mass is the port fluid, `m_B = rho A_d L`, which translates only: `I_G = 0`.
//! The coupling is `mu = m_B (1 - q) q = -m_B q (q - 1)`, hence the effective mass and, from A.22,
//!
//! ```text
//! m_eff = m_B q (q - 1),        f_a = sqrt(k / m_eff) / 2 pi.
//! ```
//!
//! Not included: reservoir fluid moving with the sleeve (add it to the sleeve's mass), fluid in
//! tapered port ends, compressibility and wall compliance (both lower `f_a`).

use std::f64::consts::PI;

use crate::error::DynamicsError;
use crate::lever::Lever;

/// Port and reservoir dimensions from a micrometre to 100 m: any absorber, with room.
pub const LENGTH_RANGE_M: [f64; 2] = [1e-6, 100.0];
/// Fluid densities from a gas at 1 kg/m^3 to beyond mercury (13.5e3 kg/m^3).
pub const DENSITY_RANGE_KG_M3: [f64; 2] = [1.0, 1e5];

/// Geometry and fluid of a hydraulic tuning port.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydraulicPort {
    /// Reservoir (sleeve bore) diameter `D`.
    pub reservoir_diameter_m: f64,
    /// Port bore diameter `d`.
    pub port_diameter_m: f64,
    /// Port length `L`.
    pub port_length_m: f64,
    /// Fluid density `rho`.
    pub density_kg_m3: f64,
}

impl HydraulicPort {
    /// Check `0 < d < D`, `L > 0`, `rho > 0`, all finite.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let within = |key: &str, v: f64, [lo, hi]: [f64; 2]| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(DynamicsError::range(
                    key,
                    v,
                    &format!("must be in [{lo}, {hi}]"),
                ))
            }
        };
        within("port_diameter_m", self.port_diameter_m, LENGTH_RANGE_M)?;
        within(
            "reservoir_diameter_m",
            self.reservoir_diameter_m,
            LENGTH_RANGE_M,
        )?;
        within("port_length_m", self.port_length_m, LENGTH_RANGE_M)?;
        within("density_kg_m3", self.density_kg_m3, DENSITY_RANGE_KG_M3)?;
        if self.reservoir_diameter_m <= self.port_diameter_m {
            let allowed = format!("must be > port_diameter_m = {}", self.port_diameter_m);
            return Err(DynamicsError::range(
                "reservoir_diameter_m",
                self.reservoir_diameter_m,
                &allowed,
            ));
        }
        Ok(())
    }

    /// Port bore area `A_d = pi d^2 / 4`.
    pub fn port_area_m2(&self) -> f64 {
        0.25 * PI * self.port_diameter_m.powi(2)
    }

    /// Area ratio `q = A_D / A_d = (D / d)^2`, the seed's `R/r`.
    pub fn area_ratio(&self) -> f64 {
        (self.reservoir_diameter_m / self.port_diameter_m).powi(2)
    }

    /// Port fluid mass `m_B = rho A_d L`.
    pub fn port_fluid_mass_kg(&self) -> f64 {
        self.density_kg_m3 * self.port_area_m2() * self.port_length_m
    }

    /// Effective tuning mass `m_eff = m_B q (q - 1)`.
    pub fn effective_mass_kg(&self) -> f64 {
        let q = self.area_ratio();
        self.port_fluid_mass_kg() * q * (q - 1.0)
    }

    /// The equivalent seed lever: `m_B = rho A_d L`, `I_G = 0`, `R/r = q`, `r = 1 m` (unused).
    pub fn lever(&self) -> Result<Lever, DynamicsError> {
        self.validate()?;
        Ok(Lever {
            mass_kg: self.port_fluid_mass_kg(),
            inertia_kg_m2: 0.0,
            ratio: self.area_ratio(),
            r_m: 1.0,
        })
    }

    /// Isolation frequency `f_a = sqrt(k / m_eff) / 2 pi` for an absorber spring `k`.
    pub fn isolation_frequency_hz(&self, stiffness_n_m: f64) -> Result<f64, DynamicsError> {
        let lever = self.lever()?;
        crate::modal::isolation_frequency_hz(stiffness_n_m, lever.coupling_kg())
    }
}
