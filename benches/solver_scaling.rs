//! Cost growth with mesh size: one SIMPLE iteration and a full converged laminar solve of the
//! laminar sudden port (`cases/port-laminar.toml`) at three mesh resolutions.
//! Run: `cargo bench --bench solver_scaling`. Prints cells, iterations and seconds.

use portdamp::case::Case;
use portdamp::pipeline;
use solver::linear::{BiCgStab, DirectSolver, Factorisation, KrylovControls};
use std::time::Instant;

/// Seconds per pressure-correction solve: faer sparse Cholesky (symbolic factorisation reused)
/// against BiCGStab-DILU converged to 1e-10 of the initial residual, on the same matrix.
fn pressure_solvers(solver: &portdamp::pipeline::Solved) -> (f64, f64, usize) {
    let mesh = &solver.solver.mesh;
    let m = solver.solver.correction_matrix();
    let n = mesh.n_cells();
    let reps = 10;
    let mut direct = DirectSolver::new(mesh, Factorisation::Cholesky);
    let mut x = vec![0.0; n];
    direct.solve(m, &mut x).unwrap(); // symbolic factorisation, done once per mesh
    let t = Instant::now();
    for _ in 0..reps {
        direct.solve(m, &mut x).unwrap();
    }
    let t_direct = t.elapsed().as_secs_f64() / reps as f64;
    let mut krylov = BiCgStab::new(mesh);
    let controls = KrylovControls {
        tolerance: 1e-300,
        relative_tolerance: 1e-10,
        max_iterations: 5000,
    };
    let t = Instant::now();
    let mut its = 0;
    for _ in 0..reps {
        let mut y = vec![0.0; n];
        its = krylov.solve(m, &mut y, &controls).iterations;
    }
    (t_direct, t.elapsed().as_secs_f64() / reps as f64, its)
}

fn main() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/port-laminar.toml");
    let base = Case::from_toml(&std::fs::read_to_string(path).unwrap()).unwrap();
    let v = base.flow.velocity.unwrap();
    println!(
        "{:>8} {:>8} {:>14} {:>11} {:>12} {:>10} {:>14} {:>14} {:>6}",
        "radial",
        "cells",
        "s/iteration",
        "iterations",
        "solve s",
        "converged",
        "p' Cholesky s",
        "p' BiCGStab s",
        "its"
    );
    for radial in [8, 16, 32] {
        let mut case = base.clone();
        case.mesh.radial_cells = radial;
        // One iteration: the mean of 10 iterations after 5 warm-up ones on a fresh solver.
        let (mut solver, _) = pipeline::build_solver(&case, v).unwrap();
        let mut flow = solver.initial_flow(v);
        for it in 1..=5 {
            solver.iterate(&mut flow, it).unwrap();
        }
        let t = Instant::now();
        for it in 6..=15 {
            solver.iterate(&mut flow, it).unwrap();
        }
        let per_iteration = t.elapsed().as_secs_f64() / 10.0;
        let t = Instant::now();
        let solved = pipeline::solve(&case, v, |_| {}).unwrap();
        let total = t.elapsed().as_secs_f64();
        let (t_direct, t_krylov, its) = pressure_solvers(&solved);
        println!(
            "{:>8} {:>8} {:>14.5} {:>11} {:>12.3} {:>10} {:>14.6} {:>14.6} {:>6}",
            radial,
            solved.summary.cells,
            per_iteration,
            solved.summary.iterations,
            total,
            solved.summary.converged,
            t_direct,
            t_krylov,
            its
        );
    }
}
