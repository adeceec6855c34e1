//! `portdamp compare DIR... [--out DIR]`: overlays the damping tables of several sweeps (the
//! seed's figure E.24, conical against square-edged) and prints their ratios to the first.

use crate::case::CaseError;
use crate::output::plots::{line_plot, Series};
use crate::output::run_set::{self, Existing, RunSet};
use std::path::{Path, PathBuf};

/// (name, rows of (velocity, dp_total, force, c)) of one sweep directory's `damping.json`.
/// A sweep's name and rows of (velocity, dp_total, force_z, damping, converged as 1 or 0).
fn read_sweep(dir: &Path) -> anyhow::Result<(String, Vec<[f64; 5]>)> {
    let path = dir.join("damping.json");
    run_set::check_member("DIR", &path)?;
    let text = std::fs::read_to_string(&path).map_err(|e| CaseError {
        key: "DIR".to_string(),
        value: dir.display().to_string(),
        allowed: format!("must hold a damping.json written by `portdamp sweep` ({e})"),
    })?;
    let json: serde_json::Value = serde_json::from_str(&text)?;
    let name = json["name"].as_str().unwrap_or("?").to_string();
    let rows = json["rows"]
        .as_array()
        .ok_or_else(|| anyhow::anyhow!("{}: no rows", path.display()))?
        .iter()
        .map(|r| {
            let get = |k: &str| {
                r[k].as_f64()
                    .ok_or_else(|| anyhow::anyhow!("{}: row lacks {k}", path.display()))
            };
            Ok([
                get("velocity_m_s")?,
                get("dp_total_pa")?,
                get("force_z_n")?,
                get("damping_n_s_m")?,
                if r["converged"].as_bool().unwrap_or(false) {
                    1.0
                } else {
                    0.0
                },
            ])
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok((name, rows))
}

/// The `compare` subcommand.
pub fn run(dirs: &[PathBuf], out: &Path, existing: Existing) -> anyhow::Result<()> {
    for d in dirs {
        run_set::refuse_input_inside(out, "DIR", &d.join("damping.json"))?;
    }
    let sweeps: Vec<(String, Vec<[f64; 5]>)> = dirs
        .iter()
        .map(|d| read_sweep(d))
        .collect::<anyhow::Result<_>>()?;
    // The set's "case" is the list of tables compared, by their contents.
    let mut inputs = Vec::new();
    for d in dirs {
        inputs.extend(std::fs::read(d.join("damping.json"))?);
    }
    let names: Vec<&str> = sweeps.iter().map(|s| s.0.as_str()).collect();
    let set = RunSet::open(out, "compare", &names.join(" vs "), &inputs, existing)?;
    let out = set.dir().to_path_buf();
    let series = |i: usize| -> Vec<Series> {
        sweeps
            .iter()
            .map(|(n, rows)| Series {
                line_only: false,
                gap_at_zero: true,
                label: n.clone(),
                points: rows.iter().map(|r| (r[0], r[i])).collect(),
                unconverged: rows.iter().map(|r| r[4] == 0.0).collect(),
            })
            .collect()
    };
    let v = "relative velocity x' [m/s]";
    line_plot(
        &out.join("compare-damping.svg"),
        "damping c = F_z / x' (cf. E.24)",
        v,
        "c [N s/m]",
        &series(3),
    )?;
    line_plot(
        &out.join("compare-pressure-drop.svg"),
        "total-pressure drop (cf. E.8, E.22)",
        v,
        "dp_total [Pa]",
        &series(1),
    )?;
    line_plot(
        &out.join("compare-force.svg"),
        "axial port force (cf. E.11, E.23)",
        v,
        "F_z [N]",
        &series(2),
    )?;
    let (base_name, base) = &sweeps[0];
    for (name, rows) in sweeps.iter().skip(1) {
        crate::say!("{name} relative to {base_name}:");
        crate::say!(
            "{:>10} {:>16} {:>12}",
            "v [m/s]",
            "dp_total ratio",
            "c ratio"
        );
        for r in rows {
            if let Some(b) = base.iter().find(|b| b[0] == r[0]) {
                let flag = if r[4] == 0.0 || b[4] == 0.0 {
                    "  NOT converged"
                } else {
                    ""
                };
                crate::say!(
                    "{:>10.4} {:>16.4} {:>12.4}{flag}",
                    r[0],
                    r[1] / b[1],
                    r[3] / b[3]
                );
            }
        }
    }
    set.finish()?;
    crate::say!(
        "wrote {}/compare-damping.svg, compare-pressure-drop.svg, compare-force.svg",
        out.display()
    );
    Ok(())
}
