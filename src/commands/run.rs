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
use crate::commands::sweep::{report as sweep_report, sweep, write_sweep};
use crate::frf_case::FrfCase;
use crate::output::frf::{self as frf_out, FrfSummary};
use crate::output::table::DampingJson;
use crate::output::write_atomic;
use anyhow::Context;
use dynamics::{DampingTable, FrfSweep, PortDamper};
use std::path::Path;

/// The figures of one port in the default job.
struct PortResult {
    name: String,
    ends: crate::case::EndsKind,
    table: DampingJson,
    frf: FrfSweep,
    summary: FrfSummary,
    /// From the embedded map: (quasi-steady, oscillating) FRF figures and the map's source.
    oscillating: Option<([WayResult; 2], &'static str)>,
}

/// The notch of one FRF of the oscillating-flow comparison.
struct WayResult {
    notch: Option<dynamics::sweep::Notch>,
    /// `sqrt(k / (m_B q (q - 1))) / 2 pi` with the spring and the port-fluid mass at the notch.
    isolation_frequency_hz: Option<f64>,
    /// The port-fluid mass at the notch, kg.
    port_mass_kg: Option<f64>,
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
    }
}

/// The `run` subcommand.
pub fn run(out: &Path, quiet: bool) -> anyhow::Result<()> {
    let model = FrfCase::from_toml(SCREEN_MODEL, Path::new("."))?;
    let mut ports = Vec::new();
    for (file, text) in EMBEDDED {
        let case = Case::from_toml(text).with_context(|| format!("embedded case {file}"))?;
        let dir = out.join(&case.name);
        let result = sweep(&case, quiet)?;
        if !result.failed.is_empty() {
            return Err(result.into_error().expect("failures present"));
        }
        let points = result.points;
        let table = write_sweep(&case, &points, &[], None, &dir)?;
        sweep_report(&case, &points, &table, &dir);
        let rows: Vec<_> = points
            .iter()
            .filter(|p| p.summary.converged)
            .map(|p| crate::output::table::damping_row(&p.summary))
            .collect();
        let damper = PortDamper::new(DampingTable::new(&rows)?, model.method)?;
        let system = port_system(&model, &case)?;
        let frf = frf_sweep(&system, &model, model.spring.as_ref(), Some(&damper))?;
        let summary = frf_out::write(
            &out.join(format!("frf-{}", case.name)),
            &frf,
            model.model.frequency.force_amplitude_n,
            mode_shapes(&system)?,
        )?;
        print_summary(&format!("{} port", case.name), &summary);
        let mut oscillating = None;
        if let Some((_, source, text)) = EMBEDDED_MAPS.iter().find(|m| m.0 == file) {
            let mut ways = Vec::new();
            for (which, tag) in [
                (MapDamper::QuasiSteady, "quasi-steady"),
                (MapDamper::Oscillating, "oscillating"),
            ] {
                let map = parse_map(text, source, &system, which)?;
                let f = frf_sweep(&system, &model, model.spring.as_ref(), Some(&map))?;
                let s = frf_out::write(
                    &out.join(format!("frf-{}-{tag}", case.name)),
                    &f,
                    model.model.frequency.force_amplitude_n,
                    mode_shapes(&system)?,
                )?;
                print_summary(&format!("{} port, {tag} map", case.name), &s);
                ways.push(way(&f, &s, &system, model.spring.as_ref()));
            }
            let [qs, osc]: [WayResult; 2] = ways.try_into().ok().expect("two ways");
            oscillating = Some(([qs, osc], *source));
        }
        ports.push(PortResult {
            name: case.name.clone(),
            ends: case.flow.ends,
            table,
            frf,
            summary,
            oscillating,
        });
    }
    let runs: Vec<(String, &FrfSweep)> = ports
        .iter()
        .map(|p| (format!("{} port", p.name), &p.frf))
        .collect();
    plot(out, &runs)?;
    write_atomic(&out.join("report.md"), report(&model, &ports).as_bytes())?;
    println!("wrote {}/report.md", out.display());
    Ok(())
}

/// The screen model with the lever of this port's geometry: the port fluid's inertia is that of a
/// bore of the equivalent length `L_eq = int A_d / A(z) dz` (cones hold more fluid but move it
/// slower), so `m_B = rho A_d L_eq` and `R/r = A_D / A_d`.
fn port_system(model: &FrfCase, case: &Case) -> anyhow::Result<dynamics::AbsorberSystem> {
    let length = case
        .outline
        .bore_equivalent_length()
        .ok_or_else(|| anyhow::anyhow!("{} has no port body", case.name))?;
    let port = dynamics::HydraulicPort {
        reservoir_diameter_m: case.inlet_diameter_m,
        port_diameter_m: case.port_diameter_m,
        port_length_m: length,
        density_kg_m3: case.fluid.density_kg_m3,
    };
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
    }
    r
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
