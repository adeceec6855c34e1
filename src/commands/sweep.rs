//! `portdamp sweep CASE [--out DIR]`: every velocity of `flow.velocities`, in warm-started
//! chains run in parallel ([`chains`]), into the
//! damping lookup table (`damping.csv`, `damping.json`), one VTU per point with a `sweep.pvd`
//! collection, and the plots of figures E.8-E.12.

use crate::case::{Case, CaseError};
use crate::commands::solve::{read_case_text, yplus_advice};
use crate::commands::verify;
use crate::executor::costliest_first;
use crate::output::plots::{line_plot, loglog_plot, Series};
use crate::output::run_set::{Existing, RunSet};
use crate::output::{table, vtu, write_fields, write_json};
use crate::pipeline::{self, Solved, Summary};
use anyhow::Context;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use solver::SolverError;
use std::path::Path;

/// The outcome of a sweep: the points that produced a solution (converged or not), in velocity
/// order, and the points whose solve failed (diverged) with their errors.
pub struct SweepResult {
    /// Summaries of the solved points, converged or not.
    pub points: Vec<Summary>,
    /// The index in `flow.velocities` of each of `points`.
    pub indices: Vec<usize>,
    /// (velocity in m/s, error) of every point that produced no solution.
    pub failed: Vec<(f64, anyhow::Error)>,
}

impl SweepResult {
    /// The first failure as an error (its chain keeps the exit code), when there is one.
    pub fn into_error(self) -> Option<anyhow::Error> {
        let n = self.failed.len();
        self.failed.into_iter().next().map(|(v, e)| {
            e.context(format!(
                "{n} sweep point(s) failed, the first at {v} m/s; the table holds the others"
            ))
        })
    }
}

/// Solves every velocity of the case in parallel; returns the point results in velocity order.
pub fn sweep(case: &Case, quiet: bool) -> anyhow::Result<SweepResult> {
    let all: Vec<usize> = (0..case.flow.velocities.len()).collect();
    sweep_points(case, quiet, &all, &|_, _| Ok(()))
}

/// Solves the points `indices` of `flow.velocities` in parallel chains, handing each solution to
/// `on_point` (its index and the solution) as soon as it is found, on the worker's thread;
/// returns the summaries in the order of `indices`.
pub fn sweep_points(
    case: &Case,
    quiet: bool,
    indices: &[usize],
    on_point: &(dyn Fn(usize, &Solved) -> anyhow::Result<()> + Sync),
) -> anyhow::Result<SweepResult> {
    let velocities: Vec<f64> = indices.iter().map(|&i| case.flow.velocities[i]).collect();
    check_velocities(case)?;
    // The chains are those of the whole sweep, so that a point starts from the same neighbour
    // however the sweep ran: a resumed point whose predecessor was kept solves that predecessor
    // again for its state (not rewritten), and its answer is the clean sweep's to the last digit.
    let all = &case.flow.velocities;
    let wanted = |i: usize| indices.contains(&i);
    let runs: Vec<Vec<usize>> = chains(case, all)
        .into_iter()
        .filter_map(|chain| {
            let last = chain.iter().rposition(|&i| wanted(i))?;
            Some(chain[..=last].to_vec())
        })
        .collect();
    let solves: usize = runs.iter().map(Vec::len).sum();
    // Points run in parallel with rayon; each linear solve stays on its own thread.
    solver::linear::use_single_thread();
    let bars = MultiProgress::with_draw_target(if quiet {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    });
    let overall = bars.add(ProgressBar::new(solves as u64));
    overall.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} points {elapsed}")
            .expect("template"),
    );
    overall.set_prefix(case.name.clone());
    let style = ProgressStyle::with_template("  v = {prefix:>9} m/s [{bar:30}] {pos:>5} it  {msg}")
        .expect("template");
    let solve_point = |v: f64, neighbour: Option<&Solved>| {
        let bar = bars.add(ProgressBar::new(case.solver.max_iterations as u64));
        bar.set_style(style.clone());
        bar.set_prefix(format!("{v}"));
        let observe = |r: &solver::flow::Residuals| {
            bar.set_position(r.iteration as u64);
            if r.iteration.is_multiple_of(10) {
                bar.set_message(format!("max residual {:.2e}", r.max()));
            }
        };
        let solved = pipeline::solve_from(case, v, neighbour, observe);
        bar.finish_with_message(match &solved {
            Ok(s) if s.summary.converged => format!("converged ({:?})", s.summary.convergence),
            Ok(_) => "NOT converged".to_string(),
            Err(e) => format!("failed: {e}"),
        });
        overall.inc(1);
        if !quiet && !console_is_terminal() {
            match &solved {
                Ok(s) => eprintln!(
                    "{} v = {v} m/s: {} after {} iterations, c = {:.4e} N s/m",
                    case.name,
                    if s.summary.converged {
                        "converged"
                    } else {
                        "NOT converged"
                    },
                    s.summary.iterations,
                    s.summary.damping_n_s_m
                ),
                Err(e) => eprintln!("{} v = {v} m/s failed: {e:#}", case.name),
            }
        }
        solved
    };
    // Each chain runs on one worker, every point after the first started from the one before.
    // The longest chains first, and among single points the fastest (the finest y+ mesh).
    let v_max = all
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let cost =
        |chain: &Vec<usize>| -> f64 { chain.iter().map(|&i| 1.0 + all[i].abs() / v_max).sum() };
    let chained = costliest_first(&runs, cost, |chain| {
        let mut previous: Option<Solved> = None;
        chain
            .iter()
            .filter_map(|&i| {
                let v = all[i];
                let solved = solve_point(v, previous.as_ref());
                let k = indices.iter().position(|&j| j == i);
                let summary = match (solved, k) {
                    (Ok(s), None) => {
                        previous = Some(s);
                        return None;
                    }
                    (Err(_), None) => return None,
                    (Ok(s), Some(_)) => {
                        let written = on_point(i, &s).map_err(|e| e.context(PointNotWritten));
                        let summary = s.summary.clone();
                        previous = Some(s);
                        written.map(|_| summary)
                    }
                    (Err(e), Some(_)) => Err(e),
                };
                k.map(|k| {
                    (
                        k,
                        summary.with_context(|| format!("sweep point v = {v} m/s")),
                    )
                })
            })
            .collect::<Vec<_>>()
    });
    let mut results: Vec<(usize, anyhow::Result<Summary>)> =
        chained.into_iter().flatten().collect();
    results.sort_by_key(|r| r.0);
    let results: Vec<anyhow::Result<Summary>> = results.into_iter().map(|r| r.1).collect();
    overall.finish();
    // A point that was solved but could not be written (a full disk) fails the whole sweep: its
    // table would silently lack a row the case asked for.
    if let Some(e) = results
        .iter()
        .filter_map(|r| r.as_ref().err())
        .find(|e| e.downcast_ref::<PointNotWritten>().is_some())
    {
        anyhow::bail!("{e:#}");
    }
    let mut out = SweepResult {
        points: Vec::new(),
        indices: Vec::new(),
        failed: Vec::new(),
    };
    for ((v, &i), r) in velocities.iter().zip(indices).zip(results) {
        match r {
            Ok(s) => {
                out.points.push(s);
                out.indices.push(i);
            }
            Err(e) => out.failed.push((*v, e)),
        }
    }
    Ok(out)
}

/// Chains a sweep's points run in, at most, per flow direction: each chain is solved in order
/// on one worker, its first point from the cold start and every other from the converged point
/// before it (see BENCHMARKS.md, "Sweeps"). A fixed number, not the machine's core count, so a
/// sweep's answers do not depend on where it runs.
pub const SWEEP_CHAINS: usize = 2;

/// The chains of `velocities` (positions into it) for `case`: per sign, in order of speed, cut
/// into at most [`SWEEP_CHAINS`] runs of neighbouring speeds of near-equal length; one chain per
/// point when the mesh is graded for each velocity (`mesh.first_cell_yplus`), where no point can
/// start from another's state and chains would only run the points on fewer workers.
pub fn chains(case: &Case, velocities: &[f64]) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    for forward in [true, false] {
        let mut group: Vec<usize> = (0..velocities.len())
            .filter(|&k| (velocities[k] > 0.0) == forward)
            .collect();
        group.sort_by(|&a, &b| velocities[a].abs().total_cmp(&velocities[b].abs()));
        let n = group.len();
        let one_mesh = group
            .windows(2)
            .all(|w| case.mesh_controls(velocities[w[0]]) == case.mesh_controls(velocities[w[1]]));
        let parts = if one_mesh { n.min(SWEEP_CHAINS) } else { n };
        let mut start = 0;
        for c in 0..parts {
            let end = start + (n - start) / (parts - c);
            out.push(group[start..end].to_vec());
            start = end;
        }
    }
    out
}

/// A sweep needs at least one velocity.
fn check_velocities(case: &Case) -> Result<(), CaseError> {
    if case.flow.velocities.is_empty() {
        return Err(CaseError {
            key: "flow.velocities".to_string(),
            value: "[]".to_string(),
            allowed: "a sweep needs a non-empty, increasing list of non-zero velocities in m/s"
                .to_string(),
        });
    }
    Ok(())
}

/// Marks a point whose files could not be written, as against one whose solve failed.
#[derive(Debug)]
struct PointNotWritten;

impl std::fmt::Display for PointNotWritten {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "its files could not be written; the sweep stops (no table, no manifest)"
        )
    }
}

fn console_is_terminal() -> bool {
    use std::io::IsTerminal;
    std::io::stderr().is_terminal()
}

/// The file names of point `i` of a sweep: its fields and its summary (written last, so a
/// summary on disk means the point is whole).
pub fn point_files(i: usize) -> (String, String) {
    (format!("fields-{i:02}.vtu"), format!("summary-{i:02}.json"))
}

/// Every file of point `i`: fields, walls, axial profile and (last) summary.
pub fn all_point_files(i: usize) -> [String; 4] {
    let (fields, summary) = point_files(i);
    [
        crate::output::wall_file_name(Path::new(&fields)),
        format!("profile-{i:02}.csv"),
        fields,
        summary,
    ]
}

/// `summary-NN.json`: a point's summary, the key of what it was solved from and, with
/// `sweep --verify`, the grid-convergence study of its c.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub struct PointFile {
    /// The figures of the solve.
    #[serde(flatten)]
    pub summary: Summary,
    /// SHA-256 of the program version, the case without its velocity list, and this velocity:
    /// `sweep --resume` keeps the point only when it is the same.
    pub point_sha256: String,
    /// With `--verify`: its ratio and the study (null inside when a coarser mesh gave no answer).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_verification: Option<(f64, Option<solver::verification::Verification>)>,
    /// SHA-256 of the point's other files (fields, walls, profile) as written with this summary:
    /// `--resume` keeps the point only when they are still these.
    #[serde(default)]
    pub files_sha256: std::collections::BTreeMap<String, String>,
}

/// The key of a sweep point: what its solution depends on. The case text is parsed and written
/// back without `flow.velocities` and `flow.velocity`, so comments, layout and the rest of the
/// list do not count.
pub fn point_key(case_text: &str, velocity_m_s: f64) -> String {
    let canonical = match case_text.parse::<toml::Table>() {
        Ok(mut t) => {
            if let Some(toml::Value::Table(flow)) = t.get_mut("flow") {
                flow.remove("velocities");
                flow.remove("velocity");
            }
            toml::to_string(&t).unwrap_or_else(|_| case_text.to_string())
        }
        Err(_) => case_text.to_string(),
    };
    crate::output::run_set::sha256_hex(
        format!(
            "portdamp {}\n{canonical}\nvelocity_bits {:016x}\n",
            env!("CARGO_PKG_VERSION"),
            velocity_m_s.to_bits()
        )
        .as_bytes(),
    )
}

/// Writes point `i`'s fields and then its summary into `out`.
pub fn write_point(
    out: &Path,
    i: usize,
    solved: &Solved,
    key: &str,
    density_kg_m3: f64,
) -> anyhow::Result<()> {
    let (fields, summary) = point_files(i);
    // The summary goes first and comes back last: a kill in between leaves no summary that
    // could vouch for new fields (or old fields for a new summary).
    match std::fs::remove_file(out.join(&summary)) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(anyhow::Error::new(e).context(format!("removing {summary}"))),
    }
    write_fields(&out.join(&fields), solved, density_kg_m3)?;
    crate::output::write_profile(
        &out.join(format!("profile-{i:02}.csv")),
        solved,
        density_kg_m3,
    )?;
    let mut files_sha256 = std::collections::BTreeMap::new();
    for f in all_point_files(i).iter().filter(|f| **f != summary) {
        let (sha, _) = crate::output::run_set::hash_file(&out.join(f))
            .with_context(|| format!("hashing {f}"))?;
        files_sha256.insert(f.clone(), sha);
    }
    write_json(
        &out.join(summary),
        &PointFile {
            summary: solved.summary.clone(),
            point_sha256: key.to_string(),
            damping_verification: None,
            files_sha256,
        },
    )
}

/// Writes the table, the collection of the points' fields and the plots into `out`; `failed`
/// lists the velocities (m/s) whose solve produced no solution. `points` are the summaries in
/// velocity order with their point indices (the numbers of their files).
pub fn write_sweep(
    case: &Case,
    points: &[(usize, Summary)],
    failed: &[f64],
    verified: Option<&[Option<solver::verification::Verification>]>,
    spread: Option<&[Option<Summary>]>,
    out: &Path,
) -> anyhow::Result<table::DampingJson> {
    let summaries: Vec<Summary> = points.iter().map(|p| p.1.clone()).collect();
    let mut json = table::damping_json(&summaries, case.fluid.density_kg_m3)?;
    json.failed_velocities_m_s = failed.to_vec();
    json.port = case.hydraulic_port().map(table::PortDynamics::of);
    if let Some(v) = verified {
        for (row, v) in json.rows.iter_mut().zip(v) {
            row.damping_verification = Some(v.clone());
        }
    }
    if let Some(spread) = spread {
        for ((row, first), second) in json.rows.iter_mut().zip(&summaries).zip(spread) {
            row.model_spread = Some(second.as_ref().map(|s| table::ModelSpread::of(first, s)));
        }
    }
    let entries: Vec<(f64, String)> = points
        .iter()
        .map(|(i, s)| (s.velocity_m_s, point_files(*i).0))
        .collect();
    vtu::write_pvd(&out.join("sweep.pvd"), &entries)?;
    table::write_csv(&out.join("damping.csv"), &summaries)?;
    write_json(&out.join("damping.json"), &json)?;
    let coefficients = |f: &dynamics::ForceLawFit| (f.law.linear_n_s_m, f.law.quadratic_n_s2_m2);
    let fit = match &json.force_law_by_direction {
        Some(d) => Some(FittedLaw::ByDirection {
            forward: coefficients(&d.forward),
            reverse: coefficients(&d.reverse),
        }),
        None => {
            (json.fit_rows > 0).then_some(FittedLaw::Odd((json.c_lin_n_s_m, json.c_quad_n_s2_m2)))
        }
    };
    plot_sweep(out, &case.name, &summaries, fit)?;
    Ok(json)
}

/// The force law a sweep's plots draw: `(c_lin, c_quad)` of one odd law, or of each direction.
#[derive(Debug, Clone, Copy)]
pub enum FittedLaw {
    /// One law for both directions (a table of one direction is taken as odd).
    Odd((f64, f64)),
    /// The forward law for `v > 0` and the reverse one for `v < 0`.
    ByDirection {
        /// Forward `(c_lin, c_quad)`.
        forward: (f64, f64),
        /// Reverse `(c_lin, c_quad)`.
        reverse: (f64, f64),
    },
}

/// The seed-style plots of one sweep: pressure drops, force and damping against velocity (with
/// the force-law fit drawn when there is one, each direction's on its own side of v = 0, never
/// across it), and the same on log-log axes against |x'|, each direction its own line, so the
/// low speeds are not squashed.
pub fn plot_sweep(
    out: &Path,
    name: &str,
    s: &[Summary],
    fit: Option<FittedLaw>,
) -> anyhow::Result<()> {
    let series = |label: &str, f: &dyn Fn(&Summary) -> f64| Series {
        line_only: false,
        gap_at_zero: true,
        label: label.to_string(),
        points: s.iter().map(|p| (p.velocity_m_s, f(p))).collect(),
        unconverged: s.iter().map(|p| !p.converged).collect(),
    };
    // The fit on 100 velocities over each direction's swept range.
    let fitted = |label: &str, f: &dyn Fn(f64, f64, f64) -> f64| -> Vec<Series> {
        let Some(fit) = fit else {
            return Vec::new();
        };
        // One law on both sides is one legend entry, on the first side drawn.
        let sides: Vec<(f64, (f64, f64), &str)> = match fit {
            FittedLaw::Odd(c) => vec![(1.0, c, ""), (-1.0, c, "")],
            FittedLaw::ByDirection { forward, reverse } => {
                vec![(1.0, forward, " (forward)"), (-1.0, reverse, " (reverse)")]
            }
        };
        sides
            .into_iter()
            .filter_map(|(sign, (c_lin, c_quad), side)| {
                let speeds: Vec<f64> = s
                    .iter()
                    .map(|p| p.velocity_m_s * sign)
                    .filter(|v| *v > 0.0)
                    .collect();
                let lo = speeds.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = speeds.iter().copied().fold(0.0, f64::max);
                // A side swept at one speed (or none) has no range to draw a law over.
                if speeds.is_empty() || hi <= lo {
                    return None;
                }
                let points: Vec<(f64, f64)> = (0..=100)
                    .map(|k| sign * (lo + (hi - lo) * k as f64 / 100.0))
                    .map(|v| (v, f(v, c_lin, c_quad)))
                    .collect();
                Some(Series {
                    line_only: true,
                    gap_at_zero: false,
                    label: format!("{label}{side}"),
                    unconverged: vec![false; points.len()],
                    points,
                })
            })
            .enumerate()
            .map(|(k, mut s)| {
                if k > 0 && matches!(fit, FittedLaw::Odd(_)) {
                    s.label.clear();
                }
                s
            })
            .collect()
    };
    let v = "relative velocity x' [m/s]";
    line_plot(
        &out.join("pressure-drop.svg"),
        &format!("{name}: total-pressure drop (cf. E.8-E.10)"),
        v,
        "pressure drop [Pa]",
        &[
            series("dp_inlet", &|p| p.dp_inlet_pa),
            series("dp_outlet", &|p| p.dp_outlet_pa),
            series("dp_total", &|p| p.dp_total_pa),
        ],
    )?;
    let law = |v: f64, a: f64, b: f64| a * v + b * v * v.abs();
    let mut force = vec![series("F_z", &|p| p.force_z_n)];
    force.extend(fitted("fit c_lin v + c_quad v|v|", &law));
    line_plot(
        &out.join("force.svg"),
        &format!("{name}: axial port force F_z (cf. E.11)"),
        v,
        "F_z [N]",
        &force,
    )?;
    let mut damping = vec![series("c", &|p| p.damping_n_s_m)];
    damping.extend(fitted("fit c_lin + c_quad |v|", &|v, a, b| {
        law(v, a, b) / v
    }));
    line_plot(
        &out.join("damping.svg"),
        &format!("{name}: damping c = F_z / x' (cf. E.12)"),
        v,
        "c [N s/m]",
        &damping,
    )?;
    // Log-log: |value| against |x'|, forward and reverse apart.
    let direction = |label: &str, sign: f64, f: &dyn Fn(&Summary) -> f64| Series {
        line_only: false,
        gap_at_zero: false,
        label: label.to_string(),
        points: s
            .iter()
            .filter(|p| p.velocity_m_s * sign > 0.0)
            .map(|p| (p.velocity_m_s.abs(), f(p).abs()))
            .collect(),
        unconverged: s
            .iter()
            .filter(|p| p.velocity_m_s * sign > 0.0)
            .map(|p| !p.converged)
            .collect(),
    };
    let both = |what: &str, f: &dyn Fn(&Summary) -> f64| -> Vec<Series> {
        [("forward", 1.0), ("reverse", -1.0)]
            .iter()
            .map(|(d, sign)| direction(&format!("{what} {d}"), *sign, f))
            .filter(|s| !s.points.is_empty())
            .collect()
    };
    let speed = "|x'| [m/s]";
    loglog_plot(
        &out.join("pressure-drop-loglog.svg"),
        &format!("{name}: |dp_total| against |x'|"),
        speed,
        "|dp_total| [Pa]",
        &both("dp_total", &|p| p.dp_total_pa),
    )?;
    loglog_plot(
        &out.join("damping-loglog.svg"),
        &format!("{name}: c against |x'|"),
        speed,
        "c [N s/m]",
        &both("c", &|p| p.damping_n_s_m),
    )
}

/// The grid-convergence study of c at every answered point of a sweep (`sweep --verify`): the
/// three meshes of `verify`, the point's own the finest, are solved here to the study's
/// iteration tolerance, all points and meshes in parallel. `None` where a mesh gave no answer
/// (warned).
pub fn verify_points(
    case: &Case,
    points: &[Summary],
    ratio: f64,
) -> anyhow::Result<Vec<Option<solver::verification::Verification>>> {
    let family = verify::mesh_family(case, ratio).map_err(named_verify)?;
    let jobs: Vec<(usize, usize)> = (0..points.len())
        .filter(|&i| points[i].converged)
        .flat_map(|i| [(i, 0), (i, 1), (i, 2)])
        .collect();
    // The finest meshes (the family's last) of the fastest points first.
    let cost =
        |&(i, level): &(usize, usize)| points[i].velocity_m_s.abs() * ratio.powi(2 * level as i32);
    let solved: Vec<anyhow::Result<Summary>> = costliest_first(&jobs, cost, |&(i, level)| {
        let v = points[i].velocity_m_s;
        verify::solve_all(std::slice::from_ref(&family[level]), v).map(|mut s| s.remove(0))
    });
    let mut meshes: Vec<[Option<Summary>; 3]> = vec![[None, None, None]; points.len()];
    for (&(i, level), r) in jobs.iter().zip(solved) {
        match r {
            Ok(s) => meshes[i][level] = Some(s),
            Err(e) => eprintln!(
                "warning: v = {} m/s: not verified: {e:#}",
                points[i].velocity_m_s
            ),
        }
    }
    points
        .iter()
        .zip(meshes)
        .map(|(p, m)| match m {
            [Some(a), Some(b), Some(c)] => {
                let v = p.velocity_m_s;
                let r = verify::report(&family, &[a, b, c], v, ratio).map_err(|e| match e
                    .downcast::<CaseError>()
                {
                    Ok(e) => named_verify(e).into(),
                    Err(e) => e,
                })?;
                Ok(r.quantities.get("damping_n_s_m").cloned())
            }
            _ => Ok(None),
        })
        .collect()
}

/// The answer of the `spread` case (the same case with another model) at each of `points` (their
/// indices into `flow.velocities`, velocity order): `None` where its solve gave none (warned).
/// Solved as a sweep of its own, its chains in parallel; nothing of it is written but the rows.
pub fn spread_points(
    spread: &Case,
    points: &[(usize, Summary)],
    quiet: bool,
) -> anyhow::Result<Vec<Option<Summary>>> {
    let indices: Vec<usize> = points.iter().map(|p| p.0).collect();
    let result = sweep_points(spread, quiet, &indices, &|_, _| Ok(()))?;
    for (v, e) in &result.failed {
        eprintln!(
            "warning: v = {v} m/s: the {} spread produced no answer: {e:#}",
            spread.flow.model.name()
        );
    }
    Ok(indices
        .iter()
        .map(|i| {
            result
                .indices
                .iter()
                .position(|j| j == i)
                .map(|k| result.points[k].clone())
        })
        .collect())
}

/// How `sweep` treats its output folder.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// Verify every point's c on two coarser meshes of this ratio (`--verify`).
    pub verify: Option<f64>,
    /// An earlier run in `--out`: refuse, replace (`--force`) or resume (`--resume`).
    pub existing: Existing,
    /// No progress bars.
    pub quiet: bool,
    /// Solve every point with this second RANS model too (`--spread MODEL`) and put its answer
    /// beside the case model's in `damping.json` (`model_spread`).
    pub spread: Option<String>,
}

/// The points of an earlier sweep in `set`'s folder that `sweep --resume` keeps: those whose
/// summary and fields are both there and whose key is this case's at the same velocity.
fn resumable(set: &RunSet, keys: &[String]) -> Vec<Option<PointFile>> {
    keys.iter()
        .enumerate()
        .map(|(i, key)| {
            let previous = set.previous();
            if all_point_files(i)
                .iter()
                .any(|f| !previous.contains(f) || !set.dir().join(f).is_file())
            {
                return None;
            }
            let summary = point_files(i).1;
            let text = std::fs::read_to_string(set.dir().join(&summary)).ok()?;
            let point: PointFile = serde_json::from_str(&text).ok()?;
            // The files must be the ones written with this summary, byte for byte.
            let whole = point.files_sha256.len() == 3
                && point
                    .files_sha256
                    .iter()
                    .all(|(f, sha)| set.still_whole(f, sha));
            (whole && point.point_sha256 == *key).then_some(point)
        })
        .collect()
}

/// A warning when one odd law misfits a table whose two directions differ: their c at one |v|
/// more than [`dynamics::damping::ASYMMETRY_TOLERANCE`] apart, or the odd fit's r^2 below
/// [`dynamics::damping::SYMMETRIC_R_SQUARED_MIN`].
pub fn asymmetry_warning(json: &table::DampingJson) -> Option<String> {
    use dynamics::damping::{ASYMMETRY_TOLERANCE, SYMMETRIC_R_SQUARED_MIN};
    // Only a table of both directions forces one law on two.
    let way = |forward: bool| {
        json.rows
            .iter()
            .any(|r| (r.row.velocity_m_s > 0.0) == forward)
    };
    if !(way(true) && way(false)) || json.fit_rows == 0 {
        return None;
    }
    let a = json.direction_asymmetry;
    let apart = a.is_some_and(|a| a.relative_difference > ASYMMETRY_TOLERANCE);
    if !apart && json.r_squared >= SYMMETRIC_R_SQUARED_MIN {
        return None;
    }
    let at = a.map_or(String::new(), |a| {
        format!(
            "c at |x'| = {} m/s is {:.4e} N s/m forward and {:.4e} in reverse ({:.0} % apart); ",
            a.speed_m_s,
            a.forward_n_s_m,
            a.reverse_n_s_m,
            100.0 * a.relative_difference
        )
    });
    let remedy = if json.force_law_by_direction.is_some() {
        "frf's describing function uses each direction's own law (above, and \
         force_law_by_direction in damping.json)"
    } else {
        "a direction swept at fewer than two speeds gets no law of its own, so frf uses this odd \
         law: sweep at least two speeds in each direction"
    };
    Some(format!(
        "the two flow directions differ: {at}the one odd law c_lin v + c_quad v|v| fits both with \
         r^2 = {:.4}; {remedy}",
        json.r_squared
    ))
}

/// `verify`'s ratio errors as `sweep` names the ratio: `--verify`, not `--ratio`.
fn named_verify(e: CaseError) -> CaseError {
    if e.key == "--ratio" {
        CaseError {
            key: "--verify".to_string(),
            ..e
        }
    } else {
        e
    }
}

/// The `sweep` subcommand; with `verify = Some(ratio)` every point's c is verified on two
/// coarser meshes (`verify`'s family) and its GCI goes into `damping.json`.
pub fn run(case_path: &Path, out: &Path, options: SweepOptions) -> anyhow::Result<()> {
    let text = read_case_text(case_path)?;
    crate::output::run_set::refuse_input_inside(out, "CASE", case_path)?;
    let case = Case::from_toml(&text).with_context(|| format!("in {}", case_path.display()))?;
    if let Some(ratio) = options.verify {
        verify::mesh_family(&case, ratio).map_err(named_verify)?;
    }
    let spread_case = match &options.spread {
        Some(model) => Some(Case::with_model(&text, model, "--spread")?),
        None => None,
    };
    check_velocities(&case)?;
    crate::estimate::announce(&case, case.flow.velocities.len())?;
    if let Some(spread) = &spread_case {
        crate::estimate::announce(spread, spread.flow.velocities.len())?;
    }
    let set = RunSet::open(out, "sweep", &case.name, text.as_bytes(), options.existing)?;
    let out = set.dir().to_path_buf();
    let keys: Vec<String> = case
        .flow
        .velocities
        .iter()
        .map(|&v| point_key(&text, v))
        .collect();
    let mut kept = if options.existing == Existing::Resume {
        resumable(&set, &keys)
    } else {
        vec![None; keys.len()]
    };
    let todo: Vec<usize> = (0..keys.len()).filter(|&i| kept[i].is_none()).collect();
    for (i, p) in kept.iter().enumerate() {
        if p.is_some() {
            for f in all_point_files(i) {
                set.adopt(&f);
            }
        }
    }
    if options.existing == Existing::Resume {
        RunSet::say_resumed(keys.len() - todo.len(), keys.len());
    }
    let rho = case.fluid.density_kg_m3;
    let result = sweep_points(&case, options.quiet, &todo, &|i, solved| {
        write_point(&out, i, solved, &keys[i], rho)
    })?;
    let failed: Vec<f64> = result.failed.iter().map(|f| f.0).collect();
    for (v, e) in &result.failed {
        eprintln!("error: sweep point v = {v} m/s produced no solution and is not in damping.csv (listed in damping.json): {e:#}");
    }
    for &i in &result.indices {
        // The point as written, with the hashes of its files.
        let text = std::fs::read_to_string(out.join(point_files(i).1))?;
        kept[i] = Some(serde_json::from_str(&text)?);
    }
    let points: Vec<(usize, Summary)> = kept
        .iter()
        .enumerate()
        .filter_map(|(i, p)| p.as_ref().map(|p| (i, p.summary.clone())))
        .collect();
    if points.is_empty() {
        return Err(result
            .into_error()
            .unwrap_or_else(|| anyhow::anyhow!("no sweep point produced a solution")));
    }
    let verified = match options.verify {
        Some(ratio) => {
            // Points verified with this ratio in an earlier run keep their study.
            let need: Vec<usize> = points
                .iter()
                .map(|p| p.0)
                .filter(|&i| {
                    kept[i]
                        .as_ref()
                        .and_then(|p| p.damping_verification.as_ref())
                        .is_none_or(|(r, _)| *r != ratio)
                })
                .collect();
            let summaries: Vec<Summary> = need
                .iter()
                .map(|&i| kept[i].as_ref().expect("kept").summary.clone())
                .collect();
            let studies = verify_points(&case, &summaries, ratio)?;
            for (&i, study) in need.iter().zip(studies) {
                let p = kept[i].as_mut().expect("kept");
                p.damping_verification = Some((ratio, study));
                write_json(&out.join(point_files(i).1), p)?;
            }
            Some(
                points
                    .iter()
                    .map(|(i, _)| {
                        kept[*i]
                            .as_ref()
                            .and_then(|p| p.damping_verification.clone())
                            .and_then(|(_, v)| v)
                    })
                    .collect::<Vec<_>>(),
            )
        }
        None => None,
    };
    // The spread's points are not stored as files, so a resumed sweep solves them all again.
    let spread = match &spread_case {
        Some(spread) => Some(spread_points(spread, &points, options.quiet)?),
        None => None,
    };
    let json = write_sweep(
        &case,
        &points,
        &failed,
        verified.as_deref(),
        spread.as_deref(),
        &out,
    )?;
    let summaries: Vec<Summary> = points.iter().map(|p| p.1.clone()).collect();
    set.finish()?;
    report(&case, &summaries, &json, &out);
    let all_unconverged = summaries.iter().all(|p| !p.converged);
    match result.into_error() {
        Some(e) => Err(e),
        // No answer at any velocity: the table is written, marked, and the sweep failed.
        None if all_unconverged => Err(SolverError::NotConverged {
            iterations: result_iterations(&json),
        }
        .into()),
        None => Ok(()),
    }
}

/// The most iterations any point of the sweep ran.
/// The budgets of the fastest point in each direction, forward first.
pub fn fastest_each_way<'a>(
    budgets: &[(f64, f64, &'a crate::loss_budget::LossBudget)],
) -> Vec<(f64, f64, &'a crate::loss_budget::LossBudget)> {
    let fastest = |forward: bool| {
        budgets
            .iter()
            .filter(|(v, _, _)| (*v > 0.0) == forward)
            .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
            .copied()
    };
    [fastest(true), fastest(false)]
        .into_iter()
        .flatten()
        .collect()
}

fn result_iterations(json: &table::DampingJson) -> usize {
    json.rows.iter().map(|r| r.iterations).max().unwrap_or(0)
}

/// Prints the table and flags unconverged points and a bore y+ outside the model's valid range.
pub fn report(case: &Case, points: &[Summary], json: &table::DampingJson, out: &Path) {
    // With a mesh per velocity (mesh.first_cell_yplus) the points ran on different meshes.
    let (fewest, most) = points.iter().fold((usize::MAX, 0), |(lo, hi), p| {
        (lo.min(p.cells), hi.max(p.cells))
    });
    let cells = if points.is_empty() || fewest == most {
        format!("{} cells", json.cells)
    } else {
        format!("{fewest}-{most} cells (a mesh per velocity)")
    };
    crate::say!(
        "{}: {}, {} ends ({}), {cells}",
        json.name,
        json.model,
        json.ends,
        case.flow.ends.description(),
    );
    crate::say!(
        "{:>12} {:>12} {:>12} {:>12} {:>11} {:>12} {:>9}",
        "v [m/s]",
        "dp_in [Pa]",
        "dp_out [Pa]",
        "dp_tot [Pa]",
        "F_z [N]",
        "c [N s/m]",
        "converged"
    );
    for (s, row) in points.iter().zip(&json.rows) {
        let gci = match &row.damping_verification {
            None => String::new(),
            Some(None) => "  c not verified".to_string(),
            Some(Some(v)) => match v.gci_fine {
                Some(g) => format!("  GCI(c) {:.2} % ({:?})", 100.0 * g, v.convergence),
                None => format!("  GCI(c) - ({:?})", v.convergence),
            },
        };
        crate::say!(
            "{:>12.5} {:>12.4e} {:>12.4e} {:>12.4e} {:>11.4e} {:>12.4e} {:>9}{gci}",
            s.velocity_m_s,
            s.dp_inlet_pa,
            s.dp_outlet_pa,
            s.dp_total_pa,
            s.force_z_n,
            s.damping_n_s_m,
            s.converged
        );
    }
    if let Some(model) = json
        .rows
        .iter()
        .find_map(|r| r.model_spread.as_ref()?.as_ref().map(|s| s.model.clone()))
    {
        crate::say!(
            "model spread: the same velocities with {model} (meshed for its own wall treatment)"
        );
        crate::say!(
            "{:>12} {:>12} {:>12} {:>9} {:>9} {:>9}",
            "v [m/s]",
            "c [N s/m]",
            "dp_tot [Pa]",
            "c diff",
            "bore y+",
            "converged"
        );
        for row in &json.rows {
            match row.model_spread.as_ref().and_then(Option::as_ref) {
                Some(s) => crate::say!(
                    "{:>12.5} {:>12.4e} {:>12.4e} {:>9} {:>9.1} {:>9}{}",
                    row.row.velocity_m_s,
                    s.damping_n_s_m,
                    s.dp_total_pa,
                    s.damping_relative_difference
                        .map_or("-".to_string(), |d| format!("{:+.1}%", 100.0 * d)),
                    s.yplus_bore_mean,
                    s.converged,
                    if s.yplus_in_wall_range {
                        ""
                    } else {
                        "  y+ outside its wall range"
                    }
                ),
                None => crate::say!("{:>12.5} no answer", row.row.velocity_m_s),
            }
        }
    }
    let budgets: Vec<(f64, f64, &crate::loss_budget::LossBudget)> = points
        .iter()
        .filter_map(|p| Some((p.velocity_m_s, p.dp_total_pa, p.loss_budget.as_ref()?)))
        .collect();
    for line in crate::loss_budget::sweep_lines(&budgets) {
        crate::say!("{line}");
    }
    for (v, dp_total, b) in fastest_each_way(&budgets) {
        if let Some(a) = crate::loss_budget::advice(b, dp_total) {
            crate::say!("  at v = {v} m/s {a}");
        }
    }
    if json.fit_rows == 0 {
        crate::say!("force law F = c_lin v + c_quad v|v|: not fitted (it needs converged rows at two distinct speeds)");
    } else {
        crate::say!(
            "force law F = c_lin v + c_quad v|v|: c_lin = {:.4e} N s/m, c_quad = {:.4e} N s^2/m^2, r^2 = {:.5} ({} rows)",
            json.c_lin_n_s_m, json.c_quad_n_s2_m2, json.r_squared, json.fit_rows
        );
    }
    if let Some(d) = &json.force_law_by_direction {
        for (way, f) in [("forward", &d.forward), ("reverse", &d.reverse)] {
            crate::say!(
                "  {way}: c_lin = {:.4e} N s/m, c_quad = {:.4e} N s^2/m^2, r^2 = {:.5} ({} rows)",
                f.law.linear_n_s_m,
                f.law.quadratic_n_s2_m2,
                f.r_squared,
                f.rows
            );
        }
    }
    if let Some(w) = asymmetry_warning(json) {
        eprintln!("warning: {w}");
    }
    if let Some(p) = &json.port {
        crate::say!(
            "port for the absorber dynamics: D = {} m, d = {} m, equivalent length int A_d/A dz = {:.6} m, \
             area ratio (D/d)^2 = {:.4}, port fluid mass rho A_d L_eq = {:.5} kg (in damping.json)",
            p.hydraulic.reservoir_diameter_m,
            p.hydraulic.port_diameter_m,
            p.hydraulic.port_length_m,
            p.area_ratio,
            p.port_fluid_mass_kg
        );
    }
    if !json.unconverged_velocities_m_s.is_empty() {
        eprintln!(
            "warning: {} point(s) did not converge and are marked converged = false in the table: {:?} m/s",
            json.unconverged_velocities_m_s.len(),
            json.unconverged_velocities_m_s
        );
    }
    for p in points {
        if let Some(advice) = crate::commands::solve::cavitation_advice(case, p) {
            eprintln!("warning: v = {} m/s: {advice}", p.velocity_m_s);
        }
        if let Some(advice) = crate::commands::solve::regime_advice(case, p) {
            eprintln!("warning: v = {} m/s: {advice}", p.velocity_m_s);
        }
        if let Some(advice) = yplus_advice(case, p) {
            eprintln!("warning: v = {} m/s: {advice}", p.velocity_m_s);
        }
    }
    crate::say!(
        "wrote {}/damping.csv, damping.json, sweep.pvd, *.svg",
        out.display()
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_run_neighbouring_speeds_per_direction_and_split_graded_meshes() {
        let mut case = Case::from_toml(crate::cases::EMBEDDED[0].1).unwrap();
        // One mesh for every velocity (the graded mesh of mesh.wall_grading).
        case.first_cell_yplus = None;
        let v = [0.01, 0.02, 0.05, -0.01, -0.03, 0.1, 0.2];
        // Forward by speed, cut in two near-equal runs; each reverse point its own chain.
        assert_eq!(
            chains(&case, &v),
            vec![vec![0, 1], vec![2, 5, 6], vec![3], vec![4]]
        );
        // A mesh graded for each velocity: no point can start from another's state.
        case.first_cell_yplus = Some(1.0);
        assert_eq!(chains(&case, &v).len(), v.len());
    }
}
