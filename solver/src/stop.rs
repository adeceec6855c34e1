//! When a loop stops: the criterion it is given and the watch that reads every iteration.
//!
//! A steady loop ends converged when every residual is below the tolerance; when, behind the
//! plateau gates below, the integrals' remaining change extrapolated from their rate of approach
//! is below the integral tolerance (SIMPLEC only, see [`crate::monitor::Approach`]); or when the
//! momentum and turbulence residuals are below the plateau tolerance and the integrals a user
//! reads have settled (see [`crate::monitor`]). It ends unconverged when the iteration budget is
//! spent, or early when the watch sees the iteration diverge, stall or run into a limit cycle,
//! so that the caller can change the algorithm.

use crate::flow::Residuals;
use crate::settings::SolverSettings;
use std::collections::VecDeque;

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
    /// Iterations without a fall of the best continuity residual by a quarter, above
    /// `plateau_continuity` with the transport residuals below `plateau_tolerance`, that make a
    /// continuity plateau.
    pub continuity_window: usize,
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

/// Iterations a continuity plateau must hold: momentum and turbulence have converged but the mass
/// balance does not (a stationary, not exactly steady, flow: the seed sudden port with SST holds
/// continuity at 1e-2 to 4e-2 from iteration 200 on, dp_total within 0.05 % of its time mean).
const CONTINUITY_WINDOW: usize = 100;
/// The fall of the continuity residual over the window that keeps it from being a plateau,
/// between the geometric means of the window's first and last [`CONTINUITY_SPAN`] iterations (the
/// residual is noisy). None at all: on the seed conical port with SST, which converges, the
/// ratio climbs to 0.75 over the first 400 iterations; on the seed sudden port it passes 1 at
/// iteration 300 and stays at 1-3.
const CONTINUITY_FALL: f64 = 1.0;
/// Iterations of each geometric mean of [`CONTINUITY_FALL`].
const CONTINUITY_SPAN: usize = 50;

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
            continuity_window: CONTINUITY_WINDOW,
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
    /// No halving of the residuals over the cycle window while dp_total repeats itself with
    /// this period (iterations).
    LimitCycle(usize),
    /// Momentum and turbulence below the plateau tolerance while continuity has sat above its
    /// plateau bound for the continuity window: a steady answer that is not there.
    ContinuityPlateau,
}

/// Iterations a limit cycle must fill, with no halving of the best residuals, before it is
/// called one: long enough for four periods of the longest period looked for.
pub const CYCLE_WINDOW: usize = 200;
/// Longest period (iterations) looked for.
const LONGEST_PERIOD: usize = CYCLE_WINDOW / 4;
/// A series repeats itself with period p when every value is within this share of the series'
/// range of the value p before it, and the means of its whole periods agree as closely (a slow
/// drift, which also changes little from one value to the next, has block means that do not).
const CYCLE_MATCH: f64 = 0.05;

/// The shortest period 2..=`LONGEST_PERIOD` with which `x` repeats itself, if any: `x` varies
/// (by more than round-off) and is periodic by the `CYCLE_MATCH` test.
pub fn limit_cycle_period(x: &[f64]) -> Option<usize> {
    let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
        (a.0.min(*v), a.1.max(*v))
    });
    let range = hi - lo;
    let scale = lo.abs().max(hi.abs());
    // Round-off of an f64 sum over a few thousand faces.
    if range.is_nan() || range <= 1e-12 * scale {
        return None;
    }
    (2..=LONGEST_PERIOD.min(x.len() / 4)).find(|&p| {
        let repeats = x
            .windows(p + 1)
            .all(|w| (w[p] - w[0]).abs() < CYCLE_MATCH * range);
        repeats && {
            let (m_lo, m_hi) = x
                .rchunks_exact(p)
                .map(|c| c.iter().sum::<f64>() / p as f64)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
                    (a.0.min(v), a.1.max(v))
                });
            m_hi - m_lo < CYCLE_MATCH * range
        }
    })
}

/// Best residuals so far and when they were reached.
#[derive(Debug, Clone)]
pub struct Watch {
    criterion: StopCriterion,
    /// Best continuity residual, and best largest momentum or turbulence residual.
    best: [f64; 2],
    /// Iteration at which either best last halved.
    last_halving: usize,
    /// ln of the continuity residual of the last continuity window and span.
    ln_continuity: VecDeque<f64>,
    /// Best largest residual (for the divergence test) and its iteration.
    best_max: (f64, usize),
    start: usize,
    /// dp_total of the last `CYCLE_WINDOW` iterations.
    recent: VecDeque<f64>,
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
            ln_continuity: VecDeque::with_capacity(CONTINUITY_WINDOW + CONTINUITY_SPAN),
            best_max: (f64::INFINITY, start),
            start,
            recent: VecDeque::with_capacity(CYCLE_WINDOW),
        }
    }

    /// Reads the residuals and the dp_total (Pa) of one iteration.
    pub fn observe(&mut self, r: &Residuals, dp_total_pa: f64) -> Trend {
        if self.recent.len() == CYCLE_WINDOW {
            self.recent.pop_front();
        }
        self.recent.push_back(dp_total_pa);
        for (best, now) in self.best.iter_mut().zip([r.continuity, r.transport()]) {
            if now < 0.5 * *best || !best.is_finite() {
                *best = now;
                self.last_halving = r.iteration;
            }
        }
        let span = self.criterion.continuity_window + CONTINUITY_SPAN;
        if self.ln_continuity.len() == span {
            self.ln_continuity.pop_front();
        }
        self.ln_continuity
            .push_back(r.continuity.max(f64::MIN_POSITIVE).ln());
        let max = r.max();
        if max < self.best_max.0 {
            self.best_max = (max, r.iteration);
        }
        let settled_in = r.iteration >= self.start + SETTLING_IN;
        if settled_in && max > self.criterion.divergence_growth * self.best_max.0 {
            Trend::Diverging
        } else if r.iteration >= self.last_halving + self.criterion.stall_window {
            Trend::Stalled
        } else if let Some(p) = self.limit_cycle(r.iteration) {
            Trend::LimitCycle(p)
        } else if self.continuity_plateau(r) {
            Trend::ContinuityPlateau
        } else {
            Trend::Improving
        }
    }

    /// The period of dp_total's limit cycle when the residuals have not halved for a cycle
    /// window and the cycle spans more than the integral tolerance (a smaller one is left to the
    /// settled-integrals test, which may accept it, and to the stall window).
    fn limit_cycle(&mut self, iteration: usize) -> Option<usize> {
        if iteration < self.last_halving + CYCLE_WINDOW || self.recent.len() < CYCLE_WINDOW {
            return None;
        }
        let x = self.recent.make_contiguous();
        let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
            (a.0.min(*v), a.1.max(*v))
        });
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        if hi - lo <= self.criterion.integral_tolerance * mean.abs() {
            return None;
        }
        limit_cycle_period(x)
    }

    /// Continuity has not fallen by [`CONTINUITY_FALL`] over the continuity window and stays above
    /// the plateau bound, while the transport residuals are below the plateau tolerance.
    fn continuity_plateau(&self, r: &Residuals) -> bool {
        let c = &self.criterion;
        let x = &self.ln_continuity;
        if x.len() < c.continuity_window + CONTINUITY_SPAN
            || r.continuity < c.plateau_continuity
            || r.transport() >= c.plateau_tolerance
        {
            return false;
        }
        let mean = |it: &mut dyn Iterator<Item = &f64>| it.sum::<f64>() / CONTINUITY_SPAN as f64;
        let first = mean(&mut x.iter().take(CONTINUITY_SPAN));
        let last = mean(&mut x.iter().rev().take(CONTINUITY_SPAN));
        last - first >= CONTINUITY_FALL.ln()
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
            turbulence: vec![0.0; 2],
        }
    }

    #[test]
    fn a_steady_decay_improves_a_growth_diverges_a_plateau_stalls() {
        let c = StopCriterion::steady(&SolverSettings::default());
        // Geometric decay by 2 % per iteration halves every 35 iterations: never stalled.
        let mut w = Watch::new(c, 1);
        for i in 1..3000 {
            let r = 0.98f64.powi(i as i32);
            assert_eq!(w.observe(&residuals(i, r, r), 1.0), Trend::Improving, "{i}");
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
            if w.observe(&residuals(i, r, r), 1.0) == Trend::Diverging {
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
            if w.observe(&residuals(i, r, r), 1.0) == Trend::Stalled {
                stalled = Some(i);
                break;
            }
        }
        // 0.9^7 = 0.478 is the first power below 1/2: halvings at 1, 8, ..., 50 (= 1 + 7 x 7),
        // the last one where the plateau begins.
        assert_eq!(stalled, Some(50 + STALL_WINDOW));
    }

    #[test]
    fn converged_transport_over_a_flat_continuity_is_a_plateau_a_slow_fall_is_not() {
        let c = StopCriterion::steady(&SolverSettings::default());
        // Continuity flat at 1e-2 with a +-50 % sawtooth of period 7, momentum at 1e-6: the first
        // iteration whose window (100 + 50) is full is a plateau.
        let noisy = |i: usize| 1e-2 * (1.0 + 0.5 * ((i % 7) as f64 / 3.0 - 1.0));
        let run = |continuity: &dyn Fn(usize) -> f64, momentum: f64| {
            let mut w = Watch::new(c, 1);
            (1..1000).find(|&i| {
                w.observe(&residuals(i, continuity(i), momentum), 1.0) == Trend::ContinuityPlateau
            })
        };
        assert_eq!(run(&noisy, 1e-6), Some(CONTINUITY_WINDOW + CONTINUITY_SPAN));
        // Rising continuity (the seed sudden port's, 2x over 100 iterations) is one too.
        let rising = |i: usize| 1e-2 * 2f64.powf(i as f64 / 100.0);
        assert_eq!(
            run(&rising, 1e-6),
            Some(CONTINUITY_WINDOW + CONTINUITY_SPAN)
        );
        // Momentum above the plateau tolerance: no plateau (the stall window decides).
        assert_eq!(run(&noisy, 1e-3), None);
        // Falling by 10 % per 100 iterations with the same noise: converging slowly, never a
        // plateau in the 1 000 iterations run (the stall window may end it; not looked at here).
        let falling = |i: usize| noisy(i) * 0.9f64.powf(i as f64 / 100.0);
        assert_eq!(run(&falling, 1e-6), None);
    }

    #[test]
    fn a_repeating_series_has_its_period_a_drift_or_noise_has_none() {
        let flip: Vec<f64> = (0..200).map(|i| 1619.5 + 0.05 * (-1f64).powi(i)).collect();
        assert_eq!(limit_cycle_period(&flip), Some(2));
        // A sine of period 37 iterations sampled at the iterations: the first lag within 5 %
        // of the range is the period itself.
        let sine: Vec<f64> = (0..200)
            .map(|i| 30.0 + (2.0 * std::f64::consts::PI * i as f64 / 37.0).sin())
            .collect();
        assert_eq!(limit_cycle_period(&sine), Some(37));
        // A steady drift changes little from one iteration to the next but is not a cycle.
        let drift: Vec<f64> = (0..200).map(|i| 100.0 + 0.01 * i as f64).collect();
        assert_eq!(limit_cycle_period(&drift), None);
        // Noise (a fixed-seed linear congruential sequence) repeats with no period.
        let mut state = 12345u64;
        let noise: Vec<f64> = (0..200)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                (state >> 11) as f64 / (1u64 << 53) as f64
            })
            .collect();
        assert_eq!(limit_cycle_period(&noise), None);
        // A constant has no cycle.
        assert_eq!(limit_cycle_period(&[5.0; 200]), None);
    }

    #[test]
    fn a_watch_calls_a_flip_flop_on_a_residual_plateau_a_limit_cycle() {
        let c = StopCriterion::steady(&SolverSettings::default());
        let flip = |i: usize| 1000.0 + if i.is_multiple_of(2) { 1.0 } else { -1.0 };
        // Residuals that stop falling at iteration 50 while dp_total flips: a limit cycle once
        // the cycle window has passed with no halving (the last one is at iteration 50).
        let mut w = Watch::new(c, 1);
        let mut seen = None;
        for i in 1..1000 {
            let r = 0.9f64.powi(i.min(50) as i32);
            if let Trend::LimitCycle(p) = w.observe(&residuals(i, r, r), flip(i)) {
                seen = Some((i, p));
                break;
            }
        }
        assert_eq!(seen, Some((50 + CYCLE_WINDOW, 2)));
        // A flip-flop within the integral tolerance (1e-3 of dp_total) is left to the
        // settled-integrals test and the stall window.
        let mut w = Watch::new(c, 1);
        for i in 1..2 * CYCLE_WINDOW {
            let r = 0.9f64.powi(i.min(50) as i32);
            let small = 1000.0 + 0.4 * (flip(i) - 1000.0);
            assert_eq!(
                w.observe(&residuals(i, r, r), small),
                Trend::Improving,
                "{i}"
            );
        }
        // The same flip-flop while the residuals keep halving is a converging solve.
        let mut w = Watch::new(c, 1);
        for i in 1..1000 {
            let r = 0.98f64.powi(i as i32);
            assert_eq!(
                w.observe(&residuals(i, r, r), flip(i)),
                Trend::Improving,
                "{i}"
            );
        }
    }
}
