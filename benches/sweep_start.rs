//! Sweeps from cold starts against warm-started chains (issue 20), on 2 cores: every velocity of
//! a case solved (a) all in parallel from the cold (potential-flow) start and (b) in the chains
//! of `portdamp sweep` (`commands::sweep::chains`: per direction at most `SWEEP_CHAINS` runs of
//! neighbouring speeds, each point after a chain's first started from the converged one before
//! it), each on rayon's pool. Prints, per case and strategy, the wall time of the whole sweep
//! (median of `--repeat` runs), the outer iterations summed over the points, and the largest
//! difference of dp_total and F_z between the two strategies' answers.
//!
//! Run: `cargo bench --bench sweep_start -- [--repeat 3] [CASE.toml ...]` (default: both seed
//! ports and the D 60 sudden and conical ports, whose meshes are graded per velocity).

use portdamp::case::Case;
use portdamp::commands::sweep::sweep;
use portdamp::pipeline::{self, Summary};
use rayon::prelude::*;
use std::time::Instant;

fn cold(case: &Case) -> Vec<Summary> {
    case.flow
        .velocities
        .par_iter()
        .map(|&v| pipeline::solve(case, v, |_| {}).unwrap().summary)
        .collect()
}

/// The sweep as `portdamp sweep` runs it (its chains), without the files.
fn warm(case: &Case) -> Vec<Summary> {
    let result = sweep(case, true).unwrap();
    assert!(result.failed.is_empty());
    result.points
}

fn timed(f: impl Fn() -> Vec<Summary>, repeat: usize) -> (f64, Vec<Summary>) {
    let mut runs: Vec<(f64, Vec<Summary>)> = (0..repeat)
        .map(|_| {
            let t = Instant::now();
            let s = f();
            (t.elapsed().as_secs_f64(), s)
        })
        .collect();
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    runs.swap_remove(repeat / 2)
}

fn main() {
    let mut args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let mut repeat = 3;
    if let Some(i) = args.iter().position(|a| a == "--repeat") {
        repeat = args[i + 1].parse().expect("--repeat N");
        args.drain(i..i + 2);
    }
    let root = env!("CARGO_MANIFEST_DIR");
    if args.is_empty() {
        args = ["seed-sudden", "seed-conical", "d60-sudden", "d60-conical"]
            .iter()
            .map(|c| format!("{root}/cases/{c}.toml"))
            .collect();
    }
    solver::linear::use_single_thread();
    println!("| case | points | cold: wall s | iterations | chains: wall s | iterations | cold / chains | largest difference |");
    println!("|---|---|---|---|---|---|---|---|");
    for path in &args {
        let case = Case::from_toml(&std::fs::read_to_string(path).unwrap()).unwrap();
        let (tc, c) = timed(|| cold(&case), repeat);
        let (tw, w) = timed(|| warm(&case), repeat);
        let its = |s: &[Summary]| s.iter().map(|s| s.iterations).sum::<usize>();
        let diff = c
            .iter()
            .zip(&w)
            .map(|(a, b)| {
                let dp = (a.dp_total_pa - b.dp_total_pa).abs() / a.dp_total_pa.abs();
                dp.max((a.force_z_n - b.force_z_n).abs() / a.force_z_n.abs())
            })
            .fold(0.0, f64::max);
        println!(
            "| {} | {} | {tc:.2} | {} | {tw:.2} | {} | {:.2} | {diff:.1e} |",
            case.name,
            c.len(),
            its(&c),
            its(&w),
            tc / tw
        );
    }
}
