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
