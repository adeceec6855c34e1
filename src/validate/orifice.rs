//! Oscillating flow through a thin orifice against measured nonlinear orifice impedance, as
//! correlated from tests in oil, water and air on thin orifices ("Correlation of nonlinear orifice
//! impedance", J. Acoust. Soc. Am. 60(6), 1390-1396, 1976, doi:10.1121/1.381232):
//!
//! - the specific resistance `R / (rho sqrt(nu w))` of a thin orifice does not depend on
//!   `d / sqrt(nu / w)` once that exceeds 10;
//! - nonlinear resistance begins at `V / sqrt(nu w) = 3` (the displacement amplitude against the
//!   viscous diffusion length);
//! - the end correction `delta` is nonlinear from `V / (w d) = 0.1` (for `d / sqrt(nu / w)`
//!   above 20): a different parameter from the resistance's.
//!
//! `V` is the orifice's velocity amplitude. The published onsets are where the data leave their
//! linear values; here an onset is a 10 % departure, checked at a third and at three times the
//! published value, with the linear values taken at `V / sqrt(nu w) = 0.1`. `R = c_eq / (q^2 A_d)`
//! (the mean dissipation `c_eq U^2 / 2` is `R V^2 A_d / 2`) and `delta = L_eq - l`, both the mean
//! over the second half of the cycles run ([`figure_window`]).

use super::Check;
use crate::case::Case;
use crate::oscillation::{self, Oscillation};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Orifice bore d (m), plate thickness l (m, l/d = 0.2: thin), reservoir diameter D (m, D/d = 5)
/// and the depth of each reservoir (m, 2.5 d).
const BORE_M: f64 = 0.02;
const THICKNESS_M: f64 = 0.004;
const RESERVOIR_M: f64 = 0.1;
const DEPTH_M: f64 = 0.05;

/// The published onsets: `V / sqrt(nu w)` for the resistance, `V / (w d)` for the end correction.
pub const RESISTANCE_ONSET: f64 = 3.0;
pub const REACTANCE_ONSET: f64 = 0.1;

/// The departure from the linear value that marks an onset here.
pub const ONSET_DEPARTURE: f64 = 0.10;

/// `d / sqrt(nu / w)` of the onset checks: above 20, where the correlation holds for both
/// quantities, and low enough for the flow at three times the reactance onset to stay laminar
/// (`Re = V d / nu = 3000`).
pub const VISCOUS_PARAMETER: f64 = 100.0;

/// The thin orifice, laminar, closed reservoirs in the port frame.
pub fn case() -> anyhow::Result<Case> {
    super::end_correction::laminar_port(
        "thin-orifice",
        RESERVOIR_M,
        BORE_M,
        THICKNESS_M,
        DEPTH_M,
        "",
    )
}

/// One periodic solve of the orifice.
#[derive(Debug, Clone, Copy)]
pub struct Point {
    /// `d / sqrt(nu / w)`.
    pub viscous_parameter: f64,
    /// Orifice velocity amplitude `V`, m/s.
    pub velocity_m_s: f64,
    /// `R / (rho sqrt(nu w))`.
    pub resistance: f64,
    /// End correction `L_eq - l` (both ends), m.
    pub end_correction_m: f64,
    /// Cells and cycles run.
    pub cells: usize,
    pub cycles: usize,
}

/// The orifice at `d / sqrt(nu / w)` = `viscous` with the velocity amplitude `V / sqrt(nu w)` =
/// `stroke`.
pub fn solve(viscous: f64, stroke: f64) -> anyhow::Result<Point> {
    let case = case()?;
    let (nu, rho) = (case.fluid.nu(), case.fluid.density_kg_m3);
    let w = nu * (viscous / BORE_M).powi(2);
    let v = stroke * (nu * w).sqrt();
    let q = oscillation::area_ratio(&case);
    let o = Oscillation {
        frequency_hz: w / (2.0 * PI),
        amplitude_m: v / (q * w),
        steps_per_cycle: oscillation::STEPS_PER_CYCLE,
        max_cycles: oscillation::MAX_CYCLES,
        phases: 0,
        probe_planes_m: None,
        outer_tolerance: oscillation::OUTER_TOLERANCE,
        outer_correctors: oscillation::OUTER_CORRECTORS,
    };
    let out = oscillation::oscillate(&case, &o, None, |_| {})?;
    let window = figure_window(out.summary.cycles, out.summary.repeat_period_cycles);
    let (c_eq, l_eq) = oscillation::mean_of_last_cycles(&case, &o, &out, window);
    let a_d = 0.25 * PI * BORE_M * BORE_M;
    Ok(Point {
        viscous_parameter: viscous,
        velocity_m_s: v,
        resistance: c_eq / (q * q * a_d) / (rho * (nu * w).sqrt()),
        end_correction_m: l_eq - THICKNESS_M,
        cells: out.summary.cells,
        cycles: out.summary.cycles,
    })
}

/// Cycles the figures of a run of `cycles` are the mean of: the second half, in whole repeat
/// periods. Above the onsets the cycles shed vortex rings into those of the cycle before and
/// scatter (the end correction at `V / (w d)` 0.3 by -1 to -15 % from cycle to cycle) without
/// repeating, or settle into a period only late; the mean of the last four alone then moves with
/// the roundoff of the run by several points (-7.9 and -11.5 % in two runs of that point), the
/// second half's by about one (-7.7 and -8.8 %).
pub fn figure_window(cycles: usize, period: Option<usize>) -> usize {
    let p = period.unwrap_or(1);
    (cycles / 2 / p * p).max(p)
}

/// The checks (the full run only: seven periodic solves, two at a time).
pub fn checks() -> anyhow::Result<Vec<Check>> {
    let nu_w = |v: f64| v * VISCOUS_PARAMETER; // V / (w d) -> V / sqrt(nu w)
    let runs = [
        (VISCOUS_PARAMETER, 0.1),
        (VISCOUS_PARAMETER, RESISTANCE_ONSET / 3.0),
        (VISCOUS_PARAMETER, 3.0 * RESISTANCE_ONSET),
        (VISCOUS_PARAMETER, nu_w(REACTANCE_ONSET / 3.0)),
        (VISCOUS_PARAMETER, nu_w(3.0 * REACTANCE_ONSET)),
        (30.0, 0.1),
        (300.0, 0.1),
    ];
    let points = runs
        .par_iter()
        .map(|&(viscous, stroke)| solve(viscous, stroke))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let [lin, r_below, r_above, x_below, x_above, thick, thin] = points[..] else {
        unreachable!("seven runs")
    };
    let name = |p: &Point, what: &str| {
        format!(
            "thin orifice l/d 0.2, D/d 5, laminar, d/sqrt(nu/w) {:.0}, {what} ({} cells, {} cycles)",
            p.viscous_parameter, p.cells, p.cycles
        )
    };
    let source = "correlated measurements (oil, water, air), JASA 60, 1390 (1976)";
    let mut out = Vec::new();
    for p in [thick, thin] {
        out.push(Check::relative(
            &name(&p, "V/sqrt(nu w) 0.1"),
            "R/(rho sqrt(nu w)) against d/sqrt(nu/w) 100",
            p.resistance,
            lin.resistance,
            ONSET_DEPARTURE,
            &format!("independent of d/sqrt(nu/w) above 10; {source}"),
        ));
    }
    let departure = |p: &Point, of: fn(&Point) -> f64| of(p) / of(&lin) - 1.0;
    let resistance = |p: &Point| p.resistance;
    let end = |p: &Point| p.end_correction_m;
    // (point, its label, quantity, departure, upper bound or lower, what the reference says,
    // required: the reactance onset is known here only as the abstract's threshold, so the
    // model's onset is reported beside it, issue 33)
    let onsets = [
        (
            r_below,
            "V/sqrt(nu w) 1",
            "R / R_linear - 1 at a third of the resistance onset",
            departure(&r_below, resistance),
            true,
            "linear below V/sqrt(nu w) = 3",
            true,
        ),
        (
            r_above,
            "V/sqrt(nu w) 9",
            "R / R_linear - 1 at three times the resistance onset",
            departure(&r_above, resistance),
            false,
            "nonlinear above V/sqrt(nu w) = 3",
            true,
        ),
        (
            x_below,
            "V/(w d) 0.033",
            "|delta / delta_linear - 1| at a third of the reactance onset",
            departure(&x_below, end).abs(),
            true,
            "linear below V/(w d) = 0.1 while R is not",
            false,
        ),
        (
            x_above,
            "V/(w d) 0.3",
            "1 - delta / delta_linear at three times the reactance onset",
            -departure(&x_above, end),
            false,
            "the end correction falls above V/(w d) = 0.1",
            false,
        ),
    ];
    // Where the model's end correction turns nonlinear, bracketed by the two reactance runs.
    let model_onset = if departure(&x_below, end).abs() > ONSET_DEPARTURE {
        format!("below V/(w d) {:.3}", REACTANCE_ONSET / 3.0)
    } else if -departure(&x_above, end) >= ONSET_DEPARTURE {
        format!(
            "between V/(w d) {:.3} and {:.1}",
            REACTANCE_ONSET / 3.0,
            3.0 * REACTANCE_ONSET
        )
    } else {
        format!("above V/(w d) {:.1}", 3.0 * REACTANCE_ONSET)
    };
    for (p, label, quantity, value, upper, reference, required) in onsets {
        let check = Check::bound(
            &name(&p, label),
            quantity,
            value,
            ONSET_DEPARTURE,
            upper,
            &format!("{reference}; {source}"),
        );
        out.push(if !required {
            check.reported(&format!(
                "published onset V/(w d) {REACTANCE_ONSET}, known only as a threshold; the \
                 model's lies {model_onset}"
            ))
        } else {
            check
        });
    }
    Ok(out)
}
