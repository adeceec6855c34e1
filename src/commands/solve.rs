//! `portdamp solve CASE [--velocity V] [--out DIR]`.

use crate::case::{Case, CaseError};
use crate::output;
use crate::output::run_set::{Existing, RunSet};
use crate::pipeline::{self, Solved, Summary};
use crate::progress::Progress;
use anyhow::Context;
use solver::monitor::Convergence;
use std::path::Path;

/// Reads a case file; a missing or unreadable file is bad input (exit code 2).
pub fn read_case(path: &Path) -> anyhow::Result<Case> {
    Case::from_toml(&read_case_text(path)?).with_context(|| format!("in {}", path.display()))
}

/// The text of a case file; a missing or unreadable file is bad input naming `CASE`.
pub fn read_case_text(path: &Path) -> Result<String, CaseError> {
    std::fs::read_to_string(path).map_err(|e| CaseError {
        key: "CASE".to_string(),
        value: path.display().to_string(),
        allowed: format!("must be a readable TOML case file ({e})"),
    })
}

/// The velocity a single solve runs at: `--velocity` if given, else `flow.velocity`, checked.
pub fn case_velocity(case: &Case, velocity: Option<f64>) -> Result<f64, CaseError> {
    match velocity {
        Some(v) => crate::case::check_velocity("--velocity", v),
        None => match case.flow.velocity {
            Some(v) => crate::case::check_velocity("flow.velocity", v),
            None => Err(CaseError {
                key: "flow.velocity".to_string(),
                value: "(missing)".to_string(),
                allowed: "give flow.velocity in the case file or --velocity, in m/s, non-zero"
                    .to_string(),
            }),
        },
    }
}

/// Solves `case` at `velocity` (or its flow.velocity) and writes fields.vtu, summary.json and
/// history.csv to `out`.
pub fn solve_case(
    case: &Case,
    velocity: Option<f64>,
    out: &Path,
    quiet: bool,
) -> anyhow::Result<Solved> {
    let v = case_velocity(case, velocity)?;
    let mut progress = Progress::new(&case.name, case.flow.model.equations(), quiet);
    let solved = pipeline::solve(case, v, |r| progress.update(r))?;
    let s = &solved.summary;
    let periodic = s.dominant_frequency_hz.is_some();
    progress.finish(&format!(
        "{} after {} iterations ({:.2} s): dp_total {:.6e} Pa, force_z {:.6e} N, c {:.6e} N s/m",
        match s.convergence {
            Convergence::Residuals => "converged (residuals)",
            Convergence::Integrals => "converged (settled integrals)",
            Convergence::Extrapolated => "converged (integrals' remaining change estimated)",
            Convergence::TimeAveraged if periodic => "time-averaged (periodic: no steady state)",
            Convergence::TimeAveraged => "time-averaged (settled in time without a period)",
            Convergence::NotConverged => "NOT converged",
        },
        s.iterations,
        s.wall_seconds,
        s.dp_total_pa,
        s.force_z_n,
        s.damping_n_s_m
    ));
    output::write_fields(&out.join("fields.vtu"), &solved, case.fluid.density_kg_m3)?;
    output::write_json(&out.join("summary.json"), s)?;
    output::history::write_history(&out.join("history.csv"), &solved)?;
    output::write_profile(&out.join("profile.csv"), &solved, case.fluid.density_kg_m3)?;
    if !solved.solution.time_series.is_empty() {
        output::history::write_time_history(&out.join("time-history.csv"), &solved)?;
    }
    for f in &s.fallbacks {
        eprintln!(
            "note: {} gave no answer at iteration {} ({}); {} took over from the state of iteration {}",
            f.from, f.iteration, f.reason, f.to, f.restarted_from
        );
    }
    if let Some(t) = &s.time_average {
        eprintln!(
            "note: time loop: {} steps of {:.3e} s; dp_total {:.6e} Pa (min {:.6e}, max {:.6e}), F_z {:.6e} N \
             (min {:.6e}, max {:.6e}) over {}{}{}",
            t.time_steps,
            t.dt_s,
            t.dp_total_pa.mean,
            t.dp_total_pa.min,
            t.dp_total_pa.max,
            t.force_z_n.mean,
            t.force_z_n.min,
            t.force_z_n.max,
            match t.dominant_frequency_hz {
                Some(f) => format!(
                    "the last {} steps, {} whole period(s), dominant frequency {f:.4} Hz",
                    t.averaged_steps, t.periods
                ),
                None => format!("the last {} steps (no period)", t.averaged_steps),
            },
            match (&t.dp_total_interval, &t.force_z_interval, &t.dp_total_drift, &t.force_z_drift) {
                (Some(a), Some(b), _, _) => format!(
                    "; 95 % intervals +-{:.3e} Pa, +-{:.3e} N",
                    a.half_width_95, b.half_width_95
                ),
                (_, _, Some(a), Some(b)) => format!(
                    "; no interval (the series drifts): {:+.3e} Pa, {:+.3e} N between the window's halves",
                    a.change, b.change
                ),
                _ => "; no interval".to_string(),
            },
            if t.settled { "" } else { "; the means had NOT settled" }
        );
    }
    Ok(solved)
}

/// A warning when the mean flow's lowest absolute pressure lies below the vapour pressure.
pub fn cavitation_advice(case: &Case, s: &Summary) -> Option<String> {
    s.cavitates.then(|| {
        format!(
            "cavitation: the lowest absolute pressure of the mean flow is {:.4e} Pa (at z = {:.4} m, r = {:.4} m), \
             below the vapour pressure fluid.vapour_pressure = {} Pa with fluid.mean_pressure = {} Pa: \
             the liquid would boil there and this single-phase answer does not hold; raise the charge \
             pressure or lower the velocity (turbulent fluctuations start cavitation even earlier)",
            s.min_absolute_pressure_pa,
            s.min_pressure_at_m[0],
            s.min_pressure_at_m[1],
            case.pressure_level.vapour_pressure_pa,
            case.pressure_level.mean_pressure_pa
        )
    })
}

/// Port Reynolds number above which pipe flow is no longer laminar (Reynolds' 2300, the lower
/// end of the transition range 2300-4000; White, Fluid Mechanics, sec. 6.1).
pub const LAMINAR_RE_MAX: f64 = 2300.0;
/// Port Reynolds number below which pipe flow stays laminar and a RANS model, calibrated on
/// fully turbulent flows, does not hold (White, sec. 6.1: laminar below about 2000).
pub const RANS_RE_MIN: f64 = 2000.0;

/// A warning when the case's flow model is outside its regime at this point: laminar above
/// Re_port 2300, a RANS model below Re_port 2000.
pub fn regime_advice(case: &Case, s: &Summary) -> Option<String> {
    let re = s.reynolds_port;
    match case.flow.model.turbulence() {
        None if re > LAMINAR_RE_MAX => Some(format!(
            "the laminar model at Re_port {re:.0}: pipe flow is not laminar above about \
             {LAMINAR_RE_MAX} (transition 2300-4000), so this answer does not hold; set flow.model \
             to a RANS model (\"k-omega-sst\")"
        )),
        Some(m) if re < RANS_RE_MIN => Some(format!(
            "the {} model at Re_port {re:.0}: pipe flow is laminar below about {RANS_RE_MIN}, \
             where a RANS model calibrated on fully turbulent flows does not hold; set flow.model \
             = \"laminar\"",
            m.name
        )),
        _ => None,
    }
}

/// A warning, naming `mesh.first_cell_yplus`, when the first-cell y+ on the port bore lies
/// outside the range the turbulence model's wall treatment is valid in.
pub fn yplus_advice(case: &Case, s: &Summary) -> Option<String> {
    let model = case.flow.model.turbulence()?;
    let range = model.wall_yplus;
    if range.contains(s.yplus_bore_mean) {
        return None;
    }
    let valid: Vec<String> = range
        .valid
        .iter()
        .map(|[lo, hi]| format!("{lo}-{hi}"))
        .collect();
    let now = match case.first_cell_yplus {
        Some(y) => format!("now {y}: the wall shear differs from the pipe-friction estimate here"),
        None => format!(
            "now graded by mesh.wall_grading = {}",
            case.mesh.wall_grading
        ),
    };
    Some(format!(
        "first-cell y+ on the port bore is {:.1} (area mean; port walls overall: min {:.2}, max {:.1}, mean {:.1}), \
         outside the range of the {} wall treatment ({}); set mesh.first_cell_yplus = {} ({now})",
        s.yplus_bore_mean,
        s.yplus_min,
        s.yplus_max,
        s.yplus_mean,
        model.name,
        valid.join(" or "),
        range.advised
    ))
}

/// The `solve` subcommand.
pub fn run(
    case_path: &Path,
    velocity: Option<f64>,
    out: &Path,
    quiet: bool,
    existing: Existing,
) -> anyhow::Result<()> {
    let text = read_case_text(case_path)?;
    crate::output::run_set::refuse_input_inside(out, "CASE", case_path)?;
    let case = Case::from_toml(&text).with_context(|| format!("in {}", case_path.display()))?;
    case_velocity(&case, velocity)?;
    crate::estimate::announce(&case, 1)?;
    let set = RunSet::open(out, "solve", &case.name, text.as_bytes(), existing)?;
    let solved = solve_case(&case, velocity, set.dir(), quiet)?;
    set.finish()?;
    if let Some(b) = &solved.summary.loss_budget {
        for line in crate::loss_budget::lines(b, solved.summary.dp_total_pa) {
            crate::say!("{line}");
        }
    }
    if let Some(advice) = regime_advice(&case, &solved.summary) {
        eprintln!("warning: {advice}");
    }
    if let Some(advice) = yplus_advice(&case, &solved.summary) {
        eprintln!("warning: {advice}");
    }
    if let Some(advice) = cavitation_advice(&case, &solved.summary) {
        eprintln!("warning: {advice}");
    }
    if !solved.summary.converged {
        eprintln!(
            "warning: {} gave no answer of any kind in {} iterations (see fallbacks in summary.json); \
             results written but unconverged",
            case.name, solved.summary.iterations
        );
    }
    Ok(())
}
