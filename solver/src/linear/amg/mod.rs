//! Conjugate gradients preconditioned by aggregation algebraic multigrid (AMG) with a K-cycle,
//! for the symmetric positive-definite pressure correction on large meshes.
//!
//! The sparse Cholesky factor of a 2-D mesh costs about n^1.5 to compute (nested dissection) and
//! must be recomputed at every outer iteration because `a_P` changes; on 160k cells it is 45 % of
//! an iteration. This preconditioner costs O(n) per application, and its set-up per solve is one
//! pass over the coefficients:
//!
//! - *Hierarchy*, built once from the first matrix solved (the pattern never changes; with the
//!   potential-flow start that matrix is the geometric Laplacian `rho S.S/S.d`, whose anisotropy,
//!   the cells' aspect ratios, is what the aggregation must follow; `D = V/a_P` of the later
//!   pressure corrections varies smoothly over the cells): double pairwise aggregation (Notay 2010,
//!   "An aggregation-based algebraic multigrid method", ETNA 37): every cell is paired with its
//!   unpaired neighbour of strongest negative coupling `-a_ij`, then the pairs are paired again the
//!   same way, so an aggregate holds about four cells and anisotropic wall cells group along their
//!   strong direction. Unlike Notay, cells are visited in index order and a cell left without a
//!   free partner joins its strongest neighbour's aggregate instead of staying alone (singletons
//!   slowed the coarsening of the deepest levels to a ratio of 1.2 on the long port). Levels stop
//!   at [`COARSEST_CELLS`].
//! - *Coarse matrices*, refilled at every solve: Galerkin `A_c = P^T A P` with piecewise-constant
//!   `P`, i.e. coefficients summed over the cells of two aggregates (a precomputed position map).
//! - *Cycle*: one forward Gauss-Seidel sweep before and one backward sweep after the coarse
//!   correction (a symmetric smoother; rows in multicolour order block by block, the restriction
//!   and prolongation fused into the sweeps, see `smoother.rs`); on coarse
//!   levels the correction is itself up to two steps of flexible CG preconditioned by the next
//!   level (Notay & Vassilevski 2008, "Recursive Krylov-based multigrid cycles", NLAA 15), which
//!   makes plain aggregation converge independently of the mesh size; the coarsest level is
//!   factorised densely (faer).
//! - *Outer solver*: flexible CG, FCG(1), because the K-cycle is not a fixed linear operator.
//!
//! No Rust crate offers AMG on finite-volume matrices (sprs and faer have no multigrid), hence this
//! module. Everything is allocated at set-up; a solve allocates only the small dense coarsest
//! factor.
//!
//! Files: `csr.rs` (a level's matrix and kernels), `smoother.rs` (the sweeps and their order),
//! `cycle.rs` (the K-cycle), this one (hierarchy, refill, outer CG).

mod csr;
mod cycle;
mod smoother;
#[cfg(test)]
mod tests;

use crate::matrix::FvMatrix;
use csr::Csr;
use cycle::{fine_cycle, Level};
use faer::linalg::solvers::Llt;
use faer::{Mat, Side};
use smoother::SWEEP_BLOCK_ROWS;

/// Aggregation stops when a level has no more cells than this; that level is solved densely.
pub const COARSEST_CELLS: usize = 64;
/// Largest coarsest level the solver accepts when aggregation stalls above [`COARSEST_CELLS`]:
/// its dense factor (n^3 / 3 flops per solve) would otherwise outgrow the fine-level work.
pub const MAX_DENSE_CELLS: usize = 2000;

/// Why an [`AmgPcg`] solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AmgError {
    /// Aggregation stalled with this many cells on the coarsest level (above
    /// [`MAX_DENSE_CELLS`]): the mesh needs the direct solver.
    #[error("multigrid coarsening stalled at {0} cells (at most {MAX_DENSE_CELLS} are factorised densely); use solver.pressure_solver = \"direct\"")]
    Coarsening(usize),
    /// CG or the coarsest factorisation broke down (the matrix is not positive definite, or
    /// non-finite values appeared).
    #[error("multigrid: {0}")]
    Breakdown(String),
}

/// Outcome of an [`AmgPcg`] solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AmgReport {
    /// Flexible-CG iterations.
    pub iterations: usize,
    /// `|r|_2 / |r_0|_2` at the end, `r` CG's recursively updated residual (equal to `b - A x`
    /// up to round-off).
    pub relative_residual: f64,
}

/// Flexible CG with an aggregation-AMG K-cycle, for one fixed sparsity pattern.
#[derive(Debug)]
pub struct AmgPcg {
    /// Finest matrix and, per coefficient, the face it comes from: `2 f` upper, `2 f + 1` lower.
    fine: Csr,
    fine_slot: Vec<u32>,
    /// Coarser levels, finest first (built at the first solve).
    levels: Vec<Level>,
    built: bool,
    /// Rows per sweep block of the smoother ([`SWEEP_BLOCK_ROWS`]; smaller in tests).
    sweep_block_rows: usize,
    /// The CG vectors: residual, preconditioned residual, direction, A times direction.
    cg: [Vec<f64>; 4],
}

impl AmgPcg {
    /// A solver for matrices on the face addressing `owner`/`neighbour` (internal faces) of `n`
    /// cells; the hierarchy is built from the first matrix solved.
    pub fn new(n: usize, owner: &[usize], neighbour: &[usize]) -> AmgPcg {
        let mut count = vec![0u32; n + 1];
        for (&o, &nb) in owner.iter().zip(neighbour) {
            count[o + 1] += 1;
            count[nb + 1] += 1;
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let mut fill: Vec<u32> = count[..n].to_vec();
        let nnz = 2 * owner.len();
        let (mut col, mut slot) = (vec![0u32; nnz], vec![0u32; nnz]);
        for (f, (&o, &nb)) in owner.iter().zip(neighbour).enumerate() {
            let k = fill[o] as usize;
            (col[k], slot[k]) = (nb as u32, 2 * f as u32);
            fill[o] += 1;
            let k = fill[nb] as usize;
            (col[k], slot[k]) = (o as u32, 2 * f as u32 + 1);
            fill[nb] += 1;
        }
        AmgPcg {
            fine: Csr::new(count, col),
            fine_slot: slot,
            levels: Vec::new(),
            built: false,
            sweep_block_rows: SWEEP_BLOCK_ROWS,
            cg: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    /// Cells on every level, finest first.
    pub fn level_sizes(&self) -> Vec<usize> {
        std::iter::once(self.fine.n())
            .chain(self.levels.iter().map(|l| l.a.n()))
            .collect()
    }

    fn build_hierarchy(&mut self) {
        let mut levels: Vec<Level> = Vec::new();
        loop {
            let finer = levels.last().map_or(&self.fine, |l| &l.a);
            if finer.n() <= COARSEST_CELLS {
                break;
            }
            let (pairs, n_pairs) = finer.pairwise_aggregates();
            let (mut paired, position) = finer.galerkin_pattern(&pairs, n_pairs);
            finer.restrict_into(&pairs, &position, &mut paired);
            let (quads, n_quads) = paired.pairwise_aggregates();
            let agg: Vec<u32> = pairs.iter().map(|&p| quads[p as usize]).collect();
            if 2 * n_quads > finer.n() {
                // Coarsening stalled (rows without strong couplings). The K-cycle visits level
                // l up to 2^l times, so its cost stays bounded only while every level is at most
                // half the one above it (Notay & Vassilevski 2008, section 4).
                break;
            }
            let (mut a, position) = finer.galerkin_pattern(&agg, n_quads);
            // The next aggregation reads this level's coefficients.
            finer.restrict_into(&agg, &position, &mut a);
            let n = a.n();
            levels.push(Level {
                a,
                agg,
                position,
                r: vec![0.0; n],
                z: vec![0.0; n],
                c: vec![0.0; n],
                v: vec![0.0; n],
                d: vec![0.0; n],
                w: vec![0.0; n],
            });
        }
        self.levels = levels;
    }

    /// Copies `m` into the finest level and refills every coarse level.
    fn refill(&mut self, m: &FvMatrix) {
        self.fine.diag.copy_from_slice(&m.diag);
        for (v, &s) in self.fine.val.iter_mut().zip(&self.fine_slot) {
            let f = (s >> 1) as usize;
            *v = if s & 1 == 0 { m.upper[f] } else { m.lower[f] };
        }
        self.fine.invert_diagonal();
        if !self.built {
            self.build_hierarchy();
            self.fine.colour(self.sweep_block_rows);
            for level in &mut self.levels {
                level.a.colour(self.sweep_block_rows);
            }
            self.built = true;
        }
        for l in 0..self.levels.len() {
            let (done, rest) = self.levels.split_at_mut(l);
            let finer = done.last().map_or(&self.fine, |x| &x.a);
            let level = &mut rest[0];
            finer.restrict_into(&level.agg, &level.position, &mut level.a);
            level.a.invert_diagonal();
        }
    }

    /// The dense Cholesky factor of the coarsest level.
    fn coarsest_factor(&self) -> Result<Llt<f64>, AmgError> {
        let a = self.levels.last().map_or(&self.fine, |l| &l.a);
        let n = a.n();
        let mut dense = Mat::<f64>::zeros(n, n);
        for i in 0..n {
            dense[(i, i)] = a.diag[i];
            for k in a.row(i) {
                dense[(i, a.col[k] as usize)] += a.val[k];
            }
        }
        dense.llt(Side::Lower).map_err(|e| {
            AmgError::Breakdown(format!(
                "coarsest multigrid level not positive definite: {e:?}"
            ))
        })
    }

    /// Solves `m x = m.source` from the guess in `x` until `|r| <= relative_tolerance |r_0|`
    /// (or `|r| <= absolute_tolerance`), at most `max_iterations` CG steps.
    pub fn solve(
        &mut self,
        m: &FvMatrix,
        x: &mut [f64],
        relative_tolerance: f64,
        absolute_tolerance: f64,
        max_iterations: usize,
    ) -> Result<AmgReport, AmgError> {
        self.refill(m);
        let coarsest = self.levels.last().map_or(self.fine.n(), |l| l.a.n());
        if coarsest > MAX_DENSE_CELLS {
            return Err(AmgError::Coarsening(coarsest));
        }
        let coarsest = self.coarsest_factor()?;
        let [r, z, p, q] = &mut self.cg;
        self.fine.residual(&m.source, x, r);
        let r0 = norm(r);
        let mut report = AmgReport {
            iterations: 0,
            relative_residual: 0.0,
        };
        if !r0.is_finite() {
            return Err(AmgError::Breakdown(format!(
                "non-finite initial residual {r0}"
            )));
        }
        if r0 <= absolute_tolerance {
            return Ok(report);
        }
        let target = (relative_tolerance * r0).max(absolute_tolerance);
        let mut pq_previous = 0.0;
        for it in 1..=max_iterations {
            fine_cycle(&self.fine, &mut self.levels, &coarsest, r, z);
            // FCG(1): p = z - (z.q / p.q) p, orthogonal to the previous direction in A's norm.
            let beta = if it == 1 {
                0.0
            } else {
                -dot(z, q) / pq_previous
            };
            for (pi, zi) in p.iter_mut().zip(z.iter()) {
                *pi = zi + beta * *pi;
            }
            let (pq, pr) = self.fine.multiply_dots(p, q, r);
            if pq.is_nan() || pq <= 0.0 {
                return Err(AmgError::Breakdown(format!("CG broke down (p.Ap = {pq})")));
            }
            let alpha = pr / pq;
            let mut r2 = 0.0;
            for ((xi, ri), (&pi, &qi)) in x.iter_mut().zip(r.iter_mut()).zip(p.iter().zip(q.iter()))
            {
                *xi += alpha * pi;
                *ri -= alpha * qi;
                r2 += *ri * *ri;
            }
            pq_previous = pq;
            let rn = r2.sqrt();
            report.iterations = it;
            report.relative_residual = rn / r0;
            if !rn.is_finite() {
                return Err(AmgError::Breakdown(format!(
                    "non-finite residual at CG iteration {it}"
                )));
            }
            if rn <= target {
                break;
            }
        }
        Ok(report)
    }
}

/// `a . b`.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `|a|_2`.
fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}
