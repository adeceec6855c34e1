//! BiCGStab (van der Vorst 1992) preconditioned with diagonal-incomplete LU (DILU), both on the
//! face addressing of [`FvMatrix`], as OpenFOAM's `PBiCGStab` + `DILU`.
//!
//! DILU keeps the off-diagonals of `A` and modifies only the diagonal:
//! `D_N <- D_N - upper_f lower_f / D_P` over faces in owner order, so `M = (D + L) D^-1 (D + U)`.
//! Faces are stored sorted by owner with owner < neighbour, which makes the forward and backward
//! sweeps a single pass over the faces each. Written by hand because no Rust crate offers a
//! Krylov solver on this (lduMatrix) storage, and converting to CSR every iteration would cost
//! more than the solve.

use crate::fvmesh::FvMesh;
use crate::matrix::FvMatrix;

/// Stopping rules of an iterative solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KrylovControls {
    /// Stop when the normalised residual falls below this.
    pub tolerance: f64,
    /// ... or when it has fallen by this factor from its initial value.
    pub relative_tolerance: f64,
    /// Largest number of iterations.
    pub max_iterations: usize,
}

impl Default for KrylovControls {
    /// Per outer iteration a reduction by 100 is enough: 1e-3 spent a quarter of a k-epsilon run
    /// in BiCGStab; 0.1 (OpenFOAM's usual U setting) cut the seed port's solve by a third but added
    /// 10-14 % outer iterations to the laminar benchmark; 0.01 keeps those and most of the gain.
    fn default() -> Self {
        KrylovControls {
            tolerance: 1e-14,
            relative_tolerance: 0.01,
            max_iterations: 500,
        }
    }
}

/// Outcome of an iterative solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KrylovReport {
    /// Iterations used.
    pub iterations: usize,
    /// Normalised residual before the solve.
    pub initial_residual: f64,
    /// Normalised residual after the solve.
    pub final_residual: f64,
}

/// BiCGStab-DILU workspace sized for a mesh. Its face loops read the mesh's 32-bit addressing
/// ([`FvMesh::face_cells`]): half the index bytes of the usize addressing made an outer
/// iteration at 160k cells 4 % faster (no change at 9.8k).
#[derive(Debug, Clone)]
pub struct BiCgStab {
    r_diag: Vec<f64>,
    work: [Vec<f64>; 7],
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl BiCgStab {
    /// A workspace for matrices on `mesh`.
    pub fn new(mesh: &FvMesh) -> BiCgStab {
        let n = mesh.n_cells();
        BiCgStab {
            r_diag: vec![0.0; n],
            work: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    fn multiply(faces: &[[u32; 2]], m: &FvMatrix, x: &[f64], out: &mut [f64]) {
        for i in 0..x.len() {
            out[i] = m.diag[i] * x[i];
        }
        for (f, &[p, n]) in faces.iter().enumerate() {
            let (p, n) = (p as usize, n as usize);
            out[p] += m.upper[f] * x[n];
            out[n] += m.lower[f] * x[p];
        }
    }

    /// The set-up of a solve in one cell pass and one face pass: the DILU diagonal into
    /// `r_diag` (not yet inverted: [`Self::solve`] inverts it in its next pass), the row sums of
    /// `m` into `row_sum` (so `A xbar = xbar row_sum` for the residual normalisation costs no
    /// product) and `a_x = A x`; returns `sum_i x_i`. Each array sees the same operations in
    /// the same order as in separate loops; fused, the face addressing and coefficients are
    /// read once instead of twice.
    fn factorise_and_multiply(
        &mut self,
        faces: &[[u32; 2]],
        m: &FvMatrix,
        x: &[f64],
        row_sum: &mut [f64],
        a_x: &mut [f64],
    ) -> f64 {
        let d = &mut self.r_diag;
        let mut sum = 0.0;
        for i in 0..x.len() {
            let a = m.diag[i];
            (d[i], row_sum[i], a_x[i]) = (a, a, a * x[i]);
            sum += x[i];
        }
        for (f, &[p, n]) in faces.iter().enumerate() {
            let (p, n) = (p as usize, n as usize);
            let (upper, lower) = (m.upper[f], m.lower[f]);
            d[n] -= upper * lower / d[p];
            row_sum[p] += upper;
            row_sum[n] += lower;
            a_x[p] += upper * x[n];
            a_x[n] += lower * x[p];
        }
        sum
    }

    fn precondition(&self, faces: &[[u32; 2]], m: &FvMatrix, r: &[f64], w: &mut [f64]) {
        for i in 0..r.len() {
            w[i] = self.r_diag[i] * r[i];
        }
        for (f, &[p, n]) in faces.iter().enumerate() {
            let (p, n) = (p as usize, n as usize);
            w[n] -= self.r_diag[n] * m.lower[f] * w[p];
        }
        for (f, &[p, n]) in faces.iter().enumerate().rev() {
            let (p, n) = (p as usize, n as usize);
            w[p] -= self.r_diag[p] * m.upper[f] * w[n];
        }
    }

    /// Solves `m x = m.source` (a matrix on `mesh`) from the initial guess in `x`.
    pub fn solve(
        &mut self,
        mesh: &FvMesh,
        m: &FvMatrix,
        x: &mut [f64],
        c: &KrylovControls,
    ) -> KrylovReport {
        let n = x.len();
        let faces = &mesh.face_cells;
        let mut w = std::mem::take(&mut self.work);
        let [r, r0, p, v, y, s, t] = &mut w;
        // Normalisation factor (OpenFOAM): sum |A x - A xbar| + |b - A xbar|, with
        // `A xbar = xbar row_sum`; the residual r = b - A x (also kept as BiCGStab's shadow
        // residual r0), its norm and the first `r0 . r` in the same pass. The solver's arrays
        // (about 130 bytes a cell) leave the 2 MiB L2 above about 15k cells, and from there on
        // every pass saved is a sweep of them from L3 or memory saved.
        let mean = self.factorise_and_multiply(faces, m, x, t, v) / n as f64;
        let (mut norm, mut r_l1, mut rr) = (0.0, 0.0, 0.0);
        for i in 0..n {
            self.r_diag[i] = 1.0 / self.r_diag[i];
            let a_xbar = t[i] * mean;
            norm += (v[i] - a_xbar).abs() + (m.source[i] - a_xbar).abs();
            r[i] = m.source[i] - v[i];
            r0[i] = r[i];
            r_l1 += r[i].abs();
            rr += r[i] * r[i];
        }
        let norm = norm + 1e-300;
        let initial = r_l1 / norm;
        let mut report = KrylovReport {
            iterations: 0,
            initial_residual: initial,
            final_residual: initial,
        };
        let target = c.tolerance.max(c.relative_tolerance * initial);
        if initial <= target {
            self.work = w;
            return report;
        }
        let (mut rho, mut alpha, mut omega) = (1.0f64, 1.0f64, 1.0f64);
        for it in 1..=c.max_iterations {
            let rho_new = if it == 1 { rr } else { dot(r0, r) };
            if rho_new == 0.0 || omega == 0.0 {
                break;
            }
            let beta = (rho_new / rho) * (alpha / omega);
            rho = rho_new;
            // p = r + beta (p - omega v). The first direction is r itself (p = v = 0), which r0
            // still holds at the second iteration: no copy into p until then.
            let direction: &[f64] = match it {
                1 => r,
                2 => {
                    for i in 0..n {
                        p[i] = r[i] + beta * (r0[i] - omega * v[i]);
                    }
                    p
                }
                _ => {
                    for i in 0..n {
                        p[i] = r[i] + beta * (p[i] - omega * v[i]);
                    }
                    p
                }
            };
            self.precondition(faces, m, direction, y);
            Self::multiply(faces, m, y, v);
            let r0v = dot(r0, v);
            if r0v == 0.0 {
                break;
            }
            alpha = rho / r0v;
            // Fused loops: each vector is read once per update, norms gathered on the way.
            let mut s_l1 = 0.0;
            for i in 0..n {
                s[i] = r[i] - alpha * v[i];
                x[i] += alpha * y[i];
                s_l1 += s[i].abs();
            }
            report.iterations = it;
            report.final_residual = s_l1 / norm;
            if report.final_residual <= target {
                break;
            }
            self.precondition(faces, m, s, y);
            Self::multiply(faces, m, y, t);
            let (mut tt, mut ts) = (0.0, 0.0);
            for i in 0..n {
                tt += t[i] * t[i];
                ts += t[i] * s[i];
            }
            omega = if tt > 0.0 { ts / tt } else { 0.0 };
            let mut r_l1 = 0.0;
            for i in 0..n {
                x[i] += omega * y[i];
                r[i] = s[i] - omega * t[i];
                r_l1 += r[i].abs();
            }
            report.final_residual = r_l1 / norm;
            if report.final_residual <= target || !report.final_residual.is_finite() {
                break;
            }
        }
        self.work = w;
        report
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::{DirectSolver, Factorisation};
    use geometry::{Mesh, MeshControls, Outline, PortEnd};

    #[test]
    fn bicgstab_matches_the_direct_solve_of_a_convection_diffusion_matrix() {
        let o = Outline::port(
            0.1,
            0.02,
            0.05,
            0.003,
            0.003,
            PortEnd::Sudden,
            PortEnd::Sudden,
        )
        .unwrap();
        let mesh = FvMesh::new(Mesh::build(&o, &MeshControls::default()).unwrap());
        let mut m = FvMatrix::zeros(&mesh);
        // A non-symmetric M-matrix: diffusion plus upwind convection with a varying flux.
        for f in 0..mesh.n_internal() {
            let (p, q) = (mesh.mesh.owner[f], mesh.mesh.neighbour[f]);
            let d = 1.0 + (f % 7) as f64;
            let flux = ((f % 5) as f64 - 2.0) * 0.7;
            m.diag[p] += d + flux.max(0.0);
            m.diag[q] += d + (-flux).max(0.0);
            m.upper[f] = -d + flux.min(0.0);
            m.lower[f] = -d - flux.max(0.0);
        }
        for c in 0..mesh.n_cells() {
            m.diag[c] += 0.01;
            m.source[c] = ((c * 37) % 11) as f64 - 5.0;
        }
        let mut exact = vec![0.0; mesh.n_cells()];
        DirectSolver::new(&mesh, Factorisation::Lu)
            .solve(&m, &mut exact)
            .unwrap();
        let mut x = vec![0.0; mesh.n_cells()];
        let controls = KrylovControls {
            tolerance: 1e-13,
            relative_tolerance: 0.0,
            max_iterations: 2000,
        };
        let rep = BiCgStab::new(&mesh).solve(&mesh, &m, &mut x, &controls);
        let scale = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = x
            .iter()
            .zip(&exact)
            .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        assert!(err < 1e-8 * scale, "error {err} after {rep:?}");
    }
}
