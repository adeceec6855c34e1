//! Equivalent linear damping of the port at a velocity amplitude `V`, three ways.
//!
//! 1. [`DampingMethod::DescribingFunction`]: the fitted law's `c_lin + (8 / 3 pi) c_quad V`;
//!    for a table of both directions the mean of each direction's own law's
//!    ([`DirectionalFit`]), since each half cycle runs one direction.
//! 2. [`DampingMethod::EnergyIntegral`]: the energy per cycle of the tabulated, linearly
//!    interpolated `F(v)` under `v = V cos(w t)`, equated to that of a linear damper `pi c V^2 / w`:
//!
//!    ```text
//!    c_eq(V) = 1/(pi V) int_0^{2 pi} F(V cos phi) cos phi dphi
//!            = 2/(pi V^2) int_0^V [F_fwd(s) + F_rev(s)] s / sqrt(V^2 - s^2) ds,
//!    ```
//!
//!    integrated exactly on each linear segment (`int s/sqrt = -sqrt(V^2 - s^2)`,
//!    `int s^2/sqrt = V^2/2 asin(s/V) - s/2 sqrt(V^2 - s^2)`). It keeps the forward/reverse asymmetry
//!    of a port with different inlet and outlet; for an exactly quadratic table it tends to the
//!    describing function as the table is refined. Beyond the table's largest speed the fitted law
//!    is integrated instead (and the result is flagged [`TableRange::Above`]).
//! 3. [`DampingMethod::SeedLookup`]: the seed's reading (appendix E.2), the tabulated
//!    `c = F / v` interpolated at `|v| = V` (mean of the two flow directions), clamped outside.
//!    For `F = c_quad v|v|` this gives `c_quad V`, which exceeds the energy-equivalent
//!    `(8 / 3 pi) c_quad V` by `3 pi / 8 = 1.178`: the secant at the peak velocity ignores that
//!    the velocity is below its peak for most of the cycle, so the seed's reading overstates the
//!    port damping by about 18 % and fills the notch in more than the port really does.
//!
//! Every method flags `V` outside the tabulated speed range ([`DampingTable::speed_range_m_s`]);
//! none extrapolates silently. `c_eq` is floored at zero (a fit with `c_lin < 0` could otherwise
//! give negative damping at small `V`).

use std::f64::consts::PI;

use crate::damping::law::{DirectionalFit, ForceLawFit};
use crate::damping::table::{Branch, DampingTable};
use crate::error::DynamicsError;
use crate::interp::{interpolate, TableRange};

/// How the port table becomes a linear damping at amplitude `V`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DampingMethod {
    /// `c_lin + (8 / 3 pi) c_quad V` from the fitted law.
    #[default]
    DescribingFunction,
    /// Energy-equivalent integral of the interpolated table.
    EnergyIntegral,
    /// The seed's `c(V)` looked up in the damping column.
    SeedLookup,
}

/// An equivalent damping and whether its amplitude lay inside the table.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct EquivalentDamping {
    /// `c_eq(V)` (>= 0).
    pub damping_n_s_m: f64,
    /// `V` against the table's speed range.
    pub range: TableRange,
}

/// The port as the absorber's amplitude-dependent damper.
#[derive(Debug, Clone, PartialEq)]
pub struct PortDamper {
    table: DampingTable,
    fit: ForceLawFit,
    directional: Option<DirectionalFit>,
    method: DampingMethod,
}

impl PortDamper {
    /// Fit the table's force law and choose a method.
    pub fn new(table: DampingTable, method: DampingMethod) -> Result<Self, DynamicsError> {
        let fit = table.fit()?;
        let directional = table.fit_directional();
        Ok(PortDamper {
            table,
            fit,
            directional,
            method,
        })
    }

    /// The table.
    pub fn table(&self) -> &DampingTable {
        &self.table
    }

    /// The fitted force law.
    pub fn fit(&self) -> &ForceLawFit {
        &self.fit
    }

    /// The law per direction, for a table of both.
    pub fn directional_fit(&self) -> Option<&DirectionalFit> {
        self.directional.as_ref()
    }

    /// The method.
    pub fn method(&self) -> DampingMethod {
        self.method
    }

    /// `c_eq` at velocity amplitude `V` (the sign of `V` is ignored).
    pub fn equivalent(&self, amplitude_m_s: f64) -> EquivalentDamping {
        let v = amplitude_m_s.abs();
        let (lo, hi) = self.table.speed_range_m_s();
        let range = TableRange::classify(v, lo, hi);
        let c = match self.method {
            DampingMethod::DescribingFunction => match &self.directional {
                Some(d) => d.describing_function_damping_n_s_m(v),
                None => self.fit.law.describing_function_damping_n_s_m(v),
            },
            DampingMethod::EnergyIntegral => self.energy_integral(v),
            DampingMethod::SeedLookup => {
                let [fwd, rev] = self.table.branches();
                let c = |b: &Branch| interpolate(&b.damping_speed_m_s, &b.damping_n_s_m, v).0;
                0.5 * (c(fwd) + c(rev))
            }
        };
        EquivalentDamping {
            damping_n_s_m: c.max(0.0),
            range,
        }
    }

    fn energy_integral(&self, v: f64) -> f64 {
        let [fwd, rev] = self.table.branches();
        if v <= 1e-9 * fwd.speed_m_s[1].min(rev.speed_m_s[1]) {
            // V -> 0: the integral tends to the mean slope of the first segments.
            let slope = |b: &Branch| (b.force_n[1] - b.force_n[0]) / b.speed_m_s[1];
            return 0.5 * (slope(fwd) + slope(rev));
        }
        let (law_fwd, law_rev) = match &self.directional {
            Some(d) => (d.forward.law, d.reverse.law),
            None => (self.fit.law, self.fit.law),
        };
        let total = self.branch_integral(fwd, v, &law_fwd) + self.branch_integral(rev, v, &law_rev);
        2.0 / (PI * v * v) * total
    }

    /// `int_0^V F(s) s / sqrt(V^2 - s^2) ds` for the branch's piecewise-linear `F`, continued by
    /// `law` (the branch's own fit, or the symmetric one) beyond the last tabulated speed.
    fn branch_integral(&self, b: &Branch, v: f64, law: &crate::damping::law::ForceLaw) -> f64 {
        let i1 = |s: f64| -(v * v - s * s).max(0.0).sqrt();
        let i2 = |s: f64| {
            let root = (v * v - s * s).max(0.0).sqrt();
            0.5 * v * v * (s / v).min(1.0).asin() - 0.5 * s * root
        };
        let i3 = |s: f64| {
            let root = (v * v - s * s).max(0.0).sqrt();
            -root * (s * s + 2.0 * v * v) / 3.0
        };
        let mut total = 0.0;
        for k in 0..b.speed_m_s.len() - 1 {
            let (a, end) = (b.speed_m_s[k], b.speed_m_s[k + 1]);
            if a >= v {
                break;
            }
            let top = end.min(v);
            let slope = (b.force_n[k + 1] - b.force_n[k]) / (end - a);
            let offset = b.force_n[k] - slope * a;
            total += offset * (i1(top) - i1(a)) + slope * (i2(top) - i2(a));
        }
        let last = b.speed_m_s[b.speed_m_s.len() - 1];
        if v > last {
            total +=
                law.linear_n_s_m * (i2(v) - i2(last)) + law.quadratic_n_s2_m2 * (i3(v) - i3(last));
        }
        total
    }
}
