//! Velocity inlet: the axial velocity is given (uniform or parabolic), the radial one is zero;
//! pressure is extrapolated (zero gradient); k and epsilon come from the turbulence intensity.

use super::{Condition, PatchCondition};

/// Axial velocity distribution over the inlet plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InletProfile {
    /// Uniform `mean` in m/s.
    Uniform,
    /// Hagen-Poiseuille `2 mean (1 - (r/radius)^2)` over a pipe of `radius` m.
    Parabolic {
        /// Pipe radius, m.
        radius_m: f64,
    },
}

/// A velocity inlet with bulk velocity `mean_m_s` (positive into the domain along +z).
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityInlet {
    /// Bulk (area-averaged) axial velocity, m/s.
    pub mean_m_s: f64,
    /// Distribution over the plane.
    pub profile: InletProfile,
    /// The incoming stream's value of each transported turbulence field, in the model's
    /// equation order (k-epsilon: k in m^2/s^2, epsilon in m^2/s^3).
    pub turbulence: Vec<f64>,
}

impl PatchCondition for VelocityInlet {
    fn describe(&self) -> String {
        format!("velocity inlet {} m/s ({:?})", self.mean_m_s, self.profile)
    }
    fn velocity(&self, centre: [f64; 2]) -> [Condition; 2] {
        let u = match self.profile {
            InletProfile::Uniform => self.mean_m_s,
            InletProfile::Parabolic { radius_m } => {
                let x = centre[1] / radius_m;
                2.0 * self.mean_m_s * (1.0 - x * x)
            }
        };
        [Condition::FixedValue(u), Condition::FixedValue(0.0)]
    }
    fn pressure(&self) -> Condition {
        Condition::ZeroGradient
    }
    fn turbulence(&self, field: usize) -> Condition {
        self.turbulence
            .get(field)
            .map_or(Condition::ZeroGradient, |&v| Condition::FixedValue(v))
    }
}
