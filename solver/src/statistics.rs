//! The mean of a stationary series and its confidence interval, from the series itself.
//!
//! A time loop's integrals are a correlated series with a start-up transient. The transient is
//! cut by MSER-5 (White 1997; White, Cobb & Spratt 2000: the truncation that minimises the
//! standard error of the mean of what is left, on batches of five); the interval is that of
//! non-overlapping batch means (Law & Kelton, *Simulation Modeling and Analysis*, sec. 9.5.3),
//! kept only when the batches are long enough for their means to be uncorrelated: the lag-1
//! autocorrelation of 20 batch means must pass the one-sided 5 % test of independence, and the
//! interval is then that of 10 batches (pairs of the 20) with Student's t.

use serde::{Deserialize, Serialize};

/// Samples per MSER batch (MSER-5).
const MSER_BATCH: usize = 5;
/// Batches of the independence test.
const TEST_BATCHES: usize = 20;
/// Batches of the interval: pairs of the test batches, so each is twice as long as those tested.
const INTERVAL_BATCHES: usize = 10;
/// Student's t, 0.975 quantile, 9 degrees of freedom (INTERVAL_BATCHES - 1).
const T_975_9: f64 = 2.262;
/// The standard normal's 0.95 quantile: the one-sided 5 % test of the lag-1 autocorrelation.
const Z_95: f64 = 1.645;
/// Fewest samples per test batch.
const MIN_BATCH: usize = 5;
/// Fewest samples of a drift: two halves of the 400 time steps whose block means the time loop
/// compared before the batch-means interval.
pub const DRIFT_SAMPLES: usize = 400;

/// The mean of a series with its 95 % confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeanInterval {
    /// The mean of the samples used.
    pub mean: f64,
    /// Half-width of the 95 % confidence interval of the mean.
    pub half_width_95: f64,
    /// Leading samples cut as the start-up transient.
    pub truncated: usize,
    /// Samples the mean is taken over.
    pub samples: usize,
    /// Lag-1 autocorrelation of the test batches' means.
    pub batch_lag1: f64,
}

impl MeanInterval {
    /// The interval of `sign x` for `sign` = +1 or -1 (a mirrored solve's quantities).
    pub fn signed(self, sign: f64) -> MeanInterval {
        MeanInterval {
            mean: sign.signum() * self.mean,
            ..self
        }
    }

    /// The half-width relative to the mean's magnitude (infinite at a zero mean with a spread).
    pub fn relative_half_width(&self) -> f64 {
        if self.half_width_95 == 0.0 {
            0.0
        } else {
            self.half_width_95 / self.mean.abs()
        }
    }
}

/// MSER-5 truncation of `x`: the number of leading samples to cut (a multiple of five, at most
/// half the series).
pub fn mser5_truncation(x: &[f64]) -> usize {
    let z: Vec<f64> = x
        .chunks_exact(MSER_BATCH)
        .map(|c| c.iter().sum::<f64>() / MSER_BATCH as f64)
        .collect();
    let m = z.len();
    if m < 4 {
        return 0;
    }
    // Sums from the back so that every truncation costs O(1).
    let (mut s1, mut s2) = (0.0, 0.0);
    let mut best = (f64::INFINITY, 0);
    for d in (0..m).rev() {
        s1 += z[d];
        s2 += z[d] * z[d];
        if d <= m / 2 {
            let n = (m - d) as f64;
            let ss = (s2 - s1 * s1 / n).max(0.0);
            let mser = ss / (n * n);
            if mser <= best.0 {
                best = (mser, d);
            }
        }
    }
    best.1 * MSER_BATCH
}

/// The mean of `x[from..]` with its batch-means interval; `None` when the series is too short
/// or its batches are too short to be independent (more samples are needed).
pub fn batch_means(x: &[f64], from: usize) -> Option<MeanInterval> {
    let tail = &x[from.min(x.len())..];
    let b = tail.len() / TEST_BATCHES;
    if b < MIN_BATCH {
        return None;
    }
    // The last whole batches: the samples nearest the transient are the ones left out.
    let used = &tail[tail.len() - b * TEST_BATCHES..];
    let means: Vec<f64> = used
        .chunks_exact(b)
        .map(|c| c.iter().sum::<f64>() / b as f64)
        .collect();
    let mean = means.iter().sum::<f64>() / TEST_BATCHES as f64;
    let var: f64 = means.iter().map(|m| (m - mean).powi(2)).sum();
    let scale = mean.abs().max(f64::MIN_POSITIVE);
    // A series constant to round-off has an exact mean.
    if var.sqrt() <= 1e-12 * scale * TEST_BATCHES as f64 {
        return Some(MeanInterval {
            mean,
            half_width_95: 0.0,
            truncated: x.len() - used.len(),
            samples: used.len(),
            batch_lag1: 0.0,
        });
    }
    let lag1 = means
        .windows(2)
        .map(|w| (w[0] - mean) * (w[1] - mean))
        .sum::<f64>()
        / var;
    // Under independence r1 is about N(-1/k, 1/k).
    let k = TEST_BATCHES as f64;
    if lag1 > Z_95 / k.sqrt() - 1.0 / k {
        return None;
    }
    let pairs: Vec<f64> = means.chunks_exact(2).map(|p| 0.5 * (p[0] + p[1])).collect();
    let s2 = pairs.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (INTERVAL_BATCHES - 1) as f64;
    Some(MeanInterval {
        mean,
        half_width_95: T_975_9 * (s2 / INTERVAL_BATCHES as f64).sqrt(),
        truncated: x.len() - used.len(),
        samples: used.len(),
        batch_lag1: lag1,
    })
}

/// How far a series still moves: the means of the two halves of its last samples. No confidence
/// interval, but what a series too correlated for one (a slow approach to a steady state) says.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Drift {
    /// The mean of the samples used.
    pub mean: f64,
    /// The mean of the second half less that of the first.
    pub change: f64,
    /// Leading samples left out.
    pub truncated: usize,
    /// Samples used.
    pub samples: usize,
}

impl Drift {
    /// The change relative to the mean's magnitude.
    pub fn relative_change(&self) -> f64 {
        if self.change == 0.0 {
            0.0
        } else {
            self.change.abs() / self.mean.abs()
        }
    }

    /// The drift of `sign x` for `sign` = +1 or -1.
    pub fn signed(self, sign: f64) -> Drift {
        Drift {
            mean: sign.signum() * self.mean,
            change: sign.signum() * self.change,
            ..self
        }
    }
}

/// The drift of `x[from..]` (an even number of its last samples); `None` with fewer than
/// [`DRIFT_SAMPLES`].
pub fn drift(x: &[f64], from: usize) -> Option<Drift> {
    let tail = &x[from.min(x.len())..];
    let half = tail.len() / 2;
    if 2 * half < DRIFT_SAMPLES {
        return None;
    }
    let used = &tail[tail.len() - 2 * half..];
    let mean_of = |c: &[f64]| c.iter().sum::<f64>() / c.len() as f64;
    let (first, second) = (mean_of(&used[..half]), mean_of(&used[half..]));
    Some(Drift {
        mean: 0.5 * (first + second),
        change: second - first,
        truncated: x.len() - used.len(),
        samples: used.len(),
    })
}

/// The mean of `x` after its MSER-5 transient, with its interval (see [`batch_means`]).
pub fn stationary_mean(x: &[f64]) -> Option<MeanInterval> {
    batch_means(x, mser5_truncation(x))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A seeded AR(1) series `x_t = phi x_(t-1) + e_t` with unit normal innovations (Box-Muller on
    /// a 64-bit LCG, Knuth's MMIX constants), started from its stationary distribution.
    fn ar1(phi: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed.wrapping_mul(2862933555777941757).wrapping_add(1);
        let mut uniform = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let mut normal = move || {
            let (u1, u2) = (uniform(), uniform());
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        };
        let mut x = normal() / (1.0 - phi * phi).sqrt();
        (0..n)
            .map(|_| {
                x = phi * x + normal();
                x
            })
            .collect()
    }

    #[test]
    fn the_interval_covers_the_true_mean_of_an_ar1_series_95_times_in_100() {
        // True mean 0; integrated autocorrelation time (1 + phi)/(1 - phi) = 19 samples, batch 200.
        let (mut covered, mut valid) = (0, 0);
        for seed in 0..400 {
            let x: Vec<f64> = ar1(0.9, 4000, seed).iter().map(|v| 10.0 + v).collect();
            if let Some(m) = batch_means(&x, 0) {
                valid += 1;
                covered += usize::from((m.mean - 10.0).abs() <= m.half_width_95);
            }
        }
        let coverage = covered as f64 / valid as f64;
        // Binomial standard error of 95 % over ~380 trials is 1.1 %; three of them either side.
        assert!(valid > 300, "{valid} of 400 intervals kept");
        assert!((0.917..=0.983).contains(&coverage), "coverage {coverage}");
    }

    #[test]
    fn the_half_width_matches_the_ar1_variance_of_the_mean() {
        // Var(mean) -> sigma_e^2 / ((1 - phi)^2 n) for an AR(1) series (Priestley 1981, 5.3).
        let (phi, n) = (0.8, 8000);
        let exact = 1.0 / ((1.0 - phi) * (1.0f64 - phi) * n as f64);
        let mut sum = 0.0;
        let mut count = 0;
        for seed in 100..300 {
            if let Some(m) = batch_means(&ar1(phi, n, seed), 0) {
                // The interval's own estimate of Var(mean): s^2 / 10.
                sum += (m.half_width_95 / T_975_9).powi(2);
                count += 1;
            }
        }
        let estimated = sum / count as f64;
        // s^2 of 10 batch means has a relative standard error sqrt(2/9) = 47 % a series; 200 series.
        assert!(
            (estimated / exact - 1.0).abs() < 0.1,
            "{estimated} against {exact}"
        );
    }

    #[test]
    fn a_drifting_series_gets_no_interval() {
        // A linear drift: batch means are perfectly correlated, so no interval is honest.
        let x: Vec<f64> = ar1(0.5, 2000, 7)
            .iter()
            .enumerate()
            .map(|(i, v)| 1.0 + 1e-3 * i as f64 + 0.01 * v)
            .collect();
        assert!(stationary_mean(&x).is_none());
    }

    #[test]
    fn mser_cuts_a_start_up_transient_and_the_mean_is_unbiased() {
        // 10 exp(-t/40) decays to below a hundredth of the noise by t = 350.
        let (mut covered, mut trials) = (0, 0);
        for seed in 0..200 {
            let x: Vec<f64> = ar1(0.5, 3000, seed)
                .iter()
                .enumerate()
                .map(|(i, v)| 10.0 * (-(i as f64) / 40.0).exp() + v)
                .collect();
            let cut = mser5_truncation(&x);
            assert!((60..=1500).contains(&cut), "cut {cut}");
            if let Some(m) = batch_means(&x, cut) {
                trials += 1;
                covered += usize::from(m.mean.abs() <= m.half_width_95);
            }
        }
        let coverage = covered as f64 / trials as f64;
        assert!(trials > 150 && coverage > 0.9, "{covered} of {trials}");
    }

    #[test]
    fn the_drift_of_a_line_is_half_its_rise() {
        // A line's halves' means lie half its rise apart; too few samples: none.
        let line: Vec<f64> = (0..1000).map(|t| 1.0 + 1e-6 * t as f64).collect();
        let d = drift(&line, 200).expect("800 samples");
        assert!((d.mean - (1.0 + 1e-6 * 599.5)).abs() < 1e-12);
        assert!((d.change - 4e-4).abs() < 1e-12, "{}", d.change);
        assert_eq!((d.truncated, d.samples), (200, 800));
        assert!(drift(&line, 700).is_none());
    }

    #[test]
    fn a_constant_series_has_an_exact_mean() {
        let m = stationary_mean(&[3.5; 400]).expect("an interval");
        assert_eq!((m.mean, m.half_width_95), (3.5, 0.0));
    }
}
