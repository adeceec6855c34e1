//! `history.csv`: the convergence history of one solve, one row per outer iteration.
//!
//! Columns: `iteration`, `seconds` (wall time into the solve), the normalised residuals (momentum,
//! continuity, then one per turbulence equation, named by the model: `k`, `epsilon` for
//! k-epsilon; none in laminar flow), and what a user reads: the inlet-plane static pressure (Pa),
//! dp_total (Pa) and the port-wall force F_z (N), with the sign of the case's +z axis (a
//! reverse-flow solve reads negative) as in summary.json. It shows how soon the answer settles,
//! not just when the residuals did.

use super::write_atomic;
use crate::pipeline::Solved;
use std::fmt::Write;
use std::path::Path;

/// The header of `history.csv` for a model with these turbulence equations.
pub fn header(turbulence_equations: &[&str]) -> String {
    let mut h = String::from("iteration,seconds,u_z,u_r,continuity");
    for name in turbulence_equations {
        h.push(',');
        h.push_str(name);
    }
    h.push_str(",inlet_pressure_pa,dp_total_pa,force_z_n");
    h
}

/// Writes the history of `solved` to `path`, atomically.
pub fn write_history(path: &Path, solved: &Solved) -> anyhow::Result<()> {
    let sign = if solved.mirrored { -1.0 } else { 1.0 };
    let equations = solved
        .solver
        .turbulence
        .as_ref()
        .map_or(Vec::new(), |m| m.equations().to_vec());
    let mut text = header(&equations);
    text.push('\n');
    let sol = &solved.solution;
    for (r, s) in sol.history.iter().zip(&sol.samples) {
        write!(
            text,
            "{},{:.6},{:.6e},{:.6e},{:.6e}",
            r.iteration, s.seconds, r.u_z, r.u_r, r.continuity
        )?;
        for i in 0..equations.len() {
            // An iteration that left the turbulence out solved nothing there: 0.
            let t = r.turbulence.get(i).copied().unwrap_or(0.0);
            write!(text, ",{t:.6e}")?;
        }
        writeln!(
            text,
            ",{:.9e},{:.9e},{:.9e}",
            sign * s.inlet_pressure_pa,
            sign * s.dp_total_pa,
            sign * s.force_z_n
        )?;
    }
    write_atomic(path, text.as_bytes())
}

/// The header of `time-history.csv`.
pub const TIME_HEADER: &str = "time_s,iteration,dp_total_pa,force_z_n,inlet_pressure_pa";

/// Writes the time loop's series of `solved` (one row per time step) to `path`, atomically; the
/// signs as in `history.csv`.
pub fn write_time_history(path: &Path, solved: &Solved) -> anyhow::Result<()> {
    let sign = if solved.mirrored { -1.0 } else { 1.0 };
    let mut text = String::from(TIME_HEADER);
    text.push('\n');
    for (t, s) in &solved.solution.time_series {
        writeln!(
            text,
            "{:.9e},{},{:.9e},{:.9e},{:.9e}",
            t,
            s.iteration,
            sign * s.dp_total_pa,
            sign * s.force_z_n,
            sign * s.inlet_pressure_pa
        )?;
    }
    write_atomic(path, text.as_bytes())
}
