//! The damping lookup table of a sweep: `damping.csv` (the dynamics crate's input format) and
//! `damping.json` (the same rows with K and the point summaries, plus the force-law fit).

use super::write_atomic;
use crate::pipeline::Summary;
use dynamics::damping::{
    fit_force_law, DampingRow, DampingTable, DirectionAsymmetry, DirectionalFit, DAMPING_CSV_HEADER,
};
use serde::Serialize;
use std::path::Path;

/// One row of `damping.json`.
#[derive(Debug, Clone, Serialize)]
pub struct JsonRow {
    /// The CSV columns.
    #[serde(flatten)]
    pub row: DampingRow,
    /// Loss coefficient `|dp_total| / (rho V_port^2 / 2)` on the port bulk velocity.
    pub loss_coefficient_k: f64,
    /// Port bulk velocity, m/s.
    pub port_velocity_m_s: f64,
    /// Reynolds number in the port.
    pub reynolds_port: f64,
    /// SIMPLE iterations.
    pub iterations: usize,
    /// How the point converged.
    pub convergence: solver::monitor::Convergence,
    /// Area-weighted mean y+ on the port walls.
    pub yplus_mean: f64,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
    /// With `sweep --verify`: the grid-convergence study of c at this velocity (values on the
    /// coarse, medium and this mesh, observed order, extrapolation, `gci_fine`, convergence);
    /// null when the point was not verified (no --verify, or a coarser mesh gave no answer).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_verification: Option<Option<solver::verification::Verification>>,
    /// With `sweep --spread MODEL` (always in `run`): the same velocity solved with the other
    /// model, on its own mesh; null when that solve gave no answer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model_spread: Option<Option<ModelSpread>>,
}

/// A point solved with a second turbulence model beside the case's: how far two models lie
/// apart on this port ("model-form uncertainty"), which no mesh or iteration study shows.
#[derive(Debug, Clone, Serialize)]
pub struct ModelSpread {
    /// The second model.
    pub model: String,
    /// Cells of its mesh (meshed for its own wall treatment).
    pub cells: usize,
    /// Its total-pressure drop, Pa.
    pub dp_total_pa: f64,
    /// Its axial port force, N.
    pub force_z_n: f64,
    /// Its damping `F_z / x'`, N s/m.
    pub damping_n_s_m: f64,
    /// Whether its solve converged, and how.
    pub converged: bool,
    /// How its solve converged.
    pub convergence: solver::monitor::Convergence,
    /// Area-weighted mean first-cell y+ on its port bore.
    pub yplus_bore_mean: f64,
    /// Whether that y+ lies in the range the second model's wall treatment holds in (a low-speed
    /// point may not reach the log layer even on a mesh asked for it).
    pub yplus_in_wall_range: bool,
    /// `c_second / c - 1`: the second model's damping relative to the case model's (null when
    /// the case model's c is zero).
    pub damping_relative_difference: Option<f64>,
}

impl ModelSpread {
    /// The spread of `second` beside the case model's answer `first` at the same velocity.
    pub fn of(first: &Summary, second: &Summary) -> ModelSpread {
        ModelSpread {
            model: second.model.clone(),
            cells: second.cells,
            dp_total_pa: second.dp_total_pa,
            force_z_n: second.force_z_n,
            damping_n_s_m: second.damping_n_s_m,
            converged: second.converged,
            convergence: second.convergence,
            yplus_bore_mean: second.yplus_bore_mean,
            yplus_in_wall_range: solver::turbulence::model(&second.model)
                .is_none_or(|m| m.wall_yplus.contains(second.yplus_bore_mean)),
            damping_relative_difference: (first.damping_n_s_m != 0.0)
                .then(|| second.damping_n_s_m / first.damping_n_s_m - 1.0),
        }
    }
}

/// `damping.json`.
#[derive(Debug, Clone, Serialize)]
pub struct DampingJson {
    /// Case name.
    pub name: String,
    /// Turbulence model.
    pub model: String,
    /// The end planes' model: "closed" (end plugs) or "open" (pressure outlet).
    pub ends: String,
    /// Cells of the mesh.
    pub cells: usize,
    /// Force-law fit `F(v) = c_lin v + c_quad v|v|` over the converged rows, N s/m.
    pub c_lin_n_s_m: f64,
    /// Quadratic coefficient of the fit, N s^2/m^2.
    pub c_quad_n_s2_m2: f64,
    /// Coefficient of determination of the fit.
    pub r_squared: f64,
    /// Rows used by the fit (the converged ones).
    pub fit_rows: usize,
    /// The law of each flow direction (`forward`, `reverse`: each a fit as above), for a table
    /// of both directions at two speeds each; `frf`'s describing function uses it.
    pub force_law_by_direction: Option<DirectionalFit>,
    /// The two directions' largest difference of c at one |v|, for a table with both.
    pub direction_asymmetry: Option<DirectionAsymmetry>,
    /// What the absorber dynamics needs of the port (`frf` takes it from here when the model
    /// file has neither `[hydraulic]` nor `[model.absorber]`); null for a plain pipe.
    pub port: Option<PortDynamics>,
    /// Rows whose solve did not converge (kept in the table, marked `converged = false`).
    pub unconverged_velocities_m_s: Vec<f64>,
    /// Velocities whose solve diverged and produced no solution (not in the CSV: no finite values).
    pub failed_velocities_m_s: Vec<f64>,
    /// All rows, in velocity order.
    pub rows: Vec<JsonRow>,
}

/// The port's figures for the absorber dynamics.
#[derive(Debug, Clone, Copy, Serialize, serde::Deserialize)]
pub struct PortDynamics {
    /// Reservoir diameter D, narrowest-bore diameter d, the bore-equivalent length
    /// `L_eq = int A_d / A(z) dz` as `port_length_m`, and the fluid density: `[hydraulic]`.
    pub hydraulic: dynamics::HydraulicPort,
    /// Area ratio `(D/d)^2`, the lever `R/r`.
    pub area_ratio: f64,
    /// Mass of the port fluid `rho A_d L_eq`, kg.
    pub port_fluid_mass_kg: f64,
}

impl PortDynamics {
    /// The figures of `port`.
    pub fn of(port: dynamics::HydraulicPort) -> PortDynamics {
        PortDynamics {
            hydraulic: port,
            area_ratio: port.area_ratio(),
            port_fluid_mass_kg: port.port_fluid_mass_kg(),
        }
    }
}

/// The CSV row of a point summary.
pub fn damping_row(s: &Summary) -> DampingRow {
    DampingRow {
        velocity_m_s: s.velocity_m_s,
        dp_inlet_pa: s.dp_inlet_pa,
        dp_outlet_pa: s.dp_outlet_pa,
        dp_total_pa: s.dp_total_pa,
        force_z_n: s.force_z_n,
        damping_n_s_m: s.damping_n_s_m,
        converged: s.converged,
    }
}

/// Builds `damping.json` from the point summaries (velocity order) at density `rho`.
pub fn damping_json(summaries: &[Summary], rho: f64) -> anyhow::Result<DampingJson> {
    let first = summaries
        .first()
        .ok_or_else(|| anyhow::anyhow!("a sweep needs at least one point"))?;
    let rows: Vec<JsonRow> = summaries
        .iter()
        .map(|s| JsonRow {
            row: damping_row(s),
            loss_coefficient_k: s.dp_total_pa.abs() / (0.5 * rho * s.port_velocity_m_s.powi(2)),
            port_velocity_m_s: s.port_velocity_m_s,
            reynolds_port: s.reynolds_port,
            iterations: s.iterations,
            convergence: s.convergence,
            yplus_mean: s.yplus_mean,
            wall_seconds: s.wall_seconds,
            damping_verification: None,
            model_spread: None,
        })
        .collect();
    let good: Vec<&Summary> = summaries.iter().filter(|s| s.converged).collect();
    let v: Vec<f64> = good.iter().map(|s| s.velocity_m_s).collect();
    let f: Vec<f64> = good.iter().map(|s| s.force_z_n).collect();
    // The two-term law needs two distinct speeds (rows at +v and -v alone do not separate them).
    let mut speeds: Vec<f64> = v.iter().map(|x| x.abs()).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let fit = if speeds.len() >= 2 {
        Some(fit_force_law(&v, &f).map_err(|e| anyhow::anyhow!("force-law fit: {e}"))?)
    } else {
        None
    };
    let good_rows: Vec<DampingRow> = good.iter().map(|s| damping_row(s)).collect();
    let table = DampingTable::new(&good_rows).ok();
    Ok(DampingJson {
        name: first.name.clone(),
        model: first.model.clone(),
        ends: first.ends.clone(),
        cells: first.cells,
        c_lin_n_s_m: fit.map_or(0.0, |f| f.law.linear_n_s_m),
        c_quad_n_s2_m2: fit.map_or(0.0, |f| f.law.quadratic_n_s2_m2),
        r_squared: fit.map_or(0.0, |f| f.r_squared),
        fit_rows: fit.map_or(0, |f| f.rows),
        force_law_by_direction: table.as_ref().and_then(DampingTable::fit_directional),
        direction_asymmetry: table.as_ref().and_then(DampingTable::direction_asymmetry),
        port: None,
        unconverged_velocities_m_s: summaries
            .iter()
            .filter(|s| !s.converged)
            .map(|s| s.velocity_m_s)
            .collect(),
        failed_velocities_m_s: Vec::new(),
        rows,
    })
}

/// Writes `damping.csv` (header exactly [`DAMPING_CSV_HEADER`]) atomically.
pub fn write_csv(path: &Path, summaries: &[Summary]) -> anyhow::Result<()> {
    let mut text = String::from(DAMPING_CSV_HEADER);
    text.push('\n');
    for s in summaries {
        let r = damping_row(s);
        let values = r.values();
        if values.iter().any(|v| !v.is_finite()) {
            anyhow::bail!(
                "non-finite value in the damping row at {} m/s: {values:?}",
                r.velocity_m_s
            );
        }
        let cols: Vec<String> = values.iter().map(|v| format!("{v:.10e}")).collect();
        text.push_str(&format!("{},{}\n", cols.join(","), r.converged));
    }
    write_atomic(path, text.as_bytes())
}
