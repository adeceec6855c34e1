//! BiCGStab (van der Vorst 1992) preconditioned with diagonal-incomplete LU (DILU), both on the
//! face addressing of an [`Ldu`] equation, as OpenFOAM's `PBiCGStab` + `DILU`. DILU assumes
//! positive pivots, which the diagonally dominant, under-relaxed momentum and k-epsilon matrices
//! give.
//!
//! DILU keeps the off-diagonals of `A` and modifies only the diagonal:
//! `D_N <- D_N - upper_f lower_f / D_P` over faces in owner order, so `M = (D + L) D^-1 (D + U)`.
//! Faces are stored sorted by owner with owner < neighbour, which makes the forward and backward
//! sweeps a single pass over the faces each, and each preconditioned product `A M^-1 v` two
//! passes: the product rides along with the backward sweep (`dilu.rs`). Written by hand because no Rust crate offers a
//! Krylov solver on this (lduMatrix) storage, and converting to CSR every iteration would cost
//! more than the solve.
//!
//! Mixed precision, as OpenFOAM's SPDP build (double-precision fields, single-precision linear
//! solvers): the residual `r = b - A x`, its normalisation and the solution `x` stay double
//! precision; the Krylov recurrence (its vectors, the DILU factor and a copy of `A` rounded to
//! single precision) runs in single precision, which halves the bytes its passes stream (only
//! `x` is still read and written in double). The recurrence solves for the correction of `x`
//! and stalls at single-precision round-off relative to the residual it starts from, far below
//! the reduction of 10-100 an outer iteration asks for; a target below
//! `RECURRENCE_REDUCTION` of a run's start restarts it from the double-precision residual
//! (iterative refinement, Carson & Higham 2018), so tolerances down to double-precision
//! round-off stay reachable and a converged solve is the double-precision solution. The
//! recurrence works in absolute units: single precision's range (1e-38 to 3e38) is about 29
//! orders of magnitude from the SI coefficients and residuals of these equations.
//!
//! [`BiCgStab::solve_vector`] solves the two components of an [`FvVectorMatrix`] side by side:
//! while both iterate, the face loops (`dilu.rs`) read the addressing and the shared
//! coefficients once for both; each component keeps its own recurrence and stopping test,
//! exactly as if solved alone, and the one that needs more iterations finishes alone.

mod dilu;

use crate::fvmesh::FvMesh;
use crate::matrix::{FvVectorMatrix, Ldu};
use dilu::{PreconditionedProduct, Rows, SetUp};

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
    /// Iterations used, over every run of the recurrence.
    pub iterations: usize,
    /// Normalised residual before the solve.
    pub initial_residual: f64,
    /// Normalised residual after the solve: the recurrence's estimate (in single precision,
    /// within a small fraction of the target of the true one), or the double-precision residual
    /// when the last restart met the target at once.
    pub final_residual: f64,
}

/// The reduction one run of the single-precision recurrence is asked for at most before the
/// double-precision residual is recomputed. Its residual estimate drifts from the true one at
/// single-precision round-off relative to where it started (times the growth of its
/// intermediate residuals); on the weakly dominant test matrix of this module, a run of 1e-4
/// without restarts ended 2e-9 of its start away from the true residual, so 1e-3 leaves
/// several orders of magnitude.
const RECURRENCE_REDUCTION: f64 = 1e-3;

/// BiCGStab-DILU workspace sized for a mesh. Its face loops read the mesh's 32-bit addressing
/// ([`FvMesh::face_cells`]): half the index bytes of the usize addressing made an outer
/// iteration at 160k cells 4 % faster (no change at 9.8k).
#[derive(Debug, Clone)]
pub struct BiCgStab {
    /// The shared off-diagonal coefficients, upper and lower, rounded to single precision.
    upper: Vec<f32>,
    lower: Vec<f32>,
    /// Their double-precision sum per row (`A xbar = xbar (a_P + off_sum)`).
    off_sum: Vec<f64>,
    /// One workspace per equation solved side by side (a second one at the first vector solve).
    equations: Vec<Equation>,
    /// Each row's faces, for the fused sweeps.
    rows: Rows,
}

/// The arrays of one equation.
#[derive(Debug, Clone)]
struct Equation {
    /// Reciprocal DILU diagonal.
    r_diag: Vec<f32>,
    /// a_P rounded to single precision.
    diag: Vec<f32>,
    /// `A x` in double precision (set-up and restarts).
    a_x: Vec<f64>,
    v: Vectors,
}

/// The recurrence's vectors.
#[derive(Debug, Clone)]
struct Vectors {
    r: Vec<f32>,
    r0: Vec<f32>,
    p: Vec<f32>,
    v: Vec<f32>,
    y: Vec<f32>,
    s: Vec<f32>,
    t: Vec<f32>,
}

impl Equation {
    fn new(n: usize) -> Equation {
        let z = || vec![0.0f32; n];
        Equation {
            r_diag: z(),
            diag: z(),
            a_x: vec![0.0; n],
            v: Vectors {
                r: z(),
                r0: z(),
                p: z(),
                v: z(),
                y: z(),
                s: z(),
                t: z(),
            },
        }
    }

    /// The double-precision residual `b - A x` (A x from `a_x`) rounded into `r` and the shadow
    /// residual `r0`; returns its L1 norm and `r . r`.
    fn residual_from_product(&mut self, b: &[f64]) -> (f64, f64) {
        let (mut r_l1, mut rr) = (0.0, 0.0);
        let v = &mut self.v;
        for i in 0..b.len() {
            let ri = b[i] - self.a_x[i];
            dilu::round_residual(ri, &mut v.r[i], &mut v.r0[i], &mut r_l1, &mut rr);
        }
        (r_l1, rr)
    }
}

/// One equation of a solve: its coefficients, solution, workspace and recurrence scalars.
struct Lane<'a> {
    diag: &'a [f64],
    source: &'a [f64],
    x: &'a mut [f64],
    eq: &'a mut Equation,
    /// OpenFOAM's normalisation factor of the residual.
    norm: f64,
    target: f64,
    report: KrylovReport,
    /// The current run of the recurrence: its target, iteration budget, `r . r` at its start.
    run_target: f64,
    budget: usize,
    rr: f64,
    rho: f64,
    alpha: f64,
    omega: f64,
    /// Taking part in the current iteration of the run.
    active: bool,
    /// The current run stopped at its target.
    reached: bool,
    /// The solve of this equation has ended.
    done: bool,
}

/// One half-step of the recurrence for one lane: `x += c y` (double precision) and
/// `out = a - c b` (single); returns `|out|_1`.
fn correct(x: &mut [f64], y: &[f32], c: f64, out: &mut [f32], a: &[f32], b: &[f32]) -> f64 {
    let c32 = c as f32;
    let mut l1 = 0.0;
    for i in 0..x.len() {
        out[i] = a[i] - c32 * b[i];
        x[i] += c * f64::from(y[i]);
        l1 += f64::from(out[i].abs());
    }
    l1
}

fn dot(a: &[f32], b: &[f32]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| f64::from(*x) * f64::from(*y))
        .sum()
}

/// Which vector of the recurrence a preconditioned product reads.
#[derive(Clone, Copy, PartialEq)]
enum Input {
    /// The residual (the first direction).
    R,
    /// The direction p.
    P,
    /// The intermediate residual s.
    S,
}

impl BiCgStab {
    /// A workspace for matrices on `mesh`.
    pub fn new(mesh: &FvMesh) -> BiCgStab {
        let (n, ni) = (mesh.n_cells(), mesh.n_internal());
        BiCgStab {
            upper: vec![0.0; ni],
            lower: vec![0.0; ni],
            off_sum: vec![0.0; n],
            equations: vec![Equation::new(n)],
            rows: Rows::new(n, &mesh.face_cells),
        }
    }

    /// Solves `m x = m.source` (an equation on `mesh`) from the initial guess in `x`.
    pub fn solve(
        &mut self,
        mesh: &FvMesh,
        m: Ldu<'_>,
        x: &mut [f64],
        c: &KrylovControls,
    ) -> KrylovReport {
        let [report] = self.solve_shared(mesh, [m.upper, m.lower], [m.diag], [m.source], [x], c);
        report
    }

    /// Solves both components of `m` (`m.component(c) x[c] = m.source[c]`) side by side; each
    /// report is the one [`BiCgStab::solve`] of that component alone gives, to the last bit.
    pub fn solve_vector(
        &mut self,
        mesh: &FvMesh,
        m: &FvVectorMatrix,
        x: [&mut [f64]; 2],
        c: &KrylovControls,
    ) -> [KrylovReport; 2] {
        if self.equations.len() < 2 {
            self.equations.push(Equation::new(mesh.n_cells()));
        }
        let diag = [m.diag[0].as_slice(), m.diag[1].as_slice()];
        let source = [m.source[0].as_slice(), m.source[1].as_slice()];
        self.solve_shared(mesh, [&m.upper, &m.lower], diag, source, x, c)
    }

    fn solve_shared<const K: usize>(
        &mut self,
        mesh: &FvMesh,
        off_diagonal: [&[f64]; 2],
        diag: [&[f64]; K],
        source: [&[f64]; K],
        x: [&mut [f64]; K],
        c: &KrylovControls,
    ) -> [KrylovReport; K] {
        let faces = &mesh.face_cells;
        let (upper32, lower32, off_sum) = (&mut self.upper, &mut self.lower, &mut self.off_sum);
        let mut eqs = self.equations.iter_mut();
        let mut x = x.into_iter();
        let mut lanes: [Lane; K] = std::array::from_fn(|k| Lane {
            diag: diag[k],
            source: source[k],
            x: x.next().expect("one x per equation"),
            eq: eqs.next().expect("one workspace per equation"),
            norm: 0.0,
            target: 0.0,
            report: KrylovReport {
                iterations: 0,
                initial_residual: 0.0,
                final_residual: 0.0,
            },
            run_target: 0.0,
            budget: 0,
            rr: 0.0,
            rho: 1.0,
            alpha: 1.0,
            omega: 1.0,
            active: false,
            reached: false,
            done: false,
        });
        // The set-up: DILU factorisation, the single-precision matrix, A x, the residual and
        // its normalisation in one face pass.
        let set_up = lanes.each_mut().map(|l| SetUp {
            diag: l.diag,
            source: l.source,
            x: l.x,
            diag32: &mut l.eq.diag,
            r_diag: &mut l.eq.r_diag,
            a_x: &mut l.eq.a_x,
            r: &mut l.eq.v.r,
            r0: &mut l.eq.v.r0,
        });
        let initial = dilu::set_up(
            faces,
            &self.rows,
            off_diagonal,
            [&mut *upper32, &mut *lower32],
            off_sum,
            set_up,
        );
        let off32 = [upper32.as_slice(), lower32.as_slice()];
        for (l, start) in lanes.iter_mut().zip(initial) {
            l.norm = start.norm + 1e-300;
            let initial = start.r_l1 / l.norm;
            l.report.initial_residual = initial;
            l.report.final_residual = initial;
            l.rr = start.rr;
            l.target = c.tolerance.max(c.relative_tolerance * initial);
        }
        let needs_run = |l: &Lane| {
            !l.done && l.report.final_residual > l.target && l.report.iterations < c.max_iterations
        };
        loop {
            let mut any = false;
            for l in lanes.iter_mut() {
                l.active = needs_run(l);
                if l.active {
                    l.run_target = l.target.max(RECURRENCE_REDUCTION * l.report.final_residual);
                    l.budget = c.max_iterations - l.report.iterations;
                    (l.rho, l.alpha, l.omega, l.reached) = (1.0, 1.0, 1.0, false);
                    any = true;
                }
            }
            if !any {
                break;
            }
            let ran = lanes.each_ref().map(|l| l.active);
            Self::recurrence(faces, &self.rows, off32, &mut lanes);
            let mut restart = false;
            for (l, ran) in lanes.iter_mut().zip(ran) {
                if !ran {
                    continue;
                }
                if l.run_target <= l.target || !l.reached {
                    l.done = true;
                    continue;
                }
                // Refinement: restart from the double-precision residual of the corrected x.
                let m = Ldu {
                    diag: l.diag,
                    upper: off_diagonal[0],
                    lower: off_diagonal[1],
                    source: l.source,
                };
                m.multiply(mesh, l.x, &mut l.eq.a_x);
                let (r_l1, rr) = l.eq.residual_from_product(l.source);
                (l.report.final_residual, l.rr) = (r_l1 / l.norm, rr);
                restart = true;
            }
            if !restart {
                break;
            }
        }
        lanes.map(|l| l.report)
    }

    /// One run of the single-precision recurrence for every active lane, from the residual in
    /// its `r` (with `r0 = r` and `rr = r . r`), correcting its `x` in double precision, until its
    /// normalised residual estimate is at most its `run_target` or its `budget` is spent.
    fn recurrence(faces: &[[u32; 2]], rows: &Rows, off: [&[f32]; 2], lanes: &mut [Lane]) {
        for it in 1.. {
            for l in lanes.iter_mut().filter(|l| l.active) {
                if it > l.budget {
                    l.active = false;
                    continue;
                }
                let (n, v) = (l.x.len(), &mut l.eq.v);
                let rho_new = if it == 1 { l.rr } else { dot(&v.r0, &v.r) };
                if rho_new == 0.0 || l.omega == 0.0 {
                    l.active = false;
                    continue;
                }
                let beta = ((rho_new / l.rho) * (l.alpha / l.omega)) as f32;
                if !beta.is_finite() {
                    // Near-breakdown scalars beyond single precision's range end the run
                    // (double precision would carry them only into an inf or NaN direction).
                    l.active = false;
                    continue;
                }
                l.rho = rho_new;
                // p = r + beta (p - omega v). The first direction is r itself (p = v = 0), which
                // r0 still holds at the second iteration: no copy into p until then.
                let omega32 = l.omega as f32;
                if it == 2 {
                    for i in 0..n {
                        v.p[i] = v.r[i] + beta * (v.r0[i] - omega32 * v.v[i]);
                    }
                } else if it > 2 {
                    for i in 0..n {
                        v.p[i] = v.r[i] + beta * (v.p[i] - omega32 * v.v[i]);
                    }
                }
            }
            if lanes.iter().all(|l| !l.active) {
                break;
            }
            let direction = if it == 1 { Input::R } else { Input::P };
            Self::preconditioned_product(faces, rows, off, lanes, direction);
            for l in lanes.iter_mut().filter(|l| l.active) {
                let v = &mut l.eq.v;
                let r0v = dot(&v.r0, &v.v);
                if r0v == 0.0 {
                    l.active = false;
                    continue;
                }
                l.alpha = l.rho / r0v;
                // Fused loops: each vector is read once per update, norms gathered on the way.
                let alpha = l.alpha;
                if !(alpha as f32).is_finite() {
                    l.active = false;
                    continue;
                }
                let s_l1 = correct(l.x, &v.y, alpha, &mut v.s, &v.r, &v.v);
                l.report.iterations += 1;
                l.report.final_residual = s_l1 / l.norm;
                if l.report.final_residual <= l.run_target {
                    (l.reached, l.active) = (true, false);
                }
            }
            if lanes.iter().all(|l| !l.active) {
                break;
            }
            Self::preconditioned_product(faces, rows, off, lanes, Input::S);
            for l in lanes.iter_mut().filter(|l| l.active) {
                let (n, v) = (l.x.len(), &mut l.eq.v);
                let (mut tt, mut ts) = (0.0, 0.0);
                for i in 0..n {
                    let (ti, si) = (f64::from(v.t[i]), f64::from(v.s[i]));
                    tt += ti * ti;
                    ts += ti * si;
                }
                l.omega = if tt > 0.0 { ts / tt } else { 0.0 };
                let omega = l.omega;
                if !(omega as f32).is_finite() {
                    l.active = false;
                    continue;
                }
                let r_l1 = correct(l.x, &v.y, omega, &mut v.r, &v.s, &v.t);
                l.report.final_residual = r_l1 / l.norm;
                if !l.report.final_residual.is_finite() {
                    l.active = false;
                } else if l.report.final_residual <= l.run_target {
                    (l.reached, l.active) = (true, false);
                }
            }
            if lanes.iter().all(|l| !l.active) {
                break;
            }
        }
    }

    /// `y = M^-1 input`, then `v = A y` (for the direction) or `t = A y` (for s), for every
    /// active lane of `lanes`, sharing each face pass.
    fn preconditioned_product(
        faces: &[[u32; 2]],
        rows: &Rows,
        off: [&[f32]; 2],
        lanes: &mut [Lane],
        input: Input,
    ) {
        match lanes {
            [a, b] if a.active && b.active => {
                dilu::preconditioned_product(
                    faces,
                    rows,
                    off,
                    [arrays(a, input), arrays(b, input)],
                );
            }
            [a, ..] | [_, a] if a.active => {
                dilu::preconditioned_product(faces, rows, off, [arrays(a, input)]);
            }
            _ => unreachable!("one or two equations side by side, one of them active"),
        }
    }
}

/// The arrays of `y = M^-1 input` and of `A y` into `v` (direction) or `t` (for s) of one lane.
fn arrays<'l>(l: &'l mut Lane<'_>, input: Input) -> PreconditionedProduct<'l> {
    let v = &mut l.eq.v;
    let (r, out) = match input {
        Input::R => (&v.r, &mut v.v),
        Input::P => (&v.p, &mut v.v),
        Input::S => (&v.s, &mut v.t),
    };
    PreconditionedProduct {
        r_diag: &l.eq.r_diag,
        diag: &l.eq.diag,
        r,
        w: &mut v.y,
        out,
    }
}

#[cfg(test)]
mod tests;
