//! Pressure outlet: fixed static pressure; the face mass flux floats with the pressure field.
//! Where it leaves, velocity, k and epsilon are zero-gradient; where it enters (backflow), the
//! incoming fluid is at rest and carries the given k and epsilon (OpenFOAM's `inletOutlet` with
//! `inletValue` (0 0 0) for U and the inlet's values for k and epsilon): zero-gradient inflow
//! would feed a cell's own momentum back into it.

use super::{Backflow, Condition, PatchCondition};

/// A fixed static pressure `pressure_pa` (gauge, Pa).
#[derive(Debug, Clone, PartialEq)]
pub struct PressureOutlet {
    /// Static pressure on the plane, Pa.
    pub pressure_pa: f64,
    /// The turbulence fields' values in fluid that enters through the plane, in the model's
    /// equation order (k-epsilon: k in m^2/s^2, epsilon in m^2/s^3).
    pub backflow_turbulence: Vec<f64>,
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
    fn backflow(&self) -> Option<Backflow> {
        Some(Backflow {
            velocity: [Condition::FixedValue(0.0), Condition::FixedValue(0.0)],
            turbulence: self
                .backflow_turbulence
                .iter()
                .map(|&v| Condition::FixedValue(v))
                .collect(),
        })
    }
}
