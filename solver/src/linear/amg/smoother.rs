//! A level's Gauss-Seidel smoother: the order its sweeps visit the rows in, and the sweeps fused
//! with the restriction before the coarse correction and the prolongation after it.
//!
//! *Order.* Rows are coloured greedily (no two rows of a colour coupled): a lexicographic sweep is
//! one long dependency chain (each row waits for the division of the previous one, about 10 ns a
//! row, measured), while within a colour no row reads another, so a colour runs at memory speed,
//! and red-black-like orderings smooth a Laplacian at least as well. A sweep over the whole level
//! colour after colour would stream every coefficient from memory once per colour (each colour's
//! rows share cache lines with the others'), so the level is cut into blocks of consecutive rows
//! and swept block by block, colour by colour within a block: each coefficient line is fetched
//! once per sweep and the block's other colours find it in cache. Any order is a Gauss-Seidel
//! sweep; the backward sweep is the exact reverse, so the smoother stays symmetric.
//!
//! *Fusion.* The residual restricted to the next level needs a row's neighbours final, i.e. the
//! blocks its couplings reach ([`SweepOrder::lag`] blocks either side) swept; it is computed that
//! many blocks behind the sweep, while their rows are still in cache, instead of in a pass of its
//! own. Likewise the backward sweep adds the coarse correction that many blocks ahead of itself.

use super::csr::Csr;

/// Rows per sweep block. A row's share of a sweep is about 80 bytes (four coefficients and their
/// columns, the row pointer, `1 / a_ii`, `b_i`, `x_i`); the swept block and the `lag` blocks
/// behind it that the restriction re-reads then stay well inside a 2 MiB L2 (this machine's,
/// Sapphire Rapids) with room for the coarse vectors.
pub(crate) const SWEEP_BLOCK_ROWS: usize = 2048;

/// The order a level's sweeps visit its rows in (see the module docs).
#[derive(Debug, Clone, Default)]
pub(crate) struct SweepOrder {
    /// Rows per block; block `k` holds rows `k b .. (k + 1) b` and the same positions of `order`.
    pub(crate) block_rows: usize,
    /// Rows in forward-sweep order: block by block, colour by colour within a block.
    pub(crate) order: Vec<u32>,
    /// Per block, the end (a position in `order`) of its leading rows whose couplings all come
    /// later in the sweep: from `x = 0` they read only zeros.
    pub(crate) from_zero_end: Vec<usize>,
    /// Per block, the start of its trailing rows whose couplings all come earlier in the sweep:
    /// right after a forward sweep their residual is zero (to round-off).
    pub(crate) settled_start: Vec<usize>,
    /// The furthest, in blocks, that any row's couplings reach.
    pub(crate) lag: usize,
}

impl SweepOrder {
    fn blocks(&self) -> usize {
        self.from_zero_end.len()
    }

    /// Positions of block `k` in `order` (equal to its rows).
    fn block(&self, k: usize) -> std::ops::Range<usize> {
        let n = self.order.len();
        (k * self.block_rows).min(n)..((k + 1) * self.block_rows).min(n)
    }
}

impl Csr {
    /// Colours the rows and sets the sweep order, in blocks of `block_rows` rows.
    pub(crate) fn colour(&mut self, block_rows: usize) {
        const NONE: u32 = u32::MAX;
        assert!(block_rows > 0, "sweep blocks hold at least one row");
        let n = self.n();
        let mut colour = vec![NONE; n];
        let mut used: Vec<u32> = Vec::new();
        let mut bandwidth = 0;
        for i in 0..n {
            used.clear();
            for k in self.row(i) {
                let j = self.col[k] as usize;
                bandwidth = bandwidth.max(i.abs_diff(j));
                if colour[j] != NONE {
                    used.push(colour[j]);
                }
            }
            colour[i] = (0..).find(|c| !used.contains(c)).unwrap_or(0);
        }
        let mut s = SweepOrder {
            block_rows,
            order: (0..n as u32).collect(),
            lag: bandwidth.div_ceil(block_rows),
            ..SweepOrder::default()
        };
        let blocks = n.div_ceil(block_rows);
        for k in 0..blocks {
            let range = s.block(k);
            // Colour by colour; within the first colour the rows coupled to an earlier block
            // last, within the block's last colour those coupled to a later block first, which
            // lengthens the runs the sweeps can shortcut (any order within a colour is the same
            // sweep).
            let last = range.clone().map(|i| colour[i]).max().unwrap_or(0);
            let reaches = |i: usize, before: bool| {
                self.row(i).any(|k| {
                    let j = self.col[k] as usize;
                    if before {
                        j < range.start
                    } else {
                        j >= range.end
                    }
                })
            };
            s.order[range.clone()].sort_by_key(|&i| {
                let (i, c) = (i as usize, colour[i as usize]);
                let tie = if c == 0 {
                    reaches(i, true)
                } else {
                    c == last && !reaches(i, false)
                };
                (c, tie)
            });
        }
        let mut position = vec![0usize; n];
        for (p, &i) in s.order.iter().enumerate() {
            position[i as usize] = p;
        }
        let all_after = |p: usize| {
            let i = s.order[p] as usize;
            self.row(i).all(|k| position[self.col[k] as usize] > p)
        };
        let all_before = |p: usize| {
            let i = s.order[p] as usize;
            self.row(i).all(|k| position[self.col[k] as usize] < p)
        };
        let (mut from_zero_end, mut settled_start) = (Vec::new(), Vec::new());
        for k in 0..blocks {
            let range = s.block(k);
            let mut end = range.start;
            while end < range.end && all_after(end) {
                end += 1;
            }
            let mut start = range.end;
            while start > end && all_before(start - 1) {
                start -= 1;
            }
            from_zero_end.push(end);
            settled_start.push(start);
        }
        (s.from_zero_end, s.settled_start) = (from_zero_end, settled_start);
        self.sweep = s;
    }

    /// `x_i = (b_i - sum_j a_ij x_j) / a_ii` for `rows`, in turn.
    fn relax<'a>(&self, rows: impl IntoIterator<Item = &'a u32>, b: &[f64], x: &mut [f64]) {
        for &i in rows {
            let i = i as usize;
            x[i] = (b[i] - self.off_diagonal_product(i, x)) * self.inv_diag[i];
        }
    }

    /// The pre-smoothing and the restriction of its residual: `x` = one forward sweep on
    /// `A x = b` from `x = 0` (whatever `x` holds on entry), and `coarse = P^T (b - A x)` for the
    /// aggregates `agg`.
    pub(crate) fn presmooth_and_restrict(
        &self,
        b: &[f64],
        x: &mut [f64],
        agg: &[u32],
        coarse: &mut [f64],
    ) {
        let s = &self.sweep;
        coarse.fill(0.0);
        let (mut zeroed, mut restricted) = (0, 0);
        for k in 0..s.blocks() {
            // The sweep of block k reads rows up to `lag` blocks on: zero them first.
            while zeroed < s.blocks() && zeroed <= k + s.lag {
                x[s.block(zeroed)].fill(0.0);
                zeroed += 1;
            }
            let range = s.block(k);
            for &i in &s.order[range.start..s.from_zero_end[k]] {
                let i = i as usize;
                x[i] = b[i] * self.inv_diag[i];
            }
            self.relax(&s.order[s.from_zero_end[k]..range.end], b, x);
            // Blocks `lag` behind are final: restrict their residual while they are in cache.
            while restricted + s.lag <= k {
                self.restrict_block(restricted, b, x, agg, coarse);
                restricted += 1;
            }
        }
        while restricted < s.blocks() {
            self.restrict_block(restricted, b, x, agg, coarse);
            restricted += 1;
        }
    }

    /// `coarse += P^T (b - A x)` over block `k`, skipping its settled rows.
    fn restrict_block(&self, k: usize, b: &[f64], x: &[f64], agg: &[u32], coarse: &mut [f64]) {
        let s = &self.sweep;
        for &i in &s.order[s.block(k).start..s.settled_start[k]] {
            let i = i as usize;
            coarse[agg[i] as usize] += b[i] - self.row_product(i, x);
        }
    }

    /// The prolongation of the coarse correction and the post-smoothing: `x += P coarse`, then
    /// one backward sweep (the forward sweep's exact reverse) on `A x = b`.
    pub(crate) fn prolong_and_postsmooth(
        &self,
        b: &[f64],
        x: &mut [f64],
        agg: &[u32],
        coarse: &[f64],
    ) {
        let s = &self.sweep;
        // Blocks from `corrected` on hold the correction.
        let mut corrected = s.blocks();
        for k in (0..s.blocks()).rev() {
            // The sweep of block k reads rows up to `lag` blocks back: correct them first.
            while corrected > k.saturating_sub(s.lag) {
                corrected -= 1;
                for i in s.block(corrected) {
                    x[i] += coarse[agg[i] as usize];
                }
            }
            self.relax(s.order[s.block(k)].iter().rev(), b, x);
        }
    }

    /// One plain Gauss-Seidel sweep in sweep order (`forward`) or its reverse: the reference the
    /// fused sweeps are tested against.
    #[cfg(test)]
    pub(crate) fn gauss_seidel(&self, b: &[f64], x: &mut [f64], forward: bool) {
        if forward {
            self.relax(&self.sweep.order, b, x);
        } else {
            self.relax(self.sweep.order.iter().rev(), b, x);
        }
    }
}
