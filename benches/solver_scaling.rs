//! Cost growth with mesh size (issue 5): the seed sudden port, k-epsilon at 0.05 m/s, solved to
//! convergence at four meshes from about 10k to 160k cells (`mesh.radial_cells` 28, 56, 80, 120;
//! the axial spacing follows), one core. Prints cells, outer iterations, seconds per SIMPLE
//! iteration (the SIMPLE loop's wall time over its iterations, from the solve's history), peak
//! memory and the exponent b of `seconds per iteration ~ cells^b` (least squares in log-log).
//!
//! Run: `cargo bench --bench solver_scaling` (10-13 minutes on one core). Each run is a child
//! process of this binary so its peak resident memory (VmHWM) is its own; each size runs
//! [`REPEATS`] times and its fastest run is the one printed and fitted (the time per iteration of
//! identical runs varies by 10-40 % on a shared VM; every run's is printed too).
//! `cargo bench --bench solver_scaling -- --radial 28` runs one size (add `--iterations N` to stop
//! after N outer iterations). `-- --rounds N` runs every size N times instead, in rounds (each
//! round runs each size once, smallest first), so that a host that gets busier or quieter during
//! the bench weighs on every size alike (about 8 minutes a round).

use portdamp::case::Case;
use portdamp::pipeline;

const RADIAL: [usize; 4] = [28, 56, 80, 120];
/// Runs per size, the fastest kept: about a minute of repeats for the small meshes, one run of the
/// largest (6 min). Fewer repeats where the time per iteration is larger tend to overstate the
/// exponent (noise only adds time, and the large sizes get fewer chances at a quiet run).
const REPEATS: [usize; 4] = [7, 3, 2, 1];

/// Peak resident memory of this process, bytes (Linux `VmHWM`).
fn peak_rss_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        .map_or(0, |kb| kb * 1024)
}

/// Solves one size (to convergence, or for `iterations` outer iterations) and prints `cells
/// iterations converged s_per_iteration total_s peak_bytes`.
fn run_one(radial: usize, iterations: Option<usize>) {
    solver::linear::use_single_thread();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/seed-sudden.toml");
    // The seed sudden port with the log-law k-epsilon on its graded mesh (3 804 cells at the default
    // 16 radial cells), as BENCHMARKS.md measures it: the shipped case is on SST.
    let text = std::fs::read_to_string(path).unwrap();
    let mut case =
        Case::from_toml(&text.replace("model = \"k-omega-sst\"", "model = \"k-epsilon\"")).unwrap();
    assert_eq!(case.flow.model.name(), "k-epsilon");
    // The graded mesh, not the log-layer one k-epsilon takes by default since issue 33.
    case.first_cell_yplus = None;
    case.mesh.radial_cells = radial;
    case.solver.max_iterations = iterations.unwrap_or(6000);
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

/// One child run of `radial`: (cells, iterations, converged, s per iteration, solve s, peak bytes).
fn run_child(exe: &std::path::Path, radial: usize) -> (f64, String, String, f64, String, f64) {
    let out = std::process::Command::new(exe)
        .args(["--radial", &radial.to_string()])
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .expect("the bench binary runs itself");
    let text = String::from_utf8_lossy(&out.stdout);
    let f: Vec<&str> = text.split_whitespace().collect();
    assert!(
        out.status.success() && f.len() >= 6,
        "child run of --radial {radial} failed ({}): {text:?} {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    let number = |s: &str| s.parse::<f64>().expect("child prints numbers");
    (
        number(f[0]),
        f[1].to_string(),
        f[2].to_string(),
        number(f[3]),
        f[4].to_string(),
        number(f[5]),
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--radial") {
        // `--iterations N` stops after N outer iterations (benches/cache_model.py runs a few
        // under cachegrind).
        let iterations = args
            .iter()
            .position(|a| a == "--iterations")
            .map(|j| args[j + 1].parse().expect("--iterations N"));
        run_one(args[i + 1].parse().expect("--radial N"), iterations);
        return;
    }
    println!(
        "{:>7} {:>8} {:>11} {:>10} {:>14} {:>36} {:>10} {:>10} {:>12}",
        "radial",
        "cells",
        "iterations",
        "converged",
        "ms/iteration",
        "(every run)",
        "solve s",
        "peak MiB",
        "bytes/cell"
    );
    let exe = std::env::current_exe().unwrap();
    let rounds = args.iter().position(|a| a == "--rounds").map(|j| {
        match args.get(j + 1).and_then(|v| v.parse::<usize>().ok()) {
            Some(n) if n >= 1 => n,
            _ => panic!("--rounds takes a number of rounds of at least 1"),
        }
    });
    // The same solve several times per size; the fastest run stands for the size (on a shared
    // machine noise only ever adds time).
    let all_runs: Vec<Vec<_>> = match rounds {
        Some(n) => {
            let mut all = vec![Vec::new(); RADIAL.len()];
            for _ in 0..n {
                for (k, radial) in RADIAL.into_iter().enumerate() {
                    all[k].push(run_child(&exe, radial));
                }
            }
            all
        }
        None => RADIAL
            .into_iter()
            .zip(REPEATS)
            .map(|(radial, repeats)| (0..repeats).map(|_| run_child(&exe, radial)).collect())
            .collect(),
    };
    let mut points = Vec::new();
    for (radial, runs) in RADIAL.into_iter().zip(all_runs) {
        // The runs are the same deterministic solve; only their timing may differ.
        for r in &runs[1..] {
            assert_eq!(
                (r.0, &r.1, &r.2),
                (runs[0].0, &runs[0].1, &runs[0].2),
                "repeated runs of --radial {radial} differ in cells, iterations or convergence"
            );
        }
        let every: Vec<String> = runs.iter().map(|r| format!("{:.2}", 1e3 * r.3)).collect();
        let best = runs
            .iter()
            .min_by(|a, b| a.3.total_cmp(&b.3))
            .expect("at least one run");
        let (cells, iterations, converged, per_it, solve_s, peak) = best;
        println!(
            "{:>7} {:>8} {:>11} {:>10} {:>14.2} {:>36} {:>10} {:>10.1} {:>12.0}",
            radial,
            cells,
            iterations,
            converged,
            1e3 * per_it,
            every.join(" "),
            solve_s,
            peak / 1048576.0,
            peak / cells
        );
        points.push((cells.ln(), per_it.ln()));
    }
    let (exponent, _) = portdamp::validate::measure::line_fit(&points);
    println!(
        "seconds per iteration ~ cells^{:.2} (least squares, log-log, fastest run per size)",
        exponent
    );
}
