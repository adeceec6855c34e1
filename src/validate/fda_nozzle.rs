//! The FDA benchmark nozzle: measured wall pressures and centreline velocities of an axisymmetric
//! nozzle with a 10-degree cone, a 4 mm throat and a sudden step, in both flow directions
//! (Hariharan et al. 2011, J. Biomech. Eng. 133:041002, the PIV and pressure measurements of three
//! laboratories; Stewart et al. 2012, Cardiovasc. Eng. Technol. 3:139-160, and 2013, 4:374-391,
//! the RANS simulations of the same flows). The data, their provenance and how the quantities
//! are formed are in `cases/measured/fda-nozzle/README.md`.
//!
//! - Sudden-expansion orientation ("SE"): 12 mm pipe, 20-degree (included) cone to the throat,
//!   40 mm throat, sudden step back to 12 mm at z = 0.
//! - Conical-diffuser orientation ("CD"): 12 mm pipe, sudden contraction at z = 0, the throat,
//!   then the cone as a diffuser from z = 0.040 to 0.0627 m.
//!
//! The inlet flow of the experiments was laminar and developed (Hariharan 2011, table 3), so the
//! inlet here is the parabolic profile with a low turbulence intensity; the measured quantities are
//! wall-pressure differences between taps, in throat dynamic pressures, and the jet length, where
//! the centreline velocity has fallen to half its throat-exit value, both sampled at the
//! measurement stations and interpolated alike.

use super::Check;
use crate::case::Case;
use crate::pipeline::{self, Solved};
use geometry::{Outline, PatchKind, R, Z};
use std::collections::BTreeMap;

const CENTRELINE_CSV: &str =
    include_str!("../../cases/measured/fda-nozzle/centreline-velocity.csv");
const WALL_PRESSURE_CSV: &str = include_str!("../../cases/measured/fda-nozzle/wall-pressure.csv");

/// Density and viscosity the measurements are scaled to (Stewart et al. 2012, p. 6), kg/m^3, Pa s.
const RHO: f64 = 1056.0;
const MU: f64 = 3.5e-3;
/// Pipe and throat diameters and the throat length, m (Hariharan et al. 2011, fig. 1).
const PIPE_D: f64 = 0.012;
const THROAT_D: f64 = 0.004;
const THROAT_L: f64 = 0.040;
/// Cone half angle, degrees: the drawing's 20 degrees is the included angle (cone length 22.685 mm).
const CONE_HALF_ANGLE_DEG: f64 = 10.0;
/// Pipe lengths modelled before the first and after the last measurement station, m: the inlet
/// plane 20 mm upstream of the first tap, the outlet plane 20 pipe diameters past the step or cone.
const INLET_MARGIN: f64 = 0.020;
const OUTLET_LENGTH: f64 = 20.0 * PIPE_D;
/// Inlet turbulence intensity: the inlet flow was laminar (Hariharan et al. 2011, inlet rms under
/// 4 % of the mean at lab 1); a small seed keeps the two-equation models defined.
const INLET_INTENSITY: f64 = 0.01;

/// Flow direction through the nozzle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Orientation {
    /// Cone upstream, the step downstream ("SE").
    SuddenExpansion,
    /// The step upstream (a sudden contraction), the cone downstream as a diffuser ("CD").
    ConicalDiffuser,
}

impl Orientation {
    fn code(self) -> &'static str {
        match self {
            Orientation::SuddenExpansion => "SE",
            Orientation::ConicalDiffuser => "CD",
        }
    }

    /// The measured z (m) of the throat's end where the jet leaves it.
    fn throat_exit(self) -> f64 {
        match self {
            Orientation::SuddenExpansion => 0.0,
            Orientation::ConicalDiffuser => THROAT_L,
        }
    }

    /// The wall-pressure differences checked: (name, upstream tap z, downstream tap z), m.
    fn pressure_drops(self) -> &'static [(&'static str, f64, f64)] {
        match self {
            Orientation::SuddenExpansion => &[("cone and throat", -0.09032, -0.00203)],
            Orientation::ConicalDiffuser => &[
                ("contraction and throat", -0.032, 0.04001),
                ("diffuser recovery", 0.09032, 0.04001),
            ],
        }
    }
}

fn cone_length() -> f64 {
    (PIPE_D - THROAT_D) / 2.0 / CONE_HALF_ANGLE_DEG.to_radians().tan()
}

/// The nozzle's wall as a duct from its inlet plane, and the z of the measurements' origin in it.
fn outline(orientation: Orientation) -> anyhow::Result<(Outline, f64)> {
    let (big, small) = (PIPE_D / 2.0, THROAT_D / 2.0);
    let lc = cone_length();
    Ok(match orientation {
        Orientation::SuddenExpansion => {
            // First tap at z = -0.09032 m; the cone starts at -(0.040 + lc).
            let l_in = 0.09032 + INLET_MARGIN - THROAT_L - lc;
            let z0 = l_in + lc + THROAT_L;
            let top = vec![
                [0.0, big],
                [l_in, big],
                [l_in + lc, small],
                [z0, small],
                [z0, big],
                [z0 + OUTLET_LENGTH, big],
            ];
            (Outline::duct(top)?, z0)
        }
        Orientation::ConicalDiffuser => {
            // First tap at z = -0.032 m, the contraction at 0.
            let z0 = 0.032 + INLET_MARGIN;
            let top = vec![
                [0.0, big],
                [z0, big],
                [z0, small],
                [z0 + THROAT_L, small],
                [z0 + THROAT_L + lc, big],
                [z0 + THROAT_L + lc + OUTLET_LENGTH, big],
            ];
            (Outline::duct(top)?, z0)
        }
    })
}

/// The measured flow rate at throat Reynolds number `re_throat`, as the data files give it, m^3/s.
fn flow_rate(re_throat: f64) -> f64 {
    re_throat * MU / RHO * std::f64::consts::PI * THROAT_D / 4.0
}

/// The nozzle at throat Reynolds number `re_throat` with turbulence model `model`, meshed with
/// `radial_cells` across the throat radius and its walls for a first-cell y+ of `y_plus`.
pub fn nozzle_case(
    orientation: Orientation,
    re_throat: f64,
    model: &str,
    radial_cells: usize,
    y_plus: f64,
) -> anyhow::Result<(Case, f64)> {
    let (outline, z0) = outline(orientation)?;
    let u_in = flow_rate(re_throat) / (std::f64::consts::PI * PIPE_D * PIPE_D / 4.0);
    let mut case = Case::from_toml(&format!(
        "name = \"fda-nozzle-re{re_throat:.0}-{model}\"\n\
         [fluid]\ndensity = {RHO}\nviscosity = {MU}\n\
         [geometry]\nkind = \"pipe\"\ndiameter = {PIPE_D}\nlength = {}\n\
         [flow]\nmodel = \"{model}\"\nvelocity = {u_in}\nends = \"open\"\ninlet_profile = \"parabolic\"\n\
         turbulence_intensity = {INLET_INTENSITY}\nturbulence_length_scale = {}\n\
         [mesh]\nradial_cells = {radial_cells}\nfirst_cell_yplus = {y_plus}\n\
         [solver]\nmax_iterations = 3000\n",
        outline.z_max(),
        0.07 * PIPE_D,
    ))?;
    case.name = format!("FDA nozzle {} Re {re_throat:.0}", orientation.code());
    case.outline = outline;
    case.inlet_diameter_m = PIPE_D;
    case.port_diameter_m = THROAT_D;
    Ok((case, z0))
}

/// Measured series of one orientation and Reynolds number: dataset code -> (z, value) by z.
fn measured(
    csv: &str,
    orientation: Orientation,
    re_throat: f64,
) -> BTreeMap<String, Vec<(f64, f64)>> {
    // Columns orientation, re_throat, dataset, z_m and the value, by position (the value's name
    // differs between the files). The files ship with the binary: a bad row is a bug, so panic.
    type Row = (String, f64, String, f64, f64);
    let mut out: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    for row in csv::Reader::from_reader(csv.as_bytes()).deserialize::<Row>() {
        let (code, re, dataset, z, v) = row.expect("a well-formed row of the shipped FDA data");
        if code == orientation.code() && re == re_throat {
            out.entry(dataset).or_default().push((z, v));
        }
    }
    for series in out.values_mut() {
        series.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

/// The value of `series` at `z`, only at a station (within 10 um; the taps are given to 10 um).
fn at_station(series: &[(f64, f64)], z: f64) -> Option<f64> {
    series.iter().find(|p| (p.0 - z).abs() < 1e-5).map(|p| p.1)
}

/// Linear interpolation of `series` (sorted by z) at `z`; `None` outside it.
fn interpolate(series: &[(f64, f64)], z: f64) -> Option<f64> {
    let i = series.iter().position(|p| p.0 >= z)?;
    if i == 0 {
        return (series[0].0 == z).then_some(series[0].1);
    }
    let (a, b) = (series[i - 1], series[i]);
    Some(a.1 + (b.1 - a.1) * (z - a.0) / (b.0 - a.0))
}

/// Mean and sample standard deviation.
fn mean_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

/// The jet length: the first z past `z_exit` where the centreline velocity, interpolated linearly
/// between the `stations`, falls to half its value at `z_exit`. m.
fn jet_half_length(stations: &[(f64, f64)], z_exit: f64) -> Option<f64> {
    let u_exit = interpolate(stations, z_exit)?;
    let after: Vec<_> = stations.iter().filter(|p| p.0 >= z_exit).collect();
    after.windows(2).find_map(|w| {
        let (a, b) = (w[0], w[1]);
        (a.1 > 0.5 * u_exit && b.1 <= 0.5 * u_exit)
            .then(|| a.0 + (b.0 - a.0) * (a.1 - 0.5 * u_exit) / (a.1 - b.1))
    })
}

/// The mean over datasets of the centreline velocity at every station measured by at least two.
fn mean_centreline(sets: &BTreeMap<String, Vec<(f64, f64)>>) -> Vec<(f64, f64)> {
    let mut by_z: BTreeMap<i64, Vec<f64>> = BTreeMap::new();
    for series in sets.values() {
        for &(z, u) in series {
            // Stations to the micrometre, as keys.
            by_z.entry((z * 1e6).round() as i64).or_default().push(u);
        }
    }
    by_z.into_iter()
        .filter(|(_, u)| u.len() >= 2)
        .map(|(z, u)| (z as f64 * 1e-6, mean_sd(&u).0))
        .collect()
}

/// Computed wall pressure against measured z: the cells on the nozzle's wall faces that are not
/// steps, by z (a face's pressure is its cell's: zero-gradient at a wall).
fn wall_pressure(s: &Solved, z0: f64) -> Vec<(f64, f64)> {
    let m = &s.solver.mesh.mesh;
    let flow = &s.solution.flow;
    let Some(wall) = m.patch(PatchKind::PortWall) else {
        return Vec::new();
    };
    let mut pts: Vec<(f64, f64)> = wall
        .faces()
        .filter(|&f| m.face_normal[f][R].abs() > 0.5)
        .map(|f| (m.face_centre[f][Z] - z0, flow.p.internal[m.owner[f]]))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts
}

/// Computed centreline velocity (the cells on the axis) against measured z.
fn centreline(s: &Solved, z0: f64) -> Vec<(f64, f64)> {
    super::measure::axis_cells(s)
        .into_iter()
        .map(|c| (c.0 - z0, c.3))
        .collect()
}

/// The published RANS error of the jet length for the model class of `model` (k-epsilon or SST),
/// the largest relative departure of that class's jet length from the throat exit, as read off
/// the figures: Stewart et al. 2012 fig. 3c (SE, Re 3500: k-epsilon broke down at z = 0.015-0.025
/// m, SST at 0.025-0.040 m, measured about 0.040 m) and fig. 3d (SE, Re 6500: both 0.025-0.035 m,
/// measured about 0.032 m); Stewart et al. 2013 fig. 2c (CD, Re 3500: k-epsilon 0.045-0.060 m,
/// SST 0.065-0.080 m, measured about 0.065 m, the throat exit at 0.040 m). None where the papers
/// show no model's jet (CD at Re 6500).
fn published_jet_error(model: &str, orientation: Orientation, re_throat: f64) -> Option<f64> {
    let sst = model.contains("sst");
    match (orientation, re_throat < 5000.0) {
        (Orientation::SuddenExpansion, true) => Some(if sst { 0.38 } else { 0.62 }),
        (Orientation::SuddenExpansion, false) => Some(0.22),
        (Orientation::ConicalDiffuser, true) => Some(if sst { 0.60 } else { 0.80 }),
        (Orientation::ConicalDiffuser, false) => None,
    }
}

/// The spread of the published RANS wall-pressure differences against the measured ones, all
/// models (Stewart et al. 2012, fig. 4: the cone-and-throat drop at Re 3500 from -10 % to +12 %,
/// at Re 6500 from -17 % to +1 %; p. 14: "most of the CFD simulations that conserved mass
/// predicted the pressures fairly well, regardless of turbulence model").
const PUBLISHED_PRESSURE_ERROR: f64 = 0.20;

/// One solve of the nozzle against the measurements.
pub struct Comparison {
    /// The checks.
    pub checks: Vec<Check>,
    /// (z m, measured mean, computed) centreline velocity at the measurement stations, m/s.
    pub centreline: Vec<(f64, f64, f64)>,
    /// Figures with no published model error to check them against.
    pub notes: Vec<String>,
}

/// The checks of one solve of `orientation` at `re_throat` with `model`.
pub fn checks_of(
    orientation: Orientation,
    re_throat: f64,
    model: &str,
    radial_cells: usize,
    y_plus: f64,
) -> anyhow::Result<Comparison> {
    let (case, z0) = nozzle_case(orientation, re_throat, model, radial_cells, y_plus)?;
    let u_in = case.flow.velocity.unwrap_or(0.0);
    let s = pipeline::solve(&case, u_in, |_| {})?;
    let name = format!("{} {model}", case.name);
    let u_throat = flow_rate(re_throat) / (std::f64::consts::PI * THROAT_D * THROAT_D / 4.0);
    let q_throat = 0.5 * RHO * u_throat * u_throat;
    let mut out = vec![Check::converged(&name, s.summary.converged)];

    let computed_p = wall_pressure(&s, z0);
    let measured_p = measured(WALL_PRESSURE_CSV, orientation, re_throat);
    for &(what, za, zb) in orientation.pressure_drops() {
        let drops: Vec<f64> = measured_p
            .values()
            .filter_map(|series| Some(at_station(series, za)? - at_station(series, zb)?))
            .collect();
        anyhow::ensure!(drops.len() >= 2, "{name}: fewer than two measured {what}");
        let (mean, sd) = mean_sd(&drops);
        let computed = interpolate(&computed_p, za)
            .zip(interpolate(&computed_p, zb))
            .map(|(a, b)| a - b)
            .ok_or_else(|| anyhow::anyhow!("{name}: tap outside the domain"))?;
        out.push(Check::relative(
            &name,
            &format!("wall dp {what} / (rho U_t^2/2)"),
            computed / q_throat,
            mean / q_throat,
            PUBLISHED_PRESSURE_ERROR,
            &format!(
                "measured, {} datasets, sd {:.1} %; tolerance: published RANS spread (Stewart 2012 fig. 4)",
                drops.len(),
                100.0 * sd / mean
            ),
        ));
    }

    let measured_u = mean_centreline(&measured(CENTRELINE_CSV, orientation, re_throat));
    let computed_u = centreline(&s, z0);
    let at_stations: Vec<(f64, f64)> = measured_u
        .iter()
        .filter_map(|&(z, _)| Some((z, interpolate(&computed_u, z)?)))
        .collect();
    let exit = orientation.throat_exit();
    let (Some(l_measured), Some(l_computed)) = (
        jet_half_length(&measured_u, exit),
        jet_half_length(&at_stations, exit),
    ) else {
        anyhow::bail!("{name}: the centreline velocity does not halve past the throat");
    };
    let jet = Check::relative(
        &name,
        "jet length to half velocity (m)",
        l_computed - exit,
        l_measured - exit,
        published_jet_error(model, orientation, re_throat).unwrap_or(f64::NAN),
        "measured PIV mean; tolerance: the model's published RANS error (Stewart 2012 fig. 3, 2013 fig. 2)",
    );
    let mut notes = Vec::new();
    if published_jet_error(model, orientation, re_throat).is_some() {
        out.push(jet);
    } else {
        notes.push(format!(
            "{name}: jet length {:.4} m against {:.4} m measured ({:+.1} %; no published RANS jet to compare)",
            jet.computed,
            jet.reference,
            100.0 * jet.relative_error
        ));
    }
    let centreline = measured_u
        .iter()
        .filter_map(|&(z, u)| Some((z, u, interpolate(&computed_u, z)?)))
        .collect();
    Ok(Comparison {
        checks: out,
        centreline,
        notes,
    })
}
/// The nozzle checks of `checked` (the model held to the published errors), and each other model's figures
/// against the same measurements as notes: both orientations at throat Reynolds numbers 3500 and
/// 6500, meshed for each model's default first-cell y+ with 16 cells across the throat radius (`quick`: the sudden expansion at
/// Re 6500 with 8 cells, `checked` only).
pub fn checks(
    quick: bool,
    checked: &str,
    others: &[&str],
) -> anyhow::Result<(Vec<Check>, Vec<String>)> {
    let (mut out, mut notes) = (Vec::new(), Vec::new());
    let runs: Vec<(Orientation, f64)> = if quick {
        vec![(Orientation::SuddenExpansion, 6500.0)]
    } else {
        [Orientation::SuddenExpansion, Orientation::ConicalDiffuser]
            .into_iter()
            .flat_map(|o| [(o, 3500.0), (o, 6500.0)])
            .collect()
    };
    let cells = if quick { 8 } else { 16 };
    let models = std::iter::once(checked).chain(others.iter().copied().filter(|_| !quick));
    for model in models {
        // A resolved wall for every model checked here (both have a default y+).
        let y_plus = solver::turbulence::default_first_cell_yplus(model).unwrap_or(1.0);
        for &(o, re) in &runs {
            let comparison = checks_of(o, re, model, cells, y_plus)?;
            notes.extend(comparison.notes);
            if model == checked {
                out.extend(comparison.checks);
            } else {
                notes.extend(comparison.checks.iter().map(|c| {
                    format!(
                        "{}: {} {:.4} against {:.4} measured ({:+.1} %; published error of the model {:.0} %: {})",
                        c.case,
                        c.quantity,
                        c.computed,
                        c.reference,
                        100.0 * c.relative_error,
                        100.0 * c.tolerance,
                        if c.pass { "within" } else { "outside" }
                    )
                }));
            }
        }
    }
    Ok((out, notes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flow_rates_are_the_data_files() {
        // The files' headers: Q = 3.64437e-5 and 6.76811e-5 m^3/s at Re 3500 and 6500.
        assert!((flow_rate(3500.0) / 3.64437e-5 - 1.0).abs() < 1e-4);
        assert!((flow_rate(6500.0) / 6.76811e-5 - 1.0).abs() < 1e-4);
    }

    #[test]
    fn the_cone_is_the_drawings_22_685_mm() {
        assert!((cone_length() - 0.022685).abs() < 1e-6);
    }

    #[test]
    fn measured_jet_length_matches_the_reading_of_the_paper() {
        // Stewart et al. 2012 fig. 3d: the Re 6500 jet halves at about z = 0.032-0.035 m.
        let u = mean_centreline(&measured(
            CENTRELINE_CSV,
            Orientation::SuddenExpansion,
            6500.0,
        ));
        let l = jet_half_length(&u, 0.0).unwrap();
        assert!((0.030..0.037).contains(&l), "{l}");
    }

    #[test]
    fn measured_drop_to_the_throat_is_hariharans() {
        // Hariharan et al. 2011 fig. 8b: about 1.8 throat dynamic pressures from the inlet to z = 0
        // at Re 5000 (+-0.2-0.3 between laboratories).
        let sets = measured(WALL_PRESSURE_CSV, Orientation::SuddenExpansion, 5000.0);
        let drops: Vec<f64> = sets
            .values()
            .filter_map(|s| Some(at_station(s, -0.09032)? - at_station(s, 0.0)?))
            .collect();
        let u_t = flow_rate(5000.0) / (std::f64::consts::PI * THROAT_D * THROAT_D / 4.0);
        let (mean, _) = mean_sd(&drops);
        let norm = mean / (0.5 * RHO * u_t * u_t);
        assert!((1.6..2.0).contains(&norm), "{norm}");
    }
}
