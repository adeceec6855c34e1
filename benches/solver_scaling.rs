//! Cost growth with mesh size (issue 5): the seed sudden port, k-epsilon at 0.05 m/s, solved to
//! convergence at four meshes from about 10k to 160k cells (`mesh.radial_cells` 28, 56, 80, 120;
//! the axial spacing follows), one core. Prints cells, outer iterations, seconds per SIMPLE
//! iteration (the SIMPLE loop's wall time over its iterations, from the solve's history), peak
//! memory and the exponent b of `seconds per iteration ~ cells^b` (least squares in log-log).
//!
//! Run: `cargo bench --bench solver_scaling` (about 15 minutes on one core). Each size runs in a
//! child process of this binary so its peak resident memory (VmHWM) is its own.
//! `cargo bench --bench solver_scaling -- --radial 28` runs one size.

use portdamp::case::Case;
use portdamp::pipeline;

const RADIAL: [usize; 4] = [28, 56, 80, 120];

/// Peak resident memory of this process, bytes (Linux `VmHWM`).
fn peak_rss_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        .map_or(0, |kb| kb * 1024)
}

/// Solves one size and prints `cells iterations converged s_per_iteration total_s peak_bytes`.
fn run_one(radial: usize) {
    solver::linear::use_single_thread();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/seed-sudden.toml");
    let mut case = Case::from_toml(&std::fs::read_to_string(path).unwrap()).unwrap();
    case.mesh.radial_cells = radial;
    case.solver.max_iterations = 6000;
    let s = pipeline::solve(&case, 0.05, |_| {}).unwrap();
    let samples = &s.solution.samples;
    let loop_s = samples.last().map_or(0.0, |x| x.seconds);
    println!(
        "{} {} {} {:.6} {:.3} {}",
        s.summary.cells,
        s.summary.iterations,
        s.summary.converged,
        loop_s / samples.len() as f64,
        s.summary.wall_seconds,
        peak_rss_bytes()
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--radial") {
        run_one(args[i + 1].parse().expect("--radial N"));
        return;
    }
    println!(
        "{:>7} {:>8} {:>11} {:>10} {:>14} {:>10} {:>10} {:>12}",
        "radial",
        "cells",
        "iterations",
        "converged",
        "ms/iteration",
        "solve s",
        "peak MiB",
        "bytes/cell"
    );
    let exe = std::env::current_exe().unwrap();
    let mut points = Vec::new();
    for radial in RADIAL {
        let out = std::process::Command::new(&exe)
            .args(["--radial", &radial.to_string()])
            .env("RAYON_NUM_THREADS", "1")
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        let f: Vec<&str> = text.split_whitespace().collect();
        let (cells, per_it, peak): (f64, f64, f64) = (
            f[0].parse().unwrap(),
            f[3].parse().unwrap(),
            f[5].parse().unwrap(),
        );
        println!(
            "{:>7} {:>8} {:>11} {:>10} {:>14.2} {:>10} {:>10.1} {:>12.0}",
            radial,
            f[0],
            f[1],
            f[2],
            1e3 * per_it,
            f[4],
            peak / 1048576.0,
            peak / cells
        );
        points.push((cells.ln(), per_it.ln()));
    }
    let (exponent, _) = portdamp::validate::measure::line_fit(&points);
    println!(
        "seconds per iteration ~ cells^{:.2} (least squares, log-log)",
        exponent
    );
}
