//! Convergence of the integrals a user reads: the total-pressure drop and the port-wall force.
//!
//! Flows past sharp edges can hold the continuity residual on a plateau (a small local limit
//! cycle at a lip) while everything a user reads has stopped changing. The monitor samples both
//! integrals every `every` iterations and calls them *settled* when, over the last `window`
//! iterations, each varied by less than `tolerance` of its magnitude. The steady loop samples
//! every iteration: a sample every n-th iteration cannot see a limit cycle of period n (a
//! period-2 flip-flop sampled on even iterations looks perfectly still).

use crate::flow::{Flow, Residuals};
use crate::fvmesh::FvMesh;
use crate::report;
use geometry::PatchKind;
use serde::Serialize;

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Convergence {
    /// Every normalised residual fell below the tolerance.
    Residuals,
    /// Momentum and turbulence residuals fell below `plateau_tolerance` and the integrals settled,
    /// with the continuity residual held on a plateau.
    Integrals,
    /// Every residual and both integrals were still falling geometrically and the integrals'
    /// estimated remaining change (see [`Approach`]) was below `integral_tolerance`.
    Extrapolated,
    /// No steady answer: the time loop's means over whole periods settled (see
    /// [`crate::transient`]).
    TimeAveraged,
    /// The iteration limit was reached first.
    NotConverged,
}

impl Convergence {
    /// The name written to `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Convergence::Residuals => "residuals",
            Convergence::Integrals => "integrals",
            Convergence::Extrapolated => "extrapolated",
            Convergence::TimeAveraged => "time-averaged",
            Convergence::NotConverged => "not-converged",
        }
    }
}

/// What a user reads off one outer iteration: the convergence history of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Outer iteration, from 1.
    pub iteration: usize,
    /// Wall time since the solve started, s.
    pub seconds: f64,
    /// Area-averaged static pressure on the inlet plane, Pa (the outlet is at 0 or the reference).
    pub inlet_pressure_pa: f64,
    /// Total-pressure drop, inlet minus outlet, Pa.
    pub dp_total_pa: f64,
    /// Axial force on the port walls, N.
    pub force_z_n: f64,
}

/// Iterations in a block of the rate measurement: longer than the 8-10 iterations in which the
/// seed ports' SIMPLEC halves its residuals, so a block holds a whole swing of an oscillating
/// approach.
pub const RATE_BLOCK: usize = 20;
/// Consecutive blocks whose maxima must each fall: with two (one ratio) the battery's laminar
/// ports with an open outlet stopped on their start-up transient up to 1.5x their tolerance
/// (`examples/stop_study.rs`, seed 16); with three, none of the 272 points that stop so
/// exceeds it.
pub const RATE_BLOCKS: usize = 3;
/// Iterations the rate of approach reads.
pub const RATE_WINDOW: usize = RATE_BLOCK * RATE_BLOCKS;

/// How far the integrals still are from the state the iteration is converging to.
///
/// A fixed-point iteration near its answer contracts every error by a rate `rho` per iteration,
/// so the increments `d_n` of an integral fall as `rho^n` and the change still to come is
/// `d_n rho / (1 - rho)`. `rho` is the slowest contraction of every residual (those not yet below
/// the tolerance) and of both integrals' increments, each measured as the ratio of the largest
/// value in a block of [`RATE_BLOCK`] iterations to the largest in the block before, over the
/// last [`RATE_BLOCKS`] blocks; `d_n` is the envelope of the last block's increments carried to
/// the last iteration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Approach {
    /// Contraction per iteration (below 1 while the iteration converges).
    pub rate: f64,
    /// Estimated remaining change of dp_total and of the port force, the larger of the two
    /// relative to its magnitude; `None` when the rate is 1 or more (no approach to extrapolate).
    pub remaining: Option<f64>,
}

impl Approach {
    /// The approach of the last [`RATE_WINDOW`] iterations: `residuals` and `integrals` (dp_total
    /// in Pa, port force in N) of consecutive iterations, the last [`RATE_WINDOW`] + 1 of them
    /// read; residuals below `tolerance` count as converged. `None` when fewer are given.
    pub fn of(residuals: &[Residuals], integrals: &[[f64; 2]], tolerance: f64) -> Option<Approach> {
        let h = RATE_BLOCK;
        if residuals.len() < RATE_WINDOW || integrals.len() < RATE_WINDOW + 1 {
            return None;
        }
        let r = &residuals[residuals.len() - RATE_WINDOW..];
        let x = &integrals[integrals.len() - RATE_WINDOW - 1..];
        // The slowest contraction per iteration from one block maximum of `v` to the next.
        let slowest = |v: &[f64]| {
            let maxima: Vec<f64> = v
                .chunks(h)
                .map(|b| b.iter().fold(0.0f64, |a, x| a.max(*x)))
                .collect();
            maxima
                .windows(2)
                .map(|m| match (m[0], m[1]) {
                    (_, 0.0) => 0.0,
                    (0.0, _) => f64::INFINITY,
                    (before, after) => (after / before).powf(1.0 / h as f64),
                })
                .fold(0.0, f64::max)
        };
        // Residual `c` of an iteration: u_z, u_r, continuity, then the turbulence equations.
        let component = |r: &Residuals, c: usize| match c {
            0 => r.u_z,
            1 => r.u_r,
            2 => r.continuity,
            _ => r.turbulence.get(c - 3).copied().unwrap_or(0.0),
        };
        let mut rho = 0.0f64;
        for c in 0..3 + r[RATE_WINDOW - 1].turbulence.len() {
            if component(&r[RATE_WINDOW - 1], c) >= tolerance {
                let v: Vec<f64> = r.iter().map(|r| component(r, c)).collect();
                rho = rho.max(slowest(&v));
            }
        }
        let mut envelope = [0.0; 2];
        for q in 0..2 {
            let d: Vec<f64> = x.windows(2).map(|w| (w[1][q] - w[0][q]).abs()).collect();
            envelope[q] = d[RATE_WINDOW - h..].iter().fold(0.0f64, |a, x| a.max(*x));
            rho = rho.max(slowest(&d));
        }
        let remaining = (rho < 1.0).then(|| {
            (0..2)
                .map(|q| {
                    // The last block's largest increment is the envelope up to `h - 1` iterations
                    // back; carried to the last iteration and summed over the rest: rho^h.
                    let to_come = envelope[q] * rho.powi(h as i32) / (1.0 - rho);
                    if to_come == 0.0 {
                        0.0
                    } else {
                        to_come / x[RATE_WINDOW][q].abs()
                    }
                })
                .fold(0.0, f64::max)
        });
        let remaining = remaining.filter(|v| v.is_finite());
        Some(Approach {
            rate: rho,
            remaining,
        })
    }
}

/// Samples of (dp_total in Pa, port force in N) and the settling test.
#[derive(Debug, Clone)]
pub struct IntegralMonitor {
    every: usize,
    window: usize,
    tolerance: f64,
    samples: Vec<(usize, [f64; 2])>,
}

impl Sample {
    /// The sample of `flow` at `iteration`, `seconds` into the solve.
    pub fn of(
        mesh: &FvMesh,
        flow: &Flow,
        rho: f64,
        mu_face: &[f64],
        iteration: usize,
        seconds: f64,
    ) -> Sample {
        let [dp_total_pa, force_z_n] = IntegralMonitor::integrals(mesh, flow, rho, mu_face);
        Sample {
            iteration,
            seconds,
            inlet_pressure_pa: report::area_averaged_pressure(mesh, flow, rho, PatchKind::Inlet)
                .unwrap_or(0.0),
            dp_total_pa,
            force_z_n,
        }
    }
}

impl IntegralMonitor {
    /// A monitor sampling every `every` iterations, settled over `window` iterations to `tolerance`.
    pub fn new(every: usize, window: usize, tolerance: f64) -> IntegralMonitor {
        IntegralMonitor {
            every: every.max(1),
            window,
            tolerance,
            samples: Vec::new(),
        }
    }

    /// The two integrals of `flow`: signed-flux-weighted total-pressure drop (Pa) and axial port-wall force (N).
    pub fn integrals(mesh: &FvMesh, flow: &Flow, rho: f64, mu_face: &[f64]) -> [f64; 2] {
        let p0 = |k| report::flux_weighted_total_pressure(mesh, flow, rho, k).unwrap_or(0.0);
        let (fp, fv) = report::wall_force_z(mesh, flow, mu_face, PatchKind::PortWall);
        [p0(PatchKind::Inlet) - p0(PatchKind::Outlet), fp + fv]
    }

    /// True when iteration `it` is a sampling iteration.
    pub fn due(&self, it: usize) -> bool {
        it.is_multiple_of(self.every)
    }

    /// Records the integrals at iteration `it`.
    pub fn push(&mut self, it: usize, values: [f64; 2]) {
        self.samples.push((it, values));
    }

    /// Largest relative variation of either integral over the last window, if the window is full.
    pub fn variation(&self) -> Option<f64> {
        let last = self.samples.last()?.0;
        if last < self.window || self.samples.first()?.0 > last - self.window {
            return None;
        }
        let recent: Vec<[f64; 2]> = self
            .samples
            .iter()
            .filter(|s| s.0 + self.window >= last)
            .map(|s| s.1)
            .collect();
        let mut worst = 0.0f64;
        for q in 0..2 {
            let (lo, hi) = recent
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
                    (a.0.min(v[q]), a.1.max(v[q]))
                });
            let scale = recent.last().map_or(0.0, |v| v[q].abs()).max(1e-300);
            worst = worst.max((hi - lo) / scale);
        }
        Some(worst)
    }

    /// The approach of the last [`RATE_WINDOW`] sampled iterations, read with their residuals
    /// (`history` ends at the last sample); `None` until the monitor holds that many consecutive
    /// samples.
    pub fn approach(&self, history: &[Residuals], tolerance: f64) -> Option<Approach> {
        let n = RATE_WINDOW + 1;
        let samples = self.samples.get(self.samples.len().checked_sub(n)?..)?;
        let consecutive = samples.windows(2).all(|w| w[1].0 == w[0].0 + 1);
        let aligned = history.last().map(|r| r.iteration) == samples.last().map(|s| s.0);
        if !consecutive || !aligned {
            return None;
        }
        let integrals: Vec<[f64; 2]> = samples.iter().map(|s| s.1).collect();
        Approach::of(history, &integrals, tolerance)
    }

    /// True when both integrals varied by less than the tolerance over the last window.
    pub fn settled(&self) -> bool {
        self.variation().is_some_and(|v| v < self.tolerance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn residuals(iteration: usize, r: f64) -> Residuals {
        Residuals {
            iteration,
            u_z: r,
            u_r: r,
            continuity: r,
            turbulence: vec![r, r],
        }
    }

    /// The approach after iterations 1..=n of residuals `r(i)` and integrals `x(i)`.
    fn approach_after(
        n: usize,
        r: impl Fn(usize) -> f64,
        x: impl Fn(usize) -> [f64; 2],
    ) -> Option<Approach> {
        let res: Vec<Residuals> = (1..=n).map(|i| residuals(i, r(i))).collect();
        let int: Vec<[f64; 2]> = (1..=n).map(&x).collect();
        Approach::of(&res, &int, 1e-12)
    }

    #[test]
    fn a_geometric_approach_is_extrapolated_to_its_limit() {
        // e_n = 5 rho^n on dp = 100 Pa + e_n and F = 2 N - e_n / 10: rate rho and the change to
        // come e_n exactly, relative to the integral's magnitude.
        let rho = 0.9f64;
        let x = |i: usize| {
            [
                100.0 + 5.0 * rho.powi(i as i32),
                2.0 - 0.5 * rho.powi(i as i32),
            ]
        };
        let n = 90;
        let a = approach_after(n, |i| rho.powi(i as i32), x).unwrap();
        assert!((a.rate - rho).abs() < 1e-12, "{a:?}");
        let e = 5.0 * rho.powi(n as i32);
        let expected = (e / x(n)[0]).max(0.1 * e / x(n)[1]);
        assert!(
            (a.remaining.unwrap() - expected).abs() < 1e-9 * expected,
            "{a:?} {expected}"
        );
        // One iteration short of the window: no estimate.
        assert!(approach_after(RATE_WINDOW, |i| rho.powi(i as i32), x).is_none());
        assert!(approach_after(RATE_WINDOW + 1, |i| rho.powi(i as i32), x).is_some());
    }

    #[test]
    fn an_oscillating_approach_is_not_underestimated() {
        // A spiral approach, e_n = 5 rho^n cos(2 pi n / 12): the increments pass through zero,
        // the envelope does not; the estimate bounds the true change to come at every iteration.
        let rho = 0.95f64;
        let e = |i: usize| {
            5.0 * rho.powi(i as i32) * (2.0 * std::f64::consts::PI * i as f64 / 12.0).cos()
        };
        for n in RATE_WINDOW + 1..400 {
            let a = approach_after(n, |i| rho.powi(i as i32), |i| [1000.0 + e(i), 1.0]).unwrap();
            let to_come = e(n).abs() / (1000.0 + e(n));
            assert!(a.remaining.unwrap() >= to_come, "{n}: {a:?} {to_come}");
        }
    }

    #[test]
    fn a_limit_cycle_or_a_rising_residual_has_no_remaining_change() {
        // dp_total flipping by 1 Pa on a residual plateau: the increments do not fall.
        let flip = |i: usize| [1000.0 + if i.is_multiple_of(2) { 0.5 } else { -0.5 }, 1.0];
        let a = approach_after(200, |_| 1e-3, flip).unwrap();
        assert!(a.rate >= 1.0 && a.remaining.is_none(), "{a:?}");
        // Integrals converging while one residual grows: not an approach to an answer.
        let x = |i: usize| [100.0 + 0.9f64.powi(i as i32), 1.0];
        let a = approach_after(200, |i| 1e-5 * 1.001f64.powi(i as i32), x).unwrap();
        assert!(a.rate > 1.0 && a.remaining.is_none(), "{a:?}");
        // Constant integrals on falling residuals: nothing left to change.
        let a = approach_after(200, |i| 0.9f64.powi(i as i32), |_| [100.0, 1.0]).unwrap();
        assert_eq!(a.remaining, Some(0.0));
    }

    #[test]
    fn a_period_two_flip_flop_never_settles_when_every_iteration_is_sampled() {
        // dp_total alternating between +3330 and -839 Pa on alternate iterations (a state seen on
        // a 45-degree exit cone with a pressure outlet): sampled every 10th iteration it looks
        // constant; sampled every iteration its variation is (3330 + 839) / |last|.
        let value = |it: usize| if it.is_multiple_of(2) { 3330.0 } else { -839.0 };
        let mut every_tenth = IntegralMonitor::new(10, 300, 1e-3);
        let mut every = IntegralMonitor::new(1, 300, 1e-3);
        for it in 1..=2000 {
            if every_tenth.due(it) {
                every_tenth.push(it, [value(it), 1.0]);
            }
            every.push(it, [value(it), 1.0]);
        }
        assert!(
            every_tenth.settled(),
            "the sampling blind spot this guards against"
        );
        assert!(!every.settled());
        let v = every.variation().unwrap();
        assert!((v - (3330.0 + 839.0) / 3330.0).abs() < 1e-12, "{v}");
    }
}
