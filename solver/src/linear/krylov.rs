//! BiCGStab (van der Vorst 1992) preconditioned with diagonal-incomplete LU (DILU), both on the
//! face addressing of [`FvMatrix`], as OpenFOAM's `PBiCGStab` + `DILU`.
//!
//! DILU keeps the off-diagonals of `A` and modifies only the diagonal:
//! `D_N <- D_N - upper_f lower_f / D_P` over faces in owner order, so `M = (D + L) D^-1 (D + U)`.
//! Faces are stored sorted by owner with owner < neighbour, which makes the forward and backward
//! sweeps a single pass over the faces each. Written by hand because no Rust crate offers a
//! Krylov solver on this (lduMatrix) storage, and converting to CSR every iteration would cost
//! more than the solve.
//!
//! Mixed precision, as OpenFOAM's SPDP build (double-precision fields, single-precision linear
//! solvers): the residual `r = b - A x`, its normalisation and the solution `x` stay double
//! precision; the Krylov recurrence (its vectors, the DILU factor and a copy of `A` rounded to
//! single precision) runs in single precision, which halves the bytes of every pass after the
//! set-up. The recurrence solves for the correction of `x` and stalls at single-precision
//! round-off relative to the residual it starts from, far below the reduction of 10-100 an outer
//! iteration asks for; a tighter target restarts it from the double-precision residual (iterative
//! refinement, Carson & Higham 2018), so every tolerance stays reachable and a converged solve
//! is the double-precision solution.

use crate::fvmesh::FvMesh;
use crate::matrix::Ldu;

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

/// The reduction one run of the single-precision recurrence is asked for at most before the
/// double-precision residual is recomputed. Its residual estimate drifts from the true one by
/// about `2^-24` times the condition of the DILU-preconditioned matrix relative to where it
/// started; 1e-3 leaves that a factor of 1e4 or more on these diagonally dominant matrices.
const RECURRENCE_REDUCTION: f64 = 1e-3;

/// BiCGStab-DILU workspace sized for a mesh. Its face loops read the mesh's 32-bit addressing
/// ([`FvMesh::face_cells`]): half the index bytes of the usize addressing made an outer
/// iteration at 160k cells 4 % faster (no change at 9.8k).
#[derive(Debug, Clone)]
pub struct BiCgStab {
    /// Reciprocal DILU diagonal.
    r_diag: Vec<f32>,
    /// The matrix rounded to single precision: a_P per cell, upper and lower per internal face.
    diag: Vec<f32>,
    upper: Vec<f32>,
    lower: Vec<f32>,
    /// Double-precision set-up scratch: the row sums of `A` and `A x`.
    row_sum: Vec<f64>,
    a_x: Vec<f64>,
    /// The recurrence's vectors r, r0, p, v, y, s, t.
    work: [Vec<f32>; 7],
}

/// How one run of the recurrence ended.
struct Recurrence {
    iterations: usize,
    residual: f64,
    /// The run stopped at its target (not at a breakdown or its iteration limit).
    reached: bool,
}

fn dot(a: &[f32], b: &[f32]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| f64::from(*x) * f64::from(*y))
        .sum()
}

impl BiCgStab {
    /// A workspace for matrices on `mesh`.
    pub fn new(mesh: &FvMesh) -> BiCgStab {
        let (n, ni) = (mesh.n_cells(), mesh.n_internal());
        BiCgStab {
            r_diag: vec![0.0; n],
            diag: vec![0.0; n],
            upper: vec![0.0; ni],
            lower: vec![0.0; ni],
            row_sum: vec![0.0; n],
            a_x: vec![0.0; n],
            work: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    /// `out = A x` in single precision, with the rounded matrix.
    fn multiply(&self, faces: &[[u32; 2]], x: &[f32], out: &mut [f32]) {
        for i in 0..x.len() {
            out[i] = self.diag[i] * x[i];
        }
        for (f, &[p, n]) in faces.iter().enumerate() {
            let (p, n) = (p as usize, n as usize);
            out[p] += self.upper[f] * x[n];
            out[n] += self.lower[f] * x[p];
        }
    }

    /// The set-up of a solve in one cell pass and one face pass: the matrix rounded to single
    /// precision, the DILU diagonal into `r_diag` (not yet inverted: [`Self::solve`] inverts it
    /// in its next pass), the double-precision row sums of `m` (so `A xbar = xbar row_sum` for
    /// the residual normalisation costs no product) and `A x`; returns `sum_i x_i`. Fused, the
    /// face addressing and coefficients are read once.
    fn factorise_and_multiply(&mut self, faces: &[[u32; 2]], m: Ldu<'_>, x: &[f64]) -> f64 {
        let (d, row_sum, a_x) = (&mut self.r_diag, &mut self.row_sum, &mut self.a_x);
        let mut sum = 0.0;
        for i in 0..x.len() {
            let a = m.diag[i];
            self.diag[i] = a as f32;
            (d[i], row_sum[i], a_x[i]) = (a as f32, a, a * x[i]);
            sum += x[i];
        }
        for (f, &[p, n]) in faces.iter().enumerate() {
            let (p, n) = (p as usize, n as usize);
            let (upper, lower) = (m.upper[f], m.lower[f]);
            (self.upper[f], self.lower[f]) = (upper as f32, lower as f32);
            d[n] = (f64::from(d[n]) - upper * lower / f64::from(d[p])) as f32;
            row_sum[p] += upper;
            row_sum[n] += lower;
            a_x[p] += upper * x[n];
            a_x[n] += lower * x[p];
        }
        sum
    }

    /// `w = M^-1 r` by the DILU forward and backward sweeps.
    fn precondition(&self, faces: &[[u32; 2]], r: &[f32], w: &mut [f32]) {
        for i in 0..r.len() {
            w[i] = self.r_diag[i] * r[i];
        }
        for (f, &[p, n]) in faces.iter().enumerate() {
            let (p, n) = (p as usize, n as usize);
            w[n] -= self.r_diag[n] * self.lower[f] * w[p];
        }
        for (f, &[p, n]) in faces.iter().enumerate().rev() {
            let (p, n) = (p as usize, n as usize);
            w[p] -= self.r_diag[p] * self.upper[f] * w[n];
        }
    }

    /// The double-precision residual `b - A x` of `m` (A x from `a_x`), rounded into `r` and
    /// the shadow residual `r0`; returns its L1 norm and `r . r`.
    fn residual_from_product(&mut self, b: &[f64]) -> (f64, f64) {
        let [r, r0, ..] = &mut self.work;
        let (mut r_l1, mut rr) = (0.0, 0.0);
        for i in 0..b.len() {
            let ri = b[i] - self.a_x[i];
            r_l1 += ri.abs();
            r[i] = ri as f32;
            r0[i] = r[i];
            rr += f64::from(r[i]) * f64::from(r[i]);
        }
        (r_l1, rr)
    }

    /// Solves `m x = m.source` (an equation on `mesh`) from the initial guess in `x`.
    pub fn solve(
        &mut self,
        mesh: &FvMesh,
        m: Ldu<'_>,
        x: &mut [f64],
        c: &KrylovControls,
    ) -> KrylovReport {
        let n = x.len();
        let faces = &mesh.face_cells;
        // Normalisation factor (OpenFOAM): sum |A x - A xbar| + |b - A xbar|, with
        // `A xbar = xbar row_sum`, in the pass that inverts the DILU diagonal. The solver's
        // arrays leave the 2 MiB L2 above about 15k cells, and from there on every pass saved is
        // a sweep of them from L3 or memory saved.
        let mean = self.factorise_and_multiply(faces, m, x) / n as f64;
        let mut norm = 0.0;
        for i in 0..n {
            self.r_diag[i] = 1.0 / self.r_diag[i];
            let a_xbar = self.row_sum[i] * mean;
            norm += (self.a_x[i] - a_xbar).abs() + (m.source[i] - a_xbar).abs();
        }
        let norm = norm + 1e-300;
        let (r_l1, mut rr) = self.residual_from_product(m.source);
        let initial = r_l1 / norm;
        let mut report = KrylovReport {
            iterations: 0,
            initial_residual: initial,
            final_residual: initial,
        };
        let target = c.tolerance.max(c.relative_tolerance * initial);
        while report.final_residual > target && report.iterations < c.max_iterations {
            let run_target = target.max(RECURRENCE_REDUCTION * report.final_residual);
            let start = [rr, report.final_residual];
            let budget = c.max_iterations - report.iterations;
            let run = self.recurrence(faces, x, start, norm, run_target, budget);
            report.iterations += run.iterations;
            report.final_residual = run.residual;
            if run_target <= target || !run.reached {
                break;
            }
            // Refinement: restart from the double-precision residual of the corrected x.
            m.multiply(mesh, x, &mut self.a_x);
            let (r_l1, r_r) = self.residual_from_product(m.source);
            (report.final_residual, rr) = (r_l1 / norm, r_r);
        }
        report
    }

    /// One run of the single-precision recurrence from the residual in `r` (with `r0 = r`;
    /// `start` holds `r . r` and the normalised residual), correcting `x` in double precision,
    /// until the normalised residual estimate is at most `target` or `max_iterations` are spent.
    fn recurrence(
        &mut self,
        faces: &[[u32; 2]],
        x: &mut [f64],
        [rr, start_residual]: [f64; 2],
        norm: f64,
        target: f64,
        max_iterations: usize,
    ) -> Recurrence {
        let n = x.len();
        let mut w = std::mem::take(&mut self.work);
        let [r, r0, p, v, y, s, t] = &mut w;
        let mut run = Recurrence {
            iterations: 0,
            residual: start_residual,
            reached: false,
        };
        let (mut rho, mut alpha, mut omega) = (1.0f64, 1.0f64, 1.0f64);
        for it in 1..=max_iterations {
            let rho_new = if it == 1 { rr } else { dot(r0, r) };
            if rho_new == 0.0 || omega == 0.0 {
                break;
            }
            let beta = ((rho_new / rho) * (alpha / omega)) as f32;
            rho = rho_new;
            // p = r + beta (p - omega v). The first direction is r itself (p = v = 0), which r0
            // still holds at the second iteration: no copy into p until then.
            let omega32 = omega as f32;
            let direction: &[f32] = match it {
                1 => r,
                2 => {
                    for i in 0..n {
                        p[i] = r[i] + beta * (r0[i] - omega32 * v[i]);
                    }
                    p
                }
                _ => {
                    for i in 0..n {
                        p[i] = r[i] + beta * (p[i] - omega32 * v[i]);
                    }
                    p
                }
            };
            self.precondition(faces, direction, y);
            self.multiply(faces, y, v);
            let r0v = dot(r0, v);
            if r0v == 0.0 {
                break;
            }
            alpha = rho / r0v;
            // Fused loops: each vector is read once per update, norms gathered on the way.
            let alpha32 = alpha as f32;
            let mut s_l1 = 0.0;
            for i in 0..n {
                s[i] = r[i] - alpha32 * v[i];
                x[i] += alpha * f64::from(y[i]);
                s_l1 += f64::from(s[i].abs());
            }
            run.iterations = it;
            run.residual = s_l1 / norm;
            if run.residual <= target {
                run.reached = true;
                break;
            }
            self.precondition(faces, s, y);
            self.multiply(faces, y, t);
            let (mut tt, mut ts) = (0.0, 0.0);
            for i in 0..n {
                let (ti, si) = (f64::from(t[i]), f64::from(s[i]));
                tt += ti * ti;
                ts += ti * si;
            }
            omega = if tt > 0.0 { ts / tt } else { 0.0 };
            let omega32 = omega as f32;
            let mut r_l1 = 0.0;
            for i in 0..n {
                x[i] += omega * f64::from(y[i]);
                r[i] = s[i] - omega32 * t[i];
                r_l1 += f64::from(r[i].abs());
            }
            run.residual = r_l1 / norm;
            if !run.residual.is_finite() {
                break;
            }
            if run.residual <= target {
                run.reached = true;
                break;
            }
        }
        self.work = w;
        run
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::{DirectSolver, Factorisation};
    use crate::matrix::FvMatrix;
    use geometry::{Mesh, MeshControls, Outline, PortEnd};

    fn port_mesh() -> FvMesh {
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
        FvMesh::new(Mesh::build(&o, &MeshControls::default()).unwrap())
    }

    /// A non-symmetric M-matrix: diffusion plus upwind convection with a varying flux, weakly
    /// diagonally dominant (an added 0.01 per cell), coefficients inexact in single precision.
    fn convection_diffusion_matrix(mesh: &FvMesh) -> FvMatrix {
        let mut m = FvMatrix::zeros(mesh);
        for f in 0..mesh.n_internal() {
            let (p, q) = (mesh.mesh.owner[f], mesh.mesh.neighbour[f]);
            let d = 1.0 + (f % 7) as f64 / 3.0;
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
        m
    }

    fn residual_l1(mesh: &FvMesh, m: &FvMatrix, x: &[f64]) -> f64 {
        let mut a_x = vec![0.0; x.len()];
        m.multiply(mesh, x, &mut a_x);
        m.source
            .iter()
            .zip(&a_x)
            .map(|(b, ax)| (b - ax).abs())
            .sum()
    }

    #[test]
    fn bicgstab_matches_the_direct_solve_of_a_convection_diffusion_matrix() {
        // Far below single precision: only the double-precision restarts get there.
        let mesh = port_mesh();
        let m = convection_diffusion_matrix(&mesh);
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
        let rep = BiCgStab::new(&mesh).solve(&mesh, m.ldu(), &mut x, &controls);
        let scale = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = x
            .iter()
            .zip(&exact)
            .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        assert!(err < 1e-8 * scale, "error {err} after {rep:?}");
    }

    #[test]
    fn the_reported_residuals_are_the_double_precision_residuals() {
        // What SIMPLE reads: the initial residual is the equation's normalised residual at the
        // guess, and the final one (a single-precision estimate) is the true residual of the
        // returned x to a small fraction of the target, at the reductions the outer loop asks for.
        let mesh = port_mesh();
        let m = convection_diffusion_matrix(&mesh);
        let guess: Vec<f64> = (0..mesh.n_cells()).map(|c| (c % 13) as f64 * 0.3).collect();
        let mut solver = BiCgStab::new(&mesh);
        for relative_tolerance in [0.1, 0.01, 1e-4] {
            let mut x = guess.clone();
            let controls = KrylovControls {
                tolerance: 1e-14,
                relative_tolerance,
                max_iterations: 500,
            };
            let rep = solver.solve(&mesh, m.ldu(), &mut x, &controls);
            let initial = m.normalised_residual(&mesh, &guess);
            assert!(
                (rep.initial_residual - initial).abs() <= 1e-12 * initial,
                "{rep:?}"
            );
            let target = relative_tolerance * initial;
            // The solver keeps the normalisation of the guess: the true final residual is the
            // L1 norm of b - A x over the guess's, times the initial residual.
            let true_final = residual_l1(&mesh, &m, &x) / residual_l1(&mesh, &m, &guess) * initial;
            assert!(rep.final_residual <= target, "{rep:?}");
            assert!(
                (true_final - rep.final_residual).abs() <= 1e-3 * target,
                "true {true_final:e}, reported {:e}",
                rep.final_residual
            );
        }
    }
}
