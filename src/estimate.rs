//! What a solve will cost, said before it starts: cells, peak memory and wall time, from the
//! mesh of the case and the measured scaling of BENCHMARKS.md section 3.

use crate::case::Case;

/// Wall time of one SIMPLE iteration on the 9 756-cell seed mesh, s (BENCHMARKS.md section 3,
/// k-epsilon, machine 2's default repeats).
const SECONDS_PER_ITERATION_AT_REFERENCE: f64 = 4.58e-3;
/// Cells of that reference mesh.
const REFERENCE_CELLS: f64 = 9756.0;
/// Growth of the time per iteration with the cell count (section 3: cells^1.04-1.23 over the two
/// machines; the steeper end, so the estimate does not flatter a large mesh).
const TIME_EXPONENT: f64 = 1.23;
/// Peak resident memory per cell, bytes (section 3: 1 364-1 829 bytes per cell measured).
const BYTES_PER_CELL: f64 = 1829.0;
/// A solve whose upper time estimate exceeds this many seconds is announced.
const LONG_SOLVE_S: f64 = 60.0;

/// The cost of solving a case.
#[derive(Debug, Clone, Copy)]
pub struct Estimate {
    /// Cells of the mesh.
    pub cells: usize,
    /// Peak memory of one solve, bytes.
    pub bytes: f64,
    /// Wall time of one iteration, s.
    pub seconds_per_iteration: f64,
    /// Wall time if every solve runs to `solver.max_iterations`, s.
    pub seconds_at_most: f64,
}

/// The estimate for `solves` solves of `case` (run `parallel` at a time) on the mesh of its
/// first velocity.
pub fn estimate(case: &Case, solves: usize, parallel: usize) -> anyhow::Result<Estimate> {
    let v = case
        .flow
        .velocity
        .or(case.flow.velocities.first().copied())
        .unwrap_or(1.0);
    let mesh = case.build_mesh(&case.outline, &case.mesh_controls(v), false)?;
    let cells = mesh.n_cells();
    let per_iteration =
        SECONDS_PER_ITERATION_AT_REFERENCE * (cells as f64 / REFERENCE_CELLS).powf(TIME_EXPONENT);
    let waves = solves.div_ceil(parallel.max(1)) as f64;
    Ok(Estimate {
        cells,
        bytes: BYTES_PER_CELL * cells as f64 * solves.min(parallel.max(1)) as f64,
        seconds_per_iteration: per_iteration,
        seconds_at_most: per_iteration * case.solver.max_iterations as f64 * waves,
    })
}

/// Available memory of the machine, bytes (Linux `MemAvailable`), if known.
fn available_bytes() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// A duration in words, rounded.
pub fn duration_text(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// Prints the estimate of `solves` solves of `case` to stderr when it is long or the memory
/// would not fit, even under `--quiet` (it is a notice, not progress).
pub fn announce(case: &Case, solves: usize) -> anyhow::Result<()> {
    let parallel = rayon::current_num_threads();
    let e = estimate(case, solves, parallel)?;
    let mib = e.bytes / (1024.0 * 1024.0);
    let short_of_memory = available_bytes().is_some_and(|a| e.bytes > a);
    if e.seconds_at_most > LONG_SOLVE_S || short_of_memory {
        eprintln!(
            "estimate: {} solve(s) of {} cells, about {mib:.0} MiB at once, {:.2} s per iteration: \
             up to {} if every solve runs its {} iterations (from the measured scaling of \
             BENCHMARKS.md section 3; a converging solve stops earlier)",
            solves,
            e.cells,
            e.seconds_per_iteration,
            duration_text(e.seconds_at_most),
            case.solver.max_iterations
        );
    }
    if short_of_memory {
        eprintln!(
            "warning: the estimated {mib:.0} MiB exceed the memory available now ({:.0} MiB); \
             coarsen the mesh (mesh.radial_cells) or solve fewer points at once",
            available_bytes().unwrap_or(0.0) / (1024.0 * 1024.0)
        );
    }
    Ok(())
}
