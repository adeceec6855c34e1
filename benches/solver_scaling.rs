//! Cost growth with mesh size: one SIMPLE iteration and a full converged laminar solve of the
//! laminar sudden port (`cases/port-laminar.toml`) at three mesh resolutions.
//! Run: `cargo bench --bench solver_scaling`. Prints cells, iterations and seconds.

use portdamp::case::Case;
use portdamp::pipeline;
use std::time::Instant;

fn main() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/port-laminar.toml");
    let base = Case::from_toml(&std::fs::read_to_string(path).unwrap()).unwrap();
    let v = base.flow.velocity.unwrap();
    println!(
        "{:>8} {:>8} {:>14} {:>11} {:>12} {:>10}",
        "radial", "cells", "s/iteration", "iterations", "solve s", "converged"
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
        println!(
            "{:>8} {:>8} {:>14.5} {:>11} {:>12.3} {:>10}",
            radial,
            solved.summary.cells,
            per_iteration,
            solved.summary.iterations,
            total,
            solved.summary.converged
        );
    }
}
