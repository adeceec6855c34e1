//! Pressure outlet: fixed static pressure, zero-gradient velocity, k and epsilon; the face mass
//! flux floats with the pressure field.

use super::{Condition, PatchCondition};

/// A fixed static pressure `pressure_pa` (gauge, Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureOutlet {
    /// Static pressure on the plane, Pa.
    pub pressure_pa: f64,
}

impl PatchCondition for PressureOutlet {
    fn describe(&self) -> String {
        format!("pressure outlet {} Pa", self.pressure_pa)
    }
    fn velocity(&self, _centre: [f64; 2]) -> [Condition; 2] {
        [Condition::ZeroGradient, Condition::ZeroGradient]
    }
    fn pressure(&self) -> Condition {
        Condition::FixedValue(self.pressure_pa)
    }
}
