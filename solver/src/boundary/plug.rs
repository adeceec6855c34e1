//! End plug of a closed reservoir, in the port frame: the plug is a wall that moves axially with
//! the sleeve at the relative velocity U, so the fluid crosses its plane at the uniform velocity
//! u_z = U with no radial velocity (the source study's "constant velocity in the z-direction on
//! the ends of the grid", appendix E). The mass flux is fixed by that velocity; the pressure is
//! extrapolated, so the pressure level is fixed in a reference cell. Being a wall, it takes the
//! wall treatment of every other wall: wall functions act on the velocity relative to the plug,
//! whose normal part (the through-flow) they drop, so they see the radial wall jet along the
//! plug. k is zero-gradient (OpenFOAM's `kqRWallFunction`) and epsilon is fixed in the wall cell.

use super::{Condition, PatchCondition};

/// An end plug moving along +z at `velocity_m_s`, with the flow passing through it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndPlug {
    /// Axial velocity of the plug (and of the fluid crossing it), m/s.
    pub velocity_m_s: f64,
}

impl PatchCondition for EndPlug {
    fn describe(&self) -> String {
        format!("end plug moving at {} m/s", self.velocity_m_s)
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
    fn wall_velocity(&self) -> Option<[f64; 2]> {
        Some([self.velocity_m_s, 0.0])
    }
}
