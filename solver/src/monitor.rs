//! Convergence of the integrals a user reads: the total-pressure drop and the port-wall force.
//!
//! Flows past sharp edges can hold the continuity residual on a plateau (a small local limit
//! cycle at a lip) while everything a user reads has stopped changing. The monitor samples both
//! integrals every `every` iterations and calls them *settled* when, over the last `window`
//! iterations, each varied by less than `tolerance` of its magnitude. The steady loop samples
//! every iteration: a sample every n-th iteration cannot see a limit cycle of period n (a
//! period-2 flip-flop sampled on even iterations looks perfectly still).

use crate::flow::Flow;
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

    /// True when both integrals varied by less than the tolerance over the last window.
    pub fn settled(&self) -> bool {
        self.variation().is_some_and(|v| v < self.tolerance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
