//! `portdamp frf MODEL.toml [--damping DIR/damping.csv] [--out DIR]`: receptances, force
//! transmissibility, modes and the isolation notch of a seed absorber model; with a CFD damping
//! table the absorber damper is the self-consistent amplitude-dependent equivalent.

use crate::case::CaseError;
use crate::frf_case::FrfCase;
use crate::output::frf::{self as frf_out, FrfSummary};
use crate::output::plots::{log_plot, Series};
use dynamics::{
    frf_sweep, AbsorberSystem, DampingMethod, DampingTable, FrfSweep, IterationSettings,
    PortDamper, SpringTable, SweepOptions,
};
use std::path::Path;

/// Loads a sweep's `damping.csv` as a port damper; unconverged rows are left out and reported.
pub fn load_damper(path: &Path, method: DampingMethod) -> anyhow::Result<PortDamper> {
    let text = std::fs::read_to_string(path).map_err(|e| CaseError {
        key: "--damping".to_string(),
        value: path.display().to_string(),
        allowed: format!("must be a readable damping.csv written by `portdamp sweep` ({e})"),
    })?;
    let (table, skipped) = DampingTable::from_csv_skipping_unconverged(&text)?;
    for s in &skipped {
        eprintln!(
            "warning: {}: row at {} m/s did not converge in the CFD sweep and is left out",
            path.display(),
            s.velocity_m_s
        );
    }
    Ok(PortDamper::new(table, method)?)
}

/// One FRF sweep of `system` with the optional measured spring and port damper.
pub fn sweep(
    system: &AbsorberSystem,
    case: &FrfCase,
    spring: Option<&SpringTable>,
    damper: Option<&PortDamper>,
) -> anyhow::Result<FrfSweep> {
    let f0 = case.model.frequency.force_amplitude_n;
    let options = SweepOptions {
        force_amplitude_n: f0,
        spring,
        damper,
        iteration: IterationSettings::default(),
    };
    Ok(frf_sweep(system, &case.model.grid(), &options)?)
}

/// Log-magnitude plots of every `|alpha_i1|` and of the force transmissibility, one line per run.
pub fn plot(out: &Path, runs: &[(String, &FrfSweep)]) -> anyhow::Result<()> {
    let curves = |pick: &dyn Fn(&FrfSweep) -> &[f64]| -> Vec<Series> {
        runs.iter()
            .map(|(label, s)| Series {
                unconverged: Vec::new(),
                label: label.clone(),
                points: s
                    .frequency_hz
                    .iter()
                    .copied()
                    .zip(pick(s).iter().copied())
                    .collect(),
            })
            .collect()
    };
    let n = runs.first().map_or(0, |r| r.1.receptance.len());
    let x = "frequency [Hz]";
    for i in 0..n {
        let title = format!("response of mass {} to F_1: |alpha_{}1|", i + 1, i + 1);
        let series = curves(&|s: &FrfSweep| s.receptance[i].magnitude.as_slice());
        log_plot(
            &out.join(format!("alpha{}1.svg", i + 1)),
            &title,
            x,
            "|alpha| [m/N]",
            &series,
        )?;
    }
    if n == 3 {
        // C.22 with the force on mass 1 (figures C.3 and C.4).
        for (name, j, title) in [
            ("T31", 0, "T_31 = |X_3 / X_1|"),
            ("T32", 1, "T_32 = |X_3 / X_2|"),
        ] {
            let series: Vec<Series> = runs
                .iter()
                .map(|(label, s)| Series {
                    unconverged: Vec::new(),
                    label: label.clone(),
                    points: (0..s.frequency_hz.len())
                        .map(|k| {
                            (
                                s.frequency_hz[k],
                                s.receptance[2].magnitude[k] / s.receptance[j].magnitude[k],
                            )
                        })
                        .collect(),
                })
                .collect();
            log_plot(
                &out.join(format!("{name}.svg")),
                &format!("displacement transmissibility {title}"),
                x,
                name,
                &series,
            )?;
        }
    }
    let series = curves(&|s: &FrfSweep| s.force_transmissibility.magnitude.as_slice());
    log_plot(
        &out.join("force-transmissibility.svg"),
        "force into the foundation |F_o / F_0|",
        x,
        "|F_o / F_0|",
        &series,
    )
}

/// Undamped mode shapes of `system`, one list per mode, scaled to a largest component of 1.
pub fn mode_shapes(system: &AbsorberSystem) -> anyhow::Result<Vec<Vec<f64>>> {
    let modes = dynamics::normal_modes(&system.model()?)?;
    Ok((0..modes.shapes.ncols())
        .map(|j| {
            let col: Vec<f64> = modes.shapes.column(j).iter().copied().collect();
            let big = col
                .iter()
                .fold(0.0f64, |m, v| if v.abs() > m.abs() { *v } else { m });
            col.iter().map(|v| v / big).collect()
        })
        .collect())
}

/// Prints the figures of a sweep.
pub fn print_summary(label: &str, s: &FrfSummary) {
    let fa = s
        .isolation_frequency_hz
        .map_or("none".to_string(), |f| format!("{f:.4} Hz"));
    println!(
        "{label}: natural frequencies {:?} Hz, isolation frequency {fa}",
        s.natural_frequencies_hz
            .iter()
            .map(|f| (f * 1e4).round() / 1e4)
            .collect::<Vec<_>>()
    );
    if let Some(n) = &s.notch {
        println!("  notch at {:.4} Hz: |F_o/F_0| = {:.4e}, floor set by the {:?} (spring eta k {:.3e} N/m, port w c {:.3e} N/m)", n.frequency_hz, n.force_transmissibility, n.floor, n.spring_loss_n_m, n.damper_loss_n_m);
    }
    for w in &s.warnings {
        eprintln!("warning: {label}: {w}");
    }
    for f in &s.failures {
        eprintln!("warning: {label}: damper iteration failed at {f}");
    }
}

/// The `frf` subcommand.
pub fn run(model: &Path, damping: Option<&Path>, out: &Path) -> anyhow::Result<()> {
    let case = FrfCase::read(model)?;
    let system = case.system()?;
    let damper = damping.map(|p| load_damper(p, case.method)).transpose()?;
    let main = sweep(&system, &case, case.spring.as_ref(), damper.as_ref())?;
    let summary = frf_out::write(
        out,
        &main,
        case.model.frequency.force_amplitude_n,
        mode_shapes(&system)?,
    )?;
    let element = system.system().absorber_element();
    let label = match &damper {
        Some(_) => "CFD damping table".to_string(),
        None => format!("c = {} N s/m", system.damping_n_s_m()[element]),
    };
    let mut overlays = Vec::new();
    for &c in &case.overlay_damping_n_s_m {
        let s = sweep(
            &system.clone().with_damping(element, c)?,
            &case,
            case.spring.as_ref(),
            None,
        )?;
        overlays.push((format!("c = {c} N s/m"), s));
    }
    // The model's own damper is plotted unless the overlays already show linear dampers instead.
    let mut runs: Vec<(String, &FrfSweep)> = Vec::new();
    if damper.is_some() || overlays.is_empty() {
        runs.push((label.clone(), &main));
    }
    runs.extend(overlays.iter().map(|(l, s)| (l.clone(), s)));
    plot(out, &runs)?;
    print_summary(&label, &summary);
    println!(
        "wrote {}/frf.csv, summary.json, alpha*1.svg, force-transmissibility.svg",
        out.display()
    );
    Ok(())
}
