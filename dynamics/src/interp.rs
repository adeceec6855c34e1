//! Piecewise-linear interpolation in a sorted table, clamped at the ends with a flag.
//!
//! For abscissae `x_0 < x_1 < ... < x_{n-1}` and `x_i <= x <= x_{i+1}`,
//! `y(x) = y_i + (y_{i+1} - y_i) (x - x_i) / (x_{i+1} - x_i)`; outside the range the end value is
//! returned and [`TableRange`] says on which side the request fell, so that no caller extrapolates
//! silently.

use serde::Serialize;

/// Where a look-up fell with respect to a table's abscissa range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub enum TableRange {
    /// Within `[x_min, x_max]`.
    #[default]
    Inside,
    /// Below `x_min`.
    Below,
    /// Above `x_max`.
    Above,
}

impl TableRange {
    /// Classify `x` against `[lo, hi]`.
    pub fn classify(x: f64, lo: f64, hi: f64) -> Self {
        if x < lo {
            TableRange::Below
        } else if x > hi {
            TableRange::Above
        } else {
            TableRange::Inside
        }
    }

    /// True unless [`TableRange::Inside`].
    pub fn is_outside(self) -> bool {
        self != TableRange::Inside
    }
}

/// Linear interpolation of `(xs, ys)` at `x`, clamped to the end values outside the range.
///
/// `xs` must be strictly increasing and non-empty with `ys.len() == xs.len()` (checked by the
/// table constructors that call this).
pub(crate) fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> (f64, TableRange) {
    let n = xs.len();
    let range = TableRange::classify(x, xs[0], xs[n - 1]);
    match range {
        TableRange::Below => return (ys[0], range),
        TableRange::Above => return (ys[n - 1], range),
        TableRange::Inside => {}
    }
    if n == 1 {
        return (ys[0], range);
    }
    // First index whose abscissa exceeds x, kept within 1..n so that [i-1, i] is a segment.
    let i = xs.partition_point(|&xi| xi <= x).clamp(1, n - 1);
    let t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
    (ys[i - 1] + t * (ys[i] - ys[i - 1]), range)
}

/// Monotone piecewise-cubic Hermite interpolation (PCHIP: Fritsch & Carlson 1980, SIAM J. Numer.
/// Anal. 17, 238, with the slopes of Fritsch & Butland 1984 as SciPy's `PchipInterpolator` has
/// them) of `(xs, ys)` at `x`, clamped to the end values outside the range as [`interpolate`].
/// It passes through every point, has a continuous first derivative and never overshoots the
/// data between two points, so a measured table puts no kinks into a response curve. Written
/// here: the well-kept interpolation crates offer splines that overshoot, not PCHIP.
pub(crate) fn interpolate_monotone_cubic(xs: &[f64], ys: &[f64], x: f64) -> (f64, TableRange) {
    let n = xs.len();
    let range = TableRange::classify(x, xs[0], xs[n - 1]);
    if n < 3 || range.is_outside() {
        return interpolate(xs, ys, x);
    }
    let i = xs.partition_point(|&xi| xi <= x).clamp(1, n - 1);
    let slope = |k: usize| pchip_slope(xs, ys, k);
    let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
    let h = x1 - x0;
    let t = (x - x0) / h;
    // Cubic Hermite basis on [x0, x1].
    let h00 = (1.0 + 2.0 * t) * (1.0 - t) * (1.0 - t);
    let h10 = t * (1.0 - t) * (1.0 - t);
    let h01 = t * t * (3.0 - 2.0 * t);
    let h11 = t * t * (t - 1.0);
    (
        h00 * y0 + h10 * h * slope(i - 1) + h01 * y1 + h11 * h * slope(i),
        range,
    )
}

/// The PCHIP slope at point `k` of a table of at least three points.
fn pchip_slope(xs: &[f64], ys: &[f64], k: usize) -> f64 {
    let n = xs.len();
    let h = |j: usize| xs[j + 1] - xs[j];
    let d = |j: usize| (ys[j + 1] - ys[j]) / h(j);
    // One-sided three-point estimate at an end, kept to the data's shape.
    let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
        let m = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if m.signum() != d0.signum() || d0 == 0.0 {
            0.0
        } else if d0.signum() != d1.signum() && m.abs() > 3.0 * d0.abs() {
            3.0 * d0
        } else {
            m
        }
    };
    if k == 0 {
        return end(h(0), h(1), d(0), d(1));
    }
    if k == n - 1 {
        return end(h(n - 2), h(n - 3), d(n - 2), d(n - 3));
    }
    let (d0, d1) = (d(k - 1), d(k));
    if d0 * d1 <= 0.0 {
        return 0.0;
    }
    // Weighted harmonic mean of the neighbouring secants.
    let (w1, w2) = (2.0 * h(k) + h(k - 1), h(k) + 2.0 * h(k - 1));
    (w1 + w2) / (w1 / d0 + w2 / d1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_inside_and_clamps_outside() {
        let xs = [0.0, 1.0, 3.0];
        let ys = [0.0, 2.0, 6.0];
        assert_eq!(interpolate(&xs, &ys, 0.5), (1.0, TableRange::Inside));
        assert_eq!(interpolate(&xs, &ys, 2.0), (4.0, TableRange::Inside));
        assert_eq!(interpolate(&xs, &ys, 3.0), (6.0, TableRange::Inside));
        assert_eq!(interpolate(&xs, &ys, 0.0), (0.0, TableRange::Inside));
        assert_eq!(interpolate(&xs, &ys, -1.0), (0.0, TableRange::Below));
        assert_eq!(interpolate(&xs, &ys, 4.0), (6.0, TableRange::Above));
    }

    #[test]
    fn single_point_table_is_constant() {
        assert_eq!(interpolate(&[2.0], &[5.0], 2.0), (5.0, TableRange::Inside));
        assert_eq!(interpolate(&[2.0], &[5.0], 1.0), (5.0, TableRange::Below));
    }
}
