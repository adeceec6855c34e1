//! The pressure-correction solve, direct against multigrid, on the seed sudden port in a developed
//! state (30 outer iterations from the potential-flow start, k-epsilon, 0.05 m/s), one core, at the
//! four meshes of `solver_scaling`. Prints, per mesh and solver, the best of repeated solves (5
//! Cholesky, 15 multigrid) of the same matrix (the shared machine's bursts only ever add time), CG
//! iterations and the final relative residual. Run: `cargo bench --bench pressure_solvers` (`--
//! --radial 28 56` for some sizes, `-- --multigrid-only` without the Cholesky rows).

use portdamp::case::Case;
use portdamp::pipeline;
use solver::linear::{AmgPcg, DirectSolver, Factorisation};
use std::time::Instant;

/// Best wall time of `runs` calls of `f`, seconds.
fn best_of(runs: usize, mut f: impl FnMut()) -> f64 {
    (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    solver::linear::use_single_thread();
    let args: Vec<String> = std::env::args().collect();
    let radial: Vec<usize> = match args.iter().position(|a| a == "--radial") {
        Some(i) => args[i + 1..]
            .iter()
            .filter_map(|a| a.parse().ok())
            .collect(),
        None => vec![28, 56, 80, 120],
    };
    // `--multigrid-only` skips the Cholesky rows (for quick A/B runs of the multigrid).
    let multigrid_only = args.iter().any(|a| a == "--multigrid-only");
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/seed-sudden.toml");
    // The seed sudden port with the log-law k-epsilon on its graded mesh (3 804 cells at the default
    // 16 radial cells), as BENCHMARKS.md measures it: the shipped case is on SST.
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("model = \"k-omega-sst\"", "model = \"k-epsilon\"");
    println!(
        "{:>8} {:>22} {:>10} {:>6} {:>10}",
        "cells", "solver", "ms", "CG its", "|r|/|r0|"
    );
    for r in radial {
        let mut case = Case::from_toml(&text).unwrap();
        // The graded mesh, not the log-layer one k-epsilon takes by default since issue 33.
        case.first_cell_yplus = None;
        case.mesh.radial_cells = r;
        case.solver.pressure_solver = solver::settings::PressureSolverKind::Direct;
        let (mut s, _) = pipeline::build_solver(&case, 0.05).unwrap();
        let mut flow = pipeline::starting_flow(&case, &mut s, 0.05).unwrap();
        for it in 1..=30 {
            s.relaxed_iteration(&mut flow, it).unwrap();
        }
        let m = s.correction_matrix().clone();
        let mesh = &s.mesh;
        let n = mesh.n_cells();
        let mut x = vec![0.0; n];
        if !multigrid_only {
            let mut direct = DirectSolver::new(mesh, Factorisation::Cholesky);
            direct.solve(&m, &mut x).unwrap(); // symbolic phase, once per mesh
            let t = best_of(5, || direct.solve(&m, &mut x).unwrap());
            println!(
                "{n:>8} {:>22} {:>10.2} {:>6} {:>10}",
                "Cholesky",
                t * 1e3,
                "-",
                "-"
            );
        } else {
            x.fill(1.0); // `A x` below multiplies the Cholesky solution otherwise
        }
        let mut y = vec![0.0; n];
        let t = best_of(20, || m.multiply(mesh, &x, &mut y));
        println!("{n:>8} {:>22} {:>10.3}", "A x (face loop)", t * 1e3);
        let ni = mesh.n_internal();
        let mut amg = AmgPcg::new(n, &mesh.mesh.owner[..ni], &mesh.mesh.neighbour[..ni]);
        for tol in [1e-1, 1e-2] {
            let mut report = None;
            let t = best_of(15, || {
                x.fill(0.0);
                report = Some(amg.solve(&m, &mut x, tol, 0.0, 200).unwrap());
            });
            let rep = report.unwrap();
            println!(
                "{n:>8} {:>22} {:>10.2} {:>6} {:>10.1e}",
                format!("multigrid relTol {tol:.0e}"),
                t * 1e3,
                rep.iterations,
                rep.relative_residual
            );
        }
        // Built from this matrix (the solver builds its hierarchy from the potential-flow start's).
        println!("{n:>8} multigrid levels (cells): {:?}", amg.level_sizes());
    }
}
