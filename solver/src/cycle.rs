//! Limit cycles in a time series: the dominant period from up-crossings of the mean, and means,
//! extremes and amplitude over whole periods.
//!
//! A periodic signal crosses its mean upwards once a period, whatever its harmonics do between
//! crossings as long as the fundamental dominates; the mean over the samples between the first and
//! the last up-crossing of a window covers whole periods only, so it carries no bias from a part
//! period at either end.

/// Statistics of one quantity over whole periods.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CycleStats {
    /// Time mean over whole periods.
    pub mean: f64,
    /// Smallest sample in those periods.
    pub min: f64,
    /// Largest sample in those periods.
    pub max: f64,
}

impl CycleStats {
    /// The statistics of `sign x` for `sign` = +1 or -1 (a mirrored solve's quantities).
    pub fn signed(self, sign: f64) -> CycleStats {
        if sign < 0.0 {
            CycleStats {
                mean: -self.mean,
                min: -self.max,
                max: -self.min,
            }
        } else {
            self
        }
    }

    /// Half the peak-to-peak range.
    pub fn amplitude(&self) -> f64 {
        0.5 * (self.max - self.min)
    }
}

/// Up-crossing times of `x(t) - level`, linearly interpolated between samples.
pub fn up_crossings(t: &[f64], x: &[f64], level: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for i in 1..x.len().min(t.len()) {
        let (a, b) = (x[i - 1] - level, x[i] - level);
        if a < 0.0 && b >= 0.0 {
            let s = a / (a - b);
            out.push(t[i - 1] + s * (t[i] - t[i - 1]));
        }
    }
    out
}

/// The statistics of `x` over the whole periods between its first and last up-crossing of the
/// sample mean, and the number of periods and the mean period; `None` with fewer than two
/// crossings. Samples are weighted by their time intervals (trapezoidal).
pub fn whole_periods(t: &[f64], x: &[f64]) -> Option<(CycleStats, usize, f64)> {
    if t.len() < 3 || t.len() != x.len() {
        return None;
    }
    let level = x.iter().sum::<f64>() / x.len() as f64;
    let crossings = up_crossings(t, x, level);
    if crossings.len() < 2 {
        return None;
    }
    let (t0, t1) = (crossings[0], crossings[crossings.len() - 1]);
    let periods = crossings.len() - 1;
    let (mut integral, mut min, mut max) = (0.0, f64::INFINITY, f64::NEG_INFINITY);
    for i in 1..t.len() {
        let (a, b) = (t[i - 1].max(t0), t[i].min(t1));
        if b <= a {
            continue;
        }
        // The linear interpolant's values at the clipped interval ends.
        let at = |s: f64| x[i - 1] + (x[i] - x[i - 1]) * (s - t[i - 1]) / (t[i] - t[i - 1]);
        let (xa, xb) = (at(a), at(b));
        integral += 0.5 * (xa + xb) * (b - a);
        min = min.min(xa).min(xb);
        max = max.max(xa).max(xb);
    }
    let stats = CycleStats {
        mean: integral / (t1 - t0),
        min,
        max,
    };
    Some((stats, periods, (t1 - t0) / periods as f64))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sampled_harmonic_signal_gives_its_mean_period_and_range() {
        // x = 5 + 2 sin(2 pi f t) + 0.5 sin(4 pi f t + 1), f = 3.7 Hz, 40 samples a period, a start
        // a third of a period in: the mean over whole periods is 5 to the trapezoidal rule's
        // error, the period 1/f, the range that of the samples.
        let f = 3.7;
        let dt = 1.0 / f / 40.0;
        let t: Vec<f64> = (0..1000).map(|i| 0.09 + i as f64 * dt).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|t| {
                let w = 2.0 * std::f64::consts::PI * f * t;
                5.0 + 2.0 * w.sin() + 0.5 * (2.0 * w + 1.0).sin()
            })
            .collect();
        let (stats, periods, period) = whole_periods(&t, &x).unwrap();
        assert!((period * f - 1.0).abs() < 1e-4, "period {period}");
        assert!(periods >= 23, "{periods} periods in 25");
        assert!((stats.mean - 5.0).abs() < 2e-3, "mean {}", stats.mean);
        // 2 sin w + 0.5 sin(2w + 1) spans [-2.4594, 1.7556] (a fine scan); samples 9 degrees
        // apart come within 1 - cos(4.5 deg) = 0.3 % of the amplitude of it, never beyond.
        assert!(stats.max <= 6.7557 && stats.max > 6.74, "max {}", stats.max);
        assert!(
            stats.min >= 2.5405 && stats.min < 2.555,
            "min {}",
            stats.min
        );
    }

    #[test]
    fn a_constant_or_monotone_signal_has_no_period() {
        let t: Vec<f64> = (0..100).map(|i| i as f64).collect();
        assert!(whole_periods(&t, &vec![3.0; 100]).is_none());
        let ramp: Vec<f64> = t.iter().map(|t| 2.0 * t).collect();
        assert!(whole_periods(&t, &ramp).is_none());
    }
}
