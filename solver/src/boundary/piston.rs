//! Piston outlet: a uniform axial velocity leaves the domain, as the source study modelled the
//! closed reservoir's end plug. Pressure is extrapolated, so the pressure level must be fixed
//! elsewhere (a reference cell).

use super::{Condition, PatchCondition};

/// Uniform outflow at `velocity_m_s` along +z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PistonOutlet {
    /// Axial velocity of the plane, m/s.
    pub velocity_m_s: f64,
}

impl PatchCondition for PistonOutlet {
    fn describe(&self) -> String {
        format!("piston outlet {} m/s", self.velocity_m_s)
    }
    fn velocity(&self, _centre: [f64; 2]) -> [Condition; 2] {
        [
            Condition::FixedValue(self.velocity_m_s),
            Condition::FixedValue(0.0),
        ]
    }
    fn pressure(&self) -> Condition {
        Condition::ZeroGradient
    }
}
