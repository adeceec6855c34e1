//! No-slip wall, stationary or moving tangentially (the sleeve in the port frame): the velocity
//! equals the wall's, the pressure is extrapolated, the mass flux is zero.

use super::{Condition, PatchCondition};

/// A wall moving with `velocity_m_s` = (u_z, u_r); (0, 0) is a stationary wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    /// Wall velocity (z, r), m/s.
    pub velocity_m_s: [f64; 2],
}

impl PatchCondition for Wall {
    fn describe(&self) -> String {
        format!("wall moving at {:?} m/s", self.velocity_m_s)
    }
    fn velocity(&self, _centre: [f64; 2]) -> [Condition; 2] {
        [
            Condition::FixedValue(self.velocity_m_s[0]),
            Condition::FixedValue(self.velocity_m_s[1]),
        ]
    }
    fn pressure(&self) -> Condition {
        Condition::ZeroGradient
    }
    fn wall_velocity(&self) -> Option<[f64; 2]> {
        Some(self.velocity_m_s)
    }
}
