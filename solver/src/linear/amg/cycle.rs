//! The K-cycle (Notay & Vassilevski 2008): Gauss-Seidel smoothing around a coarse correction
//! that is itself up to two flexible-CG steps preconditioned by the next level.

use super::csr::Csr;
use faer::linalg::solvers::{Llt, Solve};
use faer::MatMut;

/// The second inner CG step is skipped when the first has reduced the coarse residual by this
/// factor (Notay & Vassilevski 2008, t = 0.25).
const K_CYCLE_THRESHOLD: f64 = 0.25;

/// One level below the finest: its matrix, the map from the finer level and its work vectors.
#[derive(Debug, Clone)]
pub(crate) struct Level {
    pub(crate) a: Csr,
    /// Aggregate (cell of this level) of every cell of the finer level.
    pub(crate) agg: Vec<u32>,
    /// Position in `a.val` of every coefficient of the finer level (see `galerkin_pattern`).
    pub(crate) position: Vec<u32>,
    /// Work vectors: residual, correction, and four for the K-cycle's two CG steps.
    pub(crate) r: Vec<f64>,
    pub(crate) z: Vec<f64>,
    pub(crate) c: Vec<f64>,
    pub(crate) v: Vec<f64>,
    pub(crate) d: Vec<f64>,
    pub(crate) w: Vec<f64>,
}

/// `z = B r` on the finest level: pre-smooth, coarse correction, post-smooth.
pub(crate) fn fine_cycle(
    fine: &Csr,
    levels: &mut [Level],
    coarsest: &Llt<f64>,
    r: &[f64],
    z: &mut [f64],
) {
    let Some((first, rest)) = levels.split_first_mut() else {
        // No coarse level (a mesh of at most `COARSEST_CELLS`, or aggregation stalled at once and
        // the mesh is below `MAX_DENSE_CELLS`): solve it exactly.
        z.copy_from_slice(r);
        let n = z.len();
        coarsest.solve_in_place(MatMut::from_column_major_slice_mut(z, n, 1));
        return;
    };
    fine.presmooth_and_restrict(r, z, &first.agg, &mut first.r);
    coarse_correction(first, rest, coarsest);
    fine.prolong_and_postsmooth(r, z, &first.agg, &first.z);
}

/// Solves approximately `A_l z_l = r_l` on `level`: densely on the coarsest, else by the K-cycle
/// (up to two flexible-CG steps preconditioned by [`cycle`]).
fn coarse_correction(level: &mut Level, rest: &mut [Level], coarsest: &Llt<f64>) {
    if rest.is_empty() {
        level.z.copy_from_slice(&level.r);
        let n = level.z.len();
        coarsest.solve_in_place(MatMut::from_column_major_slice_mut(&mut level.z, n, 1));
        return;
    }
    // First step: c = B r, v = A c, z = (c.r / c.v) c.
    cycle(level, rest, coarsest, Which::R);
    let (rho1, alpha1) = level.a.multiply_dots(&level.c, &mut level.v, &level.r);
    if rho1.is_nan() || rho1 <= 0.0 {
        level.z.fill(0.0);
        return;
    }
    // The residual after the first step, kept in w, with both norms.
    let s1 = alpha1 / rho1;
    let (mut r2, mut w2) = (0.0, 0.0);
    for ((w, &r), &v) in level.w.iter_mut().zip(&level.r).zip(&level.v) {
        *w = r - s1 * v;
        r2 += r * r;
        w2 += *w * *w;
    }
    if w2.sqrt() <= K_CYCLE_THRESHOLD * r2.sqrt() {
        for (z, &c) in level.z.iter_mut().zip(&level.c) {
            *z = s1 * c;
        }
        return;
    }
    // Second step from the residual w: d = B w, then the two-term minimisation.
    cycle(level, rest, coarsest, Which::W);
    let (mut gamma, mut alpha2, mut beta) = (0.0, 0.0, 0.0);
    let a = &level.a;
    for i in 0..level.d.len() {
        let ad = a.row_product(i, &level.d);
        gamma += level.d[i] * level.v[i];
        alpha2 += level.d[i] * level.w[i];
        beta += level.d[i] * ad;
    }
    let rho2 = beta - gamma * gamma / rho1;
    let (s1, s2) = if rho2 > 0.0 {
        (s1 - gamma * alpha2 / (rho1 * rho2), alpha2 / rho2)
    } else {
        (s1, 0.0)
    };
    for ((z, &c), &d) in level.z.iter_mut().zip(&level.c).zip(&level.d) {
        *z = s1 * c + s2 * d;
    }
}

/// Which residual of a level [`cycle`] reads (`r`, or the K-cycle's second residual `w`); the
/// result goes to `c` for `r` and to `d` for `w`.
#[derive(Clone, Copy)]
enum Which {
    R,
    W,
}

/// One multigrid cycle on `level` for its residual `which`: pre-smooth, coarse correction on the
/// next level, post-smooth.
fn cycle(level: &mut Level, rest: &mut [Level], coarsest: &Llt<f64>, which: Which) {
    let (b, out) = match which {
        Which::R => (&level.r, &mut level.c),
        Which::W => (&level.w, &mut level.d),
    };
    let (next, deeper) = rest
        .split_first_mut()
        .expect("cycle runs above the coarsest");
    level
        .a
        .presmooth_and_restrict(b, out, &next.agg, &mut next.r);
    coarse_correction(next, deeper, coarsest);
    level.a.prolong_and_postsmooth(b, out, &next.agg, &next.z);
}
