//! Conjugate gradients preconditioned by aggregation algebraic multigrid (AMG) with a K-cycle,
//! for the symmetric positive-definite pressure correction on large meshes.
//!
//! The sparse Cholesky factor of a 2-D mesh costs about n^1.5 to compute (nested dissection) and
//! must be recomputed at every outer iteration because `a_P` changes; on 160k cells it is 45 % of
//! an iteration. This preconditioner costs O(n) per application, and its set-up per solve is one
//! pass over the coefficients:
//!
//! - *Hierarchy*, built once from the first matrix (the pattern never changes and the coefficients
//!   change smoothly): double pairwise aggregation (Notay 2010, "An aggregation-based algebraic
//!   multigrid method", ETNA 37): every cell is paired with its unpaired neighbour of strongest
//!   negative coupling `-a_ij`, then the pairs are paired again the same way, so an aggregate holds
//!   up to four cells and anisotropic wall cells group along their strong direction. Levels stop at
//!   [`COARSEST_CELLS`].
//! - *Coarse matrices*, refilled at every solve: Galerkin `A_c = P^T A P` with piecewise-constant
//!   `P`, i.e. coefficients summed over the cells of two aggregates (a precomputed position map).
//! - *Cycle*: one forward Gauss-Seidel sweep before and one backward sweep after the coarse
//!   correction (a symmetric smoother); on coarse levels the correction is itself two steps of
//!   flexible CG preconditioned by the next level (Notay & Vassilevski 2008, "Recursive
//!   Krylov-based multigrid cycles", NLAA 15), which makes plain aggregation converge
//!   independently of the mesh size; the coarsest level is factorised densely (faer).
//! - *Outer solver*: flexible CG, FCG(1), because the K-cycle is not a fixed linear operator.
//!
//! No Rust crate offers AMG on finite-volume matrices (sprs and faer have no multigrid), hence this
//! module. Everything is allocated at set-up; a solve allocates only the small dense coarsest
//! factor.

use crate::matrix::FvMatrix;
use faer::linalg::solvers::{Llt, Solve};
use faer::{Mat, MatMut, Side};

/// Aggregation stops when a level has no more cells than this; that level is solved densely.
pub const COARSEST_CELLS: usize = 200;
/// A neighbour is a candidate partner when its coupling is at least this fraction of the cell's
/// strongest (Notay 2010 uses 0.25).
const STRONG_COUPLING: f64 = 0.25;
/// K-cycle: the second inner CG step is skipped when the first has reduced the coarse residual
/// by this factor (Notay & Vassilevski 2008, t = 0.25).
const K_CYCLE_THRESHOLD: f64 = 0.25;

/// A level's matrix in compressed rows with the diagonal kept apart, and the multicolour order
/// its Gauss-Seidel sweeps follow.
#[derive(Debug, Clone)]
struct Csr {
    row_ptr: Vec<u32>,
    col: Vec<u32>,
    val: Vec<f64>,
    diag: Vec<f64>,
    /// `1 / diag`, refreshed with the coefficients.
    inv_diag: Vec<f64>,
    /// Rows grouped by colour (no two rows of a colour are coupled); empty until coloured.
    order: Vec<u32>,
    /// Where the last colour starts in `order`.
    last_colour_start: usize,
}

impl Csr {
    fn new(row_ptr: Vec<u32>, col: Vec<u32>) -> Csr {
        let (n, nnz) = (row_ptr.len() - 1, col.len());
        Csr {
            row_ptr,
            col,
            val: vec![0.0; nnz],
            diag: vec![0.0; n],
            inv_diag: vec![0.0; n],
            order: Vec::new(),
            last_colour_start: 0,
        }
    }

    fn n(&self) -> usize {
        self.diag.len()
    }

    fn row(&self, i: usize) -> std::ops::Range<usize> {
        self.row_ptr[i] as usize..self.row_ptr[i + 1] as usize
    }

    /// `sum_k a_ik x_k` over the off-diagonal coefficients of row `i`.
    #[inline(always)]
    fn off_diagonal_product(&self, i: usize, x: &[f64]) -> f64 {
        let r = self.row(i);
        self.col[r.clone()]
            .iter()
            .zip(&self.val[r])
            .map(|(&j, &a)| a * x[j as usize])
            .sum()
    }

    /// `out = b - A x`.
    fn residual(&self, b: &[f64], x: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = b[i] - self.diag[i] * x[i] - self.off_diagonal_product(i, x);
        }
    }

    /// `coarse += P^T (b - A x)` (coarse zeroed first), skipping the rows of the last colour:
    /// right after a forward sweep their residual is zero to round-off (each was relaxed last,
    /// and no row of a colour reads another of that colour).
    fn restrict_residual_after_sweep(&self, b: &[f64], x: &[f64], agg: &[u32], coarse: &mut [f64]) {
        coarse.fill(0.0);
        for &i in &self.order[..self.last_colour_start] {
            let i = i as usize;
            coarse[agg[i] as usize] += b[i] - self.diag[i] * x[i] - self.off_diagonal_product(i, x);
        }
    }

    /// `out = A x`, returning `(x.out, x.y)`.
    fn multiply_dots(&self, x: &[f64], out: &mut [f64], y: &[f64]) -> (f64, f64) {
        let (mut xo, mut xy) = (0.0, 0.0);
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.diag[i] * x[i] + self.off_diagonal_product(i, x);
            xo += x[i] * *o;
            xy += x[i] * y[i];
        }
        (xo, xy)
    }

    /// Greedy multicolouring: rows ordered colour by colour. A lexicographic Gauss-Seidel sweep
    /// is one long dependency chain (each row waits for the division of the previous one: about
    /// 10 ns a row, measured); within a colour no row reads another, so the sweep runs at
    /// memory speed, and red-black-like orderings smooth a Laplacian at least as well.
    fn colour(&mut self) {
        const NONE: u32 = u32::MAX;
        let n = self.n();
        let mut colour = vec![NONE; n];
        let mut used: Vec<usize> = Vec::new();
        for i in 0..n {
            used.clear();
            used.extend(self.row(i).filter_map(|k| {
                let c = colour[self.col[k] as usize];
                (c != NONE).then_some(c as usize)
            }));
            colour[i] = (0..).find(|c| !used.contains(c)).unwrap_or(0) as u32;
        }
        let mut order: Vec<u32> = (0..n as u32).collect();
        order.sort_by_key(|&i| colour[i as usize]);
        let last = order.last().map_or(0, |&i| colour[i as usize]);
        self.last_colour_start = order.partition_point(|&i| colour[i as usize] < last);
        self.order = order;
    }

    /// Refreshes `inv_diag` from `diag`.
    fn invert_diagonal(&mut self) {
        for (inv, d) in self.inv_diag.iter_mut().zip(&self.diag) {
            *inv = 1.0 / d;
        }
    }

    /// One Gauss-Seidel sweep on `A x = b` in colour order (`forward`) or its reverse.
    fn gauss_seidel(&self, b: &[f64], x: &mut [f64], forward: bool) {
        let mut relax = |i: u32| {
            let i = i as usize;
            x[i] = (b[i] - self.off_diagonal_product(i, x)) * self.inv_diag[i];
        };
        if forward {
            self.order.iter().copied().for_each(&mut relax);
        } else {
            self.order.iter().rev().copied().for_each(&mut relax);
        }
    }

    /// Pairs every row with its unpaired neighbour of strongest negative coupling (when that is
    /// at least [`STRONG_COUPLING`] of the row's strongest): (aggregate of each row, count).
    fn pairwise_aggregates(&self) -> (Vec<u32>, usize) {
        const FREE: u32 = u32::MAX;
        let mut agg = vec![FREE; self.n()];
        let mut count = 0u32;
        for i in 0..self.n() {
            if agg[i] != FREE {
                continue;
            }
            let strongest = self.row(i).map(|k| -self.val[k]).fold(0.0, f64::max);
            let partner = self
                .row(i)
                .filter(|&k| {
                    let j = self.col[k] as usize;
                    agg[j] == FREE && j != i && -self.val[k] >= STRONG_COUPLING * strongest
                })
                .max_by(|&a, &b| (-self.val[a]).total_cmp(&-self.val[b]))
                .map(|k| self.col[k] as usize);
            if let Some(j) = partner.filter(|_| strongest > 0.0) {
                agg[i] = count;
                agg[j] = count;
                count += 1;
                continue;
            }
            // No free partner: join the aggregate of the strongest neighbour, so that every
            // pass at least halves the level (a singleton would slow the coarsening to a crawl
            // on the coarse levels of a long port).
            let joined = self
                .row(i)
                .filter(|&k| -self.val[k] >= STRONG_COUPLING * strongest && strongest > 0.0)
                .max_by(|&a, &b| (-self.val[a]).total_cmp(&-self.val[b]))
                .map(|k| agg[self.col[k] as usize]);
            agg[i] = match joined {
                Some(a) => a,
                None => {
                    count += 1;
                    count - 1
                }
            };
        }
        (agg, count as usize)
    }

    /// The pattern of the Galerkin matrix on aggregates `agg` (`n_coarse` of them) and, for every
    /// coefficient of `self`, its position in the coarse values ([`INSIDE`] when both cells are in
    /// one aggregate, so it adds to the coarse diagonal).
    fn galerkin_pattern(&self, agg: &[u32], n_coarse: usize) -> (Csr, Vec<u32>) {
        let mut members: Vec<Vec<usize>> = vec![Vec::new(); n_coarse];
        for (i, &a) in agg.iter().enumerate() {
            members[a as usize].push(i);
        }
        let mut row_ptr = vec![0u32; n_coarse + 1];
        let mut col = Vec::new();
        let mut position = vec![INSIDE; self.val.len()];
        let mut seen: Vec<u32> = vec![u32::MAX; n_coarse];
        for (ci, cells) in members.iter().enumerate() {
            let start = col.len();
            for &i in cells {
                for k in self.row(i) {
                    let cj = agg[self.col[k] as usize];
                    if cj as usize == ci {
                        continue;
                    }
                    if seen[cj as usize] == u32::MAX || (seen[cj as usize] as usize) < start {
                        seen[cj as usize] = col.len() as u32;
                        col.push(cj);
                    }
                    position[k] = seen[cj as usize];
                }
            }
            row_ptr[ci + 1] = col.len() as u32;
        }
        (Csr::new(row_ptr, col), position)
    }

    /// Refills `coarse` (pattern from [`Csr::galerkin_pattern`]) with `P^T A P`.
    fn restrict_into(&self, agg: &[u32], position: &[u32], coarse: &mut Csr) {
        coarse.val.fill(0.0);
        coarse.diag.fill(0.0);
        for i in 0..self.n() {
            let ci = agg[i] as usize;
            let mut d = self.diag[i];
            for k in self.row(i) {
                match position[k] {
                    INSIDE => d += self.val[k],
                    pos => coarse.val[pos as usize] += self.val[k],
                }
            }
            coarse.diag[ci] += d;
        }
    }
}

/// Position marker of a coefficient inside one aggregate.
const INSIDE: u32 = u32::MAX;

/// One level below the finest: its matrix, the map from the finer level and its work vectors.
#[derive(Debug, Clone)]
struct Level {
    a: Csr,
    /// Aggregate (cell of this level) of every cell of the finer level.
    agg: Vec<u32>,
    /// Position in `a.val` of every coefficient of the finer level (see `galerkin_pattern`).
    position: Vec<u32>,
    /// Work vectors: residual, correction, and four for the K-cycle's two CG steps.
    r: Vec<f64>,
    z: Vec<f64>,
    c: Vec<f64>,
    v: Vec<f64>,
    d: Vec<f64>,
    w: Vec<f64>,
}

/// Outcome of an [`AmgPcg`] solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AmgReport {
    /// Flexible-CG iterations.
    pub iterations: usize,
    /// `|b - A x|_2 / |b - A x_0|_2` at the end.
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
            cg: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    /// Number of levels, the finest included (1 before the first solve).
    pub fn n_levels(&self) -> usize {
        1 + self.levels.len()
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
            if n_quads * 10 > finer.n() * 9 {
                break; // aggregation stalled: no strong couplings left to merge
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
            self.fine.colour();
            for level in &mut self.levels {
                level.a.colour();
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
    fn coarsest_factor(&self) -> Result<Llt<f64>, String> {
        let a = self.levels.last().map_or(&self.fine, |l| &l.a);
        let n = a.n();
        let mut dense = Mat::<f64>::zeros(n, n);
        for i in 0..n {
            dense[(i, i)] = a.diag[i];
            for k in a.row(i) {
                dense[(i, a.col[k] as usize)] += a.val[k];
            }
        }
        dense
            .llt(Side::Lower)
            .map_err(|e| format!("coarsest multigrid level not positive definite: {e:?}"))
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
    ) -> Result<AmgReport, String> {
        self.refill(m);
        let coarsest = self.coarsest_factor()?;
        let [r, z, p, q] = &mut self.cg;
        self.fine.residual(&m.source, x, r);
        let r0 = norm(r);
        let mut report = AmgReport {
            iterations: 0,
            relative_residual: 0.0,
        };
        if !r0.is_finite() {
            return Err(format!("non-finite initial residual {r0}"));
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
                return Err(format!("multigrid CG broke down (p.Ap = {pq})"));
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
                return Err(format!("non-finite residual at CG iteration {it}"));
            }
            if rn <= target {
                break;
            }
        }
        Ok(report)
    }
}

/// `z = B r` on the finest level: pre-smooth, coarse correction, post-smooth.
fn fine_cycle(fine: &Csr, levels: &mut [Level], coarsest: &Llt<f64>, r: &[f64], z: &mut [f64]) {
    if levels.is_empty() {
        // A mesh no larger than the coarsest level: solve it exactly.
        z.copy_from_slice(r);
        let n = z.len();
        coarsest.solve_in_place(MatMut::from_column_major_slice_mut(z, n, 1));
        return;
    }
    z.fill(0.0);
    fine.gauss_seidel(r, z, true);
    if let Some((first, rest)) = levels.split_first_mut() {
        fine.restrict_residual_after_sweep(r, z, &first.agg, &mut first.r);
        coarse_correction(first, rest, coarsest);
        for (zi, &a) in z.iter_mut().zip(&first.agg) {
            *zi += first.z[a as usize];
        }
    }
    fine.gauss_seidel(r, z, false);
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
        let ad = a.diag[i] * level.d[i] + a.off_diagonal_product(i, &level.d);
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
    out.fill(0.0);
    level.a.gauss_seidel(b, out, true);
    let (next, deeper) = rest
        .split_first_mut()
        .expect("cycle runs above the coarsest");
    level
        .a
        .restrict_residual_after_sweep(b, out, &next.agg, &mut next.r);
    coarse_correction(next, deeper, coarsest);
    for (oi, &a) in out.iter_mut().zip(&next.agg) {
        *oi += next.z[a as usize];
    }
    level.a.gauss_seidel(b, out, false);
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 5-point finite-volume Laplacian of an `nx` x `ny` grid of cells with spacings `hx`,
    /// `hy` (anisotropic when they differ), Dirichlet (p = 0) on the left edge and zero gradient
    /// elsewhere: the shape of the pressure correction of a port with its outlet on one side.
    fn laplacian(nx: usize, ny: usize, hx: f64, hy: f64) -> (Vec<usize>, Vec<usize>, FvMatrix) {
        let id = |i: usize, j: usize| j * nx + i;
        let (mut owner, mut neighbour, mut coeff) = (Vec::new(), Vec::new(), Vec::new());
        for j in 0..ny {
            for i in 0..nx {
                if i + 1 < nx {
                    owner.push(id(i, j));
                    neighbour.push(id(i + 1, j));
                    coeff.push(hy / hx);
                }
                if j + 1 < ny {
                    owner.push(id(i, j));
                    neighbour.push(id(i, j + 1));
                    coeff.push(hx / hy);
                }
            }
        }
        let n = nx * ny;
        let mut diag = vec![0.0; n];
        for ((&o, &nb), &a) in owner.iter().zip(&neighbour).zip(&coeff) {
            diag[o] += a;
            diag[nb] += a;
        }
        for j in 0..ny {
            diag[id(0, j)] += 2.0 * hy / hx; // boundary face at half a cell
        }
        let off: Vec<f64> = coeff.iter().map(|a| -a).collect();
        // A smooth right-hand side with a sharp feature, like a correction's mass imbalance.
        let source = (0..n)
            .map(|c| ((c % nx) as f64 * 0.37).sin() + if c == n / 2 { 10.0 } else { 0.0 })
            .collect();
        let m = FvMatrix {
            diag,
            upper: off.clone(),
            lower: off,
            source,
        };
        (owner, neighbour, m)
    }

    fn dense_solve(n: usize, owner: &[usize], neighbour: &[usize], m: &FvMatrix) -> Vec<f64> {
        let mut a = Mat::<f64>::zeros(n, n);
        for i in 0..n {
            a[(i, i)] = m.diag[i];
        }
        for f in 0..owner.len() {
            a[(owner[f], neighbour[f])] = m.upper[f];
            a[(neighbour[f], owner[f])] = m.lower[f];
        }
        let mut x = m.source.clone();
        a.llt(Side::Lower)
            .unwrap()
            .solve_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 1));
        x
    }

    #[test]
    fn solution_matches_a_dense_cholesky_solve() {
        let (nx, ny) = (40, 24);
        let (owner, neighbour, m) = laplacian(nx, ny, 1.0, 0.25);
        let exact = dense_solve(nx * ny, &owner, &neighbour, &m);
        let mut amg = AmgPcg::new(nx * ny, &owner, &neighbour);
        let mut x = vec![0.0; nx * ny];
        let rep = amg.solve(&m, &mut x, 1e-12, 0.0, 200).unwrap();
        assert!(rep.relative_residual <= 1e-12, "{rep:?}");
        assert!(amg.n_levels() >= 3, "{:?}", amg.level_sizes());
        let scale = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for (a, b) in x.iter().zip(&exact) {
            assert!((a - b).abs() <= 1e-9 * scale, "{a} vs {b}");
        }
    }

    #[test]
    fn coarse_matrices_are_the_galerkin_product() {
        let (nx, ny) = (30, 20);
        let (owner, neighbour, m) = laplacian(nx, ny, 1.0, 0.5);
        let mut amg = AmgPcg::new(nx * ny, &owner, &neighbour);
        amg.refill(&m);
        // Dense A and P (piecewise constant) of the first coarse level, then P^T A P.
        let level = &amg.levels[0];
        let (n, nc) = (nx * ny, level.a.n());
        let mut a = Mat::<f64>::zeros(n, n);
        for i in 0..n {
            a[(i, i)] = m.diag[i];
        }
        for f in 0..owner.len() {
            a[(owner[f], neighbour[f])] = m.upper[f];
            a[(neighbour[f], owner[f])] = m.lower[f];
        }
        let mut p = Mat::<f64>::zeros(n, nc);
        for (i, &g) in level.agg.iter().enumerate() {
            p[(i, g as usize)] = 1.0;
        }
        let galerkin = p.transpose() * &a * &p;
        let mut coarse = Mat::<f64>::zeros(nc, nc);
        for i in 0..nc {
            coarse[(i, i)] = level.a.diag[i];
            for k in level.a.row(i) {
                coarse[(i, level.a.col[k] as usize)] += level.a.val[k];
            }
        }
        for i in 0..nc {
            for j in 0..nc {
                assert!(
                    (galerkin[(i, j)] - coarse[(i, j)]).abs() < 1e-12,
                    "({i}, {j})"
                );
            }
        }
        // Every aggregate holds between one and (with joined leftovers) a handful of cells,
        // and the level is at most half the size of the fine one.
        let mut size = vec![0usize; nc];
        level.agg.iter().for_each(|&g| size[g as usize] += 1);
        assert!(size.iter().all(|&s| (1..=8).contains(&s)), "{size:?}");
        assert!(2 * nc <= n, "{nc} of {n}");
    }

    #[test]
    fn iterations_do_not_grow_with_the_mesh() {
        // The K-cycle's point: CG iterations to a fixed reduction stay about constant under
        // refinement (plain-aggregation V-cycles grow with the number of levels).
        let its = |k: usize| {
            let (owner, neighbour, m) = laplacian(16 * k, 8 * k, 1.0, 0.5);
            let n = m.diag.len();
            let mut amg = AmgPcg::new(n, &owner, &neighbour);
            let mut x = vec![0.0; n];
            amg.solve(&m, &mut x, 1e-8, 0.0, 200).unwrap().iterations
        };
        let (coarse, fine) = (its(2), its(16));
        assert!(
            fine <= coarse + 6,
            "{coarse} iterations at 32x16, {fine} at 256x128"
        );
    }

    #[test]
    fn a_zero_right_hand_side_returns_at_once_and_breakdown_is_an_error() {
        let (owner, neighbour, mut m) = laplacian(20, 20, 1.0, 1.0);
        m.source.fill(0.0);
        let mut amg = AmgPcg::new(400, &owner, &neighbour);
        let mut x = vec![0.0; 400];
        assert_eq!(amg.solve(&m, &mut x, 1e-6, 0.0, 50).unwrap().iterations, 0);
        // An indefinite matrix (negated) cannot be solved by CG: an error, not a wrong answer.
        for d in &mut m.diag {
            *d = -*d;
        }
        m.source.fill(1.0);
        assert!(amg.solve(&m, &mut x, 1e-6, 0.0, 50).is_err());
    }
}
