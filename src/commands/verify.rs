//! `portdamp verify CASE [--velocity V] [--ratio R] [--out DIR]`: solution verification of a case
//! on three systematically refined meshes (Celik et al. 2008), the case's own mesh the finest.
//!
//! Each coarser mesh divides `mesh.radial_cells` and `mesh.min_block_cells` by the ratio and,
//! with `mesh.first_cell_yplus`, raises the largest growth from cell to cell to the power of it
//! and, for a resolved wall treatment, multiplies the wall y+ by it, so every cell (the wall
//! cells too) coarsens alike in both directions; a wall function's y+ is held, its wall cell
//! being part of the model ([`solver::turbulence::WallRange::wall_cell_refines`]).
//! `mesh.aspect_ratio` is kept. The refinement ratios the GCI uses are measured from the cell
//! counts.

use crate::case::{Case, CaseError};
use crate::executor::costliest_first;
use crate::output;
use crate::output::run_set::{Existing, RunSet};
use crate::pipeline::{self, Summary};
use anyhow::Context;
use serde::Serialize;
use solver::monitor::Convergence;
use solver::verification::{self, refinement_ratio_2d, Verification};
use std::collections::BTreeMap;
use std::path::Path;

/// Smallest refinement ratio between meshes Celik et al. (2008) accept ("desirable that r > 1.3").
pub const MIN_RATIO: f64 = 1.3;
/// How far below [`MIN_RATIO`] a measured ratio may fall: radial_cells are whole numbers, so the
/// default sqrt 2 on 16 cells gives 16 / 11 / 8, whose cell counts can land near 1.3.
const RATIO_ROUNDING: f64 = 0.05;
/// Default ratio between the three meshes: radial_cells 16 -> 11 -> 8.
pub const DEFAULT_RATIO: f64 = std::f64::consts::SQRT_2;
/// Largest ratio accepted: 2 is the classical doubling; more leaves the asymptotic range.
pub const MAX_RATIO: f64 = 2.0;

/// One of the three meshes.
#[derive(Debug, Clone, Serialize)]
pub struct VerifyMesh {
    /// `mesh.radial_cells` of this mesh.
    pub radial_cells: usize,
    /// Cells of the mesh.
    pub cells: usize,
    /// The wall y+ it was meshed for, if `mesh.first_cell_yplus` was given.
    pub first_cell_yplus: Option<f64>,
    /// Area-mean first-cell y+ on the port bore, as solved.
    pub yplus_bore_mean: f64,
    /// Kind of answer of the solve.
    pub convergence: Convergence,
    /// Outer iterations of the solve.
    pub iterations: usize,
}

/// `verify.json`.
#[derive(Debug, Clone, Serialize)]
pub struct VerifyReport {
    /// Case name.
    pub case: String,
    /// Relative velocity, m/s.
    pub velocity_m_s: f64,
    /// Turbulence model name (or "laminar").
    pub model: String,
    /// Nominal ratio of `mesh.radial_cells` between the meshes.
    pub ratio: f64,
    /// Measured refinement ratios [r32, r21] (coarse to medium, medium to fine) from the cell counts.
    pub refinement_ratios: [f64; 2],
    /// Coarse, medium, fine.
    pub meshes: Vec<VerifyMesh>,
    /// Per quantity: values, observed order, extrapolation, GCI, convergence.
    pub quantities: BTreeMap<&'static str, Verification>,
}

/// A quantity of a solve's summary.
type Quantity = fn(&Summary) -> f64;

/// The quantities verified, by their `summary.json` names.
const QUANTITIES: [(&str, Quantity); 5] = [
    ("dp_total_pa", |s| s.dp_total_pa),
    ("dp_inlet_pa", |s| s.dp_inlet_pa),
    ("dp_outlet_pa", |s| s.dp_outlet_pa),
    ("force_z_n", |s| s.force_z_n),
    ("damping_n_s_m", |s| s.damping_n_s_m),
];

/// Checks `--ratio`.
pub fn check_ratio(ratio: f64) -> Result<f64, CaseError> {
    if ratio.is_finite() && (MIN_RATIO..=MAX_RATIO).contains(&ratio) {
        Ok(ratio)
    } else {
        Err(CaseError {
            key: "--ratio".to_string(),
            value: ratio.to_string(),
            allowed: format!(
                "must lie in [{MIN_RATIO}, {MAX_RATIO}] (Celik et al. 2008 ask for more than 1.3)"
            ),
        })
    }
}

/// The case on the mesh `level` steps coarser than its own (0 = its own).
fn coarsened(case: &Case, ratio: f64, level: i32) -> Result<Case, CaseError> {
    let f = ratio.powi(level);
    let mut c = case.clone();
    c.mesh.radial_cells = (case.mesh.radial_cells as f64 / f).round() as usize;
    c.mesh.min_block_cells = ((case.mesh.min_block_cells as f64 / f).round() as usize).max(1);
    let refines = case
        .flow
        .model
        .turbulence()
        .is_none_or(|m| m.wall_yplus.wall_cell_refines);
    c.first_cell_yplus = case
        .first_cell_yplus
        .map(|y| if refines { y * f } else { y });
    c.mesh.max_growth = case.mesh.max_growth.powf(f);
    if c.mesh.radial_cells < 2 {
        return Err(CaseError {
            key: "mesh.radial_cells".to_string(),
            value: case.mesh.radial_cells.to_string(),
            allowed: format!(
                "verify coarsens it twice by the ratio {ratio:.3}: it must be at least {} so the coarsest mesh has 2",
                (2.0 * ratio * ratio).ceil()
            ),
        });
    }
    Ok(c)
}

/// The integrals' remaining change (relative) each mesh of a study is solved to: the default
/// 1e-3 of the extrapolated stop is of the order of the differences between fine meshes (0.4 %
/// between the README's medium and fine seed meshes) and would pass into the observed order;
/// Celik et al. (2008) ask for iteration errors far below them. 1e-5 is about where the residual
/// stop at 1e-6 left the integrals of the seed ports.
pub const STUDY_INTEGRAL_TOLERANCE: f64 = 1e-5;

/// The case on its two coarser meshes and its own: coarse, medium, fine, each solved to
/// [`STUDY_INTEGRAL_TOLERANCE`] (or the case's own, if tighter).
pub fn mesh_family(case: &Case, ratio: f64) -> Result<[Case; 3], CaseError> {
    let ratio = check_ratio(ratio)?;
    let mut family = [
        coarsened(case, ratio, 2)?,
        coarsened(case, ratio, 1)?,
        case.clone(),
    ];
    for c in &mut family {
        c.solver.integral_tolerance = c.solver.integral_tolerance.min(STUDY_INTEGRAL_TOLERANCE);
    }
    Ok(family)
}

/// Solves `cases` at `v` in parallel; every one must give an answer.
pub fn solve_all(cases: &[Case], v: f64) -> anyhow::Result<Vec<Summary>> {
    // The finest mesh first: it takes about as long as the coarser ones together.
    let cost = |c: &Case| c.mesh.radial_cells as f64;
    let solved: Vec<Summary> = costliest_first(cases, cost, |c| {
        pipeline::solve(c, v, |_| {})
            .map(|s| s.summary)
            .with_context(|| format!("verify: mesh.radial_cells = {}", c.mesh.radial_cells))
    })
    .into_iter()
    .collect::<anyhow::Result<_>>()?;
    if let Some(s) = solved.iter().find(|s| !s.converged) {
        return Err(solver::SolverError::NotConverged {
            iterations: s.iterations,
        })
        .with_context(|| {
            format!(
                "verify at {v} m/s: the solve on {} cells gave no answer; no grid-convergence index without three answers",
                s.cells
            )
        });
    }
    Ok(solved)
}

/// Verifies every quantity from the summaries of the `family` (coarse, medium, fine) at `v`.
pub fn report(
    family: &[Case; 3],
    solved: &[Summary; 3],
    v: f64,
    ratio: f64,
) -> anyhow::Result<VerifyReport> {
    let cells: Vec<usize> = solved.iter().map(|s| s.cells).collect();
    let (r32, r21) = (
        refinement_ratio_2d(cells[0], cells[1]),
        refinement_ratio_2d(cells[1], cells[2]),
    );
    if r32 < MIN_RATIO - RATIO_ROUNDING || r21 < MIN_RATIO - RATIO_ROUNDING {
        return Err(CaseError {
            key: "--ratio".to_string(),
            value: ratio.to_string(),
            allowed: format!(
                "gives cell-count ratios r32 = {r32:.3}, r21 = {r21:.3} on this case (cells {cells:?}); raise it or mesh.radial_cells"
            ),
        }
        .into());
    }
    let quantities = QUANTITIES
        .iter()
        .map(|(name, of)| {
            let values = [of(&solved[0]), of(&solved[1]), of(&solved[2])];
            (*name, verification::verify(values, r21, r32))
        })
        .collect();
    let meshes = family
        .iter()
        .zip(solved)
        .map(|(c, s)| VerifyMesh {
            radial_cells: c.mesh.radial_cells,
            cells: s.cells,
            first_cell_yplus: c.first_cell_yplus,
            yplus_bore_mean: s.yplus_bore_mean,
            convergence: s.convergence,
            iterations: s.iterations,
        })
        .collect();
    Ok(VerifyReport {
        case: family[2].name.clone(),
        velocity_m_s: v,
        model: family[2].flow.model.name().to_string(),
        ratio,
        refinement_ratios: [r32, r21],
        meshes,
        quantities,
    })
}

/// Solves `case` at `v` on its own mesh and two coarser ones and verifies every quantity.
pub fn verify(case: &Case, v: f64, ratio: f64) -> anyhow::Result<VerifyReport> {
    let family = mesh_family(case, ratio)?;
    let solved: [Summary; 3] = solve_all(&family, v)?
        .try_into()
        .map_err(|_| anyhow::anyhow!("three meshes"))?;
    report(&family, &solved, v, ratio)
}

fn fmt_opt(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.map_or_else(|| "-".to_string(), f)
}

/// The table `verify` prints.
pub fn table(r: &VerifyReport) -> String {
    let mut t = format!(
        "{} at {} m/s ({}), meshes {} / {} / {} cells (radial_cells {} / {} / {}), r32 {:.3}, r21 {:.3}\n",
        r.case,
        r.velocity_m_s,
        r.model,
        r.meshes[0].cells,
        r.meshes[1].cells,
        r.meshes[2].cells,
        r.meshes[0].radial_cells,
        r.meshes[1].radial_cells,
        r.meshes[2].radial_cells,
        r.refinement_ratios[0],
        r.refinement_ratios[1]
    );
    t += &format!(
        "{:<14} {:>13} {:>13} {:>13} {:>7} {:>13} {:>9}  convergence\n",
        "quantity", "coarse", "medium", "fine", "order", "extrapolated", "GCI fine"
    );
    for (name, q) in QUANTITIES
        .iter()
        .filter_map(|(n, _)| r.quantities.get(n).map(|q| (n, q)))
    {
        t += &format!(
            "{:<14} {:>13.6e} {:>13.6e} {:>13.6e} {:>7} {:>13} {:>9}  {:?}\n",
            name,
            q.values[0],
            q.values[1],
            q.values[2],
            fmt_opt(q.observed_order, |p| format!("{p:.2}")),
            fmt_opt(q.extrapolated, |x| format!("{x:.6e}")),
            fmt_opt(q.gci_fine, |g| format!("{:.2} %", 100.0 * g)),
            q.convergence
        );
    }
    t
}

/// The `verify` subcommand.
pub fn run(
    case_path: &Path,
    velocity: Option<f64>,
    ratio: f64,
    out: &Path,
    existing: Existing,
) -> anyhow::Result<()> {
    let text = crate::commands::solve::read_case_text(case_path)?;
    crate::output::run_set::refuse_input_inside(out, "CASE", case_path)?;
    let case = Case::from_toml(&text).with_context(|| format!("in {}", case_path.display()))?;
    let v = crate::commands::solve::case_velocity(&case, velocity)?;
    mesh_family(&case, ratio)?;
    crate::estimate::announce(&case, 3)?;
    let set = RunSet::open(out, "verify", &case.name, text.as_bytes(), existing)?;
    let report = verify(&case, v, ratio)?;
    output::write_json(&set.dir().join("verify.json"), &report)?;
    set.finish()?;
    crate::say_inline!("{}", table(&report));
    Ok(())
}
