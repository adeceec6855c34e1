//! The face loops of BiCGStab-DILU for `K` equations that share their off-diagonal coefficients
//! (the two momentum components): each pass reads the face addressing and the shared
//! coefficients once for all `K` and updates every equation's arrays in turn, each with the same
//! operations in the same order as alone. `K = 1` is the scalar solve.
//!
//! Faces are sorted by owner with owner < neighbour, so the DILU factorisation and its forward
//! sweep run over the faces in order and the backward sweep in reverse.

use std::ops::Range;

/// Each row's faces in the owner-sorted face list and how far the faces reach.
#[derive(Debug, Clone)]
pub(super) struct Rows {
    /// Row i owns faces `owner_start[i]..owner_start[i + 1]`.
    pub owner_start: Vec<u32>,
    /// The largest `neighbour - owner` of any face.
    pub bandwidth: usize,
}

impl Rows {
    /// The rows of `n` cells with internal faces `faces`, which must be sorted by owner with
    /// owner < neighbour (the mesh's face order; the sweeps rely on it).
    pub fn new(n: usize, faces: &[[u32; 2]]) -> Rows {
        let mut owner_start = vec![0u32; n + 1];
        let mut bandwidth = 0;
        for (f, &[p, nb]) in faces.iter().enumerate() {
            assert!(
                p < nb && (f == 0 || faces[f - 1][0] <= p),
                "face {f}: faces must be sorted by owner, owner < neighbour"
            );
            owner_start[p as usize + 1] += 1;
            bandwidth = bandwidth.max((nb - p) as usize);
        }
        for i in 0..n {
            owner_start[i + 1] += owner_start[i];
        }
        Rows {
            owner_start,
            bandwidth,
        }
    }

    /// Number of rows (cells).
    pub fn n(&self) -> usize {
        self.owner_start.len() - 1
    }

    /// Number of chunks of [`CHUNK_ROWS`] rows the fused passes go by.
    pub fn chunks(&self) -> usize {
        self.n().div_ceil(CHUNK_ROWS)
    }

    /// Chunk `c`: its rows and the faces they own.
    pub fn chunk(&self, c: usize) -> (Range<usize>, Range<usize>) {
        let (a, b) = (c * CHUNK_ROWS, ((c + 1) * CHUNK_ROWS).min(self.n()));
        (
            a..b,
            self.owner_start[a] as usize..self.owner_start[b] as usize,
        )
    }
}

/// One equation's arrays in the set-up pass.
pub(super) struct SetUp<'a> {
    /// Its double-precision diagonal, right-hand side and guess.
    pub diag: &'a [f64],
    pub source: &'a [f64],
    pub x: &'a [f64],
    /// Out: the diagonal rounded to single precision, the inverted DILU diagonal, `A x`, and the
    /// residual `b - A x` rounded to single precision twice (`r` and the shadow `r0`).
    pub diag32: &'a mut [f32],
    pub r_diag: &'a mut [f32],
    pub a_x: &'a mut [f64],
    pub r: &'a mut [f32],
    pub r0: &'a mut [f32],
}

/// What the set-up returns per equation.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Initial {
    /// OpenFOAM's normalisation factor `sum |A x - A xbar| + |b - A xbar|` (`xbar` = the mean of
    /// x, `A xbar = xbar` times the row sum), without the guard against zero.
    pub norm: f64,
    /// `|b - A x|_1` and `r . r` of the rounded residual.
    pub r_l1: f64,
    pub rr: f64,
}

/// Residual entry `ri` rounded into `r` and `r0`, its norms accumulated.
#[inline(always)]
pub(super) fn round_residual(ri: f64, r: &mut f32, r0: &mut f32, r_l1: &mut f64, rr: &mut f64) {
    *r_l1 += ri.abs();
    *r = ri as f32;
    *r0 = *r;
    *rr += f64::from(*r) * f64::from(*r);
}

/// The set-up in one pass over the faces, by chunks of [`CHUNK_ROWS`] rows (after one over x for
/// its mean): the shared coefficients rounded to single precision and summed per row
/// (`off_sum`, double precision), and per equation its rounded diagonal, the DILU factor
/// `D_N <- D_N - upper_f lower_f / D_P` (inverted), `A x`, the residual and the normalisation.
/// A row's entries start (`a_P`, `a_P x`) just before the first face that reads them (`bandwidth`
/// ahead) and are complete once its chunk's faces are done (every face of row j has owner <= j),
/// so the residual and the normalisation are taken there, in cache. The arithmetic and its order
/// are those of a cell pass, a face pass and a cell pass.
pub(super) fn set_up<const K: usize>(
    faces: &[[u32; 2]],
    rows: &Rows,
    [upper, lower]: [&[f64]; 2],
    [upper32, lower32]: [&mut [f32]; 2],
    off_sum: &mut [f64],
    mut lanes: [SetUp<'_>; K],
) -> [Initial; K] {
    let (n, bandwidth) = (rows.n(), rows.bandwidth);
    let means = lanes.each_ref().map(|l| {
        let mut sum = 0.0;
        for &x in l.x {
            sum += x;
        }
        sum / n as f64
    });
    let mut initial = [Initial::default(); K];
    let mut ready = 0;
    for c in 0..rows.chunks() {
        let (cells, own) = rows.chunk(c);
        let reach = (cells.end + bandwidth).min(n);
        if reach > ready {
            off_sum[ready..reach].fill(0.0);
            for l in lanes.iter_mut() {
                for j in ready..reach {
                    let a = l.diag[j];
                    (l.diag32[j], l.r_diag[j], l.a_x[j]) = (a as f32, a as f32, a * l.x[j]);
                }
            }
            ready = reach;
        }
        let coefficients = upper[own.clone()].iter().zip(&lower[own.clone()]);
        let rounded = upper32[own.clone()]
            .iter_mut()
            .zip(lower32[own.clone()].iter_mut());
        for ((&[p, n], (&u, &lo)), (u32_, lo32)) in faces[own].iter().zip(coefficients).zip(rounded)
        {
            let (p, n) = (p as usize, n as usize);
            (*u32_, *lo32) = (u as f32, lo as f32);
            off_sum[p] += u;
            off_sum[n] += lo;
            for l in lanes.iter_mut() {
                l.r_diag[n] = (f64::from(l.r_diag[n]) - u * lo / f64::from(l.r_diag[p])) as f32;
                l.a_x[p] += u * l.x[n];
                l.a_x[n] += lo * l.x[p];
            }
        }
        for ((l, &mean), out) in lanes.iter_mut().zip(&means).zip(&mut initial) {
            for i in cells.clone() {
                l.r_diag[i] = 1.0 / l.r_diag[i];
                let a_xbar = (l.diag[i] + off_sum[i]) * mean;
                let b = l.source[i];
                out.norm += (l.a_x[i] - a_xbar).abs() + (b - a_xbar).abs();
                round_residual(
                    b - l.a_x[i],
                    &mut l.r[i],
                    &mut l.r0[i],
                    &mut out.r_l1,
                    &mut out.rr,
                );
            }
        }
    }
    initial
}

/// One equation's arrays in `w = M^-1 r`, `out = A w`.
pub(super) struct PreconditionedProduct<'a> {
    /// The inverted DILU diagonal and the rounded `a_P`.
    pub r_diag: &'a [f32],
    pub diag: &'a [f32],
    pub r: &'a [f32],
    pub w: &'a mut [f32],
    pub out: &'a mut [f32],
}

/// Rows per chunk of the fused passes: small enough that a chunk's rows and faces stay in
/// cache from one loop over them to the next, large enough that the loops stay long.
pub(super) const CHUNK_ROWS: usize = 512;

/// `w = M^-1 r` by the DILU forward and backward sweeps, then `out = A w`, in two face passes
/// instead of five, each over chunks of [`CHUNK_ROWS`] rows and their faces (row i owns faces
/// `owner_start[i]..owner_start[i + 1]`). The forward sweep sets `w = r_diag r` on the rows a
/// chunk's faces reach (`bandwidth` on) before sweeping them; in the backward sweep every `w`
/// from a chunk's first row on is final once the chunk is swept, so the chunk's product rows
/// and faces follow at once, while they are in cache. The sweeps' arithmetic is the separate
/// face loops'; `out` sums the same terms in another order.
pub(super) fn preconditioned_product<const K: usize>(
    faces: &[[u32; 2]],
    rows: &Rows,
    [upper, lower]: [&[f32]; 2],
    mut lanes: [PreconditionedProduct<'_>; K],
) {
    let (n, bandwidth, chunks) = (rows.n(), rows.bandwidth, rows.chunks());
    let mut ready = 0;
    for c in 0..chunks {
        let (cells, own) = rows.chunk(c);
        let reach = (cells.end + bandwidth).min(n);
        for l in lanes.iter_mut() {
            for j in ready..reach {
                l.w[j] = l.r_diag[j] * l.r[j];
            }
        }
        ready = ready.max(reach);
        for (&[p, nb], &lo) in faces[own.clone()].iter().zip(&lower[own]) {
            let (p, nb) = (p as usize, nb as usize);
            for l in lanes.iter_mut() {
                l.w[nb] -= l.r_diag[nb] * lo * l.w[p];
            }
        }
    }
    for c in (0..chunks).rev() {
        let (cells, own) = rows.chunk(c);
        for (&[p, nb], &u) in faces[own.clone()].iter().zip(&upper[own.clone()]).rev() {
            let (p, nb) = (p as usize, nb as usize);
            for l in lanes.iter_mut() {
                l.w[p] -= l.r_diag[p] * u * l.w[nb];
            }
        }
        // The chunk's rows of `A w`; the rows before it add their lower terms when swept.
        for l in lanes.iter_mut() {
            for i in cells.clone() {
                l.out[i] = l.diag[i] * l.w[i];
            }
        }
        let coefficients = upper[own.clone()].iter().zip(&lower[own.clone()]);
        for (&[p, nb], (&u, &lo)) in faces[own].iter().zip(coefficients) {
            let (p, nb) = (p as usize, nb as usize);
            for l in lanes.iter_mut() {
                l.out[p] += u * l.w[nb];
                l.out[nb] += lo * l.w[p];
            }
        }
    }
}

/// One equation's arrays in `w = M^-1 r`.
#[cfg(test)]
pub(super) struct Sweep<'a> {
    pub r_diag: &'a [f32],
    pub r: &'a [f32],
    pub w: &'a mut [f32],
}

/// `w = M^-1 r` by the DILU forward and backward sweeps (`r_diag` is the inverted DILU diagonal),
/// a face loop at a time: the reference [`preconditioned_product`] is tested against.
#[cfg(test)]
pub(super) fn precondition<const K: usize>(
    faces: &[[u32; 2]],
    [upper, lower]: [&[f32]; 2],
    mut lanes: [Sweep<'_>; K],
) {
    for l in lanes.iter_mut() {
        for i in 0..l.r.len() {
            l.w[i] = l.r_diag[i] * l.r[i];
        }
    }
    for (f, &[p, n]) in faces.iter().enumerate() {
        let (p, n) = (p as usize, n as usize);
        let lo = lower[f];
        for l in lanes.iter_mut() {
            l.w[n] -= l.r_diag[n] * lo * l.w[p];
        }
    }
    for (f, &[p, n]) in faces.iter().enumerate().rev() {
        let (p, n) = (p as usize, n as usize);
        let u = upper[f];
        for l in lanes.iter_mut() {
            l.w[p] -= l.r_diag[p] * u * l.w[n];
        }
    }
}

/// One equation's arrays in `out = A x`.
#[cfg(test)]
pub(super) struct Product<'a> {
    pub diag: &'a [f32],
    pub x: &'a [f32],
    pub out: &'a mut [f32],
}

/// `out = A x` in single precision (the reference, as [`precondition`]).
#[cfg(test)]
pub(super) fn multiply<const K: usize>(
    faces: &[[u32; 2]],
    [upper, lower]: [&[f32]; 2],
    mut lanes: [Product<'_>; K],
) {
    for l in lanes.iter_mut() {
        for i in 0..l.x.len() {
            l.out[i] = l.diag[i] * l.x[i];
        }
    }
    for (f, &[p, n]) in faces.iter().enumerate() {
        let (p, n) = (p as usize, n as usize);
        let (u, lo) = (upper[f], lower[f]);
        for l in lanes.iter_mut() {
            l.out[p] += u * l.x[n];
            l.out[n] += lo * l.x[p];
        }
    }
}
