//! One multigrid level's matrix: compressed rows with the diagonal apart, and its kernels
//! (products, residuals, pairwise aggregation, Galerkin restriction; the smoother is in
//! `smoother.rs`).

use super::smoother::SweepOrder;

/// A neighbour is a candidate partner when its coupling is at least this fraction of the cell's
/// strongest (Notay 2010 uses 0.25).
const STRONG_COUPLING: f64 = 0.25;

/// A level's matrix in compressed rows with the diagonal kept apart, and the order its
/// Gauss-Seidel sweeps follow.
#[derive(Debug, Clone)]
pub(crate) struct Csr {
    pub(crate) row_ptr: Vec<u32>,
    pub(crate) col: Vec<u32>,
    pub(crate) val: Vec<f64>,
    pub(crate) diag: Vec<f64>,
    /// `1 / diag`, refreshed with the coefficients.
    pub(crate) inv_diag: Vec<f64>,
    /// The smoother's row order; empty until [`Csr::colour`] sets it.
    pub(crate) sweep: SweepOrder,
}

impl Csr {
    pub(crate) fn new(row_ptr: Vec<u32>, col: Vec<u32>) -> Csr {
        let (n, nnz) = (row_ptr.len() - 1, col.len());
        Csr {
            row_ptr,
            col,
            val: vec![0.0; nnz],
            diag: vec![0.0; n],
            inv_diag: vec![0.0; n],
            sweep: SweepOrder::default(),
        }
    }

    pub(crate) fn n(&self) -> usize {
        self.diag.len()
    }

    pub(crate) fn row(&self, i: usize) -> std::ops::Range<usize> {
        self.row_ptr[i] as usize..self.row_ptr[i + 1] as usize
    }

    /// `sum_k a_ik x_k` over the off-diagonal coefficients of row `i`.
    #[inline(always)]
    pub(crate) fn off_diagonal_product(&self, i: usize, x: &[f64]) -> f64 {
        let r = self.row(i);
        self.col[r.clone()]
            .iter()
            .zip(&self.val[r])
            .map(|(&j, &a)| a * x[j as usize])
            .sum()
    }

    /// `(A x)_i`.
    #[inline(always)]
    pub(crate) fn row_product(&self, i: usize, x: &[f64]) -> f64 {
        self.diag[i] * x[i] + self.off_diagonal_product(i, x)
    }

    /// `out = b - A x`.
    pub(crate) fn residual(&self, b: &[f64], x: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = b[i] - self.row_product(i, x);
        }
    }

    /// `out = A x`, returning `(x.out, x.y)`.
    pub(crate) fn multiply_dots(&self, x: &[f64], out: &mut [f64], y: &[f64]) -> (f64, f64) {
        let (mut xo, mut xy) = (0.0, 0.0);
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.row_product(i, x);
            xo += x[i] * *o;
            xy += x[i] * y[i];
        }
        (xo, xy)
    }

    /// Refreshes `inv_diag` from `diag`.
    pub(crate) fn invert_diagonal(&mut self) {
        for (inv, d) in self.inv_diag.iter_mut().zip(&self.diag) {
            *inv = 1.0 / d;
        }
    }

    /// Pairs every row with its unpaired neighbour of strongest negative coupling (when that is
    /// at least [`STRONG_COUPLING`] of the row's strongest): (aggregate of each row, count).
    pub(crate) fn pairwise_aggregates(&self) -> (Vec<u32>, usize) {
        const FREE: u32 = u32::MAX;
        let mut agg = vec![FREE; self.n()];
        let mut count = 0u32;
        for i in 0..self.n() {
            if agg[i] != FREE {
                continue;
            }
            let strongest = self.row(i).map(|k| -self.val[k]).fold(0.0, f64::max);
            // The strongly coupled neighbour with the largest -a_ij among those `eligible`.
            let strongest_neighbour = |eligible: &dyn Fn(usize) -> bool| {
                self.row(i)
                    .filter(|&k| {
                        -self.val[k] >= STRONG_COUPLING * strongest
                            && eligible(self.col[k] as usize)
                    })
                    .max_by(|&a, &b| (-self.val[a]).total_cmp(&-self.val[b]))
                    .map(|k| self.col[k] as usize)
            };
            let (partner, joined) = if strongest > 0.0 {
                let partner = strongest_neighbour(&|j| agg[j] == FREE);
                // No free partner: join the aggregate of the strongest neighbour, so that every
                // pass at least halves the level (a singleton would slow the coarsening to a
                // crawl on the coarse levels of a long port).
                let joined = partner
                    .is_none()
                    .then(|| strongest_neighbour(&|_| true).map(|j| agg[j]))
                    .flatten();
                (partner, joined)
            } else {
                (None, None)
            };
            if let Some(j) = partner {
                agg[i] = count;
                agg[j] = count;
                count += 1;
            } else if let Some(a) = joined {
                agg[i] = a;
            } else {
                agg[i] = count;
                count += 1;
            }
        }
        (agg, count as usize)
    }

    /// The pattern of the Galerkin matrix on aggregates `agg` (`n_coarse` of them) and, for every
    /// coefficient of `self`, its position in the coarse values ([`INSIDE`] when both cells are in
    /// one aggregate, so it adds to the coarse diagonal).
    pub(crate) fn galerkin_pattern(&self, agg: &[u32], n_coarse: usize) -> (Csr, Vec<u32>) {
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
    pub(crate) fn restrict_into(&self, agg: &[u32], position: &[u32], coarse: &mut Csr) {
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
pub(crate) const INSIDE: u32 = u32::MAX;
