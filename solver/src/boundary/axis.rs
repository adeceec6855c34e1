//! Symmetry axis r = 0. Its faces have zero area per radian, so no flux crosses it; the conditions
//! below (u_r = 0, zero gradient otherwise) only fix the face values used by gradients.

use super::{Condition, PatchCondition};

/// The axis of revolution.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Axis;

impl PatchCondition for Axis {
    fn describe(&self) -> String {
        "axis".to_string()
    }
    fn velocity(&self, _centre: [f64; 2]) -> [Condition; 2] {
        [Condition::ZeroGradient, Condition::FixedValue(0.0)]
    }
    fn pressure(&self) -> Condition {
        Condition::ZeroGradient
    }
}
