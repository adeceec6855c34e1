//! Smooth node distributions on [0, 1] that cluster cells towards walls.
//!
//! Both maps are tanh stretchings (Vinokur-type) with exact end points `s(0) = 0`, `s(1) = 1`.
//! `ratio` is the ratio of the largest to the smallest cell spacing in the continuous limit,
//! `cosh^2(beta)`; a ratio of 1 gives uniform spacing. A ratio below 1 inverts the map (sinh
//! instead of tanh): the cells then grow towards the wall end(s), the spacing there `1 / ratio`
//! times the finest, which is how a wall-function mesh keeps its wall cell in the log layer
//! while the core is refined. Because the maps are smooth and fixed as the cell count grows,
//! refining a mesh keeps the discretisation second order.

/// How a distribution clusters its nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Clustering {
    /// Fine towards `s = 1` only (axis rows: nothing to resolve at the axis).
    TowardsEnd,
    /// Fine towards both ends (rows between walls, lips and shear layers; axial columns).
    BothEnds,
}

/// Maps the node fraction `xi` in [0, 1] to a position in [0, 1].
pub fn stretch(xi: f64, clustering: Clustering, ratio: f64) -> f64 {
    if xi <= 0.0 {
        return 0.0;
    }
    if xi >= 1.0 {
        return 1.0;
    }
    if (ratio - 1.0).abs() <= 1e-12 {
        return xi;
    }
    if ratio < 1.0 {
        // Spacing proportional to cosh(beta x): largest, cosh(beta) = 1 / ratio times the
        // finest, at the end(s) the tanh map would make finest.
        let beta = (1.0 / ratio).acosh();
        return match clustering {
            Clustering::TowardsEnd => (beta * xi).sinh() / beta.sinh(),
            Clustering::BothEnds => 0.5 * (1.0 + (beta * (2.0 * xi - 1.0)).sinh() / beta.sinh()),
        };
    }
    let beta = ratio.sqrt().acosh();
    match clustering {
        Clustering::TowardsEnd => (beta * xi).tanh() / beta.tanh(),
        Clustering::BothEnds => 0.5 * (1.0 + (beta * (2.0 * xi - 1.0)).tanh() / beta.tanh()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn end_points_are_exact_and_monotone() {
        for c in [Clustering::TowardsEnd, Clustering::BothEnds] {
            assert_eq!(stretch(0.0, c, 5.0), 0.0);
            assert_eq!(stretch(1.0, c, 5.0), 1.0);
            let mut last = 0.0;
            for i in 1..=100 {
                let s = stretch(i as f64 / 100.0, c, 5.0);
                assert!(s > last);
                last = s;
            }
        }
    }

    #[test]
    fn inverse_map_grows_cells_towards_the_wall_by_the_asked_ratio() {
        let n = 2000;
        for c in [Clustering::TowardsEnd, Clustering::BothEnds] {
            let ds = |i: usize| {
                stretch((i + 1) as f64 / n as f64, c, 0.25) - stretch(i as f64 / n as f64, c, 0.25)
            };
            let finest = (0..n).map(ds).fold(f64::INFINITY, f64::min);
            assert!(
                (ds(n - 1) / finest - 4.0).abs() < 0.01,
                "{c:?}: {}",
                ds(n - 1) / finest
            );
            let mut last = 0.0;
            for i in 1..=100 {
                let s = stretch(i as f64 / 100.0, c, 0.25);
                assert!(s > last);
                last = s;
            }
        }
    }

    #[test]
    fn spacing_ratio_matches_request() {
        let n = 2000;
        let ds = |i: usize| {
            stretch((i + 1) as f64 / n as f64, Clustering::TowardsEnd, 4.0)
                - stretch(i as f64 / n as f64, Clustering::TowardsEnd, 4.0)
        };
        let ratio = ds(0) / ds(n - 1);
        assert!((ratio - 4.0).abs() < 0.01, "ratio {ratio}");
    }
}
