//! Laminar pipe flow: Hagen-Poiseuille (`dp/dz = 32 mu U / d^2`, centreline `2 U`), the observed
//! order of the developed gradient under refinement, the incremental pressure drop of developing
//! flow from a uniform inlet at Re = 1000 (Shah & London 1978: K(inf) = 1.25; Chen 1973:
//! 1.20 + 38/Re) and mass conservation after the final correction.

use super::measure::{axis_cells, axis_pressure_gradient};
use super::Check;
use crate::case::{Case, InletKind};
use crate::pipeline;

const PIPE: &str = include_str!("../../cases/pipe-laminar.toml");

fn pipe_case() -> anyhow::Result<Case> {
    Case::from_toml(PIPE)
}

/// Relative error of the developed gradient with `n` radial cells (parabolic inlet, 60 mm pipe).
pub fn poiseuille_gradient_error(n: usize) -> anyhow::Result<f64> {
    let mut case = pipe_case()?;
    case.flow.inlet = InletKind::Parabolic;
    case.outline = geometry::Outline::pipe(0.01, 0.06)?;
    case.mesh.radial_cells = n;
    case.mesh.aspect_ratio = 8.0; // refined alike in z and r
    case.solver.tolerance = 1e-9;
    case.solver.max_iterations = 5000;
    let u = 0.01;
    let s = pipeline::solve(&case, u, |_| {})?;
    anyhow::ensure!(
        s.summary.converged,
        "Poiseuille refinement solve with {n} cells did not converge"
    );
    let exact = 32.0 * 1.0e-3 * u / (0.01f64 * 0.01);
    Ok(((-axis_pressure_gradient(&s, 0.015, 0.045)?) - exact).abs() / exact)
}

/// The laminar checks.
pub fn checks(_quick: bool) -> anyhow::Result<Vec<Check>> {
    let mut out = Vec::new();
    let case = pipe_case()?;
    let u = case.flow.velocity.unwrap_or(0.01);
    let (d, mu, l) = (0.010, 1.0e-3, 0.400);
    let s = pipeline::solve(&case, u, |_| {})?;
    let name = "pipe-laminar (Re 100)";
    let dpdz = -axis_pressure_gradient(&s, 0.5 * l, 0.9 * l)?;
    out.push(Check::relative(
        name,
        "developed dp/dz [Pa/m]",
        dpdz,
        32.0 * mu * u / (d * d),
        0.01,
        "Hagen-Poiseuille 32 mu U / d^2",
    ));
    let cells = axis_cells(&s);
    let uc = cells
        .iter()
        .find(|c| c.0 > 0.85 * l)
        .map_or(f64::NAN, |c| c.3);
    out.push(Check::relative(
        name,
        "centreline velocity [m/s]",
        uc,
        2.0 * u,
        0.01,
        "Hagen-Poiseuille 2 U",
    ));
    out.push(Check::bound(
        name,
        "max cell mass imbalance",
        s.summary.max_mass_imbalance,
        1e-8,
        true,
        "relative to inlet flow",
    ));
    let e: Vec<f64> = [8, 16, 32]
        .into_iter()
        .map(poiseuille_gradient_error)
        .collect::<anyhow::Result<_>>()?;
    let order = (e[1] / e[2]).log2();
    out.push(Check::bound(
        "Poiseuille 8/16/32 cells",
        "observed order (16 -> 32)",
        order,
        1.8,
        false,
        "second-order scheme",
    ));
    out.push(Check::bound(
        "Poiseuille 8/16/32 cells",
        "observed order (8 -> 16)",
        (e[0] / e[1]).log2(),
        1.8,
        false,
        "second-order scheme",
    ));
    // Developing flow from a uniform inlet at Re = 1000 over 120 d (entrance length 0.06 Re d = 60 d).
    let mut dev = pipe_case()?;
    dev.outline = geometry::Outline::pipe(d, 1.2)?;
    dev.mesh.aspect_ratio = 20.0;
    dev.mesh.wall_grading = 3.0;
    let u = 0.1;
    let s = pipeline::solve(&dev, u, |_| {})?;
    let k_inf = s.summary.dp_static_pa / (0.5 * 1000.0 * u * u) - 64.0 / 1000.0 * 1.2 / d;
    out.push(Check::relative(
        "developing pipe flow (Re 1000)",
        "K(inf)",
        k_inf,
        1.25,
        0.10,
        "Shah & London 1.25 (Chen 1.238)",
    ));
    Ok(out)
}
