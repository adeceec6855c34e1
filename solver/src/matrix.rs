//! `FvMatrix`: a sparse matrix on the mesh's face addressing, with its right-hand side.
//!
//! Row P reads `a_P x_P + sum_{f: P owns f} upper_f x_N + sum_{f: P neighbours f} lower_f x_O = b_P`
//! (OpenFOAM's lduMatrix). The SIMPLE operations live here: implicit under-relaxation,
//! the off-diagonal product `H(x) = b - sum_N a_N x_N`, and the normalised residual.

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

    /// Implicit under-relaxation (Patankar): `a_P <- a_P / alpha`, `b_P += (1 - alpha)/alpha a_P x_P`.
    pub fn relax(&mut self, alpha: f64, x_previous: &[f64]) {
        for ((d, b), x) in self.diag.iter_mut().zip(&mut self.source).zip(x_previous) {
            let relaxed = *d / alpha;
            *b += (relaxed - *d) * x;
            *d = relaxed;
        }
    }

    /// `H(x)_P = b_P - sum_N a_N x_N` (per cell, without the diagonal).
    pub fn h_operator(&self, mesh: &FvMesh, x: &[f64]) -> Vec<f64> {
        let mut h = self.source.clone();
        for (f, p, n) in mesh.internal_faces() {
            h[p] -= self.upper[f] * x[n];
            h[n] -= self.lower[f] * x[p];
        }
        h
    }

    /// `sum_N |a_N|` per row, for SIMPLEC's consistent coefficient.
    pub fn sum_abs_off_diagonal(&self, mesh: &FvMesh) -> Vec<f64> {
        let mut s = vec![0.0; mesh.n_cells()];
        for (f, p, n) in mesh.internal_faces() {
            s[p] += self.upper[f].abs();
            s[n] += self.lower[f].abs();
        }
        s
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
