//! The face loops of BiCGStab-DILU for `K` equations that share their off-diagonal coefficients
//! (the two momentum components): each pass reads the face addressing and the shared
//! coefficients once for all `K` and updates every equation's arrays in turn, each with the same
//! operations in the same order as alone. `K = 1` is the scalar solve.
//!
//! Faces are sorted by owner with owner < neighbour, so the DILU factorisation and its forward
//! sweep run over the faces in order and the backward sweep in reverse.

/// One equation's arrays in the set-up pass.
pub(super) struct SetUp<'a> {
    /// Its double-precision diagonal and the guess.
    pub diag: &'a [f64],
    pub x: &'a [f64],
    /// Out: the diagonal rounded to single precision, the DILU diagonal (not inverted) and `A x`.
    pub diag32: &'a mut [f32],
    pub dilu: &'a mut [f32],
    pub a_x: &'a mut [f64],
}

/// The set-up in one cell pass and one face pass: the shared coefficients rounded to single
/// precision and summed per row (`off_sum`, double precision), and per equation its rounded
/// diagonal, its DILU diagonal `D_N <- D_N - upper_f lower_f / D_P` and `A x`; returns each
/// equation's `sum_i x_i`.
pub(super) fn factorise_and_multiply<const K: usize>(
    faces: &[[u32; 2]],
    [upper, lower]: [&[f64]; 2],
    [upper32, lower32]: [&mut [f32]; 2],
    off_sum: &mut [f64],
    mut lanes: [SetUp<'_>; K],
) -> [f64; K] {
    let mut sums = [0.0; K];
    for (l, sum) in lanes.iter_mut().zip(&mut sums) {
        for i in 0..l.x.len() {
            let a = l.diag[i];
            (l.diag32[i], l.dilu[i], l.a_x[i]) = (a as f32, a as f32, a * l.x[i]);
            *sum += l.x[i];
        }
    }
    off_sum.fill(0.0);
    for (f, &[p, n]) in faces.iter().enumerate() {
        let (p, n) = (p as usize, n as usize);
        let (u, lo) = (upper[f], lower[f]);
        (upper32[f], lower32[f]) = (u as f32, lo as f32);
        off_sum[p] += u;
        off_sum[n] += lo;
        for l in lanes.iter_mut() {
            l.dilu[n] = (f64::from(l.dilu[n]) - u * lo / f64::from(l.dilu[p])) as f32;
            l.a_x[p] += u * l.x[n];
            l.a_x[n] += lo * l.x[p];
        }
    }
    sums
}

/// One equation's arrays in `w = M^-1 r`.
pub(super) struct Sweep<'a> {
    pub r_diag: &'a [f32],
    pub r: &'a [f32],
    pub w: &'a mut [f32],
}

/// `w = M^-1 r` by the DILU forward and backward sweeps (`r_diag` is the inverted DILU diagonal).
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
pub(super) struct Product<'a> {
    pub diag: &'a [f32],
    pub x: &'a [f32],
    pub out: &'a mut [f32],
}

/// `out = A x` in single precision.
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
