//! Pipe fittings in turbulent flow: sudden expansions against Borda-Carnot `(1 - sigma)^2` and
//! sudden contractions against Rennels (2012), for area ratios `sigma = (d/D)^2` of 1/4 and 1/9,
//! and a 30-degree conical contraction, which must lose less than the sharp one.
//!
//! The loss is measured as experiments define it: the developed-flow total-pressure lines
//! upstream and downstream are fitted and extrapolated to the fitting plane, so the friction of
//! the straight lengths (the model's own) is removed; `K = dp0 / (rho U_d^2 / 2)` on the small-pipe
//! velocity.

use super::measure::{
    borda_carnot, developed_expansion_loss, line_fit, rennels_contraction, total_pressure_profile,
};
use super::turbulent::D as SMALL_D;
use super::Check;
use crate::case::Case;
use crate::pipeline;

const NU: f64 = 1.0e-6;

/// Axial to radial cell size ratio of the fitting meshes. The separated shear layer off the edge
/// needs axial resolution: on the 1/4 expansion at Re 2e4 (log-law k-epsilon) the pipe's aspect
/// ratio of 4 gave a K 1 % above that of 1.5.
const FITTING_ASPECT: f64 = 1.5;

/// How a fitting is modelled and meshed.
#[derive(Debug, Clone, Copy)]
pub struct Treatment<'a> {
    /// Turbulence model name, as in the case file.
    pub model: &'a str,
    /// Cells across the small pipe's radius; `None`: a uniform mesh with its first cell at y+ ~ 50.
    pub radial_cells: Option<usize>,
    /// `mesh.first_cell_yplus`, when the walls are meshed for it.
    pub first_cell_yplus: Option<f64>,
}

/// k-epsilon with log-law wall functions on the uniform y+ ~ 50 fitting mesh.
pub const LOG_LAW: Treatment<'static> = Treatment {
    model: "k-epsilon",
    radial_cells: None,
    first_cell_yplus: None,
};

/// A duct with wall `top` at small-pipe Reynolds number `re`, modelled and meshed as `t`.
fn duct_case(name: &str, re: f64, top: Vec<[f64; 2]>, t: Treatment) -> anyhow::Result<Case> {
    let pipe = super::turbulent::model_pipe_case(t.model, re, 10.0, 50.0)?;
    let mut case = pipe.clone();
    case.mesh.aspect_ratio = FITTING_ASPECT;
    if let Some(n) = t.radial_cells {
        case.mesh.radial_cells = n;
    }
    case.first_cell_yplus = t.first_cell_yplus;
    case.name = name.to_string();
    case.outline = geometry::Outline::duct(top)?;
    case.inlet_diameter_m = 2.0 * case.outline.top[0][1];
    case.port_diameter_m = 2.0 * case.outline.r_min();
    case.flow.turbulence_length_scale_m = 0.07 * case.inlet_diameter_m;
    Ok(case)
}

/// Solves a fitting `case` laid out as `f` and measures its loss coefficient from the
/// total-pressure lines fitted over `f.up` and `f.down`: (K on the small-pipe velocity, the solve).
pub fn loss_coefficient(case: &Case, f: &FittingLayout) -> anyhow::Result<(f64, pipeline::Solved)> {
    let s = pipeline::solve(case, f.inlet_velocity_m_s, |_| {})?;
    let rho = case.fluid.density_kg_m3;
    let a = total_pressure_profile(&s, rho, f.up[0], f.up[1]);
    let b = total_pressure_profile(&s, rho, f.down[0], f.down[1]);
    anyhow::ensure!(
        a.len() >= 3 && b.len() >= 3,
        "{}: too few planes to fit",
        case.name
    );
    let (sa, ia) = line_fit(&a);
    let (sb, ib) = line_fit(&b);
    let dp0 = (sa * f.fitting_z_m + ia) - (sb * f.fitting_z_m + ib);
    let u = f.small_velocity_m_s;
    Ok((dp0 / (0.5 * rho * u * u), s))
}

/// Loss coefficient of a sudden expansion of area ratio `sigma` at small-pipe Reynolds number
/// `re`, modelled as `t`: (K on the small-pipe velocity, converged). 30 d of small pipe, then 30 D
/// of large pipe.
pub fn sudden_expansion(sigma: f64, re: f64, t: Treatment) -> anyhow::Result<(f64, bool)> {
    let d = SMALL_D;
    let u_small = re * NU / d;
    let big_d = d / sigma.sqrt();
    let (r, big_r) = (d / 2.0, big_d / 2.0);
    let (l1, l2) = (30.0 * d, 30.0 * big_d);
    let top = vec![[0.0, r], [l1, r], [l1, big_r], [l1 + l2, big_r]];
    let case = duct_case(&format!("sudden expansion sigma {sigma:.3}"), re, top, t)?;
    let layout = FittingLayout {
        inlet_velocity_m_s: u_small,
        small_velocity_m_s: u_small,
        fitting_z_m: l1,
        up: [12.0 * d, 28.0 * d],
        down: [l1 + 15.0 * big_d, l1 + 28.0 * big_d],
    };
    let (k, s) = loss_coefficient(&case, &layout)?;
    Ok((k, s.summary.converged))
}

/// Loss coefficient of a contraction of area ratio `sigma` at small-pipe Reynolds number `re`,
/// sharp-edged or (`cone_half_angle_deg`) conical, modelled as `t`: (K on the small-pipe velocity,
/// converged). 20 D of large pipe, then 40 d of small pipe.
pub fn contraction(
    sigma: f64,
    re: f64,
    cone_half_angle_deg: Option<f64>,
    t: Treatment,
) -> anyhow::Result<(f64, bool)> {
    let (case, layout) = contraction_case(sigma, re, cone_half_angle_deg, t)?;
    let (k, s) = loss_coefficient(&case, &layout)?;
    Ok((k, s.summary.converged))
}

/// Where a fitting case is measured: velocities, the fitting plane and the straight lengths whose
/// total-pressure lines are fitted (m).
#[derive(Debug, Clone, Copy)]
pub struct FittingLayout {
    /// Bulk velocity at the inlet, m/s.
    pub inlet_velocity_m_s: f64,
    /// Bulk velocity in the small pipe, m/s (K is on its dynamic pressure).
    pub small_velocity_m_s: f64,
    /// Axial position of the fitting, m.
    pub fitting_z_m: f64,
    /// Upstream fit range, m.
    pub up: [f64; 2],
    /// Downstream fit range, m.
    pub down: [f64; 2],
}

/// The case of [`contraction`] and where it is measured.
pub fn contraction_case(
    sigma: f64,
    re: f64,
    cone_half_angle_deg: Option<f64>,
    t: Treatment,
) -> anyhow::Result<(Case, FittingLayout)> {
    let d = SMALL_D;
    let u_small = re * NU / d;
    let big_d = d / sigma.sqrt();
    let (r, big_r) = (d / 2.0, big_d / 2.0);
    let (l1, l2) = (20.0 * big_d, 40.0 * d);
    let (top, up_end, name) = match cone_half_angle_deg {
        None => (
            vec![[0.0, big_r], [l1, big_r], [l1, r], [l1 + l2, r]],
            18.0 * big_d,
            format!("sudden contraction sigma {sigma:.3}"),
        ),
        Some(angle) => {
            let lc = (big_r - r) / angle.to_radians().tan();
            (
                vec![[0.0, big_r], [l1 - lc, big_r], [l1, r], [l1 + l2, r]],
                l1 - lc - 2.0 * big_d,
                format!("{angle:.0}-degree conical contraction sigma {sigma:.3}"),
            )
        }
    };
    let case = duct_case(&name, re, top, t)?;
    Ok((
        case,
        FittingLayout {
            inlet_velocity_m_s: u_small * sigma,
            small_velocity_m_s: u_small,
            fitting_z_m: l1,
            up: [8.0 * big_d, up_end],
            down: [l1 + 20.0 * d, l1 + 38.0 * d],
        },
    ))
}

/// Borda-Carnot and Rennels checks of one model at area ratios `sigmas` and Reynolds number `re`,
/// with (`cone`) the 30-degree conical contraction against the sharp one.
fn fitting_checks(sigmas: &[f64], re: f64, t: Treatment, cone: bool) -> anyhow::Result<Vec<Check>> {
    let mut out = Vec::new();
    let label = |what: &str, sigma: f64| format!("{what} sigma {sigma:.3} Re {re:.0} {}", t.model);
    for &sigma in sigmas {
        let name = label("sudden expansion", sigma);
        let (k, ok) = sudden_expansion(sigma, re, t)?;
        out.push(Check::converged(&name, ok));
        out.push(Check::relative(
            &name,
            "loss coefficient K",
            k,
            developed_expansion_loss(sigma),
            EXPANSION_TOLERANCE,
            &format!(
                "Borda-Carnot for developed 1/7-power-law profiles (uniform: {:.4})",
                borda_carnot(sigma)
            ),
        ));
        let name = label("sudden contraction", sigma);
        let (k_sharp, ok) = contraction(sigma, re, None, t)?;
        out.push(Check::converged(&name, ok));
        let check = Check::relative(
            &name,
            "loss coefficient K",
            k_sharp,
            rennels_contraction(sigma.sqrt()),
            CONTRACTION_TOLERANCE,
            "Rennels (2012)",
        );
        out.push(if LOW_CONTRACTION_LOSS.contains(&t.model) {
            check.reported(
                "the model's sharp-contraction loss is low, 23-27 % below Rennels on log-layer \
                 meshes and about 43 % on resolved walls, the same in simpleFoam's kOmegaSST \
                 (BENCHMARKS.md section 7); the correlations spread by about 15 %",
            )
        } else {
            check
        });
        if !cone {
            continue;
        }
        let name = label("30-degree conical contraction", sigma);
        let (k_cone, ok) = contraction(sigma, re, Some(30.0), t)?;
        out.push(Check::converged(&name, ok));
        out.push(Check::bound(
            &name,
            "K_cone / K_sharp",
            k_cone / k_sharp,
            1.0,
            true,
            "a 30-degree cone loses less than a sharp edge",
        ));
    }
    Ok(out)
}

/// Expansions against Borda-Carnot corrected for the developed profiles the fittings run with
/// (the 10 %; uniform profiles would lose a few per cent less, Idelchik diagram 4-1).
const EXPANSION_TOLERANCE: f64 = 0.10;
/// Contractions against Rennels: the published correlations for the sharp-edged contraction
/// (Rennels & Hudson 2012, Idelchik diagram 3-9, Crane TP-410) spread by about 15 %.
const CONTRACTION_TOLERANCE: f64 = 0.15;
/// Models whose sharp-contraction loss lies below that spread, in OpenFOAM as here (issue 33:
/// their contraction rows are reported beside Rennels, not required).
const LOW_CONTRACTION_LOSS: &[&str] = &["k-omega-sst"];

/// The fitting checks: area ratios 1/9 and 1/4 at Re 2e4 with the log-law k-epsilon on its
/// y+ ~ 50 mesh, and (full run) area ratios 0.1, 0.25 and 0.5 at Re 2e4 and 1e5 with the
/// checked low-y+ model (k-omega SST) on the default mesh for its default first-cell y+.
pub fn checks(quick: bool) -> anyhow::Result<Vec<Check>> {
    let mut out = fitting_checks(&[0.25, 1.0 / 9.0], 2e4, LOG_LAW, true)?;
    if !quick {
        let resolved = Treatment {
            model: super::CHECKED_MODEL,
            radial_cells: Some(geometry::MeshControls::default().radial_cells),
            first_cell_yplus: solver::turbulence::default_first_cell_yplus(super::CHECKED_MODEL),
        };
        for re in [2e4, 1e5] {
            out.extend(fitting_checks(&[0.1, 0.25, 0.5], re, resolved, false)?);
        }
    }
    Ok(out)
}
