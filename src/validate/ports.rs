//! The seed study's findings on the two seed ports (`cases/seed-sudden.toml`,
//! `cases/seed-conical.toml`), with the device's closed reservoirs (end plugs at both ends, the
//! study's "constant axial velocity" ends, appendix E): at every velocity the conical port has a
//! lower total-pressure drop and a lower damping coefficient; the pressure drop grows with the
//! square of the velocity and c linearly (fits with r^2 > 0.99); the sudden port's outlet loss lies
//! well above the Borda-Carnot loss of its area ratio ("clearly much more than predicted
//! analytically ... the proximity of the boundary", E.3); the cones cut the inlet loss by a larger
//! factor than the outlet loss (E.20, E.21); every point converges on the default mesh. The study's
//! own ratios (dp_total 2.5x, c 5x lower for its design, E.5) are printed beside ours as notes, and
//! so is the open-outlet solve of both ports, as the comparison it is. The full run adds the
//! refinement study of the sudden port at 0.05 m/s (Richardson extrapolation, GCI).

use super::measure::{borda_carnot, line_fit, r_squared};
use super::Check;
use crate::case::{Case, EndsKind};
use crate::cases::EMBEDDED;
use crate::commands::sweep::sweep;
use crate::pipeline::{self, Summary};
use dynamics::damping::fit_force_law;

fn seed(i: usize) -> anyhow::Result<Case> {
    Case::from_toml(EMBEDDED[i].1)
}

/// Richardson extrapolation of three solutions on meshes refined by `ratio`: (order p, extrapolated
/// value, fine-grid GCI with safety factor 1.25), after Roache (1998).
pub fn richardson(coarse: f64, medium: f64, fine: f64, ratio: f64) -> (f64, f64, f64) {
    let p = ((coarse - medium) / (medium - fine)).abs().ln() / ratio.ln();
    let extrapolated = fine + (fine - medium) / (ratio.powf(p) - 1.0);
    let gci = 1.25 * ((fine - medium) / fine).abs() / (ratio.powf(p) - 1.0);
    (p, extrapolated, gci)
}

/// The seed-port checks and notes.
pub fn checks(quick: bool) -> anyhow::Result<(Vec<Check>, Vec<String>)> {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    let mut sudden = seed(0)?;
    let mut conical = seed(1)?;
    if quick {
        for c in [&mut sudden, &mut conical] {
            c.flow.velocities = vec![0.01, 0.03, 0.1];
        }
    }
    for case in [&sudden, &conical] {
        out.push(Check::bound(
            &format!("seed {}", case.name),
            "closed ends (1 = end plugs)",
            f64::from(u8::from(case.flow.ends == EndsKind::Closed)),
            1.0,
            false,
            "the device's reservoirs, as the study modelled them",
        ));
    }
    let mut points = |case: &Case| -> anyhow::Result<Vec<Summary>> {
        let r = sweep(case, true)?;
        let name = format!("seed {}", case.name);
        out.push(Check::bound(
            &name,
            "points that diverged",
            r.failed.len() as f64,
            0.0,
            true,
            "every point yields a solution",
        ));
        Ok(r.points)
    };
    let s = points(&sudden)?;
    let c = points(&conical)?;
    // Borda-Carnot on the area ratio d^2/D^2 of the sudden port: (1 - sigma)^2 rho V_port^2 / 2.
    let sigma = (sudden.port_diameter_m / sudden.inlet_diameter_m).powi(2);
    let rho = sudden.fluid.density_kg_m3;
    for (a, b) in s.iter().zip(&c) {
        let v = a.velocity_m_s;
        let borda = borda_carnot(sigma) * 0.5 * rho * a.port_velocity_m_s.powi(2);
        out.push(Check::bound(
            &format!("seed sudden v = {v} m/s"),
            "dp_outlet / Borda-Carnot",
            a.dp_outlet_pa / borda,
            2.0,
            false,
            "well above it (at least 2x): the plug 2.7 mm behind the exit",
        ));
        out.push(Check::bound(
            &format!("seed ports v = {v} m/s"),
            "inlet cut / outlet cut by cones",
            (a.dp_inlet_pa / b.dp_inlet_pa) / (a.dp_outlet_pa / b.dp_outlet_pa),
            1.0,
            false,
            "cones cut the inlet loss more (E.20-E.21)",
        ));
        notes.push(format!(
            "seed ports v = {v} m/s: sudden / conical dp_total {:.2}x (study 2.5x), c {:.2}x (study 5x), dp_inlet {:.2}x, dp_outlet {:.2}x; sudden dp_outlet {:.0} Pa = {:.2} Borda-Carnot ({borda:.0} Pa)",
            a.dp_total_pa / b.dp_total_pa,
            a.damping_n_s_m / b.damping_n_s_m,
            a.dp_inlet_pa / b.dp_inlet_pa,
            a.dp_outlet_pa / b.dp_outlet_pa,
            a.dp_outlet_pa,
            a.dp_outlet_pa / borda,
        ));
        out.push(Check::bound(
            &format!("seed ports v = {v} m/s"),
            "dp_total conical / sudden",
            b.dp_total_pa / a.dp_total_pa,
            1.0,
            true,
            "conical loses less (study: 2.5x less)",
        ));
        out.push(Check::bound(
            &format!("seed ports v = {v} m/s"),
            "c conical / sudden",
            b.damping_n_s_m / a.damping_n_s_m,
            1.0,
            true,
            "conical damps less (study: 5x less)",
        ));
    }
    for (name, rows) in [("seed sudden", &s), ("seed conical", &c)] {
        let v: Vec<f64> = rows.iter().map(|r| r.velocity_m_s).collect();
        let f: Vec<f64> = rows.iter().map(|r| r.force_z_n).collect();
        let fit = fit_force_law(&v, &f).map_err(|e| anyhow::anyhow!("{e}"))?;
        out.push(Check::bound(
            name,
            "force law fit r^2",
            fit.r_squared,
            0.99,
            false,
            "F = c_lin v + c_quad v|v|",
        ));
        let dp: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| (r.velocity_m_s * r.velocity_m_s, r.dp_total_pa))
            .collect();
        let a =
            dp.iter().map(|p| p.0 * p.1).sum::<f64>() / dp.iter().map(|p| p.0 * p.0).sum::<f64>();
        out.push(Check::bound(
            name,
            "dp_total ~ v^2 fit r^2",
            r_squared(&dp, |x| a * x),
            0.99,
            false,
            "quadratic pressure drop",
        ));
        let cv: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| (r.velocity_m_s, r.damping_n_s_m))
            .collect();
        let (slope, icpt) = line_fit(&cv);
        out.push(Check::bound(
            name,
            "c ~ linear in v fit r^2",
            r_squared(&cv, |x| slope * x + icpt),
            0.99,
            false,
            "linear damping coefficient",
        ));
        let converged = rows.iter().filter(|r| r.converged).count();
        out.push(Check::bound(
            name,
            "points converged (fraction)",
            converged as f64 / rows.len() as f64,
            1.0,
            false,
            "default mesh, no tuning",
        ));
        for r in rows.iter() {
            notes.push(format!(
                "{name} v = {} m/s: {} iterations, {:.2} s, convergence {}, integral variation {}, final residuals {}",
                r.velocity_m_s,
                r.iterations,
                r.wall_seconds,
                r.convergence.name(),
                r.integral_variation.map_or("-".to_string(), |x| format!("{x:.2e}")),
                r.final_residuals
            ));
        }
    }
    // The open outlet (a fixed pressure 2.7 mm behind the port exit) as the comparison it is.
    for case in [&sudden, &conical] {
        let mut open = case.clone();
        open.flow.ends = EndsKind::Open;
        let v = 0.05;
        let r = pipeline::solve(&open, v, |_| {})?.summary;
        notes.push(format!(
            "comparison, open outlet, {} v = {v} m/s: dp_inlet {:.0} Pa, dp_outlet {:.0} Pa, dp_total {:.0} Pa, F_z {:.1} N, c {:.0} N s/m, converged {} ({})",
            case.name, r.dp_inlet_pa, r.dp_outlet_pa, r.dp_total_pa, r.force_z_n, r.damping_n_s_m, r.converged, r.convergence.name()
        ));
    }
    if !quick {
        let v = 0.05;
        let mut values = Vec::new();
        for n in [8, 16, 32] {
            let mut case = seed(0)?;
            case.mesh.radial_cells = n;
            case.solver.max_iterations = 6000;
            let r = pipeline::solve(&case, v, |_| {})?.summary;
            notes.push(format!(
                "refinement sudden v = {v}: radial_cells {n}, {} cells, dp_total {:.6e} Pa, force_z {:.6e} N, converged {} ({}), {} iterations",
                r.cells, r.dp_total_pa, r.force_z_n, r.converged, r.convergence.name(), r.iterations
            ));
            values.push((r.dp_total_pa, r.force_z_n));
        }
        let (p, ext, gci) = richardson(values[0].0, values[1].0, values[2].0, 2.0);
        notes.push(format!("refinement sudden v = {v}: dp_total order {p:.2}, Richardson {ext:.6e} Pa, GCI_fine {:.2} %", 100.0 * gci));
        let (p, ext, gci) = richardson(values[0].1, values[1].1, values[2].1, 2.0);
        notes.push(format!("refinement sudden v = {v}: force_z order {p:.2}, Richardson {ext:.6e} N, GCI_fine {:.2} %", 100.0 * gci));
    }
    Ok((out, notes))
}

#[cfg(test)]
mod tests {
    use super::richardson;

    #[test]
    fn richardson_recovers_a_second_order_sequence() {
        // f(h) = 1 + h^2 at h = 4, 2, 1: order 2, limit 1.
        let (p, ext, _) = richardson(17.0, 5.0, 2.0, 2.0);
        assert!((p - 2.0).abs() < 1e-12 && (ext - 1.0).abs() < 1e-12);
    }
}
