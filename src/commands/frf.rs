//! `portdamp frf MODEL.toml [--damping DIR/damping.csv] [--out DIR]`: receptances, force
//! transmissibility, modes and the isolation notch of a seed absorber model; with a CFD damping
//! table the absorber damper is the self-consistent amplitude-dependent equivalent.

use crate::case::CaseError;
use crate::frf_case::FrfCase;
use crate::output::frf::{self as frf_out, FrfSummary};
use crate::output::plots::{log_plot_marked, Marks, Series};
use crate::output::run_set::{self, Existing, RunSet};
use dynamics::{
    frf_sweep, AbsorberSystem, AmplitudeDamper, DampingMethod, DampingTable, FrfSweep,
    HydraulicPort, IterationSettings, OscillationMap, OscillationPoint, PortDamper, SpringTable,
    SweepOptions,
};
use std::path::Path;

/// What `frf` reads besides the model file.
#[derive(Debug, Clone, Copy, Default)]
pub struct Inputs<'a> {
    /// A sweep's `damping.csv` (`--damping`).
    pub damping: Option<&'a Path>,
    /// An oscillating-flow `map.json` (`--oscillation`).
    pub oscillation: Option<&'a Path>,
    /// Leave out unconverged rows of the table instead of refusing it.
    pub skip_unconverged: bool,
    /// Which port wins when the CFD input records one and the model file states another
    /// (`--port-from`); without it such a mismatch is refused.
    pub port_from: Option<PortFrom>,
}

/// The port an FRF rests on when the CFD input and the model file disagree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PortFrom {
    /// The port recorded beside the damping table (`damping.json`) or in the map.
    Table,
    /// The model file's `[hydraulic]` or `[model.absorber]`.
    Model,
}

/// Relative difference in port fluid mass or area ratio beyond which two ports differ: model
/// files round these figures to four or five significant digits (the screen model's 0.07793 kg).
const PORT_MATCH_REL: f64 = 1e-3;

/// Chooses the port of the FRF: refuses a model file whose lever differs from the port the CFD
/// input recorded (`source`) unless `port_from` says which wins, and says which port it took.
fn settle_port(
    case: &mut FrfCase,
    recorded: Option<&(HydraulicPort, String)>,
    port_from: Option<PortFrom>,
    key: &str,
) -> anyhow::Result<()> {
    let Some((table_port, source)) = recorded else {
        return Ok(());
    };
    let table_lever = table_port.lever()?;
    if case.port_from_inputs {
        return Ok(());
    }
    let model_lever = *case.system()?.lever();
    let differs = |a: f64, b: f64| (a / b - 1.0).abs() > PORT_MATCH_REL;
    let mismatch = differs(model_lever.mass_kg, table_lever.mass_kg)
        || differs(model_lever.ratio, table_lever.ratio);
    let describe = |m: f64, q: f64| format!("m_B = {m:.5} kg, R/r = {q:.4}");
    let model_says = describe(model_lever.mass_kg, model_lever.ratio);
    let table_says = describe(table_lever.mass_kg, table_lever.ratio);
    match (mismatch, port_from) {
        (true, None) => Err(CaseError {
            key: key.to_string(),
            value: source.clone(),
            allowed: format!(
                "records a port ({table_says}: D = {} m, d = {} m, L_eq = {:.6} m) that differs from \
                 the model file's ({model_says}); give --port-from table or --port-from model to \
                 say which port the FRF rests on",
                table_port.reservoir_diameter_m,
                table_port.port_diameter_m,
                table_port.port_length_m
            ),
        }
        .into()),
        (_, Some(PortFrom::Table)) => {
            case.hydraulic = Some(*table_port);
            crate::say!("the FRF rests on the port of {source} ({table_says})");
            Ok(())
        }
        (true, Some(PortFrom::Model)) => {
            crate::say!(
                "the FRF rests on the model file's port ({model_says}), not on {source}'s ({table_says})"
            );
            Ok(())
        }
        (false, _) => {
            crate::say!("the FRF rests on the model file's port ({model_says}), the one {source} records");
            Ok(())
        }
    }
}

/// Loads a sweep's `damping.csv` as a port damper. A table with unconverged rows is refused,
/// unless `skip_unconverged`, when they are left out with a warning each.
pub fn load_damper(
    path: &Path,
    method: DampingMethod,
    skip_unconverged: bool,
) -> anyhow::Result<PortDamper> {
    let text = std::fs::read_to_string(path).map_err(|e| CaseError {
        key: "--damping".to_string(),
        value: path.display().to_string(),
        allowed: format!("must be a readable damping.csv written by `portdamp sweep` ({e})"),
    })?;
    let in_file = |e: dynamics::DampingTableError| {
        anyhow::Error::new(e).context(format!("--damping {}", path.display()))
    };
    let (table, skipped) = DampingTable::from_csv_skipping_unconverged(&text).map_err(in_file)?;
    if !skipped.is_empty() && !skip_unconverged {
        let v: Vec<String> = skipped
            .iter()
            .map(|s| format!("{}", s.velocity_m_s))
            .collect();
        return Err(CaseError {
            key: "--damping".to_string(),
            value: path.display().to_string(),
            allowed: format!(
                "holds {} row(s) whose CFD solve did not converge (at {} m/s); re-run those points, \
                 or give --skip-unconverged to leave them out",
                skipped.len(),
                v.join(", ")
            ),
        }
        .into());
    }
    for s in &skipped {
        eprintln!(
            "warning: {}: row at {} m/s did not converge in the CFD sweep and is left out",
            path.display(),
            s.velocity_m_s
        );
    }
    Ok(PortDamper::new(table, method)?)
}

/// The port recorded beside a sweep's table (`damping.json`) or in a map (`map.json`), for a
/// model file with neither `[hydraulic]` nor `[model.absorber]`.
fn recorded_port(inputs: &Inputs) -> anyhow::Result<Option<(dynamics::HydraulicPort, String)>> {
    #[derive(serde::Deserialize)]
    struct WithPort {
        port: Option<serde_json::Value>,
    }
    let (key, source) = match (inputs.damping, inputs.oscillation) {
        (Some(csv), _) => (
            "--damping",
            csv.parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."))
                .join("damping.json"),
        ),
        (None, Some(map)) => ("--oscillation", map.to_path_buf()),
        (None, None) => return Ok(None),
    };
    let Ok(text) = std::fs::read_to_string(&source) else {
        return Ok(None);
    };
    let parsed: WithPort = serde_json::from_str(&text).map_err(|e| CaseError {
        key: key.to_string(),
        value: source.display().to_string(),
        allowed: format!("must be a JSON file written by portdamp ({e})"),
    })?;
    let Some(port) = parsed.port.filter(|p| !p.is_null()) else {
        return Ok(None);
    };
    // damping.json nests the port under "hydraulic"; map.json holds it bare.
    let port = port.get("hydraulic").cloned().unwrap_or(port);
    let port: dynamics::HydraulicPort = serde_json::from_value(port).map_err(|e| CaseError {
        key: key.to_string(),
        value: source.display().to_string(),
        allowed: format!("its port record must be D, d, L_eq and rho ({e})"),
    })?;
    Ok(Some((port, source.display().to_string())))
}

/// The part of `map.json` (written by `portdamp oscillate --map`) the FRF reads.
#[derive(serde::Deserialize)]
struct MapFile {
    case: String,
    port: HydraulicPort,
    points: Vec<MapPoint>,
}

#[derive(serde::Deserialize)]
struct MapPoint {
    #[serde(flatten)]
    point: OscillationPoint,
    cycles_repeat: bool,
    quasi_steady_c_eq_n_s_m: Option<f64>,
}

/// Which damper a map gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapDamper {
    /// The oscillating flow's `c_eq(X, F)` and `L_eq(X, F)`.
    Oscillating,
    /// The quasi-steady assumption on the same grid: the steady table's energy-equivalent
    /// `c_eq` and the bore-equivalent length (the port fluid's inertia without end effects).
    QuasiSteady,
}

/// Loads an oscillating-flow `map.json` as the port's damper and tuning mass, checking that its
/// port is the one of `system`'s lever (the area ratio `q` within 1e-6).
pub fn load_map(path: &Path, system: &AbsorberSystem) -> anyhow::Result<OscillationMap> {
    let text = std::fs::read_to_string(path).map_err(|e| CaseError {
        key: "--oscillation".to_string(),
        value: path.display().to_string(),
        allowed: format!("must be a readable map.json written by `portdamp oscillate --map` ({e})"),
    })?;
    parse_map(
        &text,
        &path.display().to_string(),
        system,
        MapDamper::Oscillating,
    )
}

/// The map of `text` (named `source` in messages) as `which` damper of `system`'s port.
pub fn parse_map(
    text: &str,
    source: &str,
    system: &AbsorberSystem,
    which: MapDamper,
) -> anyhow::Result<OscillationMap> {
    let bad = |allowed: String| CaseError {
        key: "--oscillation".to_string(),
        value: source.to_string(),
        allowed,
    };
    let file: MapFile = serde_json::from_str(text).map_err(|e| {
        bad(format!(
            "must be a map.json written by `portdamp oscillate --map` ({e})"
        ))
    })?;
    let q = file.port.area_ratio();
    let ratio = system.lever().ratio;
    if (q / ratio - 1.0).abs() > 1e-6 {
        return Err(bad(format!(
            "must be of the model's port: its area ratio (D/d)^2 = {q:.6} differs from the lever's R/r = {ratio:.6}"
        ))
        .into());
    }
    for p in file.points.iter().filter(|p| !p.cycles_repeat) {
        eprintln!(
            "warning: {source}: the map point of {} at {} Hz, {} m did not repeat its cycles",
            file.case, p.point.frequency_hz, p.point.amplitude_m
        );
    }
    let points: Vec<OscillationPoint> = match which {
        MapDamper::Oscillating => file.points.iter().map(|p| p.point).collect(),
        MapDamper::QuasiSteady => file
            .points
            .iter()
            .map(|p| {
                Ok(OscillationPoint {
                    c_eq_n_s_m: p.quasi_steady_c_eq_n_s_m.ok_or_else(|| {
                        bad("must hold quasi_steady_c_eq_n_s_m at every point (run oscillate --map without --no-quasi-steady)".to_string())
                    })?,
                    equivalent_length_m: file.port.port_length_m,
                    ..p.point
                })
            })
            .collect::<Result<_, CaseError>>()?,
    };
    Ok(OscillationMap::new(&points, file.port)?)
}

/// One FRF sweep of `system` with the optional measured spring and port damper.
pub fn sweep(
    system: &AbsorberSystem,
    case: &FrfCase,
    spring: Option<&SpringTable>,
    damper: Option<&dyn AmplitudeDamper>,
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
                line_only: false,
                gap_at_zero: false,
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
    // Where the measured spring's end values stand in, shaded on every plot.
    let mut bands = Marks::default();
    if let Some((lo, hi)) = runs.iter().find_map(|r| r.1.spring_table_range_hz) {
        let label = format!("spring extrapolated (table {lo}-{hi} Hz)");
        bands.bands = vec![([f64::MIN, lo], label.clone()), ([hi, f64::MAX], label)];
    }
    for i in 0..n {
        let title = format!("response of mass {} to F_1: |alpha_{}1|", i + 1, i + 1);
        let series = curves(&|s: &FrfSweep| s.receptance[i].magnitude.as_slice());
        log_plot_marked(
            &out.join(format!("alpha{}1.svg", i + 1)),
            &title,
            x,
            "|alpha| [m/N]",
            &series,
            &bands,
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
                    line_only: false,
                    gap_at_zero: false,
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
            log_plot_marked(
                &out.join(format!("{name}.svg")),
                &format!("displacement transmissibility {title}"),
                x,
                name,
                &series,
                &bands,
            )?;
        }
    }
    let series = curves(&|s: &FrfSweep| s.force_transmissibility.magnitude.as_slice());
    // Each run's isolation frequency as a line and its notch ringed.
    let mut marks = bands;
    for (label, s) in runs {
        if let Some(fa) = s.isolation_frequency_hz {
            marks.lines.push((fa, format!("f_a {fa:.2} Hz ({label})")));
        }
        if let Some(n) = &s.notch {
            marks.points.push((
                (n.frequency_hz, n.force_transmissibility),
                format!("notch {:.2} Hz ({label})", n.frequency_hz),
            ));
        }
    }
    log_plot_marked(
        &out.join("force-transmissibility.svg"),
        "force into the foundation |F_o / F_0|",
        x,
        "|F_o / F_0|",
        &series,
        &marks,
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
    crate::say!(
        "{label}: natural frequencies {:?} Hz, isolation frequency {fa}",
        s.natural_frequencies_hz
            .iter()
            .map(|f| (f * 1e4).round() / 1e4)
            .collect::<Vec<_>>()
    );
    if let Some(n) = &s.notch {
        crate::say!("  notch at {:.4} Hz: |F_o/F_0| = {:.4e}, floor set by the {:?} (spring eta k {:.3e} N/m, port w c {:.3e} N/m)", n.frequency_hz, n.force_transmissibility, n.floor, n.spring_loss_n_m, n.damper_loss_n_m);
    }
    for w in &s.warnings {
        eprintln!("warning: {label}: {w}");
    }
    for f in &s.failures {
        eprintln!("warning: {label}: damper iteration failed at {f}");
    }
}

/// The `frf` subcommand: the port damper from a steady damping table (`damping`) or from an
/// oscillating-flow map (`oscillation`), or the model's own linear damper.
pub fn run(model: &Path, inputs: &Inputs, out: &Path, existing: Existing) -> anyhow::Result<()> {
    let (damping, oscillation) = (inputs.damping, inputs.oscillation);
    run_set::refuse_input_inside(out, "MODEL", model)?;
    for (key, path) in [("--damping", damping), ("--oscillation", oscillation)] {
        if let Some(p) = path {
            run_set::refuse_input_inside(out, key, p)?;
            run_set::check_member(key, p)?;
        }
    }
    // check_member verified the whole set, so the damping.json the port is read from below is
    // the table's own.
    let port = recorded_port(inputs)?;
    let mut case = FrfCase::read_with_port(model, port.as_ref().map(|p| p.0))?;
    let key = if damping.is_some() {
        "--damping"
    } else {
        "--oscillation"
    };
    settle_port(&mut case, port.as_ref(), inputs.port_from, key)?;
    if let (Some((p, source)), true) = (&port, case.port_from_inputs) {
        crate::say!(
            "port from {source}: D = {} m, d = {} m, equivalent length {:.6} m, rho = {} kg/m^3: \
             m_B = {:.5} kg, R/r = {:.4}",
            p.reservoir_diameter_m,
            p.port_diameter_m,
            p.port_length_m,
            p.density_kg_m3,
            p.port_fluid_mass_kg(),
            p.area_ratio()
        );
    }
    let system = case.system()?;
    let damper: Option<Box<dyn AmplitudeDamper>> = match (damping, oscillation) {
        (Some(_), Some(_)) => {
            return Err(CaseError {
                key: "--oscillation".to_string(),
                value: "given with --damping".to_string(),
                allowed: "give one port damper: --damping (steady table) or --oscillation (map)"
                    .to_string(),
            }
            .into())
        }
        (Some(p), None) => Some(Box::new(load_damper(
            p,
            case.method,
            inputs.skip_unconverged,
        )?)),
        (None, Some(p)) => Some(Box::new(load_map(p, &system)?)),
        (None, None) => None,
    };
    let model_bytes = std::fs::read(model).unwrap_or_default();
    let name = model
        .file_stem()
        .map_or("model".into(), |n| n.to_string_lossy());
    let set = RunSet::open(out, "frf", &name, &model_bytes, existing)?;
    let out = set.dir().to_path_buf();
    let out = out.as_path();
    let main = sweep(&system, &case, case.spring.as_ref(), damper.as_deref())?;
    let summary = frf_out::write(
        out,
        &main,
        case.model.frequency.force_amplitude_n,
        mode_shapes(&system)?,
    )?;
    let element = system.system().absorber_element();
    let label = match (&damper, oscillation) {
        (Some(_), Some(_)) => "CFD oscillating-flow map".to_string(),
        (Some(_), None) => "CFD damping table".to_string(),
        (None, _) => format!("c = {} N s/m", system.damping_n_s_m()[element]),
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
    set.finish()?;
    print_summary(&label, &summary);
    crate::say!(
        "wrote {}/frf.csv, summary.json, alpha*1.svg, force-transmissibility.svg",
        out.display()
    );
    Ok(())
}
