//! `FvMatrix`: a sparse matrix on the mesh's face addressing, with its right-hand side.
//!
//! Row P reads `a_P x_P + sum_{f: P owns f} upper_f x_N + sum_{f: P neighbours f} lower_f x_O = b_P`
//! (OpenFOAM's lduMatrix). The SIMPLE operations live here: implicit under-relaxation,
//! the off-diagonal product `H(x) = b - sum_N a_N x_N`, and the normalised residual.
//!
//! [`FvVectorMatrix`] is the matrix of the (u_z, u_r) momentum equation, as OpenFOAM's
//! fvVectorMatrix: both components share the off-diagonal coefficients, each has its own
//! diagonal and source. [`Ldu`] reads one equation of either kind; [`Coefficients`] is what the
//! `fvm` terms add into.

use crate::fvmesh::FvMesh;

/// Matrix coefficients on face addressing and the source vector.
#[derive(Debug, Clone, PartialEq)]
pub struct FvMatrix {
    /// Diagonal coefficient a_P per cell.
    pub diag: Vec<f64>,
    /// Coefficient of the neighbour in the owner's row, per internal face.
    pub upper: Vec<f64>,
    /// Coefficient of the owner in the neighbour's row, per internal face.
    pub lower: Vec<f64>,
    /// Right-hand side b_P per cell.
    pub source: Vec<f64>,
}

impl FvMatrix {
    /// An all-zero matrix on `mesh`.
    pub fn zeros(mesh: &FvMesh) -> FvMatrix {
        FvMatrix {
            diag: vec![0.0; mesh.n_cells()],
            upper: vec![0.0; mesh.n_internal()],
            lower: vec![0.0; mesh.n_internal()],
            source: vec![0.0; mesh.n_cells()],
        }
    }

    /// Resets every coefficient to zero, keeping the storage.
    pub fn clear(&mut self) {
        self.diag.fill(0.0);
        self.upper.fill(0.0);
        self.lower.fill(0.0);
        self.source.fill(0.0);
    }

    /// The equation as a read-only view.
    pub fn ldu(&self) -> Ldu<'_> {
        Ldu {
            diag: &self.diag,
            upper: &self.upper,
            lower: &self.lower,
            source: &self.source,
        }
    }

    /// The coefficients for the `fvm` terms to add into.
    pub fn coefficients(&mut self) -> Coefficients<'_, 1> {
        Coefficients {
            diag: [&mut self.diag],
            upper: &mut self.upper,
            lower: &mut self.lower,
            source: [&mut self.source],
        }
    }

    /// `A x` into `out`.
    pub fn multiply(&self, mesh: &FvMesh, x: &[f64], out: &mut [f64]) {
        self.ldu().multiply(mesh, x, out);
    }

    /// Implicit under-relaxation (Patankar): `a_P <- a_P / alpha`, `b_P += (1 - alpha)/alpha a_P x_P`.
    pub fn relax(&mut self, alpha: f64, x_previous: &[f64]) {
        relax(&mut self.diag, &mut self.source, alpha, x_previous);
    }

    /// `H(x)_P = b_P - sum_N a_N x_N` (per cell, without the diagonal).
    pub fn h_operator(&self, mesh: &FvMesh, x: &[f64]) -> Vec<f64> {
        self.ldu().h_operator(mesh, x)
    }

    /// `sum_N |a_N|` per row, for SIMPLEC's consistent coefficient.
    pub fn sum_abs_off_diagonal(&self, mesh: &FvMesh) -> Vec<f64> {
        sum_abs_off_diagonal(mesh, &self.upper, &self.lower)
    }

    /// OpenFOAM's normalised residual `sum |b - A x| / (sum |A x - A xbar| + |b - A xbar| + tiny)`,
    /// with `xbar` the mean of x; scale-free, 1 at a cold start, 0 at convergence.
    pub fn normalised_residual(&self, mesh: &FvMesh, x: &[f64]) -> f64 {
        let n = x.len();
        let mut ax = vec![0.0; n];
        self.multiply(mesh, x, &mut ax);
        let mean = x.iter().sum::<f64>() / n as f64;
        let xbar = vec![mean; n];
        let mut axbar = vec![0.0; n];
        self.multiply(mesh, &xbar, &mut axbar);
        let (mut res, mut norm) = (0.0, 0.0);
        for i in 0..n {
            res += (self.source[i] - ax[i]).abs();
            norm += (ax[i] - axbar[i]).abs() + (self.source[i] - axbar[i]).abs();
        }
        res / (norm + 1e-300)
    }
}

/// One equation on face addressing, read-only: a scalar [`FvMatrix`] or one component of an
/// [`FvVectorMatrix`].
#[derive(Debug, Clone, Copy)]
pub struct Ldu<'a> {
    /// Diagonal coefficient a_P per cell.
    pub diag: &'a [f64],
    /// Coefficient of the neighbour in the owner's row, per internal face.
    pub upper: &'a [f64],
    /// Coefficient of the owner in the neighbour's row, per internal face.
    pub lower: &'a [f64],
    /// Right-hand side b_P per cell.
    pub source: &'a [f64],
}

impl Ldu<'_> {
    /// `H(x)_P = b_P - sum_N a_N x_N` (per cell, without the diagonal).
    pub fn h_operator(&self, mesh: &FvMesh, x: &[f64]) -> Vec<f64> {
        let mut h = self.source.to_vec();
        for (f, p, n) in mesh.internal_faces() {
            h[p] -= self.upper[f] * x[n];
            h[n] -= self.lower[f] * x[p];
        }
        h
    }

    /// `A x` into `out`.
    pub fn multiply(&self, mesh: &FvMesh, x: &[f64], out: &mut [f64]) {
        for (o, (d, xi)) in out.iter_mut().zip(self.diag.iter().zip(x)) {
            *o = d * xi;
        }
        for (f, p, n) in mesh.internal_faces() {
            out[p] += self.upper[f] * x[n];
            out[n] += self.lower[f] * x[p];
        }
    }
}

/// The coefficients of `K` equations that share their off-diagonals, open for the `fvm` terms to
/// add into: `K = 1` for an [`FvMatrix`], 2 for an [`FvVectorMatrix`].
pub struct Coefficients<'a, const K: usize> {
    /// Diagonal per component.
    pub diag: [&'a mut [f64]; K],
    /// Shared upper coefficients.
    pub upper: &'a mut [f64],
    /// Shared lower coefficients.
    pub lower: &'a mut [f64],
    /// Right-hand side per component.
    pub source: [&'a mut [f64]; K],
}

/// The matrix of a (z, r) vector equation: one set of off-diagonal coefficients for both
/// components (convection and diffusion act on each alike), a diagonal and a source per
/// component (boundary conditions and the radial hoop sink differ). Stored once, the shared
/// coefficients are assembled, relaxed around and streamed by the solver once per iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct FvVectorMatrix {
    /// Diagonal coefficient a_P per cell, per component.
    pub diag: [Vec<f64>; 2],
    /// Coefficient of the neighbour in the owner's row, per internal face.
    pub upper: Vec<f64>,
    /// Coefficient of the owner in the neighbour's row, per internal face.
    pub lower: Vec<f64>,
    /// Right-hand side b_P per cell, per component.
    pub source: [Vec<f64>; 2],
}

impl FvVectorMatrix {
    /// An all-zero matrix on `mesh`.
    pub fn zeros(mesh: &FvMesh) -> FvVectorMatrix {
        let (n, ni) = (mesh.n_cells(), mesh.n_internal());
        FvVectorMatrix {
            diag: [vec![0.0; n], vec![0.0; n]],
            upper: vec![0.0; ni],
            lower: vec![0.0; ni],
            source: [vec![0.0; n], vec![0.0; n]],
        }
    }

    /// Resets every coefficient to zero, keeping the storage.
    pub fn clear(&mut self) {
        for v in self.diag.iter_mut().chain(&mut self.source) {
            v.fill(0.0);
        }
        self.upper.fill(0.0);
        self.lower.fill(0.0);
    }

    /// The equation of component `c` (`Z` or `R`).
    pub fn component(&self, c: usize) -> Ldu<'_> {
        Ldu {
            diag: &self.diag[c],
            upper: &self.upper,
            lower: &self.lower,
            source: &self.source[c],
        }
    }

    /// The coefficients for the `fvm` terms to add into.
    pub fn coefficients(&mut self) -> Coefficients<'_, 2> {
        let [dz, dr] = &mut self.diag;
        let [bz, br] = &mut self.source;
        Coefficients {
            diag: [dz, dr],
            upper: &mut self.upper,
            lower: &mut self.lower,
            source: [bz, br],
        }
    }

    /// Implicit under-relaxation of both components ([`FvMatrix::relax`]).
    pub fn relax(&mut self, alpha: f64, x_previous: [&[f64]; 2]) {
        for c in 0..2 {
            relax(&mut self.diag[c], &mut self.source[c], alpha, x_previous[c]);
        }
    }

    /// `sum_N |a_N|` per row (the same for both components).
    pub fn sum_abs_off_diagonal(&self, mesh: &FvMesh) -> Vec<f64> {
        sum_abs_off_diagonal(mesh, &self.upper, &self.lower)
    }
}

/// Patankar's implicit under-relaxation of one equation.
fn relax(diag: &mut [f64], source: &mut [f64], alpha: f64, x_previous: &[f64]) {
    for ((d, b), x) in diag.iter_mut().zip(source).zip(x_previous) {
        let relaxed = *d / alpha;
        *b += (relaxed - *d) * x;
        *d = relaxed;
    }
}

fn sum_abs_off_diagonal(mesh: &FvMesh, upper: &[f64], lower: &[f64]) -> Vec<f64> {
    let mut s = vec![0.0; mesh.n_cells()];
    for (f, p, n) in mesh.internal_faces() {
        s[p] += upper[f].abs();
        s[n] += lower[f].abs();
    }
    s
}
