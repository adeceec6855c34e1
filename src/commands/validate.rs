//! `portdamp validate [--quick] [--out DIR]`: the validation table and `validation.json`.

use crate::case::CaseError;
use crate::output::run_set::{Existing, RunSet};
use crate::output::write_json;
use crate::validate;
use crate::validate::battery;
use rayon::prelude::*;
use std::path::Path;

/// The `validate` subcommand: exit code 4 when a check fails.
pub fn run(quick: bool, out: &Path, existing: Existing) -> anyhow::Result<bool> {
    let set = RunSet::open(
        out,
        "validate",
        if quick {
            "validate --quick"
        } else {
            "validate"
        },
        b"",
        existing,
    )?;
    let out = set.dir().to_path_buf();
    let report = validate::run(quick, true)?;
    crate::say_inline!("{}", report.table());
    for n in &report.notes {
        crate::say!("note: {n}");
    }
    crate::say!("{:.1} s", report.wall_seconds);
    write_json(&out.join("validation.json"), &report)?;
    set.finish()?;
    Ok(report.passed())
}

/// The battery's RANS options from `--model` and `--first-cell-yplus`, checked.
pub fn rans(model: &str, first_cell_yplus: Option<f64>) -> anyhow::Result<battery::Rans> {
    let entry = solver::turbulence::model(model).ok_or_else(|| CaseError {
        key: "--model".to_string(),
        value: format!("{model:?}"),
        allowed: format!(
            "must be one of {}",
            solver::turbulence::MODELS
                .iter()
                .map(|m| format!("{:?}", m.name))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    })?;
    if let Some(y) = first_cell_yplus {
        let range = crate::case::FIRST_CELL_YPLUS_RANGE;
        if !(y.is_finite() && range.contains(&y)) {
            return Err(CaseError {
                key: "--first-cell-yplus".to_string(),
                value: y.to_string(),
                allowed: format!("must lie in [{}, {}]", range.start(), range.end()),
            }
            .into());
        }
    }
    Ok(battery::Rans {
        model: entry.name,
        first_cell_yplus,
    })
}

/// `validate --battery`: every point of the seeded geometry battery; false when one gave no answer.
pub fn battery(
    seed: u64,
    n_ports: usize,
    rans: &battery::Rans,
    out: &Path,
    existing: Existing,
) -> anyhow::Result<bool> {
    let settings = format!("seed {seed}, ports {n_ports}, {rans:?}");
    let set = RunSet::open(
        out,
        "validate --battery",
        "battery",
        settings.as_bytes(),
        existing,
    )?;
    let out = set.dir().to_path_buf();
    let start = std::time::Instant::now();
    let ports = battery::designer_ports(seed, n_ports);
    let points = battery::points(&ports);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let rows: Vec<battery::Row> = points
        .par_iter()
        .map(|p| {
            let row = battery::solve_point(&ports[p.port], p, rans);
            let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            eprintln!("battery {k}/{}: {} {}", points.len(), row.port, row.answer);
            row
        })
        .collect();
    crate::say_inline!("{}", battery::table(&rows));
    crate::say!("{:.1} s", start.elapsed().as_secs_f64());
    #[derive(serde::Serialize)]
    struct BatteryJson<'a> {
        seed: u64,
        model: &'a str,
        first_cell_yplus: Option<f64>,
        ports: &'a [battery::DesignerPort],
        rows: &'a [battery::Row],
        wall_seconds: f64,
    }
    write_json(
        &out.join("battery.json"),
        &BatteryJson {
            seed,
            model: rans.model,
            first_cell_yplus: rans.first_cell_yplus,
            ports: &ports,
            rows: &rows,
            wall_seconds: start.elapsed().as_secs_f64(),
        },
    )?;
    set.finish()?;
    Ok(rows.iter().all(|r| r.ok))
}
