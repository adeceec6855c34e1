//! `portdamp run [--out DIR]`: the embedded default job, no case file needed.

use crate::case::Case;
use crate::cases::EMBEDDED;
use crate::commands::solve::solve_case;
use anyhow::Context;
use std::path::Path;

/// Solves each embedded seed case at its `flow.velocity`, one output sub-directory per case.
pub fn run(out: &Path, quiet: bool) -> anyhow::Result<()> {
    for (file, text) in EMBEDDED {
        let case = Case::from_toml(text).with_context(|| format!("embedded case {file}"))?;
        let dir = out.join(&case.name);
        let solved = solve_case(&case, None, &dir, quiet)?;
        println!(
            "{:<10} dp_total {:>12.4} Pa  force_z {:>10.4} N  c {:>10.3} N s/m  ({} iterations, {}) -> {}",
            case.name,
            solved.summary.dp_total_pa,
            solved.summary.force_z_n,
            solved.summary.damping_n_s_m,
            solved.summary.iterations,
            if solved.summary.converged { "converged" } else { "NOT converged" },
            dir.display()
        );
    }
    Ok(())
}
