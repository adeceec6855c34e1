//! Pipe fittings in turbulent flow: sudden expansions against Borda-Carnot `(1 - sigma)^2` and
//! sudden contractions against Rennels (2012), for area ratios `sigma = (d/D)^2` of 1/4 and 1/9,
//! and a 30-degree conical contraction, which must lose less than the sharp one.
//!
//! The loss is measured as experiments define it: the developed-flow total-pressure lines
//! upstream and downstream are fitted and extrapolated to the fitting plane, so the friction of
//! the straight lengths (the model's own) is removed; `K = dp0 / (rho U_d^2 / 2)` on the small-pipe
//! velocity.

use super::measure::{borda_carnot, line_fit, rennels_contraction, total_pressure_profile};
use super::turbulent::D as SMALL_D;
use super::Check;
use crate::case::Case;
use crate::pipeline;

const NU: f64 = 1.0e-6;

/// Axial to radial cell size ratio of the fitting meshes. The separated shear layer off the edge
/// needs axial resolution: on the 1/4 expansion at Re 2e4 an aspect ratio of 3 gives K = 0.613,
/// 1.5 gives 0.606 (`cargo run --release --example fitting_study -- 0.25 2e4 6 1.5 1`).
const FITTING_ASPECT: f64 = 1.5;

/// A duct with wall `top` at small-pipe Reynolds number `re`, first cell at y+ ~ 50 in the small pipe.
fn duct_case(name: &str, re: f64, top: Vec<[f64; 2]>) -> anyhow::Result<Case> {
    let pipe = super::turbulent::pipe_case(re, 10.0, 50.0)?;
    let mut case = pipe.clone();
    case.mesh.aspect_ratio = FITTING_ASPECT;
    case.name = name.to_string();
    case.outline = geometry::Outline::duct(top)?;
    case.inlet_diameter_m = 2.0 * case.outline.top[0][1];
    case.port_diameter_m = 2.0 * case.outline.r_min();
    case.flow.turbulence_length_scale_m = 0.07 * case.inlet_diameter_m;
    Ok(case)
}

/// Loss coefficient of the fitting at `z_fit` from total-pressure lines fitted over `up` and `down`.
fn loss_coefficient(
    case: &Case,
    u_in: f64,
    u_small: f64,
    z_fit: f64,
    up: [f64; 2],
    down: [f64; 2],
) -> anyhow::Result<(f64, bool)> {
    let s = pipeline::solve(case, u_in, |_| {})?;
    let rho = case.fluid.density_kg_m3;
    let a = total_pressure_profile(&s, rho, up[0], up[1]);
    let b = total_pressure_profile(&s, rho, down[0], down[1]);
    anyhow::ensure!(
        a.len() >= 3 && b.len() >= 3,
        "{}: too few planes to fit",
        case.name
    );
    let (sa, ia) = line_fit(&a);
    let (sb, ib) = line_fit(&b);
    let dp0 = (sa * z_fit + ia) - (sb * z_fit + ib);
    Ok((dp0 / (0.5 * rho * u_small * u_small), s.summary.converged))
}

/// Loss coefficient of a sudden expansion of area ratio `sigma` at small-pipe Reynolds number
/// `re`, with optional mesh overrides: (K, converged).
pub fn sudden_expansion(
    sigma: f64,
    re: f64,
    mesh: Option<geometry::MeshControls>,
) -> anyhow::Result<(f64, bool)> {
    let d = SMALL_D;
    let u_small = re * NU / d;
    let big_d = d / sigma.sqrt();
    let (r, big_r) = (d / 2.0, big_d / 2.0);
    let (l1, l2) = (30.0 * d, 30.0 * big_d);
    let top = vec![[0.0, r], [l1, r], [l1, big_r], [l1 + l2, big_r]];
    let mut case = duct_case(&format!("sudden expansion sigma {sigma:.4}"), re, top)?;
    if let Some(m) = mesh {
        case.mesh = m;
    }
    loss_coefficient(
        &case,
        u_small,
        u_small,
        l1,
        [12.0 * d, 28.0 * d],
        [l1 + 15.0 * big_d, l1 + 28.0 * big_d],
    )
}

/// The fitting checks.
pub fn checks(quick: bool) -> anyhow::Result<Vec<Check>> {
    // Re 2e4 in the small pipe (Re_port of the seed ports spans 1e4-1e5) keeps the 1/9 meshes
    // below 20k cells at the fitting aspect ratio.
    let _ = quick;
    let re = 2e4;
    let d = SMALL_D;
    let u_small = re * NU / d;
    let mut out = Vec::new();
    let sigmas: &[(f64, &str)] = &[(0.25, "1/4"), (1.0 / 9.0, "1/9")];
    for &(sigma, label) in sigmas {
        let big_d = d / sigma.sqrt();
        let (r, big_r) = (d / 2.0, big_d / 2.0);
        let u_big = u_small * sigma;
        // Expansion: 30 d of small pipe, then 30 D of large pipe.
        let name = format!("sudden expansion sigma {label}");
        let (k, ok) = sudden_expansion(sigma, re, None)?;
        out.push(Check::converged(&name, ok));
        out.push(Check::relative(
            &name,
            "loss coefficient K",
            k,
            borda_carnot(sigma),
            0.10,
            "Borda-Carnot (1 - sigma)^2",
        ));
        // Contraction: 20 D of large pipe, then 40 d of small pipe.
        let (l1, l2) = (20.0 * big_d, 40.0 * d);
        let top = vec![[0.0, big_r], [l1, big_r], [l1, r], [l1 + l2, r]];
        let case = duct_case(&format!("sudden contraction sigma {label}"), re, top)?;
        let (k_sharp, ok) = loss_coefficient(
            &case,
            u_big,
            u_small,
            l1,
            [8.0 * big_d, 18.0 * big_d],
            [l1 + 20.0 * d, l1 + 38.0 * d],
        )?;
        out.push(Check::converged(&case.name, ok));
        out.push(Check::relative(
            &case.name,
            "loss coefficient K",
            k_sharp,
            rennels_contraction(sigma.sqrt()),
            0.20,
            "Rennels (2012)",
        ));
        // The same contraction through a 30-degree cone.
        let lc = (big_r - r) / 30f64.to_radians().tan();
        let top = vec![[0.0, big_r], [l1 - lc, big_r], [l1, r], [l1 + l2, r]];
        let case = duct_case(&format!("conical contraction sigma {label}"), re, top)?;
        let (k_cone, ok) = loss_coefficient(
            &case,
            u_big,
            u_small,
            l1,
            [8.0 * big_d, l1 - lc - 2.0 * big_d],
            [l1 + 20.0 * d, l1 + 38.0 * d],
        )?;
        out.push(Check::converged(&case.name, ok));
        out.push(Check::bound(
            &case.name,
            "K_cone / K_sharp",
            k_cone / k_sharp,
            1.0,
            true,
            "a 30-degree cone loses less than a sharp edge",
        ));
    }
    Ok(out)
}
