//! Laminar oscillating flow in a straight pipe against Womersley's (1955) analytic solution.
//!
//! For a flow rate `Q(t) = Re{Q e^{iwt}}` in a rigid pipe of radius `a` the developed axial
//! pressure gradient is `-dp/dz = Re{Z Q e^{iwt}}` with the longitudinal impedance
//!
//! ```text
//! Z = i w rho / (pi a^2 (1 - F10)),   F10 = 2 J1(L) / (L J0(L)),   L = i^(3/2) alpha,
//! ```
//!
//! `alpha = a sqrt(w / nu)` the Womersley number (Womersley 1955, eq. 12; Zamir, *The Physics of
//! Pulsatile Flow*, 2000, eq. 4.6.6). It tends to Poiseuille's `8 mu / (pi a^4)` as `alpha -> 0`
//! and to the inviscid inertance `i w rho / (pi a^2)` as `alpha -> inf`. The pipe here is driven
//! by its inlet's bulk velocity `U(t)` (a uniform profile) and the gradient is read between two
//! planes far enough downstream for the flow to be developed.

use super::Check;
use crate::case::Case;
use crate::oscillation::{self, Oscillation};
use nalgebra::Complex;
use std::f64::consts::PI;

type C64 = Complex<f64>;

/// `J_n(z)` for `n` = 0 or 1 and complex `z` by its power series `sum (-z^2/4)^k (z/2)^n /
/// (k! (k+n)!)`, written by hand because no crate of the workspace evaluates Bessel functions of
/// complex argument; at `|z| <= 30` the largest term is below 1e12 times the sum's magnitude.
pub fn bessel_j(n: u32, z: C64) -> C64 {
    let x = -z * z / 4.0;
    let mut term = (z / 2.0).powu(n) / (1..=n).map(f64::from).product::<f64>();
    let mut sum = term;
    for k in 1..200 {
        term *= x / (k as f64 * (k + n) as f64);
        sum += term;
        if term.norm() < 1e-17 * sum.norm() {
            break;
        }
    }
    sum
}

/// Womersley's longitudinal impedance `Z = -(dp/dz) / Q` of a pipe of radius `a_m` at angular
/// frequency `omega` for a fluid of density `rho` and kinematic viscosity `nu`, Pa s/m^4.
pub fn impedance(a_m: f64, omega_rad_s: f64, rho: f64, nu: f64) -> C64 {
    let alpha = a_m * (omega_rad_s / nu).sqrt();
    let i32 = C64::from_polar(1.0, 0.75 * PI);
    let l = i32 * alpha;
    let f10 = 2.0 * bessel_j(1, l) / (l * bessel_j(0, l));
    C64::new(0.0, omega_rad_s * rho) / (PI * a_m * a_m * (C64::new(1.0, 0.0) - f10))
}

/// The pipe of the check: d = 10 mm, 8 d long, water-like (rho 1000 kg/m^3, nu 1e-6 m^2/s).
const PIPE: &str = r#"
name = "womersley-pipe"
[fluid]
density = 1000.0
viscosity = 1.0e-3
[geometry]
kind = "pipe"
diameter = 0.010
length = 0.080
[flow]
model = "laminar"
velocity = 1e-4
inlet_profile = "uniform"
ends = "open"
[mesh]
radial_cells = 16
aspect_ratio = 8.0
wall_grading = 4.0
"#;

/// Peak Reynolds number `U d / nu` of the drive: small enough that the entrance region's
/// convection leaves the developed section linear, as Womersley's solution is.
const PEAK_REYNOLDS: f64 = 1.0;

/// The computed and the analytic impedance at Womersley number `alpha` with `radial_cells` across
/// the radius and `steps` per cycle: (computed, exact, cycles run, repeating).
pub fn run(
    alpha: f64,
    radial_cells: usize,
    steps: usize,
) -> anyhow::Result<(C64, C64, usize, bool)> {
    let mut case = Case::from_toml(PIPE)?;
    case.mesh.radial_cells = radial_cells;
    let (a, nu, rho) = (0.005, case.fluid.nu(), case.fluid.density_kg_m3);
    let omega = alpha * alpha * nu / (a * a);
    let u_amp = PEAK_REYNOLDS * nu / (2.0 * a);
    let o = Oscillation {
        frequency_hz: omega / (2.0 * PI),
        amplitude_m: u_amp / omega,
        steps_per_cycle: steps,
        max_cycles: 60,
        phases: 0,
        probe_planes_m: Some([0.025, 0.055]),
        // An order study needs the iteration error far below the discretisation error.
        outer_tolerance: 1e-6,
        outer_correctors: crate::oscillation::OUTER_CORRECTORS,
    };
    let out = oscillation::oscillate(&case, &o, None, |_| {})?;
    let last = &out.records[out.records.len() - steps..];
    let t: Vec<f64> = last.iter().map(|r| r.time_s).collect();
    let dp: Vec<f64> = last
        .iter()
        .map(|r| r.dp_probe_pa.unwrap_or(f64::NAN))
        .collect();
    let h = solver::periodic::harmonics(&t, &dp, omega);
    // -dp/dz = dp_probe / (z2 - z1) with the probes' actual planes.
    let length = probe_distance(&out.solver, [0.025, 0.055]);
    // G = a cos + b sin = Re{(a - i b) e^{iwt}}; Q = U A cos(w t) is real.
    let g = C64::new(h.cos, -h.sin) / length;
    let q = u_amp * PI * a * a;
    Ok((
        g / q,
        impedance(a, omega, rho, nu),
        out.summary.cycles,
        out.summary.cycles_repeat,
    ))
}

fn probe_distance(s: &solver::SimpleSolver, z: [f64; 2]) -> f64 {
    let planes = solver::report::axial_face_planes(&s.mesh);
    let nearest = |x: f64| {
        planes
            .iter()
            .copied()
            .min_by(|a, b| (a - x).abs().total_cmp(&(b - x).abs()))
            .unwrap_or(x)
    };
    nearest(z[1]) - nearest(z[0])
}

/// The Womersley checks: magnitude and phase of the impedance at alpha = 1, 5 and 20.
pub fn checks(quick: bool) -> anyhow::Result<Vec<Check>> {
    let mut out = Vec::new();
    let (cells, steps) = if quick { (16, 64) } else { (32, 128) };
    for alpha in [1.0, 5.0, 20.0] {
        let (z, exact, cycles, repeating) = run(alpha, cells, steps)?;
        let name = format!("Womersley pipe alpha {alpha} ({cells} cells, {steps} steps/cycle)");
        out.push(Check::converged(&name, repeating));
        out.push(Check::relative(
            &name,
            "|Z| impedance [Pa s/m^4]",
            z.norm(),
            exact.norm(),
            0.01,
            &format!("Womersley 1955, Bessel functions; {cycles} cycles"),
        ));
        out.push(Check::relative(
            &name,
            "arg Z [deg]",
            z.arg().to_degrees(),
            exact.arg().to_degrees(),
            0.01,
            "Womersley 1955",
        ));
    }
    if !quick {
        out.extend(order_checks()?);
    }
    Ok(out)
}

/// Observed order `log2((Z_1 - Z_2) / (Z_2 - Z_3))` of `|Z|` over three runs halving one step.
pub fn observed_order(z: [C64; 3]) -> f64 {
    ((z[0].norm() - z[1].norm()) / (z[1].norm() - z[2].norm())).log2()
}

/// The observed orders at alpha = 5: in time (16 cells; 32, 64, 128 steps per cycle) and in
/// space (8, 16, 32 cells; 128 steps), each against the schemes' formal order 2.
pub fn order_checks() -> anyhow::Result<Vec<Check>> {
    let mut zt = [C64::new(0.0, 0.0); 3];
    for (z, steps) in zt.iter_mut().zip([32, 64, 128]) {
        *z = run(5.0, 16, steps)?.0;
    }
    let mut zs = [C64::new(0.0, 0.0); 3];
    for (z, cells) in zs.iter_mut().zip([8, 16, 32]) {
        *z = run(5.0, cells, 128)?.0;
    }
    Ok(vec![
        Check::relative(
            "Womersley alpha 5, 32/64/128 steps",
            "observed order in time",
            observed_order(zt),
            2.0,
            0.1,
            "backward differencing (BDF2) is second order",
        ),
        Check::relative(
            "Womersley alpha 5, 8/16/32 cells",
            "observed order in space",
            observed_order(zs),
            2.0,
            0.1,
            "central differencing of the diffusion is second order",
        ),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `J_n(z) = (1/pi) int_0^pi cos(n t - z sin t) dt` (Bessel's integral, A&S 9.1.21) by the
    /// trapezoid rule, spectrally accurate for this periodic integrand.
    fn bessel_integral(n: u32, z: C64) -> C64 {
        let m = 4000;
        let mut s = C64::new(0.0, 0.0);
        for j in 0..m {
            let t = PI * (j as f64 + 0.5) / m as f64;
            s += (C64::new(n as f64 * t, 0.0) - z * t.sin()).cos();
        }
        s / m as f64
    }

    #[test]
    fn the_series_matches_bessels_integral_on_the_womersley_ray() {
        for alpha in [0.5, 1.0, 5.0, 12.0, 20.0, 28.0] {
            let z = C64::from_polar(alpha, 0.75 * PI);
            for n in [0, 1] {
                let (a, b) = (bessel_j(n, z), bessel_integral(n, z));
                assert!((a - b).norm() < 1e-9 * b.norm(), "J{n}({z}): {a} vs {b}");
            }
        }
    }

    #[test]
    fn kelvin_functions_match_abramowitz_and_stegun() {
        // ber(x) + i bei(x) = J0(x e^{3 pi i / 4}); A&S table 9.12: ber(1) = 0.98438178,
        // bei(1) = 0.24956604; ber(5) = -6.23008248, bei(5) = 0.11603438.
        let j = bessel_j(0, C64::from_polar(1.0, 0.75 * PI));
        assert!((j.re - 0.98438178).abs() < 1e-8 && (j.im - 0.24956604).abs() < 1e-8);
        let j = bessel_j(0, C64::from_polar(5.0, 0.75 * PI));
        assert!((j.re + 6.23008248).abs() < 1e-7 && (j.im - 0.11603438).abs() < 1e-7);
    }

    #[test]
    fn the_impedance_tends_to_poiseuille_and_to_the_inviscid_inertance() {
        let (a, rho, nu) = (0.005, 1000.0, 1e-6);
        // alpha = 0.01: Z = 8 mu / (pi a^4) (1 + i alpha^2 / 6 + ...).
        let w = 1e-4 * nu / (a * a);
        let z = impedance(a, w, rho, nu);
        let poiseuille = 8.0 * rho * nu / (PI * a.powi(4));
        assert!((z.re / poiseuille - 1.0).abs() < 1e-6);
        // alpha = 100: Z = i w rho / (pi a^2) (1 + O(1/alpha)).
        let w = 1e4 * nu / (a * a);
        let z = impedance(a, w, rho, nu);
        let inertance = w * rho / (PI * a * a);
        assert!((z.im / inertance - 1.0).abs() < 0.03);
        assert!(z.re > 0.0);
    }
}
