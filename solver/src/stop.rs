//! When a loop stops: the criterion it is given and the watch that reads every iteration.
//!
//! A steady loop ends converged when every residual is below the tolerance, or when the
//! momentum and turbulence residuals are below the plateau tolerance and the integrals a user
//! reads have settled (see [`crate::monitor`]). It ends unconverged when the iteration budget is
//! spent, or early when the watch sees the iteration diverge or stall, so that the caller can
//! change the algorithm.

use crate::flow::Residuals;
use crate::settings::SolverSettings;

/// The stop criterion of a steady loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopCriterion {
    /// Largest number of iterations.
    pub max_iterations: usize,
    /// Converged when every normalised residual is below this.
    pub tolerance: f64,
    /// Momentum and turbulence residuals below which settled integrals end the loop.
    pub plateau_tolerance: f64,
    /// Largest continuity residual a plateau may hold when settled integrals end the loop.
    pub plateau_continuity: f64,
    /// Relative variation of the integrals over `settle_window` iterations that counts as settled.
    pub integral_tolerance: f64,
    /// Iterations over which the integrals must have settled.
    pub settle_window: usize,
    /// Iterations without a halving of the best residuals after which the loop has stalled.
    pub stall_window: usize,
    /// Growth of the largest residual over its best that counts as diverging.
    pub divergence_growth: f64,
}

/// Largest continuity plateau of a settled-integrals answer: 3.5x the largest the seed conical
/// port holds (2.8e-4 at 0.05-0.1 m/s). A plateau of 1.5e-2 on a battery port (b16-15) settled its
/// integrals 11 % away from the steady solution the same port converges to by residuals.
const PLATEAU_CONTINUITY: f64 = 1e-3;

/// Iterations over which a loop must halve its best residual before it counts as stalled: the
/// seed ports' SIMPLEC halves its residuals every 10-50 iterations while it converges; 500 is the
/// settling window and more, so a continuity plateau whose integrals still settle is not cut off.
const STALL_WINDOW: usize = 500;

/// A largest residual this many times its best so far is a divergence under way: converging
/// solves of the battery rise at most a decade above their best after the first iterations, the
/// diverging ones pass it on their way to the divergence limit.
const DIVERGENCE_GROWTH: f64 = 100.0;

impl StopCriterion {
    /// The steady criterion of `s`.
    pub fn steady(s: &SolverSettings) -> StopCriterion {
        StopCriterion {
            max_iterations: s.max_iterations,
            tolerance: s.tolerance,
            plateau_tolerance: s.plateau_tolerance,
            plateau_continuity: PLATEAU_CONTINUITY,
            integral_tolerance: s.integral_tolerance,
            settle_window: s.settle_window,
            stall_window: STALL_WINDOW.max(s.settle_window),
            divergence_growth: DIVERGENCE_GROWTH,
        }
    }
}

/// What the watch concludes after an iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Trend {
    /// Still improving, or not yet long enough to tell.
    Improving,
    /// No halving of the best residuals over the stall window.
    Stalled,
    /// The largest residual grew far above its best.
    Diverging,
}

/// Best residuals so far and when they were reached.
#[derive(Debug, Clone)]
pub struct Watch {
    criterion: StopCriterion,
    /// Best continuity residual, and best largest momentum or turbulence residual.
    best: [f64; 2],
    /// Iteration at which either best last halved.
    last_halving: usize,
    /// Best largest residual (for the divergence test) and its iteration.
    best_max: (f64, usize),
    start: usize,
}

/// Iterations from a (re)start before the growth test applies: the first iterations of a cold
/// start move the residuals by orders of magnitude in either direction.
const SETTLING_IN: usize = 20;

impl Watch {
    /// A watch starting at iteration `start` (the first iteration it will see).
    pub fn new(criterion: StopCriterion, start: usize) -> Watch {
        Watch {
            criterion,
            best: [f64::INFINITY; 2],
            last_halving: start,
            best_max: (f64::INFINITY, start),
            start,
        }
    }

    /// Reads the residuals of one iteration.
    pub fn observe(&mut self, r: &Residuals) -> Trend {
        let others = r.u_z.max(r.u_r).max(r.k).max(r.epsilon);
        for (best, now) in self.best.iter_mut().zip([r.continuity, others]) {
            if now < 0.5 * *best || !best.is_finite() {
                *best = now;
                self.last_halving = r.iteration;
            }
        }
        let max = r.max();
        if max < self.best_max.0 {
            self.best_max = (max, r.iteration);
        }
        let settled_in = r.iteration >= self.start + SETTLING_IN;
        if settled_in && max > self.criterion.divergence_growth * self.best_max.0 {
            Trend::Diverging
        } else if r.iteration >= self.last_halving + self.criterion.stall_window {
            Trend::Stalled
        } else {
            Trend::Improving
        }
    }

    /// The best largest residual so far.
    pub fn best_residual(&self) -> f64 {
        self.best_max.0
    }

    /// The iteration of the best largest residual.
    pub fn best_iteration(&self) -> usize {
        self.best_max.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn residuals(iteration: usize, continuity: f64, momentum: f64) -> Residuals {
        Residuals {
            iteration,
            u_z: momentum,
            u_r: momentum,
            continuity,
            k: 0.0,
            epsilon: 0.0,
        }
    }

    #[test]
    fn a_steady_decay_improves_a_growth_diverges_a_plateau_stalls() {
        let c = StopCriterion::steady(&SolverSettings::default());
        // Geometric decay by 2 % per iteration halves every 35 iterations: never stalled.
        let mut w = Watch::new(c, 1);
        for i in 1..3000 {
            let r = 0.98f64.powi(i as i32);
            assert_eq!(w.observe(&residuals(i, r, r)), Trend::Improving, "{i}");
        }
        // Growth after 100 iterations of decay: diverging once 100x above the best.
        let mut w = Watch::new(c, 1);
        let mut seen = None;
        for i in 1..400 {
            let r = if i < 100 {
                0.97f64.powi(i as i32)
            } else {
                0.97f64.powi(100) * 1.1f64.powi(i as i32 - 100)
            };
            if w.observe(&residuals(i, r, r)) == Trend::Diverging {
                seen = Some(i);
                break;
            }
        }
        // The best is 0.97^100 at iteration 100; 1.1^n = 100 at n = 48.3.
        assert_eq!(seen, Some(149));
        assert_eq!(w.best_iteration(), 100);
        // A plateau from iteration 50: stalled one stall window after the last halving.
        let mut w = Watch::new(c, 1);
        let mut stalled = None;
        for i in 1..2000 {
            let r = 0.9f64.powi(i.min(50) as i32);
            if w.observe(&residuals(i, r, r)) == Trend::Stalled {
                stalled = Some(i);
                break;
            }
        }
        // 0.9^7 = 0.478 is the first power below 1/2: halvings at 1, 8, ..., 50 (= 1 + 7 x 7),
        // the last one where the plateau begins.
        assert_eq!(stalled, Some(50 + STALL_WINDOW));
    }
}
