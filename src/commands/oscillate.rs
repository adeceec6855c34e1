//! `portdamp oscillate CASE --frequency F --amplitude X [--out DIR]`: the periodic solve of the
//! port under the relative motion `x(t) = X sin(2 pi F t)`; `--map`: the same over a grid of
//! frequencies and amplitudes, in parallel.

use crate::case::{Case, CaseError};
use crate::executor::costliest_first;
use crate::oscillation::{self, Oscillated, Oscillation, OscillationSummary};
use crate::output::plots::{self, Series};
use crate::output::run_set::{Existing, RunSet};
use crate::output::{self, write_atomic};
use crate::progress::CycleProgress;
use anyhow::Context;
use dynamics::DampingTable;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// What the command was asked for.
#[derive(Debug, Clone)]
pub struct Options {
    /// Drive frequency, Hz (single point).
    pub frequency_hz: Option<f64>,
    /// Relative displacement amplitude, m (single point).
    pub amplitude_m: Option<f64>,
    /// Cycles at most.
    pub cycles: usize,
    /// Time steps per cycle.
    pub steps_per_cycle: usize,
    /// A `flow.model` replacing the case's.
    pub model: Option<String>,
    /// A steady `damping.csv` for the quasi-steady prediction (else solved here).
    pub table: Option<PathBuf>,
    /// Skip the quasi-steady prediction.
    pub no_quasi_steady: bool,
    /// Run the map instead of one point.
    pub map: bool,
    /// Map frequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Map amplitudes, m (empty: Keulegan-Carpenter numbers [`MAP_KC`] on the narrowest bore).
    pub amplitudes_m: Vec<f64>,
    /// Output directory.
    pub out: PathBuf,
    /// No residual printing.
    pub quiet: bool,
    /// An earlier run in `out`: refuse or replace (`--force`).
    pub existing: Existing,
}

/// Opens the command's output set once every argument is checked; the options returned write
/// into the set's folder.
fn open_set(case_text: &str, case: &Case, o: &Options) -> anyhow::Result<(RunSet, Options)> {
    let set = RunSet::open(
        &o.out,
        "oscillate",
        &case.name,
        case_text.as_bytes(),
        o.existing,
    )?;
    let o = Options {
        out: set.dir().to_path_buf(),
        ..o.clone()
    };
    Ok((set, o))
}

/// Map frequencies unless given: the device's 5-40 Hz in octaves.
pub const MAP_FREQUENCIES_HZ: [f64; 4] = [5.0, 10.0, 20.0, 40.0];

/// Keulegan-Carpenter numbers `2 pi q X / d` of the map's amplitudes unless given: the range the
/// seed ports see near the notch (1-20).
pub const MAP_KC: [f64; 3] = [1.0, 5.0, 20.0];

/// Ratio of neighbouring speeds of the map's steady table: linear interpolation of an `F ~ v^2`
/// force between speeds this far apart errs by under 3 % in the energy integral.
const MAP_TABLE_SPEED_RATIO: f64 = 1.4;

/// Reads the case, with `model` (a `flow.model` name) replacing its own when given.
pub fn read_case(path: &Path, model: Option<&str>) -> anyhow::Result<Case> {
    let Some(model) = model else {
        return crate::commands::solve::read_case(path);
    };
    let text = crate::commands::solve::read_case_text(path)?;
    let mut value: toml::Table = text
        .parse()
        .with_context(|| format!("in {}", path.display()))
        .map_err(|e| CaseError {
            key: "CASE".to_string(),
            value: path.display().to_string(),
            allowed: format!("must be valid TOML ({e:#})"),
        })?;
    let flow = value
        .entry("flow")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if let toml::Value::Table(t) = flow {
        t.insert("model".into(), toml::Value::String(model.to_string()));
    }
    Case::from_toml(&toml::to_string(&value)?)
        .map_err(|e| e.context("--model"))
        .with_context(|| format!("in {}", path.display()))
}

/// The `oscillate` subcommand.
pub fn run(case_path: &Path, o: &Options) -> anyhow::Result<()> {
    let text = crate::commands::solve::read_case_text(case_path)?;
    crate::output::run_set::refuse_input_inside(&o.out, "CASE", case_path)?;
    let case = read_case(case_path, o.model.as_deref())?;
    if let Some(table) = &o.table {
        crate::output::run_set::refuse_input_inside(&o.out, "--table", table)?;
        crate::output::run_set::check_member("--table", table)?;
    }
    if o.map {
        return map(&case, &text, o);
    }
    let missing = |key: &str| CaseError {
        key: key.to_string(),
        value: "(missing)".to_string(),
        allowed: "give --frequency (Hz) and --amplitude (m), or --map".to_string(),
    };
    let drive = Oscillation {
        frequency_hz: o.frequency_hz.ok_or_else(|| missing("--frequency"))?,
        amplitude_m: o.amplitude_m.ok_or_else(|| missing("--amplitude"))?,
        steps_per_cycle: o.steps_per_cycle,
        max_cycles: o.cycles,
        phases: oscillation::PHASES,
        probe_planes_m: None,
        outer_tolerance: oscillation::OUTER_TOLERANCE,
        outer_correctors: oscillation::outer_correctors(&case),
    };
    oscillation::check(&case, &drive)?;
    let (set, o) = open_set(&text, &case, o)?;
    let o = &o;
    let u_amp = drive.amplitude_m * 2.0 * std::f64::consts::PI * drive.frequency_hz;
    let table = quasi_steady_table(&case, o, &[u_amp])?;
    let mut progress = CycleProgress::new(&case.name, drive.max_cycles, o.quiet);
    let result = oscillation::oscillate(&case, &drive, table.as_ref(), |e| progress.update(e))?;
    progress.finish();
    let s = &result.summary;
    write_point(&o.out, &case, &result, table.as_ref(), true, None)?;
    set.finish()?;
    crate::say!("{} {}", case.name, describe(s));
    warn(&case, s);
    Ok(())
}

/// The one verdict on a point's cycles ([`OscillationSummary::periodic`]) in words.
pub fn verdict(s: &OscillationSummary) -> String {
    match (s.periodic, s.repeat_period_cycles, s.cycle_energy_spread) {
        (true, Some(2), _) => "periodic every second cycle".to_string(),
        (true, _, _) => "periodic".to_string(),
        (false, Some(_), Some(d)) => format!(
            "not periodic to {} %: two cycles in a row agreed, but the last {} cycles' energy \
             after the start-up spreads over {:.1} %, so c_eq is uncertain by that much",
            100.0 * oscillation::ENERGY_TOLERANCE,
            oscillation::SPREAD_CYCLES,
            100.0 * d
        ),
        (false, _, _) => "NOT periodic".to_string(),
    }
}

/// One line on a finished point.
fn describe(s: &OscillationSummary) -> String {
    format!(
        "after {} cycles ({:.1} s), {}: c_eq {:.5e} N s/m{}, L_eq {:.5e} m, Wo {:.1}, KC {:.2}",
        s.cycles,
        s.wall_seconds,
        verdict(s),
        s.c_eq_n_s_m,
        s.quasi_steady_c_eq_n_s_m.map_or(String::new(), |q| format!(
            " (quasi-steady {q:.5e}, ratio {:.3})",
            s.c_eq_n_s_m / q
        )),
        s.equivalent_length_m,
        s.womersley_number,
        s.keulegan_carpenter_number
    )
}

/// Warnings a user must see: cycles that did not repeat, a wall cell thicker than the Stokes
/// layer can be resolved on.
fn warn(case: &Case, s: &OscillationSummary) {
    if !s.cycles_repeat {
        eprintln!(
            "warning: {} at {} Hz, {} m: the cycles did not repeat in {} cycles (the dissipated energy changed by {} \
             over the last; periodic needs two cycles in a row whose energy and port force agree to {} %); \
             results written, the mean of the last {} cycles, but not periodic: raise --cycles",
            case.name,
            s.frequency_hz,
            s.amplitude_m,
            s.cycles,
            s.cycle_energy_change
                .map_or("(one cycle)".to_string(), |c| format!("{:.2} %", 100.0 * c)),
            100.0 * oscillation::ENERGY_TOLERANCE,
            s.figure_cycles
        );
    }
    if s.repeat_period_cycles == Some(2) {
        eprintln!(
            "note: {} at {} Hz, {} m: the flow repeats every second cycle (its cycles alternate); \
             every figure is the mean of the last two",
            case.name, s.frequency_hz, s.amplitude_m
        );
    }
    if s.max_step_residual > oscillation::OUTER_TOLERANCE {
        eprintln!(
            "note: {} at {} Hz, {} m: steps of the last cycle reached the {}-corrector limit with residuals up to {:.2e} \
             (tolerance {}); {}",
            case.name,
            s.frequency_hz,
            s.amplitude_m,
            oscillation::outer_correctors(case),
            s.max_step_residual,
            oscillation::OUTER_TOLERANCE,
            if case.flow.model.turbulence().is_some() {
                "RANS steps always do: on the seed sudden port with SST at 40 Hz, KC 5, 20 correctors instead of 10 moved c_eq by 0.39 %"
            } else {
                "on the seed port, laminar at 20 Hz, 5 correctors instead of 20 moved c_eq by 1.2 %"
            }
        );
    }
    // A third of the Stokes layer: the first cell centre then lies at a sixth of it.
    if s.wall_cell_m > s.stokes_layer_m / 3.0 {
        eprintln!(
            "warning: {} at {} Hz: the port's thinnest wall cell ({:.3e} m) is more than a third of the \
             Stokes layer sqrt(2 nu / w) = {:.3e} m; refine the wall (mesh.first_cell_yplus or mesh.wall_grading)",
            case.name, s.frequency_hz, s.wall_cell_m, s.stokes_layer_m
        );
    }
}

/// The steady table for the quasi-steady prediction: read from `--table`, or solved at the
/// fractions of the one velocity amplitude (single point) or at speeds a ratio
/// [`MAP_TABLE_SPEED_RATIO`] apart over the map's range; `None` with `--no-quasi-steady`.
fn quasi_steady_table(
    case: &Case,
    o: &Options,
    amplitudes_m_s: &[f64],
) -> anyhow::Result<Option<DampingTable>> {
    if o.no_quasi_steady {
        return Ok(None);
    }
    if let Some(path) = &o.table {
        let text = std::fs::read_to_string(path).map_err(|e| CaseError {
            key: "--table".to_string(),
            value: path.display().to_string(),
            allowed: format!("must be a readable damping.csv written by portdamp sweep ({e})"),
        })?;
        let table =
            DampingTable::from_csv(&text).with_context(|| format!("--table {}", path.display()))?;
        let (_, hi) = table.speed_range_m_s();
        let top = amplitudes_m_s.iter().copied().fold(0.0, f64::max);
        if hi < top {
            return Err(CaseError {
                key: "--table".to_string(),
                value: path.display().to_string(),
                allowed: format!(
                    "must reach the velocity amplitude {top:.4e} m/s in both directions (it reaches {hi:.4e})"
                ),
            }
            .into());
        }
        return Ok(Some(table));
    }
    let lo = amplitudes_m_s.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = amplitudes_m_s.iter().copied().fold(0.0, f64::max);
    let speeds: Vec<f64> = if amplitudes_m_s.len() == 1 {
        oscillation::QUASI_STEADY_FRACTIONS
            .iter()
            .map(|f| f * hi)
            .collect()
    } else {
        let bottom = oscillation::QUASI_STEADY_FRACTIONS[0] * lo;
        let n = ((hi / bottom).ln() / MAP_TABLE_SPEED_RATIO.ln())
            .ceil()
            .max(1.0) as usize;
        (0..=n)
            .map(|k| bottom * (hi / bottom).powf(k as f64 / n as f64))
            .collect()
    };
    if !o.quiet {
        eprintln!(
            "{}: solving the steady table at {} speeds in both directions ({:.3e}-{:.3e} m/s) for the quasi-steady prediction",
            case.name,
            speeds.len(),
            speeds[0],
            speeds[speeds.len() - 1]
        );
    }
    let (table, summaries) = oscillation::steady_table(case, &speeds)?;
    crate::output::table::write_csv(&o.out.join("quasi-steady.csv"), &summaries)?;
    Ok(Some(table))
}

/// `oscillate.json`: the figures and every cycle's energy.
#[derive(Serialize)]
struct PointJson<'a> {
    #[serde(flatten)]
    summary: &'a OscillationSummary,
    /// Energy of each cycle, J.
    cycle_energy_j: &'a [f64],
    /// A map point's key ([`map_point_key`]): `--map --resume` keeps the point only when it is
    /// the same.
    #[serde(skip_serializing_if = "Option::is_none")]
    point_sha256: Option<&'a str>,
    /// SHA-256 of the point's other files as written with this summary.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    files_sha256: BTreeMap<String, String>,
}

/// A map point's `oscillate.json` as `--map --resume` reads it back.
#[derive(serde::Deserialize)]
struct KeptPoint {
    #[serde(flatten)]
    summary: OscillationSummary,
    #[serde(default)]
    point_sha256: String,
    #[serde(default)]
    files_sha256: BTreeMap<String, String>,
}

/// The key of a map point: what its answer depends on (the program, the case file, the model
/// it ran with, the drive and the steady table its quasi-steady figures come from).
fn map_point_key(
    case_text: &str,
    case: &Case,
    g: &Oscillation,
    table: Option<&DampingTable>,
) -> String {
    let rows: Vec<String> = table.map_or(Vec::new(), |t| {
        t.rows()
            .iter()
            .map(|r| {
                format!(
                    "{:016x}:{:016x}",
                    r.velocity_m_s.to_bits(),
                    r.force_z_n.to_bits()
                )
            })
            .collect()
    });
    crate::output::run_set::sha256_hex(
        format!(
            "portdamp {}\n{case_text}\nmodel {}\nfrequency {:016x} amplitude {:016x} steps {} \
             cycles {} outer {:016x} {}\ntable {}\n",
            env!("CARGO_PKG_VERSION"),
            case.flow.model.name(),
            g.frequency_hz.to_bits(),
            g.amplitude_m.to_bits(),
            g.steps_per_cycle,
            g.max_cycles,
            g.outer_tolerance.to_bits(),
            g.outer_correctors,
            rows.join(",")
        )
        .as_bytes(),
    )
}

/// The folder of a map point, relative to the map's.
fn map_point_dir(g: &Oscillation) -> String {
    format!("points/f{}-x{:.4e}", g.frequency_hz, g.amplitude_m)
}

/// The summary of the map point in `dir` (relative to `set`'s folder) that `--map --resume`
/// keeps: its oscillate.json and the files it lists are the earlier run's, whole, and its key is
/// `key`; the files are adopted into the set.
fn kept_point(set: &RunSet, dir: &str, key: &str) -> Option<OscillationSummary> {
    let json = format!("{dir}/oscillate.json");
    let previous = set.previous();
    let text = previous
        .contains(&json)
        .then(|| std::fs::read_to_string(set.dir().join(&json)).ok())??;
    let point: KeptPoint = serde_json::from_str(&text).ok()?;
    let whole = !point.files_sha256.is_empty()
        && point
            .files_sha256
            .iter()
            .all(|(f, sha)| set.still_whole(&format!("{dir}/{f}"), sha));
    if !(whole && point.point_sha256 == key) {
        return None;
    }
    set.adopt(&json);
    for f in point.files_sha256.keys() {
        set.adopt(&format!("{dir}/{f}"));
    }
    Some(point.summary)
}

/// Header of `history.csv`.
pub const HISTORY_HEADER: &str =
    "time_s,cycle,velocity_m_s,dp_static_pa,dp_total_pa,force_z_n,outer_iterations,final_residual";

/// Writes `history.csv`, `oscillate.json`, the loop and history plots and (with `fields`) the
/// phase-resolved fields of one point to `dir`.
fn write_point(
    dir: &Path,
    case: &Case,
    r: &Oscillated,
    table: Option<&DampingTable>,
    fields: bool,
    key: Option<&str>,
) -> anyhow::Result<()> {
    let s = &r.summary;
    let mut text = String::from(HISTORY_HEADER);
    text.push('\n');
    for (i, rec) in r.records.iter().enumerate() {
        writeln!(
            text,
            "{:.9e},{},{:.9e},{:.9e},{:.9e},{:.9e},{},{:.3e}",
            rec.time_s,
            i / s.steps_per_cycle + 1,
            rec.velocity_m_s,
            rec.dp_static_pa,
            rec.dp_total_pa,
            rec.force_z_n,
            rec.outer_iterations,
            rec.final_residual
        )?;
    }
    write_atomic(&dir.join("history.csv"), text.as_bytes())?;
    let last = &r.records[r.records.len() - s.steps_per_cycle..];
    let mut lp: Vec<(f64, f64)> = last.iter().map(|x| (x.velocity_m_s, x.force_z_n)).collect();
    lp.push(lp[0]);
    let mut series = vec![Series {
        line_only: false,
        gap_at_zero: false,
        label: format!(
            "CFD, last cycle ({} Hz, X = {:.3e} m)",
            s.frequency_hz, s.amplitude_m
        ),
        points: lp,
        unconverged: Vec::new(),
    }];
    if let Some(t) = table {
        let mut rows: Vec<(f64, f64)> = t
            .rows()
            .iter()
            .filter(|row| row.velocity_m_s.abs() <= s.velocity_amplitude_m_s * 1.0001)
            .map(|row| (row.velocity_m_s, row.force_z_n))
            .collect();
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        series.push(Series {
            line_only: false,
            gap_at_zero: false,
            label: "steady table F(U)".to_string(),
            points: rows,
            unconverged: Vec::new(),
        });
    }
    plots::line_plot(
        &dir.join("loop.svg"),
        &format!("{}: port force against relative velocity", case.name),
        "relative velocity x' [m/s]",
        "port force F_z [N]",
        &series,
    )?;
    plots::line_plot(
        &dir.join("force-history.svg"),
        &format!("{}: port force over the cycles", case.name),
        "time [s]",
        "port force F_z [N]",
        &[Series {
            line_only: false,
            gap_at_zero: false,
            label: "F_z".to_string(),
            points: r.records.iter().map(|x| (x.time_s, x.force_z_n)).collect(),
            unconverged: Vec::new(),
        }],
    )?;
    if fields && !r.phase_flows.is_empty() {
        let phases = dir.join("phases");
        if phases.exists() {
            // A stale phase of an earlier run must not pass as this one's.
            std::fs::remove_dir_all(&phases)?;
        }
        let mut entries = Vec::new();
        for (i, (phase, flow)) in r.phase_flows.iter().enumerate() {
            let name = format!("phases/fields-{i:02}.vtu");
            output::write_phase_fields(
                &dir.join(&name),
                &r.solver.mesh.mesh,
                flow,
                case.fluid.density_kg_m3,
            )?;
            entries.push((*phase, name));
        }
        output::vtu::write_pvd(&dir.join("phases.pvd"), &entries)?;
    }
    // The summary last, with the hashes of what it was written with: a whole oscillate.json
    // means whole files beside it.
    let mut files_sha256 = BTreeMap::new();
    if key.is_some() {
        let mut names = vec!["history.csv", "loop.svg", "force-history.svg"];
        if output::png::wanted() {
            names.extend(["loop.png", "force-history.png"]);
        }
        for name in names {
            let (sha, _) = crate::output::run_set::hash_file(&dir.join(name))?;
            files_sha256.insert(name.to_string(), sha);
        }
    }
    output::write_json(
        &dir.join("oscillate.json"),
        &PointJson {
            summary: s,
            cycle_energy_j: &r.cycle_energy_j,
            point_sha256: key,
            files_sha256,
        },
    )
}

/// `map.json`.
#[derive(Serialize)]
struct MapJson<'a> {
    case: &'a str,
    model: &'a str,
    /// The port the map belongs to (`frf --oscillation` checks it against the model's lever);
    /// its length is the one-dimensional bore-equivalent length.
    port: dynamics::HydraulicPort,
    points: Vec<&'a OscillationSummary>,
    wall_seconds: f64,
}

/// Header of `map.csv`.
pub const MAP_HEADER: &str = "frequency_hz,amplitude_m,womersley_number,keulegan_carpenter_number,\
velocity_amplitude_m_s,c_eq_n_s_m,quasi_steady_c_eq_n_s_m,c_eq_ratio_to_quasi_steady,equivalent_length_m,\
bore_equivalent_length_m,force_higher_harmonics_share,cycles,cycles_repeat";

fn map(case: &Case, case_text: &str, o: &Options) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    let amplitudes: Vec<f64> = if o.amplitudes_m.is_empty() {
        MAP_KC
            .iter()
            .map(|kc| {
                kc * case.port_diameter_m
                    / (2.0 * std::f64::consts::PI * oscillation::area_ratio(case))
            })
            .collect()
    } else {
        o.amplitudes_m.clone()
    };
    let frequencies = if o.frequencies_hz.is_empty() {
        MAP_FREQUENCIES_HZ.to_vec()
    } else {
        o.frequencies_hz.clone()
    };
    for (key, values, top) in [
        ("--frequencies", &frequencies, 1e4),
        ("--amplitudes", &amplitudes, 1.0),
    ] {
        if let Some(v) = values
            .iter()
            .find(|v| !(v.is_finite() && **v > 0.0 && **v <= top))
        {
            return Err(CaseError {
                key: key.to_string(),
                value: v.to_string(),
                allowed: format!("every value must be positive and at most {top} (Hz or m)"),
            }
            .into());
        }
        // The map interpolates between its points: one value twice is no grid.
        let mut sorted = values.clone();
        sorted.sort_by(f64::total_cmp);
        if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
            return Err(CaseError {
                key: key.to_string(),
                value: w[0].to_string(),
                allowed: "every value once (the map's grid)".to_string(),
            }
            .into());
        }
    }
    let grid: Vec<Oscillation> = frequencies
        .iter()
        .flat_map(|&f| {
            amplitudes.iter().map(move |&x| Oscillation {
                frequency_hz: f,
                amplitude_m: x,
                steps_per_cycle: o.steps_per_cycle,
                max_cycles: o.cycles,
                phases: 0,
                probe_planes_m: None,
                outer_tolerance: oscillation::OUTER_TOLERANCE,
                outer_correctors: oscillation::outer_correctors(case),
            })
        })
        .collect();
    for g in &grid {
        oscillation::check(case, g)?;
    }
    let (set, o) = open_set(case_text, case, o)?;
    let o = &o;
    let speeds: Vec<f64> = grid
        .iter()
        .map(|g| g.amplitude_m * 2.0 * std::f64::consts::PI * g.frequency_hz)
        .collect();
    let table = quasi_steady_table(case, o, &speeds)?;
    let keys: Vec<String> = grid
        .iter()
        .map(|g| map_point_key(case_text, case, g, table.as_ref()))
        .collect();
    let mut summaries: Vec<Option<OscillationSummary>> = if o.existing == Existing::Resume {
        grid.iter()
            .zip(&keys)
            .map(|(g, key)| kept_point(&set, &map_point_dir(g), key))
            .collect()
    } else {
        vec![None; grid.len()]
    };
    let todo: Vec<usize> = (0..grid.len())
        .filter(|&i| summaries[i].is_none())
        .collect();
    if o.existing == Existing::Resume {
        RunSet::say_resumed(grid.len() - todo.len(), grid.len());
    }
    // Points run in parallel, each written as it ends, so a killed map keeps what it finished;
    // each linear solve stays on its own thread (as in a sweep).
    solver::linear::use_single_thread();
    // The fastest drives first: their meshes are the finest (y+ at the velocity amplitude).
    let solved: Vec<(usize, OscillationSummary)> = costliest_first(
        &todo,
        |&i| speeds[i],
        |&i| {
            let g = &grid[i];
            let r = oscillation::oscillate(case, g, table.as_ref(), |_| {})?;
            if !o.quiet {
                eprintln!(
                    "{} {} Hz, X {:.3e} m: {}",
                    case.name,
                    g.frequency_hz,
                    g.amplitude_m,
                    describe(&r.summary)
                );
            }
            let dir = o.out.join(map_point_dir(g));
            write_point(&dir, case, &r, table.as_ref(), false, Some(&keys[i]))?;
            Ok((i, r.summary))
        },
    )
    .into_iter()
    .collect::<anyhow::Result<_>>()?;
    for (i, s) in solved {
        summaries[i] = Some(s);
    }
    let results: Vec<OscillationSummary> = summaries.into_iter().flatten().collect();
    for s in &results {
        warn(case, s);
    }
    let mut text = String::from(MAP_HEADER);
    text.push('\n');
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.6e}"));
    for s in &results {
        writeln!(
            text,
            "{},{:.6e},{:.4},{:.4},{:.6e},{:.6e},{},{},{:.6e},{:.6e},{:.4e},{},{}",
            s.frequency_hz,
            s.amplitude_m,
            s.womersley_number,
            s.keulegan_carpenter_number,
            s.velocity_amplitude_m_s,
            s.c_eq_n_s_m,
            opt(s.quasi_steady_c_eq_n_s_m),
            opt(s.c_eq_ratio_to_quasi_steady),
            s.equivalent_length_m,
            s.bore_equivalent_length_m,
            s.force_higher_harmonics_share,
            s.cycles,
            s.cycles_repeat
        )?;
    }
    write_atomic(&o.out.join("map.csv"), text.as_bytes())?;
    output::write_json(
        &o.out.join("map.json"),
        &MapJson {
            case: &case.name,
            model: case.flow.model.name(),
            port: dynamics::HydraulicPort {
                reservoir_diameter_m: case.inlet_diameter_m,
                port_diameter_m: case.port_diameter_m,
                port_length_m: case
                    .outline
                    .bore_equivalent_length()
                    .unwrap_or(case.outline.z_max()),
                density_kg_m3: case.fluid.density_kg_m3,
            },
            points: results.iter().collect(),
            wall_seconds: start.elapsed().as_secs_f64(),
        },
    )?;
    let per_amplitude =
        |y: &dyn Fn(&OscillationSummary) -> Option<f64>, tag: &str| -> Vec<Series> {
            amplitudes
                .iter()
                .map(|&x| Series {
                    line_only: false,
                    gap_at_zero: false,
                    label: format!("{tag} X = {x:.3e} m"),
                    points: results
                        .iter()
                        .filter(|s| s.amplitude_m == x)
                        .filter_map(|s| y(s).map(|v| (s.frequency_hz, v)))
                        .collect(),
                    unconverged: results
                        .iter()
                        .filter(|s| s.amplitude_m == x && y(s).is_some())
                        .map(|s| !s.cycles_repeat)
                        .collect(),
                })
                .filter(|s| !s.points.is_empty())
                .collect()
        };
    let mut c = per_amplitude(&|s| Some(s.c_eq_n_s_m), "oscillating");
    c.extend(per_amplitude(
        &|s| s.quasi_steady_c_eq_n_s_m,
        "quasi-steady",
    ));
    plots::line_plot(
        &o.out.join("map-c_eq.svg"),
        &format!("{}: equivalent damping", case.name),
        "frequency [Hz]",
        "c_eq [N s/m]",
        &c,
    )?;
    plots::line_plot(
        &o.out.join("map-L_eq.svg"),
        &format!("{}: equivalent length of the port fluid", case.name),
        "frequency [Hz]",
        "L_eq [m]",
        &per_amplitude(&|s| Some(s.equivalent_length_m), "oscillating"),
    )?;
    if !o.quiet {
        eprintln!(
            "{}: map of {} points in {:.1} s -> {}",
            case.name,
            results.len(),
            start.elapsed().as_secs_f64(),
            o.out.join("map.csv").display()
        );
    }
    set.finish()?;
    Ok(())
}
