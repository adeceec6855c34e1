//! `portdamp run [--out DIR]`: the embedded default job, no files needed. It sweeps the two seed
//! ports (`cases/seed-sudden.toml`, `cases/seed-conical.toml`), feeds each damping table into the
//! 3-DOF screen-on-absorber model (`cases/screen-absorber.toml`: lever from the port geometry,
//! measured appendix G spring), and writes both ports' FRFs side by side with a `report.md`.
//! From each port's embedded oscillating-flow map (`cases/maps/`) it also solves the FRF with the
//! oscillating flow's damping and port inertia, and with the quasi-steady assumption on the
//! same model and grid, and reports the notch and isolation frequency both ways.

use crate::case::Case;
use crate::cases::{EMBEDDED, EMBEDDED_MAPS, SCREEN_MODEL};
use crate::commands::frf::{
    mode_shapes, parse_map, plot, print_summary, sweep as frf_sweep, MapDamper,
};
use crate::commands::sweep::{
    point_key, report as sweep_report, spread_points, sweep_points, write_point, write_sweep,
};
use crate::frf_case::FrfCase;
use crate::output::frf::{self as frf_out, FrfSummary};
use crate::output::run_set::{Existing, RunSet};
use crate::output::table::DampingJson;
use crate::output::write_atomic;
use crate::pipeline::Summary;
use anyhow::Context;
use dynamics::{DampingTable, FrfSweep, PortDamper};
use std::path::Path;

/// The model every seed sweep is also solved with, beside the device's (the cases' k-omega SST):
/// the log-law k-epsilon of the design card and the source study, on its own mesh.
pub const SPREAD_MODEL: &str = "k-epsilon";

/// The second model's answer beside the first's on one port.
struct SpreadResult {
    /// The second model's name (its answers are the `model_spread` of the table's rows).
    model: String,
    /// The notch of the same absorber with the second model's damping table.
    notch: Option<dynamics::sweep::Notch>,
}

/// The figures of one port in the default job.
struct PortResult {
    name: String,
    ends: crate::case::EndsKind,
    table: DampingJson,
    frf: FrfSweep,
    summary: FrfSummary,
    /// From the embedded map: (quasi-steady, oscillating) FRF figures and the map's source.
    oscillating: Option<([WayResult; 2], &'static str)>,
    /// Sweep points whose bore y+ lies outside the wall treatment's range, and all points.
    yplus_outside: (usize, usize),
    /// How the sweep points converged: (kind, count).
    convergence: Vec<(&'static str, usize)>,
    /// The notch of the same model with the port's damper left out (the spring's loss alone).
    notch_without_port_hz: Option<f64>,
    /// Largest share of the wall shear in the port force over the sweep points.
    viscous_share: f64,
    /// Velocities (m/s) whose mean flow falls below the vapour pressure, and the mean pressure, Pa.
    cavitating: (Vec<f64>, f64),
    /// The same sweep with [`SPREAD_MODEL`].
    spread: SpreadResult,
    /// Range of `dp_inlet / dp_total` over the sweep when the port's inlet has a sharp-edged
    /// contraction and the model is SST, whose loss there is low (README, validation).
    sharp_inlet_share: Option<(f64, f64)>,
    /// The loss budgets of the fastest sweep point in each direction: (velocity in m/s,
    /// dp_total in Pa, budget).
    budgets: Vec<(f64, f64, crate::loss_budget::LossBudget)>,
}

/// The notch of one FRF of the oscillating-flow comparison.
struct WayResult {
    notch: Option<dynamics::sweep::Notch>,
    /// `sqrt(k / (m_B q (q - 1))) / 2 pi` with the spring and the port-fluid mass at the notch.
    isolation_frequency_hz: Option<f64>,
    /// The port-fluid mass at the notch, kg.
    port_mass_kg: Option<f64>,
    /// The FRF's warnings and failed frequencies, as the terminal gave them.
    warnings: Vec<String>,
}

/// The notch figures of `frf` on `system`'s lever: the isolation frequency is the fixed point
/// `f = sqrt(k(f) / (m_B q (q - 1))) / 2 pi` with the port-fluid mass at the notch and the measured
/// spring (its own constant `k` without one), as the sweep's own isolation frequency is.
fn way(
    frf: &FrfSweep,
    summary: &FrfSummary,
    system: &dynamics::AbsorberSystem,
    spring: Option<&dynamics::SpringTable>,
) -> WayResult {
    let q = system.lever().ratio;
    let at = summary.notch.as_ref().map(|n| n.index);
    let port_mass_kg = at.and_then(|i| frf.port_mass_kg.get(i).copied());
    let isolation_frequency_hz = at.zip(port_mass_kg).map(|(i, m)| {
        let k = |f: f64| {
            spring.map_or(system.absorber_stiffness_n_m().re, |s| {
                s.at(f).complex_stiffness_n_m().re
            })
        };
        let fa = |f: f64| (k(f) / (m * q * (q - 1.0))).sqrt() / (2.0 * std::f64::consts::PI);
        // k(f) rises slowly with f: the iteration contracts within a few steps.
        (0..100).fold(frf.frequency_hz[i], |f, _| fa(f))
    });
    WayResult {
        notch: summary.notch,
        isolation_frequency_hz,
        port_mass_kg,
        warnings: summary
            .warnings
            .iter()
            .map(ToString::to_string)
            .chain(summary.failures.iter().map(ToString::to_string))
            .collect(),
    }
}

/// The `run` subcommand.
pub fn run(out: &Path, quiet: bool, existing: Existing) -> anyhow::Result<()> {
    let model = FrfCase::from_toml(SCREEN_MODEL, Path::new("."))?;
    let mut inputs: Vec<&str> = EMBEDDED.iter().map(|e| e.1).collect();
    inputs.push(SCREEN_MODEL);
    inputs.extend(EMBEDDED_MAPS.iter().map(|m| m.2));
    let top = RunSet::open(
        out,
        "run",
        "default job",
        inputs.concat().as_bytes(),
        existing,
    )?;
    let out = top.dir().to_path_buf();
    let mut ports = Vec::new();
    // Every sub-folder stays locked until the job's own manifest is written.
    let mut held: Vec<RunSet> = Vec::new();
    for (file, text) in EMBEDDED {
        let case = Case::from_toml(text).with_context(|| format!("embedded case {file}"))?;
        let set = RunSet::open(
            &out.join(&case.name),
            "sweep",
            &case.name,
            text.as_bytes(),
            existing,
        )?;
        let dir = set.dir().to_path_buf();
        let rho = case.fluid.density_kg_m3;
        let all: Vec<usize> = (0..case.flow.velocities.len()).collect();
        let result = sweep_points(&case, quiet, &all, &|i, solved| {
            write_point(
                &dir,
                i,
                solved,
                &point_key(text, case.flow.velocities[i]),
                rho,
            )
        })?;
        if !result.failed.is_empty() {
            return Err(result.into_error().expect("failures present"));
        }
        let points: Vec<(usize, Summary)> = result
            .indices
            .iter()
            .copied()
            .zip(result.points.iter().cloned())
            .collect();
        let spread_case = Case::with_model(text, SPREAD_MODEL, "the default job's model spread")
            .with_context(|| format!("embedded case {file}"))?;
        let spread = spread_points(&spread_case, &points, quiet)?;
        let table = write_sweep(&case, &points, &[], None, Some(&spread), &dir)?;
        set.complete()?;
        held.push(set);
        sweep_report(&case, &result.points, &table, &dir);
        let rows: Vec<_> = result
            .points
            .iter()
            .filter(|p| p.converged)
            .map(crate::output::table::damping_row)
            .collect();
        let damper = PortDamper::new(DampingTable::new(&rows)?, model.method)?;
        let system = port_system(&model, &case)?;
        let frf = frf_sweep(&system, &model, model.spring.as_ref(), Some(&damper))?;
        let summary = frf_set(
            &mut held,
            &out.join(format!("frf-{}", case.name)),
            existing,
            &frf,
            model.model.frequency.force_amplitude_n,
            mode_shapes(&system)?,
        )?;
        print_summary(&format!("{} port", case.name), &summary);
        let spread_rows: Vec<_> = spread
            .iter()
            .flatten()
            .filter(|p| p.converged)
            .map(crate::output::table::damping_row)
            .collect();
        let spread_notch = if spread_rows.len() >= 2 {
            let damper = PortDamper::new(DampingTable::new(&spread_rows)?, model.method)?;
            frf_sweep(&system, &model, model.spring.as_ref(), Some(&damper))?.notch
        } else {
            None
        };
        let spread = SpreadResult {
            model: SPREAD_MODEL.to_string(),
            notch: spread_notch,
        };
        let sharp_inlet_share = (case.flow.model.name() == "k-omega-sst"
            && sharp_contraction(&case.outline))
        .then(|| {
            result
                .points
                .iter()
                .map(|p| p.dp_inlet_pa / p.dp_total_pa)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x), hi.max(x))
                })
        });
        let undamped = frf_sweep(&system, &model, model.spring.as_ref(), None)?;
        let notch_without_port_hz = undamped.notch.map(|n| n.frequency_hz);
        let yplus_outside = (
            result
                .points
                .iter()
                .filter(|p| crate::commands::solve::yplus_advice(&case, p).is_some())
                .count(),
            result.points.len(),
        );
        let viscous_share = result
            .points
            .iter()
            .map(|p| (p.force_viscous_z_n / p.force_z_n).abs())
            .fold(0.0, f64::max);
        let cavitating = (
            result
                .points
                .iter()
                .filter(|p| p.cavitates)
                .map(|p| p.velocity_m_s)
                .collect(),
            case.pressure_level.mean_pressure_pa,
        );
        let mut convergence: Vec<(&'static str, usize)> = Vec::new();
        for p in &result.points {
            let name = p.convergence.name();
            match convergence.iter_mut().find(|c| c.0 == name) {
                Some(c) => c.1 += 1,
                None => convergence.push((name, 1)),
            }
        }
        let mut oscillating = None;
        if let Some((_, source, text)) = EMBEDDED_MAPS.iter().find(|m| m.0 == file) {
            let mut ways = Vec::new();
            for (which, tag) in [
                (MapDamper::QuasiSteady, "quasi-steady"),
                (MapDamper::Oscillating, "oscillating"),
            ] {
                let map = parse_map(text, source, &system, which)?;
                let f = frf_sweep(&system, &model, model.spring.as_ref(), Some(&map))?;
                let s = frf_set(
                    &mut held,
                    &out.join(format!("frf-{}-{tag}", case.name)),
                    existing,
                    &f,
                    model.model.frequency.force_amplitude_n,
                    mode_shapes(&system)?,
                )?;
                let w = way(&f, &s, &system, model.spring.as_ref());
                // The terminal gives the isolation frequency report.md gives: with the map's
                // port-fluid mass at the notch, not the bore-equivalent one.
                let shown = FrfSummary {
                    isolation_frequency_hz: w.isolation_frequency_hz,
                    ..s.clone()
                };
                print_summary(&format!("{} port, {tag} map", case.name), &shown);
                if let Some(m) = w.port_mass_kg {
                    crate::say!("  (isolation frequency with the map's port-fluid mass at the notch, {m:.5} kg)");
                }
                ways.push(w);
            }
            let [qs, osc]: [WayResult; 2] = ways.try_into().ok().expect("two ways");
            oscillating = Some(([qs, osc], *source));
        }
        let all_budgets: Vec<(f64, f64, &crate::loss_budget::LossBudget)> = result
            .points
            .iter()
            .filter_map(|p| Some((p.velocity_m_s, p.dp_total_pa, p.loss_budget.as_ref()?)))
            .collect();
        let budgets = crate::commands::sweep::fastest_each_way(&all_budgets)
            .into_iter()
            .map(|(v, dp, b)| (v, dp, b.clone()))
            .collect();
        ports.push(PortResult {
            name: case.name.clone(),
            ends: case.flow.ends,
            table,
            frf,
            summary,
            oscillating,
            yplus_outside,
            convergence,
            notch_without_port_hz,
            viscous_share,
            cavitating,
            spread,
            sharp_inlet_share,
            budgets,
        });
    }
    let runs: Vec<(String, &FrfSweep)> = ports
        .iter()
        .map(|p| (format!("{} port", p.name), &p.frf))
        .collect();
    plot(&out, &runs)?;
    write_atomic(&out.join("report.md"), report(&model, &ports).as_bytes())?;
    top.finish()?;
    crate::say!("wrote {}/report.md", out.display());
    Ok(())
}

/// Writes one FRF of the default job as its own set (so `frf-<port>/` reads as `frf` wrote it).
fn frf_set(
    held: &mut Vec<RunSet>,
    dir: &Path,
    existing: Existing,
    frf: &FrfSweep,
    force_amplitude_n: f64,
    modes: Vec<Vec<f64>>,
) -> anyhow::Result<FrfSummary> {
    let set = RunSet::open(
        dir,
        "frf",
        "screen-absorber",
        SCREEN_MODEL.as_bytes(),
        existing,
    )?;
    let summary = frf_out::write(set.dir(), frf, force_amplitude_n, modes)?;
    set.complete()?;
    held.push(set);
    Ok(summary)
}

/// The screen model with the lever of this port's geometry: the port fluid's inertia is that of a
/// bore of the equivalent length `L_eq = int A_d / A(z) dz` (cones hold more fluid but move it
/// slower), so `m_B = rho A_d L_eq` and `R/r = A_D / A_d`.
fn port_system(model: &FrfCase, case: &Case) -> anyhow::Result<dynamics::AbsorberSystem> {
    let port = case
        .hydraulic_port()
        .ok_or_else(|| anyhow::anyhow!("{} has no port body", case.name))?;
    let m = &model.model.model;
    let base = model.model.system()?;
    Ok(dynamics::AbsorberSystem::new(
        base.system(),
        &m.masses_kg,
        &m.stiffness_n_m,
        &m.damping_n_s_m,
        port.lever()?,
    )?)
}

fn report(model: &FrfCase, ports: &[PortResult]) -> String {
    let f0 = model.model.frequency.force_amplitude_n;
    let mut r =
        String::from("# portdamp default job: seed ports in a screen-on-absorber model\n\n");
    r.push_str(&format!(
        "3-DOF model of appendix C (`cases/screen-absorber.toml`): screen {} kg, absorber top {} kg, support {} kg; \
         absorber spring measured (appendix G, 55 Shore A: k(f)(1 + i eta(f))); lever from each port's geometry; \
         port damper from its CFD damping table (describing-function c_eq = c_lin + 8/(3 pi) c_quad V, \
         solved self-consistently at each frequency); exciter force F0 = {f0} N on the screen.\n\n",
        model.model.model.masses_kg[0], model.model.model.masses_kg[1], model.model.model.masses_kg[2]
    ));
    r.push_str("Plots: [force into the foundation](force-transmissibility.svg), [screen response](alpha11.svg), \
                [support response](alpha31.svg); per port: `frf-<port>/frf.csv`, `frf-<port>/summary.json`, \
                and the CFD sweep in `<port>/` (damping table, [sudden c(v)](sudden/damping.svg), [conical c(v)](conical/damping.svg)).\n\n");
    r.push_str("| port | c_lin [N s/m] | c_quad [N s^2/m^2] | isolation frequency [Hz] | notch at [Hz] | notch depth abs(F_o/F_0) | spring loss eta k [N/m] | port loss w c [N/m] | notch floor set by |\n|---|---|---|---|---|---|---|---|---|\n");
    for p in ports {
        let fa = p
            .summary
            .isolation_frequency_hz
            .map_or("none".to_string(), |f| format!("{f:.3}"));
        match &p.summary.notch {
            Some(n) => r.push_str(&format!(
                "| {} | {:.4e} | {:.4e} | {fa} | {:.3} | {:.4e} | {:.4e} | {:.4e} | {} |\n",
                p.name,
                p.table.c_lin_n_s_m,
                p.table.c_quad_n_s2_m2,
                n.frequency_hz,
                n.force_transmissibility,
                n.spring_loss_n_m,
                n.damper_loss_n_m,
                floor_text(n)
            )),
            None => r.push_str(&format!(
                "| {} | {:.4e} | {:.4e} | {fa} | no notch found | | | | |\n",
                p.name, p.table.c_lin_n_s_m, p.table.c_quad_n_s2_m2
            )),
        }
    }
    r.push('\n');
    r.push_str("Oscillating flow against the quasi-steady assumption, both from the embedded k-omega SST map of each port \
                (`portdamp oscillate --map`: c_eq(X, F) and the port fluid's L_eq(X, F), interpolated in amplitude and \
                frequency; quasi-steady: the steady table's energy-equivalent c_eq and the bore-equivalent length). \
                FRFs in `frf-<port>-oscillating/` and `frf-<port>-quasi-steady/`.\n\n");
    r.push_str("| port | way | notch at [Hz] | notch depth abs(F_o/F_0) | isolation frequency [Hz] | port-fluid mass m_B [kg] |\n|---|---|---|---|---|---|\n");
    for p in ports {
        let Some((ways, source)) = &p.oscillating else {
            continue;
        };
        for (w, name) in ways.iter().zip(["quasi-steady", "oscillating"]) {
            let num = |x: Option<f64>, digits: usize| {
                x.map_or("none".to_string(), |v| format!("{v:.digits$}"))
            };
            r.push_str(&format!(
                "| {} | {name} (`{source}`) | {} | {} | {} | {} |\n",
                p.name,
                num(w.notch.as_ref().map(|n| n.frequency_hz), 3),
                w.notch.as_ref().map_or("none".to_string(), |n| format!(
                    "{:.4e}",
                    n.force_transmissibility
                )),
                num(w.isolation_frequency_hz, 3),
                num(w.port_mass_kg, 5),
            ));
        }
    }
    r.push('\n');
    for p in ports {
        r.push_str(&format!(
            "- {} port: damping table of the {} ends ({}), {} model, {} cells.\n",
            p.name,
            p.table.ends,
            p.ends.description(),
            p.table.model,
            p.table.cells
        ));
    }
    for p in ports {
        for w in p.summary.warnings.iter().chain(&p.summary.failures) {
            r.push_str(&format!("- {} port: {w}\n", p.name));
        }
        if let Some((ways, _)) = &p.oscillating {
            for (w, tag) in ways.iter().zip(["quasi-steady", "oscillating"]) {
                for text in &w.warnings {
                    r.push_str(&format!("- {} port, {tag} map: {text}\n", p.name));
                }
            }
        }
    }
    r.push_str(&loss_budgets(ports));
    r.push_str(&model_spread(ports));
    r.push_str("\n## What these numbers rest on\n\n");
    for p in ports {
        let (out, all) = p.yplus_outside;
        let kinds: Vec<String> = p
            .convergence
            .iter()
            .map(|(k, n)| format!("{n} by {k}"))
            .collect();
        let rows = p.table.rows.len();
        let (lo, hi) = p
            .table
            .rows
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), r| {
                let v = r.row.velocity_m_s.abs();
                (lo.min(v), hi.max(v))
            });
        r.push_str(&format!(
            "- {} port: {all} sweep points ({}), {rows} table rows over |x'| = {lo:.3}-{hi:.3} m/s; \
             {out} of {all} points have a bore y+ outside the {} wall treatment's range (the sweep's \
             warnings name `mesh.first_cell_yplus`), so their wall shear, at most {:.2} % of F_z here, \
             is less certain than their pressure drop.\n",
            p.name,
            kinds.join(", "),
            p.table.model,
            100.0 * p.viscous_share
        ));
        let (v, mean) = &p.cavitating;
        if !v.is_empty() {
            let list: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
            r.push_str(&format!(
                "  - at |x'| = {} m/s the mean flow's lowest absolute pressure falls below the vapour \
                 pressure with the fluid's mean pressure {mean:.0} Pa (`fluid.mean_pressure`, default: \
                 an unpressurised absorber): a real absorber there cavitates unless charged higher, and \
                 these rows are single-phase answers it would not reach.\n",
                list.join(", ")
            ));
        }
    }
    r.push_str(
        "- The notch is not at the isolation frequency, and should not be: the isolation frequency \
         is where the spring's storage stiffness k(f) balances the port fluid's amplified inertia (no \
         losses); the losses (the spring's eta k and the port's omega c) fill in the anti-resonance \
         and move the minimum of abs(F_o/F_0). Measured on this model:\n",
    );
    for p in ports {
        let num = |x: Option<f64>| x.map_or("none".to_string(), |v| format!("{v:.2} Hz"));
        r.push_str(&format!(
            "  - {}: isolation frequency {}; notch with the spring's loss alone {}; with the port's damping too {}.\n",
            p.name,
            num(p.summary.isolation_frequency_hz),
            num(p.notch_without_port_hz),
            num(p.summary.notch.as_ref().map(|n| n.frequency_hz)),
        ));
    }
    r.push_str(
        "- The damper is the quasi-steady table's equivalent unless a row says oscillating; the \
         oscillating-flow table above shows how far that assumption moves the notch.\n",
    );
    for p in ports {
        if let Some((lo, hi)) = p.sharp_inlet_share {
            r.push_str(&format!(
                "- {} port: its inlet is a sharp-edged contraction, which carries {:.0}-{:.0} % of \
                 dp_total here. k-omega SST's loss of a sharp contraction is low: 23-27 % below \
                 Rennels on log-layer meshes and about 43 % on resolved walls, the same in \
                 OpenFOAM's kOmegaSST (README, validation), so this share is likely low by as much.\n",
                p.name,
                100.0 * lo,
                100.0 * hi
            ));
        }
    }
    r
}

/// The loss-budget section of the report: where each port's dp_total comes from at its fastest
/// point in each direction, beside the textbook terms of the same port.
fn loss_budgets(ports: &[PortResult]) -> String {
    let mut r = String::from(
        "\n## Where the loss comes from\n\nEach port's total-pressure drop split by region along the \
         flow (entry gap: from the end plug to the port face the flow enters; entry lip: the \
         contraction and the flow's development in the bore, less the bore's wall friction; bore: \
         that friction; exit lip: the exit cone; exit gap: from the exit face to the far plug), \
         beside the textbook term a designer would add up for the same port (docs/method.md, Loss \
         budget). A region far above its textbook term is the one to redesign.\n",
    );
    for p in ports {
        for (v, dp_total, b) in &p.budgets {
            r.push_str(&format!(
                "\n{} port at x' = {v} m/s ({} flow; dp_total {:.4e} Pa, textbook sum {:.4e} Pa, \
                 {:.2}x):\n\n",
                p.name,
                b.flow,
                dp_total.abs(),
                b.textbook_sum_pa,
                dp_total.abs() / b.textbook_sum_pa
            ));
            r.push_str(&crate::loss_budget::markdown(b, *dp_total));
            if let Some(note) = &b.textbook_note {
                r.push_str(&format!("\nNote: {note}.\n"));
            }
            if let Some(a) = crate::loss_budget::advice(b, *dp_total) {
                r.push_str(&format!("\nAt x' = {v} m/s {a}.\n"));
            }
        }
    }
    r
}

/// The model-spread section of the report: each port's c from both models at every velocity,
/// and the notch of the absorber with each model's table.
fn model_spread(ports: &[PortResult]) -> String {
    let mut r = String::from("\n## Model spread\n\n");
    let (Some(first), Some(p0)) = (ports.first().map(|p| p.table.model.clone()), ports.first())
    else {
        return String::new();
    };
    r.push_str(&format!(
        "The damping tables above are {first}'s (the device's model: it alone holds the measured FDA \
         nozzle's jet length and diffuser recovery). The same sweeps with {} (the source study's \
         model, meshed for its log-law wall functions) show how far two turbulence models lie apart \
         on these ports, an uncertainty of the model's form that no mesh or iteration study shows \
         (`model_spread` in each `<port>/damping.json`):\n\n",
        p0.spread.model
    ));
    r.push_str(&format!(
        "| port | x' [m/s] | c {first} [N s/m] | c {m} [N s/m] | {m} / {first} - 1 | {m}'s bore y+ |\n|---|---|---|---|---|---|\n",
        m = p0.spread.model
    ));
    let mut outside = 0;
    for p in ports {
        for table_row in &p.table.rows {
            let (v, c) = (table_row.row.velocity_m_s, table_row.row.damping_n_s_m);
            let row = match table_row.model_spread.as_ref().and_then(Option::as_ref) {
                Some(s) => {
                    outside += usize::from(!s.yplus_in_wall_range);
                    format!(
                        "{:.4e} | {} | {:.1}{}",
                        s.damping_n_s_m,
                        s.damping_relative_difference
                            .map_or("-".to_string(), |d| format!("{:+.1} %", 100.0 * d)),
                        s.yplus_bore_mean,
                        if s.yplus_in_wall_range {
                            ""
                        } else {
                            " (outside)"
                        }
                    )
                }
                None => "no answer | | ".to_string(),
            };
            r.push_str(&format!("| {} | {v} | {c:.4e} | {row} |\n", p.name));
        }
    }
    if outside > 0 {
        let range = solver::turbulence::model(&p0.spread.model).map_or(String::new(), |m| {
            let v: Vec<String> = m
                .wall_yplus
                .valid
                .iter()
                .map(|[a, b]| format!("{a}-{b}"))
                .collect();
            format!(" ({})", v.join(" or "))
        });
        r.push_str(&format!(
            "\n{outside} of these rows have a bore y+ outside {}'s wall range{range}: at those speeds \
             even a wall cell asked for the log layer does not reach it, so the wall functions' \
             answer there is the less certain of the two.\n",
            p0.spread.model
        ));
    }
    r.push_str(&format!(
        "\n| port | notch with the {first} table [Hz] | depth abs(F_o/F_0) | with the {} table [Hz] | depth |\n|---|---|---|---|---|\n",
        p0.spread.model
    ));
    let cell = |n: Option<&dynamics::sweep::Notch>| match n {
        Some(n) => format!("{:.3} | {:.4e}", n.frequency_hz, n.force_transmissibility),
        None => "none | ".to_string(),
    };
    for p in ports {
        r.push_str(&format!(
            "| {} | {} | {} |\n",
            p.name,
            cell(p.summary.notch.as_ref()),
            cell(p.spread.notch.as_ref())
        ));
    }
    r
}

/// Whether forward flow meets a sharp-edged contraction on its way into the port: a radial step
/// of the wall down towards the axis in the port body's upstream half (a sudden port face, or the
/// face around a cone's mouth).
fn sharp_contraction(outline: &geometry::Outline) -> bool {
    let Some([start, end]) = outline.port_z else {
        return false;
    };
    let middle = 0.5 * (start + end);
    outline
        .top
        .windows(2)
        .any(|w| w[0][0] == w[1][0] && w[1][1] < w[0][1] && w[0][0] <= middle)
}

/// Which loss sets the notch floor, and by what factor it exceeds the other.
fn floor_text(n: &dynamics::sweep::Notch) -> String {
    let (spring, port) = (n.spring_loss_n_m, n.damper_loss_n_m);
    match n.floor {
        dynamics::sweep::NotchFloor::Spring => {
            format!(
                "the spring's loss factor ({:.1}x the port's)",
                spring / port
            )
        }
        dynamics::sweep::NotchFloor::Damper => {
            format!("the port ({:.1}x the spring's)", port / spring)
        }
    }
}
